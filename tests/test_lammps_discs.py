"""Floes are discs in LAMMPS: mass rho h pi r^2 and moment of inertia m r^2 / 2, read back."""

import numpy as np
import pytest
from numpy.testing import assert_allclose

from floerheo.dumps import column, read_custom_dump

from .conftest import DECKS, run_lmp

RHO, H = 920.0, 0.5


def _collide(tmp_path, disc):
    # Oblique, frictional collision: the tangential impulse spins the floes up.
    run_lmp(DECKS / "two_floes.lmp", tmp_path, {"r1": 3.0, "r2": 5.0, "v0": 1.0, "b": 0.5, "e_n": 0.9,
                                                "disc": disc, "dt_safety": 0.005, "n_steps": 3000})
    return read_custom_dump(tmp_path / "state.dump")


def test_disc_mass_read_back(tmp_path):
    frames = _collide(tmp_path, "yes")
    steps, mass = column(frames, "mass")
    _, radius = column(frames, "radius")
    assert_allclose(mass[0], RHO * H * np.pi * radius[0] ** 2, rtol=1e-12)


@pytest.mark.parametrize("disc,factor", [("yes", 0.5), ("no", 0.4)])
def test_moment_of_inertia_from_angular_momentum_balance(tmp_path, disc, factor):
    """An oblique frictional collision conserves total angular momentum, so the spin
    the floes pick up, sum f m r^2 omega, equals the orbital angular momentum they
    lose: that fixes the inertia factor f (0.5 for discs, 0.4 for spheres)."""
    frames = _collide(tmp_path, disc)
    _, mass = column(frames, "mass")
    _, radius = column(frames, "radius")
    _, x = column(frames, "x")
    _, y = column(frames, "y")
    _, vx = column(frames, "vx")
    _, vy = column(frames, "vy")
    _, omega = column(frames, "omegaz")
    orbital = np.sum(mass * (x * vy - y * vx), axis=1)
    spin_per_f = np.sum(mass[-1] * radius[-1] ** 2 * omega[-1])
    assert np.all(np.abs(omega[-1]) > 1e-3)  # the collision did spin the floes up
    assert_allclose(-(orbital[-1] - orbital[0]) / spin_per_f, factor, rtol=1e-6)
