"""The shear modes, one object each: what a mode's run writes, which config knobs it
reads, how it runs and how it reduces. The workflow asks the mode of a config
(``of(cfg)``) and never branches on ``shear_mode`` itself.

    wall          the published stress-controlled cell, theta stepped inside the run
                  (inputs/shear_wall.lmp; floerheo/shear.py runs it, floerheo/reduce.py reduces it)
    lees_edwards  the periodic cell at imposed rates, target I stepped inside the run
                  (inputs/shear_lees_edwards.lmp; floerheo/lees_edwards.py)

The rows of steps.csv are built here once for both modes (``steps_table``): the run
group, the floe set, the numerics and the protocol (spin-up, window, FSD seed) in
front of the mode's own reduction.
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path
from typing import Callable

import numpy as np
import pandas as pd

from . import config, contact, fsd, lees_edwards, reduce, shear
from .lammps_run import INPUTS_DIR


@dataclass(frozen=True)
class ShearMode:
    name: str
    deck: str  # file name in INPUTS_DIR
    # Config knobs the run and the reduction of this mode read, besides the shared
    # sections (floe, numerics, ocean, reduce): "section" or "section.key".
    config_keys: tuple[str, ...]
    output_names: Callable[[dict], list[str]]  # files one run writes (names in its folder)
    run_modules: tuple[str, ...]  # floerheo modules that run it (besides this one)
    reduce_modules: tuple[str, ...]  # and that reduce it
    _run: Callable
    _reduce: Callable
    # Per step of a reduced run: the configured spin-up and averaging window [s].
    _protocol_s: Callable[[dict, config.RunGroup, dict, pd.DataFrame], tuple]

    @property
    def deck_path(self) -> Path:
        return INPUTS_DIR / self.deck

    def run(self, cfg: dict, group: config.RunGroup, floes_csv, fsd_json, prepared_data, out_dir, log_path,
            mpi_tasks: int = 1, mpi: str = "mpiexec", checkpoint_s: float | None = None,
            driver: str | None = None) -> None:
        """One LAMMPS run of the group; its outputs appear in ``out_dir`` only when complete.
        ``checkpoint_s``: wall time between restarts, ``driver``: lmp or mpi4py, of a mode that
        has them (wall)."""
        self._run(cfg, group, floes_csv, fsd_json, prepared_data, out_dir, log_path, mpi_tasks, mpi, checkpoint_s,
                  driver)

    def reduce(self, shear_dir, fsd_info: dict, cfg: dict, group: config.RunGroup) -> tuple[pd.DataFrame, pd.DataFrame]:
        """The mode's rows (one per step) and velocity profiles of one run."""
        return self._reduce(shear_dir, fsd_info, cfg, group)


def _wall_run(cfg, group, floes_csv, fsd_json, prepared_data, out_dir, log_path, mpi_tasks, mpi, checkpoint_s,
              driver):
    shear.run_shear(cfg, group, floes_csv, prepared_data, out_dir, log_path, mpi_tasks, mpi, checkpoint_s, driver)


def _lees_edwards_run(cfg, group, floes_csv, fsd_json, prepared_data, out_dir, log_path, mpi_tasks, mpi,
                      checkpoint_s, driver):
    # Checkpointed at the end of each rate only, started by lmp.
    lees_edwards.run_shear(cfg, group, floes_csv, fsd_json, prepared_data, out_dir, log_path, mpi_tasks, mpi)


def _wall_reduce(shear_dir, fsd_info, cfg, group):
    # Version B's drag enters the momentum balance of the steady-state test.
    return reduce.reduce_run(shear_dir, fsd_info, cfg, version=group.version)


def _lees_edwards_reduce(shear_dir, fsd_info, cfg, group):
    return lees_edwards.reduce_run(shear_dir, fsd_info, cfg)


def _wall_protocol_s(cfg: dict, group, fsd_info: dict, steps: pd.DataFrame):
    n = len(steps)
    return np.full(n, float(cfg["shear"]["spinup_s"])), np.full(n, float(cfg["shear"]["window_s"]))


