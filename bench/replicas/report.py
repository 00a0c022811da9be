"""Coverage of the reported standard errors against replica scatter: README.md, summary.csv and
coverage.png from results_wall.csv and results_lees_edwards.csv (bench/replicas/run.py).

z-score of replica i: (x_i - mean of the other replicas) / sqrt(se_i^2 + sum_j!=i se_j^2 / (R-1)^2),
which is standard normal when every se is the true error of its run. Trajectory replicas
(same pack, nudged floes) share their expected value exactly; pack replicas (new floe
sets) also differ by the sample of floe sizes, which no time average's error contains.

    .venv/bin/python bench/replicas/report.py
"""

from __future__ import annotations

import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent))

from common import write_markdown  # noqa: E402

ESTIMATORS = {"plateau": "before: plateau of the blocking curve", "fixed": "after: floerheo/blocking.py"}
KINDS = {"trajectory": "same pack, nudged floes", "pack": "new floe sets and packs"}
MODES = {"wall": "wall cell (theta steps)", "lees_edwards": "Lees-Edwards cell (target I steps)"}
WALL_STALE = HERE / "before" / "results_wall.csv"  # the wall rows of commit 969ccb8, before the present code
WALL_NEW = HERE / "results_wall.csv"  # the wall runs repeated with the present code (as far as they got)
LE_SOURCE = HERE / "results_lees_edwards.csv"


def wall_rows(path: Path) -> pd.DataFrame:
    """Wall rows in the common layout: windows that jammed (quasi-static) sit on another branch
    than their flowing replicas and are left out, as the fits leave them out."""
    df = pd.read_csv(path)
    df = df[~df.quasi_static.astype(bool)]
    return pd.DataFrame({
        "mode": "wall", "window": df.window_s.map(lambda w: f"{w:g} s"), "version": df.version,
        "seed": df.seed, "kick": df.kick, "step": df.theta_deg, "quantity": df.quantity, "estimator": df.estimator,
        "value": df.value, "se": df.se, "ref_n_effective": df.v_top_n_effective,
        "ref_reliable": df.v_top_reliable.astype(bool), "ref_increment_corr": df.v_top_increment_corr,
        # the rows of commit 969ccb8 have no steady flag
        "fit_row": (df.steady.astype(bool) & df.usable.astype(bool)) if "steady" in df else True,
        "n_floes": df.n_floes, "run_wall_s": df.run_wall_s,
        "run_cpu_s": df.run_cpu_s if "run_cpu_s" in df else np.nan})


def le_rows(path: Path) -> pd.DataFrame:
    """Lees-Edwards rows in the common layout; ``fit_row``: steady and usable, the rows a fit takes."""
    df = pd.read_csv(path)
    return pd.DataFrame({
        "mode": "lees_edwards", "window": df.window_strain.map(lambda w: f"strain {w:g}"), "version": df.version,
        "seed": df.seed, "kick": df.kick, "step": df.inertial_number_target, "quantity": df.quantity,
        "estimator": df.estimator, "value": df.value, "se": df.se, "ref_n_effective": df.ref_n_effective,
        "ref_reliable": df.ref_reliable.astype(bool), "ref_increment_corr": df.ref_increment_corr,
        "fit_row": df.steady.astype(bool) & df.usable.astype(bool), "n_floes": df.n_floes,
        "run_wall_s": df.run_wall_s, "run_cpu_s": df.run_cpu_s})


def loo_z(values: np.ndarray, se: np.ndarray) -> np.ndarray:
    """Leave-one-out z-scores of replicas with standard errors se."""
    r = values.size
    others = (values.sum() - values) / (r - 1)
    var_others = ((se**2).sum() - se**2) / (r - 1) ** 2
    return (values - others) / np.sqrt(se**2 + var_others)


POINT = ["mode", "window", "version", "step", "quantity", "estimator"]


