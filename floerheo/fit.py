"""Least-squares fits of mu(I) and phi(I) with standard errors, covariance and a 95 % band
(spec section 7).

Which rows of ``rheology.csv`` a fit uses is decided in one place, :func:`select_points`, and
which shear mode's rows make the law in :func:`law_shear_modes` (``fit.law_shear_mode``; the
other mode's rows are compared with the law row by row, :func:`compare_rows`). With
``fit.floe_set_offsets`` the mu(I) law carries a constant per floe set, summing to zero (the law
of the average floe set), and a chi-square difference test says whether the sets differ. Points
are weighted by their block-averaged standard errors. The covariance is that of
the stated errors (absolute sigma) scaled by max(1, reduced chi2) (``covariance_scale_factor``):
scatter beyond the error bars widens the band instead of being hidden, and scatter below them
never narrows it (a reduced chi-square below 1 on a few points is as likely chance as
overstated errors, so the error bars the data gave are kept). A fit's ``status`` is ``ok`` only when the model
describes the points within their errors (goodness of fit: the chi-square's p-value, the
chance of a worse fit were the model right, is at least ``fit.min_p_value``) and every
parameter is constrained (:func:`_problems`); otherwise it says what is wrong ("poor fit: ...",
"not constrained: ...") and the JSON still holds the numbers. Parameters beyond the range
of the measured points are listed in ``extrapolated``. A law holds over the I range of the
points it was fitted to (``I_range_used``) only: ``valid_for`` says so, and the figures draw it
there only. ``pooled`` counts the shear modes and drag models (:func:`drag_model`) among the
points; ``by_mode`` refits each shear mode alone and ``mode_comparison`` compares the two
modes' laws where their I ranges overlap."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pandas as pd
from scipy import optimize, stats

from . import rheologies

# A parameter counts as constrained when its standard error is below this fraction of
# its magnitude (0.5: the estimate is at least two standard errors from zero).
MAX_RELATIVE_SE = 0.5

# The default of fit.min_p_value (config schema; a test checks they agree): a fit whose
# chi-square p-value is below it does not describe its points within their errors.
MIN_P_VALUE = 1e-3

# The floe sets differ (floe_sets_differ) when the p-value of the chi-square difference of the
# common law against the law with floe-set offsets is below this.
FLOE_SETS_DIFFER_P = 0.05

# fit.law_shear_mode: which shear modes' rows a law is fitted to (law_shear_modes).
LAW_SHEAR_MODES = ("auto", "lees_edwards", "wall", "pooled")

# How the covariance is scaled (the fit JSON's covariance_scaling).
COVARIANCE_SCALING = ("max(1, reduced chi2) x the covariance of the stated standard errors: widened by "
                      "scatter beyond the error bars, never narrowed below what the error bars give")

# The ocean drag a row felt (the decks: inputs/shear_wall.lmp, inputs/shear_lees_edwards.lmp),
# by forcing version and shear mode.
DRAG_MODELS = {("A", "wall"): "none", ("A", "lees_edwards"): "none",
               ("B", "wall"): "ocean at rest (drag on the mean flow)",
               ("B", "lees_edwards"): "ocean moving with the mean shear (drag on fluctuations only)"}


def drag_model(version: str, shear_mode: str) -> str:
    """The ocean drag of a row of ``version`` and ``shear_mode`` (DRAG_MODELS)."""
    return DRAG_MODELS.get((str(version), str(shear_mode)), f"unknown (version {version}, {shear_mode})")


def pooled(d: pd.DataFrame) -> dict:
    """How many of the points ``d`` come from each shear mode and each drag model (columns
    ``shear_mode`` and ``version``; a table without them counts as one unnamed mode)."""
    if "shear_mode" not in d or "version" not in d:
        return {"shear_modes": {}, "drag_models": {}}
    models = pd.Series([drag_model(v, m) for v, m in zip(d.version, d.shear_mode)])
    return {"shear_modes": {str(k): int(n) for k, n in d.shear_mode.value_counts().sort_index().items()},
            "drag_models": {str(k): int(n) for k, n in models.value_counts().sort_index().items()}}


MU_PARAMETERS = ["mu_0", "mu_inf", "I_0"]
MU_MODEL = "mu = mu_0 + (mu_inf - mu_0) / (I_0 / I + 1)"

SELECTION_COLUMNS = ("usable", "unusable_reason", "steady", "quasi_static", "inertial_number")


def select_points(df: pd.DataFrame, y: str = "mu", include_unsteady: bool = False,
                  include_quasi_static: bool = False) -> tuple[pd.DataFrame, dict]:
    """The rows a fit of ``y`` against I uses, and how many rows each criterion removed.

    Criteria, applied in this order (each count is taken among the rows the earlier ones left):
    ``not usable`` (the reduction's ``usable`` flag, broken down by ``unusable_reason``),
    ``quasi-static`` (unless ``include_quasi_static``), ``not steady`` (unless
    ``include_unsteady``), ``I <= 0`` (no place on a log-I law), and
    ``no positive finite {y}_se`` (a zero or missing error bar would get infinite weight)."""
    missing = [c for c in (*SELECTION_COLUMNS, y, f"{y}_se") if c not in df]
    if missing:
        raise ValueError(f"rheology table lacks the column(s) {', '.join(missing)} that the fit "
                         "selection needs (written by the reduction)")
    usable = df.usable.astype(bool)
    reasons = df.loc[~usable, "unusable_reason"].fillna("").astype(str).replace("", "no reason given")
    criteria = [("not usable", ~usable),
                ("quasi-static", df.quasi_static.astype(bool) if not include_quasi_static else None),
                ("not steady", ~df.steady.astype(bool) if not include_unsteady else None),
                ("I <= 0", ~(df.inertial_number > 0)),
                (f"no positive finite {y}_se", ~(np.isfinite(df[f"{y}_se"]) & (df[f"{y}_se"] > 0)
                                                 & np.isfinite(df[y])))]
    keep = pd.Series(True, index=df.index)
    removed = {}
    for name, drop in criteria:
        if drop is None:
            continue
        removed[name] = int((keep & drop).sum())
        keep &= ~drop
    selection = {"n_rows": int(len(df)), "removed": removed,
                 "unusable_reasons": {str(k): int(v) for k, v in reasons.value_counts().items()},
                 "include_unsteady": bool(include_unsteady),
                 "include_quasi_static": bool(include_quasi_static)}
    return df[keep], selection


def _at_bound(value, lower, upper) -> bool:
    return bool(np.isclose(value, lower, rtol=1e-6, atol=1e-12) or np.isclose(value, upper, rtol=1e-6, atol=1e-12))


def _problems(names, popt, se, lo, hi) -> list[str]:
    """What keeps the parameters from being constrained: a standard error not below
    MAX_RELATIVE_SE of the value (or not finite), or a value at a bound of the search."""
    out = []
    for name, v, s, a, b in zip(names, popt, se, lo, hi):
        if _at_bound(v, a, b):
            out.append(f"{name} = {v:.3g} at the bound of the search [{a:g}, {b:g}]")
        elif not np.isfinite(s):
            out.append(f"{name} has no finite standard error")
        elif not s < MAX_RELATIVE_SE * abs(v):
            out.append(f"{name} = {v:.3g} +- {s:.2g}: standard error not below {MAX_RELATIVE_SE:g} of the value")
    return out


def goodness_of_fit(normalised_residuals, n_parameters: int, min_p_value: float) -> dict:
    """chi2 = sum of squared residuals over their standard errors, its degrees of freedom
    n - k, reduced chi2 and p-value (the chance that a model describing the points within their
    errors fits worse); ``poor_fit`` names the failure when p < ``min_p_value``."""
    r = np.asarray(normalised_residuals, dtype=float)
    chi2, dof = float(np.sum(r**2)), int(r.size - n_parameters)
    p = float(stats.chi2.sf(chi2, dof))
    out = {"chi2": chi2, "dof": dof, "reduced_chi2": chi2 / dof, "chi2_p_value": p, "min_p_value": float(min_p_value)}
    p_text = f"p = {p:.2g}" if p > 0 else "p < 1e-300"  # chi2's tail underflows for gross misfits
    out["poor_fit"] = (f"reduced chi2 = {chi2 / dof:.3g} on {dof} degrees of freedom ({p_text} < {min_p_value:g})"
                       if not p >= min_p_value else "")
    return out


def floe_set_label(alpha: float, beta_m: float) -> str:
    """The label of a floe set in the fit JSON, e.g. 'alpha 1.2, beta 20 m'."""
    return f"alpha {alpha:g}, beta {beta_m:g} m"


def floe_sets(d: pd.DataFrame) -> pd.Series:
    """The floe set (alpha, beta) of each row as its :func:`floe_set_label` (one unnamed set for
    a table without the columns)."""
    if "alpha" not in d or "beta" not in d:
        return pd.Series("all rows", index=d.index)
    return pd.Series([floe_set_label(a, b) for a, b in zip(d.alpha, d.beta)], index=d.index)


def _with_offsets(model, k: int, sets: np.ndarray):
    """``model`` plus a constant per floe set: f(i, *law, o_1..o_{G-1}) = model(x_i, *law) + o_{set i},
    the last set's offset minus the sum of the others (they sum to zero: the law is that of the
    average floe set; without free offsets, one set of offset 0). ``xdata`` is (x, row index)."""
    def f(xi, *q):
        x, i = xi
        off = np.append(q[k:], -np.sum(q[k:]))
        return model(x, *q[:k]) + off[sets[i.astype(int)]]
    return f


@dataclass
class _Solution:
    """A weighted least-squares solution: the model with its offsets, the data and the result."""
    f: object
    xi: np.ndarray
    y: np.ndarray
    sigma: np.ndarray
    popt: np.ndarray
    pcov: np.ndarray
    labels: np.ndarray
    sets: np.ndarray

    @property
    def residuals(self) -> np.ndarray:
        return (self.y - self.f(self.xi, *self.popt)) / self.sigma


def _n_offsets(d: pd.DataFrame, offsets: bool) -> int:
    return max(floe_sets(d).nunique() - 1, 0) if offsets and len(d) else 0


def _solve(model, k: int, d: pd.DataFrame, y: str, p0, bounds, offsets: bool) -> _Solution:
    """``model`` (k parameters; with ``offsets`` plus one per floe set, :func:`_with_offsets`)
    fitted to ``d[y]`` against I, weighted by ``d[y_se]``; raises RuntimeError or ValueError when
    least squares fails."""
    x, yv, sigma = d.inertial_number.to_numpy(), d[y].to_numpy(), d[f"{y}_se"].to_numpy()
    labels, sets = np.unique(floe_sets(d).to_numpy(), return_inverse=True)
    n_off = _n_offsets(d, offsets)
    f = _with_offsets(model, k, sets if n_off else np.zeros(len(x), dtype=int))
    xi = np.vstack([x, np.arange(len(x))])
    # absolute_sigma=True: the covariance of the stated errors (scaled by the caller).
    popt, pcov = optimize.curve_fit(f, xi, yv, p0=[*p0, *np.zeros(n_off)], sigma=sigma, absolute_sigma=True,
                                    bounds=([*bounds[0], *[-1.0] * n_off], [*bounds[1], *[1.0] * n_off]),
                                    maxfev=20000)
    return _Solution(f, xi, yv, sigma, popt, pcov, labels, sets)


def _fit(model, names, d, y, p0, bounds, min_p_value: float, offsets: bool = False) -> dict:
    """Weighted least squares of ``model`` to ``d[y]`` against I; with ``offsets``, plus a constant
    per floe set (:func:`_with_offsets`), reported in ``floe_set_offsets`` and tested against the
    common law in ``floe_sets_differ`` (:func:`_offsets`)."""
    x = d.inertial_number.to_numpy()
    n, k = len(x), len(names)
    n_off = _n_offsets(d, offsets)
    out = {"n_points": int(n), "parameters": list(names),
           "I_range_used": [float(x.min()), float(x.max())] if n else None}
    if n <= k + n_off:
        extra = f" and {n_off} floe-set offsets" if n_off else ""
        return {"status": f"not fitted: {n} selected points for {k} parameters{extra}", **out}
    try:
        sol = _solve(model, k, d, y, p0, bounds, offsets)
    except (RuntimeError, ValueError) as exc:
        return {"status": f"not fitted: least squares failed ({exc})", **out}
    gof = goodness_of_fit(sol.residuals, k + n_off, min_p_value)
    factor = max(1.0, gof["reduced_chi2"])
    pcov = sol.pcov * factor
    # A parameter the data do not move has a zero singular value: curve_fit's pseudo-inverse gives
    # it variance 0, which would read as exact. It is unconstrained: infinite variance.
    untouched = ~(np.diag(pcov) > 0)
    pcov[untouched, :] = np.inf
    pcov[:, untouched] = np.inf
    se = np.sqrt(np.diag(pcov))
    lo, hi = bounds
    popt = sol.popt
    law_cov = pcov[:k, :k]
    out.update(problems=_problems(names, popt[:k], se[:k], lo, hi), relative_se_threshold=MAX_RELATIVE_SE,
               parameters_at_bound=[nm for nm, v, a, b in zip(names, popt, lo, hi) if _at_bound(v, a, b)],
               **gof, covariance_scale_factor=float(factor), covariance_scaling=COVARIANCE_SCALING,
               covariance=np.where(np.isfinite(law_cov), law_cov, np.nan).tolist(), extrapolated=[],
               valid_for=(f"I in [{x.min():.3g}, {x.max():.3g}] only (the I range fitted); outside it the law "
                          "is an extrapolation"))
    for name, val, s in zip(names, popt, se):
        out[name] = float(val)
        out[f"{name}_se"] = float(s)
    if offsets:
        out.update(_offsets(sol, pcov[k:, k:], gof, model, names, d, y, p0, bounds))
    out["status"] = "ok"
    return out


def _delta_chi2(model, k: int, d: pd.DataFrame, y: str, p0, bounds) -> float:
    """chi2 of the common law minus chi2 of the law with floe-set offsets on the points ``d``."""
    common, with_sets = (_solve(model, k, d, y, p0, bounds, o) for o in (False, True))
    return float(np.sum(common.residuals**2) - np.sum(with_sets.residuals**2))


def _offsets(sol: _Solution, cov, gof: dict, model, names, d, y, p0, bounds) -> dict:
    """The floe sets' offsets with standard errors, and whether the sets differ
    (``floe_sets_differ``): the chi-square difference of the common law and the law with offsets
    on n_sets - 1 degrees of freedom, the points' errors taken as stated (bench/replicas: the se
    of mu cover the scatter of replicas), ``differ`` when its p-value is below FLOE_SETS_DIFFER_P
    and ``robust`` when that verdict holds with any one point left out (``p_value_leave_one_out``:
    the smallest and largest p-value so); beside it the F-test, which
    takes the errors' scale from the fit's own scatter instead."""
    labels, sets = sol.labels, sol.sets
    n_sets = len(labels)
    if n_sets < 2:
        return {"floe_set_offsets": {str(lb): {"offset": 0.0, "se": 0.0, "n_points": int(len(d))} for lb in labels},
                "floe_sets_differ": {"tested": False, "why": "one floe set"}}
    a = np.vstack([np.eye(n_sets - 1), -np.ones(n_sets - 1)])  # all offsets from the free ones
    values, se = a @ sol.popt[len(names):], np.sqrt(np.diag(a @ cov @ a.T))
    counts = np.bincount(sets, minlength=n_sets)
    table = {str(lb): {"offset": float(v), "se": float(s), "n_points": int(c)}
             for lb, v, s, c in zip(labels, values, se, counts)}
    df1, k = n_sets - 1, len(names)
    try:
        common = _solve(model, k, d, y, p0, bounds, False).residuals
    except (RuntimeError, ValueError) as exc:
        return {"floe_set_offsets": table, "floe_sets_differ": {"tested": False, "why": f"the common law failed: {exc}"}}
    chi2_common, dof_common = float(np.sum(common**2)), len(d) - k
    delta = chi2_common - gof["chi2"]
    p = float(stats.chi2.sf(delta, df1))
    F = (delta / df1) / (gof["chi2"] / gof["dof"])
    leave_one_out = []
    for i in range(len(d)):
        rest = d.drop(index=d.index[i])
        # Only where every set keeps a point and the law with offsets keeps a degree of freedom.
        if floe_sets(rest).nunique() == n_sets and len(rest) > k + df1:
            try:
                leave_one_out.append(float(stats.chi2.sf(_delta_chi2(model, k, rest, y, p0, bounds), df1)))
            except (RuntimeError, ValueError):
                continue
    lo_p, hi_p = (min(leave_one_out), max(leave_one_out)) if leave_one_out else (float("nan"), float("nan"))
    differ = p < FLOE_SETS_DIFFER_P
    return {"floe_set_offsets": table,
            "floe_sets_differ": {"tested": True, "delta_chi2": float(delta), "dof": df1, "p_value": p,
                                 "differ": bool(differ), "n_leave_one_out": len(leave_one_out),
                                 "p_value_leave_one_out": [lo_p, hi_p],
                                 "robust": bool(hi_p < FLOE_SETS_DIFFER_P if differ else lo_p >= FLOE_SETS_DIFFER_P),
                                 "F": float(F), "F_dof": [df1, gof["dof"]], "F_p_value": float(stats.f.sf(F, df1, gof["dof"])),
                                 "reduced_chi2_common_law": chi2_common / dof_common,
                                 "chi2_p_value_common_law": float(stats.chi2.sf(chi2_common, dof_common))}}


def _status(res: dict) -> dict:
    """``ok`` when nothing is wrong, else ``poor fit: <reduced chi2 and p>`` and/or
    ``not constrained: <every problem>``."""
    parts = [f"poor fit: {res['poor_fit']}"] if res.get("poor_fit") else []
    if res.get("problems"):
        parts.append("not constrained: " + "; ".join(res["problems"]))
    if parts:
        res["status"] = "; ".join(parts)
    return res


def curve_se(model, params: dict, x):
    """Standard error of a fitted curve at ``x`` by the delta method (its value, its se)."""
    names = params["parameters"]
    p = np.array([params[k] for k in names])
    cov = np.array(params["covariance"], dtype=float)
    x = np.asarray(x, dtype=float)
    f0 = model(x, *p)
    jac = np.empty((x.size, p.size))
    for j in range(p.size):
        step = 1e-6 * max(abs(p[j]), 1e-12)
        dp = np.zeros_like(p)
        dp[j] = step
        jac[:, j] = (model(x, *(p + dp)) - model(x, *(p - dp))) / (2 * step)
    return f0, np.sqrt(np.einsum("ij,jk,ik->i", jac, cov, jac))


def confidence_band(model, params: dict, x, level: float = 0.95):
    """Pointwise confidence band of a fitted curve by the delta method [lower, upper]."""
    f0, se = curve_se(model, params, x)
    dof = params.get("dof", params["n_points"] - len(params["parameters"]))
    half = stats.t.ppf(0.5 + level / 2, max(dof, 1)) * se
    return f0 - half, f0 + half


def _extrapolated(res: dict, name: str, measured, rule: str) -> None:
    """List ``name`` in ``res["extrapolated"]`` (with why, in ``extrapolated_why``) when its value
    lies outside the range of ``measured`` (the values of the points used that it stands for)."""
    lo, hi = float(np.min(measured)), float(np.max(measured))
    if not lo <= res[name] <= hi:
        res["extrapolated"].append(name)
        res.setdefault("extrapolated_why", {})[name] = f"{name} = {res[name]:.3g} outside the {rule} [{lo:.3g}, {hi:.3g}]"


def _fit_mu(d: pd.DataFrame, min_p_value: float, offsets: bool) -> dict:
    """The mu(I) fit of the points ``d`` with its checks (see :func:`fit_mu_of_I`)."""
    y = d.mu.to_numpy()
    p0 = [max(float(np.min(y)), 0.0), float(np.max(y)) + 0.05, float(np.median(d.inertial_number))] if len(d) else []
    res = _fit(rheologies.mu_of_I, MU_PARAMETERS, d, "mu", p0, ([-1.0, -1.0, 1e-9], [3.0, 10.0, 1e3]), min_p_value,
               offsets)
    if "mu_0" in res:
        if not res["mu_0"] < res["mu_inf"]:
            res["problems"].append(f"mu_0 = {res['mu_0']:.3g} not below mu_inf = {res['mu_inf']:.3g}")
        lo, hi = res["I_range_used"]
        if not lo <= res["I_0"] <= hi:
            res["problems"].append(f"I_0 = {res['I_0']:.3g} outside the I range of the points [{lo:.3g}, {hi:.3g}]")
        for name in ("mu_0", "mu_inf"):
            _extrapolated(res, name, y, "range of the measured mu")
        _extrapolated(res, "I_0", d.inertial_number, "I range of the points")
    res.update(model=MU_MODEL, pooled=pooled(d))
    return _status(res)


def compare_modes(by_mode: dict, max_z: float = 2.0) -> dict:
    """Do the mu(I) laws of two shear modes agree where both have points? On the overlap of
    their ``I_range_used`` (log grid of 50), the largest difference of the curves and the largest
    z = |difference| / (combined delta-method standard error); ``agree`` when that z is at most
    ``max_z``. Without two fitted modes or without an overlap, ``compared`` is False and ``why``
    says which."""
    fitted = {m: r for m, r in by_mode.items() if all(k in r for k in MU_PARAMETERS)}
    if len(by_mode) < 2:
        return {"compared": False, "why": "one shear mode only"}
    if len(fitted) < 2:
        missing = ", ".join(f"{m}: {r['status']}" for m, r in by_mode.items() if m not in fitted)
        return {"compared": False, "why": f"no fit of each mode ({missing})"}
    (m1, r1), (m2, r2) = sorted(fitted.items())[:2]
    lo = max(r1["I_range_used"][0], r2["I_range_used"][0])
    hi = min(r1["I_range_used"][1], r2["I_range_used"][1])
    if not lo < hi:
        return {"compared": False, "why": f"the I ranges of the points do not overlap ({m1} {r1['I_range_used']}, "
                                          f"{m2} {r2['I_range_used']})"}
    grid = np.logspace(np.log10(lo), np.log10(hi), 50)
    f1, se1 = curve_se(rheologies.mu_of_I, r1, grid)
    f2, se2 = curve_se(rheologies.mu_of_I, r2, grid)
    z = np.abs(f1 - f2) / np.hypot(se1, se2)
    return {"compared": True, "modes": [m1, m2], "I_range": [float(lo), float(hi)],
            "max_abs_difference": float(np.max(np.abs(f1 - f2))), "max_z": float(np.max(z)), "z_limit": max_z,
            "agree": bool(np.max(z) <= max_z)}


def law_shear_modes(df: pd.DataFrame, law_shear_mode: str = "pooled") -> list[str] | None:
    """The shear modes whose rows a law is fitted to (``fit.law_shear_mode``): ``pooled`` every
    mode (None: no row left out), ``lees_edwards`` or ``wall`` that mode, ``auto`` the
    Lees-Edwards rows where the table has any (the rate-controlled cell shears homogeneously,
    without walls: the local rheology), otherwise every mode."""
    if law_shear_mode not in LAW_SHEAR_MODES:
        raise ValueError(f"fit.law_shear_mode = {law_shear_mode!r}: allowed {', '.join(LAW_SHEAR_MODES)}")
    if law_shear_mode == "pooled" or "shear_mode" not in df:
        return None
    if law_shear_mode == "auto":
        return ["lees_edwards"] if (df.shear_mode == "lees_edwards").any() else None
    return [law_shear_mode]


def _law_rows(df, d, selection: dict, law_shear_mode: str) -> pd.Series:
    """Which of the selected rows ``d`` the law takes; counts the others in ``selection``."""
    modes = law_shear_modes(df, law_shear_mode)
    selection["law_shear_mode"] = law_shear_mode
    everything = sorted(map(str, df.shear_mode.unique())) if "shear_mode" in df else []
    selection["law_shear_modes"] = modes if modes is not None else everything
    law = d.shear_mode.isin(modes) if modes is not None else pd.Series(True, index=d.index)
    selection["removed"]["other shear mode"] = int((~law).sum())
    return law


def points_used(df: pd.DataFrame, res: dict, y: str = "mu") -> pd.DataFrame:
    """The rows of ``df`` a fit ``res`` took, from its own record (``selection``): the rows
    :func:`select_points` keeps, of the law's shear modes."""
    sel = res.get("selection", {})
    d, _ = select_points(df, y, sel.get("include_unsteady", False), sel.get("include_quasi_static", False))
    modes = sel.get("law_shear_modes")
    return d[d.shear_mode.isin(modes)] if modes and "shear_mode" in d else d


