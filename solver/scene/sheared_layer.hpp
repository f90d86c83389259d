#pragma once
// The paper's geometry (Ferdowsi et al. 2013, §2; docs/reference/units.md): a substrate and a
// driving block, each an outer HCP layer of r = 1 spheres plus an inner roughness layer (radii
// U[0.3, 1.0]), and a gouge layer (radii U[0.35, 0.55]) between them; periodic in X, Z walls.
// Deterministic per seed.
//
// HCP: hexagonal sheets in the X–Z plane, rows of lx/2 spheres along X (35 for lx = 70), rows
// sqrt(3) apart in Z, the three rows fitting Lz = 2 + 2 sqrt(3) exactly; sheets stacked in Y at
// 2 sqrt(2/3) in ABA order. A B sheet sits over the triangle centres, shifted by (1, sqrt(3)/3) in
// (X, Z): only two of its rows fit between the walls.

#include "core/particles.hpp"
#include "scene/paper_parameters.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace gouge {

struct ShearedLayerSpec {
    double lx = paper::lx;
    double lz = 5.464101615137754;  // 2 + 2 sqrt(3): three HCP rows between the walls
    int hcp_sheets = 3;
    double roughness_thickness = 1.7;
    double roughness_rmin = paper::roughness_rmin, roughness_rmax = paper::roughness_rmax;
    double gouge_thickness = 10.0;  // between the two roughness layers, before consolidation
    double gouge_rmin = paper::gouge_rmin, gouge_rmax = paper::gouge_rmax;
    double bond_tolerance = 1e-6;  // bonds join block neighbours closer than (1 + tol)(ri + rj)
    int max_failures = 3000;
    std::uint64_t seed = 1;
};

struct SizeDistribution {
    std::string name;
    size_t count = 0;
    double rmin = 0, rmax = 0, mean = 0;
    std::vector<double> edges;   // histogram bin edges of the radius
    std::vector<size_t> counts;  // particles per bin
};

struct ShearedLayerReport {
    size_t hcp = 0, roughness = 0, gouge = 0;
    size_t roughness_pruned = 0;                  // removed for having fewer than three bonds
    double gouge_packing_fraction = 0;            // gouge volume / volume of its band
    double substrate_top = 0, driver_bottom = 0;  // roughness surfaces bounding the gouge band
    SizeDistribution roughness_psd, gouge_psd;
};

// Particles in groups substrate_hcp, substrate_roughness, gouge, driver_roughness, driver_hcp;
// ids 1..N bottom to top; density 1. Y runs from 0 (below the substrate) upwards.
Particles generate_sheared_layer(const ShearedLayerSpec& spec, ShearedLayerReport* report);

// About how many particles the spec generates (an upper estimate: HCP rows, and the roughness and
// gouge bands filled to 65 % by their mean sphere volume), computed before generating anything.
double estimated_particle_count(const ShearedLayerSpec& spec);

SizeDistribution size_distribution(const std::string& name, const std::vector<double>& radii,
                                   double lo, double hi, int bins);

}  // namespace gouge
