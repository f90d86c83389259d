#pragma once
// The power law y = 10^a x^b by ordinary least squares on log10 values (the exponent b of the
// paper's E ∝ Δτ^b; reports/fit.py is the same fit for the figures). Only the pairs with both
// x > 0 and y > 0 and finite enter.

#include <vector>

namespace gouge::measure {

struct PowerLawFit {
    int n = 0;         // pairs used
    double a = 0;      // intercept, log10
    double b = 0;      // exponent
    double b_err = 0;  // standard error of b (residual variance on n - 2 degrees of freedom);
                       // NaN for n < 3
    double r2 = 0;     // coefficient of determination in log space (NaN: undefined)
};

// NaN a, b, b_err and r2 with fewer than 2 usable pairs or all x equal.
PowerLawFit power_law_fit(const std::vector<double>& x, const std::vector<double>& y);

}  // namespace gouge::measure
