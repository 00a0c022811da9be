"""Run groups measured on one machine in one sitting, for `floerheo plan`'s cost per floe-step:
wall-cell groups of the demo (config/config.yaml, 210-536 floes) and of the published size
(bench/paper_scale/config.yaml, 89-2 443 floes), version A, each through the workflow as
bench/paper_scale/run.py runs its groups (work/ not committed, results/ committed).

Timings taken on different machines or days differ by tens of per cent (bench/plan/README.md),
so the cost model is calibrated on groups measured together; the machine and its load are
recorded with each group.

    .venv/bin/python bench/plan/measure.py [--groups N]

Resumable: a group whose results/ folder has its run.json is skipped.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent))
sys.path.insert(0, str(HERE.parent / "paper_scale"))

from common import REPO  # noqa: E402
from run import RECORD, group_path, run_group  # noqa: E402

from floerheo import config, plan  # noqa: E402

WORK = HERE / "work"
RESULTS = HERE / "results"
# (config, [(alpha, beta [m], p [Pa])]): the demo's four floe sets and five published-size sets
# from 89 to 2 443 floes, each at a pressure bench/paper_scale also ran it at.
GROUPS = [
    (REPO / "config" / "config.yaml", [(1.2, 20.0, 6000.0), (1.2, 30.0, 6000.0), (1.8, 20.0, 6000.0),
                                       (1.8, 30.0, 6000.0)]),
    (REPO / "bench" / "paper_scale" / "config.yaml", [(1.0, 200.0, 6000.0), (1.0, 100.0, 6000.0),
                                                      (1.4, 200.0, 600.0), (1.4, 100.0, 600.0),
                                                      (1.4, 50.0, 600.0)]),
]
VERSION = "A"


def todo() -> list[tuple[Path, dict, plan.GroupPlan]]:
    """Every group not yet measured, cheapest first."""
    out = []
    for path, sets in GROUPS:
        cfg = config.load(path)
        for g in plan.plan(cfg, profile=None):
            if (g.mode == "wall" and g.version == VERSION and (g.alpha, g.beta_m, g.pressure_Pa) in sets
                    and not (RESULTS / cfg["name"] / group_path(g.alpha, g.beta_m, g.pressure_Pa, g.version)
                             / RECORD).exists()):
                out.append((path, cfg, g))
    return sorted(out, key=lambda t: t[2].core_hours)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--groups", type=int, default=None, help="run at most this many groups this sitting")
    args = ap.parse_args()
    rows = todo()
    print(f"{len(rows)} run groups to measure", flush=True)
    for path, cfg, g in rows[:args.groups]:
        name = f"{cfg['name']}/{group_path(g.alpha, g.beta_m, g.pressure_Pa, g.version)}"
        print(f"{name}: {g.n_floes} floes ...", flush=True)
        rec = run_group(cfg, g, 1, config_path=path, dest_root=RESULTS / cfg["name"], work=WORK / cfg["name"])
        print(f"  shear {rec['shear_cpu_s']:.0f} CPU s, {rec['neighbours_per_floe']:.3f} neighbours per floe",
              flush=True)


if __name__ == "__main__":
    main()
