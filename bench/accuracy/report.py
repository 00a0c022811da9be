"""Turn work/runs.csv (run.py) into README.md, pareto.png and results.csv.

Beside each number the report keeps the one this benchmark measured before the engine and the
cell changed (before/summary.csv and before/results.csv, commit BEFORE_COMMIT; BEFORE_MADE_WITH
says how those were made).

    .venv/bin/python bench/accuracy/report.py
"""

from __future__ import annotations

import re
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.ticker import FormatStrFormatter, LogLocator, NullFormatter  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent))

from common import write_markdown  # noqa: E402

sys.path.insert(0, str(HERE.parent / "paper_scale"))
import levels  # noqa: E402  (bench/paper_scale/levels.py: the levels against `paper`, measured)

from floerheo import fidelity  # noqa: E402

# Compared quantities and their within-run errors. gamma_dot_layer_per_s is the rate in I (the
# reduction's default); gamma_dot_per_s is the boundary rate V_top / L_x2, kept beside it.
QUANTITIES = {"mu": "mu_se", "p_c_Pa": "p_c_se", "gamma_dot_layer_per_s": "gamma_dot_layer_se",
              "gamma_dot_per_s": "gamma_dot_se", "phi": "phi_se", "inertial_number": "inertial_number_se"}
BEFORE = HERE / "before"
# The commit whose numbers are in before/, and what has changed since.
BEFORE_COMMIT = "9f6a61d"
BEFORE_MADE_WITH = (
    "made with `pair_style granular` (then the default contact), `fix enforce2d`, the top body's force "
    "through a per-step variable, the blow-up guard on F_n / k_n against r_min and the reduction from "
    "floe and contact frames. Since then: the 2D floe contact `pair_style floe2d` is the default "
    "(numerics.contact_pair; same law, tests/test_floe2d.py), no enforce2d with it, the top force as numbers "
    "per theta step, the guard on each contact's overlap against its own limit (compute floe/overlap) and the "
    "in-situ reduction (compute floe/contact_sums; agrees with the frame-based one to 1e-6)")


def summarise(runs: pd.DataFrame) -> pd.DataFrame:
    """Mean over replicas per (variant, theta) and its standard error: the larger of the
    replica scatter and the propagated within-run (block-averaged) errors."""
    rows = []
    for (variant, theta), d in runs.groupby(["variant", "theta_deg"]):
        row = {"variant": variant, "theta_deg": theta, "replicas": len(d), "cpu_s": d.cpu_s.mean(),
               "n_floes": d.n_floes.mean(), "quasi_static_share": d.quasi_static.mean()}
        for flag in ("steady", "usable"):
            if flag in d:
                row[f"{flag}_share"] = d[flag].astype(bool).mean()
        for q, se in QUANTITIES.items():
            if q not in d:
                continue
            scatter = d[q].std(ddof=1) / np.sqrt(len(d)) if len(d) > 1 else np.nan
            within = np.sqrt(np.sum(d[se] ** 2)) / len(d)
            row[q] = d[q].mean()
            row[q + "_err"] = np.nanmax([scatter, within])
        rows.append(row)
    return pd.DataFrame(rows)


def against_reference(s: pd.DataFrame) -> pd.DataFrame:
    ref = s[s.variant == "reference"].set_index("theta_deg")
    out = []
    for _, r in s.iterrows():
        rr = ref.loc[r.theta_deg]
        row = {"variant": r.variant, "theta_deg": r.theta_deg, "cpu_s": r.cpu_s, "speedup": rr.cpu_s / r.cpu_s}
        for q in QUANTITIES:
            if q not in s:
                continue
            row[f"d_{q}"] = r[q] - rr[q]
            row[f"d_{q}_noise"] = np.hypot(r[q + "_err"], rr[q + "_err"])
        out.append(row)
    return pd.DataFrame(out)


def pareto(costs, errors):
    """Indices not dominated in (cost, error), both smaller-better."""
    idx = []
    for i, (c, e) in enumerate(zip(costs, errors)):
        if not any((c2 <= c and e2 <= e) and (c2 < c or e2 < e) for c2, e2 in zip(costs, errors)):
            idx.append(i)
    return idx


