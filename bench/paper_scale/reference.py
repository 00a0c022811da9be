"""A faithful reference at the published size: the two smallest published floe sets (alpha 1.0
and 1.2 at beta 200 m: 89 and 147 floes) at the `paper` level (k_n = E h, the published
stiffness) beside `standard` and `quick`, version A, p = 6 kPa, each on independent floe sets
(fsd.seed: replicas), through the workflow as run.py runs its groups. reference_report.py
(called by report.py) measures each level's error against `paper` from what is finished.

    .venv/bin/python bench/paper_scale/reference.py [--groups N] [--max-core-hours H] [--seed S]
        [--work DIR]

Resumable, cheapest first (quick and standard before paper): a finished group is skipped, and an
interrupted shear run resumes from its checkpoint. Two replicas run side by side with --seed and
a second Snakemake working directory (--work bench/paper_scale/work/reference_beside).
"""

from __future__ import annotations

import argparse
import copy
import sys
from pathlib import Path

import yaml

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent))
sys.path.insert(0, str(HERE))

from levels import RESULTS  # noqa: E402
from run import CONFIG, RECORD, WORK, group_path, run_group  # noqa: E402

from floerheo import config, plan  # noqa: E402

REFERENCE_WORK = WORK / "reference"  # its own Snakemake working directory, beside run.py's
LEVELS = ("quick", "standard", "paper")
SETS = ((1.0, 200.0), (1.2, 200.0))
PRESSURE = 6000.0
VERSION = "A"
SEEDS = (20220101, 20220102)


def variant_config(level: str, seed: int, work: Path = REFERENCE_WORK) -> Path:
    """The config of one (level, replica): config.yaml with the level, the seed and the two sets."""
    raw = copy.deepcopy(yaml.safe_load(CONFIG.read_text()))
    raw.update(name=f"reference_{level}_seed{seed}", fidelity=level,
               description=f"bench/paper_scale faithful reference: {level} level, fsd.seed {seed}")
    raw["sweep"] = {"alpha": sorted({a for a, _ in SETS}), "beta_m": sorted({b for _, b in SETS}),
                    "pressure_Pa": [PRESSURE], "version": [VERSION]}
    raw["fsd"]["seed"] = seed
    # These sets are 2.56 and 2.73 floes of d_a across the layer, below the 3 that make a row usable
    # (reduce.min_floes_across): a config with no set above it is refused. Here they are the
    # numerical reference of the levels, not points of a law: taken at 2.5.
    raw.setdefault("reduce", {})["min_floes_across"] = 2.5
    path = work / "configs" / f"{raw['name']}.yaml"
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(yaml.safe_dump(raw, sort_keys=False))
    return path


def dest(level: str, seed: int) -> Path:
    return RESULTS / level / f"seed~{seed}"


def todo(seeds=SEEDS, work: Path = REFERENCE_WORK) -> list[tuple[plan.GroupPlan, str, int, Path, dict]]:
    """Every unfinished (group, level, seed), cheapest first."""
    out = []
    for level in LEVELS:
        for seed in seeds:
            path = variant_config(level, seed, work)
            cfg = config.load(path)
            for g in plan.plan(cfg, profile=None):
                if (g.alpha, g.beta_m) in SETS and not (
                        dest(level, seed) / group_path(g.alpha, g.beta_m, g.pressure_Pa, g.version) / RECORD).exists():
                    out.append((g, level, seed, path, cfg))
    return sorted(out, key=lambda t: (t[0].core_hours, t[1], t[2]))


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--groups", type=int, default=None, help="run at most this many groups this sitting")
    ap.add_argument("--max-core-hours", type=float, default=None, help="only groups planned below this")
    ap.add_argument("--cores", type=int, default=1)
    ap.add_argument("--seed", type=int, choices=SEEDS, default=None, help="only this replica")
    ap.add_argument("--work", type=Path, default=REFERENCE_WORK,
                    help="Snakemake working directory (a second one runs beside the first)")
    args = ap.parse_args()
    work = args.work.resolve()
    rows = [t for t in todo((args.seed,) if args.seed else SEEDS, work) if args.max_core_hours is None or t[0].core_hours <= args.max_core_hours]
    print(f"{len(rows)} reference groups to do ({sum(t[0].core_hours for t in rows):.2f} core-hours planned)",
          flush=True)
    for g, level, seed, path, cfg in rows[:args.groups]:
        print(f"{level}, seed {seed}, {group_path(g.alpha, g.beta_m, g.pressure_Pa, g.version)}: {g.n_floes} floes, "
              f"{g.core_hours:.3f} core-hours planned ...", flush=True)
        rec = run_group(cfg, g, args.cores, config_path=path, dest_root=dest(level, seed), work=work)
        print(f"  shear {rec['shear_cpu_s']:.0f} CPU s ({rec['measured_over_planned']:.2f} x planned)", flush=True)


if __name__ == "__main__":
    main()
