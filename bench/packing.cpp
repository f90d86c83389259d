#include "packing.hpp"

#include "engine/runner.hpp"
#include "io/drive_reader.hpp"
#include "io/run_file.hpp"
#include "io/scene_loader.hpp"
#include "neighbor/spatial_order.hpp"

#include <algorithm>
#include <cmath>
#include <iostream>
#include <numeric>
#include <vector>

namespace gouge::bench {

namespace fs = std::filesystem;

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

namespace {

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

}  // namespace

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

}  // namespace gouge::bench
