#pragma once
// The reference shears of a campaign, one per (pressure, speed): each cell's speed, duration and
// servo gain (docs/reference/campaign.md, "Several speeds, a drive distance and the servo gain
// per cell").
//
// The servo gain rule. The shear servo (solver/boundary/boundary_set.hpp) moves the driver's
// outer sheet at v = gain * e, e = load + push * F the force error. While the layer dilates or
// compacts at a normal speed v_n the sheet must follow it, so e = v_n / gain and the relative error
// of sigma_n is v_n / (gain sigma_n A) (A the stress area). With v_n at most beta V (beta the
// sheet's normal speed per unit of drive speed), holding sigma_n within eps needs
//   gain = beta V / (eps sigma_n A).
// The servo itself is explicit: e changes by -k gain e dt a step (k the stiffness between the sheet
// and what it pushes), so it converges without overshoot only for gain k dt <= 1
// (plan/preflight.hpp: servo_gain_limit checks every cell against the scene's k).

#include "campaign/spec.hpp"

#include <nlohmann/json.hpp>

#include <vector>

namespace gouge::plan {

// beta: the largest normal speed of the sheet per unit drive speed measured (the reduced scene at
// 4 MPa just after consolidation: sigma_n 1.5 % above its target with gain 1e-6 at V = 0.004,
// docs/regimes.md section 4.3, is beta = 0.015 gain sigma_n A / V = 0.25).
inline constexpr double servo_dilation_rate = 0.25;
// eps: the relative error of sigma_n the rule's gain holds at that dilation rate.
inline constexpr double servo_stress_error = 0.01;

struct ShearCell {
    double pressure_mpa = 0, velocity = 0;
    double duration = 0;    // t0 of shear: drive_distance / velocity, or shear.duration
    double servo_gain = 0;  // the rule's (capped by servo_gain_max) or shear.servo_gain
    double drive_distance() const { return velocity * duration; }
};

// The campaign's shear speeds: shear.velocities, else shear.velocity alone.
std::vector<double> shear_velocities(const campaign::Spec& spec);
// Whether the references' shear differs per cell (velocities, drive_distance or "auto" gains);
// otherwise every reference shears with the campaign's own shear object, as before these keys.
bool per_cell_shear(const campaign::Spec& spec);
// The stress area of the scene (L0^2), as the solver measures it (scene_stress_area); a
// ConfigError when the scene gives none.
double stress_area(const campaign::Spec& spec);
// beta V / (eps sigma_n A), in L0 / (t0 force).
double servo_gain_rule(const campaign::Spec& spec, double pressure_mpa, double velocity);
ShearCell shear_cell(const campaign::Spec& spec, double pressure_mpa, double velocity);
// Every cell, by pressure (the campaign's order), then speed (ascending).
std::vector<ShearCell> shear_cells(const campaign::Spec& spec);
// The `shear` of a reference's parameters (what its id hashes): the campaign's shear object when
// nothing is per cell (so the ids of studies without these keys stay), else that object with the
// cell's velocity, duration and servo_gain in place of velocities, drive_distance and the rule.
nlohmann::json reference_shear_params(const campaign::Spec& spec, const ShearCell& cell);

}  // namespace gouge::plan
