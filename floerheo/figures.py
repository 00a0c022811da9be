"""The figure set of spec section 7, one set per forcing version (matplotlib, PNG).

Every symbol means one thing. Marker shape: the shear mode (circle wall-driven, square
Lees-Edwards). Fill: the row's state (:func:`point_state`): filled steady flowing, hollow
quasi-static, lower half filled not steady, and a grey ring, drawn on top of the other points,
not usable (the reduction's reason in the legend). Colour: the floe set (alpha, beta), from a
palette without the red and blue of the reference lines and the grey of the unusable rows. The
legend has one entry per (shear mode, state) drawn, with its count, one per floe set, and one
that counts the rows left out (:func:`left_out`: off a log axis, not finite, or outside the axes)
in the same words in every figure. Each figure function returns its (saved, closed) Figure; the
artists that carry data have a ``gid`` naming what they show, so the data behind every curve can
be read back and checked.
"""

from __future__ import annotations

import textwrap
from pathlib import Path

import matplotlib
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402
from matplotlib.lines import Line2D  # noqa: E402
from matplotlib.ticker import FormatStrFormatter, LogLocator, NullFormatter  # noqa: E402

from . import fit, rheologies  # noqa: E402

MODE_MARKERS = {"wall": "o", "lees_edwards": "s"}
MODE_NAMES = {"wall": "wall-driven", "lees_edwards": "Lees-Edwards"}
UNUSABLE_GREY = "0.45"
STATES = ("steady", "quasi_static", "unsteady", "unusable")
STATE_NAMES = {"steady": "steady, flowing", "quasi_static": "quasi-static (creep)", "unsteady": "not steady",
               "unusable": "not usable"}
# How each state fills its marker: (fill style, face drawn in the colour).
STATE_FILLS = {"steady": "full", "quasi_static": "none", "unsteady": "bottom", "unusable": "none"}
# Floe-set colours: tab10 without blue and red (the collisional and Hibler reference lines) and grey.
SET_COLOURS = [c for i, c in enumerate(plt.cm.tab10.colors) if i not in (0, 3, 7)]
RATE_SE = {"layer": "gamma_dot_layer_se", "boundary": "gamma_dot_se"}


def _save(fig, path):
    Path(path).parent.mkdir(parents=True, exist_ok=True)
    tmp = Path(path).with_name(f".{Path(path).name}.tmp.png")
    fig.savefig(tmp, dpi=120, bbox_inches="tight")
    plt.close(fig)
    tmp.replace(path)
    return fig


def point_state(df: pd.DataFrame) -> pd.Series:
    """``unusable``, else ``quasi_static``, else ``unsteady``, else ``steady`` per row."""
    state = np.where(~df.usable.astype(bool), "unusable",
                     np.where(df.quasi_static.astype(bool), "quasi_static",
                              np.where(~df.steady.astype(bool), "unsteady", "steady")))
    return pd.Series(state, index=df.index)


def marker_style(state: str, mode: str, colour) -> dict:
    """Line2D keywords of a point of ``state`` and shear ``mode`` in ``colour``: the mode's
    shape, the state's fill (STATE_FILLS), and for unusable rows a larger grey ring drawn
    above the others (so that it never hides under a coloured point)."""
    fill = STATE_FILLS[state]
    if state == "unusable":
        return {"marker": MODE_MARKERS.get(mode, "o"), "ms": 8, "mfc": "none", "mec": UNUSABLE_GREY, "mew": 1.3,
                "fillstyle": "none", "zorder": 4}
    return {"marker": MODE_MARKERS.get(mode, "o"), "ms": 6, "mfc": "none" if fill == "none" else colour,
            "mfcalt": "white", "mec": colour, "mew": 1.0, "fillstyle": fill, "zorder": 2}


def _modes(df: pd.DataFrame) -> pd.Series:
    return df.shear_mode.astype(str)


def _floe_set_colours(df: pd.DataFrame) -> dict:
    """One colour per floe set (alpha, beta), so that sets of different alpha are never mixed."""
    sets = sorted({(float(a), float(b)) for a, b in zip(df.alpha, df.beta)})
    if len(sets) <= len(SET_COLOURS):
        return dict(zip(sets, SET_COLOURS))
    return dict(zip(sets, plt.cm.viridis(np.linspace(0, 0.95, len(sets)))))


