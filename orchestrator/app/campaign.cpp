// campaign: run, resume, inspect and query a study. Thin: parse arguments, call the library, map
// errors to exit codes (0 ok, 1 run failed, 2 bad input).

#include "app/campaign_folder.hpp"
#include "app/readings_command.hpp"
#include "app/report_command.hpp"
#include "campaign/spec.hpp"
#include "core/errors.hpp"
#include "core/stop.hpp"
#include "db/migrations.hpp"
#include "db/store.hpp"
#include "domain/mpi_session.hpp"
#include "engine/skin_option.hpp"
#include "farm/farm.hpp"
#include "farm/mpi_farm.hpp"
#include "farm/scheduler.hpp"
#include "farm/verify.hpp"
#include "io/drive_reader.hpp"
#include "io/run_file.hpp"
#include "measure/compare.hpp"
#include "measure/thresholds.hpp"
#include "plan/plan.hpp"
#include "plan/preflight.hpp"
#include "plan/remaining.hpp"

#include <CLI/CLI.hpp>

#include <algorithm>
#include <cstdlib>
#include <fcntl.h>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sys/file.h>
#include <thread>
#include <unistd.h>

#ifndef GOUGE_SOURCE_DIR
#define GOUGE_SOURCE_DIR "."
#endif

using namespace gouge;
namespace fs = std::filesystem;

namespace {

// Held for the life of the process: a second `campaign run` on the same folder is refused.
int lock_folder(const plan::Layout& layout) {
    const int fd = ::open(layout.lock().c_str(), O_RDWR | O_CREAT, 0644);
    if (fd < 0) throw IoError(layout.lock() + ": cannot create the lock file");
    if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
        std::ifstream in(layout.lock());
        std::string pid;
        std::getline(in, pid);
        ::close(fd);
        throw ConfigError(layout.dir + ": this campaign is being run by another process" +
                          (pid.empty() ? "" : " (pid " + pid + ")") +
                          "; wait for it, or stop it first");
    }
    const std::string pid = std::to_string(getpid()) + "\n";
    if (ftruncate(fd, 0) != 0 || write(fd, pid.data(), pid.size()) < 0) {
    }
    return fd;
}

// Whether a `campaign run` holds the folder now (its lock is taken).
bool folder_in_use(const plan::Layout& layout) {
    const int fd = ::open(layout.lock().c_str(), O_RDONLY);
    if (fd < 0) return false;
    const bool busy = ::flock(fd, LOCK_SH | LOCK_NB) != 0;
    ::close(fd);
    return busy;
}

// How `run` and `resume` use this machine; none of it is part of the campaign.
struct MachineOptions {
    int jobs = 0, threads = 0;
    int ranks_per_run = 1;  // under mpirun: the ranks each run is spread over
    double skin = 0;        // > 0: the pair list's skin of every stage (campaign::Spec::skin)
};

// The campaign folder made ready for the scheduler, which alone holds it (its lock, for the life
// of the process): the spec written, its runs in the database, finished stages verified.
std::unique_ptr<db::Store> open_folder(const campaign::Spec& spec, const std::string& file,
                                       const plan::Layout& layout, int ranks_per_run) {
    // A scene the first run would refuse is bad input now, before the folder is set up.
    plan::check_scenes_load(spec, std::cerr, ranks_per_run);
    fs::create_directories(layout.dir);
    (void)lock_folder(layout);
    const std::string hash = canonical_hash(spec.canonical);
    auto store = std::make_unique<db::Store>(layout.db());
    if (const auto existing = store->campaign_hash(); existing && *existing != hash)
        throw ConfigError(file + ": " + layout.dir + " holds a different campaign (hash " +
                          *existing + ", this file " + hash +
                          "); use another --workdir or the original file");
    {
        std::ofstream out(layout.spec() + ".tmp");
        out << spec.canonical.dump(1) << "\n";
        out.close();
        fs::rename(layout.spec() + ".tmp", layout.spec());
    }
    const int id =
        store->ensure_campaign(spec.name, fs::absolute(file).string(), hash, spec.canonical.dump());
    store->reset_interrupted();
    if (const int failed = store->retry_failed(); failed > 0)
        std::cerr << "[info] retrying " << failed << " run(s) that failed before\n";
    for (const auto& row : plan::plan_runs(spec)) store->add_run(id, row);
    farm::verify_finished_stages(spec, layout, *store, std::cerr);
    return store;
}

