"""CPU saved by statistics-driven windows (config ``stats``, floerheo/windows.py) against fixed
windows, at equal error, on the accuracy benchmark's points: the `standard` level (spin-up
100 s, window 600 s per theta step) with fixed windows, and the same level with windows that
end once the block standard error of mu reaches the fixed windows' median (the same error),
with shear.spinup_s / window_s as the longest phases; both against the benchmark's reference
(run.py's `reference`), on the same replicas (floe sets), theta 18-30 deg. Then the same fixed
and statistics-driven settings through a whole sweep, theta 0-30 deg by 3 deg, where most steps
do not flow (as in the published 0-24 deg).

    .venv/bin/python bench/accuracy/statistics_driven.py [--replicas 2] [--jobs 2]

Resumable as run.py (work/rows/); writes statistics_driven.csv and statistics_driven.md.
"""

from __future__ import annotations

import argparse
import json
import sys
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

import numpy as np
import pandas as pd

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent))
sys.path.insert(0, str(HERE))

import run  # noqa: E402
from common import cpu_seconds, loop_times, timed_shear  # noqa: E402

from floerheo import config, reduce  # noqa: E402

STATS = "standard, statistics-driven"
EXTRA = ("spinup_end_reason", "window_end_reason", "spinup_s", "window_s", "spinup_strain", "no_flow")


# The second comparison: a whole theta sweep from 0 deg, where most steps do not flow (as in the
# published 0-24 deg), on the same floe sets.
SWEEP_THETA = {"theta_start_deg": 0.0, "theta_stop_deg": 30.0, "theta_step_deg": 3.0}
SWEEP_FIXED, SWEEP_STATS = "standard, theta 0-30 deg", "standard, theta 0-30 deg, statistics-driven"
SETTINGS = {STATS: (None, True), SWEEP_FIXED: (SWEEP_THETA, False), SWEEP_STATS: (SWEEP_THETA, True)}


def setting_cfg(name: str, replica: int, target: float) -> dict:
    """run.py's `standard` with this setting's theta steps and, statistics-driven, the target."""
    theta, driven = SETTINGS[name]
    cfg = run.variant_cfg("standard", replica)
    raw = dict(cfg)
    if theta:
        raw["shear"] = {**cfg["shear"], **theta}
    if driven:
        raw["run"] = {**cfg["run"], "driver": "mpi4py"}
        raw["stats"] = {**cfg["stats"], "mu_se_target": target}
    return config.validate(raw)


def run_setting(name: str, replica: int, target: float) -> list[dict]:
    cfg = setting_cfg(name, replica, target)
    pack = run.pack_for(cfg)
    out = run.WORK / "runs" / run.slug(name) / f"replica{replica}"
    group = config.RunGroup(run.ALPHA, run.BETA, run.PRESSURE, "A")
    result = timed_shear(cfg, pack, out, group)
    steps, _ = reduce.reduce_run(out, json.loads((pack / "fsd.json").read_text()), cfg)
    rows = [{"variant": name, "replica": replica, "theta_deg": r.theta_deg, "cpu_s": cpu_seconds(result["log"]),
             "loop_s": sum(t for t, _, _ in loop_times(result["log"])), "mu_se_target": target,
             **{k: r[k] for k in run.COLUMNS + EXTRA if k != "spinup_s"},
             # Fixed windows: the configured spin-up (the workflow's steps table adds it the same way).
             "spinup_s": r.get("spinup_s", cfg["shear"]["spinup_s"]),
             "window_strain": r.gamma_dot_per_s * r.window_s} for _, r in steps.iterrows()]  # boundary strain
    pd.DataFrame(rows).to_csv(run.rows_file(name, replica), index=False)
    return rows


def _with_protocol(rows: pd.DataFrame) -> pd.DataFrame:
    """Fixed rows as run.py writes them lack their phases' lengths: the `standard` level's."""
    level = run.variant_cfg("standard", 0)["shear"]
    out = rows.copy()
    for col, default in (("spinup_s", level["spinup_s"]), ("window_s", level["window_s"])):
        out[col] = out[col].fillna(default) if col in out else default
    return out


