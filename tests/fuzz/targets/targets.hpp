#pragma once
// Fuzz targets: every reader of outside input, fed arbitrary bytes. A target returns normally for
// any input (bad input is refused by the typed errors of core/errors.hpp, which the target
// catches); a crash, a sanitizer report, an uncaught exception or a hang is a bug.
// Built twice: into libFuzzer executables by scripts/fuzz (clang), and into the replay test of
// the normal build, which runs every saved corpus file and crash reproducer through them.

#include <cstddef>
#include <cstdint>

namespace gouge::fuzz {

using Target = void (*)(const std::uint8_t* data, std::size_t size);

void scene_json(const std::uint8_t* data, std::size_t size);     // scene JSON -> Simulation
void drive_patch(const std::uint8_t* data, std::size_t size);    // drive patch JSON on a scene
void campaign_json(const std::uint8_t* data, std::size_t size);  // campaign JSON -> Spec
void particle_file(const std::uint8_t* data, std::size_t size);  // particle text file
void run_file(const std::uint8_t* data, std::size_t size);       // HDF5 run file / checkpoint
void sql_query(const std::uint8_t* data, std::size_t size);      // `campaign query --sql`

struct Named {
    const char* name;
    Target fn;
};
inline constexpr Named all[] = {{"scene_json", scene_json},       {"drive_patch", drive_patch},
                                {"campaign_json", campaign_json}, {"particle_file", particle_file},
                                {"run_file", run_file},           {"sql_query", sql_query}};

}  // namespace gouge::fuzz
