#include "farm/scheduler.hpp"

#include "core/errors.hpp"
#include "core/stop.hpp"
#include "io/run_file.hpp"
#include "measure/measures.hpp"
#include "measure/slips.hpp"
#include "plan/pick_times.hpp"

#include <chrono>
#include <cmath>
#include <csignal>
#include <filesystem>
#include <map>
#include <optional>
#include <set>
#include <unistd.h>

namespace gouge::farm {

using nlohmann::json;
namespace fs = std::filesystem;

namespace {

struct PressureState {
    double p = 0;
    size_t index = 0;
    std::string consolidate, reference;
    std::vector<double> t_prime;             // absolute, once known
    std::optional<Series> reference_series;  // read once, for the clock advance
};

bool continues_to_next_slip(const db::RunRow& r) {
    const json p = json::parse(r.params_json, nullptr, false);
    return p.is_object() && p.contains("clock_advance");
}

// The amplitude-0 run without a nudge: bit for bit the reference, and what the others are
// measured against.
bool is_control(const db::RunRow& r) {
    return r.amplitude && *r.amplitude == 0.0 && !r.twin;
}

// Once the vibration times are known, the extra fork checkpoints (shear.fork_checkpoint_every)
// that no fork starts from are deleted; the regular ones (checkpoint_every) and the latest stay.
void prune_fork_checkpoints(const campaign::Spec& spec, const plan::Layout& layout,
                            const db::RunRow& reference, const std::vector<double>& t_prime,
                            std::ostream& log) {
    if (spec.shear.fork_checkpoint_every <= 0) return;
    const double dt = spec.scene.value("run", json::object()).value("dt", 1.5e-5);
    const auto regular = std::max<std::int64_t>(1, std::llround(spec.shear.checkpoint_every / dt));
    const std::map<double, fs::path> cps = plan::reference_checkpoints(spec, layout, reference.id);
    std::set<fs::path> keep;
    for (double t : t_prime) {  // the latest checkpoint at or before each fork time
        auto it = cps.upper_bound(t - spec.vibration.fork_lead + 1e-12);
        if (it != cps.begin()) keep.insert(std::prev(it)->second);
    }
    if (!cps.empty()) keep.insert(cps.rbegin()->second);
    int removed = 0;
    std::uintmax_t bytes = 0;
    for (const auto& [t, path] : cps) {
        const std::int64_t step = std::llround(t / dt);
        if (keep.count(path) || step % regular == 0) continue;
        std::error_code ec;
        const std::uintmax_t size = fs::file_size(path, ec);
        if (fs::remove(path, ec)) ++removed, bytes += ec ? 0 : size;
        fs::remove(fs::path(path).replace_extension(".xmf"), ec);  // its XDMF sidecar
    }
    if (removed > 0)
        log << "[info] " << reference.pressure_mpa << " MPa: deleted " << removed
            << " fork checkpoints no fork starts from (" << bytes / 1000000 << " MB)\n";
}

}  // namespace

Outcome run_campaign(const campaign::Spec& spec, const plan::Layout& layout, db::Store& store,
                     Farm& farm, std::ostream& log) {
    using clock = std::chrono::steady_clock;
    const auto start = clock::now();
    auto last_line = start - std::chrono::seconds(60);
    const bool tty = isatty(STDERR_FILENO) != 0;

    std::vector<PressureState> pressures;
    std::map<std::string, db::RunRow> rows;
    auto refresh = [&] {
        rows.clear();
        for (const auto& r : store.runs()) rows[r.id] = r;
    };
    refresh();
    for (size_t k = 0; k < spec.pressures_mpa.size(); ++k) {
        PressureState ps;
        ps.p = spec.pressures_mpa[k];
        ps.index = k;
        for (const auto& [id, r] : rows) {
            if (std::abs(r.pressure_mpa - ps.p) > 1e-9) continue;
            if (r.kind == "consolidate") ps.consolidate = id;
            if (r.kind == "reference") ps.reference = id;
        }
        pressures.push_back(ps);
    }

    std::set<std::string> in_flight;
    std::map<std::string, int> fork_attempts;
    std::set<std::string> fork_failed;
    Outcome out;

    auto submit = [&](json job, const std::string& key) {
        job["key"] = key;
        farm.submit(job);
        in_flight.insert(key);
        if (job.contains("run")) store.mark_running(job["run"]);
        log << "[info] start " << key << "\n";
    };

    // Absolute vibration times of a pressure, once its reference is done.
    auto vibration_times = [&](PressureState& ps) -> bool {
        if (!ps.t_prime.empty()) return true;
        const db::RunRow& ref = rows.at(ps.reference);
        const db::RunRow& con = rows.at(ps.consolidate);
        if (ref.state != "done") return false;
        const double t0 = store.time_end(con.id);
        const campaign::TimesRule& rule = spec.times[ps.index];
        if (!rule.listed.empty()) {
            for (double t : rule.listed) ps.t_prime.push_back(t0 + t);
        } else {
            const Series series = read_series(layout.absolute(ref.output));
            const double t_end = series.column("time").back();
            plan::PickRule pick{rule.count};
            if (std::abs(ps.p - spec.clock.pressure_mpa) < 1e-9) {
                // The clock advance's times: the reference's next slip past the extension's end,
                // within the horizon (the rule the runs are continued by, below).
                pick.before_slip = spec.clock.times;
                pick.lead_min = plan::run_end(spec, 0.0);
                pick.lead_max = pick.lead_min + spec.clock.horizon;
            }
            const plan::PickResult picked = plan::pick_vibration_times(
                series, t0 + rule.after, t_end - plan::window_end(spec, 0.0) - 0.01, pick);
            log << "[info] " << ps.p
                << " MPa: " << (picked.stick_slip ? "stick-slip" : "steady sliding") << " ("
                << picked.slips << " slips";
            if (pick.before_slip > 0)
                log << ", " << picked.before_slip << " of the times within " << spec.clock.horizon
                    << " t0 before a slip";
            log << "); vibration times:";
            for (double t : picked.times) log << " " << t;
            log << "\n";
            ps.t_prime = picked.times;
            if (static_cast<int>(ps.t_prime.size()) < rule.count)
                log << "[warn] " << ps.p << " MPa: only " << ps.t_prime.size() << " of "
                    << rule.count << " vibration times could be picked\n";
        }
        prune_fork_checkpoints(spec, layout, ref, ps.t_prime, log);
        // Record t' on the perturbed rows.
        for (auto& [id, r] : rows) {
            if (r.kind != "perturbed" || std::abs(r.pressure_mpa - ps.p) > 1e-9 ||
                !r.vibration_index)
                continue;
            if (*r.vibration_index < static_cast<int>(ps.t_prime.size())) {
                db::Statement s(store.connection(), "UPDATE runs SET t_prime = ? WHERE id = ?");
                s.bind_all({ps.t_prime[*r.vibration_index], id}).run();
            }
        }
        refresh();
        return true;
    };

    auto reference_series = [&](PressureState& ps) -> const Series& {
        if (!ps.reference_series)
            ps.reference_series = read_series(layout.absolute(rows.at(ps.reference).output));
        return *ps.reference_series;
    };

    auto fork_ready = [&](const PressureState& ps, int i) {
        const auto f = store.fork_point(ps.reference, i);
        return f && fs::exists(layout.absolute(f->checkpoint));
    };

    auto schedule = [&]() {
        for (PressureState& ps : pressures) {
            if (static_cast<int>(in_flight.size()) >= farm.slots()) return;
            // Copies: vibration_times() refreshes `rows`.
            const db::RunRow con = rows.at(ps.consolidate);
            const db::RunRow ref = rows.at(ps.reference);
            if (con.state == "pending" && !in_flight.count(con.id)) {
                submit({{"kind", "consolidate"},
                        {"run", con.id},
                        {"pressure", ps.p},
                        {"out", layout.run_file(con.id)}},
                       con.id);
                continue;
            }
            if (con.state != "done") continue;
            const double t0 = store.time_end(con.id);
            if (ref.state == "pending" && !in_flight.count(ref.id)) {
                std::string resume = layout.absolute(ref.checkpoint);
                if (!resume.empty() && !fs::exists(resume)) resume.clear();
                submit({{"kind", "reference"},
                        {"run", ref.id},
                        {"pressure", ps.p},
                        {"start", layout.absolute(con.output)},
                        {"resume", resume},
                        {"until", t0 + spec.shear.duration},
                        {"checkpoint_at", plan::fork_checkpoint_times(spec, t0)},
                        {"out", layout.run_file(ref.id)},
                        {"checkpoint_prefix", layout.checkpoint_prefix(ref.id)}},
                       ref.id);
                continue;
            }
            if (ref.state != "done" || !vibration_times(ps)) continue;
            for (int i = 0; i < static_cast<int>(ps.t_prime.size()); ++i) {
                if (static_cast<int>(in_flight.size()) >= farm.slots()) return;
                const std::string fkey =
                    "fork:" + ps.reference.substr(0, 16) + ":" + std::to_string(i);
                if (!fork_ready(ps, i)) {
                    if (in_flight.count(fkey) || fork_failed.count(fkey)) continue;
                    json cps = json::array();
                    for (const auto& [t, path] :
                         plan::reference_checkpoints(spec, layout, ps.reference))
                        cps.push_back({{"path", path.string()}, {"time", t}});
                    submit({{"kind", "fork"},
                            {"reference", ps.reference},
                            {"index", i},
                            {"pressure", ps.p},
                            {"start", layout.absolute(con.output)},
                            {"checkpoints", cps},
                            {"t_prime", ps.t_prime[i]},
                            {"fork_time", ps.t_prime[i] - spec.vibration.fork_lead},
                            {"out", layout.fork_file(ps.reference, i)}},
                           fkey);
                    continue;
                }
                const auto f = store.fork_point(ps.reference, i);
                const db::RunRow* control = nullptr;
                for (const auto& [id, r] : rows)
                    if (r.kind == "perturbed" && r.parent == ps.reference &&
                        r.vibration_index == i && is_control(r))
                        control = &r;
                for (const auto& [id, r] : rows) {
                    if (static_cast<int>(in_flight.size()) >= farm.slots()) return;
                    if (r.kind != "perturbed" || r.parent != ps.reference || r.vibration_index != i)
                        continue;
                    if (r.state != "pending" || in_flight.count(id)) continue;
                    // Every other run is measured against the control: it goes first.
                    if (!is_control(r) && (!control || control->state != "done")) continue;
                    json job = {
                        {"kind", "perturbed"},       {"run", id},
                        {"pressure", ps.p},          {"start", layout.absolute(f->checkpoint)},
                        {"amplitude", *r.amplitude}, {"twin", r.twin.value_or(0)},
                        {"t_prime", ps.t_prime[i]},  {"index", i},
                        {"out", layout.run_file(id)}};
                    if (continues_to_next_slip(r)) {
                        // Until `margin` after the reference's next slip (if it slips again).
                        const double t_slip = measure::next_slip(
                            reference_series(ps), plan::window_end(spec, ps.t_prime[i]));
                        const double end = plan::run_end(spec, ps.t_prime[i]);
                        if (std::isfinite(t_slip) && t_slip <= end + spec.clock.horizon)
                            job["until"] = std::max(end, t_slip + spec.clock.margin);
                    }
                    submit(job, id);
                }
            }
        }
    };

    auto handle = [&](const json& e) {
        const std::string key = e.value("key", "");
        const std::string event = e.value("event", "");
        const std::string kind = e.value("kind", "");
        if (event == "progress") {
            if (e.contains("job") && e["job"].contains("run"))
                store.set_progress(
                    e["job"]["run"],
                    {e.value("progress", 0.0), e.value("seconds", 0.0),
                     e.value("steps", std::int64_t{0}), e.value("particles", std::int64_t{0})},
                    e.contains("checkpoint") ? layout.relative(e["checkpoint"]) : "");
            return;
        }
        in_flight.erase(key);
        if (event == "interrupted") {
            // A worker stopped by its own signal stops the campaign too (else its job would
            // be started again at once).
            if (!stop_requested()) request_stop(SIGTERM);
            log << "[info] " << key << " stopped: " << e.value("error", "") << "\n";
            if (e.contains("run")) store.mark_pending(e.at("run"));
            refresh();
            return;
        }
        if (event == "failed") {
            const bool transient = e.value("transient", false);
            log << "[error] " << key << " failed: " << e.value("error", "") << "\n";
            if (kind == "fork") {
                if (!transient || ++fork_attempts[key] >= 2) fork_failed.insert(key);
                return;
            }
            const auto row = store.run(e.at("run"));
            store.mark_failed(e.at("run"), e.value("error", ""),
                              transient && row && row->attempts < 2);
            refresh();
            return;
        }
        if (kind == "fork") {
            db::ForkPoint f;
            f.reference_id = e.at("reference");
            f.vibration_index = e.at("index");
            f.t_prime = e.at("t_prime");
            f.fork_time = e.at("fork_time");
            f.checkpoint = layout.relative(e.at("out"));
            const Series ref = read_series(layout.absolute(rows.at(f.reference_id).output));
            const auto& t = ref.column("time");
            size_t best = 0;
            for (size_t k = 0; k < t.size(); ++k)
                if (std::abs(t[k] - f.t_prime) < std::abs(t[best] - f.t_prime)) best = k;
            f.mu = ref.column("mu")[best];
            f.shear_stress = ref.column("shear_stress")[best];
            store.set_fork_point(f);
            log << "[info] done " << key << "\n";
            return;
        }
        const std::string run = e.at("run");
        std::optional<db::Measures> m;
        if (kind == "perturbed") {
            const db::RunRow& row = rows.at(run);
            const double t_prime = e.at("t_prime");
            const Series pert = read_series(e.at("out"));
            Series control = pert;
            if (!is_control(row)) {
                for (const auto& [id, r] : rows)
                    if (r.kind == "perturbed" && r.parent == row.parent &&
                        r.vibration_index == row.vibration_index && is_control(r))
                        control = read_series(layout.absolute(r.output));
            }
            m = measure::compare(pert, control, plan::window_begin(spec, t_prime),
                                 plan::window_end(spec, t_prime), row.pressure_mpa * 150.0,
                                 plan::run_end(spec, t_prime), 1.0 / spec.vibration.frequency);
            if (continues_to_next_slip(row)) {
                PressureState* ps = nullptr;
                for (auto& q : pressures)
                    if (q.reference == *row.parent) ps = &q;
                // After W: during it mu swings with the vibration itself (reversibly).
                const double from = plan::window_end(spec, t_prime);
                m->next_slip = measure::next_slip(pert, from);
                if (ps) m->ref_next_slip = measure::next_slip(reference_series(*ps), from);
                m->clock_advance = m->ref_next_slip - m->next_slip;
            }
        }
        json prov = e.value("provenance", json::object());
        prov["time_end"] = e.value("time_end", NAN);
        store.mark_done(run, layout.relative(e.at("out")), e.value("seconds", 0.0),
                        e.value("steps", 0), e.value("particles", 0), prov, m);
        log << "[info] done " << key << " (" << e.value("seconds", 0.0) << " s)";
        if (m)
            log << " friction drop " << m->friction_drop << ", energy release "
                << m->energy_release;
        log << "\n";
        refresh();
    };

    auto status_line = [&](bool force) {
        const auto now = clock::now();
        if (!force && now - last_line < std::chrono::seconds(tty ? 1 : 10)) return;
        last_line = now;
        std::map<std::string, int> by_state;
        for (const auto& [id, r] : rows) ++by_state[r.state];
        const double total = static_cast<double>(rows.size());
        const double done = by_state["done"];
        const double elapsed = std::chrono::duration<double>(now - start).count();
        char line[256];
        std::snprintf(line, sizeof line,
                      "[progress] %d/%d runs done, %d running, %d failed, %.0f s",
                      static_cast<int>(done), static_cast<int>(total),
                      static_cast<int>(in_flight.size()), by_state["failed"], elapsed);
        log << line << "\n";
        log.flush();
    };

    bool interrupted = false;
    while (true) {
        if (!stop_requested()) {
            schedule();
        } else if (!interrupted) {  // a stop signal: the runs in flight stop between steps
            interrupted = true;
            log << "[info] stopping: " << in_flight.size() << " run(s) in flight\n";
            farm.interrupt();
        }
        if (in_flight.empty()) break;
        for (const json& e : farm.events(1.0)) handle(e);
        status_line(false);
    }
    refresh();
    status_line(true);

    const double dt = spec.scene.value("run", json::object()).value("dt", 1.5e-5);
    for (const auto& [id, r] : rows) {
        if (r.state == "done")
            ++out.done;
        else if (r.state == "failed")
            ++out.failed;
        else
            ++out.blocked;
        if (r.state != "done") continue;
        double steps = static_cast<double>(r.steps);  // the last attempt's
        if (r.kind == "reference" && r.parent) {      // resumed: its whole shear
            const double span = store.time_end(r.id) - store.time_end(*r.parent);
            if (span > 0) steps = std::round(span / dt);
        }
        out.particle_steps += steps * r.particles;
        if (r.kind != "perturbed")  // the naive campaign needs these too
            out.naive_particle_steps += steps * r.particles;
        if (r.kind == "perturbed" && r.t_prime) {
            // naive: shear from the consolidated state to the end of the window
            const PressureState* ps = nullptr;
            for (const auto& q : pressures)
                if (q.reference == r.parent) ps = &q;
            const double t0 = ps ? store.time_end(ps->consolidate) : 0;
            out.naive_particle_steps += (plan::run_end(spec, *r.t_prime) - t0) / dt * r.particles;
        }
    }
    // Fork catch-up from the nearest reference checkpoint.
    for (const auto& ps : pressures)
        for (size_t i = 0; i < ps.t_prime.size(); ++i) {
            const double lead =
                std::fmod(ps.t_prime[i] - spec.vibration.fork_lead - store.time_end(ps.consolidate),
                          plan::checkpoint_spacing(spec));
            out.particle_steps += lead / dt * rows.at(ps.reference).particles;
        }
    return out;
}

}  // namespace gouge::farm
