// Picking vibration times from a reference's mu(t) (plan/pick_times.hpp) on synthetic series:
// a sawtooth of stick phases and slips, and a steady slide.

#include "measure/slips.hpp"
#include "plan/pick_times.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

using namespace gouge;

namespace {

constexpr double kSample = 0.01;  // t0 between samples

// Stick phases of 3-5 t0 in which mu climbs from 0.30 to 0.45, each ended by a slip that drops it
// back within 0.02 t0; plus, in the middle of every stick, a dip of 0.008 (below the slip
// definition's 0.01) with a kinetic-energy spike 100x the background.
Series sawtooth(double t_end) {
    Series s({"time", "mu", "kinetic_energy"});
    const double periods[] = {4.0, 3.0, 5.0, 3.5, 4.5};
    double stick_start = 0.0;
    int k = 0;
    for (long i = 0; i * kSample <= t_end; ++i) {
        const double t = i * kSample;
        double length = periods[k % 5];
        if (t >= stick_start + length + 0.02) {
            stick_start += length + 0.02;
            length = periods[++k % 5];
        }
        const double in = t - stick_start;
        double mu, kin = 1.0;
        if (in <= length) {
            mu = 0.30 + 0.15 * in / length;
            if (std::abs(in - length / 2) < 0.015) mu -= 0.008, kin = 100.0;
        } else {
            mu = 0.45 - 0.15 * (in - length) / 0.02;  // the slip
            kin = 1000.0;
        }
        s.append({t, mu, kin});
    }
    return s;
}

std::vector<std::pair<double, double>> slips_of(const Series& s) {
    return measure::slips(s.column("time"), s.column("mu"));
}

// The start of the first slip starting after t (infinity: none).
double next_slip_after(const std::vector<std::pair<double, double>>& slips, double t) {
    for (const auto& [start, end] : slips)
        if (start > t) return start;
    return INFINITY;
}

double mu_at(const Series& s, double t) {
    const auto& time = s.column("time");
    const size_t i = std::lower_bound(time.begin(), time.end(), t - 1e-9) - time.begin();
    return s.column("mu")[i];
}

TEST(PickTimes, StickSlipTimesLieInStickPhasesAtDistinctStressLevels) {
    const Series s = sawtooth(60.0);
    const auto slips = slips_of(s);
    ASSERT_GE(slips.size(), 12u);
    const plan::PickResult r = plan::pick_vibration_times(s, 5.0, 55.0, {8});
    EXPECT_TRUE(r.stick_slip);
    int inside = 0;
    for (const auto& [start, end] : slips) inside += start >= 5.0 && start <= 55.0;
    EXPECT_EQ(r.slips, inside);  // the mu-drop slips only: the dips with K spikes are not slips
    ASSERT_EQ(r.times.size(), 8u);
    EXPECT_TRUE(std::is_sorted(r.times.begin(), r.times.end()));
    std::vector<double> levels;
    for (size_t k = 0; k < r.times.size(); ++k) {
        const double t = r.times[k];
        EXPECT_GE(t, 5.0);
        EXPECT_LE(t, 55.0);
        if (k > 0) {
            EXPECT_GE(t - r.times[k - 1], 0.2 - 1e-9);
        }
        for (const auto& [start, end] : slips) {
            EXPECT_FALSE(t > start - 0.15 && t < end + 0.1)
                << "t' = " << t << " within a slip (" << start << ", " << end << ") or its margins";
        }
        levels.push_back(mu_at(s, t));
    }
    // The (k + 1/2)/8 quantiles of mu over the stick phases: spread over its range 0.30-0.45.
    std::sort(levels.begin(), levels.end());
    EXPECT_LT(levels.front(), 0.32);
    EXPECT_GT(levels.back(), 0.43);
    for (size_t k = 1; k < levels.size(); ++k) EXPECT_GT(levels[k] - levels[k - 1], 0.005);
}

TEST(PickTimes, TheClockAdvancesTimesHaveTheNextSlipWithinTheirLead) {
    const Series s = sawtooth(60.0);
    const auto slips = slips_of(s);
    plan::PickRule rule{8, 3, 0.16, 0.66};
    const plan::PickResult r = plan::pick_vibration_times(s, 5.0, 55.0, rule);
    ASSERT_EQ(r.times.size(), 8u);
    EXPECT_EQ(r.before_slip, 3);
    int near = 0;
    for (double t : r.times) {
        const double lead = next_slip_after(slips, t) - t;
        near += lead >= rule.lead_min && lead <= rule.lead_max;
    }
    EXPECT_GE(near, 3);
    // Without the rule, the quantiles alone put fewer there: the rule is what places them.
    const plan::PickResult plain = plan::pick_vibration_times(s, 5.0, 55.0, {8});
    int plain_near = 0;
    for (double t : plain.times) {
        const double lead = next_slip_after(slips, t) - t;
        plain_near += lead >= rule.lead_min && lead <= rule.lead_max;
    }
    EXPECT_LT(plain_near, 3);
    EXPECT_NE(plain.times, r.times);
}

TEST(PickTimes, BeforeSlipTimesAreCappedByTheCountAndByTheCandidates) {
    const Series s = sawtooth(60.0);
    // More near-slip times asked than the count: all of them near a slip.
    const plan::PickResult all = plan::pick_vibration_times(s, 5.0, 55.0, {4, 9, 0.16, 0.66});
    EXPECT_EQ(all.times.size(), 4u);
    EXPECT_EQ(all.before_slip, 4);
    // A lead no stick phase has (slips are >= 3 t0 apart): none near, the count still filled.
    const plan::PickResult none = plan::pick_vibration_times(s, 5.0, 55.0, {4, 2, 10.0, 11.0});
    EXPECT_EQ(none.times.size(), 4u);
    EXPECT_EQ(none.before_slip, 0);
}

TEST(PickTimes, SteadySlidingSpreadsTheTimesEvenly) {
    Series s({"time", "mu"});
    for (long i = 0; i * kSample <= 20.0; ++i)
        s.append({i * kSample, 0.4 + 0.004 * std::sin(7.0 * i * kSample)});
    const plan::PickResult r = plan::pick_vibration_times(s, 2.0, 18.0, {4, 2, 0.16, 0.66});
    EXPECT_FALSE(r.stick_slip);
    EXPECT_EQ(r.slips, 0);
    EXPECT_EQ(r.before_slip, 0);
    ASSERT_EQ(r.times.size(), 4u);
    for (int k = 0; k < 4; ++k) EXPECT_NEAR(r.times[k], 2.0 + 16.0 * (k + 0.5) / 4, 1e-12);
}

// "pick": "online": time k lies in part k of the interval, and is decided from the series up to
// the part's end plus the lookahead: a longer series (the reference run further, or finished)
// gives the same time, so it does not matter at which checkpoint it was judged.
TEST(PickTimes, OnlinePicksLieInTheirPartAndAreTheSameFromAnyLongerSeries) {
    const Series full = sawtooth(60.0);
    for (int k = 0; k < 4; ++k) {
        const plan::OnlinePart part = plan::online_part(5.0, 55.0, 4, k);
        EXPECT_DOUBLE_EQ(part.from, 5.0 + 12.5 * k);
        EXPECT_DOUBLE_EQ(part.to, 5.0 + 12.5 * (k + 1));
        EXPECT_DOUBLE_EQ(part.decided_at, part.to + plan::online_lookahead);
        Series cut = full;  // the reference just past the decision point
        const auto& t = cut.column("time");
        cut.truncate(static_cast<size_t>(
            std::upper_bound(t.begin(), t.end(), part.decided_at + 3 * kSample) - t.begin()));
        const double online = plan::pick_online(cut, part);
        ASSERT_FALSE(std::isnan(online)) << k;
        EXPECT_EQ(online, plan::pick_online(full, part)) << k;
        EXPECT_GE(online, part.from);
        EXPECT_LE(online, part.to);
        for (const auto& [start, end] : slips_of(full))  // inside a stick phase
            EXPECT_FALSE(online > start - 0.15 && online < end + 0.1) << k;
    }
    Series steady({"time", "mu"});
    for (long i = 0; i * kSample <= 20.0; ++i) steady.append({i * kSample, 0.4});
    EXPECT_NEAR(plan::pick_online(steady, plan::online_part(2.0, 18.0, 4, 1)), 8.0, 1e-12);
}

}  // namespace
