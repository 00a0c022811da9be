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
    assert m["bimodal"]
    one_peak = cracks.modes_deg(cracks.fold_deg(rng.normal(0.0, 8.0, 800)), 5.0, rng)
    assert not one_peak["bimodal"]    # cracks along the axis: each half peaks at its edge


def test_homogeneous_failure_stress_diverges_at_the_critical_confinement():
    """Scanning joint orientations numerically gives the closed form, and the shear failure
    stress grows without bound as R -> R_c."""
    law = joints.JointLaw(5e3, 5e3 / 2.66, 2e4, 1e9, 0.6)
    for r in (0.0, 0.1, 0.25):
        alpha = np.linspace(0.0, np.pi / 2, 200001)
        c, s = np.cos(alpha), np.sin(alpha)
        # sigma_2 at which each orientation fails: tau = mu (sigma_t - sigma_n)
        denom = (1 - r) * s * c - law.mu * (c ** 2 + r * s ** 2)
        with np.errstate(divide="ignore"):
            need = np.where(denom > 0, law.mu * law.sigma_t / denom, np.inf)
        sigma, mode, crack = joints.homogeneous_failure_stress(r, law)
        assert mode == "shear"
        assert_allclose(sigma, need.min(), rtol=1e-8)
        assert_allclose(90.0 - np.degrees(alpha[np.argmin(need)]), crack, atol=1e-3)
    r_c = joints.critical_confinement(0.6)
    assert joints.homogeneous_failure_stress(r_c - 1e-6, law)[0] > 1e4 * law.sigma_t
    capped = joints.JointLaw(5e3, 5e3 / 2.66, 2e4, 2e5, 0.6)
    assert joints.homogeneous_failure_stress(0.3, capped)[1] == "compression"
