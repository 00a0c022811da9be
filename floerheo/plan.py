"""Plan before spending: per run group, the floes, time steps, core-hours, wall time and
disk (floerheo/disk.py: the outputs the config asks for) a config's shear runs will take, from the pre-flight draw of every floe set
(floerheo/preflight.py: the floe counts and dt its jobs will have) and a measured cost
per floe and time step; groups whose shear job outlasts the SLURM profile's time limit
are flagged: they reach the limit, and finish from their checkpoint when submitted again
(floerheo/checkpoint.py).

The cost per floe-step: the wall cell's measured core-time per floe-step (bench/throughput,
one core, `neighbor multi`) falls from 93 ns at 536 floes to 65 ns at 31 601 with
`pair_style granular`, interpolated here in log(floes), 1.9x less with the default `floe2d`;
the Lees-Edwards cell costs LEES_EDWARDS_COST_FACTOR times that. bench/plan/README.md compares
the plan with the LAMMPS loops of finished runs, group by group (the demo's and the published
size's).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import yaml

from . import config, preflight

# Core-time per floe and time step [ns] of the wall cell with pair_style granular against the
# floes of the pack (bench/throughput/README.md, neighbor multi, one rank), and how much faster
# the default cell (floe2d, forcing as numbers, no enforce2d) runs: 1.94-1.95x in core-time on
# 536 and 1 864 floes (bench/throughput/README.md, engines.json).
NS_PER_FLOE_STEP_GRANULAR = ((536, 93.3), (9049, 82.4), (31601, 65.4))
FLOE2D_SPEEDUP = 1.9
# The Lees-Edwards cell's core-time per floe-step against the wall cell's: 2.13-2.56x, median
# 2.2, on the demo's 8 Lees-Edwards runs (210-536 floes, target I 0.05-2; bench/plan/README.md).
# Per floe-step on the demo's widest set (536 floes): Pair 23 ns as in the wall cell (25), but
# Neigh 29 ns against 2 (its lists are rebuilt every ~10 steps against ~160: the mean shear flow
# carries the floes past the skin) and Modify 42 against 15 (fix deform and the height loop's
# variables, evaluated every step). A skin of 1 and 2 d_min (numerics.skin_d_min) cut its CPU
# time by 12 % and 16 % on that set.
LEES_EDWARDS_COST_FACTOR = 2.2


def ns_per_floe_step(n_floes: int, contact_pair: str, shear_mode: str = "wall") -> float:
    """Planned core-time per floe and time step [ns]: the wall cell's, linear in log(floes)
    between the measured packs and their end values beyond them, times
    LEES_EDWARDS_COST_FACTOR for the Lees-Edwards cell."""
    n, ns = zip(*NS_PER_FLOE_STEP_GRANULAR)
    granular = float(np.interp(np.log(n_floes), np.log(n), ns))
    wall = granular / FLOE2D_SPEEDUP if contact_pair == "floe2d" else granular
    return wall * (LEES_EDWARDS_COST_FACTOR if shear_mode == "lees_edwards" else 1.0)
DEFAULT_PROFILE = Path(__file__).resolve().parent.parent / "profiles" / "slurm"


@dataclass
class GroupPlan:
    mode: str
    alpha: float
    beta_m: float
    pressure_Pa: float
    version: str
    n_floes: int
    shear_steps: float
    core_hours: float
    wall_hours: float  # at run.mpi_tasks ranks, scaling perfectly
    disk: dict  # bytes the shear run writes, by kind (floerheo.disk.run_bytes)
    submissions: int  # SLURM jobs of the profile's time limit it needs (1: fits)

    @property
    def disk_bytes(self) -> float:
        return float(sum(self.disk.values()))


def _written(cfg: dict) -> list[str]:
    """What the config's shear runs write, in words."""
    out = cfg["output"]
    return (["time series, in-situ records"] + ["floe frames"] * bool(out["floe_frames"])
            + ["contact frames"] * bool(out["contact_frames"]))


def time_limit_minutes(profile: str | Path, rule: str) -> float | None:
    """The runtime [min] a Snakemake profile gives ``rule`` (set-resources, else
    default-resources); None without a profile or a runtime."""
    path = Path(profile) / "config.yaml"
    if not path.is_file():
        return None
    prof = yaml.safe_load(path.read_text()) or {}
    runtime = (prof.get("set-resources", {}).get(rule) or {}).get("runtime",
                                                                  prof.get("default-resources", {}).get("runtime"))
    return float(runtime) if runtime is not None else None


