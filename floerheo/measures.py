"""What the published study set out to measure, from a sweep's reduced rows (``rheology.csv``,
one row per theta step or rate) and velocity profiles (``profiles.csv``): one function per
quantity, each a table whose ``status`` column says when a value is transient (from unsteady
rows), quasi-static (the cell did not flow there) or not reached by the sweep.

- :func:`flow_onset`: the theta at which each wall-cell run group starts to flow;
- :func:`rate_at_stress`: gamma_dot at a fixed shear stress tau^c = ratio x p;
- :func:`stress_at_rate`: tau^c at a fixed gamma_dot;
- :func:`profile_shape`: var(u2)/var(u1) over the layer and the shear-band width, per step;
- :func:`reached`: the range of gamma_dot and I each version reaches;
- :func:`outside_band`: the points outside the mu(I) law's 95 % band, per floe set;
- :func:`length_collapse`: the scatter of all floe sets' mu(I) about one law for each length in I.

"Flowing" is the reduce stage's ``quasi_static`` flag (False: the top body moved beyond its
noise), "steady" its ``steady`` flag; only ``usable`` rows give rates and stresses.
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from . import fit, rheologies

# One run group: a floe set at one pressure and forcing version in one shear mode.
GROUP = ["shear_mode", "alpha", "beta", "pressure_target_Pa", "version"]

# The lengths d in I = d gamma_dot sqrt(rho / p) that the reduce stage writes (column of the
# inertial number, what the length is).
LENGTHS = {"inertial_number_closed_form": "closed-form d_a (untruncated FSD)",
           "inertial_number_truncated": "truncated d_a (the FSD's cut-offs)",
           "inertial_number_sample": "sample d_a (the floes drawn)",
           "inertial_number_branch": "mean branch length of contacts (the window's touching floes)"}


def sheared(rows: pd.DataFrame) -> pd.DataFrame:
    """The rows of steps that shear the cell: every Lees-Edwards row, wall rows at theta > 0 (at
    theta = 0 nothing shears the wall cell, and a top body that moves is the pack settling under
    its load: no rate of a flow)."""
    return rows[(rows.shear_mode != "wall") | (rows.theta_deg > 0)]


def _groups(rows: pd.DataFrame, mode: str | None = None):
    d = rows if mode is None else rows[rows.shear_mode == mode]
    return d.groupby(GROUP, sort=True)


def _status(bracket: pd.DataFrame) -> str:
    """'steady', or why a value interpolated between ``bracket``'s rows is not a steady one."""
    if bracket.quasi_static.any():
        return "quasi-static"
    return "steady" if bracket.steady.all() else "transient"


def flow_onset(rows: pd.DataFrame) -> pd.DataFrame:
    """Per wall-cell run group: the first theta step at which the cell flows (``first_flowing_deg``)
    and the theta from which it flows at every later step (``flowing_from_deg``, NaN: not up to
    the last step ``theta_max_deg``); ``n_flowing`` of ``n_steps``. A cell that flows at a step and
    stops again at the next is intermittent there: the two thetas differ. theta = 0 is left out
    (:func:`sheared`)."""
    out = []
    for key, g in _groups(sheared(rows), "wall"):
        g = g.sort_values("theta_deg")
        flowing = ~g.quasi_static.to_numpy(dtype=bool)
        theta = g.theta_deg.to_numpy()
        stops = np.flatnonzero(~flowing)
        sustained = theta[stops[-1] + 1] if stops.size and stops[-1] + 1 < theta.size else (
            theta[0] if not stops.size else np.nan)
        out.append({**dict(zip(GROUP, key)), "first_flowing_deg": theta[flowing][0] if flowing.any() else np.nan,
                    "flowing_from_deg": sustained, "theta_max_deg": theta[-1], "n_flowing": int(flowing.sum()),
                    "n_steps": int(theta.size)})
    return pd.DataFrame(out)


