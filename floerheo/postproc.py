"""The figures and tables of the notebooks in ``postproc/``: what a user looks at after a run.

Each function takes what :mod:`floerheo.results` loads (tables, fit JSONs, a :class:`Run`) and
returns a table or an open matplotlib Figure, so a notebook only calls it and shows the result,
and the tests check what it drew. The artists that carry data have a ``gid`` naming what they
show (``points <version> <y> <state>``, ``fit <version> <relation>``, ``window <k>``,
``mean <k> <column>``, ...). Rows at I <= 0 have no place on a log axis: a figure says how many
it leaves out.
"""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd
from matplotlib.collections import PatchCollection
from matplotlib.patches import Circle

from . import figures, fit, results, rheologies

PHI_FORMS = {"linear": (rheologies.phi_linear, "-"), "tanh": (rheologies.phi_tanh, "-.")}
MU_PARAMETERS = fit.MU_PARAMETERS


def version_colours(versions) -> dict:
    """One colour per forcing version, shared by its points and its fit curves."""
    return dict(zip(sorted(versions), plt.cm.tab10.colors))


def fits_of(res: results.Results) -> dict:
    """{version: {"mu": mu fit JSON, "phi": phi fit JSON}} of a results folder."""
    return {v: {rel: res.fit(v, rel) for rel in results.FIT_FILES} for v in res.versions}


def not_drawn_note(n: int) -> str:
    return f"{n} row(s) with I <= 0 not drawn (log axis)" if n else ""


def draw_points(ax, d: pd.DataFrame, y: str, colour, version: str) -> None:
    """Every row of d at (I, y) in its state and shear mode's marker (figures.marker_style), in
    the version's colour (a grey ring when not usable, without an error bar)."""
    state = figures.point_state(d)
    for (st, mode), g in d.groupby([state, d.shear_mode]):
        bars = ax.errorbar(g.inertial_number, g[y], yerr=None if st == "unusable" else g[f"{y}_se"], ls="none",
                           ecolor=colour, lw=0.8, **figures.marker_style(st, mode, colour))
        bars[0].set_gid(f"points {version} {y} {st} {mode}")


def sweep_figure(rheology: pd.DataFrame, fits: dict, title: str = ""):
    """mu(I) and phi(I) of every row, both shear modes, with each version's fits (``fits`` as
    :func:`fits_of` gives it). Colour: version; marker: shear mode and state."""
    colours = version_colours(rheology.version.unique())
    fig, (ax_mu, ax_phi) = plt.subplots(1, 2, figsize=(13, 4.8))
    drawn = rheology.inertial_number > 0
    shown = rheology[drawn]
    curves = {ax_mu: [], ax_phi: []}
    for version, colour in colours.items():
        d = shown[shown.version == version]
        draw_points(ax_mu, d, "mu", colour, version)
        draw_points(ax_phi, d, "phi", colour, version)
        curves[ax_mu].append(figures.draw_fit(ax_mu, rheologies.mu_of_I, fits[version]["mu"], f"version {version} mu(I)",
                                              colour, gid=f"fit {version} mu"))
        for form, (model, style) in PHI_FORMS.items():
            curves[ax_phi].append(figures.draw_fit(ax_phi, model, fits[version]["phi"][form],
                                                   f"version {version} phi {form}", colour, (style, "--"),
                                                   gid=f"fit {version} phi {form}"))
    modes = sorted(rheology.shear_mode.unique(), key=lambda m: m != "wall")
    states = figures.point_state(rheology)
    proxies = [plt.Line2D([], [], ls="", **figures.marker_style(st, m, "k"),
                          label=f"{figures.MODE_NAMES[m]}, {figures.STATE_NAMES[st]}")
               for m in modes for st in figures.STATES if ((states == st) & (rheology.shear_mode == m)).any()]
    proxies += [plt.Line2D([], [], ls="-", lw=5, color=c, label=f"version {v}") for v, c in colours.items()]
    for ax, label in ((ax_mu, r"$\mu = \tau^c / p^c$"), (ax_phi, r"concentration $\phi$")):
        ax.set_xscale("log")
        ax.set_xlabel("inertial number $I$")
        ax.set_ylabel(label)
        ax.legend(handles=proxies + curves[ax], fontsize=7, loc="upper left", bbox_to_anchor=(0, -0.15), ncol=2)
    fig.suptitle(title)
    fig.text(0.99, 0.01, not_drawn_note(int((~drawn).sum())), ha="right", fontsize=8, gid="not drawn")
    return fig


