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
#include "engine/runner.hpp"
#include "io/drive_reader.hpp"
#include "io/run_file.hpp"
#include "io/scene_loader.hpp"
#include "neighbor/spatial_order.hpp"

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <numeric>
#include <sstream>
#include <string>
#include <unistd.h>
#include <vector>

using namespace gouge;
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

std::string consolidated(const std::string& scene_path, const fs::path& cache, long target) {
    nlohmann::json scene = read_json_file(scene_path);
    // The paper scene has about 6000 particles at Lx = 70; particle count scales with Lx.
    const double lx = std::max(22.0, 2.0 * std::round(35.0 * target / 6000.0));
    scene["particles"]["generate"]["lx"] = lx;
    scene["box"]["lx"] = lx;
    const fs::path file =
        cache / ("consolidated_lx" + std::to_string(static_cast<int>(lx)) + ".h5");
    if (fs::exists(file)) return file.string();
    fs::create_directories(cache);
    LoadedScene loaded = load_scene(scene, scene_path, fs::path(scene_path).parent_path().string());
    loaded.sim.prepare();
    std::cerr << "[bench] consolidating " << loaded.sim.p.size() << " particles (Lx = " << lx
              << ") into " << file << "\n";
    // Consolidated at 40 MPa until settled (the scene's rule): a dense, jammed packing.
    RunRequest req;
    req.steps = loaded.steps;
    req.settle = loaded.settle;
    req.out = file.string();
    req.label = "consolidate";
    execute_run(loaded.sim, loaded.scene, current_provenance(loaded.scene), req);
    return file.string();
}

// Particle order[k] moved to place k, with the bonds and boundary sets renumbered to follow.
// The pair list is dropped (prepare() builds it afresh).
void renumber(Simulation& s, const std::vector<Index>& order) {
    const Index n = s.p.size();
    std::vector<Index> place(n);
    for (Index k = 0; k < n; ++k) place[order[k]] = k;
    permute(s.p, order);
    for (Index b = 0; b < s.bonds.size(); ++b) {
        Index i = place[s.bonds.i[b]], j = place[s.bonds.j[b]];
        if (i > j) std::swap(i, j), s.bonds.shift_x[b] = -s.bonds.shift_x[b];
        s.bonds.i[b] = i;
        s.bonds.j[b] = j;
    }
    s.bonds.index(n);
    for (BoundarySet& set : s.sets) {
        // Members stay ascending (the set's invariant, and its force sum's order), x0 with them.
        std::vector<Index> by_place(set.members.size());
        std::iota(by_place.begin(), by_place.end(), Index{0});
        std::sort(by_place.begin(), by_place.end(),
                  [&](Index a, Index b) { return place[set.members[a]] < place[set.members[b]]; });
        std::vector<Index> members(by_place.size());
        Mat3X x0(3, static_cast<Index>(by_place.size()));
        for (size_t r = 0; r < by_place.size(); ++r) {
            members[r] = place[set.members[by_place[r]]];
            x0.col(static_cast<Index>(r)) = set.x0.col(by_place[r]);
        }
        set.members = std::move(members);
        set.x0 = std::move(x0);
    }
    s.pairs = PairList{};
    s.forces_current = false;
}

// The consolidated packing repeated `copies` times along X: particles, bonds (a bond across the
// seam joins the next copy) and boundary sets replicated, the stress area scaled. Then sorted in
// the solver's spatial order, as a scene is when it is loaded (older cached packings were written
// in an older order). The pair list is built afresh (the frictionless consolidation leaves no
// shear springs to lose).
Simulation packing(const std::string& file, int copies) {
    Simulation s = read_run_file(file).sim;
    const Index n = s.p.size();
    const double lx = s.box.lx;
    const Id stride = *std::max_element(s.p.id.begin(), s.p.id.end()) + 1;
    Simulation t = s;
    Particles& q = t.p;
    q.resize(n * copies);
    for (int m = 0; m < copies; ++m) {
        for (Index i = 0; i < n; ++i) {
            const Index k = i + m * n;
            q.x.col(k) = s.p.x.col(i) + Vec3(m * lx, 0.0, 0.0);
            q.v.col(k) = s.p.v.col(i);
            q.w.col(k) = s.p.w.col(i);
            q.radius[k] = s.p.radius[i];
            q.mass[k] = s.p.mass[i];
            q.inv_mass[k] = s.p.inv_mass[i];
            q.inv_inertia[k] = s.p.inv_inertia[i];
            q.id[k] = s.p.id[i] + m * stride;
            q.group[k] = s.p.group[i];
        }
    }
    t.box.lx = lx * copies;
    t.bonds = Bonds{};
    t.bonds.law = s.bonds.law;
    for (int m = 0; m < copies; ++m) {
        for (Index b = 0; b < s.bonds.size(); ++b) {
            // shift_x = +-lx: the partner is the image in the next (previous) copy.
            const int hop = static_cast<int>(std::lround(s.bonds.shift_x[b] / lx));
            const int mj = ((m + hop) % copies + copies) % copies;
            Index i = s.bonds.i[b] + m * n, j = s.bonds.j[b] + mj * n;
            double shift = s.bonds.shift_x[b] + (m - mj) * lx;
            if (i > j) std::swap(i, j), shift = -shift;
            t.bonds.i.push_back(i);
            t.bonds.j.push_back(j);
            t.bonds.r0.push_back(s.bonds.r0[b]);
            t.bonds.shift_x.push_back(shift);
        }
    }
    t.bonds.index(q.size());
    for (size_t k = 0; k < s.sets.size(); ++k) {
        const BoundarySet& from = s.sets[k];
        BoundarySet& set = t.sets[k];
        const Index members = static_cast<Index>(from.members.size());
        set.members.clear();
        set.x0.resize(3, members * copies);
        for (int m = 0; m < copies; ++m) {
            for (Index r = 0; r < members; ++r) {
                set.members.push_back(from.members[r] + m * n);
                set.x0.col(r + m * members) = from.x0.col(r) + Vec3(m * lx, 0.0, 0.0);
            }
        }
        for (AxisMotion& a : set.axis)
            if (a.servo) a.servo->load *= copies;
    }
    t.observe.area *= copies;
    renumber(t, spatial_order(t.p, t.box, 2.0 * t.p.radius.maxCoeff()));
    t.prepare();
    return t;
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