def rate_at_stress(rows: pd.DataFrame, stress_ratio: float) -> pd.DataFrame:
    """Per wall-cell run group: gamma_dot [1/s] where the measured tau^c crosses ``stress_ratio`` x
    the target pressure, linear in tau^c between the two theta steps that bracket it (the first
    crossing). NaN with the status 'not reached' outside the group's tau^c range, and with
    'quasi-static' where a bracketing step did not flow (its rate is below the cell's resolution)."""
    out = []
    for key, g in _groups(rows[rows.usable.astype(bool)], "wall"):
        g = g.sort_values("theta_deg")
        tau_star = stress_ratio * key[GROUP.index("pressure_target_Pa")]
        tau = g.tau_c_Pa.to_numpy()
        cross = np.flatnonzero((tau[:-1] - tau_star) * (tau[1:] - tau_star) <= 0)
        row = {**dict(zip(GROUP, key)), "tau_c_Pa": tau_star, "gamma_dot_per_s": np.nan, "theta_deg": np.nan}
        if not cross.size:
            out.append({**row, "status": "not reached"})
            continue
        pair = g.iloc[[cross[0], cross[0] + 1]]
        status = _status(pair)
        w = (tau_star - tau[cross[0]]) / (tau[cross[0] + 1] - tau[cross[0]]) if tau[cross[0] + 1] != tau[cross[0]] else 0.0
        theta = float(pair.theta_deg.iloc[0] + w * (pair.theta_deg.iloc[1] - pair.theta_deg.iloc[0]))
        rate = float(pair.gamma_dot_per_s.iloc[0] + w * (pair.gamma_dot_per_s.iloc[1] - pair.gamma_dot_per_s.iloc[0]))
        out.append({**row, "theta_deg": theta, "gamma_dot_per_s": np.nan if status == "quasi-static" else rate,
                    "status": status})
    return pd.DataFrame(out)


def stress_at_rate(rows: pd.DataFrame, gamma_dot_per_s: float) -> pd.DataFrame:
    """Per run group: tau^c [Pa] at ``gamma_dot_per_s``, linear in log gamma_dot between the two
    flowing usable rows nearest to it on either side (rows ordered by gamma_dot). NaN with 'not
    reached' where the group's flowing rows do not span the rate (:func:`sheared` rows only)."""
    out = []
    rows = sheared(rows)
    for key, g in _groups(rows[rows.usable.astype(bool) & ~rows.quasi_static.astype(bool)
                               & (rows.gamma_dot_per_s > 0)]):
        g = g.sort_values("gamma_dot_per_s")
        rate = g.gamma_dot_per_s.to_numpy()
        row = {**dict(zip(GROUP, key)), "gamma_dot_per_s": gamma_dot_per_s, "tau_c_Pa": np.nan,
               "n_flowing": int(len(g))}
        if not rate[0] <= gamma_dot_per_s <= rate[-1]:
            out.append({**row, "status": "not reached"})
            continue
        hi = min(int(np.searchsorted(rate, gamma_dot_per_s)), len(rate) - 1)
        lo = max(hi - 1, 0)
        pair = g.iloc[[lo, hi]]
        x = np.log(rate[[lo, hi]])
        w = 0.0 if x[1] == x[0] else (np.log(gamma_dot_per_s) - x[0]) / (x[1] - x[0])
        tau = pair.tau_c_Pa.to_numpy()
        out.append({**row, "tau_c_Pa": float(tau[0] + w * (tau[1] - tau[0])), "status": _status(pair)})
    return pd.DataFrame(out)


def band_width(x2_over_H, u1, low: float = 0.1, high: float = 0.9) -> float:
    """Width of the shear band [fraction of the layer height]: the distance in x2 over which the
    mean velocity u1 rises from ``low`` to ``high`` of its rise across the layer (from the lowest
    to the highest bin), on the running maximum of the profile (noise cannot cross back). NaN
    where u1 does not rise."""
    order = np.argsort(x2_over_H)
    x, u = np.asarray(x2_over_H, dtype=float)[order], np.asarray(u1, dtype=float)[order]
    rise = u[-1] - u[0]
    if not rise > 0:
        return np.nan
    s = np.maximum.accumulate((u - u[0]) / rise)
    first = [int(np.argmax(s >= level)) for level in (low, high)]
    # Linear between the bin before each first crossing and the crossing bin.
    xs = [x[k] if k == 0 else x[k - 1] + (level - s[k - 1]) / (s[k] - s[k - 1]) * (x[k] - x[k - 1])
          for k, level in zip(first, (low, high))]
    return float(xs[1] - xs[0])


# The layer's interior [x2 / H] over which var(u2)/var(u1) is averaged: the bins next to the
# frozen bottom and the rigid top hold floes rattling against a wall (var(u2) up to 5x var(u1)
# there in the 9 049-floe set, against ~1 inside).
INTERIOR = (0.1, 0.9)


