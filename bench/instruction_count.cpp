// The program that bench/instruction_count runs: it writes the checkpoint the count starts from,
// says what the counted steps hold (particles, listed and touching pairs), and runs those steps
// inside one function that callgrind's --toggle-collect names.
//
// usage: bench_instruction_count prepare CHECKPOINT [--size 6000] [--warmup 1000]
//                                [--scene campaigns/scenes/paper.json] [--cache DIR]
//        bench_instruction_count stats CHECKPOINT [--steps 20]
//        bench_instruction_count step CHECKPOINT [--steps 20]
// prepare: bench_throughput's packing (the paper scene at about --size particles, consolidated at
//   40 MPa and cached in DIR, default build/bench-cache; sorted and prepared), sheared with
//   campaigns/scenes/shear_40MPa.json for --warmup steps on one thread, written as CHECKPOINT.
// stats: the steps from CHECKPOINT, and per step on average the pairs in the list, the touching
//   ones (the pair loop's own distance test) and the list rebuilds, as one line of key=value.
// step: the same steps, in counted_steps() only. Both run one thread, take no sample (the
//   observables are not the step loop) and run one step before the counted ones (the first step
//   after a restore sizes the workspace), so the two agree step for step.

#include "engine/simulation.hpp"
#include "io/drive_reader.hpp"
#include "io/run_file.hpp"
#include "packing.hpp"

#include <omp.h>

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <limits>
#include <stdexcept>
#include <string>

using namespace gouge;
namespace fs = std::filesystem;

// What callgrind counts (--toggle-collect=counted_steps): outside any namespace and never
// inlined or cloned, so that its name is this one in every build.
[[gnu::noipa]] void counted_steps(Simulation& sim, std::int64_t steps) {
    sim.advance(steps);
}

namespace {

struct Options {
    std::string command, checkpoint;
    long size = 6000;
    long warmup = 1000;
    std::int64_t steps = 20;
    std::string scene = "campaigns/scenes/paper.json";
    fs::path cache = "build/bench-cache";
};

Options parse(int argc, char** argv) {
    if (argc < 3) throw std::invalid_argument("needs a command and a checkpoint");
    Options o;
    o.command = argv[1];
    o.checkpoint = argv[2];
    for (int a = 3; a < argc; ++a) {
        const std::string arg = argv[a];
        if (a + 1 >= argc) throw std::invalid_argument(arg + " needs a value");
        const std::string value = argv[++a];
        if (arg == "--size")
            o.size = std::stol(value);
        else if (arg == "--warmup")
            o.warmup = std::stol(value);
        else if (arg == "--steps")
            o.steps = std::stoll(value);
        else if (arg == "--scene")
            o.scene = value;
        else if (arg == "--cache")
            o.cache = value;
        else
            throw std::invalid_argument("unknown option " + arg);
    }
    if (o.command != "prepare" && o.command != "stats" && o.command != "step")
        throw std::invalid_argument("unknown command " + o.command);
    return o;
}

int prepare(const Options& o) {
    const std::string file = bench::consolidated(o.scene, o.cache, o.size);
    Simulation sim = bench::packing(file, 1);
    const std::string patch_file = (fs::path(o.scene).parent_path() / "shear_40MPa.json").string();
    const nlohmann::json shear = read_json_file(patch_file);
    apply_drive_patch(sim, shear, patch_file);
    sim.advance(o.warmup);
    nlohmann::json scene = read_run_file(file).scene;
    scene["drive_patches"].push_back({{"time", sim.time()}, {"patch", shear}});
    write_run_file(o.checkpoint, sim, scene, current_provenance(scene));
    std::cerr << "[count] wrote " << o.checkpoint << ": " << sim.p.size() << " particles, "
              << o.warmup << " steps of shear\n";
    return 0;
}

// Touching by the pair loop's own test: |x_j - x_i + shift|^2 < (r_i + r_j)^2.
long touching_pairs(const Simulation& sim) {
    const PairList& pairs = sim.pairs;
    const double* x = sim.p.x.data();
    long touching = 0;
    for (Index k = 0; k < pairs.pair_count(); ++k) {
        const Index i = pairs.owner[k], j = pairs.partner[k];
        const double dx = x[3 * j] - x[3 * i] + pairs.shift_x[k];
        const double dy = x[3 * j + 1] - x[3 * i + 1];
        const double dz = x[3 * j + 2] - x[3 * i + 2];
        const double sum = sim.p.radius[i] + sim.p.radius[j];
        touching += dx * dx + dy * dy + dz * dz < sum * sum ? 1 : 0;
    }
    return touching;
}

int run(const Options& o) {
    Simulation sim = read_run_file(o.checkpoint).sim;
    sim.sample_every = std::numeric_limits<std::int64_t>::max();
    // The first step after a restore sizes the force workspace and, every pair's last state
    // being unknown, zeroes the history of every open pair: not a step like the others.
    sim.advance(1);
    if (o.command == "step") {
        counted_steps(sim, o.steps);
        std::printf("particles=%ld steps=%lld\n", static_cast<long>(sim.p.size()),
                    static_cast<long long>(o.steps));
        return 0;
    }
    double listed = 0, touching = 0;
    const std::int64_t builds = sim.pairs.builds;
    for (std::int64_t s = 0; s < o.steps; ++s) {
        listed += static_cast<double>(sim.pairs.pair_count());
        touching += static_cast<double>(touching_pairs(sim));
        sim.advance(1);
    }
    const double steps = static_cast<double>(o.steps);
    std::printf("particles=%ld bonds=%ld steps=%lld listed_pairs=%.1f touching_pairs=%.1f "
                "rebuilds=%lld\n",
                static_cast<long>(sim.p.size()), static_cast<long>(sim.bonds.size()),
                static_cast<long long>(o.steps), listed / steps, touching / steps,
                static_cast<long long>(sim.pairs.builds - builds));
    return 0;
}

}  // namespace

int main(int argc, char** argv) {
    Options o;
    try {
        o = parse(argc, argv);
    } catch (const std::exception& e) {
        std::cerr << "bench_instruction_count: " << e.what()
                  << "\nusage: bench_instruction_count prepare|stats|step CHECKPOINT [--steps N] "
                     "[--size N] [--warmup N] [--scene FILE] [--cache DIR]\n";
        return 2;
    }
    omp_set_num_threads(1);
    try {
        return o.command == "prepare" ? prepare(o) : run(o);
    } catch (const std::exception& e) {
        std::cerr << "bench_instruction_count: " << e.what() << "\n";
        return 1;
    }
}
