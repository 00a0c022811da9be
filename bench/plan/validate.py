"""Does `floerheo plan` predict what shear runs cost? Its time steps and core-hours per run group
against the LAMMPS loops of runs that were made: a finished demo results folder (both shear
modes, config/config.yaml) and the finished groups of bench/paper_scale (the published size).
No new runs: every number comes from the runs' own log.lammps.

    .venv/bin/python bench/plan/validate.py [--demo results/default --demo-label TEXT]   (make bench-plan)
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

import numpy as np
import pandas as pd

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent))

from common import REPO, loop_cpu_seconds, write_markdown  # noqa: E402

from floerheo import config, plan  # noqa: E402

PAPER_SCALE = REPO / "bench" / "paper_scale"
# A planned core-hour figure counts as validated within this fraction of the measured one.
TOLERANCE = 0.25


def measured(log_path: Path) -> tuple[float, int]:
    """CPU seconds and time steps of every loop of a LAMMPS log."""
    loops = loop_cpu_seconds(log_path.read_text())
    return sum(t for t, _ in loops), sum(n for _, n in loops)


def demo_rows(cfg_path: Path, results: Path) -> list[dict]:
    cfg = config.load(cfg_path)
    rows = []
    for g in plan.plan(cfg, profile=None):
        group = f"alpha~{g.alpha:g}/beta~{g.beta_m:g}/p~{g.pressure_Pa:g}/version~{g.version}"
        log = results / "shear" / f"mode~{g.mode}" / group / "log.lammps"
        if log.exists():
            cpu, steps = measured(log)
            rows.append(_row("demo (config/config.yaml)", g, cpu, steps))
    return rows


def paper_scale_rows() -> list[dict]:
    cfg = config.load(PAPER_SCALE / "config.yaml")
    plans = {(g.mode, g.alpha, g.beta_m, g.pressure_Pa, g.version): g for g in plan.plan(cfg, profile=None)}
    rows = []
    for path in sorted((PAPER_SCALE / "results").glob("**/run.json")):
        r = json.loads(path.read_text())
        g = plans[(r["mode"], r["alpha"], r["beta_m"], r["pressure_Pa"], r["version"])]
        rows.append(_row("published size (bench/paper_scale)", g, r["shear_cpu_s"], r["shear_steps"]))
    return rows


def _row(source: str, g: plan.GroupPlan, cpu_s: float, steps: int) -> dict:
    return {"source": source, "mode": g.mode, "alpha": g.alpha, "beta_m": g.beta_m, "pressure_Pa": g.pressure_Pa,
            "version": g.version, "n_floes": g.n_floes, "steps_planned": g.shear_steps, "steps_measured": steps,
            "core_h_planned": g.core_hours, "core_h_measured": cpu_s / 3600.0,
            "measured_over_planned": cpu_s / 3600.0 / g.core_hours,
            "ns_per_floe_step_measured": cpu_s * 1e9 / (steps * g.n_floes)}


def report(df: pd.DataFrame, demo_label: str) -> list[str]:
    within = (df.measured_over_planned - 1).abs() <= TOLERANCE
    lines = ["# `floerheo plan` against measured runs", "",
             "Made by `make bench-plan` (`.venv/bin/python bench/plan/validate.py --demo DIR`, DIR " + demo_label
             + ") from "
             "the runs' own `log.lammps` (CPU s = each loop's time times the CPU use LAMMPS printed): the demo's "
             "shear runs (a `make demo` results folder, both shear modes) and the finished run groups of "
             "`bench/paper_scale` (the published size, `standard` level). No new runs. A group is within when "
             f"its planned core-hours are within {TOLERANCE:.0%} of the measured. The wall cell's cost comes from "
             "`bench/throughput` (other packs, other runs): its rows test a prediction. The Lees-Edwards cell's "
             "factor (`plan.LEES_EDWARDS_COST_FACTOR`) was read off the demo's Lees-Edwards rows below, so those "
             "rows show the factor's spread, not an independent test.", "",
             f"**{int(within.sum())} of {len(df)} run groups within {TOLERANCE:.0%}**; measured / planned per "
             "source and shear mode:", "",
             "| source | shear mode | groups | floes | measured / planned: min | median | max | within |",
             "| --- | --- | --- | --- | --- | --- | --- | --- |"]
    for (src, mode), d in df.groupby(["source", "mode"], sort=False):
        r = d.measured_over_planned
        lines.append(f"| {src} | {mode} | {len(d)} | {d.n_floes.min()}-{d.n_floes.max()} | {r.min():.2f} | "
                     f"{r.median():.2f} | {r.max():.2f} | {int(((r - 1).abs() <= TOLERANCE).sum())} of {len(d)} |")
    steps = df.steps_measured / df.steps_planned
    lines += ["", f"Time steps, measured / planned: {steps.min():.4f}-{steps.max():.4f} (the plan takes them from "
              "the pre-flight's draw of each floe set and its dt): the cost per floe-step is what the plan can miss.",
              "",
              "| source | mode | alpha | beta [m] | p [Pa] | version | floes | steps planned | steps measured | "
              "core-h planned | core-h measured | measured / planned | ns / floe-step measured |",
              "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |"]
    for _, r in df.iterrows():
        lines.append(f"| {r.source} | {r['mode']} | {r.alpha:g} | {r.beta_m:g} | {r.pressure_Pa:g} | {r.version} | "
                     f"{r.n_floes} | {r.steps_planned:.3g} | {r.steps_measured:.3g} | {r.core_h_planned:.4f} | "
                     f"{r.core_h_measured:.4f} | {r.measured_over_planned:.2f} | {r.ns_per_floe_step_measured:.1f} |")
    return lines


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--demo", type=Path, default=REPO / "results" / "default",
                    help="a finished `make demo` results folder (default: results/default)")
    ap.add_argument("--demo-label", default="= results/default",
                    help="how the README names that folder (e.g. which commit's fresh clone made it)")
    args = ap.parse_args()
    df = pd.DataFrame(demo_rows(REPO / "config" / "config.yaml", args.demo) + paper_scale_rows())
    if df.empty:
        raise SystemExit(f"no finished runs found in {args.demo} nor in {PAPER_SCALE / 'results'}")
    df.to_csv(HERE / "validation.csv", index=False, float_format="%.6g")
    write_markdown(HERE, report(df, args.demo_label))
    print(f"median measured / planned {np.median(df.measured_over_planned):.2f}")


if __name__ == "__main__":
    main()