def _set_label(alpha, beta) -> str:
    return rf"$\alpha$ = {alpha:g}, $\beta$ = {beta:g} m"


def _points(ax, df, x, y, colours, xerr=None, yerr=None, creep_error_bars=True):
    """Draw every row of ``df`` at (x, y) in its state, coloured by floe set (``colours``:
    :func:`_floe_set_colours` of the whole table, so that every panel agrees). Unusable rows and
    (with ``creep_error_bars=False``) quasi-static ones are drawn without error bars."""
    state, mode = point_state(df), _modes(df)
    for (st, md, a, b), d in df.groupby([state, mode, df.alpha.astype(float), df.beta.astype(float)]):
        style = marker_style(st, md, colours[(a, b)])
        bars = st != "unusable" and (creep_error_bars or st != "quasi_static")
        cont = ax.errorbar(d[x], d[y], xerr=d[xerr] if bars and xerr else None, yerr=d[yerr] if bars and yerr else None,
                           ls="none", ecolor=colours[(a, b)], alpha=0.9, lw=0.8, **style)
        cont.lines[0].set_gid(f"points|{st}|{md}|{a:g}|{b:g}")


def left_out(df: pd.DataFrame, drawn: pd.Series, why: dict) -> Line2D | None:
    """A markerless legend entry counting the rows of ``df`` not drawn (``drawn`` False), by
    state and by reason (``why``: {reason: boolean mask}, each row counted under its first
    reason), e.g. 'not drawn: 3 of 40 rows (2 quasi-static (creep), 1 not usable): 2 with
    I <= 0 (log axis), 1 outside the axes'; None when every row is drawn."""
    missing = ~drawn.astype(bool)
    if not missing.any():
        return None
    states = point_state(df[missing]).value_counts()
    by_state = ", ".join(f"{states[s]} {STATE_NAMES[s]}" for s in STATES if s in states)
    counted, reasons = pd.Series(False, index=df.index), []
    for reason, mask in why.items():
        n = int((missing & mask & ~counted).sum())
        counted |= missing & mask
        if n:
            reasons.append(f"{n} {reason}")
    label = f"not drawn: {int(missing.sum())} of {len(df)} rows ({by_state}): " + ", ".join(reasons)
    return Line2D([], [], ls="", marker="", gid="not_drawn", label=textwrap.fill(label, 44))


def _inside(ax, df, x, y) -> pd.Series:
    """Rows whose (x, y) lies inside the axes' current limits."""
    (x0, x1), (y0, y1) = sorted(ax.get_xlim()), sorted(ax.get_ylim())
    return (df[x] >= x0) & (df[x] <= x1) & (df[y] >= y0) & (df[y] <= y1)


def _legend(ax, df, colours, extra=(), law_modes=None, **kw):
    """Legend: one entry per (shear mode, state) drawn with its count and glyph, the reasons of
    the unusable rows, one colour swatch per floe set, then ``extra`` handles (curves, the count
    of rows left out). The steady flowing rows of a mode outside ``law_modes`` (the modes a law
    was fitted to) are labelled as not in the fit."""
    state, mode, handles = point_state(df), _modes(df), []
    for md in sorted(mode.unique(), key=lambda m: m != "wall"):
        for st in STATES:
            n = int(((state == st) & (mode == md)).sum())
            if n:
                aside = ("" if st != "steady" or not law_modes else
                         ", fitted" if md in law_modes else ", not in the fit (other shear mode)")
                handles.append(Line2D([], [], ls="", **marker_style(st, md, "k"),
                                      label=f"{MODE_NAMES.get(md, md)}, {STATE_NAMES[st]} ({n}{aside})"))
    bad = df[state == "unusable"]
    if len(bad):
        reasons = ", ".join(f"{r} ({n})" for r, n in bad.unusable_reason.fillna("").value_counts().items())
        handles.append(Line2D([], [], ls="", marker="", label=textwrap.fill(f"not usable: {reasons}", 44)))
    for (a, b), c in colours.items():
        handles.append(Line2D([], [], ls="-", lw=5, color=c, label=_set_label(a, b)))
    ax.legend(handles=handles + list(extra), fontsize=7, loc="upper left", bbox_to_anchor=(1.02, 1.0),
              borderaxespad=0.0, **kw)


