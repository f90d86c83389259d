#include "farm/study.hpp"

#include "io/run_file.hpp"

#include <algorithm>
#include <cmath>

namespace gouge::farm {

Study::Study(const campaign::Spec& spec_, const plan::Layout& layout_, db::Store& store_,
             std::ostream& log_)
    : spec(spec_), layout(layout_), store(store_), log(log_) {
    refresh();
    // The planned ids (plan/plan.hpp: the rows the store holds): one entry per reference, in the
    // plan's order (pressure, then speed), with the consolidation it starts from.
    std::string consolidate;
    size_t k = 0;
    for (const db::RunRow& r : plan::plan_runs(spec)) {
        if (r.kind == "consolidate") {
            consolidate = r.id;
            k = static_cast<size_t>(
                std::find(spec.pressures_mpa.begin(), spec.pressures_mpa.end(), r.pressure_mpa) -
                spec.pressures_mpa.begin());
        }
        if (r.kind != "reference") continue;
        PressureStages ps;
        ps.pressure_mpa = r.pressure_mpa;
        ps.index = k;
        ps.cell = plan::shear_cell(spec, r.pressure_mpa, r.velocity.value_or(spec.shear.velocity));
        ps.consolidate = consolidate;
        ps.reference = r.id;
        pressures.push_back(ps);
    }
}

void Study::refresh() {
    rows.clear();
    for (const auto& r : store.runs()) rows[r.id] = r;
}

double Study::shear_start(const PressureStages& ps) const {
    return done(ps.consolidate) ? store.time_end(ps.consolidate) : NAN;
}

PressureStages* Study::pressure_of_reference(const std::string& reference) {
    for (auto& ps : pressures)
        if (ps.reference == reference) return &ps;
    return nullptr;
}

const Series& Study::reference_series(PressureStages& ps) {
    if (!ps.reference_series)
        ps.reference_series = read_series(layout.absolute(row(ps.reference).output));
    return *ps.reference_series;
}

std::vector<const db::RunRow*> Study::perturbed_runs(const std::string& reference,
                                                     int index) const {
    std::vector<const db::RunRow*> out;
    for (const auto& [id, r] : rows)
        if (r.kind == "perturbed" && r.parent == reference && r.vibration_index == index)
            out.push_back(&r);
    return out;
}

const db::RunRow* Study::control(const std::string& reference, int index) const {
    const db::RunRow* found = nullptr;
    for (const db::RunRow* r : perturbed_runs(reference, index))
        if (is_control(*r)) found = r;
    return found;
}

bool is_control(const db::RunRow& r) {
    return r.amplitude && *r.amplitude == 0.0 && !r.twin;
}

bool continues_to_next_slip(const db::RunRow& r) {
    const nlohmann::json p = nlohmann::json::parse(r.params_json, nullptr, false);
    return p.is_object() && p.contains("clock_advance");
}

}  // namespace gouge::farm