def z_scores(df: pd.DataFrame) -> pd.DataFrame:
    rows = []
    # Trajectory replicas: every run of one pack; pack replicas: the unperturbed run of each pack.
    groups = {"trajectory": (df, POINT + ["seed"]), "pack": (df[df.kick == 0], POINT)}
    for kind, (data, by) in groups.items():
        for key, g in data.groupby(by):
            if len(g) < 3:
                continue
            z = loo_z(g.value.to_numpy(), g.se.to_numpy())
            for (_, r), zi in zip(g.iterrows(), z):
                rows.append({**dict(zip(by, key)), "kind": kind, "seed": r.seed, "kick": r.kick, "z": zi,
                             "se": r.se, "replica_sd": g.value.std(ddof=1), "reliable": bool(r.ref_reliable),
                             "fit_row": bool(r.fit_row)})
    return pd.DataFrame(rows)


def summary(z: pd.DataFrame) -> pd.DataFrame:
    def stats(g):
        a = g.z.abs()
        return pd.Series({"n": len(g), "rms_z": np.sqrt(np.mean(g.z**2)), "within_1se": (a < 1).mean(),
                          "within_2se": (a < 2).mean(), "max_abs_z": a.max(),
                          "replica_sd_over_se": np.median(g.replica_sd / g.se)})
    by = ["mode", "kind", "window", "version", "step", "quantity", "estimator"]
    return z.groupby(by).apply(stats, include_groups=False).reset_index()


def pooled_scatter(df: pd.DataFrame) -> pd.DataFrame:
    """Per point (mode, window, version, step, quantity, estimator): the sd of one pack's
    trajectory replicas pooled over the packs that have them, and the median reported se."""
    traj = df[df.groupby(POINT + ["seed"]).kick.transform("size") >= 3]
    var = traj.groupby(POINT + ["seed"]).value.var(ddof=1).groupby(level=POINT).mean()
    return pd.DataFrame({"replica_sd": np.sqrt(var), "se": traj.groupby(POINT).se.median(),
                         "ref_n_effective": traj.groupby(POINT).ref_n_effective.median()}).reset_index()


def figure(z: pd.DataFrame, points: pd.DataFrame, path: Path, wall_note: str) -> None:
    """One row per shear mode: |z| of trajectory and of pack replicas per quantity, before and
    after, and the trajectory replicas' sd over the median reported se per point (marker: the
    window and step)."""
    styles = (("plateau", "tab:red"), ("fixed", "tab:blue"))
    fig, axes = plt.subplots(2, 3, figsize=(17, 9.5))

    def strip(ax, d, column, quantities, marker="o", label=True):
        for k, q in enumerate(quantities):
            for j, (est, colour) in enumerate(styles):
                y = d[(d.quantity == q) & (d.estimator == est)][column]
                x = k + (j - 0.5) * 0.34 + np.random.default_rng(k).uniform(-0.09, 0.09, y.size)
                ax.scatter(x, y, s=12, color=colour, alpha=0.6, marker=marker,
                           label=ESTIMATORS[est] if k == 0 and label else None)
        ax.set_xticks(range(len(quantities)), quantities, rotation=30, ha="right")

    for row, mode in zip(axes, MODES):
        zm, pm = z[z["mode"] == mode], points[points["mode"] == mode]
        quantities = sorted(zm.quantity.unique())
        for ax, kind in zip(row[:2], KINDS):
            d = zm[zm.kind == kind].assign(abs_z=lambda f: f.z.abs())
            strip(ax, d, "abs_z", quantities)
            ax.axhline(1, color="k", ls=":", lw=0.8)
            ax.axhline(2, color="k", ls="--", lw=0.8)
            top = min(max(8.0, d.abs_z.max() * 1.05), 15.0)
            ax.set_ylim(0, top)
            note = wall_note if mode == "wall" else ""
            above = f", {int((d.abs_z > top).sum())} above the axis" if (d.abs_z > top).any() else ""
            ax.set_title(f"{MODES[mode]}{note}:\n{kind} replicas ({KINDS[kind]}){above}", fontsize=10)
            ax.set_ylabel("|z| = |x_i - mean of the others| / combined se")
        row[0].legend(loc="upper left", fontsize=8)
        unit = "deg" if mode == "wall" else "I ="
        for (window, step), marker in zip(pm.groupby(["window", "step"]).groups, "ovs^Dp<>*hX"):
            d = pm[(pm.window == window) & (pm.step == step)]
            strip(row[2], d.assign(ratio=d.replica_sd / d.se), "ratio", quantities, marker, label=False)
            row[2].scatter([], [], color="grey", marker=marker,
                           label=f"{window}, {step:g} {unit}" if mode == "wall" else f"{window}, {unit} {step:g}")
        row[2].axhline(1, color="k", lw=0.8)
        row[2].set_yscale("log")
        row[2].legend(fontsize=7, ncol=2, loc="upper right", framealpha=0.5)
        row[2].set_ylabel("trajectory replicas' sd / median reported se")
        row[2].set_title(f"{MODES[mode]}:\nper point, red before, blue after (above 1: se too small)", fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=100)