// One run per core, one thread each by default (side by side beats two threads on one run).
std::unique_ptr<farm::Farm> local_farm(const campaign::Spec& spec, MachineOptions m) {
    const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
    const int jobs = m.jobs > 0 ? m.jobs : m.threads > 0 ? std::max(1, cores / m.threads) : cores;
    const int per = m.threads > 0 ? m.threads : std::max(1, cores / jobs);
    return farm::local_farm(spec, jobs, per);
}

// Runs the campaign on the farm and says how it ended; the exit code.
int conduct(const campaign::Spec& spec, const plan::Layout& layout, db::Store& store,
            farm::Farm& f) {
    std::cerr << "[info] campaign " << spec.name << " in " << layout.dir << " (" << f.describe()
              << ")\n";
    const farm::CampaignTotals o = farm::run_campaign(spec, layout, store, f, std::cerr);
    f.shutdown();
    if (stop_requested()) {
        std::cerr << "[info] stopped by " << stop_signal_name() << ": " << o.done
                  << " runs done, the runs in flight back to pending; `campaign resume "
                  << layout.dir << "` continues (a reference from its latest checkpoint)\n";
        return stop_exit_code();
    }
    std::cerr << "[info] " << o.done << " runs done, " << o.failed << " failed, " << o.not_run
              << " not run\n";
    if (o.failed > 0 || o.not_run > 0)
        std::cerr << "[info] once the cause is fixed, `campaign resume " << layout.dir
                  << "` retries the failed runs and continues\n";
    if (o.particle_steps > 0)
        std::cerr << "[info] cost: " << o.particle_steps << " particle-steps; the naive campaign "
                  << "(every perturbed run sheared from the start) needs " << o.naive_particle_steps
                  << ": " << o.naive_particle_steps / o.particle_steps << "x more\n";
    fill_folder_readings(layout.dir, std::cerr);
    return o.failed > 0 || o.not_run > 0 ? 1 : 0;
}

// Under mpirun every rank comes here: the workers execute jobs, rank 0 sets up the folder and
// schedules. Rank 0 makes its farm first, so that whatever stops it also stops the workers.
int run_or_resume(const std::string& file, std::string workdir, MachineOptions m, int rank,
                  int ranks) {
    campaign::Spec spec = campaign::read_spec(file);
    spec.skin = m.skin;
    if (workdir.empty()) workdir = "runs/" + spec.name;
    const plan::Layout layout{fs::absolute(workdir).string()};
    const int threads = m.threads > 0 ? m.threads : 1;
    std::unique_ptr<farm::Farm> f;
    if (ranks > 1) {
        const farm::WorkerGroups groups = farm::worker_groups(ranks, m.ranks_per_run);
        if (rank > 0) {
            farm::mpi_worker_loop(spec, groups, threads);
            return 0;
        }
        f = farm::mpi_farm(groups, threads);
    } else if (m.ranks_per_run > 1) {
        throw ConfigError("--ranks-per-run " + std::to_string(m.ranks_per_run) +
                          " spreads each run over MPI ranks: start the campaign under mpirun -np " +
                          std::to_string(m.ranks_per_run + 1) +
                          " or more (rank 0 schedules, the others run)");
    }
    try {  // the farm stops on an error too (MPI workers wait for their stop, threads are joined)
        const auto store = open_folder(spec, file, layout, m.ranks_per_run);
        if (!f) f = local_farm(spec, m);
        return conduct(spec, layout, *store, *f);
    } catch (...) {
        if (f) f->shutdown();
        throw;
    }
}

