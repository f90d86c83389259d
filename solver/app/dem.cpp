// dem: one run of the solver. Thin: parse arguments, call the library, map errors to exit codes
// (0 ok, 1 run failed, 2 bad input, 128 + signal when SIGINT or SIGTERM stopped it). Under
// mpirun one run is spread over the ranks (solver/domain): rank 0 writes the files and speaks.

#include "core/errors.hpp"
#include "core/stop.hpp"
#include "domain/mpi_session.hpp"
#include "domain/slab_partition.hpp"
#include "engine/runner.hpp"
#include "engine/skin_option.hpp"
#include "io/cost_guard.hpp"
#include "io/drive_reader.hpp"
#include "io/inspect.hpp"
#include "io/run_file.hpp"
#include "io/scene_loader.hpp"

#include <CLI/CLI.hpp>
#include <omp.h>

#include <cmath>
#include <iostream>
#include <sstream>

using namespace gouge;

namespace {

struct RunOptions {
    std::string scene, restart, drive, out;
    std::int64_t steps = -1;
    double until = NAN, checkpoint_every = 0;
    double skin = 0;  // > 0: overrides the scene's or the run file's
    int threads = 0;
    bool force = false;
    std::vector<double> checkpoint_at;
};

// The info lines: the one rank that speaks.
std::ostream& info(const domain::MpiSession& mpi) {
    static std::ostringstream quiet;
    quiet.str("");
    return mpi.rank() == 0 ? std::cerr : quiet;
}

int run_command(const RunOptions& o, const domain::MpiSession& mpi) {
    if (o.threads > 0) omp_set_num_threads(o.threads);
    Simulation sim;
    nlohmann::json scene;
    Provenance prov;
    std::int64_t scene_steps = 0;
    std::optional<SettleRule> settle;
    std::string origin;
    if (!o.restart.empty()) {
        RestoredRun r = read_run_file(o.restart);
        sim = std::move(r.sim);
        scene = std::move(r.scene);
        prov = r.provenance;
        origin = o.restart;
        if (!o.drive.empty()) {
            const nlohmann::json patch = read_json_file(o.drive);
            apply_drive_patch(sim, patch, o.drive);
            scene["drive_patches"].push_back({{"time", sim.time()}, {"patch", patch}});
            prov = current_provenance(scene);
        }
    } else {
        LoadedScene loaded = load_scene(o.scene, LoadOptions{o.force});
        sim = std::move(loaded.sim);
        scene = std::move(loaded.scene);
        scene_steps = loaded.steps;
        settle = loaded.settle;
        prov = current_provenance(scene);
        origin = o.scene;
        if (!o.force) {
            const std::string warning = check_time_step(sim, loaded.dt_safety, origin);
            if (!warning.empty()) info(mpi) << warning << "\n";
        }
    }
    std::int64_t n = scene_steps;
    if (o.steps >= 0) n = o.steps;
    if (!std::isnan(o.until)) {
        if (!(o.until / sim.dt < 4e18)) {
            std::ostringstream msg;
            msg << origin << ": --until " << o.until << " with dt = " << sim.dt
                << " gives more than 4e18 steps";
            throw ConfigError(msg.str());
        }
        n = std::llround(o.until / sim.dt) - sim.step;
    }
    if (n < 0)
        throw ConfigError(origin + ": --until is before the current time " +
                          std::to_string(sim.time()));
    check_length(static_cast<double>(sim.p.size()), static_cast<double>(n), origin, o.force);
    if (o.skin > 0) sim.set_skin(o.skin);
    if (o.restart.empty()) sim.prepare();  // the pair list: only once the run is known to be sane
    const StabilityEstimate est = sim.stability();
    info(mpi) << "[info] gouge " << prov.gouge_version << " git " << prov.git_hash << " scene "
              << prov.scene_hash << (prov.run_id.empty() ? "" : " run " + prov.run_id) << "\n"
              << "[info] " << sim.p.size() << " particles, " << sim.bonds.size() << " bonds, dt "
              << sim.dt << " (critical " << est.critical_dt << ", estimate " << est.estimate_dt
              << "), " << n << (settle ? " steps at most" : " steps") << " from t=" << sim.time()
              << ", " << omp_get_max_threads() << " threads" << (mpi.size() > 1 ? " per rank" : "")
              << "\n";
    if (mpi.size() > 1) {
        sim = domain::spread(MPI_COMM_WORLD, sim);
        const auto& part = dynamic_cast<const domain::SlabPartition&>(*sim.partition);
        info(mpi) << "[info] spread over " << describe(part.subdomain().slabs) << "\n";
    }
    RunRequest req;
    req.steps = n;
    req.out = o.out;
    req.checkpoint_prefix =
        o.out.size() > 3 && o.out.ends_with(".h5") ? o.out.substr(0, o.out.size() - 3) : o.out;
    req.checkpoint_every = o.checkpoint_every;
    req.checkpoint_at = o.checkpoint_at;
    req.label = o.out;
    req.settle = settle;
    const RunSummary s = execute_run(sim, scene, prov, req);
    if (s.settled) info(mpi) << "[info] settled at t=" << sim.time() << "\n";
    info(mpi) << "[info] done: " << s.steps << " steps in " << s.seconds << " s, "
              << s.particle_steps_per_second << " particle-steps/s; wrote " << o.out << "\n";
    return 0;
}

}  // namespace

