"""Structure tensors of cracks and joints (floerheo/granularisation/anisotropy.py)."""

import math

import numpy as np
import pandas as pd
from numpy.testing import assert_allclose

from floerheo.granularisation import anisotropy


def test_isotropic_and_aligned_tensors():
    iso = anisotropy.tensor(np.linspace(0, np.pi, 360, endpoint=False))
    assert_allclose(iso, 0.5 * np.eye(2), atol=1e-12)
    assert_allclose(anisotropy.anisotropy(iso)[0], 0.0, atol=1e-12)
    aligned = anisotropy.tensor([math.radians(30.0)] * 5)
    value, direction = anisotropy.anisotropy(aligned)
    assert_allclose(value, 1.0)
    assert_allclose(np.mod(direction, 180.0), 30.0, atol=1e-9)


def test_fabric_loses_the_broken_directions():
    """Four floes on a square with diagonals; breaking the two x joints leaves the fabric along y
    and diagonals, and the crack tensor along y (cracks run across the broken x joints)."""
    floes = pd.DataFrame({"id": [1, 2, 3, 4], "x_m": [0.0, 1.0, 0.0, 1.0], "y_m": [0.0, 0.0, 1.0, 1.0]})
    joints = pd.DataFrame({"id_i": [1, 3, 1, 2], "id_j": [2, 4, 3, 4]})    # two along x, two along y
    breaks = pd.DataFrame({"id_i": [2, 3], "id_j": [1, 4], "time": [1.0, 2.0], "psi_deg": [0.0, 180.0]})
    table = anisotropy.series(breaks, floes, joints, [0.5, 1.5, 2.5])
    assert_allclose(table[["F_xx", "F_yy"]].to_numpy(), [[0.5, 0.5], [1 / 3, 2 / 3], [0.0, 1.0]], atol=1e-12)
    assert np.isnan(table.loc[0, "A_xx"])
    assert_allclose(table.loc[2, ["A_xx", "A_yy"]].to_numpy(dtype=float), [0.0, 1.0], atol=1e-12)


def test_relaxation_rate_of_an_exponential_approach():
    t = np.linspace(0, 1000, 50)
    k = 3e-3
    table = pd.DataFrame({"time_s": t, "A_xx": 0.8 + (0.5 - 0.8) * np.exp(-k * t)})
    table.loc[len(table)] = {"time_s": 1e6, "A_xx": 0.8}
    assert_allclose(anisotropy.relaxation_rate(table)["k_mech_per_s"], k, rtol=1e-6)
