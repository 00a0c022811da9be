"""Plan before spending: per run group, the floes, time steps, core-hours, wall time and
disk (floerheo/disk.py: the outputs the config asks for) a config's shear runs will take, from the pre-flight draw of every floe set
(floerheo/preflight.py: the floe counts and dt its jobs will have) and a measured cost
per floe and time step; groups whose shear job outlasts the SLURM profile's time limit
are flagged: they reach the limit, and finish from their checkpoint when submitted again
(floerheo/checkpoint.py).

The cost per floe-step of the wall cell (one core, the default floe2d pair style) is

    ns per floe-step = STEP_NS / N + FLOE_NS + NEIGHBOUR_NS * k

with N the floes and k the neighbour pairs per floe: a per-step overhead (the rigid top body,
the guard, the variables of the forcing), the per-floe work (integration, communication) and
the contact law's work per neighbour pair. k is what sets a pack apart: the published sets'
wide size span leaves most small floes in the pores of large ones (LAMMPS counts 0.69 neighbour
pairs per floe at 857 floes) where the demo's narrow sets touch all round (1.9 at 536). It is
estimated before anything runs from each floe set's own random placement (the floes stage's,
floerheo/prepare.py):
pairs within the neighbour skin of touching once the compression to the final concentration has
closed the gaps. The constants were fitted on run groups measured together on one machine
(bench/plan/README.md, which also tests them on groups left out of the fit); `pair_style granular`
costs FLOE2D_SPEEDUP times more, the Lees-Edwards cell LEES_EDWARDS_COST_FACTOR times more.
"""

from __future__ import annotations

import functools
import json
import math
from dataclasses import dataclass
from pathlib import Path

import yaml

from . import config, packing, preflight, prepare

# The wall cell's cost model (module docstring), fitted by bench/plan/validate.py on the run
# groups of bench/plan/measure.py (demo and published size, 89-2 443 floes, both cores busy):
# STEP_NS [ns per step], FLOE_NS [ns per floe-step], NEIGHBOUR_NS [ns per neighbour pair-step].
STEP_NS = 1899.0
FLOE_NS = 18.74
NEIGHBOUR_NS = 23.48
# pair_style granular against the default floe2d: 1.94-1.95x in core-time on 536 and 1 864
# floes (bench/throughput/README.md, engines.json).
FLOE2D_SPEEDUP = 1.9
# The Lees-Edwards cell's core-time per floe-step against the wall cell's: 2.13-2.56x, median
# 2.2, on the demo's 8 Lees-Edwards runs (210-536 floes, target I 0.05-2; bench/plan/README.md).
# Per floe-step on the demo's widest set (536 floes): Pair 23 ns as in the wall cell (25), but
# Neigh 29 ns against 2 (its lists are rebuilt every ~10 steps against ~160: the mean shear flow
# carries the floes past the skin) and Modify 42 against 15 (fix deform and the height loop's
# variables, evaluated every step). A skin of 1 and 2 d_min (numerics.skin_d_min) cut its CPU
# time by 12 % and 16 % on that set.
LEES_EDWARDS_COST_FACTOR = 2.2


def wall_ns_per_floe_step(n_floes, neighbours_per_floe, step_ns: float = STEP_NS, floe_ns: float = FLOE_NS,
                          neighbour_ns: float = NEIGHBOUR_NS):
    """The wall cell's core-time per floe and time step [ns] with floe2d (module docstring), for
    the committed constants or others (bench/plan/validate.py fits them); numbers or arrays."""
    return step_ns / n_floes + floe_ns + neighbour_ns * neighbours_per_floe


def ns_per_floe_step(n_floes: int, neighbours_per_floe: float, contact_pair: str,
                     shear_mode: str = "wall") -> float:
    """Planned core-time per floe and time step [ns] of a pack of ``n_floes`` floes with
    ``neighbours_per_floe`` neighbour pairs per floe (module docstring)."""
    wall = wall_ns_per_floe_step(n_floes, neighbours_per_floe)
    wall *= FLOE2D_SPEEDUP if contact_pair != "floe2d" else 1.0
    return wall * (LEES_EDWARDS_COST_FACTOR if shear_mode == "lees_edwards" else 1.0)


def neighbours_per_floe(cfg: dict, alpha: float, beta_m: float) -> float:
    """Estimated neighbour pairs per floe of floe set (alpha, beta) in the shear cell: pairs of its
    random placement (floerheo/prepare.py, the floes stage's) closer than the neighbour skin once
    the compression from the placement's concentration c_0 (preparation.concentration_initial,
    less where the placement had to dilate) to preparation.concentration_final c_1 has closed
    their gaps by 1 - sqrt(c_0 / c_1) of their centre distance."""
    prep = cfg["preparation"]
    return _neighbours_per_floe(json.dumps(cfg["fsd"], sort_keys=True), prep["concentration_initial"],
                                prep["concentration_final"], cfg["numerics"]["skin_d_min"], alpha, beta_m)


