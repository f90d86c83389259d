#pragma once
// Run files and checkpoints: one HDF5 layout for both (docs/reference/run-file.md). A run file
// written with --out is a valid checkpoint of its last step.
//
// Everything the next step depends on is stored in binary: particle state (with forces, for
// velocity Verlet), bonds, contact history keyed by the particle ids, the positions of the last
// pair-list build (so the restored list is the very same list), boundary sets with drive and servo
// state, run control, and the series so far. Every dataset carries a checksum; the file carries
// a format version. It is written to a temporary name, fsynced, then renamed into place.

#include "engine/simulation.hpp"

#include <nlohmann/json.hpp>

#include <string>

namespace gouge {

// Version 2 (2026-12-16): /forcefield/local_damping and /forcefield/restitution. Version-1 files
// are read (no local damping, no dashpots). Version 3 (2026-12-16): /series/kinetic_energy_bulk;
// older files read it as NaN over their samples. Version 4 (2026-12-18): a velocity ramp's
// initial speed (the 18th column of /boundary/k/motion; older files: 0) and a tethered set's
// `tether` attribute. Version 5 (2026-12-19): the series columns substrate_shear_stress,
// substrate_normal_stress, gouge_thickness and slip_stick_ratio_<group> (observe/observables.hpp);
// older files read them as NaN over their samples.
inline constexpr std::int64_t run_file_format_version = 5;
inline constexpr std::int64_t oldest_readable_run_file_version = 1;

struct Provenance {
    std::string gouge_version;
    std::string git_hash;
    std::string scene_hash;  // hash of the canonical scene JSON
    std::string run_id;      // free text from the caller (campaign run id)
};

Provenance current_provenance(const nlohmann::json& scene, std::string run_id = "");

// Hex FNV-1a 64 of the canonical (sorted-key, compact) dump of a JSON document.
std::string canonical_hash(const nlohmann::json& doc);

void write_run_file(const std::string& path, const Simulation& sim, const nlohmann::json& scene,
                    const Provenance& prov);

struct RestoredRun {
    Simulation sim;
    nlohmann::json scene;
    Provenance provenance;
    std::int64_t format_version = 0;  // of the file read
};

// Throws CorruptFileError (a missing/truncated/corrupt file, an unknown version) naming the file.
RestoredRun read_run_file(const std::string& path);

// Checks a run file or checkpoint whole without restoring it: its header, and every dataset
// against its checksum. Throws CorruptFileError naming the file and what failed; returns the
// bytes read.
std::uint64_t verify_run_file(const std::string& path);

// Only the time series of a run file (checked like read_run_file), and its time.
Series read_series(const std::string& path, double* time = nullptr);

}  // namespace gouge