def profile_shape(profiles: pd.DataFrame, rows: pd.DataFrame) -> pd.DataFrame:
    """Per run group and theta step (wall cell): var(u2)/var(u1) in the layer's interior
    (:data:`INTERIOR`; the sample-weighted variances of its bins, ``var_ratio``) and the
    shear-band width :func:`band_width` as a fraction of the layer height and in sample d_a; with
    the row's flags (a quasi-static step's profile is noise: its width means nothing)."""
    out = []
    flags = rows.set_index(GROUP + ["theta_index"])
    for key, g in profiles[profiles.shear_mode == "wall"].groupby(GROUP + ["theta_index"], sort=True):
        inner = g[(g.x2_over_H > INTERIOR[0]) & (g.x2_over_H < INTERIOR[1])]
        n = inner.n_samples.to_numpy(dtype=float)
        width = band_width(g.x2_over_H, g.u1_m_s)
        height_m = float(np.median(g.x2_m / g.x2_over_H))
        r = flags.loc[key] if key in flags.index else None
        out.append({**dict(zip(GROUP + ["theta_index"], key)), "theta_deg": float(g.theta_deg.iloc[0]),
                    "var_ratio": float(np.sum(n * inner.var_u2_m2_s2) / np.sum(n * inner.var_u1_m2_s2)),
                    "band_width_over_H": width, "band_width_over_d_a": width * height_m / float(g.d_a_sample_m.iloc[0]),
                    "quasi_static": bool(r.quasi_static) if r is not None else True,
                    "steady": bool(r.steady) if r is not None else False})
    return pd.DataFrame(out)


def reached(rows: pd.DataFrame) -> pd.DataFrame:
    """Per version and shear mode: the range of gamma_dot [1/s] and I over the flowing usable rows,
    and over those that are also steady (:func:`sheared` rows)."""
    out = []
    rows = sheared(rows)
    base = rows[rows.usable.astype(bool) & ~rows.quasi_static.astype(bool) & (rows.gamma_dot_per_s > 0)]
    for (mode, version), g in base.groupby(["shear_mode", "version"], sort=True):
        s = g[g.steady.astype(bool)]
        out.append({"shear_mode": mode, "version": version, "n_flowing": int(len(g)), "n_steady": int(len(s)),
                    "gamma_dot_min_per_s": g.gamma_dot_per_s.min(), "gamma_dot_max_per_s": g.gamma_dot_per_s.max(),
                    "I_min": g.inertial_number.min(), "I_max": g.inertial_number.max(),
                    "steady_gamma_dot_min_per_s": s.gamma_dot_per_s.min(), "steady_gamma_dot_max_per_s":
                        s.gamma_dot_per_s.max(), "steady_I_min": s.inertial_number.min(),
                    "steady_I_max": s.inertial_number.max()})
    return pd.DataFrame(out)


def outside_band(rows: pd.DataFrame, mu_fit: dict) -> pd.DataFrame:
    """The points a mu(I) fit took (fit.points_used), each against the law's 95 % band at its I
    (with its floe set's offset where the law has one): one row per floe set, how many of its
    points lie outside. Empty where the fit made no law."""
    if not all(k in mu_fit for k in fit.MU_PARAMETERS):
        return pd.DataFrame(columns=["floe_set", "n_points", "n_outside"])
    d = fit.points_used(rows, mu_fit, "mu")
    lo, hi = fit.confidence_band(rheologies.mu_of_I, mu_fit, d.inertial_number.to_numpy())
    mu = d.mu.to_numpy() - fit.row_offsets(mu_fit, d)
    frame = pd.DataFrame({"floe_set": fit.floe_sets(d).to_numpy(), "outside": (mu < lo) | (mu > hi)})
    return (frame.groupby("floe_set").outside.agg(n_points="size", n_outside="sum").reset_index())


def length_collapse(rows: pd.DataFrame, min_p_value: float = fit.MIN_P_VALUE) -> pd.DataFrame:
    """For each length of :data:`LENGTHS`: one mu(I) law (no floe-set offsets) fitted to the same
    points with I from that length, and its scatter: the reduced chi-square and the rms of
    (mu - law) / mu_se, sqrt(chi2 / n) of the fit. The length whose law leaves the least scatter collapses the floe sets
    best; the fit's status says whether any does within the errors."""
    out = []
    for column, what in LENGTHS.items():
        if column not in rows:
            continue
        d = rows.assign(inertial_number=rows[column])
        res = fit.fit_mu_of_I(d, min_p_value=min_p_value)
        n = res.get("n_points", 0)
        out.append({"length": what, "I_column": column, "n_points": n,
                    "n_floe_sets": int(fit.floe_sets(fit.points_used(d, res, "mu")).nunique()) if n else 0,
                    "status": res.get("status", "not fitted"), "reduced_chi2": res.get("reduced_chi2", np.nan),
                    "rms_z": float(np.sqrt(res["chi2"] / n)) if "chi2" in res else np.nan})
    return pd.DataFrame(out)
