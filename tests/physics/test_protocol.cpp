// The paper's protocol on the smoke scene: consolidation reaches sigma_n, shear at constant normal
// load holds it, the friction coefficient is in a plausible band and every observable
// (docs/reference/units.md) is in the output.

#include "engine/runner.hpp"
#include "io/drive_reader.hpp"
#include "io/scene_loader.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numeric>

using namespace gouge;

namespace {

const std::string source = GOUGE_SOURCE_DIR;

TEST(Protocol, ConsolidateThenShearAtConstantNormalLoad) {
    LoadedScene s = load_scene(source + "/campaigns/scenes/smoke.json");
    ASSERT_TRUE(s.settle.has_value());
    const double sigma_n = s.settle->stress;  // 40 MPa = 6000
    s.sim.prepare();
    RunRequest consolidate;
    consolidate.steps = s.steps;
    consolidate.settle = s.settle;
    consolidate.progress_seconds = 0;
    const RunSummary c = execute_run(s.sim, s.scene, current_provenance(s.scene), consolidate);
    ASSERT_TRUE(c.settled);
    EXPECT_NEAR(s.sim.series.column("normal_stress").back() / sigma_n, 1.0, 0.01);

    // Shear: the paper's friction, no damping, V = 0.004, the servo holding sigma_n.
    nlohmann::json patch = read_json_file(source + "/campaigns/scenes/shear_40MPa.json");
    apply_drive_patch(s.sim, patch, "shear_40MPa.json");
    const double t0 = s.sim.time();
    s.sim.sample_every = 50;
    s.sim.advance(std::llround(1.2 / s.sim.dt));

    const Series& series = s.sim.series;
    for (const char* name :
         {"time", "mu", "shear_stress", "normal_stress", "kinetic_energy", "slip_stick_ratio",
          "slipping", "sticking", "contacts", "thickness", "drive_x"})
        EXPECT_NO_THROW(series.column(name)) << name;
    double sum_sigma = 0, n = 0, mu_last = 0;
    for (size_t k = 0; k < series.rows(); ++k) {
        const double t = series.column("time")[k];
        if (t < t0 + 0.2) continue;  // after the velocity ramp
        sum_sigma += series.column("normal_stress")[k];
        n += 1;
        mu_last = series.column("mu")[k];
        ASSERT_TRUE(std::isfinite(series.column("kinetic_energy")[k]));
    }
    ASSERT_GT(n, 100);
    EXPECT_NEAR(sum_sigma / n / sigma_n, 1.0, 0.02) << "mean normal stress over 1 t0 of shear";
    // After 1 t0 (displacement 0.004) the layer is loading: mu has risen from ~0 and is below
    // the grain friction (the paper's band at steady state is 0.1-0.3; we see 0.3-0.5 there).
    EXPECT_GT(mu_last, 0.02);
    EXPECT_LT(mu_last, 0.7);
    EXPECT_GT(series.column("drive_x").back(), 0.0035);
    EXPECT_GT(series.column("contacts").back(), s.sim.p.size());
}

}  // namespace
