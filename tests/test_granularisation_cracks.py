"""Crack-angle reduction (floerheo/granularisation/cracks.py) and the conjugate angle."""

import math

import numpy as np
import pandas as pd
import pytest
from numpy.testing import assert_allclose

from floerheo.granularisation import cracks, joints, pack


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


@pytest.mark.parametrize("theta", [29.5, 40.0])
def test_crack_lines_find_conjugate_faults_through_a_random_pack(theta):
    """Six straight faults at +-theta (cracks.synthetic_faults: the joints they cross) across a
    25-floe-wide Poisson-disc pack: the crack lines peak within 4 deg of +-theta (a fault crosses ~25 joints whose points zigzag by half a
    floe about it, ~2 deg of angle over its 16 km fitting radius, plus the crossings)."""
    p = pack.build_pack(100e3, 100e3, 4000.0, np.random.default_rng(2))
    faults = cracks.synthetic_faults(p, [(x, 50e3, s * theta, 200e3) for x in (10e3, 50e3, 90e3) for s in (1, -1)])
    lines = cracks.line_angles(faults, 4 * 4000.0, 0.75 * 4000.0)
    assert np.isfinite(lines["line_deg"]).mean() > 0.8    # most breaks lie on a straight run
    m = cracks.modes_deg(lines["line_deg"].to_numpy(), 5.0)
    assert m["bimodal"]
    assert_allclose([m["mode_pos_deg"], m["mode_neg_deg"]], [theta, -theta], atol=4.0)


def test_joint_angles_of_conjugate_faults_blur_into_one_peak():
    """The same faults at +-29.5 deg read joint by joint: a fault crosses joints of every
    orientation, so the two lines' segments add up to one broad peak about the axis."""
    p = pack.build_pack(100e3, 100e3, 4000.0, np.random.default_rng(2))
    faults = cracks.synthetic_faults(p, [(x, 50e3, s * 29.5, 200e3) for x in (10e3, 50e3, 90e3) for s in (1, -1)])
    m = cracks.modes_deg(cracks.crack_angles_deg(faults, 0.0), 5.0)
    assert not m["bimodal"] and m["dip_ratio"] > 0.9


def test_crack_lines_leave_out_compact_clusters_and_short_runs():
    # a ring of breaks around one floe: connected, but not a line
    ring = pd.DataFrame({"x": 3000 * np.cos(np.linspace(0, 2 * np.pi, 8, endpoint=False)),
                         "y": 3000 * np.sin(np.linspace(0, 2 * np.pi, 8, endpoint=False)),
                         "psi_deg": 0.0, "id_i": 1, "id_j": np.arange(2, 10)})
    assert np.isnan(cracks.line_angles(ring, 16e3, 1000.0)["line_deg"]).all()
    # four collinear breaks, fewer than min_breaks = 5
    short = pd.DataFrame({"x": [0.0, 4e3, 8e3, 12e3], "y": 0.0, "psi_deg": 90.0, "id_i": [1, 2, 3, 4],
                          "id_j": [2, 3, 4, 5]})
    assert np.isnan(cracks.line_angles(short, 16e3, 3e3)["line_deg"]).all()
    # five collinear breaks connected floe to floe, at 30 deg
    t = np.arange(5) * 4e3
    five = pd.DataFrame({"x": t * math.cos(math.radians(30)), "y": t * math.sin(math.radians(30)), "psi_deg": 0.0,
                         "id_i": [1, 2, 3, 4, 5], "id_j": [2, 3, 4, 5, 6]})
    assert_allclose(cracks.line_angles(five, 16e3, 3e3)["line_deg"], 30.0, atol=1e-9)
    # the same five breaks without shared floes are not one crack
    apart = five.assign(id_i=[1, 3, 5, 7, 9], id_j=[2, 4, 6, 8, 10])
    assert np.isnan(cracks.line_angles(apart, 16e3, 3e3)["line_deg"]).all()


def test_network_failure_angle_from_the_joint_kinematics():
    """Joints of every orientation under the affine strain of uniaxial compression, their
    opening and slip from joints.displacements (the plugin's kinematics): the orientation that
    first reaches the Coulomb envelope is network_failure's, and for k_s = k_n it is theta."""
    for ks_over_kn, expected in ((1.0, math.degrees(joints.conjugate_angle_rad(0.6))), (1 / 2.66, None)):
        law = joints.JointLaw(5e3, 5e3 * ks_over_kn, 2e4, 1e9, 0.6)
        nu = joints.network_poisson_ratio(ks_over_kn)
        alpha = np.radians(np.linspace(0.0, 90.0, 18001))    # joint normal from the compressive axis x
        r0, strain = 4000.0, 1e-6
        exx, eyy = -strain, nu * strain
        x2, y2 = r0 * np.cos(alpha) * (1 + exx), r0 * np.sin(alpha) * (1 + eyy)
        dn, ds = joints.displacements(0.0, 0.0, 0.0, x2, y2, 0.0, 2000.0, 2000.0, (r0, alpha, 0.0, 0.0))
        # the strain that breaks each joint (linear in it): mu sigma_t over the Coulomb function
        f = law.k_s * np.abs(ds) + law.mu * law.k_n * dn
        crack = 90.0 - np.degrees(alpha[np.argmax(f)])
        angle, _ = joints.network_failure(ks_over_kn, 0.6)
        assert_allclose(crack, angle, atol=0.02)
        if expected is not None:
            assert_allclose(angle, expected, atol=1e-3)
    assert_allclose(joints.network_failure(1 / 2.66, 0.6)[0], 16.04, atol=0.02)
    # the closed form tan(2 theta_net) = k_s / (mu k_n), whatever the confinement
    for ks_over_kn, mu, r in ((0.2, 0.6, 0.0), (0.5, 0.8, 0.2), (1.5, 0.4, 0.1)):
        assert_allclose(joints.network_failure(ks_over_kn, mu, r)[0],
                        0.5 * np.degrees(np.arctan(ks_over_kn / mu)), atol=0.01)
    assert joints.network_poisson_ratio(1.0) == 0.0


def test_lineation_finds_two_fault_sets_and_not_diffuse_damage():
    """Six straight faults at +-29.5 deg through a 25-floe-wide Poisson-disc pack: the lineation
    peaks within 3 deg of +-theta (one strip of 4 km over a ~100 km fault is ~2 deg) and both stand
    out of the random-draw level; as many joints drawn at random (diffuse damage) do not."""
    p = pack.build_pack(100e3, 100e3, 4000.0, np.random.default_rng(2))
    joints_xy = pack.joint_points_m(p)
    faults = cracks.synthetic_faults(p, [(x, 50e3, s * 29.5, 200e3) for x in (10e3, 50e3, 90e3) for s in (1, -1)])
    null = cracks.lineation_null(joints_xy, len(faults), 4000.0, np.random.default_rng(0))
    m = cracks.lineation_modes(cracks.lineation(faults[["x", "y"]].to_numpy(), joints_xy, 4000.0), null)
    assert m["lineation_two_sets"]
    assert_allclose([m["lineation_pos_deg"], m["lineation_neg_deg"]], [29.5, -29.5], atol=3.0)
    diffuse = joints_xy[np.random.default_rng(7).choice(len(joints_xy), len(faults), replace=False)]
    assert not cracks.lineation_modes(cracks.lineation(diffuse, joints_xy, 4000.0), null)["lineation_two_sets"]
