"""Read the broken-joint records that ``bond_style floe/joint ... breaks FILE`` writes.

One line per broken joint: step, time (s), joint point x, y (m), joint normal angle
psi_deg (the crack runs at psi + 90 deg), delta_n, delta_s (m), sigma_n, tau (Pa),
strength factor, mode code (floerheo.granularisation.joints.MODES), energy_J (elastic
energy the joint held when it broke) and the two floe ids. Under MPI each rank writes
FILE.<rank>; they are merged here, sorted by step and ids.
"""

from __future__ import annotations

from pathlib import Path

import pandas as pd

from .joints import MODES

COLUMNS = ["step", "time", "x", "y", "psi_deg", "delta_n", "delta_s", "sigma_n", "tau", "strength",
           "mode", "energy_J", "id_i", "id_j"]


def read_breaks(path: str | Path) -> pd.DataFrame:
    """All broken joints of a run; ``path`` is the FILE given to the bond style."""
    path = Path(path)
    files = [path] if path.exists() else sorted(path.parent.glob(path.name + ".*"))
    if not files:
        raise FileNotFoundError(f"no broken-joint records at {path} (nor {path.name}.<rank>)")
    frames = []
    for f in files:
        frame = pd.read_csv(f, sep=r"\s+")
        if list(frame.columns) != COLUMNS:
            raise ValueError(f"{f}: columns {list(frame.columns)}, expected {COLUMNS}")
        frames.append(frame)
    table = pd.concat(frames, ignore_index=True).sort_values(["step", "id_i", "id_j"], ignore_index=True)
    table["mode_name"] = table["mode"].map(MODES)
    return table