def _fmt(x, digits=2):
    return f"{x:.{digits}f}"


def coverage_table(z: pd.DataFrame, by: list[str]) -> list[str]:
    """Markdown rows: rms z, fraction within 2 se and max |z|, before and after, per group."""
    lines = ["| " + " | ".join(by) + " | n | rms z before | within 2 se before | max abs z before "
             "| rms z after | within 2 se after | max abs z after |",
             "| " + " | ".join("---" for _ in range(len(by) + 7)) + " |"]
    for key, g in z.groupby(by):
        key = key if isinstance(key, tuple) else (key,)
        cells = [f"{k:g}" if isinstance(k, float) else str(k) for k in key]
        before, after = g[g.estimator == "plateau"].z, g[g.estimator == "fixed"].z
        cells.append(str(len(after)))
        for zz in (before, after):
            cells += [_fmt(np.sqrt(np.mean(zz**2))), _fmt((zz.abs() < 2).mean()), _fmt(zz.abs().max(), 1)]
        lines.append("| " + " | ".join(cells) + " |")
    return lines


def confirmed_table(points: pd.DataFrame, quantities: list[str]) -> list[str]:
    """Per point: the scatter of trajectory replicas against the median reported se before and after."""
    lines = ["| mode | version | window | step | quantity | replica sd | median se before | median se after "
             "| sd / se after | reference series: effective samples (median) |",
             "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |"]
    p = points[points.quantity.isin(quantities)]
    for key, g in p.groupby(["mode", "version", "window", "step", "quantity"]):
        before, after = (g[g.estimator == e].iloc[0] for e in ("plateau", "fixed"))
        lines.append(f"| {key[0]} | {key[1]} | {key[2]} | {key[3]:g} | {key[4]} | {after.replica_sd:.3g} "
                     f"| {before.se:.3g} | {after.se:.3g} | {after.replica_sd / after.se:.2f} "
                     f"| {after.ref_n_effective:.0f} |")
    return lines


def line(g: pd.DataFrame) -> str:
    zz = g.z
    return (f"rms z {np.sqrt(np.mean(zz**2)):.2f}, {100 * (zz.abs() < 2).mean():.0f} % within 2 se, "
            f"max abs z {zz.abs().max():.1f} (n = {len(zz)})")


def run_minutes(df: pd.DataFrame, column: str) -> float:
    return df.groupby(["window", "version", "seed", "kick"])[column].first().sum() / 60


def provenance(everything: pd.DataFrame, current: bool) -> list[str]:
    wall, le = (everything[everything["mode"] == m] for m in MODES)
    return [
        "Made by `make bench-replicas` (`nice .venv/bin/python bench/replicas/run.py --kicks 3`, then",
        "`.venv/bin/python bench/replicas/report.py`; run here in parts, `--modes lees_edwards` then `--modes wall`,",
        "which resume one another), one LAMMPS run at a time on one core of the project's",
        "2-core machine while other jobs shared it: Lees-Edwards cell "
        f"{le.groupby(['window', 'version', 'seed', 'kick']).ngroups} runs, {run_minutes(le, 'run_wall_s'):.0f} "
        f"minutes of wall time ({run_minutes(le, 'run_cpu_s'):.0f} CPU minutes); wall cell "
        f"{wall.groupby(['window', 'version', 'seed', 'kick']).ngroups} runs, {run_minutes(wall, 'run_wall_s'):.0f} "
        + (f"minutes of wall time ({run_minutes(wall, 'run_cpu_s'):.0f} CPU minutes)." if current
           else "minutes of wall time (at commit 969ccb8)."),
        "",
        *(STALE_NOTE if not current else [
            "The wall rows are of the present code; those of commit 969ccb8, made before the changes listed",
            "in the last section, are kept in `before/results_wall.csv` and compared there."]),
    ]


