"""Numerical stability checks fast enough for every run (long ones: bench/stability)."""

import re

import numpy as np
from numpy.testing import assert_allclose


from .conftest import DECKS, run_lmp

NUMBER = re.compile(r"^[-+0-9.eE]+$")


def _thermo(log, n_columns):
    """Rows of the deck's last thermo block (the set-up's own run 0 blocks come before it)."""
    lines = log.splitlines()
    start = max(k for k, line in enumerate(lines) if line.split()[:1] == ["Step"])
    rows = [line.split() for line in lines[start + 1:]]
    return np.array([[float(p) for p in r] for r in rows if len(r) == n_columns and all(NUMBER.match(p) for p in r)])


def _local_column(path):
    """{step: first column} of a dump local."""
    out = {}
    lines = open(path).read().splitlines()
    k = 0
    while k < len(lines):
        step, n = int(lines[k + 1]), int(lines[k + 3])
        out[step] = np.array([float(v.split()[0]) for v in lines[k + 9:k + 9 + n]])
        k += 9 + n
    return out


def test_frictionless_undamped_disc_gas_conserves_energy_over_1e5_steps(tmp_path):
    scale, diameter = 1e-2, 4.0
    log = run_lmp(DECKS / "disc_gas.lmp", tmp_path, {"e_n": 1.0, "mu_g": 0.0, "x_gamma_t": 0.0,
                                                    "stiffness_scale": scale, "dt_safety": 0.02,
                                                    "diameter": diameter})
    th = _thermo(log, 3)
    steps, ke, rot = th[:, 0], th[:, 1], th[:, 2]
    assert steps[-1] == 100000
    k_n = scale * 5e9 * 0.5
    dist = _local_column(tmp_path / "contacts.dump")
    spring = np.array([0.5 * k_n * np.sum((diameter - dist.get(int(s), np.array([]))) ** 2) for s in steps])
    assert sum(len(v) for v in dist.values()) > 20  # the gas collides
    energy = ke + spring
    # Velocity Verlet on linear springs: bounded error, no secular drift.
    excursion = np.abs(energy - energy[0]).max() / energy[0]
    print(f"energy excursion {excursion:.2e}, drift {abs(energy[-10:].mean() - energy[:10].mean()) / energy[0]:.2e}")
    drift = abs(energy[-10:].mean() - energy[:10].mean()) / energy[0]
    assert excursion < 1e-3, f"relative energy excursion {excursion:.2e}"
    assert drift < 2e-4, f"relative energy drift {drift:.2e}"
    assert_allclose(rot, 0.0, atol=1e-12 * energy[0])  # frictionless: no spin is ever produced
