"""Power-law fit y = 10**a * x**b by ordinary least squares on log10 values.

Used for the energy release vs shear stress drop relation (paper Fig. 10: E ~ dtau^2).
Only pairs with both x > 0 and y > 0 (and finite) enter the fit; the rest are counted as dropped.
"""
import math

import numpy as np


def power_law_fit(x, y):
    """Fit log10(y) = a + b log10(x) over the pairs where both are finite and > 0.

    Returns a dict:
      a, b           intercept and exponent
      a_err, b_err   standard errors (OLS, residual variance with n - 2 degrees of freedom);
                     NaN when n < 3 (no residual degrees of freedom)
      n              number of pairs used; dropped: pairs left out (non-positive or non-finite)
      r2             coefficient of determination in log space (NaN if undefined)
      rms            residual standard deviation in log10 units (NaN when n < 3)
    Raises ValueError when fewer than 2 usable pairs remain or all x are equal.
    """
    x = np.asarray(x, dtype=float).ravel()
    y = np.asarray(y, dtype=float).ravel()
    if x.shape != y.shape:
        raise ValueError("x and y must have the same length (%d vs %d)" % (x.size, y.size))
    ok = np.isfinite(x) & np.isfinite(y) & (x > 0) & (y > 0)
    n = int(ok.sum())
    if n < 2:
        raise ValueError("a power-law fit needs at least 2 pairs with x > 0 and y > 0 (have %d)" % n)
    lx, ly = np.log10(x[ok]), np.log10(y[ok])
    mx, my = lx.mean(), ly.mean()
    sxx = float(((lx - mx) ** 2).sum())
    if sxx <= 0:
        raise ValueError("a power-law fit needs at least two distinct x values")
    b = float(((lx - mx) * (ly - my)).sum() / sxx)
    a = float(my - b * mx)
    resid = ly - (a + b * lx)
    ssr = float((resid ** 2).sum())
    syy = float(((ly - my) ** 2).sum())
    if n >= 3:
        s2 = ssr / (n - 2)
        b_err = math.sqrt(s2 / sxx)
        a_err = math.sqrt(s2 * (1.0 / n + mx * mx / sxx))
        rms = math.sqrt(s2)
    else:
        b_err = a_err = rms = float("nan")
    r2 = 1.0 - ssr / syy if syy > 0 else float("nan")
    return {"a": a, "b": b, "a_err": a_err, "b_err": b_err, "n": n,
            "dropped": int(x.size - n), "r2": r2, "rms": rms}
