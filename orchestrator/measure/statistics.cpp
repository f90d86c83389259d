#include "measure/statistics.hpp"

#include <algorithm>
#include <cmath>

namespace gouge::measure {

namespace {

void keep_finite(std::vector<double>& v) {
    std::erase_if(v, [](double x) { return !std::isfinite(x); });
}

}  // namespace

double median(std::vector<double> v) {
    keep_finite(v);
    if (v.empty()) return NAN;
    std::sort(v.begin(), v.end());
    const size_t n = v.size();
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

double percentile(std::vector<double> x, double p) {
    keep_finite(x);
    if (x.empty()) return NAN;
    std::sort(x.begin(), x.end());
    const double pos = p / 100.0 * static_cast<double>(x.size() - 1);
    const size_t lo = static_cast<size_t>(std::floor(pos));
    const size_t hi = std::min(lo + 1, x.size() - 1);
    return x[lo] + (pos - static_cast<double>(lo)) * (x[hi] - x[lo]);
}

}  // namespace gouge::measure