// "1 h 52 min", "14 min", "40 s".
std::string wall_time(double seconds) {
    char buf[64];
    if (seconds >= 3600)
        std::snprintf(buf, sizeof buf, "%d h %02d min", static_cast<int>(seconds / 3600),
                      static_cast<int>(std::fmod(seconds, 3600) / 60));
    else if (seconds >= 60)
        std::snprintf(buf, sizeof buf, "%d min", static_cast<int>(seconds / 60));
    else
        std::snprintf(buf, sizeof buf, "%.0f s", seconds);
    return buf;
}

// The ETA from the remaining particle-steps and the measured rate (plan::measured_rate).
void print_eta(const std::string& dir, const std::vector<db::RunRow>& runs, db::Store& store) {
    const bool active = folder_in_use(plan::Layout{dir});
    const int running =
        active ? static_cast<int>(std::count_if(runs.begin(), runs.end(),
                                                [](const auto& r) { return r.state == "running"; }))
               : 0;
    const campaign::Spec spec = campaign::read_spec(plan::Layout{dir}.spec());
    const plan::RemainingWork left = plan::remaining_work(spec, runs, store);
    if (left.steps <= 0) return;
    const plan::MeasuredRate rate = plan::measured_rate(runs, running > 0);
    if (rate.steps_per_second <= 0) {
        std::cout << "  eta: once a run has made its first checkpoint or finished (it measures "
                     "the rate)\n";
        return;
    }
    const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
    const int slots = running > 0 ? running : cores;
    const double per_run = rate.steps_per_second * static_cast<double>(rate.particles);
    char line[360];
    std::snprintf(line, sizeof line,
                  "  remaining: %s%.3g particle-steps; measured %.3g particle-steps/s per run "
                  "(%s)\n"
                  "  eta: %s%s of wall time at %d run%s at once%s\n",
                  left.upper_bound ? "at most " : "", left.steps * rate.particles, per_run,
                  rate.from_running ? "the runs in flight" : "the runs done",
                  left.upper_bound ? "at most " : "about ",
                  wall_time(plan::eta_seconds(left, rate.steps_per_second, slots)).c_str(), slots,
                  slots == 1 ? "" : "s", running > 0 ? " (as now)" : " (one per core)");
    std::cout << line;
}

int print_status(const std::string& dir) {
    db::Store store(db_of(dir), true);
    const auto runs = store.runs();
    std::map<std::string, std::map<std::string, int>> counts;
    const bool active = folder_in_use(plan::Layout{dir});
    // 'running' without a campaign process holding the folder: killed before it could say so
    // (kill -9, mpirun ending its ranks); a resume continues such runs.
    for (const auto& r : runs)
        ++counts[r.kind][r.state == "running" && !active ? "interrupted" : r.state];
    std::cout << dir << ": " << runs.size() << " runs\n";
    for (const auto& [kind, states] : counts) {
        std::cout << "  " << kind << ":";
        for (const auto& [state, n] : states) std::cout << " " << state << "=" << n;
        std::cout << "\n";
    }
    if (!active && counts.size() && runs.size() &&
        std::any_of(runs.begin(), runs.end(), [](const auto& r) { return r.state != "done"; }))
        std::cout << "  not running: `campaign resume " << dir << "` continues it\n";
    for (const auto& r : runs) {
        if (r.state == "running")
            std::cout << "  " << (active ? "running " : "stopped ") << r.id.substr(0, 12) << " "
                      << r.kind << " " << r.pressure_mpa << " MPa "
                      << static_cast<int>(100 * r.progress) << "%\n";
        if (r.state == "failed")
            std::cout << "  failed  " << r.id.substr(0, 12) << " " << r.kind << ": " << r.error
                      << "\n";
    }
    print_eta(dir, runs, store);
    return 0;
}