def _fit_text(name: str, res: dict) -> str:
    sel = res.get("selection", {})
    removed = ", ".join(f"{k} {v}" for k, v in sel.get("removed", {}).items() if v)
    valid = f"; holds for {res['valid_for']}" if res.get("valid_for") and "parameters" in res else ""
    return textwrap.fill(f"{name}: {res.get('status', 'no fit')} [{res.get('n_points', 0)} points"
                         + (f"; removed: {removed}" if removed else "") + valid + "]", 100, break_on_hyphens=False)


def _fit_flaws(res: dict) -> str:
    """What the legend adds to a fit's label: its failed status kinds and the parameters that
    lie beyond the measured points, e.g. ' (poor fit; extrapolated: mu_inf)'; empty if none."""
    status = res.get("status", "")
    parts = [kind for kind in ("poor fit", "not constrained") if kind in status]
    if res.get("extrapolated"):
        parts.append("extrapolated: " + ", ".join(res["extrapolated"]))
    return f" ({'; '.join(parts)})" if parts else ""


def draw_fit(ax, model, res: dict, label: str, colour="k", styles=("-", "--"), gid: str | None = None) -> Line2D:
    """A fitted curve over the I range of the points used only (the law holds there only):
    ``styles[0]`` with its 95 % band when the status is ``ok``, ``styles[1]`` without a band
    otherwise, in ``colour`` (the band too, lighter). Returns the legend handle, labelled with
    what is wrong and what is extrapolated; for a fit without parameters, a markerless handle
    with its status, nothing drawn. The curve's gid is ``gid`` (default 'fit|<label>'), its
    band's 'band|<label>' or 'band <gid>'."""
    gid = gid or f"fit|{label}"
    if not all(k in res for k in res.get("parameters", ["?"])) or not res.get("I_range_used"):
        return Line2D([], [], ls="", marker="", label=f"{label}: {res.get('status', 'no fit')}")
    grid = np.logspace(*np.log10(res["I_range_used"]), 200)
    ok = res["status"] == "ok"
    if ok:
        lo, hi = fit.confidence_band(model, res, grid)
        ax.fill_between(grid, lo, hi, color=colour if colour != "k" else "0.6", alpha=0.3, lw=0,
                        gid=f"band|{label}" if gid.startswith("fit|") else f"band {gid}")
    (line,) = ax.plot(grid, model(grid, *[res[k] for k in res["parameters"]]), styles[0] if ok else styles[1],
                      color=colour, lw=1.4, gid=gid, label=label + _fit_flaws(res))
    return line


def _against_I(df: pd.DataFrame, y: str):
    """Figure with every row of ``y`` against I > 0 on a log axis (a non-finite ``y`` has no
    place either). Returns the figure, its axes, the drawn rows and the floe-set colours."""
    fig, ax = plt.subplots(figsize=(6.4, 4.6))
    d = df[(df.inertial_number > 0) & np.isfinite(df[y])]
    colours = _floe_set_colours(df)
    _points(ax, d, "inertial_number", y, colours, yerr=f"{y}_se")
    ax.set_xscale("log")
    ax.set_xlabel(f"inertial number $I$ ({_definitions(d)})")
    return fig, ax, d, colours


def _finish_against_I(ax, df: pd.DataFrame, y: str, colours, extra, law_modes=None) -> None:
    """Legend of an against-I figure once its limits are set: the rows inside the axes by mode
    and state, and the rest counted by :func:`left_out`."""
    positive, finite = df.inertial_number > 0, np.isfinite(df[y])
    inside = positive & finite & _inside(ax, df, "inertial_number", y)
    note = left_out(df, inside, {"with I <= 0 (log axis)": ~positive, f"with {y} not finite": ~finite,
                                 "outside the axes": ~inside})
    _legend(ax, df[inside], colours, extra + ([note] if note else []), law_modes=law_modes)


def _length_definition(df: pd.DataFrame) -> str:
    return "/".join(sorted(df.inertial_length_definition.dropna().astype(str).unique()))


