"""Read what the shear deck writes: floe frames (MDAnalysis), contact frames, time series.

Frames are LAMMPS custom dumps (id type radius x y z vx vy vz omegaz) read with
MDAnalysis, whose LAMMPS dump reader takes the extra columns. MDAnalysis shifts
positions so the box starts at 0; with a shrink-wrapped x2 that origin moves
between frames, so heights are measured from the frozen bottom layer instead
(see ``Frame.height_m``).
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd

CONTACT_COLUMNS = ["i", "j", "type_i", "type_j", "fn_x", "fn_y", "ft_x", "ft_y", "dx", "dy"]


@dataclass
class Frame:
    step: int
    ids: np.ndarray        # atom ids, sorted
    types: np.ndarray      # 1 frozen bottom, 2 middle, 3 rigid top
    radius_m: np.ndarray
    x_m: np.ndarray        # x1, wrapped into [0, L_x1)
    y_m: np.ndarray        # x2 in MDAnalysis' shifted frame
    vx_m_s: np.ndarray
    vy_m_s: np.ndarray
    omega_rad_s: np.ndarray

    def height_m(self, mass_kg: np.ndarray, bottom_anchor_m: float) -> np.ndarray:
        """x2 above the frozen line. ``bottom_anchor_m`` is the height of the frozen
        floes' centre of mass above that line (constant: they never move)."""
        bottom = self.types == 1
        ycm_bottom = np.average(self.y_m[bottom], weights=mass_kg[bottom])
        return self.y_m - (ycm_bottom - bottom_anchor_m)


def read_frames(path: str | Path) -> list[Frame]:
    import MDAnalysis as mda

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # missing masses/elements: irrelevant for floes
        u = mda.Universe(str(path), format="LAMMPSDUMP", topology_format="LAMMPSDUMP",
                         additional_columns=["radius", "omegaz"], dt=1.0)
    order = np.argsort(u.atoms.ids)
    ids = u.atoms.ids[order]
    types = u.atoms.types.astype(int)[order]
    frames = []
    for ts in u.trajectory:
        pos = ts.positions[order].astype(float)
        vel = ts.velocities[order].astype(float)
        frames.append(Frame(step=int(ts.data["step"]), ids=ids, types=types,
                            radius_m=np.asarray(ts.data["radius"], dtype=float)[order],
                            x_m=pos[:, 0], y_m=pos[:, 1], vx_m_s=vel[:, 0], vy_m_s=vel[:, 1],
                            omega_rad_s=np.asarray(ts.data["omegaz"], dtype=float)[order]))
    return frames


def read_contacts(path: str | Path) -> dict[int, np.ndarray]:
    """Contact frames of a `dump local`: {step: array (n_contacts, 10)} in CONTACT_COLUMNS order.

    Forces [N] act on floe i; (dx, dy) = x_i - x_j [m] (periodic image resolved by LAMMPS).
    """
    out: dict[int, np.ndarray] = {}
    lines = Path(path).read_text().splitlines()
    k = 0
    while k < len(lines):
        if lines[k].startswith("ITEM: TIMESTEP"):
            step = int(lines[k + 1])
            n = int(lines[k + 3])
            start = k + 9
            rows = lines[start:start + n]
            out[step] = (np.loadtxt(rows, ndmin=2) if n else np.zeros((0, len(CONTACT_COLUMNS))))
            k = start + n
        else:
            k += 1
    return out


def read_timeseries(path: str | Path) -> pd.DataFrame:
    """The deck's top-body time series (fix print): step, time_s, theta_index, phase (0 spin-up,
    1 window), theta_deg, v_top_m_s, v_top_y_m_s, L_x2_m, ke_middle_J."""
    with open(path) as fh:
        header = fh.readline().lstrip("#").split()
    return pd.read_csv(path, sep=r"\s+", comment="#", names=header)
