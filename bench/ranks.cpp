// One run spread over MPI ranks, against the same run in one process: particle-steps per second,
// the bytes the ranks send each other per step (by purpose, solver/domain/traffic.hpp), and a
// digest of the final state and series that is the same at every rank count when the bits are.
//
// usage: [mpirun -np R] bench_ranks [--size 2000] [--tile 1,4,64,512] [--steps 300]
//                                   [--threads T] [--cache DIR] [--scene FILE] [--json]
// The packings are bench_throughput's (bench/packing.hpp): the paper scene at about --size
// particles, consolidated at 40 MPa once and cached, repeated 1, 4, 64, 512 times along X and
// sheared with campaigns/scenes/shear_40MPa.json. One line per packing, printed by rank 0;
// bench/scaling runs it at several rank and thread counts, interleaved, and reports medians.

#include "domain/mpi_session.hpp"
#include "domain/slab_partition.hpp"
#include "domain/traffic.hpp"
#include "io/drive_reader.hpp"
#include "packing.hpp"

#include <mpi.h>
#include <nlohmann/json.hpp>
#include <omp.h>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

using namespace gouge;
namespace fs = std::filesystem;

namespace {

struct Options {
    long size = 2000, steps = 300;
    int threads = 1;
    std::vector<long> tiles = {1, 4, 64, 512};
    fs::path cache = "build/bench-cache";
    std::string scene = "campaigns/scenes/paper.json";
    bool json = false;
};

std::vector<long> parse_list(const std::string& s) {
    std::vector<long> out;
    std::stringstream ss(s);
    for (std::string item; std::getline(ss, item, ',');) out.push_back(std::stol(item));
    return out;
}

// Returns false (after the usage line) when the command line is not understood.
bool parse(int argc, char** argv, Options& o) {
    for (int a = 1; a < argc; ++a) {
        const std::string arg = argv[a];
        const bool has_value = a + 1 < argc;
        if (arg == "--size" && has_value)
            o.size = std::stol(argv[++a]);
        else if (arg == "--tile" && has_value)
            o.tiles = parse_list(argv[++a]);
        else if (arg == "--steps" && has_value)
            o.steps = std::stol(argv[++a]);
        else if (arg == "--threads" && has_value)
            o.threads = std::stoi(argv[++a]);
        else if (arg == "--cache" && has_value)
            o.cache = argv[++a];
        else if (arg == "--scene" && has_value)
            o.scene = argv[++a];
        else if (arg == "--json")
            o.json = true;
        else
            return false;
    }
    return o.steps > 0 && o.threads > 0 && !o.tiles.empty();
}

// FNV-1a of bytes, continued from `h`.
std::uint64_t fnv1a(const void* data, size_t bytes, std::uint64_t h) {
    const auto* b = static_cast<const unsigned char*>(data);
    for (size_t k = 0; k < bytes; ++k) h = (h ^ b[k]) * 1099511628211ull;
    return h;
}

// The digest of a whole run: state, forces and every series column, bit for bit.
std::uint64_t digest(const Simulation& whole) {
    std::uint64_t h = 1469598103934665603ull;
    for (const Mat3X* m : {&whole.p.x, &whole.p.v, &whole.p.w, &whole.p.f, &whole.p.torque})
        h = fnv1a(m->data(), sizeof(double) * static_cast<size_t>(m->size()), h);
    for (const auto& column : whole.series.columns)
        h = fnv1a(column.data(), sizeof(double) * column.size(), h);
    return h;
}

// Every rank's traffic summed, per step (collective).
domain::Traffic traffic_per_step(long steps) {
    domain::Traffic all;
    const domain::Traffic& mine = domain::traffic();
    MPI_Allreduce(mine.bytes, all.bytes, domain::purpose_count, MPI_INT64_T, MPI_SUM,
                  MPI_COMM_WORLD);
    MPI_Allreduce(mine.messages, all.messages, domain::purpose_count, MPI_INT64_T, MPI_SUM,
                  MPI_COMM_WORLD);
    for (int p = 0; p < domain::purpose_count; ++p) {
        all.bytes[p] /= steps;
        all.messages[p] /= steps;
    }
    return all;
}

// The packing of `copies` tiles, sheared: every rank builds the same one (rank 0 consolidates
// the cached packing first if it is not there).
Simulation sheared_packing(const Options& o, long copies, int rank) {
    if (rank == 0) (void)bench::consolidated(o.scene, o.cache, o.size);
    MPI_Barrier(MPI_COMM_WORLD);
    Simulation sim =
        bench::packing(bench::consolidated(o.scene, o.cache, o.size), static_cast<int>(copies));
    const nlohmann::json shear =
        read_json_file((fs::path(o.scene).parent_path() / "shear_40MPa.json").string());
    apply_drive_patch(sim, shear, "bench shear patch");
    sim.sample_every = 100;
    return sim;
}

struct Measured {
    Index particles = 0;
    double rate = 0, seconds = 0;
    std::int64_t ghosts = 0;
    domain::Traffic per_step;
    std::uint64_t digest = 0;
};

Measured measure(const Options& o, long copies, const domain::MpiSession& mpi) {
    Simulation sim = sheared_packing(o, copies, mpi.rank());
    Measured m;
    m.particles = sim.p.size();
    if (mpi.size() > 1) sim = domain::spread(MPI_COMM_WORLD, sim);
    std::int64_t ghosts = 0;
    for (const std::uint8_t g : sim.ghosts) ghosts += g;
    MPI_Allreduce(&ghosts, &m.ghosts, 1, MPI_INT64_T, MPI_SUM, MPI_COMM_WORLD);
    domain::reset_traffic();
    MPI_Barrier(MPI_COMM_WORLD);
    const auto start = std::chrono::steady_clock::now();
    sim.advance(o.steps);
    MPI_Barrier(MPI_COMM_WORLD);
    m.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    m.rate = static_cast<double>(o.steps) * static_cast<double>(m.particles) / m.seconds;
    m.per_step = traffic_per_step(o.steps);
    m.digest = digest(sim.partition ? sim.partition->whole(sim) : sim);
    return m;
}

void print(const Options& o, const Measured& m, int ranks) {
    std::int64_t bytes = 0, messages = 0;
    for (int p = 0; p < domain::purpose_count; ++p) {
        bytes += m.per_step.bytes[p];
        messages += m.per_step.messages[p];
    }
    char hex[17];
    std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(m.digest));
    if (!o.json) {
        std::printf("%-10ld %5d %7d %14.4g %9.2f %9lld %12lld %9lld  %s\n",
                    static_cast<long>(m.particles), ranks, o.threads, m.rate, m.seconds,
                    static_cast<long long>(m.ghosts), static_cast<long long>(bytes),
                    static_cast<long long>(messages), hex);
        return;
    }
    nlohmann::json j = {{"particles", m.particles},
                        {"ranks", ranks},
                        {"threads", o.threads},
                        {"steps", o.steps},
                        {"rate", m.rate},
                        {"seconds", m.seconds},
                        {"ghosts", m.ghosts},
                        {"bytes_per_step", bytes},
                        {"messages_per_step", messages},
                        {"digest", hex}};
    for (int p = 0; p < domain::purpose_count; ++p)
        j["bytes_per_step_by_purpose"][domain::purpose_name(static_cast<domain::Purpose>(p))] =
            m.per_step.bytes[p];
    std::printf("%s\n", j.dump().c_str());
}

}  // namespace

int main(int argc, char** argv) {
    domain::MpiSession mpi(argc, argv);
    if (!mpi.active()) MPI_Init(&argc, &argv);  // one process: a communicator of one
    Options o;
    if (!parse(argc, argv, o)) {
        if (mpi.rank() == 0)
            std::cerr << "usage: [mpirun -np R] bench_ranks [--size 2000] [--tile 1,4,64,512] "
                         "[--steps 300] [--threads T] [--cache DIR] [--scene FILE] [--json]\n";
        if (!mpi.active()) MPI_Finalize();
        return 2;
    }
    omp_set_num_threads(o.threads);
    if (mpi.rank() == 0 && !o.json)
        std::printf("%-10s %5s %7s %14s %9s %9s %12s %9s  %s\n", "particles", "ranks", "threads",
                    "p-steps/s", "seconds", "ghosts", "bytes/step", "msgs/step", "digest");
    for (const long copies : o.tiles) {
        const Measured m = measure(o, copies, mpi);
        if (mpi.rank() == 0) print(o, m, mpi.size());
    }
    if (!mpi.active()) MPI_Finalize();
    return 0;
}