def _lees_edwards_protocol_s(cfg: dict, group, fsd_info: dict, steps: pd.DataFrame):
    # The window is a strain: window_strain / gamma_dot at each rate (the profiles carry their
    # rate as well); spin-up and window also last at least spinup_feedback_times and
    # window_feedback_times loop times.
    gamma_dot = steps.gamma_dot_per_s.to_numpy(dtype=float)
    d, _ = fsd.inertial_length_m(fsd_info, cfg["reduce"]["inertial_length"])
    tau_p = lees_edwards.pressure_time_s(cfg, group.pressure_Pa, d)
    return lees_edwards.spinup_s(cfg, gamma_dot, tau_p), lees_edwards.window_s(cfg, gamma_dot, tau_p)


WALL = ShearMode(
    name="wall", deck="shear_wall.lmp",
    # The deck sums the in-situ velocity moments in the reduction's profile bins.
    config_keys=("shear", "stats", "output", "reduce.profile_bins"),
    output_names=shear.output_names, run_modules=("shear",), reduce_modules=("reduce",),
    _run=_wall_run, _reduce=_wall_reduce, _protocol_s=_wall_protocol_s)

LEES_EDWARDS = ShearMode(
    name="lees_edwards", deck="shear_lees_edwards.lmp",
    # The imposed rates follow from the target I with the reduction's inertial length.
    config_keys=("lees_edwards", "output", "reduce.inertial_length"),
    output_names=lees_edwards.output_names, run_modules=("lees_edwards",), reduce_modules=("lees_edwards",),
    _run=_lees_edwards_run, _reduce=_lees_edwards_reduce,
    _protocol_s=_lees_edwards_protocol_s)

MODES = {mode.name: mode for mode in (WALL, LEES_EDWARDS)}


def of(cfg: dict) -> ShearMode:
    """The shear mode of a validated config that runs one (config.for_mode gives that view
    of a config running several)."""
    if not isinstance(cfg["shear_mode"], str):
        raise ValueError(f"shear_mode = {cfg['shear_mode']!r} names several modes: take one with config.for_mode")
    return MODES[cfg["shear_mode"]]


def steps_table(cfg: dict, group: config.RunGroup, fsd_info: dict, steps: pd.DataFrame) -> pd.DataFrame:
    """steps.csv (and profiles.csv) of one run group: the columns every row carries in
    front of the mode's reduction ``steps``. A column the reduction writes itself is kept."""
    spinup_s, window_s = of(cfg)._protocol_s(cfg, group, fsd_info, steps)
    meta = {
        "shear_mode": cfg["shear_mode"], "alpha": group.alpha, "beta": group.beta_m,
        "pressure_target_Pa": group.pressure_Pa, "version": group.version,
        "n_floes": fsd_info["n_floes"],
        "d_a_closed_form_m": fsd_info["d_a_closed_form_m"], "d_a_truncated_m": fsd_info.get("d_a_truncated_m"),
        "d_a_sample_m": fsd_info["d_a_sample_m"],
        "size_span": fsd_info["size_span"],
        "stiffness_scale": contact.stiffness_scale(cfg, group.pressure_Pa),
        "stiffness_number": contact.stiffness_number(cfg, group.pressure_Pa),
        "dt_safety": cfg["numerics"]["dt_safety"],
        # The protocol of each step: configured spin-up and averaging window [s] (the
        # measured window is window_s), and the seed of the floe set's FSD sample.
        "spinup_s": spinup_s, "window_configured_s": window_s, "fsd_seed": cfg["fsd"]["seed"],
    }
    out = steps.copy()
    for k, (name, value) in enumerate((n, v) for n, v in meta.items() if n not in steps.columns):
        out.insert(k, name, value)
    return out


def reduce_group(cfg: dict, group: config.RunGroup, shear_dir, fsd_json) -> tuple[pd.DataFrame, pd.DataFrame]:
    """steps.csv and profiles.csv rows of one run group."""
    info = json.loads(Path(fsd_json).read_text())
    steps, profiles = of(cfg).reduce(shear_dir, info, cfg, group)
    return steps_table(cfg, group, info, steps), steps_table(cfg, group, info, profiles)