def per_setting(s: pd.DataFrame, d: pd.DataFrame, thetas=None) -> pd.DataFrame:
    """Per setting: CPU, speed-up and the mean over theta points of |d mu| / mu_ref (with its
    noise), |d p_c| / p_c and |d phi|; ``thetas``: only those points."""
    ref = s[s.variant == "reference"].set_index("theta_deg")
    if thetas is not None:
        d = d[d.theta_deg.isin(thetas)]
    per = []
    for variant, g in d.groupby("variant"):
        mu_ref = ref.loc[g.theta_deg, "mu"].to_numpy()
        per.append({"variant": variant, "cpu_s": g.cpu_s.mean(), "speedup": g.speedup.mean(),
                    "mu_rel_error": np.mean(np.abs(g.d_mu.to_numpy()) / mu_ref),
                    "mu_rel_noise": np.sqrt(np.sum((g.d_mu_noise.to_numpy() / mu_ref) ** 2)) / len(g),
                    "p_rel_error": np.mean(np.abs(g.d_p_c_Pa) / ref.loc[g.theta_deg, "p_c_Pa"].to_numpy()),
                    "phi_abs_error": np.mean(np.abs(g.d_phi))})
    return pd.DataFrame(per).sort_values("cpu_s").set_index("variant", drop=False)


