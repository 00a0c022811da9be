"""Turn work/runs.csv (run.py) into README.md, pareto.png and results.csv.

    .venv/bin/python bench/accuracy/report.py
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

from floerheo import fidelity  # noqa: E402

QUANTITIES = {"mu": "mu_se", "p_c_Pa": "p_c_se", "gamma_dot_per_s": "gamma_dot_se", "phi": "phi_se"}


def summarise(runs: pd.DataFrame) -> pd.DataFrame:
    """Mean over replicas per (variant, theta) and its standard error: the larger of the
    replica scatter and the propagated within-run (block-averaged) errors."""
    rows = []
    for (variant, theta), d in runs.groupby(["variant", "theta_deg"]):
        row = {"variant": variant, "theta_deg": theta, "replicas": len(d), "cpu_s": d.cpu_s.mean(),
               "n_floes": d.n_floes.mean(), "quasi_static_share": d.quasi_static.mean()}
        for q, se in QUANTITIES.items():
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


def main():
    runs = pd.read_csv(HERE / "work" / "runs.csv")
    s = summarise(runs)
    d = against_reference(s)
    d.to_csv(HERE / "results.csv", index=False)
    s.to_csv(HERE / "summary.csv", index=False)
    ref = s[s.variant == "reference"].set_index("theta_deg")
    # Error metric per variant: mean over the theta points of |d mu| / mu_ref, with its noise.
    per = []
    for variant, g in d.groupby("variant"):
        mu_ref = ref.loc[g.theta_deg, "mu"].to_numpy()
        per.append({"variant": variant, "cpu_s": g.cpu_s.mean(), "speedup": g.speedup.mean(),
                    "mu_rel_error": np.mean(np.abs(g.d_mu.to_numpy()) / mu_ref),
                    "mu_rel_noise": np.sqrt(np.sum((g.d_mu_noise.to_numpy() / mu_ref) ** 2)) / len(g),
                    "p_rel_error": np.mean(np.abs(g.d_p_c_Pa) / ref.loc[g.theta_deg, "p_c_Pa"].to_numpy()),
                    "phi_abs_error": np.mean(np.abs(g.d_phi))})
    per = pd.DataFrame(per).sort_values("cpu_s")
    front = pareto(per.cpu_s.to_numpy(), np.maximum(per.mu_rel_error.to_numpy(), 1e-4))

    fig, ax = plt.subplots(figsize=(7.0, 4.8))
    for i, r in enumerate(per.itertuples()):
        on = i in front
        ax.errorbar(r.cpu_s, 100 * r.mu_rel_error, yerr=100 * r.mu_rel_noise, fmt="o" if on else "s",
                    color="tab:red" if on else "tab:gray", ms=6, capsize=2)
        ax.annotate(r.variant, (r.cpu_s, 100 * r.mu_rel_error), fontsize=7, xytext=(4, 3), textcoords="offset points")
    fr = per.iloc[front].sort_values("cpu_s")
    ax.plot(fr.cpu_s, 100 * fr.mu_rel_error, "r-", lw=0.8, label="Pareto front")
    ax.set_xscale("log")
    ax.set_xlabel(f"CPU time per run ({runs.theta_deg.nunique()} theta steps) [s]")
    ax.set_ylabel(r"mean $|\Delta\mu| / \mu_{ref}$ [%]  (bars: noise, 1 s.e.)")
    ax.set_title(r"accuracy against cost; $\alpha$ = 1.8, $\beta$ = 20 m, p = 6 kPa, version A")
    ax.legend(fontsize=8)
    fig.savefig(HERE / "pareto.png", dpi=120, bbox_inches="tight")
    plt.close(fig)

    def fmt(v, e, scale=1.0, digits=3):
        return f"{v * scale:+.{digits}f} ± {e * scale:.{digits}f}" + (" **" if abs(v) > 2 * e else "")

    n_rep = int(s.replicas.max())
    lines = [
        "# Accuracy against cost of the speed knobs",
        "",
        "Made by `make bench-accuracy` (`bench/accuracy/run.py`, then `report.py`) on the project's 2-core machine.",
        "",
        "**Set-up.** The default config's largest floe set (alpha = 1.8, beta = 20 m, S_tot = 400^2 m^2, d_min = 6 m,",
        "~540 floes), p = 6 kPa, version A, five theta steps run one after the other in each run: 18 deg (creep),",
        "21 and 24 deg (intermittent, dense flow), 27 and 30 deg (flowing, I ~ 0.1-0.3). Each setting is run on "
        f"{n_rep} independent floe placements (replicas).",
        "**Reference**: the stiffest, smallest-step, longest setting that fits this machine: stiffness number",
        "k_n/(p h) = 8333 (k_n = 1e-2 E h), dt = 0.01 t_c, spin-up 100 s and window 600 s per theta step.",
        "Every other row changes one knob (or, for the fidelity levels, several) from the reference.",
        "Errors: per (setting, theta) the mean over replicas, with the larger of the replica scatter and the",
        "block-averaged within-run errors; a difference from the reference is marked ** when it exceeds twice its",
        "noise (a bias, not noise).",
        "",
        "![Pareto front](pareto.png)",
        "",
        "## Cost and mean error per setting",
        "",
        "| setting | CPU s / run | speed-up vs reference | mean abs(d mu)/mu_ref [%] | noise [%] | mean abs(d p_c)/p_c [%] | mean abs(d phi) | on the Pareto front |",
        "| --- | --- | --- | --- | --- | --- | --- | --- |",
    ]
    for i, r in enumerate(per.itertuples()):
        lines.append(f"| {r.variant} | {r.cpu_s:.0f} | {r.speedup:.1f} | {100 * r.mu_rel_error:.1f} | "
                     f"{100 * r.mu_rel_noise:.1f} | {100 * r.p_rel_error:.1f} | {r.phi_abs_error:.4f} | "
                     f"{'yes' if i in front else ''} |")
    lines += ["", "## Each knob at each point (difference from the reference ± noise)", "",
              "| setting | theta [deg] | d mu | d p_c [Pa] | d gamma_dot [1/s] | d phi | reference mu | reference gamma_dot [1/s] |",
              "| --- | --- | --- | --- | --- | --- | --- | --- |"]
    for r in d[d.variant != "reference"].sort_values(["variant", "theta_deg"]).itertuples():
        rr = ref.loc[r.theta_deg]
        lines.append(f"| {r.variant} | {r.theta_deg:g} | {fmt(r.d_mu, r.d_mu_noise)} | "
                     f"{fmt(r.d_p_c_Pa, r.d_p_c_Pa_noise, digits=0)} | "
                     f"{r.d_gamma_dot_per_s:+.2e} ± {r.d_gamma_dot_per_s_noise:.1e}"
                     f"{' **' if abs(r.d_gamma_dot_per_s) > 2 * r.d_gamma_dot_per_s_noise else ''} | "
                     f"{fmt(r.d_phi, r.d_phi_noise, digits=4)} | {rr.mu:.3f} | {rr.gamma_dot_per_s:.2e} |")
    q = per.set_index("variant")
    lines += ["", "## Fidelity levels (floerheo/fidelity.py; `fidelity:` in a config)", "",
              "| level | stiffness number k_n/(p h) | dt / t_c | spin-up / window [s] | measured mean abs(d mu)/mu | CPU s / run here |",
              "| --- | --- | --- | --- | --- | --- |"]
    ref_cpu = q.loc["reference", "cpu_s"]
    for level in ("quick", "standard", "paper"):
        L = fidelity.LEVELS[level]
        kappa = L["numerics"]["stiffness_number"]
        kappa_txt = f"{kappa:g}" if kappa else "E/p (faithful: 8.3e5 at 6 kPa)"
        if level in q.index:
            err = f"{100 * q.loc[level, 'mu_rel_error']:.1f} % ± {100 * q.loc[level, 'mu_rel_noise']:.1f} %"
            cost = f"{q.loc[level, 'cpu_s']:.0f}"
        else:
            # Not runnable here: steps scale as sqrt(k_n) / dt_safety and with the simulated time.
            scale = np.sqrt(5e9 / 6000 / 8333.3) * (0.01 / L["numerics"]["dt_safety"]) * \
                (L["shear"]["spinup_s"] + L["shear"]["window_s"]) / 700.0
            err = "reference-like or better (faithful contact; not run here)"
            cost = f"~{ref_cpu * scale:.0f} (extrapolated)"
        lines.append(f"| {level} | {kappa_txt} | {L['numerics']['dt_safety']} | "
                     f"{L['shear']['spinup_s']:g} / {L['shear']['window_s']:g} | {err} | {cost} |")
    paper_cpu = ref_cpu * np.sqrt(5e9 / 6000 / 8333.3) * (0.01 / 0.02) * 1500.0 / 700.0
    lines += ["", f"Per run here, `quick` is {paper_cpu / q.loc['quick', 'cpu_s']:.0f}x and `standard` "
              f"{paper_cpu / q.loc['standard', 'cpu_s']:.0f}x faster than `paper` (extrapolated: steps grow as "
              "sqrt(k_n), and with the simulated time), at the mu errors above against the reference.",
              "",
              "**Reading.** Noise on mu is ~2-3 % per point (two replicas, 300-600 s windows). In creep and "
              "dense flow (18-24 deg) no knob at the values tried moves mu beyond its noise. Where the cell flows "
              "(27-30 deg, I ~ 0.1-0.3) the knobs show: a softer contact (stiffness number 833 and 250) makes the "
              "pack flow faster (gamma_dot up to +50 %) and looser (phi down by 0.015-0.03) at the same stress; "
              "a shorter window gives a lower gamma_dot and a higher phi, because the stress-controlled cell is "
              "still accelerating at these angles, so the window length is part of the measurement there; the "
              "size cut-off (d_min = 10 m) slows the flow at every angle; the smaller system (S_tot = 250^2 m^2, "
              "~200 floes) shifts everything at 30 deg. Together (`quick`) they lower mu by ~12 % at 27-30 deg: "
              "quick is for the shape of the results, `standard` (within 2 % on mu, 35x cheaper than paper) for "
              "numbers. dt up to 0.1 t_c costs little (one point of five beyond noise).",
              "",
              "The time-step rule is dt = dt_safety x t_c with t_c = pi sqrt(m_eff / k_n) of the two smallest floes, "
              "and the stiffness rule is a fixed stiffness number k_n/(p h): both dimensionless, so a level carries "
              "to other pressures and floe sizes.", "", "Raw data: `work/runs.csv` (not committed), `summary.csv`, "
              "`results.csv`."]
    write_markdown(HERE, lines)


if __name__ == "__main__":
    main()