int print_query(const std::string& dir, const std::string& what, std::optional<double> pressure,
                const std::string& format, const std::string& sql) {
    {
        // A folder written by an older gouge gets the new (empty) columns first: a few ALTER
        // TABLEs, the one write a query makes.
        db::Connection probe(db_of(dir), true);
        if (db::schema_version(probe) < static_cast<int>(db::migrations().size())) {
            db::Store migrated(db_of(dir));
            std::cerr << "[info] " << db_of(dir) << ": migrated to schema version "
                      << migrated.schema_version() << "\n";
        }
    }
    if (sql.empty() && is_reading_table(what))
        return print_reading_query(dir, what, pressure, format, folder_in_use(plan::Layout{dir}));
    db::Connection c(db_of(dir), true);
    db::Table t;
    if (!sql.empty())
        t = db::query_sql(c, sql);
    else if (what == "friction-drops")
        t = db::query_friction_drops(c, pressure);
    else if (what == "energies")
        t = db::query_energies(c, pressure);
    else if (what == "thresholds")
        t = measure::threshold_table(
            measure::thresholds(measure::weakening_rows(db::query_weakening(c, pressure))));
    else if (what == "runs")
        t = db::query_runs(c);
    else if (what == "clock-advance")
        t = db::query_clock_advance(c, pressure);
    else if (what == "regimes")
        t = db::query_regimes(c, pressure);
    else
        throw ConfigError("campaign query: unknown table '" + what +
                          "' (expected friction-drops, energies, thresholds, clock-advance, "
                          "regimes, runs, mu-readings, rs-groups, energy-exponents, or --sql)");
    std::cout << db::format_table(t, format);
    return 0;
}

int print_comparison(const std::string& a, const std::string& b,
                     const std::vector<std::string>& seeds, const std::string& format) {
    auto drops = [](const std::string& dir) {
        db::Connection c(db_of(dir), true);
        return db::query_friction_drops(c, std::nullopt);
    };
    std::vector<db::Table> seed_tables;
    for (const std::string& s : seeds) seed_tables.push_back(drops(s));
    std::cout << db::format_table(measure::compare_studies(drops(a), drops(b), seed_tables),
                                  format);
    return 0;
}

// Everything the command line sets, and the subcommands it chose.
struct CommandLine {
    std::string file, dir, format = "table", what = "friction-drops", sql, dir_b;
    MachineOptions machine;
    double pressure = NAN;
    std::vector<std::string> seeds;
    ReportRequest report_request;
    CLI::App *run = nullptr, *resume = nullptr, *status = nullptr, *query = nullptr,
             *compare = nullptr, *report = nullptr;
};

void add_run_commands(CLI::App& app, CommandLine& cl) {
    cl.run = app.add_subcommand("run", "run (or resume) the campaign of FILE");
    cl.run->add_option("file", cl.file, "campaign JSON")->required();
    cl.run->add_option("--workdir", cl.dir, "campaign folder (default runs/<name>)");
    cl.resume = app.add_subcommand("resume", "continue the campaign in DIR");
    cl.resume->add_option("dir", cl.dir, "campaign folder")->required();
    for (CLI::App* c : {cl.run, cl.resume}) {
        c->add_option("--jobs", cl.machine.jobs,
                      "runs at once on this machine (default: cores / threads per run)")
            ->check(CLI::PositiveNumber);
        c->add_option("--threads-per-run", cl.machine.threads,
                      "OpenMP threads per run (default cores / jobs)")
            ->check(CLI::PositiveNumber);
        c->add_option("--ranks-per-run", cl.machine.ranks_per_run,
                      "under mpirun: the MPI ranks each run is spread over (rank 0 schedules; "
                      "ranks left over run alone)")
            ->check(CLI::PositiveNumber);
        add_skin_option(c, cl.machine.skin, "of every stage instead of the scene's");
    }
}