@functools.lru_cache(maxsize=None)
def _neighbours_per_floe(fsd_json: str, c_initial: float, c_final: float, skin_d_min: float, alpha: float,
                         beta_m: float) -> float:
    cfg = {"fsd": json.loads(fsd_json),
           "preparation": {"concentration_initial": c_initial, "concentration_final": c_final}}
    _, pack = prepare.place_floe_set(cfg, alpha, beta_m)
    return packing.neighbour_pairs_per_floe(pack, skin_d_min * 2.0 * pack.r_m.min(),
                                            1.0 - math.sqrt(pack.concentration / c_final))


DEFAULT_PROFILE = Path(__file__).resolve().parent.parent / "profiles" / "slurm"


@dataclass
class GroupPlan:
    mode: str
    alpha: float
    beta_m: float
    pressure_Pa: float
    version: str
    n_floes: int
    neighbours_per_floe: float  # estimated neighbour pairs per floe (neighbours_per_floe)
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
            k = neighbours_per_floe(mcfg, run.floe_set.alpha, run.floe_set.beta_m)
            ns = ns_per_floe_step(run.floe_set.n_floes, k, mcfg["numerics"]["contact_pair"], mode)
            core_h = run.shear_steps * run.floe_set.n_floes * ns * 1e-9 / 3600.0
            wall_h = core_h / ranks
            for version in dict.fromkeys(cfg["sweep"]["version"]):
                out.append(GroupPlan(
                    mode=mode, alpha=run.floe_set.alpha, beta_m=run.floe_set.beta_m, pressure_Pa=run.pressure_Pa,
                    version=version, n_floes=run.floe_set.n_floes, neighbours_per_floe=k,
                    shear_steps=run.shear_steps, core_hours=core_h,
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
            # The first problem (the message's first line is its heading, "invalid configuration:").
            problems = [ln.strip() for ln in str(exc).splitlines()[1:] if ln.strip()] or [str(exc)]
            lines.append(f"fidelity {level}: not valid ({problems[0]})")
            continue
        lines.append(f"fidelity {level}: {sum(g.core_hours for g in groups):.4g} core-hours, the longest run "
                     f"{max(g.wall_hours for g in groups):.3g} h, {sum(g.disk_bytes for g in groups) / 1e9:.4g} GB "
                     f"on disk, {sum(g.submissions > 1 for g in groups)} run(s) beyond the time limit")
    return lines


def report(cfg: dict, profile: str | Path | None = DEFAULT_PROFILE) -> str:
    """The plan as text: a line per run group, totals, and the groups beyond the time limit."""
    groups = plan(cfg, profile)
    ranks = cfg["run"]["mpi_tasks"]
    lines = [f"plan of results/{cfg['name']}/: {len(groups)} shear runs at {ranks} MPI rank(s); cost per "
             f"floe-step {STEP_NS:.4g} ns / floes + {FLOE_NS:.3g} ns + {NEIGHBOUR_NS:.3g} ns x neighbour pairs per "
             f"floe (floe2d, wall cell; granular {FLOE2D_SPEEDUP:g}x, the Lees-Edwards cell "
             f"{LEES_EDWARDS_COST_FACTOR:g}x; fitted and tested on measured runs in bench/plan)",
             f"{'mode':<13}{'alpha':>6}{'beta_m':>8}{'p_Pa':>9}{'ver':>4}{'floes':>8}{'nbrs':>6}{'steps':>10}"
             f"{'core_h':>10}{'wall_h':>9}{'disk_MB':>10}  note"]
    for mode in config.shear_modes(cfg):
        limit = time_limit_minutes(profile, f"shear_{mode}") if profile else None
        for g in (g for g in groups if g.mode == mode):
            note = (f"beyond the {limit:g} min limit: {g.submissions} submissions (resumes from its checkpoint)"
                    if g.submissions > 1 else "")
            lines.append(f"{g.mode:<13}{g.alpha:>6g}{g.beta_m:>8g}{g.pressure_Pa:>9g}{g.version:>4}{g.n_floes:>8d}"
                         f"{g.neighbours_per_floe:>6.2f}{g.shear_steps:>10.3g}{g.core_hours:>10.3g}{g.wall_hours:>9.3g}"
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
