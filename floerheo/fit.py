"""Least-squares fits of mu(I) and phi(I) with standard errors, covariance and a 95 % band
(spec section 7). Points are weighted by their block-averaged standard errors; the
covariance is scaled by the reduced chi-square, so scatter beyond the error bars
widens the band instead of being hidden."""

from __future__ import annotations

import numpy as np
import pandas as pd
from scipy import optimize, stats

from . import rheologies


def _usable(df: pd.DataFrame, y: str, y_se: str) -> pd.DataFrame:
    ok = (df.inertial_number > 0) & np.isfinite(df.inertial_number) & np.isfinite(df[y])
    return df[ok].assign(_sigma=lambda d: np.where(np.isfinite(d[y_se]) & (d[y_se] > 0), d[y_se],
                                                   np.nanmedian(d[y_se][d[y_se] > 0]) if (d[y_se] > 0).any() else 1.0))


def _fit(model, names, x, y, sigma, p0, bounds) -> dict:
    n, k = len(x), len(names)
    if n <= k:
        return {"status": f"not fitted: {n} usable points for {k} parameters", "n_points": int(n)}
    popt, pcov = optimize.curve_fit(model, x, y, p0=p0, sigma=sigma, absolute_sigma=False,
                                    bounds=bounds, maxfev=20000)
    resid = (y - model(x, *popt)) / sigma
    lo, hi = bounds
    at_bound = [name for name, v, a, b in zip(names, popt, lo, hi)
                if np.isclose(v, a, rtol=1e-6, atol=1e-12) or np.isclose(v, b, rtol=1e-6, atol=1e-12)]
    status = "ok" if not at_bound else (
        f"ok, but {', '.join(at_bound)} at the bound of the search: the data do not constrain "
        f"{'it' if len(at_bound) == 1 else 'them'} (flat or too narrow in I)")
    out = {"status": status, "n_points": int(n), "parameters_at_bound": at_bound,
           "reduced_chi2": float(np.sum(resid**2) / (n - k)),
           "covariance": pcov.tolist(), "parameters": list(names)}
    for name, val, se in zip(names, popt, np.sqrt(np.diag(pcov))):
        out[name] = float(val)
        out[f"{name}_se"] = float(se)
    return out


def confidence_band(model, params: dict, x, level: float = 0.95):
    """Pointwise confidence band of a fitted curve by the delta method [lower, upper]."""
    names = params["parameters"]
    p = np.array([params[k] for k in names])
    cov = np.array(params["covariance"])
    x = np.asarray(x, dtype=float)
    f0 = model(x, *p)
    jac = np.empty((x.size, p.size))
    for j in range(p.size):
        step = 1e-6 * max(abs(p[j]), 1e-12)
        dp = np.zeros_like(p)
        dp[j] = step
        jac[:, j] = (model(x, *(p + dp)) - model(x, *(p - dp))) / (2 * step)
    half = stats.t.ppf(0.5 + level / 2, max(params["n_points"] - p.size, 1)) * np.sqrt(
        np.einsum("ij,jk,ik->i", jac, cov, jac))
    return f0 - half, f0 + half


def fit_mu_of_I(df: pd.DataFrame) -> dict:
    d = _usable(df, "mu", "mu_se")
    if len(d) == 0:
        return {"status": "not fitted: no point with I > 0", "n_points": 0}
    x, y = d.inertial_number.to_numpy(), d.mu.to_numpy()
    p0 = [max(float(np.min(y)), 0.0), float(np.max(y)) + 0.05, float(np.median(x))]
    res = _fit(rheologies.mu_of_I, ["mu_0", "mu_inf", "I_0"], x, y, d._sigma.to_numpy(), p0,
               ([-1.0, -1.0, 1e-9], [3.0, 10.0, 1e3]))
    res["n_excluded"] = int(len(df) - len(d))
    res["model"] = "mu = mu_0 + (mu_inf - mu_0) / (I_0 / I + 1)"
    return res


def fit_phi_of_I(df: pd.DataFrame) -> dict:
    d = _usable(df, "phi", "phi_se")
    if len(d) == 0:
        return {"linear": {"status": "not fitted: no point with I > 0", "n_points": 0},
                "tanh": {"status": "not fitted: no point with I > 0", "n_points": 0}}
    x, y, s = d.inertial_number.to_numpy(), d.phi.to_numpy(), d._sigma.to_numpy()
    lin = _fit(rheologies.phi_linear, ["phi_0", "c_phi"], x, y, s, [float(np.max(y)), 0.1],
               ([0.0, -10.0], [1.0, 100.0]))
    lin["model"] = "phi = phi_0 - c_phi I"
    tanh = _fit(rheologies.phi_tanh, ["phi_0", "c_1", "c_2"], x, y, s, [float(np.max(y)), 0.1, 1.0],
                ([0.0, -1.0, 1e-6], [1.0, 1.0, 1e3]))
    tanh["model"] = "phi = phi_0 - c_1 tanh(c_2 I^(1/2))"
    return {"linear": lin, "tanh": tanh, "n_excluded": int(len(df) - len(d))}