void add_reading_commands(CLI::App& app, CommandLine& cl) {
    cl.status = app.add_subcommand("status", "progress of the campaign in DIR");
    cl.status->add_option("dir", cl.dir, "campaign folder")->required();
    cl.query = app.add_subcommand("query", "tables from the results database");
    cl.query->add_option("dir", cl.dir, "campaign folder")->required();
    cl.query->add_option("table", cl.what,
                         "friction-drops (default), energies, thresholds, clock-advance, regimes, "
                         "runs, mu-readings, rs-groups, energy-exponents");
    cl.query->add_option("--pressure", cl.pressure, "only this confining pressure (MPa)");
    cl.query->add_option("--format", cl.format, "table, csv or json")
        ->check(CLI::IsMember({"table", "csv", "json"}));
    cl.query->add_option("--sql", cl.sql, "a read-only SQL query of your own");
    cl.compare = app.add_subcommand(
        "compare", "two campaigns of one study: per pressure and amplitude, the median over the "
                   "vibration times of every measure and its slope against the shear stress");
    cl.compare->add_option("dir_a", cl.dir, "campaign folder A (the reference model)")->required();
    cl.compare->add_option("dir_b", cl.dir_b, "campaign folder B")->required();
    cl.compare->add_option("--seeds", cl.seeds,
                           "folders of A's study with other seeds: the spread of each median");
    cl.compare->add_option("--format", cl.format, "table, csv or json")
        ->check(CLI::IsMember({"table", "csv", "json"}));
    cl.report = app.add_subcommand(
        "report", "draw the paper's figures of DIR into DIR/report; given several folders of one "
                  "study (the full model first) and --seeds, the fidelity chart: each model's "
                  "error in the drop table against its cost");
    cl.report->add_option("dirs", cl.report_request.folders, "campaign folder(s)")->required();
    cl.report->add_option("--seeds", cl.report_request.seeds,
                          "the full model's study with other seeds (at least two; fidelity chart)");
    cl.report->add_option("--out", cl.report_request.out,
                          "output folder (default DIR/report, or FULL/report/fidelity)");
}

// The chosen subcommand's exit code (MPI worker ranks only run and resume).
int run_command_line(const CommandLine& cl, int rank, int ranks) {
    if (*cl.run) return run_or_resume(cl.file, cl.dir, cl.machine, rank, ranks);
    if (*cl.resume) {
        const std::string& dir = cl.dir;
        if (!fs::is_directory(dir)) throw ConfigError(dir + ": no such campaign folder");
        if (!fs::exists(dir + "/campaign.json"))
            throw ConfigError(dir + ": no campaign.json, so nothing to resume (a folder " +
                              "whose setup failed: `campaign run FILE --workdir " + dir +
                              "` sets it up again)");
        return run_or_resume(dir + "/campaign.json", dir, cl.machine, rank, ranks);
    }
    if (rank > 0) return 0;
    if (*cl.status) return print_status(cl.dir);
    if (*cl.query)
        return print_query(cl.dir, cl.what,
                           std::isnan(cl.pressure) ? std::nullopt
                                                   : std::optional<double>(cl.pressure),
                           cl.format, cl.sql);
    if (*cl.report) return run_report(cl.report_request);
    if (*cl.compare) return print_comparison(cl.dir, cl.dir_b, cl.seeds, cl.format);
    return 0;
}

}  // namespace

int main(int argc, char** argv) {
    const domain::MpiSession mpi(argc, argv);
    const int rank = mpi.rank(), ranks = mpi.size();
    install_stop_handlers();  // SIGINT / SIGTERM: the runs in flight stop between steps
    CLI::App app{"campaign: run a study of the gouge DEM solver, resume it, query its results"};
    app.require_subcommand(1);
    CommandLine cl;
    add_run_commands(app, cl);
    add_reading_commands(app, cl);
    int code = 0;
    try {
        app.parse(argc, argv);
        code = run_command_line(cl, rank, ranks);
    } catch (const CLI::ParseError& e) {
        code = app.exit(e) == 0 ? 0 : 2;
    } catch (const ConfigError& e) {  // bad input: the same on every rank, said once
        if (rank == 0) std::cerr << "error: " << e.what() << "\n";
        code = 2;
    } catch (const std::exception& e) {
        std::cerr << "error: " << (rank > 0 ? "[rank " + std::to_string(rank) + "] " : "")
                  << e.what() << "\n";
        code = 1;
    }
    return code;
}
