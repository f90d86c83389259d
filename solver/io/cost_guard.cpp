#include "io/cost_guard.hpp"

#include "core/errors.hpp"

#include <sstream>
#include <unistd.h>

namespace gouge {

double physical_memory_bytes() {
    const long pages = sysconf(_SC_PHYS_PAGES), size = sysconf(_SC_PAGE_SIZE);
    return pages > 0 && size > 0 ? static_cast<double>(pages) * static_cast<double>(size) : 0.0;
}

void check_memory(double particles, const std::string& where, bool force) {
    const double ram = physical_memory_bytes();
    const double need = particles * guard_bytes_per_particle;
    if (force || ram <= 0 || need <= 0.5 * ram) return;
    std::ostringstream msg;
    msg.precision(3);
    msg << where << ": about " << particles << " particles, ~" << need / 1e9
        << " GB at 2 kB each: more than half of this machine's " << ram / 1e9
        << " GB; pass --force to try anyway";
    throw ConfigError(msg.str());
}

void check_length(double particles, double steps, const std::string& where, bool force) {
    const double cost = particles * steps;
    if (force || !(cost > guard_particle_steps)) return;
    std::ostringstream msg;
    msg.precision(3);
    msg << where << ": " << steps << " steps of " << particles << " particles are " << cost
        << " particle-steps, above the cap of " << guard_particle_steps
        << " (about 12 days at 1e7 particle-steps/s); pass --force to run anyway";
    throw ConfigError(msg.str());
}

}  // namespace gouge
