#pragma once
// The benches' packings: the paper scene with Lx scaled to about a wanted number of particles,
// consolidated at 40 MPa once and cached; and that packing, optionally repeated along the periodic
// X axis, sorted in the solver's spatial order and prepared (pair list built afresh).

#include "engine/simulation.hpp"

#include <filesystem>
#include <string>

namespace gouge::bench {

// The cached consolidated packing of `scene_path` at about `target` particles (consolidated and
// written into `cache` first if it is not there); returns its run file.
std::string consolidated(const std::string& scene_path, const std::filesystem::path& cache,
                         long target);

// The consolidated packing of run file `file` repeated `copies` times along X (bonds across the
// seam join the next copy, boundary sets and the stress area scale with it), sorted in the
// solver's spatial order and prepared. Contact springs start from zero (the frictionless
// consolidation leaves none to lose).
Simulation packing(const std::string& file, int copies);

}  // namespace gouge::bench
