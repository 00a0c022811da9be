"""fix floe/plate (lmp_plugins/fix_floe_plate.cpp): the shear cell's top plate against fix
rigid single with the same constraints (translation in the plane, no spin)."""

import numpy as np
import pandas as pd
import pytest
from numpy.testing import assert_allclose

from floerheo import config, dumps, lammps_run, shear

from .conftest import lmp_refusal
from .test_pair_floe2d import _raw


def _shear(tmp_path, cfg, pack, lammps_fixes: int, version: str, mpi_tasks: int = 1,
           plate_addforce: int = 0, n_theta: int = 1) -> tuple[pd.DataFrame, str]:
    radii = pd.read_csv(pack / "floes.csv").r_m
    variables = shear.shear_variables(cfg, config.RunGroup(1.5, 10.0, 6000.0, version), radii)
    variables.update(theta_start=20.0, n_theta=n_theta, spinup_time=4.0, window_time=6.0, dump_contacts=0, dump_frames=0,
                     timeseries_per_window=40, lammps_fixes=lammps_fixes, plate_addforce=plate_addforce,
                     data_in="prepared.data")
    out = tmp_path / f"fixes{lammps_fixes}_{version}_{mpi_tasks}_addforce{plate_addforce}"
    out.mkdir()
    run = lammps_run.run_deck(lammps_run.INPUTS_DIR / "shear_wall.lmp", variables,
                              {"timeseries.txt": out / "timeseries.txt"}, out / "log.lammps",
                              inputs={"prepared.data": pack / "prepared.data"}, mpi_tasks=mpi_tasks)
    return dumps.read_timeseries(out / "timeseries.txt"), run.log_text


@pytest.mark.parametrize("mpi_tasks", [1, 2])
def test_plate_moves_as_fix_rigid_single(tmp_path, test_cfg, prepared_pack, mpi_tasks):
    """Version B (drag on the plate too): the plate's velocity V_top and the cell height L_x2
    follow fix rigid's to 1e-6 for the first ~4000 steps, the layer's kinetic energy and
    stress alike; the lean cell runs floe/plate and floe/nve2d, the reference rigid and
    nve/sphere; on 1 and 2 ranks (the plate's force and momentum summed over the ranks). Not to the bit: fix rigid places each floe at x_cm + its offset, the plate
    moves it by dt V, and the last-digit difference of a position (1e-16 of ~100 m) loads a
    contact of k_n = E h by ~1e-8 of its force; the two then part as any two round-offs of a
    dense flow do (a half step or a mass wrong would differ by 1e-3 and more)."""
    cfg = config.validate({**_raw(test_cfg), "numerics": {**_raw(test_cfg)["numerics"], "contact_pair": "floe2d"}})
    lean, lean_log = _shear(tmp_path, cfg, prepared_pack, 0, "B", mpi_tasks)
    ref, ref_log = _shear(tmp_path, cfg, prepared_pack, 1, "B", mpi_tasks)
    fixes = {log: [line.split()[3] for line in text.splitlines() if line.startswith("fix ")]
             for log, text in (("lean", lean_log), ("ref", ref_log))}
    assert {"floe/plate", "floe/nve2d"} <= set(fixes["lean"]) and "rigid" not in fixes["lean"]
    assert {"rigid", "nve/sphere"} <= set(fixes["ref"])
    early = lean.step.to_numpy() <= 4000
    assert early.sum() >= 10 and np.abs(ref.v_top_m_s[early]).max() > 1e-2    # the plate moves [m/s]
    for column in ("v_top_m_s", "v_top_y_m_s", "L_x2_m", "ke_middle_J", "S_xy_Nm"):
        assert_allclose(lean[column][early], ref[column][early], rtol=1e-6, atol=1e-6 * np.abs(ref[column]).max(),
                        err_msg=column)


@pytest.mark.parametrize("mpi_tasks", [1, 2])
def test_plate_force_is_fix_addforce_to_the_bit(tmp_path, test_cfg, prepared_pack, mpi_tasks):
    """The top force added by floe/plate itself (force FX FY, set per theta step by fix_modify)
    against fix addforce with the same numbers on the top floes (-var plate_addforce 1), version B
    (the drag adds to the plate floes' forces too): the same additions in the same order, so the
    time series are equal to the bit over two theta steps (a force left at the first step's
    value shows from the second step on, one added twice from the first sample), on 1 and 2
    ranks (the plate's floes on both)."""
    cfg = config.validate({**_raw(test_cfg), "numerics": {**_raw(test_cfg)["numerics"], "contact_pair": "floe2d"}})
    own, own_log = _shear(tmp_path, cfg, prepared_pack, 0, "B", mpi_tasks, n_theta=2)
    by_addforce, addforce_log = _shear(tmp_path, cfg, prepared_pack, 0, "B", mpi_tasks, plate_addforce=1, n_theta=2)
    assert "fix_modify top_body force" in own_log and "addforce" not in " ".join(
        line for line in own_log.splitlines() if line.startswith("fix "))
    assert "fix drive top addforce" in addforce_log
    assert len(own) >= 80 and own.theta_index.nunique() == 2 and np.abs(own.v_top_m_s).max() > 1e-2
    for column in ("v_top_m_s", "v_top_y_m_s", "L_x2_m", "ke_middle_J", "S_xy_Nm"):
        np.testing.assert_array_equal(own[column], by_addforce[column], err_msg=column)


def test_refused_without_floes_or_with_arguments(tmp_path):
    box = "units si\natom_style sphere\ndimension 2\nboundary p p p\nregion b block 0 1 0 1 -1 1\ncreate_box 1 b\n"
    assert "fix floe/plate: group none has no floes" in lmp_refusal(
        tmp_path, box + "group none empty\nfix f none floe/plate\nrun 0\n")
    usage = "fix floe/plate: expected fix ID group floe/plate [force FX FY]"
    assert usage in lmp_refusal(tmp_path, box + "fix f all floe/plate x\n")
    assert usage in lmp_refusal(tmp_path, box + "fix f all floe/plate force 1.0\n")
    assert "fix floe/plate: expected force FX FY" in lmp_refusal(tmp_path, box + "fix f all floe/plate push 1 2\n")
    assert "fix floe/plate: expected force FX FY" in lmp_refusal(
        tmp_path, box + "fix f all floe/plate\nfix_modify f force 1.0\n")
    # its floe list is made per neighbour build: a dynamic group, or r-RESPA's inner levels, would bypass it
    assert "fix floe/plate needs a static group" in lmp_refusal(
        tmp_path, box + "group d dynamic all region b\nfix f d floe/plate\n")
    assert "fix floe/plate supports run_style verlet only" in lmp_refusal(
        tmp_path, box + "create_atoms 1 single 0.5 0.5 0.0\nrun_style respa 2 2\nfix f all floe/plate\nrun 0\n")