def main():
    if not (HERE / "work" / "runs.csv").is_file():
        print("bench/accuracy: no work/runs.csv (run.py's raw runs): refreshing only the `paper` row and section "
              "from bench/paper_scale's reference")
        refresh_paper()
        return
    runs = pd.read_csv(HERE / "work" / "runs.csv")
    s = summarise(runs)
    d = against_reference(s)
    d.to_csv(HERE / "results.csv", index=False)
    s.to_csv(HERE / "summary.csv", index=False)
    ref = s[s.variant == "reference"].set_index("theta_deg")
    per = per_setting(s, d)
    s0, d0 = pd.read_csv(BEFORE / "summary.csv"), pd.read_csv(BEFORE / "results.csv")
    ref0 = s0[s0.variant == "reference"].set_index("theta_deg")
    per0 = per_setting(s0, d0)
    flowing = sorted(runs.theta_deg.unique())[-2:]  # 27 and 30 deg: the cell flows
    per_flow, per0_flow = per_setting(s, d, flowing), per_setting(s0, d0, flowing)
    front = pareto(per.cpu_s.to_numpy(), np.maximum(per.mu_rel_error.to_numpy(), 1e-4))

    plot_pareto(per, per0, front, runs.theta_deg.nunique())

    def fmt(v, e, scale=1.0, digits=3):
        return f"{v * scale:+.{digits}f} ± {e * scale:.{digits}f}" + (" **" if abs(v) > 2 * e else "")

    def pct(table, variant, col="mu_rel_error"):
        return f"{100 * table.loc[variant, col]:.1f}" if variant in table.index else ""

    n_rep = int(s.replicas.max())
    rate_def = ", ".join(runs.shear_rate_definition.unique())
    length_def = ", ".join(runs.inertial_length_definition.unique())
    ref_runs = runs[runs.variant == "reference"]
    lines = [
        "# Accuracy against cost of the speed knobs",
        "",
        "Made by `make bench-accuracy` (`bench/accuracy/run.py --replicas 2 --jobs 1"
        + ("" if per0.index.difference(per.index).empty else
           " --variants " + " ".join(f"'{v}'" if " " in v else v for v in per.sort_values("cpu_s", ascending=False).index))
        + "`, then `report.py`) on the project's 2-core machine, shared with other jobs: CPU s are LAMMPS's "
        "loop times times the CPU use it printed (`cpu_s`; the loop's wall time is `loop_s` in `work/runs.csv`).",
        "",
        "**Set-up.** The default config's largest floe set (alpha = 1.8, beta = 20 m, S_tot = 400^2 m^2, d_min = 6 m, "
        f"{ref_runs.n_floes.min():.0f}-{ref_runs.n_floes.max():.0f} floes), p = 6 kPa, version A, five theta steps "
        "run one after the other in each run: 18 deg (creep), 21 and 24 deg (intermittent, dense flow), 27 and "
        f"30 deg (flowing). Each setting is run on {n_rep} independent floe placements (replicas).",
        "**Reference**: the stiffest, smallest-step, longest setting that fits this machine: stiffness number",
        "k_n/(p h) = 8333 (k_n = 1e-2 E h), dt = 0.01 t_c, spin-up 100 s and window 600 s per theta step.",
        "Every other row changes one knob (or, for the fidelity levels, several) from the reference.",
        "Errors: per (setting, theta) the mean over replicas, with the larger of the replica scatter and the",
        "within-run errors (autocorrelation-time estimate, floerheo/blocking.py); a difference from the reference "
        "is marked ** when it exceeds twice its noise (a bias, not noise).",
        "",
        f"**Rates and I.** gamma_dot in the tables is the layer rate `gamma_dot_layer_per_s` (reduce.shear_rate = "
        f"{rate_def}: the slope of the sheared floes' velocity profile), the rate in I; the boundary rate "
        "`gamma_dot_per_s` = V_top / L_x2 stands beside it. I = d_a gamma_dot sqrt(rho / p^c) with d_a of the "
        f"truncated distribution (reduce.inertial_length = {length_def}); the reference table also gives I with "
        "the boundary rate.",
        "",
        f"**Before.** Columns marked *before* are this benchmark's numbers as committed in {BEFORE_COMMIT} "
        f"(`before/summary.csv`, `before/results.csv`), {BEFORE_MADE_WITH}.",
        "",
        "![Pareto front](pareto.png)",
        "",
        "## The reference, per theta step",
        "",
        "| theta [deg] | mu | mu before | p_c [Pa] | p_c before | gamma_dot layer [1/s] | gamma_dot boundary [1/s] | "
        "boundary before | I (layer rate) | I (boundary rate) | -sigma_22/p | steady | usable | quasi-static |",
        "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |",
    ]
    for theta, g in ref_runs.groupby("theta_deg"):
        r, r0 = ref.loc[theta], ref0.loc[theta]
        lines.append(
            f"| {theta:g} | {r.mu:.3f} ± {r.mu_err:.3f} | {r0.mu:.3f} ± {r0.mu_err:.3f} | {r.p_c_Pa:.0f} | "
            f"{r0.p_c_Pa:.0f} | {r.gamma_dot_layer_per_s:.2e} ± {r.gamma_dot_layer_per_s_err:.1e} | "
            f"{r.gamma_dot_per_s:.2e} ± {r.gamma_dot_per_s_err:.1e} | {r0.gamma_dot_per_s:.2e} | "
            f"{r.inertial_number:.2e} | {g.inertial_number_boundary_rate.mean():.2e} | "
            f"{g.sigma_22_over_p.mean():.3f} | {int(g.steady.sum())} of {len(g)} | {int(g.usable.sum())} of {len(g)} | "
            f"{int(g.quasi_static.sum())} of {len(g)} |")
    lines += [
        "",
        "## Cost and mean error per setting",
        "",
        "mean abs(d mu)/mu_ref over the five theta steps, and over the two flowing ones (27, 30 deg); *before*: the "
        f"same from {BEFORE_COMMIT}.",
        "",
        "| setting | CPU s / run | before | speed-up vs reference | mean abs(d mu)/mu_ref [%] | noise [%] | before [%] | "
        "at 27-30 deg [%] | before [%] | mean abs(d p_c)/p_c [%] | mean abs(d phi) | on the Pareto front |",
        "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |",
    ]
    for i, r in enumerate(per.itertuples()):
        v = r.variant
        cpu0 = f"{per0.loc[v, 'cpu_s']:.0f}" if v in per0.index else ""
        lines.append(f"| {v} | {r.cpu_s:.0f} | {cpu0} | {r.speedup:.1f} | {100 * r.mu_rel_error:.1f} | "
                     f"{100 * r.mu_rel_noise:.1f} | {pct(per0, v)} | {pct(per_flow, v)} | {pct(per0_flow, v)} | "
                     f"{100 * r.p_rel_error:.1f} | {r.phi_abs_error:.4f} | {'yes' if i in front else ''} |")
    for v in per0.index.difference(per.index):  # settings this rerun left out
        lines.append(f"| {v} (not rerun) | | {per0.loc[v, 'cpu_s']:.0f} | | | | {pct(per0, v)} | | "
                     f"{pct(per0_flow, v)} | | | |")
    lines += ["", "## Each knob at each point (difference from the reference ± noise)", "",
              "| setting | theta [deg] | d mu | d mu before | d p_c [Pa] | d gamma_dot layer [1/s] | "
              "d gamma_dot boundary [1/s] | d phi | steady (replicas) |",
              "| --- | --- | --- | --- | --- | --- | --- | --- | --- |"]
    before = d0.set_index(["variant", "theta_deg"])
    sd = s.set_index(["variant", "theta_deg"])
    for r in d[d.variant != "reference"].sort_values(["variant", "theta_deg"]).itertuples():
        key = (r.variant, r.theta_deg)
        b = fmt(before.loc[key, "d_mu"], before.loc[key, "d_mu_noise"]) if key in before.index else ""
        steady = f"{sd.loc[key, 'steady_share'] * sd.loc[key, 'replicas']:.0f} of {sd.loc[key, 'replicas']:.0f}"
        lines.append(f"| {r.variant} | {r.theta_deg:g} | {fmt(r.d_mu, r.d_mu_noise)} | {b} | "
                     f"{fmt(r.d_p_c_Pa, r.d_p_c_Pa_noise, digits=0)} | "
                     f"{sci(r.d_gamma_dot_layer_per_s, r.d_gamma_dot_layer_per_s_noise)} | "
                     f"{sci(r.d_gamma_dot_per_s, r.d_gamma_dot_per_s_noise)} | "
                     f"{fmt(r.d_phi, r.d_phi_noise, digits=4)} | {steady} |")
    lines += ["", "## Fidelity levels (floerheo/fidelity.py; `fidelity:` in a config)", "",
              "| level | stiffness number k_n/(p h) | dt / t_c | spin-up / window [s] | measured mean abs(d mu)/mu | "
              "before | at 27-30 deg | before | CPU s / run here |",
              "| --- | --- | --- | --- | --- | --- | --- | --- | --- |"]
    ref_cpu = per.loc["reference", "cpu_s"]
    measured = levels.level_summary(levels.level_errors(levels.reference_rows()))
    for level in ("quick", "standard"):
        L = fidelity.LEVELS[level]
        err = f"{pct(per, level)} % ± {pct(per, level, 'mu_rel_noise')} %"
        lines.append(level_row(level, f"{err} | {pct(per0, level)} % | {pct(per_flow, level)} % | "
                               f"{pct(per0_flow, level)} % | {per.loc[level, 'cpu_s']:.0f}"))
    lines.append(paper_row(ref_cpu * paper_scale(fidelity.LEVELS["paper"]), measured))  # measured: at the end
    paper_cpu = ref_cpu * paper_scale(fidelity.LEVELS["paper"])
    lines += ["", f"Per run here, `quick` is {paper_cpu / per.loc['quick', 'cpu_s']:.0f}x and `standard` "
              f"{paper_cpu / per.loc['standard', 'cpu_s']:.0f}x faster than `paper` (extrapolated: steps grow as "
              "sqrt(k_n), and with the simulated time), at the mu errors above against the reference.", ""]
    lines += reading(s, d, per, per0, per_flow, per0_flow, ref, ref0, sd)
    lines += ["",
              "The time-step rule is dt = dt_safety x t_c with t_c = pi sqrt(m_eff / k_n) of the two smallest floes, "
              "and the stiffness rule is a fixed stiffness number k_n/(p h): both dimensionless, so a level carries "
              "to other pressures and floe sizes.", "", "Raw data: `work/runs.csv` (not committed), `summary.csv`, "
              "`results.csv`; before: `before/`."]
    lines += statistics_driven_section()
    lines += paper_lines(measured)  # last: refresh_paper replaces it from there on
    write_markdown(HERE, lines)


