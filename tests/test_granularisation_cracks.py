"""Crack-angle reduction (floerheo/granularisation/cracks.py) and the conjugate angle."""

import math

import numpy as np
import pandas as pd
from numpy.testing import assert_allclose

from floerheo.granularisation import cracks, joints


def test_conjugate_angle_and_critical_confinement_of_the_spec():
    theta = joints.conjugate_angle_rad(0.6)
    assert_allclose(math.tan(2 * theta), 1 / 0.6, rtol=1e-12)
    assert_allclose(math.degrees(theta), 29.518, atol=1e-3)
    assert_allclose(joints.critical_confinement(0.6), 0.32, atol=0.005)
    # R_c is the confinement at which the Mohr circle of sigma_1 = R sigma_2 touches mu's line
    # through the origin: (1 - R) / (1 + R) = sin(atan mu)
    r = joints.critical_confinement(0.6)
    assert_allclose((1 - r) / (1 + r), math.sin(math.atan(0.6)), rtol=1e-12)


def test_principal_axes_of_a_rotated_uniaxial_compression():
    a = math.radians(30.0)
    p = 5.0 * np.array([[math.cos(a) ** 2, math.sin(a) * math.cos(a)], [math.sin(a) * math.cos(a), math.sin(a) ** 2]])
    p += 1.0 * np.eye(2)
    axis, major, minor = cracks.principal_axes(p[0, 0], p[1, 1], p[0, 1])
    assert_allclose(cracks.fold_deg(axis), 30.0, atol=1e-9)
    assert_allclose([major, minor], [6.0, 1.0], rtol=1e-12)
    assert_allclose(cracks.confinement_ratio(p[0, 0], p[1, 1], p[0, 1]), 1 / 6, rtol=1e-12)


def test_crack_of_a_joint_runs_across_its_normal():
    breaks = pd.DataFrame({"psi_deg": [0.0, 90.0, 150.0, -60.0]})
    # normal along the compressive axis (x): the crack is across it, at -90
    assert_allclose(cracks.crack_angles_deg(breaks, 0.0), [-90.0, 0.0, 60.0, 30.0])
    assert_allclose(cracks.crack_angles_deg(breaks, 180.0), [-90.0, 0.0, 60.0, 30.0])


def test_modes_find_two_conjugate_peaks_with_their_errors():
    rng = np.random.default_rng(2)
    angles = np.concatenate([rng.normal(29.5, 8.0, 400), rng.normal(-29.5, 8.0, 400), rng.uniform(-90, 90, 200)])
    m = cracks.modes_deg(cracks.fold_deg(angles), 5.0, rng)
    assert abs(m["mode_pos_deg"] - 29.5) < 3 * m["mode_pos_se_deg"] + 0.25
    assert abs(m["mode_neg_deg"] + 29.5) < 3 * m["mode_neg_se_deg"] + 0.25
    assert 0.3 < m["mode_pos_se_deg"] < 3.0    # ~ spread / sqrt(n), not zero
