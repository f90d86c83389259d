// Fuzz targets of the file readers: particle text files and HDF5 run files / checkpoints.

#include "core/errors.hpp"
#include "core/particles.hpp"
#include "io/particle_file.hpp"
#include "io/run_file.hpp"
#include "targets/scratch.hpp"
#include "targets/targets.hpp"

namespace gouge::fuzz {

void particle_file(const std::uint8_t* data, std::size_t size) {
    const std::string path = scratch_file(".txt", data, size);
    try {
        Particles p;
        read_particle_file(path, p);
    } catch (const ConfigError&) {
    } catch (const IoError&) {
    }
}

void run_file(const std::uint8_t* data, std::size_t size) {
    const std::string path = scratch_file(".h5", data, size);
    try {
        verify_run_file(path);
    } catch (const ConfigError&) {
    }
    try {
        read_series(path);
    } catch (const ConfigError&) {
    }
    try {
        RestoredRun r = read_run_file(path);
        r.sim.advance(2);
    } catch (const ConfigError&) {
    } catch (const NumericalError&) {
    }
}

}  // namespace gouge::fuzz
