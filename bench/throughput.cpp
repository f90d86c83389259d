// Throughput of the solver on consolidated paper-like packings: particle-steps per second at 1 and
// 2 threads, median of several repeats, measured side by side in one invocation.
//
// usage: bench_throughput [--sizes 2000,8000,32000] [--tile 1,4,16,64] [--steps 2000]
//                         [--repeats 5] [--threads 1,2] [--cache DIR]
//                         [--scene campaigns/scenes/paper.json] [--round-trip]
// Each size is the paper scene with Lx scaled to reach about that many particles, consolidated at
// 40 MPa once and cached in DIR (default build/bench-cache); the timed part shears it
// with campaigns/scenes/shear_40MPa.json. With --tile, the first size's packing is repeated
// 1, 4, 16... times along the periodic X axis instead (the same grains, the same local
// structure, any size without a new consolidation). Every packing is re-sorted in the solver's
// spatial order and its pair list built afresh: contact springs start from zero (the
// frictionless consolidation leaves none to lose).

#include "core_latency.hpp"
#include "io/drive_reader.hpp"
#include "packing.hpp"

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <unistd.h>
#include <vector>

using namespace gouge;
using bench::consolidated;
using bench::packing;
namespace fs = std::filesystem;

namespace {

std::vector<long> parse_list(const std::string& s) {
    std::vector<long> out;
    std::stringstream ss(s);
    for (std::string item; std::getline(ss, item, ',');) out.push_back(std::stol(item));
    return out;
}

// Resident memory of this process (bytes), from /proc/self/statm.
double resident_bytes() {
    std::ifstream statm("/proc/self/statm");
    double pages = 0, resident = 0;
    statm >> pages >> resident;
    return resident * static_cast<double>(sysconf(_SC_PAGESIZE));
}

double median(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    const size_t n = v.size();
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

}  // namespace

int main(int argc, char** argv) {
    std::vector<long> sizes = {2000, 8000, 32000};
    long steps = 2000;
    int repeats = 5;
    std::vector<long> threads = {1, 2};
    std::vector<long> tiles;
    fs::path cache = "build/bench-cache";
    std::string scene = "campaigns/scenes/paper.json";
    for (int a = 1; a < argc; ++a) {
        const std::string arg = argv[a];
        auto next = [&]() -> std::string {
            if (a + 1 >= argc) throw std::runtime_error(arg + " needs a value");
            return argv[++a];
        };
        if (arg == "--sizes")
            sizes = parse_list(next());
        else if (arg == "--steps")
            steps = std::stol(next());
        else if (arg == "--repeats")
            repeats = std::stoi(next());
        else if (arg == "--tile")
            tiles = parse_list(next());
        else if (arg == "--threads")
            threads = parse_list(next());
        else if (arg == "--cache")
            cache = next();
        else if (arg == "--scene")
            scene = next();
        else if (arg == "--round-trip") {  // only the core-to-core figure (for bench/peers)
            std::printf("%.0f\n", bench::core_round_trip_ns());
            return 0;
        } else {
            std::cerr
                << "usage: bench_throughput [--sizes a,b,c] [--steps N] [--tile 1,4,16] "
                   "[--repeats R] [--threads 1,2] [--cache DIR] [--scene FILE] [--round-trip]\n";
            return arg == "--help" || arg == "-h" ? 0 : 2;
        }
    }
    // The paper's shear stage: friction restored, no damping, V = 0.004 at 40 MPa.
    const nlohmann::json shear =
        read_json_file((fs::path(scene).parent_path() / "shear_40MPa.json").string());
    if (threads.empty() || *std::min_element(threads.begin(), threads.end()) < 1) {
        std::cerr << "bench_throughput: --threads needs positive thread counts, e.g. 1,2\n";
        return 2;
    }
    const double round_trip_before = bench::core_round_trip_ns();
    std::printf("%-10s %-8s %-8s", "particles", "pairs", "contacts");
    for (long t : threads) std::printf(" %13ldT", t);
    if (threads.size() > 1) std::printf(" %5ldT / %ldT", threads.back(), threads.front());
    std::printf(" %10s %10s\n", "bytes/p", "build ms");
    // One case per size, or per tile factor of the first size's packing.
    std::vector<std::pair<long, long>> cases;  // (size, copies)
    if (tiles.empty())
        for (long s : sizes) cases.emplace_back(s, 1);
    else
        for (long t : tiles) cases.emplace_back(sizes.front(), t);
    for (const auto& [target, copies] : cases) {
        const std::string file = consolidated(scene, cache, target);
        // Built once per case, and copied for every repeat. Its resident bytes per particle (the
        // state, the bonds and the pair list with its history) and one pair-list build, timed.
        const double rss_before = resident_bytes();
        const Simulation base = packing(file, static_cast<int>(copies));
        const double bytes_per_particle =
            (resident_bytes() - rss_before) / static_cast<double>(base.p.size());
        double build_ms = 0;
        {
            Simulation probe = base;
            const auto start = std::chrono::steady_clock::now();
            probe.rebuild_pairs();
            build_ms =
                1e3 *
                std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        }
        std::vector<std::vector<double>> rate(threads.size());
        long n = 0, pairs = 0, contacts = 0;
        for (int r = 0; r < repeats; ++r) {
            for (size_t t = 0; t < threads.size(); ++t) {  // interleaved: drifts hit all alike
                omp_set_num_threads(static_cast<int>(threads[t]));
                Simulation sim = base;
                apply_drive_patch(sim, shear, "bench shear patch");
                sim.sample_every = 100;
                const auto start = std::chrono::steady_clock::now();
                sim.advance(steps);
                const double s =
                    std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
                n = sim.p.size();
                pairs = sim.pairs.pair_count();
                contacts = static_cast<long>(sim.series.column("contacts").back());
                rate[t].push_back(static_cast<double>(steps) * n / s);
            }
        }
        std::printf("%-10ld %-8ld %-8ld", n, pairs, contacts);
        for (const auto& r : rate) std::printf(" %14.4g", median(r));
        if (threads.size() > 1) std::printf(" %12.2f", median(rate.back()) / median(rate.front()));
        std::printf(" %10.0f %10.1f\n", bytes_per_particle, build_ms);
    }
    std::printf("particle-steps per second, median of %d repeats of %ld steps each\n", repeats,
                steps);
    // Two-thread ratios depend on where the host runs the two vCPUs; say where they ran.
    const double round_trip_after = bench::core_round_trip_ns();
    if (std::isnan(round_trip_before) || std::isnan(round_trip_after))
        std::printf("core-to-core round trip: n/a (needs two threads on two processors)\n");
    else
        std::printf("core-to-core round trip: %.0f ns before, %.0f ns after (~150: one core "
                    "complex, ~450: across; see bench/core_latency.hpp)\n",
                    round_trip_before, round_trip_after);
    return 0;
}