def row_offsets(res: dict, rows: pd.DataFrame) -> np.ndarray:
    """Each row's floe-set offset in a mu(I) law ``res`` (0 where the law has none for its set)."""
    table = res.get("floe_set_offsets", {})
    return np.array([table.get(s, {}).get("offset", 0.0) for s in floe_sets(rows)])


def compare_rows(res: dict, rows: pd.DataFrame) -> dict:
    """The rows of a shear mode the law was not fitted to, against the law (with the row's floe
    set's offset where the law has one): z = (mu - law) / sqrt(mu_se^2 + curve se^2), per row and
    summarised; ``inside`` says whether the row's I lies in the law's I range (outside it the law
    is extrapolated)."""
    if not all(k in res for k in MU_PARAMETERS) or not len(rows):
        return {"n_points": int(len(rows)), "compared": False,
                "why": "no rows" if not len(rows) else f"no law ({res.get('status', 'no fit')})"}
    law, law_se = curve_se(rheologies.mu_of_I, res, rows.inertial_number.to_numpy())
    z = (rows.mu.to_numpy() - law - row_offsets(res, rows)) / np.hypot(rows.mu_se.to_numpy(), law_se)
    lo, hi = res["I_range_used"]
    inside = (rows.inertial_number >= lo).to_numpy() & (rows.inertial_number <= hi).to_numpy()
    listed = [{"floe_set": s, "theta_deg": None if pd.isna(t) else float(t), "I": float(i), "mu": float(m),
               "z": float(zz), "inside_I_range": bool(ins)}
              for s, t, i, m, zz, ins in zip(floe_sets(rows), rows.get("theta_deg", pd.Series(np.nan, index=rows.index)),
                                             rows.inertial_number, rows.mu, z, inside)]
    return {"compared": True, "n_points": int(len(rows)), "n_inside_I_range": int(inside.sum()),
            "rms_z": float(np.sqrt(np.mean(z**2))), "max_abs_z": float(np.max(np.abs(z))),
            "on_the_law": bool(np.max(np.abs(z)) <= 2.0), "rows": listed}


