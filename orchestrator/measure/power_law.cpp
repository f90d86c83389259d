#include "measure/power_law.hpp"

#include <cmath>
#include <limits>

namespace gouge::measure {

PowerLawFit power_law_fit(const std::vector<double>& x, const std::vector<double>& y) {
    constexpr double nan = std::numeric_limits<double>::quiet_NaN();
    std::vector<double> lx, ly;
    for (size_t k = 0; k < x.size() && k < y.size(); ++k)
        if (std::isfinite(x[k]) && std::isfinite(y[k]) && x[k] > 0 && y[k] > 0)
            lx.push_back(std::log10(x[k])), ly.push_back(std::log10(y[k]));
    PowerLawFit f{static_cast<int>(lx.size()), nan, nan, nan, nan};
    if (f.n < 2) return f;
    double mx = 0, my = 0;
    for (size_t k = 0; k < lx.size(); ++k) mx += lx[k], my += ly[k];
    mx /= f.n, my /= f.n;
    double sxx = 0, sxy = 0, syy = 0;
    for (size_t k = 0; k < lx.size(); ++k) {
        sxx += (lx[k] - mx) * (lx[k] - mx);
        sxy += (lx[k] - mx) * (ly[k] - my);
        syy += (ly[k] - my) * (ly[k] - my);
    }
    if (!(sxx > 0)) return f;
    f.b = sxy / sxx;
    f.a = my - f.b * mx;
    double ssr = 0;
    for (size_t k = 0; k < lx.size(); ++k) {
        const double r = ly[k] - (f.a + f.b * lx[k]);
        ssr += r * r;
    }
    if (f.n >= 3) f.b_err = std::sqrt(ssr / (f.n - 2) / sxx);
    if (syy > 0) f.r2 = 1.0 - ssr / syy;
    return f;
}

}  // namespace gouge::measure