def _rate_definition(df: pd.DataFrame) -> str:
    return "/".join(sorted(df.shear_rate_definition.dropna().astype(str).unique()))


def _definitions(df: pd.DataFrame) -> str:
    """The d_a and rate the table's I uses, e.g. 'd_a truncated, layer rate'."""
    return f"$d_a$ {_length_definition(df)}, {_rate_definition(df)} rate"


def _limits_from_usable(ax, d: pd.DataFrame, y: str, include=()):
    """y limits spanning the usable points with their error bars (and the values in ``include``),
    so that neither a band nor a wild unusable row sets the scale."""
    u = d[d.usable.astype(bool)]
    vals = np.concatenate([(u[y] - u[f"{y}_se"].fillna(0)).to_numpy(), (u[y] + u[f"{y}_se"].fillna(0)).to_numpy(),
                           np.asarray(include, dtype=float)])
    vals = vals[np.isfinite(vals)]
    if len(vals):
        lo, hi = vals.min(), vals.max()
        pad = 0.08 * max(hi - lo, 1e-3)
        ax.set_ylim(lo - pad, hi + pad)


def _mode_text(fit_result: dict) -> str:
    """The per-shear-mode fits and their comparison, one line for the figure."""
    if not fit_result.get("by_mode"):
        return ""
    parts = []
    for mode, res in fit_result["by_mode"].items():
        if res["status"] == "ok":
            law = ", ".join(f"{k} = {res[k]:.3g} +- {res[k + '_se']:.2g}" for k in fit.MU_PARAMETERS)
            parts.append(f"{MODE_NAMES.get(mode, mode)}: ok ({law}; {res['n_points']} points)")
        else:
            parts.append(f"{MODE_NAMES.get(mode, mode)}: {res['status']} ({res['n_points']} points)")
    cmp = fit_result.get("mode_comparison", {})
    if cmp.get("compared"):
        parts.append(f"the modes' laws {'agree' if cmp['agree'] else 'differ'} on I = {cmp['I_range'][0]:.2g}-"
                     f"{cmp['I_range'][1]:.2g} (largest difference {cmp['max_z']:.2g} standard errors)")
    elif cmp:
        parts.append(f"modes not compared: {cmp['why']}")
    return textwrap.fill("per shear mode: " + "; ".join(parts), 100, break_on_hyphens=False)


def _law_text(fit_result: dict) -> str:
    """Which rows the law was fitted to, its floe-set offsets and how the other modes' rows lie
    against it, one line for the figure (empty for a fit without these records)."""
    sel = fit_result.get("selection", {})
    parts = []
    if sel.get("law_shear_modes"):
        modes = " and ".join(MODE_NAMES.get(m, m) for m in sel["law_shear_modes"])
        parts.append(f"law fitted to the {modes} rows (fit.law_shear_mode: {sel.get('law_shear_mode')})")
    offsets = fit_result.get("floe_set_offsets", {})
    test = fit_result.get("floe_sets_differ", {})
    if len(offsets) > 1 and test.get("tested"):
        values = [o["offset"] for o in offsets.values()]
        parts.append(f"floe-set offsets {min(values):+.3f} to {max(values):+.3f} "
                     f"(the sets {'differ' if test['differ'] else 'do not differ'} beyond their errors: chi2 "
                     f"difference p = {test['p_value']:.2g}, {'' if test['robust'] else 'not '}robust to leaving "
                     f"one point out); the black curve is the average floe set's, the thin ones each set's")
    for mode, cmp in fit_result.get("other_modes", {}).items():
        if cmp.get("compared"):
            outside = cmp["n_points"] - cmp["n_inside_I_range"]
            parts.append(f"{MODE_NAMES.get(mode, mode)} rows against the law: {cmp['n_points']}, largest |z| "
                         f"{cmp['max_abs_z']:.2g}" + (f" ({outside} outside its I range: law extrapolated)"
                                                     if outside else ""))
    return textwrap.fill("; ".join(parts), 100, break_on_hyphens=False) if parts else ""