STALE_NOTE = [
    "**The wall rows predate the present code** (`before/results_wall.csv`, made at commit 969ccb8); the",
    "changes since, and the runs repeated with the present code: last section.",
]
CHANGES_SINCE = [
    "Since commit 969ccb8: the wall reduction takes its control volume from the force-weighted contact lines",
    "(p^c, tau^c, phi move), I from the layer's velocity gradient and the truncated d_a (its se now from the",
    "layer rate's series, not V_top's), the preparation compresses frictionless before switching friction on",
    "and may relax its free height (other packs), the blow-up guard and the checkpoints run inside the deck",
    "(round-off-level changes of the trajectories), and wall rows carry a `steady` flag. The standard-error",
    "estimator (floerheo/blocking.py) is the same, so the coverage of V_top, gamma_dot = V_top / L_x2, p^c,",
    "tau^c and mu should carry over; that of I and phi rests on other series now.",
]


def setup(everything: pd.DataFrame) -> list[str]:
    wall, le = (everything[everything["mode"] == m] for m in MODES)
    return [
        "**Set-up.** The default config's floe set alpha = 1.2, beta = 20 m (S_tot = 400^2 m^2, d_min = 6 m,",
        f"{int(everything.n_floes.min())}-{int(everything.n_floes.max())} floes), p = 6 kPa, quick fidelity "
        "(stiffness number 800, dt = 0.02 t_c), versions A and B, the packs shared by both modes.",
        "- **wall cell**: spin-up 100 s, theta 24, 27, 30 deg in one run, where this cell flows. Windows per",
        "  theta step: 300 s (the quick level's) on 4 packs, 150 s on 2 packs (versions A and B), 1200 s on 2",
        "  packs (B only: in A the top body accelerates without bound at these angles). Windows that jammed",
        "  (quasi-static) are left out, as the fits leave them out.",
        "- **Lees-Edwards cell** (inputs/shear_lees_edwards.lmp): target I = "
        + ", ".join(f"{i:g}" for i in sorted(le.step.unique()))
        + " in one run (the demo's range), spin-up strain 1 and at least 3 feedback times tau_p, window of",
        "  strain 2 (the demo's) in versions A and B: trajectory replicas on 4 packs, pack replicas on 8; and",
        "  I = 2 alone with a window of strain 40 (10 tau_p) in version A on 2 packs, to measure a longer window.",
        "  Quantities: mu, p^c, tau^c, the held pressure -sigma_22 / p_target (no",
        "  reported se: the bench takes blocking.block_standard_error of its series), phi, I and the measured",
        "  layer rate gamma_dot_layer (the imposed gamma_dot has no error). All windows count; the `fit rows`",
        "  split keeps the steady, usable ones that the fits take.",
        "",
        "Replicas:",
        f"- **trajectory**: each pack run unperturbed and with every floe moved by 1e-9 of its diameter "
        f"({wall.kick.max()} times in the wall cell, {le.kick.max()} in the Lees-Edwards cell; round-off level,",
        "  the chaotic flow decorrelates the runs within the spin-up). They share their expected values exactly,",
        "  so their scatter is what a time average's standard error must cover;",
        "- **pack**: the unperturbed runs of independent floe sets and packs (fsd.seed). These also differ by the",
        "  sample of floe sizes (n_floes, d_a, phi), which no time average's error contains: shown for scale.",
        "",
        "Each run is reduced twice (floerheo/reduce.py, floerheo/lees_edwards.py): **before**, with the earlier",
        "estimator, the plateau of the blocking curve; **after**, with floerheo/blocking.py (integrated",
        "autocorrelation time with an automatic window, corrected for the bias of the subtracted mean, scaled by",
        "Student's t for its degrees of freedom): the se that rheology.csv reports. z of replica i:",
        "(x_i - mean of the other replicas) / sqrt(se_i^2 + sum_j!=i se_j^2 / (R-1)^2), standard normal when the",
        "se are right: rms z = 1, 95 % within 2 se. The reference series of a window (how many effective samples",
        "it holds, whether `blocking.mean_error(...).reliable`) is V_top in the wall cell, the packing fraction in",
        "the Lees-Edwards cell (its slowest series: it follows the height loop).",
    ]


