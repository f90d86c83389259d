#include "measure/regime_class.hpp"

#include "measure/statistics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

namespace gouge::measure {

namespace {

// The regimes' medians are the 50th percentile (linear between the middle two), as numpy's.
double median50(std::vector<double> x) {
    return percentile(std::move(x), 50.0);
}

double sample_deviation(const std::vector<double>& x) {
    if (x.size() < 2) return NAN;
    const double mean = std::accumulate(x.begin(), x.end(), 0.0) / static_cast<double>(x.size());
    double sum = 0;
    for (double v : x) sum += (v - mean) * (v - mean);
    return std::sqrt(sum / static_cast<double>(x.size() - 1));
}

// The window's samples of one column.
struct Window {
    std::vector<double> t, mu, k, sigma;
};

bool finite_over(const std::vector<double>& x) {
    return !x.empty() && std::all_of(x.begin(), x.end(), [](double v) { return std::isfinite(v); });
}

Window window_of(const Series& s, double from, double to) {
    const auto& t = s.column("time");
    const auto& mu = s.column("mu");
    const auto& sigma = s.column("normal_stress");
    const auto& k_total = s.column("kinetic_energy");
    std::vector<double> k_bulk;
    const bool has_bulk =
        std::find(s.names.begin(), s.names.end(), "kinetic_energy_bulk") != s.names.end();
    const std::vector<double>* bulk = has_bulk ? &s.column("kinetic_energy_bulk") : nullptr;
    Window w;
    for (size_t i = 0; i < t.size(); ++i) {
        if (t[i] < from - time_slack || t[i] > to + time_slack) continue;
        w.t.push_back(t[i]);
        w.mu.push_back(mu[i]);
        w.sigma.push_back(sigma[i]);
        w.k.push_back(k_total[i]);
        if (bulk) k_bulk.push_back((*bulk)[i]);
    }
    if (has_bulk && finite_over(k_bulk)) w.k = k_bulk;
    return w;
}

// The standard error of mu's p95 - p5: the sample deviation of the spreads of equal blocks of the
// window in time, over the square root of their number.
double spread_error(const Window& w, double from, double to) {
    std::vector<double> spreads;
    const double width = (to - from) / spread_blocks;
    for (int b = 0; b < spread_blocks; ++b) {
        std::vector<double> mu;
        for (size_t i = 0; i < w.t.size(); ++i)
            if (w.t[i] >= from + b * width - time_slack &&
                (w.t[i] < from + (b + 1) * width - time_slack || b == spread_blocks - 1))
                mu.push_back(w.mu[i]);
        if (mu.size() >= 2) spreads.push_back(percentile(mu, 95) - percentile(mu, 5));
    }
    const double sd = sample_deviation(spreads);
    return std::isfinite(sd) ? sd / std::sqrt(static_cast<double>(spreads.size())) : 0.0;
}

// The three rules on a measured cell: its class and borderline flags.
void apply_rules(RegimeCell& c) {
    const double rate_threshold = slips_per_window / c.window_distance;
    const bool a = c.slip_rate >= rate_threshold;
    const bool b = c.slips > 0 && c.k_jump >= k_jump_threshold;
    const double spread = c.mu_p95 - c.mu_p5;
    const bool s = spread >= mu_spread_threshold;
    if (std::abs(c.slip_rate - rate_threshold) < borderline_errors * c.slip_rate_se)
        c.borderline_rules.push_back("slip_rate");
    if (c.slips > 0 &&
        !(std::abs(std::log10(c.k_jump) - std::log10(k_jump_threshold)) >=
          borderline_errors * c.k_jump_log_se))  // an infinite error (one slip) is borderline
        c.borderline_rules.push_back("k_jump");
    if (std::abs(spread - mu_spread_threshold) < borderline_errors * c.mu_spread_se)
        c.borderline_rules.push_back("mu_spread");
    c.borderline = !c.borderline_rules.empty();
    const int votes = int(a) + int(b) + int(s);
    c.regime = votes == 3   ? Regime::stick_slip
               : votes == 0 ? Regime::steady_sliding
                            : Regime::transitional;
}

}  // namespace

std::string regime_name(Regime r) {
    switch (r) {
    case Regime::stick_slip:
        return "stick-slip";
    case Regime::steady_sliding:
        return "steady sliding";
    case Regime::transitional:
        return "transitional";
    }
    return "";
}

std::vector<double> k_jumps(const std::vector<double>& t, const std::vector<double>& k,
                            const std::vector<std::pair<double, double>>& slips) {
    const double within = SlipRule{}.within;
    std::vector<double> outside, peaks;
    for (size_t i = 0; i < t.size(); ++i) {
        bool in_slip = false;
        for (const auto& [a, b] : slips)
            in_slip = in_slip || (t[i] >= a - within && t[i] <= b + k_background_after);
        if (!in_slip) outside.push_back(k[i]);
    }
    const double background = median50(outside.empty() ? k : outside);
    for (const auto& [a, b] : slips) {
        double peak = -std::numeric_limits<double>::infinity();
        for (size_t i = 0; i < t.size(); ++i)
            if (t[i] >= a && t[i] <= b + within) peak = std::max(peak, k[i]);
        peaks.push_back(peak);
    }
    std::vector<double> jumps;
    if (background > 0)
        for (double peak : peaks) jumps.push_back(peak / background);
    return jumps;
}

RegimeCell classify_regime(const Series& s, double shear_start, double shear_end,
                           double drive_distance) {
    RegimeCell c;
    c.window_begin = 0.5 * (shear_start + shear_end);
    c.window_end = shear_end;
    c.window_distance = 0.5 * drive_distance;
    const Window w = window_of(s, c.window_begin, c.window_end);
    const auto events = slips(w.t, w.mu);
    c.slips = static_cast<int>(events.size());
    c.slip_rate = c.slips / c.window_distance;
    c.slip_rate_se = std::sqrt(std::max(1.0, double(c.slips))) / c.window_distance;
    const std::vector<double> jumps = k_jumps(w.t, w.k, events);
    if (!jumps.empty()) {
        c.k_jump = median50(jumps);
        std::vector<double> logs;
        for (double j : jumps) logs.push_back(std::log10(j));
        c.k_jump_log_se = logs.size() < 2 ? std::numeric_limits<double>::infinity()
                                          : 1.2533 * sample_deviation(logs) /
                                                std::sqrt(static_cast<double>(logs.size()));
    }
    c.mu_p5 = percentile(w.mu, 5);
    c.mu_p50 = percentile(w.mu, 50);
    c.mu_p95 = percentile(w.mu, 95);
    c.mu_spread_se = spread_error(w, c.window_begin, c.window_end);
    c.sigma_p5 = percentile(w.sigma, 5);
    c.sigma_p95 = percentile(w.sigma, 95);
    apply_rules(c);
    return c;
}

}  // namespace gouge::measure
