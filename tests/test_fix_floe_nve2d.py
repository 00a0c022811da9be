"""fix floe/nve2d (lmp_plugins/fix_floe_nve2d.cpp): the in-plane integrator of the shear cell
against fix nve/sphere disc, whose update it repeats with per-floe factors set once per
neighbour build."""

import numpy as np
import pytest
from numpy.testing import assert_array_equal

from floerheo.dumps import column, read_custom_dump

from .conftest import DECKS, lmp_refusal, run_lmp

STATE = ("x", "y", "vx", "vy", "omegaz", "fx", "fy", "tqz")


def _gas(tmp_path, integrator: str, mpi_tasks: int = 1) -> dict:
    run_dir = tmp_path / f"{integrator.replace('/', '_').replace(' ', '_')}_{mpi_tasks}"
    run_dir.mkdir()
    log = run_lmp(DECKS / "nve2d_gas.lmp", run_dir, {"integrator": integrator, "contact_pair": "floe2d", "e_n": 0.5,
                                               "mu_g": 0.5, "x_gamma_t": 0.5}, mpi_tasks=mpi_tasks)
    frame = read_custom_dump(run_dir / "state.dump")
    blocks = [b.split("Loop time")[0].split("\n")[1:] for b in log.split("KinEng")[1:]]
    ke = [float(row.split()[1]) for rows in blocks for row in rows if len(row.split()) == 2]
    return {"ke_J": ke, **{name: column(frame, name)[1][-1] for name in ("id",) + STATE}}


@pytest.mark.parametrize("mpi_tasks", [1, 2])
def test_same_trajectory_to_the_bit_as_nve_sphere_disc(tmp_path, mpi_tasks):
    """A frictional, damped, polydisperse gas sorted every 50 steps, its time step halved
    half-way: every floe's position, velocity, spin, force and torque after 4000 steps
    equal nve/sphere disc's exactly (the same arithmetic, factors hoisted), on 1 and 2 ranks."""
    new, ref = _gas(tmp_path, "floe/nve2d", mpi_tasks), _gas(tmp_path, "nve/sphere disc", mpi_tasks)
    assert_array_equal(new["id"], ref["id"])
    for name in STATE:
        assert_array_equal(new[name], ref[name], err_msg=name)
    # Not the equality of a gas at rest: it moves, spins and collides (the damped, frictional
    # contacts take most of its kinetic energy) [m/s, rad/s, J].
    assert np.abs(new["omegaz"]).max() > 0.1 and np.abs(new["vx"]).max() > 0.1
    assert new["ke_J"][-1] < 0.5 * new["ke_J"][0]


def test_refused_outside_2d(tmp_path):
    log = lmp_refusal(tmp_path, "units si\natom_style sphere\ndimension 3\nregion b block 0 1 0 1 0 1\n"
                                "create_box 1 b\nfix f all floe/nve2d\n")
    assert "fix floe/nve2d needs dimension 2" in log


def test_refused_with_a_dynamic_group_or_respa(tmp_path):
    """Its floe list is made once per neighbour build: a dynamic group would go stale between
    builds, and r-RESPA's inner levels would bypass the integrator's half steps."""
    box = ("units si\natom_style sphere\ndimension 2\nboundary p p p\nregion b block 0 1 0 1 -1 1\n"
           "create_box 1 b\n")
    assert "fix floe/nve2d needs a static group" in lmp_refusal(
        tmp_path, box + "group d dynamic all region b\nfix f d floe/nve2d\n")
    assert "fix floe/nve2d supports run_style verlet only" in lmp_refusal(
        tmp_path, box + "create_atoms 1 single 0.5 0.5 0.0\nrun_style respa 2 2\nfix f all floe/nve2d\nrun 0\n")
