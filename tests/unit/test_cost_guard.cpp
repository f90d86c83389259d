// The guards against absurd requests (io/cost_guard.hpp): a genuine million-particle run passes,
// what no machine holds or no lifetime finishes does not, and force lifts both.

#include "core/errors.hpp"
#include "io/cost_guard.hpp"

#include <gtest/gtest.h>

using namespace gouge;

TEST(CostGuard, AMillionParticlesPassAndATrillionDoNot) {
    if (physical_memory_bytes() < 8e9) GTEST_SKIP() << "needs a machine with >= 8 GB";
    EXPECT_NO_THROW(check_memory(1e6, "scene", false));
    EXPECT_THROW(check_memory(1e12, "scene", false), ConfigError);
    EXPECT_NO_THROW(check_memory(1e12, "scene", true));
}

TEST(CostGuard, ThePaperStudysReferencePassesAndTheCapIsSharp) {
    EXPECT_NO_THROW(check_length(5989, 250.0 / 1.5e-5, "run", false));  // 1e11 particle-steps
    EXPECT_NO_THROW(check_length(1e6, 1e7, "run", false));              // exactly the cap
    EXPECT_THROW(check_length(1e6, 1.0000001e7, "run", false), ConfigError);
    EXPECT_NO_THROW(check_length(1e6, 1e9, "run", true));
    try {
        check_length(10, 1e15, "scene.json", false);
        FAIL();
    } catch (const ConfigError& e) {
        EXPECT_STREQ(e.what(), "scene.json: 1e+15 steps of 10 particles are 1e+16 particle-steps, "
                               "above the cap of 1e+13 (about 12 days at 1e7 particle-steps/s); "
                               "pass --force to run anyway");
    }
}
