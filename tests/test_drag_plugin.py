"""fix floe/drag (lmp_plugins/): quadratic ice-ocean drag F = -pi r^2 rho_w C_dw |u| u."""

import subprocess

import numpy as np
import pytest
from numpy.testing import assert_allclose

from floerheo import lammps_run, plugins
from floerheo.dumps import column, read_custom_dump

from .conftest import DECKS, run_lmp

RHO_W, C_DW = 1027.0, 5.0e-3


def _lammps_has_plugin_package() -> bool:
    """Whether the wheel's LAMMPS was built with its PLUGIN package (without it, no plugin loads)."""
    text = subprocess.run([lammps_run.lmp_executable(), "-h"], capture_output=True, text=True, timeout=120).stdout
    packages = text.split("Installed packages:")[-1].split("List of individual style options")[0]
    return "PLUGIN" in packages.split()


@pytest.fixture(autouse=True, scope="module")
def drag_plugin():
    """A missing plugin is a failure (the workflow's version B needs it); a skip, explained,
    only where the installed LAMMPS cannot load any plugin."""
    if not _lammps_has_plugin_package():
        pytest.skip("the installed LAMMPS lacks its PLUGIN package, so fix floe/drag can never load "
                    "here: install the lammps wheel of envs/requirements.txt (version B runs need it)")
    if not plugins.drag_plugin_built():
        pytest.fail(f"the drag plugin is not built ({plugins.PLUGIN_DIR / 'floerheoplugin.so'} is missing): "
                    "run `make plugins`")


def _run(tmp_path, **variables):
    tmp_path.mkdir(parents=True, exist_ok=True)
    run_lmp(DECKS / "drag_floes.lmp", tmp_path, {k: v for k, v in variables.items() if k != "mpi_tasks"},
            variables.get("mpi_tasks", 1))
    frames = read_custom_dump(tmp_path / "state.dump")
    steps, vx = column(frames, "vx")
    return steps, vx, column(frames, "vy")[1], column(frames, "mass")[1], column(frames, "radius")[1]


def test_single_floe_follows_analytic_quadratic_decay(tmp_path):
    """u(t) = u0 / (1 + k u0 t), k = pi r^2 rho_w C_dw / m, to 1e-6 relative.
    LAMMPS evaluates the drag with the half-step velocity, a first-order error in dt
    (3.6e-6 at dt = 1 ms over 50 s); dt = 0.25 ms brings it below 1e-6."""
    dt = 2.5e-4
    steps, vx, vy, mass, radius = _run(tmp_path, dt=dt, n_steps=200000, n_out=4000, u0=1.0)
    u = np.hypot(vx[:, 0], vy[:, 0])
    u0 = u[0]
    k = np.pi * radius[0, 0] ** 2 * RHO_W * C_DW / mass[0, 0]
    t = steps * dt
    analytic = u0 / (1.0 + k * u0 * t)
    assert analytic[-1] < 0.7 * u0  # the floe has really slowed down
    assert_allclose(u, analytic, rtol=1e-6)


def test_same_trajectory_as_addforce_with_atom_variables(tmp_path):
    a = _run(tmp_path / "plugin", drag="plugin", n_side=3, n_steps=5000, n_out=500)
    b = _run(tmp_path / "addforce", drag="addforce", n_side=3, n_steps=5000, n_out=500)
    assert_allclose(a[1], b[1], rtol=1e-12)
    assert_allclose(a[2], b[2], rtol=1e-12, atol=1e-15)


@pytest.mark.mpi
def test_same_result_on_two_mpi_ranks(tmp_path):
    one = _run(tmp_path / "n1", n_side=4, n_steps=5000, n_out=500)
    two = _run(tmp_path / "n2", n_side=4, n_steps=5000, n_out=500, mpi_tasks=2)
    assert_allclose(one[1], two[1], rtol=1e-13)
    assert_allclose(one[2], two[2], rtol=1e-13, atol=1e-15)
