#pragma once
// The campaign's results store (SQLite, WAL). One writer: only the campaign's scheduler opens it
// read-write. Every statement of the application lives here; definitions in
// docs/reference/database.md.

#include "sqlite.hpp"

#include <nlohmann/json.hpp>

#include <cmath>
#include <optional>
#include <string>
#include <vector>

namespace gouge::db {

struct RunRow {
    std::string id, kind;
    double pressure_mpa = 0;
    std::optional<int> vibration_index;
    std::optional<double> t_prime, amplitude;
    std::optional<std::string> parent;
    std::optional<int> twin;         // perturbed, amplitude 0: the k-th twin of the control (1..)
    std::optional<double> velocity;  // reference: its driving speed V (schema 4)
    std::string state = "pending";
    int attempts = 0;
    std::string error, output, checkpoint;
    double progress = 0, seconds = 0;
    std::int64_t steps = 0, particles = 0;
    std::string params_json;
};

struct Progress {
    double fraction = 0, seconds = 0;
    std::int64_t steps = 0, particles = 0;
};

struct Measures {
    double window_begin = 0, window_end = 0, mu_start = 0;
    double friction_drop = 0, friction_drop_start = 0, stress_drop = 0;
    double energy_release = 0, energy_integral = 0;
    double rs_peak = 0, rs_final = 0, rs_ref_peak = 0;
    // Measures of weakening (schema 2; docs/reference/database.md): NaN is stored as NULL.
    double extension_end = NAN;         // the run's end: W's end + the extension
    double friction_drop_cycle = NAN;   // max over W of the 3-period mean of mu_ref - mu_pert
    double friction_deficit = NAN;      // mean of mu_ref - mu_pert over the extension
    double energy_release_after = NAN;  // the paper's E summed over the extension
    double rs_excess_peak = NAN;        // max over W + extension of R_s,pert - R_s,ref
    double rs_excess_end = NAN;         // mean of R_s,pert - R_s,ref over the extension
    // The clock advance (schema 3): runs continued until the reference's next slip.
    double next_slip = NAN;      // start of this run's first slip after W (W's end on)
    double ref_next_slip = NAN;  // the same in the reference
    double clock_advance = NAN;  // ref_next_slip - next_slip
};

// The regime of a finished reference (schema 4; orchestrator/measure/regime_class.hpp). NaN is
// stored as NULL.
struct Regime {
    std::string reference_id;
    double drive_distance = 0, window_begin = 0, window_end = 0;
    int slips = 0;
    double slip_rate = 0, slip_rate_se = 0;
    double k_jump = NAN, k_jump_log_se = NAN;
    double mu_p5 = 0, mu_p50 = 0, mu_p95 = 0, mu_spread_se = 0;
    double sigma_p5_mpa = 0, sigma_p95_mpa = 0;
    std::string regime_class;  // stick-slip, steady sliding, transitional
    bool borderline = false;
    std::string borderline_rules;
};

struct ForkPoint {
    std::string reference_id;
    int vibration_index = 0;
    double t_prime = 0, fork_time = 0, mu = 0, shear_stress = 0;
    std::string checkpoint;
};

// The schema version of an open database (0: no campaign tables).
int schema_version(Connection& c);

class Store {
public:
    // Opens (creating and migrating if needed) DIR/campaign.db.
    explicit Store(const std::string& path, bool read_only = false);
    int schema_version();
    Connection& connection() { return c_; }

    int ensure_campaign(const std::string& name, const std::string& file, const std::string& hash,
                        const std::string& spec_json);
    std::optional<std::string> campaign_hash();
    // Inserts the run if it is new; an existing row is left as it is (resume).
    void add_run(int campaign_id, const RunRow& r);
    std::vector<RunRow> runs();
    std::optional<RunRow> run(const std::string& id);
    // The simulated time a finished run ended at (from its provenance), or NaN.
    double time_end(const std::string& id);

    void mark_running(const std::string& id);
    // A running attempt's progress (0..1), and its steps and wall seconds so far and particle
    // count (the rate `campaign status` reports), with its latest checkpoint when it made one.
    void set_progress(const std::string& id, const Progress& progress,
                      const std::string& checkpoint);
    // Marks done; with measures (a perturbed run) or a regime (a reference), in one transaction.
    void mark_done(const std::string& id, const std::string& output, double seconds,
                   std::int64_t steps, std::int64_t particles, const nlohmann::json& provenance,
                   const std::optional<Measures>& m,
                   const std::optional<Regime>& regime = std::nullopt);
    // The regime of a reference done before it was recorded (a folder of an older schema).
    void set_regime(const Regime& regime);
    // The references that have a regime row.
    std::vector<std::string> references_with_regime();
    void mark_failed(const std::string& id, const std::string& error, bool retry);
    void mark_pending(const std::string& id);  // stopped by a signal: to be run again
    void reset_interrupted();  // 'running' rows of a dead process go back to 'pending'
    // 'failed' rows go back to 'pending' with a fresh count of attempts (a new run or resume
    // retries them: the disk may have been freed); returns how many.
    int retry_failed();

    // The checkpoint a pending run resumes from; empty: none (it starts from its input).
    void set_checkpoint(const std::string& id, const std::string& checkpoint);
    // The vibration time of a perturbed run, once its pressure's times are known.
    void set_t_prime(const std::string& id, double t_prime);

    void set_fork_point(const ForkPoint& f);
    std::optional<ForkPoint> fork_point(const std::string& reference_id, int index);
    std::vector<ForkPoint> fork_points();
    void drop_fork_point(const std::string& reference_id, int index);  // made again when needed

private:
    void migrate();
    Connection c_;
};

// Query results as a table of columns and string cells, for printing.
struct Table {
    std::vector<std::string> columns;
    std::vector<std::vector<Value>> rows;
};

// For the statements of store.cpp and readings.cpp: a statement's rows as a Table, and a value
// that is NULL when it was not measured (not finite).
Table collect(Statement& s);
Value finite(double v);

Table query_friction_drops(Connection& c, std::optional<double> pressure);
Table query_energies(Connection& c, std::optional<double> pressure);
// Per perturbed run: pressure_mpa, vibration_index, t_prime, amplitude, twin, friction_deficit,
// energy_release (what the thresholds of orchestrator/measure/thresholds read).
Table query_weakening(Connection& c, std::optional<double> pressure);
// Per run continued until the next slip (clock_advance): pressure, time, shear stress, amplitude,
// twin, next_slip, ref_next_slip, clock_advance.
Table query_clock_advance(Connection& c, std::optional<double> pressure);
// Per reference with a regime: pressure, velocity, drive distance, slips, slip rate and its error,
// K jump, mu p5/p50/p95, sigma_n p5/p95, class, borderline (docs/regime-map/README.md).
Table query_regimes(Connection& c, std::optional<double> pressure);
Table query_runs(Connection& c);
Table query_sql(Connection& c, const std::string& sql);

std::string format_table(const Table& t, const std::string& format);  // table | csv | json

}  // namespace gouge::db