def level_row(level: str, cells: str) -> str:
    """A fidelity level's row: its knobs, then ``cells`` (errors and cost)."""
    L = fidelity.LEVELS[level]
    kappa = L["numerics"]["stiffness_number"]
    kappa_txt = f"{kappa:g}" if kappa else "E/p (faithful: 8.3e5 at 6 kPa)"
    return (f"| {level} | {kappa_txt} | {L['numerics']['dt_safety']} | "
            f"{L['shear']['spinup_s']:g} / {L['shear']['window_s']:g} | {cells} |")


def paper_row(extrapolated_cpu_s: float, measured: pd.DataFrame) -> str:
    """The `paper` row: not run on this benchmark's pack (its CPU s extrapolated), measured against
    the other levels at the published size where bench/paper_scale/reference.py has run it."""
    if measured.empty:
        return level_row("paper", f"reference-like or better (faithful contact; not run here) | | | | "
                                  f"~{extrapolated_cpu_s:.0f} (extrapolated)")
    return level_row("paper", "the reference of the measurement at the published size (below; not run on this "
                              f"pack) | | | | ~{extrapolated_cpu_s:.0f} (extrapolated); at the published size "
                     + ", ".join(f"{measured.loc[lv, 'cheaper']:.0f}x {lv}'s" for lv in measured.index)
                     + " (measured)")


