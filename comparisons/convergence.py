"""Observed orders of convergence and plain verdicts, shared by every comparison (book 6.3: accuracy is measured)."""

from __future__ import annotations

import numpy as np

MIN_ORDER = 0.1  # a fitted order below this is an error that does not fall, however small its uncertainty


def observed_order(x, err) -> dict:
    """Fit |err| = C x^(-p) (x = N^(1/2), a resolution): p, its standard error from the least-squares fit, and
    with four or more points also |err| = a + C x^(-p) (a floor). `converges` is p - 2 sigma > 0 and no change of
    sign: an error that passes through zero between runs has no order (`crosses_zero`)."""
    signed = np.asarray(err, float)
    x, err = np.asarray(x, float), np.abs(signed)
    ok = np.isfinite(err) & (err > 0)
    x, err, signed = x[ok], err[ok], signed[ok]
    crosses = bool(signed.size and signed.min() < 0 < signed.max())
    out = {"points": int(x.size), "order": float("nan"), "order_sigma": float("nan"), "floor": float("nan"),
           "converges": False, "crosses_zero": crosses}
    if x.size < 2 or np.ptp(x) == 0:
        return out
    A = np.column_stack([np.ones_like(x), -np.log(x)])
    coef, res, *_ = np.linalg.lstsq(A, np.log(err), rcond=None)
    out["order"] = float(coef[1])
    if x.size > 2:
        resid = np.log(err) - A @ coef
        s2 = float(resid @ resid) / (x.size - 2)
        out["order_sigma"] = float(np.sqrt(s2 * np.linalg.inv(A.T @ A)[1, 1]))
        # an error that stays put (a lattice sum's at fixed h/dx) fits p = 0 exactly: that is no convergence
        out["converges"] = bool(out["order"] - 2.0 * out["order_sigma"] > 0 and out["order"] > MIN_ORDER) and not crosses
    if x.size >= 4:
        from scipy.optimize import curve_fit

        try:
            (a, C, p), _ = curve_fit(lambda x, a, C, p: a + C * x ** (-p), x, err,
                                     p0=(0.5 * err.min(), err.max() * x.min() ** out["order"], out["order"]),
                                     maxfev=20000)
            out.update({"floor": float(a), "order_with_floor": float(p)})
        except (RuntimeError, ValueError):
            pass
    return out


def verdict(name: str, fit: dict) -> str:
    """A plain sentence about a sweep's convergence."""
    p, s = fit["order"], fit["order_sigma"]
    if fit["points"] < 3:
        return f"{name}: {fit['points']} points, too few for an order with an uncertainty"
    if fit["crosses_zero"]:
        return f"{name}: the error changes sign across the runs (it passes through zero), so it has no order"
    if fit["converges"]:
        return f"{name}: converges, observed order {p:.2f} +- {s:.2f} in N^(1/2)"
    return f"{name}: does not converge over these runs (fitted order {p:.2f} +- {s:.2f} in N^(1/2))"
