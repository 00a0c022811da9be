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


def sweep_report(df: pd.DataFrame) -> list[str]:
    fixed = df[df.variant == SWEEP_FIXED].set_index(["theta_deg", "replica"])
    driven = df[df.variant == SWEEP_STATS]
    if fixed.empty or driven.empty:
        return []
    cpu_f, cpu_s = (df[df.variant == v].groupby("replica").cpu_s.first().mean() for v in (SWEEP_FIXED, SWEEP_STATS))
    lines = ["", "## A whole theta sweep, 0-30 deg by 3 deg", "",
             f"The same floe sets and target through theta 0-30 deg (11 steps), where most steps do not flow, as in "
             f"the published 0-24 deg: **CPU saved: {100 * (1 - cpu_s / cpu_f):.0f} %** ({cpu_f:.0f} -> {cpu_s:.0f} "
             f"CPU s per run, {cpu_f / cpu_s:.2f}x). No reference here: mu against the fixed windows' on the same "
             "floe set (z: the difference over the combined se).", "",
             "| theta [deg] | replica | spin-up end | spin-up [s] | window end | window [s] | mu (statistics) "
             "| mu (fixed) | z | no flow (fixed) | quasi-static (fixed) |", "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |"]
    z = []
    for _, r in driven.sort_values(["theta_deg", "replica"]).iterrows():
        f = fixed.loc[(r.theta_deg, r.replica)]
        z.append((r.mu - f.mu) / np.hypot(r.mu_se, f.mu_se))
        lines.append(f"| {r.theta_deg:g} | {r.replica} | {r.spinup_end_reason} | {r.spinup_s:.0f} | {r.window_end_reason} "
                     f"| {r.window_s:.0f} | {r.mu:.3f} ± {r.mu_se:.3f} | {f.mu:.3f} ± {f.mu_se:.3f} | {z[-1]:+.2f} "
                     f"| {f.no_flow} | {f.quasi_static} |")
    z = np.abs(z)
    cut = (driven.sort_values(["theta_deg", "replica"]).window_end_reason == "no_flow").to_numpy()
    worst = driven.sort_values(["theta_deg", "replica"]).iloc[int(np.argmax(np.where(cut, z, -1)))]
    lines += ["", f"On the {int((~cut).sum())} steps that flow, |z| at most {z[~cut].max():.2f} (median "
              f"{np.median(z[~cut]):.2f}). The {int(cut.sum())} steps without flow end after {worst.spinup_s:.0f} s of "
              f"spin-up and a window of `stats.min_frames` frames; their rows are flagged not steady (a window cut to its "
              "least length is no steady-state value) and stay out of the fits, and their mu, set by theta in a pack "
              f"that still creeps, differs from the fixed window's later one by up to {z[cut].max():.1f} se (theta "
              f"{worst.theta_deg:g} deg, replica {worst.replica}: {worst.mu:.3f} ± {worst.mu_se:.3f} against "
              f"{fixed.loc[(worst.theta_deg, worst.replica)].mu:.3f}); the rows' median se(mu) "
              f"{driven.mu_se.median():.4f} (statistics-driven) against {fixed.mu_se.median():.4f} (fixed)."]
    return lines


def report(df: pd.DataFrame, target: float) -> list[str]:
    ref = df[df.variant == "reference"].groupby("theta_deg")
    mu_ref = ref.mu.mean()
    lines = ["# Statistics-driven windows against fixed windows", "",
             "Made by `.venv/bin/python bench/accuracy/statistics_driven.py --replicas 2 --jobs 2` (module docstring: "
             "what it runs). The accuracy benchmark's set-up (README.md): alpha 1.8, beta 20 m, 613-628 floes, p = 6 kPa, "
             "version A, theta 18-30 deg by 3 deg, two replicas (floe sets); CPU s as there (LAMMPS loop time x CPU use, "
             "the decisions' Python time inside the loop included). The statistics-driven runs are the `standard` level "
             f"with `stats.mu_se_target = {target:.4g}`: the median block standard error of mu of the fixed `standard` "
             "windows on the same points, so both aim at the same error; `stats.spinup_strain` 0.5, "
             "`window_strain_min` 1, `window_strain_max` 10, `min_frames` 10 (the defaults); the fixed spin-up and "
             "window (100 s, 600 s) are the longest phases. The fixed and statistics-driven runs ran in one "
             "invocation, one after the other (CPU times on this shared machine vary by ~15 % between invocations: "
             "compare the ratios of one).", ""]
    per = []
    for name in ("standard", STATS):
        d = df[df.variant == name]
        cpu = d.groupby("replica").cpu_s.first()
        g = d.groupby("theta_deg")
        err = (g.mu.mean() - mu_ref).abs() / mu_ref
        per.append({"setting": name, "cpu": cpu.mean(), "err": 100 * err.mean(), "err_flow": 100 * err.loc[[27.0, 30.0]].mean(),
                    "se": d.mu_se.median(), "se_max": d.mu_se.max()})
    saved = 1 - per[1]["cpu"] / per[0]["cpu"]
    lines += [f"**CPU saved: {100 * saved:.0f} %** ({per[0]['cpu']:.0f} -> {per[1]['cpu']:.0f} CPU s per run, "
              f"{per[0]['cpu'] / per[1]['cpu']:.2f}x), at a mean error of mu against the reference of "
              f"{per[0]['err']:.1f} % (fixed) and {per[1]['err']:.1f} % (statistics-driven).", "",
              "| setting | CPU s / run | mean abs(d mu)/mu_ref [%] | at 27-30 deg [%] | median se(mu) | largest se(mu) |",
              "| --- | --- | --- | --- | --- | --- |"]
    lines += [f"| {r['setting']} | {r['cpu']:.0f} | {r['err']:.1f} | {r['err_flow']:.1f} | {r['se']:.4f} | {r['se_max']:.4f} |"
              for r in per]
    lines += ["", f"Where the cell flows (27-30 deg) the statistics-driven mu is {per[1]['err_flow']:.1f} % from the "
              f"reference against {per[0]['err_flow']:.1f} % with fixed windows; the rows' own se(mu) (the reduction's, "
              f"from the in-situ frames) has median {per[1]['se']:.4f} against {per[0]['se']:.4f} and largest "
              f"{per[1]['se_max']:.4f} against {per[0]['se_max']:.4f}. The rule takes the se of mu on the time series "
              "thinned to one row per frame, the sampling of the row's own se: the first rule (commit 7eb5aac) blocked "
              "the dense series (ten rows per frame), whose se came out 2-4 times below the frames' on the same "
              "flowing windows, and stopped them early: 48 % CPU saved, but 8.2 % against 2.8 % at 27-30 deg and a "
              "median row se of 0.037.", ""]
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
    z = []
    for _, r in df[df.variant == STATS].iterrows():
        f = fixed.loc[(r.theta_deg, r.replica)]
        z.append((r.mu - f.mu) / np.hypot(r.mu_se, f.mu_se))
    lines += ["", f"Statistics-driven against fixed on the same floe set: |z| of mu at most {np.max(np.abs(z)):.2f} "
              f"(median {np.median(np.abs(z)):.2f}) over {len(z)} points."]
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
    lines = report(df[~df.variant.isin([SWEEP_FIXED, SWEEP_STATS])], target) + sweep_report(df)
    (HERE / "statistics_driven.md").write_text("\n".join(lines) + "\n")
    print("\n".join(lines))


if __name__ == "__main__":
    main()