def refresh_paper() -> None:
    """Without this benchmark's raw runs (work/runs.csv, not committed): refresh only what comes from
    bench/paper_scale's reference in the committed README, the `paper` row and its section."""
    path = HERE / "README.md"
    text = path.read_text()
    old_row = next(ln for ln in text.splitlines() if ln.startswith("| paper |"))
    extrapolated = float(re.search(r"~(\d+) \(extrapolated\)", old_row).group(1))
    measured = levels.level_summary(levels.level_errors(levels.reference_rows()))
    text = text.replace(old_row, paper_row(extrapolated, measured))
    section = "\n".join(paper_lines(measured))
    head = "## The levels against `paper`, measured at the published size"
    text = (text[:text.index(head)] if head in text else text.rstrip("\n") + "\n\n") + section
    path.write_text(text.rstrip("\n") + "\n")


def paper_lines(measured: pd.DataFrame) -> list[str]:
    """The levels against `paper` itself (k_n = E h), measured at the published size by
    bench/paper_scale/reference.py on its smallest floe sets."""
    out = ["## The levels against `paper`, measured at the published size", ""]
    if measured.empty:
        return out + ["No `paper` run has finished yet (`bench/paper_scale/reference.py`): the `paper` row above "
                      "is extrapolated.", ""]
    out += ["`bench/paper_scale/reference.py` runs `paper` (k_n = E h) beside `quick` and `standard` on the smallest "
            "published floe sets at their own size (S_tot = 1500^2 m^2; compared so far: "
            f"{measured.floes_min.min():.0f}-{measured.floes_max.max():.0f} floes; version A, 6 kPa, theta 0-24 "
            "deg), each on the same floes; per floe set mean abs(d mu) over mean abs(mu_paper) from theta 1.5 deg "
            "(`bench/paper_scale/levels.py`; `bench/paper_scale/README.md`, "
            "`bench/paper_scale/measures/level_errors.csv`):", "",
            "| level | floe sets compared | mean abs(d mu) / mean abs(mu_paper) | spread between sets (sd) | noise | "
            "times cheaper than paper |", "| --- | --- | --- | --- | --- | --- |"]
    for level, r in measured.iterrows():
        sd = "-" if np.isnan(r.mu_rel_error_sd) else f"{100 * r.mu_rel_error_sd:.1f} %"
        out.append(f"| {level} | {r.n_sets:.0f} | {100 * r.mu_rel_error:.1f} % | {sd} | {100 * r.mu_rel_noise:.1f} % | "
                   f"{r.cheaper:.0f}x |")
    out += ["", f"A `paper` run there cost {measured.paper_cpu_s.mean():.0f} CPU s on average; the ratios measured "
            "there stand beside the extrapolated ones above (\"Per run here\").", ""]
    flows = ", ".join(f"{lv} at {r.n_flowing:.0f}" for lv, r in measured.iterrows())
    paper_flows = measured.paper_n_flowing.iloc[0]
    out += [f"**What this error is.** Of the {measured.n_compared.iloc[0]:.0f} theta steps compared per level, "
            f"`paper` flows at {paper_flows:.0f}, {flows}: on these few-floe sets ({measured.floes_across_min.min():.2f}-"
            f"{measured.floes_across_max.max():.2f} floes of d_a across the layer) the comparison is mostly one of packs at rest, where mu = tau^c / p^c differs through the lateral "
            "stress sigma_11 that each contact stiffness locks into the periodic cell (sigma_22 is imposed), not "
            "through a rheology. It does not replace the flowing-cell errors above, which are against the stiff, "
            "not the faithful, contact.", ""]
    return out