def compare(fixed: pd.DataFrame, driven: pd.DataFrame, spinup_strain: float) -> dict:
    """CPU and simulated time per run, where the time was saved, and mu against the fixed windows
    on the same floe set: |z| on the steps that ran alike (both phases to their longest: the same
    run), on those cut as without flow, and on the rest."""
    f = _with_protocol(fixed).set_index(["theta_deg", "replica"]).sort_index()
    d = _with_protocol(driven).set_index(["theta_deg", "replica"]).loc[f.index]
    sim_f, sim_d = f.spinup_s + f.window_s, d.spinup_s + d.window_s
    cut = (d.window_end_reason == "no_flow").to_numpy()
    identical = ((d.spinup_end_reason == "time_max") & (d.window_end_reason == "time_max")).to_numpy()
    z = ((d.mu - f.mu) / np.hypot(d.mu_se, f.mu_se)).to_numpy()
    fixed_strain = (f.gamma_dot_per_s * f.window_s).to_numpy()
    saved = (sim_f - sim_d).to_numpy()
    return {
        "cpu": (fixed.groupby("replica").cpu_s.first().mean(), driven.groupby("replica").cpu_s.first().mean()),
        "sim": (sim_f.groupby(level="replica").sum().mean(), sim_d.groupby(level="replica").sum().mean()),
        "saved_by_cut": saved[cut].sum() / saved.sum() if saved.sum() > 0 else np.nan,
        "saved_not_cut": 1 - sim_d.to_numpy()[~cut].sum() / sim_f.to_numpy()[~cut].sum() if (~cut).any() else np.nan,
        "n": len(z), "cut": cut, "identical": identical, "z": z,
        "misjudged": [(t, r, s) for (t, r), s, c in zip(f.index, fixed_strain, cut) if c and s >= spinup_strain],
        "se_cut": (d.mu_se.to_numpy()[cut], f.mu_se.to_numpy()[cut]),
        "cut_steady_qs_fixed": int((f.steady & f.quasi_static).to_numpy()[cut].sum()),
        "cut_all_not_steady": bool((~d.steady.to_numpy()[cut]).all()),
        "rest_steady": (int(d.steady.to_numpy()[~cut].sum()), int(f.steady.to_numpy()[~cut].sum()), int((~cut).sum())),
        "unusable": (int((~f.usable).sum()), int((~d.usable).sum())),
        "fixed": f, "driven": d,
    }


def comparison_lines(c: dict, spinup_strain: float) -> list[str]:
    """What compare() found, in words."""
    (cpu_f, cpu_d), (sim_f, sim_d) = c["cpu"], c["sim"]
    cut, identical, z = c["cut"], c["identical"], np.abs(c["z"])
    rest = ~cut & ~identical
    text = (f"Simulated time per run {sim_f:.0f} -> {sim_d:.0f} s ({100 * (1 - sim_d / sim_f):.0f} % saved, independent "
            f"of the machine's load; CPU {100 * (1 - cpu_d / cpu_f):.0f} %). {100 * c['saved_by_cut']:.0f} % of the time "
            f"saved comes from the {int(cut.sum())} of {c['n']} steps cut as without flow (windows.no_flow at the "
            "first frame past a quarter of shear.spinup_s, and again on the window at stats.min_frames frames); the "
            "steps not cut save "
            f"{100 * c['saved_not_cut']:.0f} %. Against the fixed window on the same floe set: {int(identical.sum())} "
            "steps ran both phases to their longest (the same run, z = 0)")
    if rest.any():
        text += f"; on the {int(rest.sum())} others not cut, |z| of mu at most {z[rest].max():.2f} (median {np.median(z[rest]):.2f})"
    text += ". "
    if cut.any():
        text += (f"On the {int(cut.sum())} step{'s' if cut.sum() != 1 else ''} cut, |z| at most {z[cut].max():.2f} "
                 f"(median {np.median(z[cut]):.2f}): a "
                 "window cut to its least length in a pack that still creeps, its mu set by theta, is no steady-state "
                 "value; " + ("every such row is flagged not steady and stays out of the fits"
                              if c["cut_all_not_steady"] else "NOT every such row is flagged not steady")
                 + f" (median se(mu) {np.median(c['se_cut'][0]):.4f} against {np.median(c['se_cut'][1]):.4f} with fixed "
                 f"windows, where {c['cut_steady_qs_fixed']} of them were steady quasi-static rows, usable with "
                 "fit.include_quasi_static). Cut although the fixed window sheared at least stats.spinup_strain = "
                 f"{spinup_strain:g}: " + (", ".join(f"{t:g} deg replica {r} (strain {s:.2f})" for t, r, s in c["misjudged"])
                                            or "none") + ". ")
    text += (f"Steady rows among the steps not cut: {c['rest_steady'][0]} of {c['rest_steady'][2]} (fixed windows: "
             f"{c['rest_steady'][1]}: at these settings the flowing rows fail the steady test on their few effective "
             f"samples of V_top or its drift); not usable: {c['unusable'][0]} fixed rows, "
             f"{c['unusable'][1]} statistics-driven.")
    return [text]


