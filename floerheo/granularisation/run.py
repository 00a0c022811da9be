"""The granularisation experiment's stages: build the frozen pack, break it with wind.

Each stage reads the validated config (floerheo.granularisation.config) and writes
its files atomically (floerheo.lammps_run), so a crash leaves no finished-looking output.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pandas as pd

from .. import lammps_run
from . import config as gconfig
from . import pack as gpack
from .breaks import COLUMNS, read_breaks

DECK = lammps_run.INPUTS_DIR / "granularisation" / "wind.lmp"


def build(cfg: dict) -> gpack.BondedPack:
    d = cfg["domain"]
    return gpack.build_pack(d["width_m"], d["height_m"], d["floe_spacing_m"], np.random.default_rng(cfg["seed"]),
                            radius_fraction=d["radius_fraction"], coast_width_m=d["coast_width_m"])


def write_pack(cfg: dict, data_path, floes_csv, bonds_csv, info_json) -> gpack.BondedPack:
    """The pack's LAMMPS data file, its floes (id, x_m, y_m, r_m, kind) and joints (id_i, id_j)."""
    p = build(cfg)
    ice = cfg["ice"]
    areal = ice["density_kg_m3"] * ice["thickness_m"]
    tmp = Path(data_path).with_name("." + Path(data_path).name + ".tmp")
    gpack.write_data(tmp, p, areal, cfg["domain"]["margin_m"])
    tmp.replace(data_path)
    floes = pd.DataFrame({"id": np.arange(1, p.n_floes + 1), "x_m": p.x_m, "y_m": p.y_m, "r_m": p.r_m, "kind": p.kind})
    lammps_run.write_atomically(floes_csv, floes.to_csv(index=False))
    bonds = pd.DataFrame({"id_i": p.bonds[:, 0] + 1, "id_j": p.bonds[:, 1] + 1})
    lammps_run.write_atomically(bonds_csv, bonds.to_csv(index=False))
    info = {"n_floes": p.n_floes, "n_coast": int(np.sum(p.kind == gpack.COAST)), "n_joints": int(len(p.bonds)),
            "mean_diameter_m": float(2 * p.r_m.mean()), "disc_concentration": p.concentration,
            "mean_joints_per_floe": 2 * len(p.bonds) / p.n_floes, "seed": cfg["seed"],
            "placement": "Poisson disc (Bridson), Delaunay joints", **{"domain": cfg["domain"]}}
    lammps_run.write_atomically(info_json, json.dumps(info, indent=2))
    return p


def deck_variables(cfg: dict, stress_pa: float, floes: pd.DataFrame) -> dict:
    """-var values of inputs/granularisation/wind.lmp for one wind stress."""
    ice, j, w, n = cfg["ice"], cfg["joints"], cfg["wind"], cfg["numerics"]
    r_min = float(floes["r_m"].min())
    k_joint = gconfig.joint_stiffness_N_m(cfg, r_min)
    k_contact = ice["contact_stiffness_over_joint"] * k_joint
    areal = ice["density_kg_m3"] * ice["thickness_m"]
    m_min = areal * math.pi * r_min ** 2
    dt = n["dt_safety"] * math.pi * math.sqrt(0.5 * m_min / (k_joint + k_contact))
    return {
        "dt": dt, "tau_a": stress_pa, "wind_dir_deg": w["direction_deg"], "t_ramp": w["ramp_s"], "t_hold": w["hold_s"],
        "n_series": max(1, round(n["series_interval_s"] / dt)), "rho_w": cfg["ocean"]["density_kg_m3"],
        "cdw": cfg["ocean"]["drag_coefficient"], "h": ice["thickness_m"], "rho": ice["density_kg_m3"],
        "nu": ice["poisson_ratio"], "mu_g": ice["friction"], "e_n": ice["restitution"],
        # the shared contact law takes k_n = stiffness_scale E h: set through E
        "E": k_contact / ice["thickness_m"], "stiffness_scale": 1.0,
        "joint_k_n": j["k_n_Pa_m"], "joint_k_s": gconfig.shear_stiffness_Pa_m(cfg),
        "joint_sigma_t": j["tensile_strength_Pa"], "joint_sigma_c": j["compressive_strength_Pa"],
        "joint_mu": j["friction"], "joint_l_factor": j["length_factor"], "joint_zeta": j["damping_ratio"],
        "joint_weibull_m": j["weibull_modulus"], "joint_bending": j["bending_factor"], "joint_seed": cfg["seed"],
        "skin": 0.1 * float(floes["r_m"].mean()), "bond_cutoff": 2.5 * cfg["domain"]["floe_spacing_m"],
    }


def run_wind(cfg: dict, stress_pa: float, data_path, floes_csv, out_dir, log_path, mpi_tasks: int = 1,
             mpi: str = "mpiexec") -> dict:
    """Break the pack with one peak wind stress; writes breaks.txt, series.txt, final.dump, run.json."""
    out_dir = Path(out_dir)
    variables = deck_variables(cfg, stress_pa, pd.read_csv(floes_csv))
    # under MPI every rank writes its own broken joints (breaks.txt.<rank>); they are merged here
    breaks = ["breaks.txt"] if mpi_tasks == 1 else [f"breaks.txt.{r}" for r in range(mpi_tasks)]
    outputs = {name: out_dir / name for name in (*breaks, "series.txt", "final.dump")}
    lammps_run.run_deck(DECK, variables, outputs, log_path, inputs={"pack.data": data_path}, mpi_tasks=mpi_tasks,
                        mpi=mpi)
    if mpi_tasks > 1:
        table = read_breaks(out_dir / "breaks.txt")
        lammps_run.write_atomically(out_dir / "breaks.txt", table[list(COLUMNS)].to_csv(sep=" ", index=False))
        for name in breaks:
            (out_dir / name).unlink()
    meta = {"wind_stress_Pa": stress_pa, "deck": "inputs/granularisation/wind.lmp", "variables": variables,
            "mpi_tasks": mpi_tasks}
    lammps_run.write_atomically(out_dir / "run.json", json.dumps(meta, indent=2))
    return meta