def statistics_driven_section() -> list[str]:
    """The headline of statistics_driven.md (bench/accuracy/statistics_driven.py), when it was run."""
    path = HERE / "statistics_driven.md"
    if not path.is_file():
        return []
    text = path.read_text().splitlines()
    headline = next((ln for ln in text if ln.startswith("**CPU saved")), None)
    caveat = next((ln for ln in text if ln.startswith("At 27-30 deg, where every run")), "")
    sweep = next((ln for ln in text if ln.startswith("The same floe sets and target through")), "")
    # The findings under each headline: the points' (first) and the sweep's (second) paragraph.
    findings = [ln for ln in text if ln.startswith("Simulated time per run")]
    return ["", "## Statistics-driven windows", "",
            "The `standard` level with windows that end once the block standard error of mu reaches the fixed "
            "windows' median (`stats.mu_se_target`, floerheo/windows.py), against its fixed windows on the same "
            "points and floe sets: " + (headline or "see the file") + " Per theta step, why each phase ended: "
            "`statistics_driven.md` (`bench/accuracy/statistics_driven.py`).", "", caveat, ""] + findings[:1] + [
            "", sweep, ""] + findings[1:2]


def sci(v, e):
    return f"{v:+.2e} ± {e:.1e}" + (" **" if abs(v) > 2 * e else "")


def paper_scale(level: dict) -> float:
    """CPU of a level's run over the reference's: steps scale as sqrt(k_n) / dt_safety and with the
    simulated time (reference: stiffness number 8333, dt 0.01 t_c, 700 s a theta step)."""
    return (np.sqrt(5e9 / 6000 / 8333.3) * (0.01 / level["numerics"]["dt_safety"])
            * (level["shear"]["spinup_s"] + level["shear"]["window_s"]) / 700.0)


def plot_pareto(per, per0, front, n_theta):
    fig, ax = plt.subplots(figsize=(7.0, 4.8))
    for i, r in enumerate(per.itertuples()):
        on = i in front
        ax.errorbar(r.cpu_s, 100 * r.mu_rel_error, yerr=100 * r.mu_rel_noise, fmt="o" if on else "s",
                    color="tab:red" if on else "tab:gray", ms=6, capsize=2)
        ax.annotate(r.variant, (r.cpu_s, 100 * r.mu_rel_error), fontsize=7, xytext=(4, 3), textcoords="offset points")
        if r.variant in per0.index:
            b = per0.loc[r.variant]
            ax.plot([b.cpu_s, r.cpu_s], [100 * b.mu_rel_error, 100 * r.mu_rel_error], ":", color="0.6", lw=0.7)
    ax.plot(per0.cpu_s, 100 * per0.mu_rel_error, "x", color="0.6", ms=5, label=f"before ({BEFORE_COMMIT})")
    for v in per0.index.difference(per.index):  # not rerun: named in grey
        ax.annotate(v, (per0.loc[v, "cpu_s"], 100 * per0.loc[v, "mu_rel_error"]), fontsize=6, color="0.5",
                    xytext=(3, -8), textcoords="offset points")
    fr = per.iloc[front].sort_values("cpu_s")
    ax.plot(fr.cpu_s, 100 * fr.mu_rel_error, "r-", lw=0.8, label="Pareto front")
    ax.set_xscale("log")
    # Plain-number ticks at 1-2-5 (the default labels every minor tick in scientific notation).
    ax.xaxis.set_major_locator(LogLocator(base=10.0, subs=(1.0, 2.0, 5.0)))
    ax.xaxis.set_major_formatter(FormatStrFormatter("%g"))
    ax.xaxis.set_minor_formatter(NullFormatter())
    ax.set_xlabel(f"CPU time per run ({n_theta} theta steps) [s]")
    ax.set_ylabel(r"mean $|\Delta\mu| / \mu_{ref}$ [%]  (bars: noise, 1 s.e.)")
    ax.set_title(r"accuracy against cost; $\alpha$ = 1.8, $\beta$ = 20 m, p = 6 kPa, version A")
    ax.legend(fontsize=8)
    fig.savefig(HERE / "pareto.png", dpi=120, bbox_inches="tight")
    plt.close(fig)