def _floe_set_laws(ax, fit_result: dict, colours: dict) -> list:
    """Each floe set's law (the average set's plus its offset) as a thin line in the set's colour
    over the law's I range, when the law has floe-set offsets; one legend handle for them."""
    offsets = fit_result.get("floe_set_offsets", {})
    if len(offsets) < 2 or not all(k in fit_result for k in fit.MU_PARAMETERS):
        return []
    grid = np.logspace(*np.log10(fit_result["I_range_used"]), 100)
    law = rheologies.mu_of_I(grid, *(fit_result[k] for k in fit.MU_PARAMETERS))
    for (a, b), c in colours.items():
        o = offsets.get(fit.floe_set_label(a, b))
        if o is not None:
            ax.plot(grid, law + o["offset"], "-", color=c, lw=0.8, alpha=0.8, gid=f"floe_set_law|{a:g}|{b:g}")
    return [Line2D([], [], ls="-", lw=0.8, color="0.4", label="each floe set's law (its offset)")]


def mu_of_I(df: pd.DataFrame, fit_result: dict, path, version: str):
    fig, ax, d, colours = _against_I(df, "mu")
    curve = draw_fit(ax, rheologies.mu_of_I, fit_result, r"$\mu(I)$ fit")
    if fit_result.get("status") == "ok":
        curve.set_label(r"$\mu(I)$ on I = %.2g-%.2g only: $\mu_0$=%.3f, $\mu_\infty$=%.3f, $I_0$=%.2g, 95 %% band"
                        % (*fit_result["I_range_used"], *(fit_result[k] for k in fit.MU_PARAMETERS))
                        + _fit_flaws(fit_result))
    extra = [curve] + _floe_set_laws(ax, fit_result, colours)
    mu_vp = rheologies.hibler_vp_mu(2.0)
    extra.append(ax.axhline(mu_vp, color="tab:red", ls="--", lw=1, label=f"Hibler VP, e = 2: $\\mu$ = {mu_vp:g}"))
    flowing = d[point_state(d).isin(["steady", "unsteady"]) & np.isfinite(d.v_fluct_rms_m_s)]
    coll = (rheologies.collisional_mu(flowing.shear_rate_per_s, flowing.inertial_length_m, flowing.v_fluct_rms_m_s)
            if len(flowing) else [])
    _limits_from_usable(ax, d, "mu", include=[0.0, mu_vp])
    lo, hi = ax.get_ylim()
    # The collisional ratio at v'/d = gamma_dot (1.48) lies far above the measured mu: drawn and
    # named only where it falls inside the axes, which the data set.
    mu_coll = rheologies.COLLISIONAL_MU_VPRIME_EQ_GDOT_D
    if lo <= mu_coll <= hi:
        extra.append(ax.axhline(mu_coll, color="tab:blue", ls=":", lw=1, gid="collisional_constant",
                                label=r"collisional (SHL87), $v'/d=\dot\gamma$: $\mu$ = %.2f" % mu_coll))
    if len(flowing):
        inside = (np.asarray(coll) >= lo) & (np.asarray(coll) <= hi)
        (h,) = ax.plot(flowing.inertial_number, coll, "d", mfc="none", color="tab:blue", ms=4,
                       gid="collisional_measured", label="collisional (SHL87), measured $v'$"
                       + ("" if inside.all() else f" ({int((~inside).sum())} of {inside.size} outside the axes)"))
        ax.set_ylim(lo, hi)  # the diamonds do not rescale the axes
        extra.append(h)
    ax.set_ylabel(r"$\mu = \tau^c / p^c$")
    ax.set_title(f"version {version}", fontsize=10)
    text = "\n".join(t for t in (_fit_text("fit", fit_result), _law_text(fit_result), _mode_text(fit_result)) if t)
    ax.text(0.0, -0.16, text, transform=ax.transAxes, va="top", fontsize=7, gid="status")
    _finish_against_I(ax, df, "mu", colours, extra, fit_result.get("selection", {}).get("law_shear_modes"))
    return _save(fig, path)


