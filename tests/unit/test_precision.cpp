// Positions in double resolve the smallest vibration amplitude, 1e-7 L0, at coordinates ~70;
// single precision would not.

#include "boundary/boundary_set.hpp"
#include "support/systems.hpp"

#include <gtest/gtest.h>

using namespace gouge;

namespace {

TEST(Precision, DoubleResolvesA1eMinus7DisplacementAtCoordinate70) {
    Particles p = test::spheres({{1, Vec3(69.99, 70.0, 2.73), 1.0}});
    BoundarySet set;
    set.name = "substrate_outer";
    set.members = {0};
    attach(set, p);
    Vibration vib;
    vib.amplitude = 1e-7;
    vib.t_prime = 1.0;
    set.axis[1].vibration = vib;
    double worst = 0;
    int resolved_in_float = 0, steps = 0;
    for (double t = 0.95; t < 1.08; t += 1.5e-5, ++steps) {
        place(set, p, t);
        const double u = vib.displacement(t);
        worst = std::max(worst, std::abs((p.x(1, 0) - 70.0) - u));
        const float yf = 70.0f + static_cast<float>(u);
        if (std::abs(u) > 1e-8 && yf != 70.0f) ++resolved_in_float;
    }
    EXPECT_LT(worst, 2e-14);  // double: the displacement to ~1e-7 relative of 1e-7
    EXPECT_EQ(resolved_in_float, 0) << "float cannot move 70 by less than 3.8e-6";
    EXPECT_GT(steps, 8000);
}

}  // namespace
