#pragma once
// Text particle files: one particle a line, whitespace-separated columns
//   id x y z radius group [vx vy vz wx wy wz]
// group is a name (gouge, substrate_hcp, substrate_roughness, driver_hcp, driver_roughness) or its
// code 0..4. Lines starting with '#' and blank lines are skipped.

#include "core/particles.hpp"

#include <string>

namespace gouge {

// Reads the file into p (positions, velocities, radii, groups, ids). Mass is not set.
// Throws ConfigError naming file and line on any malformed line or duplicate id.
void read_particle_file(const std::string& path, Particles& p);
void write_particle_file(const std::string& path, const Particles& p);

}  // namespace gouge
