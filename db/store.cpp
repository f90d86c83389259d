#include "store.hpp"

#include "core/errors.hpp"
#include "migrations.hpp"

#include <cmath>
#include <ctime>
#include <iomanip>
#include <sstream>

namespace gouge::db {

namespace {

double now() {
    return static_cast<double>(std::time(nullptr));
}

Value opt(const std::optional<double>& v) {
    return v ? Value(*v) : Value(nullptr);
}
Value opt(const std::optional<int>& v) {
    return v ? Value(static_cast<std::int64_t>(*v)) : Value(nullptr);
}
Value opt(const std::optional<std::string>& v) {
    return v ? Value(*v) : Value(nullptr);
}
}  // namespace

Value finite(double v) {  // NULL for "not measured"
    return std::isfinite(v) ? Value(v) : Value(nullptr);
}

Table collect(Statement& s) {
    Table t;
    for (int c = 0; c < s.columns(); ++c) t.columns.push_back(s.name(c));
    while (s.step()) {
        std::vector<Value> row;
        for (int c = 0; c < s.columns(); ++c) row.push_back(s.value(c));
        t.rows.push_back(std::move(row));
    }
    return t;
}

Store::Store(const std::string& path, bool read_only) : c_(path, read_only) {
    if (!read_only) {
        migrate();
        return;
    }
    // A reader cannot migrate: an older or half-made database is named as such, not met with
    // the SQL error of its first query.
    const int have = schema_version(), latest = static_cast<int>(migrations().size());
    if (have == 0)
        throw ConfigError(path + ": holds no campaign tables (its creation did not finish): " +
                          "`campaign run FILE --workdir DIR` sets the folder up again");
    if (have < latest)
        throw ConfigError(path + ": database schema version " + std::to_string(have) + ", this " +
                          "gouge reads " + std::to_string(latest) + ": `campaign resume DIR` " +
                          "(or run) migrates it");
}

int schema_version(Connection& c) {
    Statement has(c, "SELECT count(*) FROM sqlite_master WHERE name = 'schema_version'");
    has.step();
    if (has.integer(0) == 0) return 0;
    Statement v(c, "SELECT max(version) FROM schema_version");
    v.step();
    return static_cast<int>(v.integer(0));
}

int Store::schema_version() {
    return db::schema_version(c_);
}

void Store::migrate() {
    const int have = schema_version();
    const int latest = static_cast<int>(migrations().size());
    if (have > latest)
        throw ConfigError(c_.path() + ": database schema version " + std::to_string(have) +
                          " is newer than this gouge (" + std::to_string(latest) + ")");
    for (int k = have; k < latest; ++k) {
        Transaction t(c_);
        c_.exec(migrations()[k]);
        if (k > 0) {
            Statement s(c_, "UPDATE schema_version SET version = ?");
            s.bind(1, static_cast<std::int64_t>(k + 1)).run();
        }
        t.commit();
    }
}

int Store::ensure_campaign(const std::string& name, const std::string& file,
                           const std::string& hash, const std::string& spec_json) {
    Statement find(c_, "SELECT id FROM campaigns WHERE spec_hash = ?");
    find.bind(1, hash);
    if (find.step()) return static_cast<int>(find.integer(0));
    Statement ins(c_, "INSERT INTO campaigns (name, file, spec_hash, spec_json, created) "
                      "VALUES (?, ?, ?, ?, ?)");
    ins.bind_all({name, file, hash, spec_json, now()}).run();
    return static_cast<int>(sqlite3_last_insert_rowid(c_.handle()));
}

std::optional<std::string> Store::campaign_hash() {
    Statement s(c_, "SELECT spec_hash FROM campaigns ORDER BY id LIMIT 1");
    if (s.step()) return s.text(0);
    return std::nullopt;
}

void Store::add_run(int campaign_id, const RunRow& r) {
    Statement s(c_, "INSERT OR IGNORE INTO runs (id, campaign_id, kind, pressure_mpa, "
                    "vibration_index, t_prime, amplitude, parent, params_json, twin, velocity) "
                    "VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)");
    s.bind_all({r.id, static_cast<std::int64_t>(campaign_id), r.kind, r.pressure_mpa,
                opt(r.vibration_index), opt(r.t_prime), opt(r.amplitude), opt(r.parent),
                r.params_json, opt(r.twin), opt(r.velocity)})
        .run();
    if (r.velocity) {  // a row of an older schema whose parameters did not name the speed
        Statement v(c_, "UPDATE runs SET velocity = ? WHERE id = ? AND velocity IS NULL");
        v.bind_all({*r.velocity, r.id}).run();
    }
}

namespace {
RunRow read_run(Statement& s) {
    RunRow r;
    r.id = s.text(0);
    r.kind = s.text(1);
    r.pressure_mpa = s.real(2);
    if (!s.is_null(3)) r.vibration_index = static_cast<int>(s.integer(3));
    if (!s.is_null(4)) r.t_prime = s.real(4);
    if (!s.is_null(5)) r.amplitude = s.real(5);
    if (!s.is_null(6)) r.parent = s.text(6);
    r.state = s.text(7);
    r.attempts = static_cast<int>(s.integer(8));
    r.error = s.text(9);
    r.output = s.text(10);
    r.checkpoint = s.text(11);
    r.progress = s.real(12);
    r.seconds = s.real(13);
    r.steps = s.integer(14);
    r.particles = s.integer(15);
    r.params_json = s.text(16);
    if (!s.is_null(17)) r.twin = static_cast<int>(s.integer(17));
    if (!s.is_null(18)) r.velocity = s.real(18);
    return r;
}
const char* run_columns =
    "SELECT id, kind, pressure_mpa, vibration_index, t_prime, amplitude, parent, state, attempts, "
    "error, output, checkpoint, progress, seconds, steps, particles, params_json, twin, velocity "
    "FROM runs ";
}  // namespace

std::vector<RunRow> Store::runs() {
    Statement s(c_, std::string(run_columns) +
                        "ORDER BY pressure_mpa, kind, vibration_index, amplitude, id");
    std::vector<RunRow> out;
    while (s.step()) out.push_back(read_run(s));
    return out;
}

std::optional<RunRow> Store::run(const std::string& id) {
    Statement s(c_, std::string(run_columns) + "WHERE id = ?");
    s.bind(1, id);
    if (s.step()) return read_run(s);
    return std::nullopt;
}

double Store::time_end(const std::string& id) {
    Statement s(c_, "SELECT provenance_json FROM runs WHERE id = ?");
    s.bind(1, id);
    if (!s.step() || s.is_null(0)) return NAN;
    const nlohmann::json p = nlohmann::json::parse(s.text(0), nullptr, false);
    return p.is_object() ? p.value("time_end", NAN) : NAN;
}

void Store::mark_running(const std::string& id) {
    Statement s(c_, "UPDATE runs SET state = 'running', attempts = attempts + 1, started = ?, "
                    "progress = 0, seconds = 0, steps = 0, error = NULL WHERE id = ?");
    s.bind_all({now(), id}).run();
}

void Store::set_progress(const std::string& id, const Progress& progress,
                         const std::string& checkpoint) {
    Statement s(c_, checkpoint.empty()
                        ? "UPDATE runs SET progress = ?1, seconds = ?4, steps = ?5, particles = ?6 "
                          "WHERE id = ?3"
                        : "UPDATE runs SET progress = ?1, checkpoint = ?2, seconds = ?4, "
                          "steps = ?5, particles = ?6 WHERE id = ?3");
    s.bind(1, progress.fraction);
    if (!checkpoint.empty()) s.bind(2, checkpoint);
    s.bind(3, id);
    s.bind(4, progress.seconds);
    s.bind(5, progress.steps);
    s.bind(6, progress.particles);
    s.run();
}

void Store::mark_done(const std::string& id, const std::string& output, double seconds,
                      std::int64_t steps, std::int64_t particles, const nlohmann::json& prov,
                      const std::optional<Measures>& m, const std::optional<Regime>& regime) {
    Transaction t(c_);
    if (regime) set_regime(*regime);
    if (m) {
        Statement s(c_, "INSERT OR REPLACE INTO measures (run_id, window_begin, window_end, "
                        "mu_start, friction_drop, friction_drop_start, stress_drop, "
                        "energy_release, energy_integral, rs_peak, rs_final, rs_ref_peak, "
                        "extension_end, friction_drop_cycle, friction_deficit, "
                        "energy_release_after, rs_excess_peak, rs_excess_end, next_slip, "
                        "ref_next_slip, clock_advance) "
                        "VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)");
        s.bind_all({id,
                    m->window_begin,
                    m->window_end,
                    m->mu_start,
                    m->friction_drop,
                    m->friction_drop_start,
                    m->stress_drop,
                    m->energy_release,
                    m->energy_integral,
                    m->rs_peak,
                    m->rs_final,
                    m->rs_ref_peak,
                    finite(m->extension_end),
                    finite(m->friction_drop_cycle),
                    finite(m->friction_deficit),
                    finite(m->energy_release_after),
                    finite(m->rs_excess_peak),
                    finite(m->rs_excess_end),
                    finite(m->next_slip),
                    finite(m->ref_next_slip),
                    finite(m->clock_advance)})
            .run();
    }
    Statement s(c_, "UPDATE runs SET state = 'done', output = ?, seconds = ?, steps = ?, "
                    "particles = ?, provenance_json = ?, finished = ?, progress = 1, error = NULL "
                    "WHERE id = ?");
    s.bind_all({output, seconds, steps, particles, prov.dump(), now(), id}).run();
    t.commit();
}

void Store::set_regime(const Regime& g) {
    Statement s(c_, "INSERT OR REPLACE INTO regimes (reference_id, drive_distance, window_begin, "
                    "window_end, slips, slip_rate, slip_rate_se, k_jump, k_jump_log_se, mu_p5, "
                    "mu_p50, mu_p95, mu_spread_se, sigma_p5_mpa, sigma_p95_mpa, class, "
                    "borderline, borderline_rules) "
                    "VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)");
    s.bind_all({g.reference_id, g.drive_distance, g.window_begin, g.window_end,
                static_cast<std::int64_t>(g.slips), g.slip_rate, g.slip_rate_se, finite(g.k_jump),
                finite(g.k_jump_log_se), g.mu_p5, g.mu_p50, g.mu_p95, g.mu_spread_se,
                g.sigma_p5_mpa, g.sigma_p95_mpa, g.regime_class,
                static_cast<std::int64_t>(g.borderline ? 1 : 0),
                g.borderline_rules.empty() ? Value(nullptr) : Value(g.borderline_rules)})
        .run();
}

std::vector<std::string> Store::references_with_regime() {
    Statement s(c_, "SELECT reference_id FROM regimes ORDER BY reference_id");
    std::vector<std::string> out;
    while (s.step()) out.push_back(s.text(0));
    return out;
}

void Store::mark_failed(const std::string& id, const std::string& error, bool retry) {
    Statement s(c_, "UPDATE runs SET state = ?, error = ? WHERE id = ?");
    s.bind_all({std::string(retry ? "pending" : "failed"), error, id}).run();
}

void Store::mark_pending(const std::string& id) {
    Statement s(c_, "UPDATE runs SET state = 'pending', progress = 0 WHERE id = ?");
    s.bind(1, id).run();
}

void Store::reset_interrupted() {
    c_.exec("UPDATE runs SET state = 'pending' WHERE state = 'running'");
}

int Store::retry_failed() {
    Statement count(c_, "SELECT count(*) FROM runs WHERE state = 'failed'");
    const int n = count.step() ? static_cast<int>(count.integer(0)) : 0;
    if (n > 0) c_.exec("UPDATE runs SET state = 'pending', attempts = 0 WHERE state = 'failed'");
    return n;
}

void Store::set_checkpoint(const std::string& id, const std::string& checkpoint) {
    Statement s(c_, "UPDATE runs SET checkpoint = ? WHERE id = ?");
    if (!checkpoint.empty()) s.bind(1, checkpoint);
    s.bind(2, id).run();
}

void Store::set_t_prime(const std::string& id, double t_prime) {
    Statement s(c_, "UPDATE runs SET t_prime = ? WHERE id = ?");
    s.bind_all({t_prime, id}).run();
}

void Store::set_fork_point(const ForkPoint& f) {
    Statement s(c_, "INSERT OR REPLACE INTO fork_points (reference_id, vibration_index, t_prime, "
                    "fork_time, checkpoint, mu, shear_stress) VALUES (?, ?, ?, ?, ?, ?, ?)");
    s.bind_all({f.reference_id, static_cast<std::int64_t>(f.vibration_index), f.t_prime,
                f.fork_time, f.checkpoint, f.mu, f.shear_stress})
        .run();
}

std::optional<ForkPoint> Store::fork_point(const std::string& reference_id, int index) {
    Statement s(c_, "SELECT t_prime, fork_time, checkpoint, mu, shear_stress FROM fork_points "
                    "WHERE reference_id = ? AND vibration_index = ?");
    s.bind_all({reference_id, static_cast<std::int64_t>(index)});
    if (!s.step()) return std::nullopt;
    return ForkPoint{reference_id, index, s.real(0), s.real(1), s.real(3), s.real(4), s.text(2)};
}

std::vector<ForkPoint> Store::fork_points() {
    Statement s(c_, "SELECT reference_id, vibration_index, t_prime, fork_time, checkpoint, mu, "
                    "shear_stress FROM fork_points ORDER BY reference_id, vibration_index");
    std::vector<ForkPoint> out;
    while (s.step())
        out.push_back(ForkPoint{s.text(0), static_cast<int>(s.integer(1)), s.real(2), s.real(3),
                                s.real(5), s.real(6), s.text(4)});
    return out;
}

void Store::drop_fork_point(const std::string& reference_id, int index) {
    Statement s(c_, "DELETE FROM fork_points WHERE reference_id = ? AND vibration_index = ?");
    s.bind_all({reference_id, static_cast<std::int64_t>(index)}).run();
}

namespace {
// Columns of the perturbed runs (r), their measures (m) and their fork points (f: the reference's
// shear stress and mu at t'), by pressure, time, amplitude, twin; `where` narrows the runs.
Table perturbed_with_fork_points(Connection& c, const std::string& columns,
                                 const std::string& where, std::optional<double> pressure) {
    Statement s(c, "SELECT " + columns +
                       " FROM runs r JOIN measures m ON m.run_id = r.id "
                       "LEFT JOIN fork_points f ON f.reference_id = r.parent "
                       "AND f.vibration_index = r.vibration_index "
                       "WHERE r.kind = 'perturbed' " +
                       where +
                       " AND (?1 IS NULL OR abs(r.pressure_mpa - ?1) < 1e-9) "
                       "ORDER BY r.pressure_mpa, r.vibration_index, r.amplitude, r.twin");
    s.bind(1, pressure ? Value(*pressure) : Value(nullptr));
    return collect(s);
}
}  // namespace

Table query_friction_drops(Connection& c, std::optional<double> pressure) {
    return perturbed_with_fork_points(
        c,
        "r.pressure_mpa, r.vibration_index, r.t_prime, f.shear_stress, f.mu, r.amplitude, "
        "m.friction_drop, m.friction_drop_start, m.stress_drop, m.energy_release, m.rs_peak, "
        "r.twin, m.friction_drop_cycle, m.friction_deficit, m.energy_release_after, "
        "m.rs_excess_peak, m.rs_excess_end",
        "", pressure);
}

namespace {
// Columns of the perturbed runs (r) and their measures (m), by pressure, time, amplitude, twin.
Table perturbed_measures(Connection& c, const std::string& columns,
                         std::optional<double> pressure) {
    Statement s(c, "SELECT " + columns +
                       " FROM runs r JOIN measures m ON m.run_id = r.id WHERE r.kind = 'perturbed' "
                       "AND (?1 IS NULL OR abs(r.pressure_mpa - ?1) < 1e-9) "
                       "ORDER BY r.pressure_mpa, r.vibration_index, r.amplitude, r.twin");
    s.bind(1, pressure ? Value(*pressure) : Value(nullptr));
    return collect(s);
}
}  // namespace

Table query_energies(Connection& c, std::optional<double> pressure) {
    return perturbed_measures(c,
                              "r.pressure_mpa, r.vibration_index, r.t_prime, r.amplitude, "
                              "m.energy_release, m.energy_integral, m.stress_drop, m.rs_peak, "
                              "m.rs_final",
                              pressure);
}

Table query_weakening(Connection& c, std::optional<double> pressure) {
    return perturbed_measures(c,
                              "r.pressure_mpa, r.vibration_index, r.t_prime, r.amplitude, r.twin, "
                              "m.friction_deficit, m.energy_release",
                              pressure);
}

Table query_clock_advance(Connection& c, std::optional<double> pressure) {
    return perturbed_with_fork_points(c,
                                      "r.pressure_mpa, r.vibration_index, r.t_prime, "
                                      "f.shear_stress, r.amplitude, r.twin, m.next_slip, "
                                      "m.ref_next_slip, m.clock_advance",
                                      "AND r.params_json LIKE '%\"clock_advance\"%'", pressure);
}

Table query_regimes(Connection& c, std::optional<double> pressure) {
    Statement s(c, "SELECT r.pressure_mpa, r.velocity, g.drive_distance, g.slips, g.slip_rate, "
                   "g.slip_rate_se, g.k_jump, g.k_jump_log_se, g.mu_p5, g.mu_p50, g.mu_p95, "
                   "g.mu_spread_se, g.sigma_p5_mpa, g.sigma_p95_mpa, g.class, g.borderline, "
                   "g.borderline_rules, substr(r.id, 1, 12) AS reference "
                   "FROM regimes g JOIN runs r ON r.id = g.reference_id "
                   "WHERE (?1 IS NULL OR abs(r.pressure_mpa - ?1) < 1e-9) "
                   "ORDER BY r.pressure_mpa, r.velocity");
    s.bind(1, pressure ? Value(*pressure) : Value(nullptr));
    return collect(s);
}

Table query_runs(Connection& c) {
    Statement s(c, "SELECT substr(id, 1, 12) AS id, kind, pressure_mpa, vibration_index, "
                   "t_prime, amplitude, state, attempts, round(progress, 3) AS progress, "
                   "round(seconds, 1) AS seconds, steps, error FROM runs "
                   "ORDER BY pressure_mpa, kind, vibration_index, amplitude");
    return collect(s);
}

Table query_sql(Connection& c, const std::string& sql) {
    Statement s(c, sql);
    return collect(s);
}

namespace {
std::string cell(const Value& v, bool quote_strings) {
    if (std::holds_alternative<std::nullptr_t>(v)) return quote_strings ? "null" : "";
    if (auto* n = std::get_if<std::int64_t>(&v)) return std::to_string(*n);
    if (auto* d = std::get_if<double>(&v)) {
        std::ostringstream o;
        o << std::setprecision(6) << *d;
        return o.str();
    }
    const std::string& s = std::get<std::string>(v);
    return quote_strings ? nlohmann::json(s).dump() : s;
}
}  // namespace

std::string format_table(const Table& t, const std::string& format) {
    std::ostringstream out;
    if (format == "json") {
        nlohmann::json rows = nlohmann::json::array();
        for (const auto& r : t.rows) {
            nlohmann::json o = nlohmann::json::object();
            for (size_t c = 0; c < t.columns.size(); ++c) {
                const Value& v = r[c];
                if (std::holds_alternative<std::nullptr_t>(v))
                    o[t.columns[c]] = nullptr;
                else if (auto* n = std::get_if<std::int64_t>(&v))
                    o[t.columns[c]] = *n;
                else if (auto* d = std::get_if<double>(&v))
                    o[t.columns[c]] = *d;
                else
                    o[t.columns[c]] = std::get<std::string>(v);
            }
            rows.push_back(o);
        }
        out << rows.dump(1) << "\n";
    } else if (format == "csv") {
        for (size_t c = 0; c < t.columns.size(); ++c) out << (c ? "," : "") << t.columns[c];
        out << "\n";
        for (const auto& r : t.rows) {
            for (size_t c = 0; c < r.size(); ++c) {
                std::string s = cell(r[c], false);
                if (s.find_first_of(",\"\n") != std::string::npos) s = nlohmann::json(s).dump();
                out << (c ? "," : "") << s;
            }
            out << "\n";
        }
    } else {
        std::vector<size_t> width(t.columns.size());
        for (size_t c = 0; c < t.columns.size(); ++c) width[c] = t.columns[c].size();
        for (const auto& r : t.rows)
            for (size_t c = 0; c < r.size(); ++c)
                width[c] = std::max(width[c], cell(r[c], false).size());
        for (size_t c = 0; c < t.columns.size(); ++c)
            out << (c ? "  " : "") << std::setw(static_cast<int>(width[c])) << t.columns[c];
        out << "\n";
        for (const auto& r : t.rows) {
            for (size_t c = 0; c < r.size(); ++c)
                out << (c ? "  " : "") << std::setw(static_cast<int>(width[c]))
                    << cell(r[c], false);
            out << "\n";
        }
        out << "(" << t.rows.size() << " rows)\n";
    }
    return out.str();
}

}  // namespace gouge::db