def fit_mu_of_I(df: pd.DataFrame, include_unsteady: bool = False, include_quasi_static: bool = False,
                min_p_value: float = MIN_P_VALUE, law_shear_mode: str = "pooled", floe_set_offsets: bool = False) -> dict:
    """mu(I) fit to the rows :func:`select_points` keeps of the shear modes ``law_shear_mode``
    names (:func:`law_shear_modes`), and one per shear mode of the table (``by_mode``, compared by
    :func:`compare_modes` in ``mode_comparison``); the selected rows of the other modes are
    compared with the law row by row (``other_modes``, :func:`compare_rows`). With
    ``floe_set_offsets`` the law carries a constant per floe set (summing to zero, so the law is
    that of the average floe set; ``floe_set_offsets``, ``floe_sets_differ``). Besides the
    goodness of fit and the per-parameter checks, ``ok`` needs mu_0 < mu_inf (friction rising with
    I) and I_0 inside the I range of the points used (otherwise the crossover is extrapolated).
    mu_0 and mu_inf, the limits I -> 0 and I -> inf, are listed as ``extrapolated`` when they lie
    outside the range of the measured mu (which does not by itself stop the status from being
    ``ok``)."""
    d, selection = select_points(df, "mu", include_unsteady, include_quasi_static)
    law = _law_rows(df, d, selection, law_shear_mode)
    law_fit = _fit_mu(d[law], min_p_value, floe_set_offsets)
    res = {**law_fit, "selection": selection}
    if "shear_mode" in df:
        res["other_modes"] = {str(m): compare_rows(res, d[d.shear_mode == m]) for m in sorted(d[~law].shear_mode.unique())}
        # A mode whose rows are the law's rows has the law as its own fit (not fitted twice).
        res["by_mode"] = {str(m): law_fit if d.index[d.shear_mode == m].equals(d.index[law])
                          else _fit_mu(d[d.shear_mode == m], min_p_value, floe_set_offsets)
                          for m in sorted(df.shear_mode.unique())}
        res["mode_comparison"] = compare_modes(res["by_mode"])
    return res


