"""Confinement sweep: a frozen pack squeezed biaxially, sigma_1 = R sigma_2, from R = 0 to ~0.6
(spec section 2: conjugate faulting gives way to random floe-by-floe break-up above R_c).

The pack (no coast) is loaded by tractions on its four edge strips
(inputs/granularisation/biaxial.lmp), the compressive stress sigma_2 along x ramped
linearly. Breaks within ``edge_exclusion`` floe spacings of an edge are left out: the
edge floes are pushed one by one and break first. Each R gives the stress of the first
interior break, the failure modes and per-joint crack angles of the first interior breaks,
the crack lines through the first few hundred, and the joint-level theory
(joints.homogeneous_failure_stress) beside them.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pandas as pd

from .. import lammps_run
from . import cracks, joints
from . import pack as gpack
from .breaks import read_breaks

DECK = lammps_run.INPUTS_DIR / "granularisation" / "biaxial.lmp"
PLATENS_DECK = lammps_run.INPUTS_DIR / "granularisation" / "uniaxial.lmp"


def run(pack: gpack.BondedPack, confinement: float, variables: dict, out_dir) -> pd.DataFrame:
    """One biaxial run; returns its broken joints (the deck's -var values in ``variables``)."""
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    gpack.write_data(out_dir / "pack.data", pack, variables["rho"] * variables["h"], 0.5 * pack.width_m)
    lammps_run.run_deck(DECK, {**variables, "confinement": confinement, "width": pack.width_m,
                               "height": pack.height_m},
                        {name: out_dir / name for name in ("breaks.txt", "series.txt", "final.dump")},
                        out_dir / "log.lammps", inputs={"pack.data": out_dir / "pack.data"})
    return read_breaks(out_dir / "breaks.txt")


def run_platens(pack: gpack.BondedPack, variables: dict, out_dir) -> pd.DataFrame:
    """One uniaxial compression by platens (inputs/granularisation/uniaxial.lmp: the end strips
    moved at v_platen, displacement control); returns its broken joints."""
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    gpack.write_data(out_dir / "pack.data", pack, variables["rho"] * variables["h"], 0.5 * pack.width_m)
    lammps_run.run_deck(PLATENS_DECK, {**variables, "width": pack.width_m, "height": pack.height_m},
                        {name: out_dir / name for name in ("breaks.txt", "series.txt", "final.dump")},
                        out_dir / "log.lammps", inputs={"pack.data": out_dir / "pack.data"})
    return read_breaks(out_dir / "breaks.txt")


def interior(breaks: pd.DataFrame, pack: gpack.BondedPack, margin_m: float) -> pd.DataFrame:
    x, y = breaks["x"], breaks["y"]
    keep = (x > margin_m) & (x < pack.width_m - margin_m) & (y > margin_m) & (y < pack.height_m - margin_m)
    return breaks[keep]


def reduce(breaks: pd.DataFrame, pack: gpack.BondedPack, confinement: float, law: joints.JointLaw,
           sigma_rate_pa_s: float, spacing_m: float, edge_exclusion: float = 2.0, n_first: int = 40,
           n_lines: int = 200) -> dict:
    """Statistics of the first ``n_first`` interior breaks of one run, and the crack lines
    (cracks.line_angles, 4 spacings' radius) through the first ``n_lines`` of them."""
    all_inner = interior(breaks, pack, edge_exclusion * spacing_m)
    inner = all_inner.iloc[:n_first]
    lines = cracks.modes_deg(cracks.line_angles(all_inner.iloc[:n_lines], 4.0 * spacing_m, 0.75 * spacing_m)
                             ["line_deg"].to_numpy(), 5.0)
    theta = math.degrees(joints.conjugate_angle_rad(law.mu))
    theory_sigma, theory_mode, _ = joints.homogeneous_failure_stress(confinement, law)
    angles = cracks.crack_angles_deg(inner, 0.0)
    shear = inner["mode"].isin(cracks.SHEAR_MODES).to_numpy()
    near = np.abs(np.abs(angles[shear]) - theta) <= 10.0
    modes = cracks.modes_deg(angles[shear], 7.5) if shear.sum() >= 2 else {}
    return {"confinement": confinement, "n_breaks": int(len(breaks)), "n_interior": int(len(inner)),
            "sigma_2_first_interior_Pa": float(inner["time"].iloc[0] * sigma_rate_pa_s) if len(inner) else math.nan,
            "sigma_2_theory_Pa": theory_sigma, "theory_mode": theory_mode,
            **{f"fraction_{name}": float(np.mean(inner["mode"] == code)) if len(inner) else math.nan
               for code, name in joints.MODES.items()},
            "shear_near_conjugate": float(near.mean()) if near.size else math.nan,
            "shear_near_conjugate_uniform": 40.0 / 180.0,
            "joint_mode_pos_deg": modes.get("mode_pos_deg", math.nan),
            "joint_mode_neg_deg": modes.get("mode_neg_deg", math.nan), "joint_bimodal": modes.get("bimodal", False),
            "n_crack_lines": lines["n"], "crack_mode_pos_deg": lines["mode_pos_deg"],
            "crack_mode_neg_deg": lines["mode_neg_deg"], "crack_bimodal": lines["bimodal"]}
