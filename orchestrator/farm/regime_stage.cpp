// The regime of each finished reference (farm/stages.hpp; measure/regime_class.hpp), recorded
// with it; and for the references of a folder begun before the regimes table, at the next run.
#include "farm/stages.hpp"
#include "io/run_file.hpp"
#include "measure/regime_class.hpp"

#include <algorithm>
#include <cmath>
#include <exception>
#include <stdexcept>

namespace gouge::farm {

db::Regime reference_regime(const Study& study, const PressureStages& ps, const std::string& out) {
    const double start = study.shear_start(ps);
    const Series series = read_series(out);
    const measure::RegimeCell c =
        measure::classify_regime(series, start, start + ps.cell.duration, ps.cell.drive_distance());
    for (const double v : {c.mu_p5, c.mu_p50, c.mu_p95, c.mu_spread_se, c.sigma_p5, c.sigma_p95})
        if (!std::isfinite(v))
            throw std::runtime_error(out + ": the window holds no finite mu or normal stress");
    const double mpa = plan::model_stress(1.0);
    db::Regime g;
    g.reference_id = ps.reference;
    g.drive_distance = ps.cell.drive_distance();
    g.window_begin = c.window_begin;
    g.window_end = c.window_end;
    g.slips = c.slips;
    g.slip_rate = c.slip_rate;
    g.slip_rate_se = c.slip_rate_se;
    g.k_jump = c.k_jump;
    g.k_jump_log_se = c.k_jump_log_se;  // infinite (one slip) is stored as NULL
    g.mu_p5 = c.mu_p5;
    g.mu_p50 = c.mu_p50;
    g.mu_p95 = c.mu_p95;
    g.mu_spread_se = c.mu_spread_se;
    g.sigma_p5_mpa = c.sigma_p5 / mpa;
    g.sigma_p95_mpa = c.sigma_p95 / mpa;
    g.regime_class = measure::regime_name(c.regime);
    g.borderline = c.borderline;
    for (const std::string& rule : c.borderline_rules)
        g.borderline_rules += (g.borderline_rules.empty() ? "" : ",") + rule;
    return g;
}

std::optional<db::Regime> regime_of_finished(const Study& study, const PressureStages& ps,
                                             const std::string& out) {
    try {
        return reference_regime(study, ps, out);
    } catch (const std::exception& e) {  // a measure, not the run: the run stays done
        study.log << "[warn] " << ps.pressure_mpa << " MPa, V = " << ps.cell.velocity
                  << ": no regime recorded: " << e.what() << "\n";
        return std::nullopt;
    }
}

void record_missing_regimes(Study& study) {
    const std::vector<std::string> have = study.store.references_with_regime();
    for (const PressureStages& ps : study.pressures) {
        if (!study.done(ps.reference) ||
            std::find(have.begin(), have.end(), ps.reference) != have.end())
            continue;
        const auto g =
            regime_of_finished(study, ps, study.layout.absolute(study.row(ps.reference).output));
        if (g) study.store.set_regime(*g);
    }
}

}  // namespace gouge::farm