# --- one run group -----------------------------------------------------------------------------

def window_table(run: results.Run, rows: pd.DataFrame) -> pd.DataFrame:
    """The run's windows (one per theta step or rate) beside the table's row of each, matched
    by the window index (the table's ``theta_index``, in both shear modes)."""
    windows = run.windows
    table = rows.rename(columns={"theta_index": "window"}).drop(columns=["theta_deg", "gamma_dot_per_s"],
                                                                errors="ignore")
    if sorted(table.window) != sorted(windows.window):
        raise results.ResultsError(f"{run.path}: windows {list(windows.window)} but table rows of theta_index "
                                   f"{sorted(table.window)}")
    return windows.merge(table, on="window", how="left", validate="one_to_one").set_index("window", drop=False)


def step_label(w: pd.Series) -> str:
    """The forcing of a window: theta (wall) or the imposed shear rate (Lees-Edwards)."""
    if "theta_deg" in w and not pd.isna(w.theta_deg):
        return rf"$\theta$ = {w.theta_deg:g}$^\circ$"
    return rf"$\dot\gamma$ = {w.gamma_dot_per_s:.3g} s$^{{-1}}$"


def window_colours(n: int):
    return figures.STEP_CMAP(np.linspace(0, 1, max(n, 2)))


def timeseries_figure(run: results.Run, windows: pd.DataFrame):
    """V_top (wall; the cell height L_x2 in Lees-Edwards), p^c and tau^c of every sample with
    each steady-state window shaded and the table's mean over it (``windows``:
    :func:`window_table`) as a black segment."""
    ts = run.timeseries
    top = ("v_top_m_s", r"$V_{top}$ [m s$^{-1}$]", "v_top_mean") if run.shear_mode == "wall" \
        else ("L_x2_m", r"cell height $L_{x2}$ [m]", "L_x2_m")
    panels = [top, ("p_c_Pa", r"$p^c$ [Pa]", "p_c_Pa"), ("tau_c_Pa", r"$\tau^c$ [Pa]", "tau_c_Pa")]
    colours = window_colours(len(windows))
    fig, axes = plt.subplots(len(panels), 1, figsize=(11, 7.5), sharex=True)
    for ax, (column, label, mean_column) in zip(axes, panels):
        ax.plot(ts.time_s, ts[column], lw=0.7, color="0.3", gid=f"series {column}")
        for i, (k, w) in enumerate(windows.iterrows()):
            ax.axvspan(w.t_start_s, w.t_end_s, color=colours[i], alpha=0.25, lw=0, gid=f"window {k}")
            if mean_column in w:
                ax.hlines(w[mean_column], w.t_start_s, w.t_end_s, color="k", lw=1.5, gid=f"mean {k} {mean_column}")
        ax.set_ylabel(label)
    for k, w in windows.iterrows():
        axes[0].annotate(step_label(w), ((w.t_start_s + w.t_end_s) / 2, 1.02), xycoords=("data", "axes fraction"),
                         ha="center", fontsize=8)
    axes[-1].set_xlabel("time [s]")
    return fig


def profiles_figure(profiles: pd.DataFrame, group: pd.Series, windows: pd.DataFrame):
    """The binned mean u1(x2/H) of each window of one run group (a row of Results.groups),
    coloured as :func:`timeseries_figure` colours the windows."""
    mask = np.ones(len(profiles), dtype=bool)
    for key in results.RUN_GROUP:
        mask &= (profiles[key] == group[key]).to_numpy()
    colours = dict(zip(windows.index, window_colours(len(windows))))
    fig, ax = plt.subplots(figsize=(5, 4.5))
    for k, d in profiles[mask].groupby("theta_index"):
        ax.plot(d.u1_m_s, d.x2_over_H, "o-", ms=3, color=colours[k], label=step_label(windows.loc[k]),
                gid=f"profile {k}")
    ax.set_xlabel(r"$\langle u_1 \rangle$ [m s$^{-1}$]")
    ax.set_ylabel(r"$x_2 / H$")
    if ax.lines:
        ax.legend(fontsize=8)
    else:
        ax.text(0.5, 0.5, "no profile of this run group", transform=ax.transAxes, ha="center")
    return fig