// An error's line. Bad input and a stop are the same on every rank: rank 0 says it. A failure
// agreed over the ranks (a blow-up, a failed write) may differ between them: rank 0 says its
// own and every other rank's that differs. A failure of one rank alone: that rank says it.
enum class Met { same_everywhere, by_all, alone };
void say(const domain::MpiSession& mpi, const std::string& line, Met met) {
    if (met == Met::by_all) {
        const std::string all = mpi.lines_of_every_rank(line);
        if (mpi.rank() == 0) std::cerr << all << "\n";
    } else if (mpi.rank() == 0) {
        std::cerr << line << "\n";
    } else if (met == Met::alone) {
        std::cerr << "[rank " << mpi.rank() << "] " << line << "\n";
    }
}

int main(int argc, char** argv) {
    domain::MpiSession mpi(argc, argv);
    CLI::App app{"dem: one run of the gouge DEM solver; under mpirun, one run spread over the "
                 "ranks (slabs along X)"};
    app.require_subcommand(1);

    auto* run = app.add_subcommand("run", "run a scene, or continue a checkpoint");
    RunOptions o;
    run->add_option("scene", o.scene, "scene JSON file")->check(CLI::ExistingFile);
    run->add_option("--restart", o.restart, "continue from this checkpoint or run file")
        ->check(CLI::ExistingFile);
    run->add_option("--drive", o.drive,
                    "with --restart: replace the motions of boundary sets (a fork), JSON file")
        ->check(CLI::ExistingFile);
    run->add_option("--out", o.out, "run file to write (HDF5)")->required();
    auto* o_steps = run->add_option("--steps", o.steps, "number of steps (overrides the scene)")
                        ->check(CLI::NonNegativeNumber);
    run->add_option("--until", o.until, "run until this absolute time (t0)")->excludes(o_steps);
    run->add_option("--threads", o.threads, "OpenMP threads (default: all cores)")
        ->check(CLI::PositiveNumber);
    add_skin_option(run, o.skin, "instead of the scene's or the run file's");
    run->add_flag("--force", o.force,
                  "run even if dt exceeds the stable fraction, or the scene's estimated memory "
                  "or particle-steps exceed the guards (half the RAM; 1e13)");
    run->add_option("--checkpoint-every", o.checkpoint_every, "write a checkpoint every T (t0)")
        ->check(CLI::PositiveNumber);
    run->add_option("--checkpoint-at", o.checkpoint_at, "write checkpoints at these times (t0)")
        ->delimiter(',');

    auto* inspect = app.add_subcommand("inspect", "describe a run file or checkpoint");
    std::string file;
    inspect->add_option("file", file, "HDF5 file written by gouge")->required();

    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        return app.exit(e) == 0 ? 0 : 2;
    }
    install_stop_handlers();
    try {
        if (*run) {
            if (o.scene.empty() == o.restart.empty()) {
                std::cerr << "dem run: give either a scene file or --restart CHECKPOINT.h5\n";
                return 2;
            }
            if (!o.drive.empty() && o.restart.empty()) {
                std::cerr << "dem run: --drive goes with --restart\n";
                return 2;
            }
            return run_command(o, mpi);
        }
        if (mpi.rank() == 0) describe_file(file, std::cout);
        return 0;
    } catch (const Interrupted& e) {
        say(mpi,
            std::string("error: ") + e.what() + "; " + o.out +
                " not written (checkpoints written before it are whole)",
            Met::same_everywhere);
        return stop_exit_code();
    } catch (const ConfigError& e) {
        say(mpi, std::string("error: ") + e.what(), Met::same_everywhere);
        return 2;
    } catch (const NumericalError& e) {  // agreed over the ranks (a blow-up, a failed rebuild)
        say(mpi, std::string("error: ") + e.what(), Met::by_all);
        return 1;
    } catch (const IoError& e) {  // agreed over the ranks (a failed write)
        say(mpi, std::string("error: ") + e.what(), Met::by_all);
        return 1;
    } catch (const std::exception& e) {  // this rank's alone: the others may wait for it
        say(mpi, std::string("error: ") + e.what(), Met::alone);
        mpi.abort(1);
    }
}
