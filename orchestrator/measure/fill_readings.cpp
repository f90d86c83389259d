#include "measure/fill_readings.hpp"

#include "core/errors.hpp"
#include "db/readings.hpp"
#include "io/run_file.hpp"
#include "measure/readings.hpp"
#include "plan/plan.hpp"

#include <cmath>
#include <map>

namespace gouge::measure {

namespace {

// The series of done runs, read once each (references and controls serve many runs).
class SeriesCache {
public:
    explicit SeriesCache(std::string dir) : layout_{std::move(dir)} {}
    std::string path(const db::RunRow& r) const { return layout_.absolute(r.output); }
    const Series& of(const db::RunRow& r) {
        auto it = series_.find(r.id);
        if (it == series_.end()) it = series_.emplace(r.id, read_series(path(r))).first;
        return it->second;
    }

private:
    plan::Layout layout_;
    std::map<std::string, Series> series_;
};

const db::RunRow* control_of(const std::vector<db::RunRow>& runs, const db::RunRow& r) {
    for (const db::RunRow& c : runs)
        if (c.kind == "perturbed" && c.parent == r.parent &&
            c.vibration_index == r.vibration_index && c.amplitude && *c.amplitude == 0 && !c.twin &&
            c.state == "done")
            return &c;
    return nullptr;
}

const db::RunRow* run_of(const std::vector<db::RunRow>& runs, const std::string& id) {
    for (const db::RunRow& r : runs)
        if (r.id == id) return &r;
    return nullptr;
}

// Whether the perturbed run's readings were written (false: it is not measured yet).
bool fill_perturbed(db::Store& store, const std::vector<db::RunRow>& runs, const db::RunRow& r,
                    SeriesCache& cache) {
    const auto window = db::measure_window(store.connection(), r.id);
    const db::RunRow* control = control_of(runs, r);
    const db::RunRow* reference = r.parent ? run_of(runs, *r.parent) : nullptr;
    if (!window || !control || !reference || reference->state != "done") return false;
    const auto [wb, we, xe] = *window;
    const double end = std::isfinite(xe) ? xe : we;
    const Series pert = read_series(cache.path(r));
    const Series& ctrl = control->id == r.id ? pert : cache.of(*control);
    db::put_event_readings(store.connection(), r.id, group_excess(pert, ctrl, wb, we, end),
                           energy_readings(pert, ctrl, cache.of(*reference), wb, we, end));
    return true;
}

}  // namespace

FilledReadings fill_readings(db::Store& store, const std::string& dir, std::ostream& log) {
    FilledReadings n;
    const std::vector<db::RunRow> runs = store.runs();
    SeriesCache cache(dir);
    for (const db::RunRow& r : runs) {
        if (r.state != "done" || (r.kind != "reference" && r.kind != "perturbed") ||
            db::has_readings(store.connection(), r.id))
            continue;
        try {
            if (r.kind == "reference") {
                db::put_mu_readings(store.connection(), r.id, mu_readings(cache.of(r)));
                ++n.references;
            } else if (fill_perturbed(store, runs, r, cache)) {
                ++n.perturbed;
            }
        } catch (const ConfigError& e) {  // a missing or corrupt file: the others still count
            log << "[warn] readings of " << r.id.substr(0, 12) << ": " << e.what() << "\n";
            ++n.unreadable;
        } catch (const IoError& e) {
            log << "[warn] readings of " << r.id.substr(0, 12) << ": " << e.what() << "\n";
            ++n.unreadable;
        }
    }
    return n;
}

}  // namespace gouge::measure
