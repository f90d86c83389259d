// dem: one run of the solver. Thin: parse arguments, call the library, map errors to exit codes
// (0 ok, 1 run failed, 2 bad input).

#include "core/errors.hpp"
#include "engine/runner.hpp"
#include "io/inspect.hpp"
#include "io/run_file.hpp"
#include "io/scene_loader.hpp"

#include <CLI/CLI.hpp>
#include <omp.h>

#include <cmath>
#include <iostream>

using namespace gouge;

namespace {

int run_command(const std::string& scene_path, const std::string& restart, const std::string& out,
                std::int64_t steps, double until, int threads, bool force,
                double checkpoint_every, const std::vector<double>& checkpoint_at) {
    if (threads > 0) omp_set_num_threads(threads);
    Simulation sim;
    nlohmann::json scene;
    Provenance prov;
    std::int64_t scene_steps = 0;
    double dt_safety = 0.5;
    std::string origin;
    if (!restart.empty()) {
        RestoredRun r = read_run_file(restart);
        sim = std::move(r.sim);
        scene = std::move(r.scene);
        prov = r.provenance;
        origin = restart;
    } else {
        LoadedScene loaded = load_scene(scene_path);
        sim = std::move(loaded.sim);
        scene = std::move(loaded.scene);
        scene_steps = loaded.steps;
        dt_safety = loaded.dt_safety;
        prov = current_provenance(scene);
        origin = scene_path;
        if (!force) check_time_step(sim, dt_safety, origin);
        sim.prepare();
    }
    std::int64_t n = scene_steps;
    if (steps >= 0) n = steps;
    if (!std::isnan(until)) n = std::llround(until / sim.dt) - sim.step;
    if (n < 0) throw ConfigError(origin + ": --until is before the current time " +
                                 std::to_string(sim.time()));
    const StabilityEstimate est = sim.stability();
    std::cerr << "[info] gouge " << prov.gouge_version << " git " << prov.git_hash << " scene "
              << prov.scene_hash << (prov.run_id.empty() ? "" : " run " + prov.run_id) << "\n"
              << "[info] " << sim.p.size() << " particles, " << sim.bonds.size() << " bonds, dt "
              << sim.dt << " (critical " << est.critical_dt << "), " << n << " steps from t="
              << sim.time() << ", " << omp_get_max_threads() << " threads\n";
    RunRequest req;
    req.steps = n;
    req.out = out;
    req.checkpoint_prefix = out.size() > 3 && out.ends_with(".h5") ? out.substr(0, out.size() - 3)
                                                                    : out;
    req.checkpoint_every = checkpoint_every;
    req.checkpoint_at = checkpoint_at;
    req.label = out;
    const RunSummary s = execute_run(sim, scene, prov, req);
    std::cerr << "[info] done: " << s.steps << " steps in " << s.seconds << " s, "
              << s.particle_steps_per_second << " particle-steps/s; wrote " << out << "\n";
    return 0;
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{"dem: one run of the gouge DEM solver"};
    app.require_subcommand(1);

    auto* run = app.add_subcommand("run", "run a scene, or continue a checkpoint");
    std::string scene, restart, out;
    std::int64_t steps = -1;
    double until = NAN, checkpoint_every = 0;
    int threads = 0;
    bool force = false;
    std::vector<double> checkpoint_at;
    run->add_option("scene", scene, "scene JSON file")->check(CLI::ExistingFile);
    run->add_option("--restart", restart, "continue from this checkpoint or run file")
        ->check(CLI::ExistingFile);
    run->add_option("--out", out, "run file to write (HDF5)")->required();
    auto* o_steps = run->add_option("--steps", steps, "number of steps (overrides the scene)")
                        ->check(CLI::NonNegativeNumber);
    run->add_option("--until", until, "run until this absolute time (t0)")->excludes(o_steps);
    run->add_option("--threads", threads, "OpenMP threads (default: all cores)")
        ->check(CLI::PositiveNumber);
    run->add_flag("--force", force, "run even if dt exceeds the stable fraction");
    run->add_option("--checkpoint-every", checkpoint_every, "write a checkpoint every T (t0)")
        ->check(CLI::PositiveNumber);
    run->add_option("--checkpoint-at", checkpoint_at, "write checkpoints at these times (t0)")
        ->delimiter(',');

    auto* inspect = app.add_subcommand("inspect", "describe a run file or checkpoint");
    std::string file;
    inspect->add_option("file", file, "HDF5 file written by gouge")->required();

    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        return app.exit(e) == 0 ? 0 : 2;
    }
    try {
        if (*run) {
            if (scene.empty() == restart.empty()) {
                std::cerr << "dem run: give either a scene file or --restart CHECKPOINT.h5\n";
                return 2;
            }
            return run_command(scene, restart, out, steps, until, threads, force,
                               checkpoint_every, checkpoint_at);
        }
        describe_file(file, std::cout);
        return 0;
    } catch (const ConfigError& e) {
        std::cerr << "error: " << e.what() << "\n";
        return 2;
    } catch (const NumericalError& e) {
        std::cerr << "error: " << e.what() << "\n";
        return 1;
    } catch (const IoError& e) {
        std::cerr << "error: " << e.what() << "\n";
        return 1;
    } catch (const std::exception& e) {
        std::cerr << "error: " << e.what() << "\n";
        return 1;
    }
}
