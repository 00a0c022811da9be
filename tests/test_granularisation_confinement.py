"""The confinement sweep (floerheo/granularisation/confinement.py, inputs/granularisation/biaxial.lmp)."""

import re

import numpy as np
import pandas as pd
from numpy.testing import assert_allclose

from floerheo.granularisation import confinement, joints, pack

LAW = joints.JointLaw(5e3, 5e3 / 2.66, 2e4, 2e5, 0.6)
VARIABLES = {"h": 1.0, "rho": 920.0, "joint_k_n": LAW.k_n, "joint_k_s": LAW.k_s, "joint_sigma_t": LAW.sigma_t,
             "joint_sigma_c": LAW.sigma_c, "joint_mu": LAW.mu, "joint_zeta": 0.3, "joint_weibull_m": 0,
             "stiffness_scale": 2.0e-3, "dt": 2.0, "t_ramp": 20000.0, "sigma_max": 2.0e5, "n_series": 200}


def test_interior_leaves_out_the_edge_strips():
    p = pack.build_pack(40e3, 40e3, 4e3, np.random.default_rng(1))
    breaks = pd.DataFrame({"x": [1e3, 20e3, 39e3, 20e3], "y": [20e3, 20e3, 20e3, 39.5e3]})
    assert confinement.interior(breaks, p, 8e3).index.tolist() == [1]


def test_squeezed_pack_breaks_in_the_interior_with_the_theory_beside(tmp_path):
    p = pack.build_pack(48e3, 48e3, 4e3, np.random.default_rng(2))
    breaks = confinement.run(p, 0.1, VARIABLES, tmp_path)
    row = confinement.reduce(breaks, p, 0.1, LAW, 2.0e5 / 20000.0, 4e3, n_first=20)
    assert row["n_interior"] == 20
    assert_allclose(sum(row[f"fraction_{m}"] for m in joints.MODES.values()), 1.0)
    assert row["theory_mode"] == "shear"
    assert_allclose(row["sigma_2_theory_Pa"], joints.homogeneous_failure_stress(0.1, LAW)[0])
    # the first interior joint breaks once the load has grown, and below the peak load
    assert 0 < row["sigma_2_first_interior_Pa"] < 2.0e5


def test_confining_stress_on_the_sides_strengthens_a_platen_test(tmp_path):
    """uniaxial.lmp with sigma_lateral: the side strips are pushed in (the pack narrows while the
    traction is ramped in) and the peak platen stress grows with the confining stress, as any
    frictional envelope has it; free sides are the default."""
    p = pack.build_pack(48e3, 24e3, 4e3, np.random.default_rng(3))
    platens = {**VARIABLES, "v_platen": 0.01, "t_ramp": 20000.0, "n_series": 100}
    peaks, series = {}, {}
    for sigma_1 in (0.0, 4000.0):
        out = tmp_path / f"sigma1_{sigma_1:g}"
        confinement.run_platens(p, {**platens, "sigma_lateral": sigma_1, "t_confine": 2000.0}, out)
        series[sigma_1] = pd.read_csv(out / "series.txt", sep=" ")
        peaks[sigma_1] = -series[sigma_1]["sigma_2"].min()
    assert peaks[4000.0] > peaks[0.0] + 4000.0    # a friction angle above zero: slope N > 1
    confined = series[4000.0].set_index("time")["width_y"]
    assert confined.loc[2000.0] < confined.loc[0.0]
    # the side strips share sigma_1 h L, L the length between the platens, pushed towards each other
    line = next(t for t in (tmp_path / "sigma1_4000" / "log.lammps").read_text().splitlines()
                if t.startswith("side traction at the end:"))
    bottom, top = (float(w) for w in re.findall(r"(-?[0-9.eE+]+) N", line))
    length = p.width_m - 2 * 4000.0    # the deck's strip_m
    assert_allclose([bottom, top], [4000.0 * VARIABLES["h"] * length, -4000.0 * VARIABLES["h"] * length], rtol=1e-9)
    log = (tmp_path / "sigma1_0" / "log.lammps").read_text()
    assert "confine_bottom" not in log    # no side traction fix without a confining stress
