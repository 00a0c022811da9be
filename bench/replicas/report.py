"""Coverage of the reported standard errors against replica scatter: README.md and coverage.png
from results.csv (bench/replicas/run.py).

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


def loo_z(values: np.ndarray, se: np.ndarray) -> np.ndarray:
    """Leave-one-out z-scores of replicas with standard errors se."""
    r = values.size
    others = (values.sum() - values) / (r - 1)
    var_others = ((se**2).sum() - se**2) / (r - 1) ** 2
    return (values - others) / np.sqrt(se**2 + var_others)


def flowing(df: pd.DataFrame) -> pd.DataFrame:
    """Windows that flow: a run that jammed (quasi-static) sits on another branch than its
    flowing replicas, and the fits leave it out as well."""
    return df[~df.quasi_static.astype(bool)]


def z_scores(df: pd.DataFrame) -> pd.DataFrame:
    rows = []
    keys = ["window_s", "version", "theta_deg", "quantity", "estimator"]
    # Trajectory replicas: every run of one pack; pack replicas: the unperturbed run of each pack.
    groups = {"trajectory": (df, keys + ["seed"]), "pack": (df[df.kick == 0], keys)}
    for kind, (data, by) in groups.items():
        for key, g in data.groupby(by):
            if len(g) < 3:
                continue
            z = loo_z(g.value.to_numpy(), g.se.to_numpy())
            for (_, r), zi in zip(g.iterrows(), z):
                rows.append({**dict(zip(by, key)), "kind": kind, "seed": r.seed, "kick": r.kick, "z": zi,
                             "se": r.se, "replica_sd": g.value.std(ddof=1), "reliable": bool(r.v_top_reliable)})
    return pd.DataFrame(rows)


def summary(z: pd.DataFrame) -> pd.DataFrame:
    def stats(g):
        a = g.z.abs()
        return pd.Series({"n": len(g), "rms_z": np.sqrt(np.mean(g.z**2)), "within_1se": (a < 1).mean(),
                          "within_2se": (a < 2).mean(), "max_abs_z": a.max(),
                          "replica_sd_over_se": np.median(g.replica_sd / g.se)})
    return z.groupby(["kind", "version", "quantity", "estimator"]).apply(stats, include_groups=False).reset_index()


def pooled_scatter(df: pd.DataFrame) -> pd.DataFrame:
    """Per point (version, window, theta, quantity, estimator): the sd of one pack's trajectory
    replicas pooled over packs, and the median reported se."""
    keys = ["version", "window_s", "theta_deg", "quantity", "estimator"]
    var = df.groupby(keys + ["seed"]).value.var(ddof=1).groupby(level=keys).mean()
    return pd.DataFrame({"replica_sd": np.sqrt(var), "se": df.groupby(keys).se.median(),
                         "v_top_n_effective": df.groupby(keys).v_top_n_effective.median()}).reset_index()


def figure(z: pd.DataFrame, points: pd.DataFrame, path: Path) -> None:
    quantities = sorted(z.quantity.unique())
    styles = (("plateau", "tab:red"), ("fixed", "tab:blue"))
    fig, axes = plt.subplots(1, 3, figsize=(16, 4.8))

    def strip(ax, d, column):
        for k, q in enumerate(quantities):
            for j, (est, colour) in enumerate(styles):
                y = d[(d.quantity == q) & (d.estimator == est)][column]
                x = k + (j - 0.5) * 0.34 + np.random.default_rng(k).uniform(-0.09, 0.09, y.size)
                ax.scatter(x, y, s=9, color=colour, alpha=0.6, label=ESTIMATORS[est] if k == 0 else None)
        ax.set_xticks(range(len(quantities)), quantities, rotation=30, ha="right")

    for ax, kind in zip(axes[:2], KINDS):
        d = z[z.kind == kind].assign(abs_z=lambda f: f.z.abs())
        strip(ax, d, "abs_z")
        ax.axhline(1, color="k", ls=":", lw=0.8)
        ax.axhline(2, color="k", ls="--", lw=0.8)
        ax.set_ylim(0, max(8.0, d.abs_z.max() * 1.05))
        ax.set_title(f"{kind} replicas ({KINDS[kind]})")
        ax.set_ylabel("|z| = |x_i - mean of the others| / combined se")
    axes[0].legend(loc="upper left", fontsize=8)
    strip(axes[2], points.assign(ratio=points.replica_sd / points.se), "ratio")
    axes[2].axhline(1, color="k", lw=0.8)
    axes[2].set_yscale("log")
    axes[2].set_ylabel("trajectory replicas' sd / median reported se")
    axes[2].set_title("per (version, window, theta): above 1, se too small")
    fig.tight_layout()
    fig.savefig(path, dpi=110)


def _fmt(x, digits=2):
    return f"{x:.{digits}f}"


def coverage_table(z: pd.DataFrame, by: list[str]) -> list[str]:
    """Markdown rows: rms z, fraction within 2 se and max |z|, before and after, per group."""
    lines = ["| " + " | ".join(by) + " | n | rms z before | within 2 se before | max abs z before "
             "| rms z after | within 2 se after | max abs z after |",
             "| " + " | ".join("---" for _ in range(len(by) + 7)) + " |"]
    for key, g in z.groupby(by):
        key = key if isinstance(key, tuple) else (key,)
        cells = [str(k) for k in key]
        before, after = g[g.estimator == "plateau"].z, g[g.estimator == "fixed"].z
        cells.append(str(len(after)))
        for zz in (before, after):
            cells += [_fmt(np.sqrt(np.mean(zz**2))), _fmt((zz.abs() < 2).mean()), _fmt(zz.abs().max(), 1)]
        lines.append("| " + " | ".join(cells) + " |")
    return lines


def confirmed_table(points: pd.DataFrame, quantities: list[str]) -> list[str]:
    """Per point: the scatter of trajectory replicas against the median reported se before and after."""
    lines = ["| version | window [s] | theta [deg] | quantity | replica sd | median se before | median se after "
             "| v_top: effective samples (median) |", "| --- | --- | --- | --- | --- | --- | --- | --- |"]
    p = points[points.quantity.isin(quantities)]
    for key, g in p.groupby(["version", "window_s", "theta_deg", "quantity"]):
        before, after = (g[g.estimator == e].iloc[0] for e in ("plateau", "fixed"))
        lines.append(f"| {key[0]} | {key[1]:g} | {key[2]:g} | {key[3]} | {after.replica_sd:.3g} "
                     f"| {before.se:.3g} | {after.se:.3g} | {after.v_top_n_effective:.1f} |")
    return lines


def _line(g: pd.DataFrame) -> str:
    zz = g.z
    return (f"rms z {np.sqrt(np.mean(zz**2)):.2f}, {100 * (zz.abs() < 2).mean():.0f} % within 2 se, "
            f"max abs z {zz.abs().max():.1f} (n = {len(zz)})")


def _range(df: pd.DataFrame, window_s: float) -> str:
    d = df[(df.window_s == window_s) & (df.quantity == "v_top_mean") & (df.estimator == "fixed")]
    med = d.groupby(["version", "theta_deg"]).v_top_n_effective.median()
    return f"{med.min():.0f}-{med.max():.0f}"


def findings(df: pd.DataFrame, traj: pd.DataFrame) -> list[str]:
    before, after = traj[traj.estimator == "plateau"], traj[traj.estimator == "fixed"]
    r = df[(df.kick > 0) & (df.quantity == "v_top_mean") & (df.estimator == "fixed")].v_top_increment_corr
    rel = after[after.reliable.astype(bool)]
    unrel = after[~after.reliable.astype(bool)]
    return [
        "## What this shows",
        "",
        "- The nudged runs are independent of the unperturbed one by the averaging window: their V_top increments",
        f"  correlate with r = {r.mean():+.3f} on average (largest |r| {r.abs().max():.2f}; "
        "1.0 at the start of the spin-up).",
        f"- Trajectory replicas, every quantity, window and version: before {_line(before)}; "
        f"after {_line(after)}.",
        f"- Windows whose top-body series holds its own error (`blocking.mean_error(v_top).reliable`): {_line(rel)}."
        if len(rel) else "- No window's top-body series held 10 effective samples.",
        f"- Windows that do not: {_line(unrel)}." if len(unrel) else "",
        f"- The quick level's 300 s window holds {_range(df, 300.0)} effective samples of V_top (median per point):",
        "  its errors are right on average but each rests on few degrees of freedom; where a window drifts",
        "  (version A, the top body accelerating through it) the drift inflates the error, so those are",
        "  conservative. Windows the estimator calls reliable are covered a little less well (rms z above 1",
        "  for V_top and I): among windows of a few correlation times, those whose correlation time came out",
        "  short by chance are the ones that look reliable. At 1200 s coverage holds (table below).",
        "- Pack replicas also differ by their floe sets (phi, V_top and I most): a single floe set's point carries",
        "  that finite-size scatter on top of its time-average error; only pack replicas measure it.",
        "- On AR(1) series of known variance of the mean (tests/test_blocking.py, 600 replicas each), +- 1.96 se",
        "  covers 91-95 % of the means after (median se 1.0-1.2x the true one), 66-83 % before, on windows of",
        "  5-21 effective samples n / (2 tau_int) (n = 30 and 400); 94-96 % after on long ones (n = 4096).",
    ]


def readme(everything: pd.DataFrame, z: pd.DataFrame) -> list[str]:
    df = flowing(everything)
    traj = z[z.kind == "trajectory"]
    runs = everything.groupby(["window_s", "version", "seed", "kick", "theta_deg"]).quasi_static.first()
    jammed = ", ".join(f"{v} {w:g} s theta {t:g} deg pack {s} nudge {k}" for (w, v, s, k, t) in runs[runs].index)
    return [
        "# Do the reported standard errors cover the scatter of replicas?",
        "",
        "Made by `make bench-replicas` (`nice .venv/bin/python bench/replicas/run.py --kicks 3`, then",
        "`.venv/bin/python bench/replicas/report.py`), one LAMMPS run at a time on the project's 2-core machine:",
        f"{everything.groupby(['window_s', 'version', 'seed', 'kick']).run_wall_s.first().sum() / 60:.0f} minutes "
        "of wall time for the shear runs, one at a time, while other jobs shared the machine.",
        "",
        "**Set-up.** The default config's floe set alpha = 1.2, beta = 20 m (S_tot = 400^2 m^2, d_min = 6 m,",
        f"{int(df.n_floes.min())}-{int(df.n_floes.max())} floes), p = 6 kPa, quick fidelity "
        "(stiffness number 800, dt = 0.02 t_c,",
        "spin-up 100 s), theta 24, 27, 30 deg in one run, where this cell flows. Windows per theta step:",
        "300 s (the quick level's) on 4 packs, 150 s on 2 packs (versions A and B), 1200 s on 2 packs (B only: in A",
        "the top body accelerates without bound at these angles). Replicas:",
        "- **trajectory**: each pack run unperturbed and with every floe moved by 1e-9 of its diameter, 3 times",
        "  (round-off level; the chaotic flow decorrelates the runs within the spin-up). They share their",
        "  expected values exactly, so their scatter is what a time average's standard error must cover;",
        "- **pack**: the unperturbed runs of independent floe sets and packs (fsd.seed). These also differ by the",
        "  sample of floe sizes (n_floes, d_a, phi), which no time average's error contains: shown for scale.",
        "",
        "Each run is reduced twice (floerheo/reduce.py): **before**, with the earlier estimator, the plateau of the",
        "blocking curve; **after**, with floerheo/blocking.py (integrated autocorrelation time with an automatic",
        "window, corrected for the bias of the subtracted mean, scaled by Student's t for its degrees of freedom).",
        "z of replica i: (x_i - mean of the other replicas) / sqrt(se_i^2 + sum_j!=i se_j^2 / (R-1)^2), standard",
        "normal when the se are right: rms z = 1, 95 % within 2 se. Windows that jammed (quasi-static) are left",
        f"out, as the fits leave them out: {runs.sum()} of {runs.size} ({jammed or 'none'}).",
        "",
        "![|z| of every replica, before and after](coverage.png)",
        "",
        *findings(df, traj),
        "",
        "## Coverage, all quantities together",
        "",
        "Quantities: " + ", ".join(f"`{q}`" for q in sorted(df.quantity.unique())) + ".",
        "",
        *coverage_table(z, ["kind", "version", "window_s"]),
        "",
        "## Trajectory replicas per quantity",
        "",
        *coverage_table(traj, ["quantity"]),
        "",
        "## By whether the window holds its own error (trajectory replicas)",
        "",
        "`v_top reliable`: blocking.mean_error of the top-body series found its window and counts >= "
        "10 effective samples.",
        "",
        *coverage_table(traj.assign(v_top_reliable=traj.reliable.map({True: "yes", False: "no"})),
                        ["v_top_reliable", "quantity"]),
        "",
        "## The standard error that replicas confirm",
        "",
        "Replica sd: the scatter of one pack's trajectory replicas, pooled over packs (4 runs a pack; its own",
        "relative uncertainty is ~25-40 %).",
        "",
        *confirmed_table(pooled_scatter(df), ["mu", "inertial_number", "v_top_mean"]),
    ]


def main():
    everything = pd.read_csv(HERE / "results.csv")
    df = flowing(everything)
    z = z_scores(df)
    figure(z, pooled_scatter(df), HERE / "coverage.png")
    summary(z).to_csv(HERE / "summary.csv", index=False)
    write_markdown(HERE, readme(everything, z))


if __name__ == "__main__":
    main()
