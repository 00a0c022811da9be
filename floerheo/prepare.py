"""Floe sets and prepared packs: the 'floes' and 'prepare' stages.

floes:   FSD sample (fsd.py) placed at random without overlap (packing.py)
         -> floes.csv (id, x_m, y_m, r_m) + fsd.json (N_g, d_min, d_max, span, d_a ...)
prepare: LAMMPS compresses the pack to its final concentration without friction, relaxes it,
         switches the floes' friction on and relaxes it again, and relaxes it last at the run's
         contact stiffness where it was prepared at a softer one (inputs/prepare.lmp)
         -> prepared.data + log.lammps
"""

from __future__ import annotations

import json
import time
from pathlib import Path

import numpy as np
import pandas as pd

from . import contact, fsd, lammps_data, packing
from .lammps_run import INPUTS_DIR, run_deck, write_atomically


def place_floe_set(cfg: dict, alpha: float, beta_m: float) -> tuple[fsd.FSDSummary, packing.Packing]:
    """The floe set of (alpha, beta) drawn from the config's FSD and placed at random at the
    initial concentration: what the 'floes' stage writes (the same seed, the same floes)."""
    radii, summary = fsd.floe_set_radii(cfg, alpha, beta_m)
    rng = np.random.default_rng([cfg["fsd"]["seed"], 7, int(round(alpha * 1000)), int(round(beta_m * 1000))])
    return summary, packing.place_floes(radii, cfg["preparation"]["concentration_initial"], rng)


def write_floe_set(cfg: dict, alpha: float, beta_m: float, floes_csv: str | Path, fsd_json: str | Path) -> dict:
    t0 = time.perf_counter()
    summary, pack = place_floe_set(cfg, alpha, beta_m)
    info = summary.as_dict()
    info.update(
        box_side_initial_m=pack.box_side_m,
        concentration_initial=pack.concentration,
        placement_dilations=pack.dilations,
        box_side_final_m=float(np.sqrt(summary.total_area_m2 / cfg["preparation"]["concentration_final"])),
        placement_time_s=time.perf_counter() - t0,
    )
    frame = pd.DataFrame({"id": np.arange(1, pack.r_m.size + 1), "x_m": pack.x_m, "y_m": pack.y_m, "r_m": pack.r_m})
    write_atomically(floes_csv, frame.to_csv(index=False, float_format="%.10g"))
    write_atomically(fsd_json, json.dumps(info, indent=2))
    return info


def prepare_variables(cfg: dict, radii_m, box_side_final_m: float) -> dict:
    prep = cfg["preparation"]
    return {
        **contact.material_variables(cfg),
        # Compressed and relaxed at the preparation's contact, relaxed last at the run's.
        "stiffness_scale": contact.preparation_stiffness_scale(cfg),
        "final_stiffness_scale": contact.stiffness_scale(cfg),
        **contact.neighbor_variables(cfg, radii_m),
        "L_final": box_side_final_m,
        "compress_time": prep["compress_time_s"],
        "compression_friction": prep["compression_friction"],
        "relax_height": int(prep["relax_height"]),
        "relax_chunk": prep["relax_chunk_s"],
        "relax_max_chunks": prep["relax_max_chunks"],
        "speed_tol": prep["relax_speed_tol_m_s"],
        "pressure_tol": prep["relax_pressure_tol"] * min(cfg["sweep"]["pressure_Pa"]),
        "pressure": min(cfg["sweep"]["pressure_Pa"]),  # the guard's speed and overlap scales
    }


def prepare_pack(cfg: dict, floes_csv: str | Path, fsd_json: str | Path, data_out: str | Path,
                 log_path: str | Path, mpi_tasks: int = 1, mpi: str = "mpiexec") -> None:
    floes = pd.read_csv(floes_csv)
    info = json.loads(Path(fsd_json).read_text())
    scratch_data = Path(log_path).with_name(".floes.data")
    lammps_data.write_floes_data(scratch_data, floes.x_m, floes.y_m, floes.r_m, info["box_side_initial_m"],
                                 cfg["floe"]["density_kg_m3"])
    try:
        run_deck(INPUTS_DIR / "prepare.lmp", {**prepare_variables(cfg, floes.r_m, info["box_side_final_m"]),
                                              "data_in": "floes.data", "data_out": "prepared.data"},
                 outputs={"prepared.data": data_out}, log_path=log_path,
                 inputs={"floes.data": scratch_data}, mpi_tasks=mpi_tasks, mpi=mpi)
    finally:
        scratch_data.unlink(missing_ok=True)
