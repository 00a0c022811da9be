"""The published experiment at its own size: the wall cell of spec sections 2-5 unchanged
(bench/paper_scale/config.yaml: config/herman2022.yaml at the `standard` level) on the floe sets
and pressures of GROUPS, one run group at a time, cheapest first (floerheo plan's prediction).

Each group runs through the workflow itself (Snakemake, profiles/local, the group's reduced
tables as targets), in work/ (not committed); its reduced rows and profiles, its LAMMPS cost and
the plan's prediction are then copied to results/ (committed), and report.py makes README.md,
the fits and the figures from what is there.

    .venv/bin/python bench/paper_scale/run.py                  (make bench-paper-scale)
    .venv/bin/python bench/paper_scale/run.py --max-core-hours 0.3 --groups 2
    .venv/bin/python bench/paper_scale/run.py --set 1.4 20 600 --version B --work bench/paper_scale/work/beside
        (one floe set, pressure and version, in a second working directory beside a running sitting)
    .venv/bin/python bench/paper_scale/report.py

Resumable: a group whose results/ folder is complete is skipped; a group cut off mid-run
resumes from the workflow's own outputs and checkpoints in work/.
"""

from __future__ import annotations

import argparse
import json
import os
import shutil
import subprocess
import sys
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent))

from common import REPO, host, loop_cpu_seconds, neighbours_per_floe  # noqa: E402

from floerheo import config, plan  # noqa: E402

CONFIG = HERE / "config.yaml"
WORK = HERE / "work"
RESULTS = HERE / "results"
MODE = "wall"
# (alpha, beta [m], p [Pa]) of the wall-cell runs, versions A and B each: every set at
# 6 kPa, and alpha 1.4 also at 0.6 and 60 kPa; and the next set the plan shows fits, alpha 1.4 /
# beta 20 m (9 049 floes), at its cheapest pressure.
GROUPS = ([(a, b, 6000.0) for a in (1.0, 1.4) for b in (50.0, 100.0, 200.0)]
          + [(1.4, b, p) for b in (50.0, 100.0, 200.0) for p in (600.0, 60000.0)]
          + [(1.4, 20.0, 600.0)])
RECORD = "run.json"


def group_path(alpha: float, beta: float, p: float, version: str) -> str:
    return f"alpha~{alpha:g}/beta~{beta:g}/p~{p:g}/version~{version}"


def planned(cfg: dict) -> list[plan.GroupPlan]:
    """The plan of GROUPS' run groups, cheapest first."""
    wanted = {(float(a), float(b), float(p)) for a, b, p in GROUPS}
    rows = [g for g in plan.plan(cfg, profile=None)
            if g.mode == MODE and (g.alpha, g.beta_m, g.pressure_Pa) in wanted]
    return sorted(rows, key=lambda g: (g.core_hours, g.alpha, g.beta_m, g.pressure_Pa, g.version))


def done(g: plan.GroupPlan) -> bool:
    return (RESULTS / group_path(g.alpha, g.beta_m, g.pressure_Pa, g.version) / RECORD).exists()


def workflow(config_path: Path, cfg: dict, path: str, cores: int, work: Path = WORK) -> float:
    """Run the workflow (Snakemake, profiles/local, in ``work``) up to run group ``path``'s reduced
    tables; return its wall time [s]."""
    results = work / "results" / cfg["name"]
    # Targets relative to the workflow's working directory (--directory work).
    targets = [str((results / "reduced" / f"mode~{MODE}" / path / name).relative_to(work))
               for name in ("steps.csv", "profiles.csv")]
    # The targets first: --resources takes every word after it.
    cmd = [str(Path(sys.executable).with_name("snakemake")), *targets, "-s", str(REPO / "Snakefile"),
           "--directory", str(work), "--profile", str(REPO / "profiles" / "local"), "--configfile",
           str(config_path), "--cores", str(cores), "--resources", f"tasks={cores}"]
    env = dict(os.environ, PATH=f"{Path(sys.executable).parent}:{os.environ['PATH']}")
    t0 = time.perf_counter()
    proc = subprocess.run(cmd, cwd=REPO, env=env, capture_output=True, text=True)
    if proc.returncode != 0:
        raise SystemExit(f"{cfg['name']} {path}: the workflow failed (exit {proc.returncode}):\n{proc.stderr[-4000:]}")
    return time.perf_counter() - t0