def sweep_report(df: pd.DataFrame, spinup_strain: float) -> list[str]:
    fixed, driven = df[df.variant == SWEEP_FIXED], df[df.variant == SWEEP_STATS]
    if fixed.empty or driven.empty:
        return []
    c = compare(fixed, driven, spinup_strain)
    (cpu_f, cpu_d), f, d = c["cpu"], c["fixed"], c["driven"]
    lines = ["", "## A whole theta sweep, 0-30 deg by 3 deg", "",
             f"The same floe sets and target through theta 0-30 deg (11 steps), where most steps do not flow, as in "
             f"the published 0-24 deg: **CPU saved: {100 * (1 - cpu_d / cpu_f):.0f} %** ({cpu_f:.0f} -> {cpu_d:.0f} "
             f"CPU s per run, {cpu_f / cpu_d:.2f}x). No reference here: mu against the fixed windows' on the same "
             "floe set (z: the difference over the combined se).", ""] + comparison_lines(c, spinup_strain) + ["",
             "| theta [deg] | replica | spin-up end | spin-up [s] | window end | window [s] | mu (statistics) "
             "| mu (fixed) | z | fixed: window strain | fixed: no flow | fixed: quasi-static |",
             "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |"]
    for (t, rep), zi in zip(f.index, c["z"]):
        a, b = d.loc[(t, rep)], f.loc[(t, rep)]
        lines.append(f"| {t:g} | {rep} | {a.spinup_end_reason} | {a.spinup_s:.0f} | {a.window_end_reason} | {a.window_s:.0f} "
                     f"| {a.mu:.3f} ± {a.mu_se:.3f} | {b.mu:.3f} ± {b.mu_se:.3f} | {zi:+.2f} "
                     f"| {b.gamma_dot_per_s * b.window_s:.2f} | {b.no_flow} | {b.quasi_static} |")
    return lines


