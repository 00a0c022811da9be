"""Named fidelity levels: sets of speed knobs with a measured price (bench/accuracy/README.md).

A config picks one with ``fidelity: quick | standard | paper``; any knob the config
sets itself wins over the level's value. The knobs are dimensionless so that a
level carries to other pressures and floe sizes:
  numerics.stiffness_number  k_n / (p h) (null: the faithful k_n = E h)
  numerics.dt_safety         dt / t_c of the two smallest floes
  shear.window_s, spinup_s   averaging window and spin-up per theta step [s]
"""

from __future__ import annotations

import copy

LEVELS = {
    # The demo's: ~95x cheaper than paper per run; mean |d mu|/mu 5.1 % +- 2.7 % against the
    # reference (5.6 % where the cell flows), not resolved from the noise (bench/accuracy).
    "quick": {"numerics": {"stiffness_number": 800.0, "dt_safety": 0.02},
              "shear": {"spinup_s": 100.0, "window_s": 300.0}},
    # ~35x cheaper than paper per run; mean |d mu|/mu 5.6 % +- 3.4 % (2.8 % where the cell flows),
    # not resolved from the noise either: at two replicas it measures no better than quick.
    "standard": {"numerics": {"stiffness_number": 2500.0, "dt_safety": 0.02},
                 "shear": {"spinup_s": 100.0, "window_s": 600.0}},
    # The published set-up: faithful stiffness. The pack is prepared at standard's contact and
    # relaxed last at k_n = E h: compressed at E h past its jam, the published 89-floe set reached
    # 26 MPa and the blow-up guard (inputs/prepare.lmp).
    "paper": {"numerics": {"stiffness_number": None, "stiffness_scale": 1.0, "dt_safety": 0.02},
              "preparation": {"stiffness_number": 2500.0},
              "shear": {"spinup_s": 500.0, "window_s": 1000.0}},
}


# Knobs that set the same thing: a config that sets one of them overrides the level's whole group.
ALTERNATIVES = [("numerics", {"stiffness_number", "stiffness_scale"})]


def apply(raw: dict) -> dict:
    """Copy of ``raw`` with the knobs of its fidelity level filled in where ``raw`` is silent."""
    out = copy.deepcopy(raw)
    level = raw.get("fidelity")
    if not isinstance(level, str) or level not in LEVELS:
        return out  # no level, or an unknown one (the schema names the allowed ones)
    for section, values in LEVELS[level].items():
        node = out.setdefault(section, {})
        if not isinstance(node, dict):
            continue
        given = set(node)
        for key, value in values.items():
            if any(sec == section and key in group and given & group for sec, group in ALTERNATIVES):
                continue
            node.setdefault(key, value)
    return out
