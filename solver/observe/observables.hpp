#pragma once
// Observables (docs/reference/units.md, "Observables"). They read the state and never change it.
// Sums run serially in particle order, so a sample is the same at any thread count.
//
//   mu              = tau / sigma, from the force the system exerts on the stress set (the
//                     driving block's outer layer): tau = -F_x / A, sigma = F_y / A, A = Lx * Lz
//   kinetic_energy  = sum over gouge of m v^2 / 2 + I w^2 / 2
//   kinetic_energy_bulk = the same without the 5 largest particle contributions: with no
//                     damping one spinning rattler can hold most of the background and hide the
//                     layer's (docs/reference/units.md, "Kinetic energy"); a burst of a slip
//                     is spread over many particles and stays
//   slip_stick_ratio= slipping / sticking contacts among touching pairs with a gouge particle
//   thickness       = mean Y of the top set minus mean Y of the bottom set
//   drive_x         = X offset of the top set (driving-block displacement)
//   substrate_shear_stress, substrate_normal_stress = F_x / A and -F_y / A of the force the system
//                     exerts on the bottom set (the substrate's outer layer): the stresses read
//                     from the substrate's side
//   gouge_thickness = sqrt(12) x the standard deviation of the gouge centres' Y (the width of
//                     centres filling a band uniformly with that spread) + 2 x the mean gouge
//                     radius (the centres stay a radius from each face): the gouge alone, without
//                     the blocks
//   slip_stick_ratio_<group> = slipping / sticking contacts of one interaction group
//                     (observe/contact_groups.hpp: gouge_gouge, gouge_hcp, gouge_roughness,
//                     gouge_block)

#include "boundary/boundary_set.hpp"
#include "contact/force_field.hpp"
#include "core/particles.hpp"
#include "neighbor/pair_list.hpp"
#include "observe/contact_groups.hpp"

#include <string>
#include <vector>

namespace gouge {

struct ObservableConfig {
    int stress_set = -1;  // index of the boundary set whose force gives the stresses; -1: none
    int bottom_set = -1;  // for the thickness; -1: none
    double area = 1.0;    // Lx * Lz
};

std::vector<std::string> observable_names();

// One sample row (same order as observable_names()).
std::vector<double> sample_observables(double t, std::int64_t step, const Particles& p,
                                       const PairList& pairs, const ForceWorkspace& ws,
                                       const std::vector<BoundarySet>& sets,
                                       const ObservableConfig& cfg);
// The same with the contacts counted elsewhere (a run spread over ranks adds each rank's counts).
std::vector<double> sample_observables(double t, std::int64_t step, const Particles& p,
                                       const ContactCounts& counts,
                                       const std::vector<BoundarySet>& sets,
                                       const ObservableConfig& cfg);

inline constexpr int kinetic_energy_bulk_excluded = 5;
struct GougeKineticEnergy {
    double total = 0.0;  // over the gouge particles, in particle order
    double bulk = 0.0;   // the same without the kinetic_energy_bulk_excluded largest contributions
};
GougeKineticEnergy gouge_kinetic_energies(const Particles& p);
double gouge_kinetic_energy(const Particles& p);
double gouge_kinetic_energy_bulk(const Particles& p);
// sqrt(12) x the standard deviation of the gouge centres' Y (NaN with fewer than 2 gouge
// particles).
double gouge_layer_thickness(const Particles& p);
// Kinetic energy of every particle that moves freely (inv_mass > 0), translational + rotational.
double free_kinetic_energy(const Particles& p);
// Elastic energy stored in touching pairs (normal springs), bonds and walls; shear springs
// are left out (they are dissipative once sliding). For conservation tests.
double elastic_energy(const Particles& p, const ForceField& ff, const Bonds& bonds,
                      const PairList& pairs);

}  // namespace gouge
