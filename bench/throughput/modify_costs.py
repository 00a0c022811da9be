"""What the shear cell's Modify time pays for: the deck (inputs/shear_wall.lmp) run with one
per-step piece changed at a time, on the same pack and steps as engines.py's small pack
(pair_style floe2d, default law, theta = 24 deg). Writes modify_costs.json here; run.py puts
the table into README.md.

    .venv/bin/python bench/throughput/modify_costs.py     (after engines.py: it reuses its pack)

The variants are measurements, not production decks: some put back what the lean cell cut
(the forcing by variables, enforce2d, LAMMPS's integrator and rigid body, the in-situ sums by
variables) to show what it cost.
"""

from __future__ import annotations

import json
import os
import platform
import sys
from pathlib import Path

import pandas as pd

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent))

import engines  # noqa: E402
from common import LEAN_OUTPUTS, make_cfg  # noqa: E402

from floerheo import config, shear  # noqa: E402
from floerheo.lammps_run import INPUTS_DIR, run_deck  # noqa: E402

DECK = INPUTS_DIR / "shear_wall.lmp"
REPEATS = 5  # runs are short (~2 s); the differences are a few tens of per cent of a noisy total
# (name, what changes, [(text of the deck, replacement)]); each text must occur once.
VARIANTS = [
    ("deck as shipped", "", []),
    ("forcing by variables (former)", "fix addforce takes the top force as equal-style variables, evaluated every "
     "step (stress/atom then tallied every step), instead of numbers set per theta step", engines.FORMER_FORCING),
    ("top force by fix addforce (former)", "fix addforce adds the top force to the top floes (-var plate_addforce "
     "1), as numbers, instead of floe/plate itself", []),
    ("enforce2d kept (former)", "fix enforce2d as with granular (it re-zeroes z forces and in-plane torques, "
     "zero with this pair style)", engines.FORMER_ENFORCE2D),
    ("LAMMPS integrator and rigid body (former)", "fix nve/sphere disc and fix rigid single (-var lammps_fixes 1) "
     "instead of floe/nve2d and floe/plate", []),
    ("in-situ sums by atom-style variables (former)", "the frame's floe sums as two dozen atom-style variables and "
     "reduce computes (bench/throughput/former/) instead of compute floe/layer_sums", []),
]
# Neighbour skin [d_min] instead of numerics.skin_d_min (0.5): fewer listed pairs, more rebuilds.
SKINS = (0.25, 0.1)


def main():
    small = engines.PACKS[0]
    label = small.label
    cfg = make_cfg(sweep={"alpha": [small.alpha], "beta_m": [small.beta], "pressure_Pa": [engines.PRESSURE],
                          "version": ["A"]},
                   shear={"spinup_s": small.spinup_s, "window_s": small.window_s}, numerics={"contact_pair": "floe2d"})
    work = engines.WORK / "modify"
    pack = engines.pack_folder(small)
    group = config.RunGroup(engines.ALPHA, engines.BETA, engines.PRESSURE, "A")
    radii = pd.read_csv(pack / "floes.csv").r_m
    variables = {**shear.shear_variables(cfg, group, radii), "theta_start": engines.THETA, "n_theta": 1,
                 "dump_contacts": 0, "dump_frames": 0, "timeseries_per_window": 10, "data_in": "prepared.data"}
    d_min = 2 * radii.min()
    overrides = {"forcing by variables (former)": {"plate_addforce": 1},  # the variables are fix drive's
                 "top force by fix addforce (former)": {"plate_addforce": 1},
                 "LAMMPS integrator and rigid body (former)": {"lammps_fixes": 1},
                 "in-situ sums by atom-style variables (former)": {"inputs": str(engines.former_inputs(work))}}
    cases = [(name, what, edits, overrides.get(name, {})) for name, what, edits in VARIANTS]
    cases += [(f"skin {k:g} d_min", f"neighbour skin {k:g} d_min instead of {cfg['numerics']['skin_d_min']:g}",
               [], {"skin": k * d_min}) for k in SKINS]
    best: dict[str, dict] = {}
    for _ in range(REPEATS):
        for name, what, edits, overrides in cases:
            deck = engines.variant_deck(DECK, edits, work / name.replace(" ", "_").replace("(", "").replace(")", "")
                                        / "shear_wall.lmp")
            run = run_deck(deck, {**variables, **overrides}, {n: deck.parent / n for n in LEAN_OUTPUTS},
                           deck.parent / "log.lammps", inputs={"prepared.data": pack / "prepared.data"})
            row = engines._row("LAMMPS", "floe2d", engines.DEFAULT_LAW, label, run.log_text, 1, float("nan"))
            row["variant"], row["change"] = name, what
            row["modify_ns_per_floe_step"] = row["ns_per_floe_step"] * row["percent"]["Modify"] / 100
            engines.keep_fastest(best, name, row)
            print(name, f"{row['ns_per_floe_step']:.1f} ns/floe-step, Modify {row['modify_ns_per_floe_step']:.1f}",
                  flush=True)
    result = {"machine": f"{platform.machine()}, {platform.node()}", "pack": label, "rows": list(best.values()),
              "load_average_5min": os.getloadavg()[1], "cores": os.cpu_count()}
    (HERE / "modify_costs.json").write_text(json.dumps(result, indent=2))
    import run as report  # noqa: E402 (bench/throughput/run.py writes README.md)

    report.write_report(json.loads((HERE / "results.json").read_text()))


if __name__ == "__main__":
    main()
