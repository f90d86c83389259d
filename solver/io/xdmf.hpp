#pragma once
// XDMF sidecar for a run file, so that ParaView opens the final particle state: a Polyvertex grid
// with the positions, radii, groups and velocities of /state in the HDF5 file.

#include <string>

namespace gouge {

// Writes <h5 path without .h5>.xmf next to the run file (atomically).
void write_xdmf_sidecar(const std::string& h5_path, long particles, double time);

std::string xdmf_path_for(const std::string& h5_path);

}  // namespace gouge