def readme(everything: pd.DataFrame, z: pd.DataFrame, points: pd.DataFrame, current: bool) -> list[str]:
    traj = z[(z.kind == "trajectory") & (z.estimator == "fixed")]
    nudged = everything[(everything.kick > 0) & (everything.estimator == "fixed")]
    out = ["# Do the reported standard errors cover the scatter of replicas?", "",
           *provenance(everything, current), "", *setup(everything), "",
           "![|z| of every replica, before and after, per mode](coverage.png)", "",
           "## What this shows", ""]
    for mode in MODES:
        t, r = traj[traj["mode"] == mode], nudged[nudged["mode"] == mode].ref_increment_corr
        out.append(f"- {MODES[mode]}, trajectory replicas, every quantity and window, after: {line(t)}; "
                   f"before: {line(z[(z.kind == 'trajectory') & (z.estimator == 'plateau') & (z['mode'] == mode)])}. "
                   f"Nudged runs' increments of the reference series correlate with the unperturbed run's "
                   f"by r = {r.mean():+.3f} on average (largest |r| {r.abs().max():.2f}).")
    out += [*FINDINGS, "",
            "## Coverage, all quantities together", "",
            *coverage_table(z, ["mode", "kind", "version", "window"]), "",
            "## Trajectory replicas per quantity", "",
            *coverage_table(z[z.kind == "trajectory"], ["mode", "quantity"]), "",
            "## Lees-Edwards trajectory replicas per target I (window of strain 2)", "",
            *coverage_table(z[(z.kind == "trajectory") & (z["mode"] == "lees_edwards") & (z.window == "strain 2")],
                            ["step", "quantity"]), "",
            "## Lees-Edwards at I = 2: the demo's window (strain 2, 0.5 feedback times) against strain 40 (10)", "",
            "Trajectory replicas of the same two packs (version A, packs 1 and 2, 5 runs each).", "",
            *coverage_table(z[(z.kind == "trajectory") & (z["mode"] == "lees_edwards") & (z.version == "A")
                              & (z.step == 2.0) & z.seed.isin([1, 2])], ["window", "quantity"]), "",
            "## Lees-Edwards: the fits' rows (steady and usable) against the others (trajectory replicas)", "",
            *coverage_table(z[(z.kind == "trajectory") & (z["mode"] == "lees_edwards")]
                            .assign(fit_row=lambda f: f.fit_row.map({True: "yes", False: "no"})), ["fit_row", "quantity"]),
            "",
            "## By whether the window holds its own error (trajectory replicas)", "",
            "`reliable`: blocking.mean_error of the reference series (V_top; Lees-Edwards: phi) found",
            "its window and counts >= 10 effective samples.", "",
            *coverage_table(z[z.kind == "trajectory"].assign(reliable=lambda f: f.reliable.map({True: "yes", False: "no"})),
                            ["mode", "reliable", "quantity"]), "",
            "## The standard error that replicas confirm", "",
            "Replica sd: the scatter of one pack's trajectory replicas, pooled over packs (4 runs a pack in the wall",
            "cell, 5 in the Lees-Edwards cell; its own relative uncertainty is ~20-40 %).", "",
            *confirmed_table(points, ["mu", "inertial_number", "v_top_mean", "p_c_Pa", "sigma_22_over_p", "phi"])]
    return out