def report(df: pd.DataFrame, target: float) -> list[str]:
    ref = df[df.variant == "reference"].groupby("theta_deg")
    mu_ref = ref.mu.mean()
    spinup_strain = setting_cfg(STATS, 0, target)["stats"]["spinup_strain"]
    lines = ["# Statistics-driven windows against fixed windows", "",
             "Made by `.venv/bin/python bench/accuracy/statistics_driven.py --replicas 2 --jobs 2` (module docstring: "
             "what it runs). The accuracy benchmark's set-up (README.md): alpha 1.8, beta 20 m, 613-628 floes, p = 6 kPa, "
             "version A, theta 18-30 deg by 3 deg, two replicas (floe sets); CPU s as there (LAMMPS loop time x CPU use, "
             "the decisions' Python time inside the loop included). The statistics-driven runs are the `standard` level "
             f"with `stats.mu_se_target = {target:.4g}`: the median block standard error of mu of the fixed `standard` "
             "windows on the same points, so both aim at the same error; `stats.spinup_strain` 0.5, "
             "`window_strain_min` 1, `window_strain_max` 10, `min_frames` 10 (the defaults); the fixed spin-up and "
             "window (100 s, 600 s) are the longest phases. The fixed and statistics-driven runs ran in one "
             "invocation, two at a time (CPU times on this shared machine vary by ~15 % between invocations: compare "
             "the ratios of one, or the simulated time, which does not depend on the load).", ""]
    per = []
    for name in ("standard", STATS):
        d = df[df.variant == name]
        g = d.groupby("theta_deg")
        err = (g.mu.mean() - mu_ref).abs() / mu_ref
        per.append({"setting": name, "cpu": d.groupby("replica").cpu_s.first().mean(), "err": 100 * err.mean(),
                    "err_flow": 100 * err.loc[[27.0, 30.0]].mean(), "se": d.mu_se.median(), "se_max": d.mu_se.max(),
                    "rel_se": (d.mu_se / d.mu.abs()).median()})
    saved = 1 - per[1]["cpu"] / per[0]["cpu"]
    lines += [f"**CPU saved: {100 * saved:.0f} %** ({per[0]['cpu']:.0f} -> {per[1]['cpu']:.0f} CPU s per run, "
              f"{per[0]['cpu'] / per[1]['cpu']:.2f}x), at a mean error of mu against the reference of "
              f"{per[0]['err']:.1f} % (fixed) and {per[1]['err']:.1f} % (statistics-driven) over the five theta steps.", "",
              "| setting | CPU s / run | mean abs(d mu)/mu_ref [%] | at 27-30 deg [%] | median se(mu) | largest se(mu) |",
              "| --- | --- | --- | --- | --- | --- |"]
    lines += [f"| {r['setting']} | {r['cpu']:.0f} | {r['err']:.1f} | {r['err_flow']:.1f} | {r['se']:.4f} | {r['se_max']:.4f} |"
              for r in per]
    lines += ["", f"At 27-30 deg, where every run and the reference flow, the statistics-driven mu is "
              f"{per[1]['err_flow']:.1f} % from the reference against {per[0]['err_flow']:.1f} % with fixed windows, a "
              f"difference below what two replicas resolve (a row's se(mu) is {100 * per[0]['rel_se']:.1f} % of mu in the "
              f"median, {100 * per[0]['rel_se'] / np.sqrt(2):.1f} % for the mean of two): the errors are "
              f"indistinguishable, not shown equal. The rows' own se(mu) (the reduction's, from the in-situ frames): "
              f"median {per[1]['se']:.4f} against {per[0]['se']:.4f}, {100 * (per[1]['se'] / target - 1):+.0f} % from the "
              f"target the windows stopped on; largest {per[1]['se_max']:.4f} against {per[0]['se_max']:.4f}. The rule "
              "takes the se of mu on the time series thinned to one row per frame, the sampling of the row's own se: "
              "the first rule (commit 7eb5aac) blocked the dense series (ten rows per frame), whose se came out 2-4 times "
              "below the frames' on the same flowing windows, and stopped them early: 48 % CPU saved, but 8.2 % against "
              "2.8 % at 27-30 deg and a median row se of 0.037.", ""]
    c = compare(df[df.variant == "standard"], df[df.variant == STATS], spinup_strain)
    lines += comparison_lines(c, spinup_strain) + [""]
    lines += ["", "Per theta step and replica (statistics-driven): why each phase ended, its length and strain, mu "
              "against the fixed window's on the same floe set.", "",
              "| theta [deg] | replica | spin-up end | spin-up [s] | spin-up strain | window end | window [s] | window strain "
              "| mu (statistics) | mu (fixed) | mu (reference, mean) | no flow |",
              "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |"]
    fixed = df[df.variant == "standard"].set_index(["theta_deg", "replica"])
    for _, r in df[df.variant == STATS].sort_values(["theta_deg", "replica"]).iterrows():
        f = fixed.loc[(r.theta_deg, r.replica)]
        lines.append(f"| {r.theta_deg:g} | {r.replica} | {r.spinup_end_reason} | {r.spinup_s:.0f} | {r.spinup_strain:.3f} "
                     f"| {r.window_end_reason} | {r.window_s:.0f} | {r.window_strain:.3f} | {r.mu:.3f} ± {r.mu_se:.3f} "
                     f"| {f.mu:.3f} ± {f.mu_se:.3f} | {mu_ref.loc[r.theta_deg]:.3f} | {r.no_flow} |")
    return lines


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--replicas", type=int, default=2)
    ap.add_argument("--jobs", type=int, default=2)
    args = ap.parse_args()
    run.WORK.mkdir(parents=True, exist_ok=True)
    tasks = [(n, r) for n in ("standard", "reference") for r in range(args.replicas) if not run.rows_file(n, r).exists()]
    for name, rep in tasks:
        run.pack_for(run.variant_cfg(name, rep))
    with ProcessPoolExecutor(args.jobs) as pool:
        for (name, rep), _ in zip(tasks, pool.map(run.run_one, *zip(*tasks)) if tasks else []):
            print(f"done: {name}, replica {rep}", flush=True)
    fixed = pd.concat([pd.read_csv(run.rows_file("standard", r)) for r in range(args.replicas)])
    target = float(fixed.mu_se.median())
    todo = [(n, r) for n in SETTINGS for r in range(args.replicas) if not run.rows_file(n, r).exists()]
    with ProcessPoolExecutor(args.jobs) as pool:
        for (name, rep), _ in zip(todo, pool.map(run_setting, *zip(*todo), [target] * len(todo)) if todo else []):
            print(f"done: {name}, replica {rep}", flush=True)
    df = pd.concat([pd.read_csv(run.rows_file(n, r)) for n in ("reference", "standard", *SETTINGS)
                    for r in range(args.replicas) if run.rows_file(n, r).exists()], ignore_index=True)
    df.to_csv(HERE / "statistics_driven.csv", index=False)
    lines = report(df[~df.variant.isin([SWEEP_FIXED, SWEEP_STATS])], target) + sweep_report(
        df, setting_cfg(SWEEP_STATS, 0, target)["stats"]["spinup_strain"])
    (HERE / "statistics_driven.md").write_text("\n".join(lines) + "\n")
    print("\n".join(lines))


if __name__ == "__main__":
    main()