def reading(s, d, per, per0, per_flow, per0_flow, ref, ref0, sd) -> list[str]:
    """The report's reading, its numbers taken from the tables above."""
    left_out = ", ".join(f"`{v}`" for v in per0.index.difference(per.index))
    d_mu_ref = (ref.mu - ref0.mu).abs()
    z = d_mu_ref / np.hypot(ref.mu_err, ref0.mu_err)
    rate_ratio = ref.gamma_dot_layer_per_s / ref.gamma_dot_per_s
    noise, noise0 = (100 * (r.mu_err / r.mu).mean() for r in (ref, ref0))
    n_steady = sum(sd.loc[("reference", t), "steady_share"] * sd.loc[("reference", t), "replicas"] for t in ref.index)
    n_ref = sum(sd.loc[("reference", t), "replicas"] for t in ref.index)
    out = ["**What moved.**"]
    if left_out:
        out.append(f"- Rerun here: {', '.join(f'`{v}`' for v in per.index)}; not rerun (the shared machine's time "
                   f"ran out): {left_out}, whose *before* numbers above stand for the former engine and cell only.")
    out += [
        f"- The reference's mu moved by {d_mu_ref.min():.3f}-{d_mu_ref.max():.3f} between theta steps "
        f"(largest at {d_mu_ref.idxmax():g} deg, {z.max():.1f} times the two errors combined), its p_c by "
        f"{(ref.p_c_Pa - ref0.p_c_Pa).abs().max():.0f} Pa at most. "
        + ("Within twice the noise: the contact's arithmetic differs at round-off level between the pair "
           "styles, and the chaotic trajectories part, which accounts for it."
           if z.max() <= 2 else "Beyond twice the noise at that step."),
        f"- Noise: the reference's relative error on mu is {noise:.1f} % per point on average (before: "
        f"{noise0:.1f} %).",
        f"- Rates: the layer rate is {rate_ratio.min():.2f}-{rate_ratio.max():.2f} x the boundary rate V_top / L_x2 "
        "at the reference's theta steps, and I (layer rate) exceeds I (boundary rate) by as much.",
        f"- Steady flag: {n_steady:.0f} of {n_ref:.0f} reference points pass the steady test (no drift of V_top "
        "within its error, momentum balance): the stress-controlled cell, stepped up in theta, creeps or "
        "accelerates through most windows, and a fit of the workflow would leave those points out.",
    ]
    for v in (v for v in per.index if v not in ("reference", "quick", "standard") and v in per0.index):
        n_bias = int((np.abs(d[d.variant == v].d_mu) > 2 * d[d.variant == v].d_mu_noise).sum())
        out.append(f"- `{v}`: mean abs(d mu)/mu {100 * per.loc[v, 'mu_rel_error']:.1f} % ± "
                   f"{100 * per.loc[v, 'mu_rel_noise']:.1f} % (before {100 * per0.loc[v, 'mu_rel_error']:.1f} %), "
                   f"{n_bias} of {int((d.variant == v).sum())} theta steps beyond twice their noise; CPU "
                   f"{per.loc[v, 'cpu_s']:.0f} s a run (before {per0.loc[v, 'cpu_s']:.0f} s).")
    for level in ("quick", "standard"):
        if level in per.index and level in per0.index:
            g = d[(d.variant == level) & d.theta_deg.isin(ref.index[-2:])]
            err, nz = per.loc[level, "mu_rel_error"], per.loc[level, "mu_rel_noise"]
            out.append(
                f"- `{level}`: mean abs(d mu)/mu {100 * err:.1f} % ± {100 * nz:.1f} % (before "
                f"{100 * per0.loc[level, 'mu_rel_error']:.1f} %), at 27-30 deg {100 * per_flow.loc[level, 'mu_rel_error']:.1f} % "
                f"(before {100 * per0_flow.loc[level, 'mu_rel_error']:.1f} %), mean d mu there {g.d_mu.mean():+.3f}; "
                + ("not resolved from zero (below twice its noise)" if err <= 2 * nz else "resolved (above twice its noise)")
                + f"; {per.loc['reference', 'cpu_s'] / per.loc[level, 'cpu_s']:.1f}x cheaper than the reference "
                f"(before {per0.loc['reference', 'cpu_s'] / per0.loc[level, 'cpu_s']:.1f}x).")
    return out


if __name__ == "__main__":
    main()
