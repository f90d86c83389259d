#pragma once
// Input that parses but asks for the absurd is refused before anything is allocated or looped
// over (ConfigError: exit 2), by two stated rules, both lifted by `dem run --force`:
//   - memory: the estimated particles x 2 kB (a run holds ~0.4-1.4 kB per particle, pairs and
//     history included: docs/results/benchmarks.md) must fit in half of this machine's RAM;
//   - length: particles x steps must stay below 1e13 particle-steps (at 1e7 particle-steps/s on
//     one core, about 12 days).
// A genuine 1e6-particle scene passes both; dt = 1e-300 or a layer of 1e-9-sized grains does not.

#include <cstdint>
#include <string>

namespace gouge {

inline constexpr double guard_bytes_per_particle = 2000.0;
inline constexpr double guard_particle_steps = 1e13;

double physical_memory_bytes();  // of this machine (0 if unknown: then memory is not guarded)

// `where` names the input in the message.
void check_memory(double particles, const std::string& where, bool force);
void check_length(double particles, double steps, const std::string& where, bool force);

}  // namespace gouge