def plan(cfg: dict, profile: str | Path | None = DEFAULT_PROFILE) -> list[GroupPlan]:
    """One GroupPlan per (shear mode, run group) of a validated config."""
    out = []
    ranks = cfg["run"]["mpi_tasks"]
    for mode in config.shear_modes(cfg):
        mcfg = config.for_mode(cfg, mode)
        est = preflight.assess(mcfg)
        limit = time_limit_minutes(profile, f"shear_{mode}") if profile else None
        for run in est.runs:
            ns = ns_per_floe_step(run.floe_set.n_floes, mcfg["numerics"]["contact_pair"], mode)
            core_h = run.shear_steps * run.floe_set.n_floes * ns * 1e-9 / 3600.0
            wall_h = core_h / ranks
            for version in dict.fromkeys(cfg["sweep"]["version"]):
                out.append(GroupPlan(
                    mode=mode, alpha=run.floe_set.alpha, beta_m=run.floe_set.beta_m, pressure_Pa=run.pressure_Pa,
                    version=version, n_floes=run.floe_set.n_floes, shear_steps=run.shear_steps, core_hours=core_h,
                    wall_hours=wall_h, disk=run.disk,
                    submissions=max(1, math.ceil(wall_h * 60.0 / limit)) if limit else 1))
    return out


def level_totals(raw: dict, profile: str | Path | None = DEFAULT_PROFILE) -> list[str]:
    """A totals line per fidelity level of the raw config ``raw`` (its own knobs still win), for
    the levels that give a valid config."""
    from . import fidelity

    lines = []
    for level in fidelity.LEVELS:
        try:
            groups = plan(config.validate({**raw, "fidelity": level}), profile)
        except config.ConfigError as exc:
            lines.append(f"fidelity {level}: not valid ({str(exc).splitlines()[0]})")
            continue
        lines.append(f"fidelity {level}: {sum(g.core_hours for g in groups):.4g} core-hours, the longest run "
                     f"{max(g.wall_hours for g in groups):.3g} h, {sum(g.disk_bytes for g in groups) / 1e9:.4g} GB "
                     f"on disk, {sum(g.submissions > 1 for g in groups)} run(s) beyond the time limit")
    return lines


def report(cfg: dict, profile: str | Path | None = DEFAULT_PROFILE) -> str:
    """The plan as text: a line per run group, totals, and the groups beyond the time limit."""
    groups = plan(cfg, profile)
    ranks = cfg["run"]["mpi_tasks"]
    lines = [f"plan of results/{cfg['name']}/: {len(groups)} shear runs at {ranks} MPI rank(s); cost "
             f"{NS_PER_FLOE_STEP_GRANULAR[-1][1]:g}-{NS_PER_FLOE_STEP_GRANULAR[0][1]:g} ns per floe-step "
             f"(granular; floe2d {FLOE2D_SPEEDUP:g}x faster; the Lees-Edwards cell {LEES_EDWARDS_COST_FACTOR:g}x the "
             "wall cell's; measured against runs in bench/plan)",
             f"{'mode':<13}{'alpha':>6}{'beta_m':>8}{'p_Pa':>9}{'ver':>4}{'floes':>8}{'steps':>10}"
             f"{'core_h':>10}{'wall_h':>9}{'disk_MB':>10}  note"]
    for mode in config.shear_modes(cfg):
        limit = time_limit_minutes(profile, f"shear_{mode}") if profile else None
        for g in (g for g in groups if g.mode == mode):
            note = (f"beyond the {limit:g} min limit: {g.submissions} submissions (resumes from its checkpoint)"
                    if g.submissions > 1 else "")
            lines.append(f"{g.mode:<13}{g.alpha:>6g}{g.beta_m:>8g}{g.pressure_Pa:>9g}{g.version:>4}{g.n_floes:>8d}"
                         f"{g.shear_steps:>10.3g}{g.core_hours:>10.3g}{g.wall_hours:>9.3g}"
                         f"{g.disk_bytes / 1e6:>10.3g}  {note}".rstrip())
    over = [g for g in groups if g.submissions > 1]
    lines.append(f"total: {sum(g.core_hours for g in groups):.4g} core-hours, the longest run "
                 f"{max(g.wall_hours for g in groups):.3g} h at {ranks} rank(s), "
                 f"{sum(g.disk_bytes for g in groups) / 1e9:.4g} GB on disk (floerheo/disk.py: "
                 f"{' and '.join(_written(cfg))})")
    if profile and time_limit_minutes(profile, "shear_wall") is not None:
        lines.append(f"{len(over)} run(s) beyond the time limit of {Path(profile)}"
                     + (": submit again after each limit (snakemake resumes them from their checkpoints)"
                        if over else ""))
    return "\n".join(lines)
