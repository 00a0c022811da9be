"""Write floe packs as LAMMPS data files (atom_style sphere, 2d)."""

from __future__ import annotations

from pathlib import Path

import numpy as np

# Types used by the shear decks: 1 frozen bottom, 2 sheared middle, 3 rigid top.
N_ATOM_TYPES = 3


def write_floes_data(path: str | Path, x_m, y_m, r_m, box_side_m: float, density_kg_m3: float,
                     z_half_m: float | None = None, atom_type: int = 2) -> None:
    """Write a periodic square pack of discs.

    The density column only satisfies the format: the decks reset every mass to
    the disc mass rho h pi r^2. The z extent is generous because LAMMPS bins in
    3d even for dimension 2 ("box size << cutoff" otherwise).
    """
    x, y, r = (np.asarray(a, dtype=float) for a in (x_m, y_m, r_m))
    zh = z_half_m if z_half_m is not None else max(2.0 * r.max(), 1.0)
    n = r.size
    lines = [
        "floerheo floe pack (id type diameter density x y z)",
        "",
        f"{n} atoms",
        f"{N_ATOM_TYPES} atom types",
        "",
        f"0.0 {box_side_m:.10g} xlo xhi",
        f"0.0 {box_side_m:.10g} ylo yhi",
        f"{-zh:.10g} {zh:.10g} zlo zhi",
        "",
        "Atoms # sphere",
        "",
    ]
    body = np.column_stack([np.arange(1, n + 1), np.full(n, atom_type), 2 * r, np.full(n, density_kg_m3),
                            np.mod(x, box_side_m), np.mod(y, box_side_m), np.zeros(n)])
    Path(path).write_text("\n".join(lines) + "\n" + "\n".join(
        f"{int(row[0])} {int(row[1])} {row[2]:.12g} {row[3]:.6g} {row[4]:.12g} {row[5]:.12g} 0" for row in body) + "\n")