def phi_of_I(df: pd.DataFrame, fits: dict, path, version: str):
    fig, ax, d, colours = _against_I(df, "phi")
    extra, lines = [], []
    for key, model, style in (("linear", rheologies.phi_linear, ("-", "--")),
                              ("tanh", rheologies.phi_tanh, ("-.", ":"))):
        res = fits.get(key, {})
        extra.append(draw_fit(ax, model, res, res.get("model", key), styles=style))
        lines.append(_fit_text(key, {**res, "selection": fits.get("selection", {})}))
    if fits.get("selection", {}).get("law_shear_modes"):
        lines.append(_law_text({"selection": fits["selection"]}))
    _limits_from_usable(ax, d, "phi")
    ax.set_ylabel(r"concentration $\phi$ (sheared region)")
    ax.set_title(f"version {version}", fontsize=10)
    ax.text(0.0, -0.16, "\n".join(lines), transform=ax.transAxes, va="top", fontsize=7, gid="status")
    _finish_against_I(ax, df, "phi", colours, extra, fits.get("selection", {}).get("law_shear_modes"))
    return _save(fig, path)


def _rate_se(df: pd.DataFrame) -> pd.Series:
    """Standard error of the rate each row's I uses (``shear_rate_definition``)."""
    se = pd.Series(np.nan, index=df.index)
    for definition, col in RATE_SE.items():
        rows = df.shear_rate_definition == definition
        se[rows] = df.loc[rows, col]
    return se


def tau_vs_gamma_dot(df: pd.DataFrame, path, version: str):
    """tau^c against the shear rate per pressure, log-log: flowing rows with error bars,
    creeping rows without (their relative errors are large and would hide the flowing
    branch); rows with a rate or tau^c <= 0 cannot sit on log axes and are counted, as in
    every figure, by :func:`left_out`."""
    pressures = sorted(df.pressure_target_Pa.unique())
    fig, axes = plt.subplots(1, len(pressures), figsize=(5.2 * len(pressures) + 2.2, 4.2), squeeze=False)
    df = df.assign(_rate_se=_rate_se(df))
    colours = _floe_set_colours(df)
    drawn = pd.Series(False, index=df.index)
    for ax, p in zip(axes[0], pressures):
        d = df[df.pressure_target_Pa == p]
        shown = d[(d.shear_rate_per_s > 0) & (d.tau_c_Pa > 0)]
        _points(ax, shown, "shear_rate_per_s", "tau_c_Pa", colours, xerr="_rate_se", yerr="tau_c_se",
                creep_error_bars=False)
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel(rf"shear rate $\dot\gamma$ ({_rate_definition(d)}) [s$^{{-1}}$]")
        ax.set_ylabel(r"$\tau^c$ [Pa]")
        ax.set_title(f"version {version}, p = {p:g} Pa", fontsize=10)
        drawn[shown.index] = _inside(ax, shown, "shear_rate_per_s", "tau_c_Pa")
    note = left_out(df, drawn, {r"with $\dot\gamma$ <= 0 (log axis)": ~(df.shear_rate_per_s > 0),
                                r"with $\tau^c$ <= 0 (log axis)": ~(df.tau_c_Pa > 0), "outside the axes": ~drawn})
    _legend(axes[0, -1], df[drawn], colours, [note] if note else [])
    return _save(fig, path)


BETA_MARKERS = ("o", "s", "^", "D", "v", "P", "X", "h")
# plasma without its pale yellow end, which hollow markers on white would hide.
STEP_CMAP = matplotlib.colors.ListedColormap(plt.cm.plasma(np.linspace(0.0, 0.88, 256)))


