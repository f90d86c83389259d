#include "plan/shear_cells.hpp"

#include "core/errors.hpp"
#include "io/scene_loader.hpp"
#include "plan/plan.hpp"

#include <algorithm>
#include <cmath>

namespace gouge::plan {

using nlohmann::json;

std::vector<double> shear_velocities(const campaign::Spec& spec) {
    if (!spec.shear.velocities.empty()) return spec.shear.velocities;
    return {spec.shear.velocity};
}

bool per_cell_shear(const campaign::Spec& spec) {
    return !spec.shear.velocities.empty() || std::isfinite(spec.shear.drive_distance) ||
           spec.shear.servo_gain_per_cell;
}

double stress_area(const campaign::Spec& spec) {
    if (const std::optional<double> area = scene_stress_area(spec.scene)) return *area;
    throw ConfigError(spec.file +
                      ": /shear/servo_gain = \"auto\": the gain rule needs the stress area (the "
                      "scene's /observe/area, or box.lx and two walls on Z): give it, or a number "
                      "as /shear/servo_gain");
}

double servo_gain_rule(const campaign::Spec& spec, double pressure_mpa, double velocity) {
    return servo_dilation_rate * velocity /
           (servo_stress_error * model_stress(pressure_mpa) * stress_area(spec));
}

ShearCell shear_cell(const campaign::Spec& spec, double pressure_mpa, double velocity) {
    ShearCell c;
    c.pressure_mpa = pressure_mpa;
    c.velocity = velocity;
    c.duration = std::isfinite(spec.shear.drive_distance) ? spec.shear.drive_distance / velocity
                                                          : spec.shear.duration;
    c.servo_gain = spec.shear.servo_gain;
    if (spec.shear.servo_gain_per_cell) {
        c.servo_gain = servo_gain_rule(spec, pressure_mpa, velocity);
        if (std::isfinite(spec.shear.servo_gain_max))
            c.servo_gain = std::min(c.servo_gain, spec.shear.servo_gain_max);
    }
    return c;
}

std::vector<ShearCell> shear_cells(const campaign::Spec& spec) {
    std::vector<ShearCell> out;
    for (double p : spec.pressures_mpa)
        for (double v : shear_velocities(spec)) out.push_back(shear_cell(spec, p, v));
    return out;
}

json reference_shear_params(const campaign::Spec& spec, const ShearCell& cell) {
    json shear = spec.canonical.value("shear", json::object());
    if (!per_cell_shear(spec)) return shear;
    for (const char* key : {"velocities", "drive_distance", "servo_gain_max"}) shear.erase(key);
    shear["velocity"] = cell.velocity;
    shear["duration"] = cell.duration;
    shear["servo_gain"] = cell.servo_gain;
    return shear;
}

}  // namespace gouge::plan
