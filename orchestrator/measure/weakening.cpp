#include "measure/weakening.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace gouge::measure {

namespace {

constexpr double nan = std::numeric_limits<double>::quiet_NaN();
constexpr double slack = 1e-9;  // t0: window ends that miss the samples by round-off

// Integral of the piecewise-linear d from t[0] to any x in [t[0], t.back()], from the cumulative
// trapezoid sums at the samples.
class Integral {
public:
    Integral(const std::vector<double>& t, const std::vector<double>& d) : t_(t), d_(d) {
        cum_.assign(t.size(), 0.0);
        for (size_t k = 1; k < t.size(); ++k)
            cum_[k] = cum_[k - 1] + 0.5 * (d[k] + d[k - 1]) * (t[k] - t[k - 1]);
    }
    bool covers(double a, double b) const {
        return t_.size() >= 2 && a >= t_.front() - slack && b <= t_.back() + slack;
    }
    double to(double x) const {
        x = std::clamp(x, t_.front(), t_.back());
        size_t j = static_cast<size_t>(std::upper_bound(t_.begin(), t_.end(), x) - t_.begin());
        j = std::clamp<size_t>(j, 1, t_.size() - 1) - 1;  // segment [t_j, t_j+1] holding x
        const double h = t_[j + 1] - t_[j];
        const double s = x - t_[j];
        const double dx = h > 0 ? d_[j] + (d_[j + 1] - d_[j]) * s / h : d_[j];
        return cum_[j] + 0.5 * (d_[j] + dx) * s;
    }
    double mean(double a, double b) const { return (to(b) - to(a)) / (b - a); }

private:
    const std::vector<double>& t_;
    const std::vector<double>& d_;
    std::vector<double> cum_;
};

}  // namespace

double interval_mean(const std::vector<double>& t, const std::vector<double>& d, double a,
                     double b) {
    const Integral in(t, d);
    if (!(b > a) || !in.covers(a, b)) return nan;
    return in.mean(a, b);
}

double max_moving_mean(const std::vector<double>& t, const std::vector<double>& d, double span,
                       double lo, double hi) {
    const Integral in(t, d);
    double best = -std::numeric_limits<double>::infinity();
    for (double c : t) {
        if (c < lo || c > hi || !in.covers(c - 0.5 * span, c + 0.5 * span)) continue;
        best = std::max(best, in.mean(c - 0.5 * span, c + 0.5 * span));
    }
    return std::isfinite(best) ? best : nan;
}

double twin_spread(const std::vector<double>& v) {
    if (v.empty()) return nan;
    double s = 0;
    for (double x : v) s += x * x;
    return std::sqrt(s / static_cast<double>(v.size()));
}

std::optional<double> threshold_amplitude(const std::vector<double>& amplitudes,
                                          const std::vector<double>& values, double floor) {
    if (!std::isfinite(floor)) return std::nullopt;
    std::optional<double> found;
    for (size_t k = amplitudes.size(); k-- > 0;) {  // from the top: all above must stay above
        if (!(values[k] > floor)) break;
        found = amplitudes[k];
    }
    return found;
}

}  // namespace gouge::measure