def fit_phi_of_I(df: pd.DataFrame, include_unsteady: bool = False, include_quasi_static: bool = False,
                 min_p_value: float = MIN_P_VALUE, law_shear_mode: str = "pooled") -> dict:
    """Linear and tanh phi(I) fits to the rows :func:`select_points` keeps of the shear modes
    ``law_shear_mode`` names (as the mu(I) law's); phi_0 (the limit I -> 0) is listed as
    ``extrapolated`` when it lies outside the range of the measured phi."""
    d, selection = select_points(df, "phi", include_unsteady, include_quasi_static)
    d = d[_law_rows(df, d, selection, law_shear_mode)]
    phi_max = float(d.phi.max()) if len(d) else None
    lin = _fit(rheologies.phi_linear, ["phi_0", "c_phi"], d, "phi", [phi_max, 0.1], ([0.0, -10.0], [1.0, 100.0]),
               min_p_value)
    lin["model"] = "phi = phi_0 - c_phi I"
    tanh = _fit(rheologies.phi_tanh, ["phi_0", "c_1", "c_2"], d, "phi", [phi_max, 0.1, 1.0],
                ([0.0, -1.0, 1e-6], [1.0, 1.0, 1e3]), min_p_value)
    tanh["model"] = "phi = phi_0 - c_1 tanh(c_2 I^(1/2))"
    for res in (lin, tanh):
        if "phi_0" in res:
            _extrapolated(res, "phi_0", d.phi, "range of the measured phi")
    return {"linear": _status(lin), "tanh": _status(tanh), "selection": selection, "pooled": pooled(d)}