def code_version() -> str:
    """The commit the group ran with, "+edited" where the engine's inputs (decks, plugins, package)
    differed from it: what a finished group's numbers were computed by."""
    repo = HERE.parents[1]
    commit = subprocess.run(["git", "-C", str(repo), "rev-parse", "--short", "HEAD"], capture_output=True,
                            text=True).stdout.strip() or "unknown"
    edited = subprocess.run(["git", "-C", str(repo), "status", "--porcelain", "inputs", "lmp_plugins", "floerheo"],
                            capture_output=True, text=True).stdout.strip()
    return commit + ("+edited" if edited else "")


def run_group(cfg: dict, g: plan.GroupPlan, cores: int, config_path: Path = CONFIG, dest_root: Path = RESULTS,
              work: Path = WORK) -> dict:
    """Run one group through the workflow in ``work`` and copy its tables and cost to ``dest_root``."""
    path = group_path(g.alpha, g.beta_m, g.pressure_Pa, g.version)
    results = work / "results" / cfg["name"]
    wall_s = workflow(config_path, cfg, path, cores, work)
    floe_set = f"alpha~{g.alpha:g}/beta~{g.beta_m:g}"
    shear_log = (results / "shear" / f"mode~{MODE}" / path / "log.lammps").read_text()
    prepare_log = (results / "prepared" / floe_set / "log.lammps").read_text()
    shear_cpu = sum(t for t, _ in loop_cpu_seconds(shear_log))
    steps = sum(n for _, n in loop_cpu_seconds(shear_log))
    dest = dest_root / path
    dest.mkdir(parents=True, exist_ok=True)
    for name in ("steps.csv", "profiles.csv"):
        shutil.copyfile(results / "reduced" / f"mode~{MODE}" / path / name, dest / name)
    shutil.copyfile(results / "shear" / f"mode~{MODE}" / path / "cell.json", dest / "cell.json")
    record = {"config": cfg["name"], "fidelity": cfg["fidelity"], "fsd_seed": cfg["fsd"]["seed"],
              "mode": MODE, "alpha": g.alpha, "beta_m": g.beta_m, "pressure_Pa": g.pressure_Pa, "version": g.version,
              "n_floes": g.n_floes, "shear_steps": steps, "shear_steps_planned": g.shear_steps,
              "shear_cpu_s": shear_cpu, "prepare_cpu_s": sum(t for t, _ in loop_cpu_seconds(prepare_log)),
              "planned_core_hours": g.core_hours, "workflow_wall_s": wall_s, "cores": cores,
              "neighbours_per_floe": neighbours_per_floe(shear_log), "host": host(),
              "load_average_1min_end": os.getloadavg()[0],
              "date_utc": time.strftime("%Y-%m-%d", time.gmtime()), "code": code_version(),
              "measured_over_planned": shear_cpu / 3600.0 / g.core_hours if g.core_hours else None}
    (dest / RECORD).write_text(json.dumps(record, indent=2) + "\n")
    return record


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--groups", type=int, default=None, help="run at most this many groups this sitting")
    ap.add_argument("--max-core-hours", type=float, default=None,
                    help="only groups the plan predicts below this many core-hours")
    ap.add_argument("--cores", type=int, default=1, help="cores (and so LAMMPS jobs) the workflow may use")
    ap.add_argument("--set", nargs=3, type=float, metavar=("ALPHA", "BETA_M", "P_PA"), default=None,
                    help="only the run groups of this floe set and pressure")
    ap.add_argument("--version", choices=("A", "B"), default=None, help="only the run groups of this version")
    ap.add_argument("--work", type=Path, default=WORK,
                    help="the Snakemake working directory (default work/; another lets a second sitting run "
                         "beside one that holds work/'s lock)")
    args = ap.parse_args()
    cfg = config.load(CONFIG)
    todo = [g for g in planned(cfg) if not done(g)
            and (args.max_core_hours is None or g.core_hours <= args.max_core_hours)
            and (args.set is None or (g.alpha, g.beta_m, g.pressure_Pa) == tuple(args.set))
            and (args.version is None or g.version == args.version)]
    print(f"{len(todo)} run groups to do ({sum(g.core_hours for g in todo):.2f} core-hours planned)", flush=True)
    for g in todo[:args.groups]:
        print(f"{group_path(g.alpha, g.beta_m, g.pressure_Pa, g.version)}: {g.n_floes} floes, "
              f"{g.core_hours:.3f} core-hours planned ...", flush=True)
        rec = run_group(cfg, g, args.cores, work=args.work)
        ratio = f" ({rec['measured_over_planned']:.2f} x planned)" if rec['measured_over_planned'] else ""
        print(f"  shear {rec['shear_cpu_s']:.0f} CPU s{ratio}, "
              f"prepare {rec['prepare_cpu_s']:.0f} CPU s, workflow {rec['workflow_wall_s']:.0f} s", flush=True)


if __name__ == "__main__":
    main()
