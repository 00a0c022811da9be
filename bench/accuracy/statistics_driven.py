"""CPU saved by statistics-driven windows (config ``stats``, floerheo/windows.py) against fixed
windows, at equal error, on the accuracy benchmark's points: the `standard` level (spin-up
100 s, window 600 s per theta step) with fixed windows, and the same level with windows that
end once the block standard error of mu reaches the fixed windows' median (the same error),
with shear.spinup_s / window_s as the longest phases; both against the benchmark's reference
(run.py's `reference`), on the same replicas (floe sets), theta 18-30 deg.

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


def stats_cfg(replica: int, target: float) -> dict:
    cfg = run.variant_cfg("standard", replica)
    raw = {k: v for k, v in cfg.items()}
    raw["run"] = {**cfg["run"], "driver": "mpi4py"}
    raw["stats"] = {**cfg["stats"], "mu_se_target": target}
    return config.validate(raw)


def run_stats(replica: int, target: float) -> list[dict]:
    cfg = stats_cfg(replica, target)
    pack = run.pack_for(cfg)
    out = run.WORK / "runs" / run.slug(STATS) / f"replica{replica}"
    group = config.RunGroup(run.ALPHA, run.BETA, run.PRESSURE, "A")
    result = timed_shear(cfg, pack, out, group)
    steps, _ = reduce.reduce_run(out, json.loads((pack / "fsd.json").read_text()), cfg)
    rows = [{"variant": STATS, "replica": replica, "theta_deg": r.theta_deg, "cpu_s": cpu_seconds(result["log"]),
             "loop_s": sum(t for t, _, _ in loop_times(result["log"])), "mu_se_target": target,
             **{k: r[k] for k in run.COLUMNS + EXTRA},
             "window_strain": r.gamma_dot_per_s * r.window_s} for _, r in steps.iterrows()]  # boundary strain
    pd.DataFrame(rows).to_csv(run.rows_file(STATS, replica), index=False)
    return rows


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
             "window (100 s, 600 s) are the longest phases.", ""]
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
    todo = [r for r in range(args.replicas) if not run.rows_file(STATS, r).exists()]
    with ProcessPoolExecutor(args.jobs) as pool:
        for rep, _ in zip(todo, pool.map(run_stats, todo, [target] * len(todo))):
            print(f"done: {STATS}, replica {rep}", flush=True)
    df = pd.concat([pd.read_csv(run.rows_file(n, r)) for n in ("reference", "standard", STATS)
                    for r in range(args.replicas)], ignore_index=True)
    df.to_csv(HERE / "statistics_driven.csv", index=False)
    (HERE / "statistics_driven.md").write_text("\n".join(report(df, target)) + "\n")
    print("\n".join(report(df, target)))


if __name__ == "__main__":
    main()