def gamma_dot_vs_fsd(df: pd.DataFrame, path, version: str):
    """Shear rate against d_a and alpha, coloured by the forcing step (theta for the wall
    mode; the target I for Lees-Edwards, shown only where the table has no wall rows since
    there the rate is imposed); marker per beta, hollow quasi-static, a cross over rows not
    steady, a grey ring (above the others) over rows not usable; the rows left out are counted."""
    wall = df[df.shear_mode == "wall"]
    d = wall if len(wall) else df
    by_theta = len(wall) > 0
    step = d.theta_deg if by_theta else np.log10(d.inertial_number_target)
    norm = matplotlib.colors.Normalize(float(step.min()), float(step.max()))
    colours = STEP_CMAP(norm(step.to_numpy()))
    state = point_state(d)
    fig, axes = plt.subplots(1, 2, figsize=(11.0, 4.2), sharey=True)
    betas = sorted(d.beta.unique())
    # Side by side per beta on the alpha axis, so that the sets of one alpha do not overlap.
    span = max(float(np.ptp(d.alpha)), 0.5)
    dodge = {b: 0.03 * span * (n - (len(betas) - 1) / 2) for n, b in enumerate(betas)}
    for ax, x, label in ((axes[0], "inertial_length_m", f"$d_a$ ({_length_definition(d)}) [m]"),
                         (axes[1], "alpha", r"$\alpha$ (points of each $\beta$ side by side)")):
        for beta, marker in zip(betas, BETA_MARKERS * len(betas)):
            shift = dodge[beta] if x == "alpha" else 0.0
            for st in STATES:
                rows = ((d.beta == beta) & (state == st)).to_numpy()
                if not rows.any():
                    continue
                if st == "unusable":  # a grey ring above the other points, as in every figure
                    ax.scatter(d[x][rows] + shift, d.shear_rate_per_s[rows], marker=marker, s=48, linewidths=1.3,
                               facecolors="none", edgecolors=UNUSABLE_GREY, zorder=4, gid=f"points|{st}|{beta:g}")
                    continue
                c = colours[rows]
                ax.scatter(d[x][rows] + shift, d.shear_rate_per_s[rows], marker=marker, s=26, linewidths=1.0,
                           facecolors="none" if st == "quasi_static" else c, edgecolors=c, gid=f"points|{st}|{beta:g}")
                if st == "unsteady":
                    # Larger than the marker, so that it shows on dark fills too.
                    ax.scatter(d[x][rows] + shift, d.shear_rate_per_s[rows], marker="x", s=70, c="k", linewidths=0.9,
                               gid=f"cross|{beta:g}")
        ax.set_xlabel(label)
        ax.set_yscale("symlog", linthresh=1e-5)
    axes[0].set_ylabel(rf"shear rate $\dot\gamma$ ({_rate_definition(d)}) [s$^{{-1}}$]")
    handles = [Line2D([], [], ls="", marker=m, color="k", mfc="none", label=rf"$\beta$ = {b:g} m")
               for b, m in zip(betas, BETA_MARKERS * len(betas))]
    # Marker shape means beta here: the states are named in words, not by another shape.
    handles += [Line2D([], [], ls="", marker="", label=text) for text in
                ("filled: steady, flowing", "hollow: quasi-static (creep)", "black x over the marker: not steady",
                 "grey ring: not usable")]
    note = left_out(df, pd.Series(df.index.isin(d.index), index=df.index),
                    {"Lees-Edwards (imposed rate)": df.shear_mode != "wall"})
    handles += [note] if note else []
    axes[1].legend(handles=handles, fontsize=7, loc="upper left", bbox_to_anchor=(1.3, 1.0), borderaxespad=0.0)
    fig.colorbar(plt.cm.ScalarMappable(norm=norm, cmap=STEP_CMAP), ax=axes, pad=0.02,
                 label=r"$\theta$ [deg]" if by_theta else r"$\log_{10} I_{target}$")
    fig.suptitle(f"shear rate against floe size distribution, version {version}"
                 + (" (Lees-Edwards rows: imposed rate, not shown)" if 0 < len(wall) < len(df) else ""))
    return _save(fig, path)


PROFILE_GROUP = ["shear_mode", "alpha", "beta", "pressure_target_Pa", "theta_index"]
GROUP_STYLES = ("-", "--", ":", "-.", (0, (5, 1, 1, 1, 1, 1)), (0, (1, 3)), (0, (8, 3)))


def profile_curves(profiles: pd.DataFrame) -> dict:
    """One curve per run group (shear mode, alpha, beta, pressure) and theta step / rate, its
    bins in order of bin index (the row order within the curve), never pooled across run
    groups: bin centres x2/H differ between floe sets, so pooling them on x2/H would interleave
    two runs. Returns {(mode, alpha, beta, p, step index): the curve's rows}."""
    p = profiles.assign(bin_index=profiles.groupby(PROFILE_GROUP, sort=False).cumcount())
    return {key: d.sort_values("bin_index") for key, d in p.groupby(PROFILE_GROUP)}