# What the numbers above say, read by eye from the tables (rerun report.py: the tables are regenerated,
# this reading is not).
FINDINGS = [
    "- **In short**: yes for mu, tau^c, p^c and I in both modes (the quantities of the mu(I) fits); the held",
    "  pressure is covered with room; no for phi and the layer rate where a Lees-Edwards window lasts less",
    "  than a few height-loop times (I >= 0.4 at the demo's strain 2), and for the wall's layer rate where",
    "  the top body accelerates (rows the fits leave out). Per quantity and mode:",
    "- **Lees-Edwards, what holds**: the se that rheology.csv reports for mu, tau^c, p^c and I cover the",
    "  scatter of trajectory replicas at every target I and in both versions (rms z 0.5-1.4 per version and I,",
    "  85-100 % within 2 se; tables below). mu, the fitted quantity: rms z 0.99, 97 % within 2 se. p^c and the",
    "  held pressure -sigma_22 / p are covered with room (rms z 0.74 and 0.48; sd / se 0.2-0.65 for",
    "  -sigma_22 / p): the height loop is an integral feedback that pins the window's mean of sigma_22 more",
    "  tightly than its fluctuations suggest, and blocking.py credits no anticorrelation (tau_int >= 1/2).",
    "- **Lees-Edwards, what does not hold**: phi at I = 2 (rms z 1.88, 70 % within 2 se; version A 2.11 and",
    "  55 %, sd / se 1.9) and the layer rate gamma_dot_layer at I = 0.4 (rms z 1.72, 78 %; version A 2.11, 65 %).",
    "  Both follow the box-height loop, whose time tau_p = 2 inertial times is ~40 s on these packs, and the",
    "  demo's window of strain 2 lasts 1 / I loop times (20 at I = 0.05, 2.5 at 0.4, 0.5 at 2): at I >= 0.4 the",
    "  autocorrelation of phi and of the layer rate has not decayed within a quarter of the window in 55-100 %",
    "  of the windows (`blocking.mean_error(x).decayed` false, so `reliable` false), and the estimator sums a",
    "  truncated tau_int. The t-scaling for few degrees of freedom does not make up for a correlation the",
    "  window cannot see. I itself stays covered (its se adds half the pressure's relative error).",
    "- **The remedy measured**: at I = 2 a window of 10 loop times (strain 40, table below) brings phi from",
    "  rms z 2.41 (50 % within 2 se) to 0.67 (100 %) and the layer rate from 1.81 to 0.50 on the same two packs,",
    "  every quantity within 2 se (n = 10 each; these runs start at I = 2 from the prepared pack, spin-up 3",
    "  loop times as in the demo). A change of the estimator is no substitute: on the strain-2 runs' own",
    "  series, letting blocking.mean_error sum up to half the window (min_blocks = 2 instead of 4) helps in",
    "  version A (rms z of phi at I = 2 2.1 -> 1.4, of the rate at I = 0.4 2.1 -> 1.5) and hurts in B (phi at",
    "  I = 2 1.6 -> 2.1; a probe on the runs' series, not in the tables): no estimator sees a correlation",
    "  longer than its window.",
    "- **Applied since** (after these runs): (1) a floor on the Lees-Edwards window in loop times,",
    "  window = max(window_strain / gamma_dot, m tau_p), config key `lees_edwards.window_feedback_times`",
    "  (default m = 10, as measured here; lees_edwards.window_s, the deck's n_window, the pre-flight's",
    "  cost); on the demo's targets 0.05-2 it lengthens the simulated time of a run 1.55x, the cost falling",
    "  on the fast rates, whose steps are the cheap ones. The Lees-Edwards tables above were measured with",
    "  the former strain-2 windows (and `pair_style granular`, the former default); at the present windows",
    "  only I = 2, version A, two packs (n = 10) are measured, and I = 0.15 was not in the study.",
    "  (2) Not applied: a",
    "  Lees-Edwards row should carry the effective samples of phi (`phi_n_effective`, as wall rows carry",
    "  `v_top_n_effective`) and report its phi and layer-rate se as not reliable where",
    "  `blocking.mean_error(phi).reliable` is false. That flag alone does not sort the covered from the",
    "  uncovered windows here (phi covered no better where it is true: rms z 1.40 against 1.26), so it is a",
    "  warning, not a correction; no correction factor is proposed: the shortfall grows with 1 / I.",
    "- **Pack replicas** (8 floe sets): the time-average se also cover the scatter between floe sets for mu,",
    "  tau^c, p^c and I (rms z 0.4-1.2), not for phi (rms z 1.2-2.4: the floe-size sample sets the packing",
    "  fraction) nor for the layer rate at I = 2: a phi of one floe set carries a finite-size scatter beyond",
    "  its error bar, as in the wall cell.",
    "- The nudged runs are independent of the unperturbed one by the window: their increments of the shear",
    "  stress (hundreds of effective samples) correlate by r = 0.00 on average, |r| <= 0.41; those of phi",
    "  (3-15 effective samples, the reference series of the tables) scatter symmetrically about 0 (-0.57 to",
    "  +0.68 at I = 2), as two independent slow series do.",
    "- One run (version A, pack 2, nudge 2) tripped the blow-up guard in its I = 2 spin-up (kinetic energy",
    "  10-fold within 2 contact times while the cell height swung from 484 to 802 m); rerun, it resumed from",
    "  the restart at the end of I = 0.4 and passed (a restart does not continue a trajectory bit for bit), so",
    "  its I = 2 window comes from the resumed run and its wall time counts that part only.",
    "- **Wall cell, rerun with the present code** (all 56 runs; the rows of commit 969ccb8 beside them in",
    "  the last section): the se cover the trajectory scatter of mu, tau^c, p^c, phi, V_top and",
    "  gamma_dot = V_top / L_x2 (rms z 0.6-1.05). Not covered: the layer rate gamma_dot_layer, new since",
    "  969ccb8 and now the rate in I, in version A at 30 deg with the quick level's 300 s window (rms z 3.1,",
    "  69 % within 2 se, max 9.7; I there 1.8, 88 %): the top body accelerates through these windows, the",
    "  layer rate comes from 30 profile frames a window, and its drift between replicas is not in their",
    "  errors. Those windows are not steady, and the fits leave them out. In the rows the fits take (steady",
    "  and usable, 24 of 146 trajectory windows), mu and I are covered (rms z 1.07 and 0.91), V_top and",
    "  gamma_dot = V_top / L_x2 less so (rms z 1.5, 79-83 % within 2 se): among windows of a few correlation",
    "  times, those whose correlation time came out short by chance are the ones that pass the steady test's",
    "  10 effective samples, as the rows of 969ccb8 showed for `reliable`. Pack replicas of version B scatter",
    "  beyond the time-average errors (rms z 1.57): finite-size scatter between floe sets.",
]


