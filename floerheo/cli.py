"""Command line: check and plan a configuration without running anything.

    floerheo validate config/herman2022.yaml     # every problem, or a summary of the sweep
    floerheo plan config/herman2022.yaml         # per run group: floes, steps, core-hours, disk
"""

from __future__ import annotations

import argparse
import sys

from . import config, contact, preflight


def _steps_line(cfg: dict, n_groups: int) -> str:
    """What one shear run steps through: theta (wall) or target inertial numbers (Lees-Edwards)."""
    if cfg["shear_mode"] == "lees_edwards":
        targets = sorted(cfg["lees_edwards"]["inertial_numbers"])
        return (f"{n_groups} run groups x {len(targets)} target inertial numbers "
                f"(I = {', '.join(f'{i:g}' for i in targets)}; Lees-Edwards, imposed rates)")
    thetas = config.theta_steps_deg(cfg)
    return f"{n_groups} run groups x {len(thetas)} theta steps ({thetas[0]:g} to {thetas[-1]:g} deg)"


def _validate(args) -> int:
    from .granularisation import config as granularisation_config

    try:
        raw = config.read_yaml(args.config)
        if granularisation_config.is_granularisation(raw):    # the second experiment has its own schema
            print(f"{args.config}: valid; {granularisation_config.describe(granularisation_config.validate(raw))}")
            return 0
        cfg = config.validate(raw)
    except config.ConfigError as exc:
        print(exc, file=sys.stderr)
        return 2
    groups = config.run_groups(cfg)
    print(f"{args.config}: valid; results in results/{cfg['name']}/")
    for mode in config.shear_modes(cfg):
        _summary(config.for_mode(cfg, mode), len(groups))
    return 0


def _summary(cfg: dict, n_groups: int) -> None:
    """What the runs of one shear mode step through and cost."""
    est = preflight.assess(cfg)
    print(f"{cfg['shear_mode']}: {_steps_line(cfg, n_groups)}")
    sets = est.floe_sets
    print(f"{len(sets)} floe sets: {min(s.n_floes for s in sets)} to {max(s.n_floes for s in sets)} floes, "
          f"{min(s.floes_across_layer for s in sets):.1f} to {max(s.floes_across_layer for s in sets):.1f} floes of "
          f"d_a across the sheared layer")
    r_min = min(s.r_min_m for s in sets)
    for p in cfg["sweep"]["pressure_Pa"]:
        dt = contact.time_step_s(cfg, r_min, p)
        print(f"p = {p:g} Pa: k_n = {contact.normal_stiffness_N_m(cfg, p):.4g} N/m "
              f"(stiffness number {contact.stiffness_number(cfg, p):.3g}), dt = {cfg['numerics']['dt_safety']} t_c "
              f"= {dt:.4g} s for the smallest floes (r = {r_min:.4g} m)")
    longest = max(est.runs, key=lambda r: r.shear_steps)
    frames = f"; outputs up to ~{max(r.output_bytes for r in est.runs) / 1e6:.3g} MB a run"
    print(f"longest shear run: ~{longest.shear_steps:.3g} time steps ({longest.floe_set.label}, "
          f"p = {longest.pressure_Pa:g} Pa){frames}")
    for note in est.notes:
        print(f"warning: {note}: its rows will be flagged unusable")


def _plan(args) -> int:
    from . import plan

    try:
        raw = config.read_yaml(args.config)
        cfg = config.validate(raw)
    except config.ConfigError as exc:
        print(exc, file=sys.stderr)
        return 2
    print(plan.report(cfg, args.profile))
    print("totals at each fidelity level (the config's own knobs win):")
    for line in plan.level_totals(raw, args.profile):
        print(f"  {line}")
    return 0


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(prog="floerheo", description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = parser.add_subparsers(dest="command", required=True)
    p = sub.add_parser("validate", help="check a workflow configuration")
    p.add_argument("config")
    p.set_defaults(func=_validate)
    p = sub.add_parser("plan", help="floes, steps, core-hours and disk per run group, before running")
    p.add_argument("config")
    p.add_argument("--profile", default="profiles/slurm",
                   help="Snakemake profile whose runtime limits to check (default profiles/slurm)")
    p.set_defaults(func=_plan)
    args = parser.parse_args(argv)
    return args.func(args)


if __name__ == "__main__":
    raise SystemExit(main())