def snapshot_figure(run: results.Run, window: int):
    """The last floe frame of a window, each floe a disc of its radius coloured by its speed;
    frozen bottom and rigid top outlined. None for a run that keeps no floe frames (Lees-Edwards,
    or a wall run without output.floe_frames)."""
    if not run.has_frames:
        return None
    snap = run.snapshot(window)
    fig, ax = plt.subplots(figsize=(7, 7))
    discs = PatchCollection([Circle((x, y), r) for x, y, r in zip(snap.x_m, snap.y_m, snap.radius_m)],
                            cmap="viridis", edgecolors=np.where(snap.type == 2, "none", "k"), linewidths=0.6,
                            gid="floes")
    discs.set_array(snap.speed_m_s.to_numpy())
    ax.add_collection(discs)
    ax.set_xlim(0, run.cell["L_x1_m"])
    ax.set_ylim(snap.y_m.min() - snap.radius_m.max(), snap.y_m.max() + snap.radius_m.max())
    ax.set_aspect("equal")
    ax.set_xlabel("$x_1$ [m]")
    ax.set_ylabel("$x_2$ [m]")
    ax.set_title(f"t = {snap.attrs['time_s']:.1f} s, window {window}")
    fig.colorbar(discs, ax=ax, shrink=0.8, label=r"speed $|u|$ [m s$^{-1}$]")
    return fig


# --- a fit against typed-in coefficients -------------------------------------------------------

def side_by_side(fitted: dict, reference: dict) -> pd.DataFrame:
    """The mu(I) coefficients of a fit beside reference ones, the difference in the fit's standard
    errors (NaN where the fit has none)."""
    side = pd.DataFrame({"reference": [reference[n] for n in MU_PARAMETERS],
                         "sweep": [fitted.get(n, np.nan) for n in MU_PARAMETERS],
                         "sweep_se": [fitted.get(f"{n}_se", np.nan) for n in MU_PARAMETERS]}, index=MU_PARAMETERS)
    side["difference_in_se"] = (side.sweep - side.reference) / side.sweep_se
    return side


def points_against(rows: pd.DataFrame, fitted: dict, reference: dict) -> pd.DataFrame:
    """The points the fit used (its own selection) with ``residual``: (mu - reference) / mu_se."""
    points = fit.points_used(rows, fitted)
    return points.assign(residual=(points.mu - rheologies.mu_of_I(points.inertial_number, **reference)) / points.mu_se)


def compare_figure(points: pd.DataFrame, fitted: dict, reference: dict, reference_label: str, label: str,
                   colour="tab:blue"):
    """The fit's points (:func:`points_against`) and its curve in one colour, the reference curve
    dotted black, and the points' residuals about the reference below."""
    fig, (ax, ax_r) = plt.subplots(2, 1, figsize=(7, 6.5), sharex=True, gridspec_kw={"height_ratios": [3, 1]})
    bars = ax.errorbar(points.inertial_number, points.mu, yerr=points.mu_se, fmt="o", color=colour, ms=5,
                       label=f"{label}: points used ({len(points)})")
    bars[0].set_gid("points")
    grid = np.logspace(np.log10(min([1e-3, *points.inertial_number])), np.log10(max([1.0, *points.inertial_number])), 300)
    ax.plot(grid, rheologies.mu_of_I(grid, **reference), "k:", lw=1.5, label=reference_label, gid="reference")
    fit_handle = figures.draw_fit(ax, rheologies.mu_of_I, fitted, "sweep fit", colour, gid="fit")
    ax.set_xscale("log")
    ax.set_ylabel(r"$\mu$")
    handles, _ = ax.get_legend_handles_labels()
    ax.legend(handles=handles + ([] if fit_handle in handles else [fit_handle]), fontsize=8)
    ax.set_title(f"sweep fit: {fitted['status']}", fontsize=9)
    ax_r.axhline(0, color="k", lw=0.8)
    ax_r.plot(points.inertial_number, points.residual, "o", color=colour, ms=4, gid="residuals")
    ax_r.set_ylabel("(mu - reference) / se")
    ax_r.set_xlabel("inertial number $I$")
    return fig