def rerun_section(stale: pd.DataFrame) -> list[str]:
    """The wall runs repeated with the present code beside the same runs' stale rows."""
    if not WALL_NEW.exists():
        return []
    new = wall_rows(WALL_NEW)
    runs = ["window", "version", "seed", "kick"]
    keys = new[runs].drop_duplicates()
    same = stale.merge(keys, on=runs)
    z_new, z_old = z_scores(new), z_scores(same)
    n_runs = len(keys)
    return ["## Wall cell: the present code against commit 969ccb8", "", *CHANGES_SINCE, "",
            f"{n_runs} of the {stale.groupby(runs).ngroups} wall runs, repeated with the present code (results_wall.csv; "
            f"{run_minutes(new, 'run_wall_s'):.0f} minutes of wall time, {run_minutes(new, 'run_cpu_s'):.0f} CPU "
            "minutes), beside the same runs' rows of commit 969ccb8 (groups of fewer than 3 replicas left out).", "",
            "Present code:", "", *coverage_table(z_new, ["kind", "version", "window"]), "",
            "Commit 969ccb8, the same runs:", "", *coverage_table(z_old, ["kind", "version", "window"]), "",
            "Present code, trajectory replicas per quantity and theta, by whether the window is a fit row",
            "(steady and usable; version A's top body accelerates through its windows at 30 deg):", "",
            *coverage_table(z_new[z_new.kind == "trajectory"].assign(
                fit_row=lambda f: f.fit_row.map({True: "yes", False: "no"})), ["fit_row", "quantity"]), "",
            "Present code, trajectory replicas, the layer rate and I per version, window and theta:", "",
            *coverage_table(z_new[(z_new.kind == "trajectory") & z_new.quantity.isin(["gamma_dot_layer_per_s",
                                                                                       "inertial_number"])],
                            ["quantity", "version", "window", "step"]), ""]


def main():
    stale = wall_rows(WALL_STALE)
    runs = ["window", "version", "seed", "kick"]
    new = wall_rows(WALL_NEW) if WALL_NEW.exists() else stale.iloc[:0]
    # The wall rows of the present code once they hold every run of the study, else the stale ones.
    current = new[runs].drop_duplicates().shape[0] >= stale[runs].drop_duplicates().shape[0]
    everything = pd.concat([new if current else stale, le_rows(LE_SOURCE)], ignore_index=True)
    z = z_scores(everything)
    points = pooled_scatter(everything)
    figure(z, points, HERE / "coverage.png", "" if current else " (rows of commit 969ccb8)")
    summary(z).to_csv(HERE / "summary.csv", index=False, float_format="%.4g")
    write_markdown(HERE, readme(everything, z, points, current) + rerun_section(stale))


if __name__ == "__main__":
    main()