def velocity_profiles(profiles: pd.DataFrame, path, version: str, rheology: pd.DataFrame | None = None):
    """Mean u1(x2) per beta (columns), one row of panels per shear mode, and, where measured
    (wall mode), var(u2)/var(u1): one curve per run group and step, colour by the step
    (theta for the wall mode, the target I for Lees-Edwards, whose imposed rate differs
    between floe sets; the target's value from ``rheology``, the steps table, when given), line
    style by (alpha, pressure)."""
    curves = profile_curves(profiles)
    betas = sorted(profiles.beta.unique())
    modes = sorted(profiles.shear_mode.unique(), key=lambda m: m != "wall")
    has_var = "var_u1_m2_s2" in profiles and profiles.var_u1_m2_s2.notna().any()
    rows = [(m, "u1") for m in modes] + ([("wall", "var")] if has_var else [])
    groups = sorted({(a, p) for _, a, _, p, _ in curves})
    styles = dict(zip(groups, GROUP_STYLES * len(groups)))
    step_index = {m: sorted(profiles.loc[profiles.shear_mode == m, "theta_index"].unique()) for m in modes}
    cmaps = {"wall": STEP_CMAP, "lees_edwards": plt.cm.viridis}
    colour = {(m, s): cmaps[m](0.9 * n / max(len(v) - 1, 1)) for m, v in step_index.items() for n, s in enumerate(v)}
    theta = profiles.groupby("theta_index").theta_deg.first()
    fig, axes = plt.subplots(len(rows), len(betas), figsize=(4.2 * len(betas) + 2.2, 3.5 * len(rows)), squeeze=False,
                             layout="constrained")
    for (mode, alpha, beta, p, k), d in curves.items():
        j = betas.index(beta)
        kw = {"color": colour[(mode, k)], "ls": styles[(alpha, p)], "lw": 1.0,
              "gid": f"profile|{mode}|{alpha:g}|{beta:g}|{p:g}|{k}"}
        axes[rows.index((mode, "u1")), j].plot(d.u1_m_s, d.x2_over_H, **kw)
        if (mode, "var") in rows and d.var_u1_m2_s2.notna().any():
            with np.errstate(divide="ignore", invalid="ignore"):
                axes[rows.index((mode, "var")), j].plot(d.var_u2_m2_s2 / d.var_u1_m2_s2, d.x2_over_H, **kw)
    targets = ({} if rheology is None or "inertial_number_target" not in rheology else
               rheology[rheology.shear_mode == "lees_edwards"].groupby("theta_index").inertial_number_target.first())
    label = {"wall": lambda n: rf"$\theta$ = {theta[n]:g}$^\circ$",
             "lees_edwards": lambda n: f"target I = {targets[n]:g}" if n in targets else f"target I no. {n + 1}"}
    for i, (mode, what) in enumerate(rows):
        for j, beta in enumerate(betas):
            ax = axes[i, j]
            ax.set_title(rf"{MODE_NAMES.get(mode, mode)}, $\beta$ = {beta:g} m, version {version}", fontsize=9)
            ax.set_ylabel(r"$x_2 / H$")
            if what == "var":
                ax.set_xlabel(r"var($u_2$) / var($u_1$)")
                ax.set_xscale("log")
                # About a decade of range: label 1-2-5 ticks in plain numbers (the default labels
                # every minor tick in scientific notation, and they overlap).
                ax.xaxis.set_major_locator(LogLocator(base=10.0, subs=(1.0, 2.0, 5.0)))
                ax.xaxis.set_major_formatter(FormatStrFormatter("%g"))
                ax.xaxis.set_minor_formatter(NullFormatter())
            else:
                ax.set_xlabel(r"$\langle u_1 \rangle$ [m s$^{-1}$]")
        if what == "u1":
            handles = [Line2D([], [], color="k", ls=styles[g], label=rf"$\alpha$ = {g[0]:g}, p = {g[1]:g} Pa")
                       for g in groups]
            handles += [Line2D([], [], color=colour[(mode, s)], label=label[mode](s)) for s in step_index[mode]]
            axes[i, -1].legend(handles=handles, fontsize=6, loc="upper left", bbox_to_anchor=(1.04, 1.0),
                               borderaxespad=0.0, ncol=2 if len(handles) > 14 else 1)
    return _save(fig, path)
