"""Command line: check a configuration without running anything.

    floerheo validate config/herman2022.yaml     # every problem, or a summary of the sweep
"""

from __future__ import annotations

import argparse
import sys

from . import config, contact, fsd


def _validate(args) -> int:
    try:
        cfg = config.load(args.config)
    except config.ConfigError as exc:
        print(exc, file=sys.stderr)
        return 2
    groups = config.run_groups(cfg)
    thetas = config.theta_steps_deg(cfg)
    print(f"{args.config}: valid; {len(groups)} run groups x {len(thetas)} theta steps "
          f"({thetas[0]:g} to {thetas[-1]:g} deg); results in results/{cfg['name']}/")
    r_min = (cfg["fsd"]["d_min_m"] if cfg["fsd"]["kind"] == "tapered_power_law"
             else fsd.UniformDiameter(cfg["fsd"]["uniform_d0_m"]).r_min_m * 2) / 2
    for p in cfg["sweep"]["pressure_Pa"]:
        dt = contact.time_step_s(cfg, r_min, p)
        print(f"p = {p:g} Pa: k_n = {contact.normal_stiffness_N_m(cfg, p):.4g} N/m "
              f"(stiffness number {contact.stiffness_number(cfg, p):.3g}), dt = {cfg['numerics']['dt_safety']} t_c "
              f"= {dt:.4g} s for the smallest floes (r = {r_min:g} m)")
    return 0


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(prog="floerheo", description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = parser.add_subparsers(dest="command", required=True)
    p = sub.add_parser("validate", help="check a workflow configuration")
    p.add_argument("config")
    p.set_defaults(func=_validate)
    args = parser.parse_args(argv)
    return args.func(args)


if __name__ == "__main__":
    raise SystemExit(main())
