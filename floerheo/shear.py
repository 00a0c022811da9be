"""The 'shear' stage: one LAMMPS run of the stress-controlled shear cell per run group
(inputs/shear_wall.lmp), theta stepped inside the run."""

from __future__ import annotations

from pathlib import Path

import pandas as pd

from . import checkpoint, config, contact, progress, windows
from .lammps_run import INPUTS_DIR


def shear_variables(cfg: dict, group: config.RunGroup, radii_m) -> dict:
    sh, oc, out = cfg["shear"], cfg["ocean"], cfg["output"]
    thetas = config.theta_steps_deg(cfg)
    return {
        **contact.material_variables(cfg, group.pressure_Pa),
        **contact.neighbor_variables(cfg, radii_m),
        "version": group.version,
        "pressure": group.pressure_Pa,
        "theta_start": float(thetas[0]),
        "theta_step": sh["theta_step_deg"],
        "n_theta": len(thetas),
        "spinup_time": sh["spinup_s"],
        "window_time": sh["window_s"],
        "frozen_fraction": sh["frozen_fraction"],
        "top_fraction": sh["top_fraction"],
        "frames_per_window": out["frames_per_window"],
        "timeseries_per_window": out["timeseries_per_window"],
        "thermo_per_step": out["thermo_per_step"],
        "dump_frames": int(out["floe_frames"]),
        "dump_contacts": int(out["contact_frames"]),
        "profile_bins": cfg["reduce"]["profile_bins"],
        "rho_w": oc["density_kg_m3"],
        "cdw": oc["drag_coefficient"],
        "ocean_ux": oc["velocity_m_s"][0],
        "ocean_uy": oc["velocity_m_s"][1],
        **(windows.Rules.from_config(cfg).deck_variables() if stats_driven(cfg) else {}),
    }


def stats_driven(cfg: dict) -> bool:
    """Whether the theta steps' spin-ups and windows end by the statistics (floerheo/windows.py)."""
    return cfg["stats"]["mu_se_target"] is not None


def output_names(cfg: dict) -> list[str]:
    """The run's files: the time series, the cell, each theta step's in-situ records
    (floerheo/insitu.py) and, where the config asks for them, its floe and contact frames."""
    n = len(config.theta_steps_deg(cfg))
    out = cfg["output"]
    dumps = [kind for kind, wanted in (("frames", out["floe_frames"]), ("contacts", out["contact_frames"])) if wanted]
    return (["timeseries.txt", "cell.json"] + ([windows.WINDOWS_FILE] if stats_driven(cfg) else [])
            + [f"{kind}_{k}.txt" for k in range(n) for kind in ("insitu", "bins")]
            + [f"{kind}_{k}.dump" for k in range(n) for kind in dumps])


def run_shear(cfg: dict, group: config.RunGroup, floes_csv: str | Path, prepared_data: str | Path,
              out_dir: str | Path, log_path: str | Path, mpi_tasks: int = 1, mpi: str = "mpiexec",
              checkpoint_s: float | None = None, driver: str | None = None) -> None:
    """One run of the wall cell, checkpointed (floerheo/checkpoint.py) every theta step and
    every ``checkpoint_s`` seconds of wall time (default: the config's run.checkpoint_minutes);
    a rerun after a kill resumes from the newest checkpoint. ``driver``: how LAMMPS is started
    (lammps_run.DRIVERS; default: the config's run.driver)."""
    radii = pd.read_csv(floes_csv).r_m.to_numpy()
    out_dir = Path(out_dir)
    if checkpoint_s is None:
        checkpoint_s = 60.0 * cfg["run"]["checkpoint_minutes"]
    if driver is None:
        driver = cfg["run"]["driver"]
    checkpoint.run(INPUTS_DIR / "shear_wall.lmp", {**shear_variables(cfg, group, radii), "data_in": "prepared.data"},
                   outputs={name: out_dir / name for name in output_names(cfg)}, log_path=log_path,
                   inputs={"prepared.data": prepared_data}, folder=checkpoint.folder_for(out_dir),
                   checkpoint_s=checkpoint_s, mpi_tasks=mpi_tasks, mpi=mpi,
                   progress=progress.Reporter("theta step"), progress_s=progress.INTERVAL_S, driver=driver,
                   resume=windows.resume_variables if stats_driven(cfg) else None)
