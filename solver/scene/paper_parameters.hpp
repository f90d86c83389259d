#pragma once
// The paper's constants (Ferdowsi et al. 2013, section 2), in model units (L0 = 150 um, t0 = 1 s,
// M0 = 1 kg; 1 MPa = 150 stress units; docs/reference/units.md). Each is named here once: the
// solver's defaults (the step, the box, the generated layer's radii) are these names.

namespace gouge::paper {

inline constexpr double lx = 70.0;            // periodic length in X
inline constexpr double lz = 5.46;            // distance between the Z walls
inline constexpr double k_bond = 2.9775e7;    // radial bond / block-block repulsion
inline constexpr double k_contact = 5.954e7;  // gouge normal and tangential, walls
inline constexpr double mu_gouge = 0.4;       // gouge-gouge
inline constexpr double mu_block = 0.7;       // gouge-block
inline constexpr double dt = 1.5e-5;
inline constexpr double shear_velocity = 0.004;  // V_X0
inline constexpr double gouge_rmin = 0.35, gouge_rmax = 0.55;
inline constexpr double roughness_rmin = 0.3, roughness_rmax = 1.0;
inline constexpr double mpa = 150.0;  // stress units per MPa

}  // namespace gouge::paper
