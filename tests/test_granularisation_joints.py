"""bond_style floe/joint (lmp_plugins/) against Coulomb failure theory
(floerheo/granularisation/joints.py, spec section 2).

Two floes of radius R = 10 m, edges 0.5 m apart, are frozen together; floe 1 is held
and floe 2 is driven kinematically (fix move) along a path, so the joint's displacements
are known in closed form at every step. Each step moves the joint by at most 1e-4 of its
critical displacement, so the break lies on the envelope to 1e-4; the tests ask 1e-3.
"""

import math

import numpy as np
import pytest
from numpy.testing import assert_allclose

from floerheo import plugins
from floerheo.granularisation import joints
from floerheo.granularisation.breaks import read_breaks

from .conftest import DECKS, run_lmp

R, GAP, H, L_FACTOR, NU = 10.0, 0.5, 0.5, 0.57735, 0.33
K_N, SIGMA_T, SIGMA_C, MU = 1.0e6, 1.0e4, 1.0e5, 0.6
K_S = joints.shear_stiffness(K_N, NU)
LAW = joints.JointLaw(K_N, K_S, SIGMA_T, SIGMA_C, MU)
R0 = 2 * R + GAP
AREA = H * L_FACTOR * 2 * R      # joint area h L [m^2]
DT = 1.0e-3
REL_STEP = 1.0e-4                # path length per step / critical displacement


@pytest.fixture(autouse=True, scope="module")
def joint_plugin():
    if not plugins.drag_plugin_built():
        pytest.fail(f"the floerheo plugin is not built ({plugins.PLUGIN_DIR}): run `make plugins`")


def _break_translating(tmp_path, beta_rad, lam_c=None):
    """Translate floe 2 along (cos beta, sin beta) in the bond frame; return its one break record."""
    lam_c = lam_c or LAW.critical_displacement(beta_rad)
    tmp_path.mkdir(parents=True, exist_ok=True)
    speed = REL_STEP * lam_c / DT
    n_steps = int(1.5 / REL_STEP)
    run_lmp(DECKS / "two_floe_joint.lmp", tmp_path,
            {"vx": speed * math.cos(beta_rad), "vy": speed * math.sin(beta_rad), "dt": DT,
             "n_steps": n_steps, "n_out": n_steps, "gap": GAP, "radius": R,
             "joint_k_n": K_N, "joint_sigma_t": SIGMA_T, "joint_sigma_c": SIGMA_C, "joint_mu": MU,
             "joint_l_factor": L_FACTOR, "h": H, "nu": NU})
    table = read_breaks(tmp_path / "breaks.txt")
    assert len(table) == 1, f"expected one broken joint, got {len(table)}"
    rec = table.iloc[0]
    # the closed-form path: floe 2 at (r0 + vx t, vy t), no rotation
    steps = np.arange(n_steps + 1)
    dn, ds = joints.displacements(0.0, 0.0, 0.0, R0 + speed * math.cos(beta_rad) * steps * DT,
                                  speed * math.sin(beta_rad) * steps * DT, 0.0, R, R, (R0, 0.0, 0.0, 0.0))
    first = int(np.argmax(LAW.fails(dn, ds)))
    return rec, first, dn[first], ds[first]


def _on_envelope(dn, ds):
    """How far past the failure surface the break is, along its own direction from the
    unloaded state, relative (0: exactly on it)."""
    return math.hypot(dn, ds) / LAW.critical_displacement(math.atan2(ds, dn)) - 1.0


@pytest.mark.parametrize("beta_deg, mode", [(0.0, "tension"), (180.0, "compression"), (90.0, "shear_opening"),
                                            (-90.0, "shear_opening"), (30.0, "tension"), (60.0, "shear_opening"),
                                            (100.0, "shear_closing"), (120.0, "compression")])
def test_joint_breaks_on_the_coulomb_envelope(tmp_path, beta_deg, mode):
    beta = math.radians(beta_deg)
    rec, first, dn, ds = _break_translating(tmp_path, beta)
    assert rec["step"] == first, "the joint broke at another step than the closed-form path crosses the envelope"
    assert_allclose([rec["delta_n"], rec["delta_s"]], [dn, ds], rtol=1e-9, atol=1e-12)
    assert 0.0 <= _on_envelope(rec["delta_n"], rec["delta_s"]) <= 1e-3
    # a translation is a slightly bent path in (delta_n, delta_s) (second order in lambda / r0)
    assert abs(math.atan2(rec["delta_s"], rec["delta_n"]) - beta) < 0.02
    assert rec["mode_name"] == mode == LAW.mode(rec["delta_n"], rec["delta_s"])
    # failure work: the energy the joint held, W h L
    assert_allclose(rec["energy_J"], AREA * LAW.work(rec["delta_n"], rec["delta_s"]), rtol=1e-9)


def test_tension_and_compression_break_at_the_strengths(tmp_path):
    rec, *_ = _break_translating(tmp_path / "t", 0.0)
    assert_allclose(rec["delta_n"], SIGMA_T / K_N, rtol=1e-3)
    assert_allclose(rec["sigma_n"], SIGMA_T, rtol=1e-3)
    rec, *_ = _break_translating(tmp_path / "c", math.pi)
    assert_allclose(rec["delta_n"], -SIGMA_C / K_N, rtol=1e-3)
    # pure shear at zero normal stress: |tau| = mu sigma_t (the cohesion)
    rec, *_ = _break_translating(tmp_path / "s", math.pi / 2)
    assert_allclose(abs(rec["tau"]), MU * (SIGMA_T - rec["sigma_n"]), rtol=1e-3)
    assert abs(rec["sigma_n"]) < 1e-3 * SIGMA_T


def test_least_failure_work_is_shear_with_opening(tmp_path):
    """Along straight paths the failure work W(beta) is least at the spec's favoured mode."""
    dn_min, ds_min = joints.favoured_mode_spec(SIGMA_T, K_N, MU, NU)
    assert_allclose(LAW.favoured_mode(), (dn_min, ds_min), rtol=1e-12)
    assert_allclose(ds_min, dn_min / MU, rtol=1e-12)
    beta_star = math.atan2(ds_min, dn_min)
    work = {}
    for offset_deg in (-10.0, -3.0, 0.0, 3.0, 10.0):
        rec, *_ = _break_translating(tmp_path / f"b{offset_deg:+.0f}", beta_star + math.radians(offset_deg))
        work[offset_deg] = rec["energy_J"] / AREA
        if offset_deg == 0.0:
            assert_allclose([rec["delta_n"], rec["delta_s"]], [dn_min, ds_min], rtol=1e-3)
            assert rec["mode_name"] == "shear_opening"
    assert_allclose(work[0.0], LAW.work(dn_min, ds_min), rtol=2e-3)
    assert work[0.0] < min(v for k, v in work.items() if k != 0.0)
    assert work[-3.0] < work[-10.0] and work[3.0] < work[10.0]


def test_joint_force_before_breaking(tmp_path):
    """Held floe 1 feels F = h L k_n delta_n along the bond (tension, no slip) while intact."""
    speed = 1.0e-3
    run_lmp(DECKS / "two_floe_joint.lmp", tmp_path,
            {"vx": speed, "vy": 0.0, "dt": DT, "n_steps": 4000, "n_out": 4000, "gap": GAP, "radius": R,
             "joint_k_n": K_N, "joint_sigma_t": SIGMA_T, "joint_sigma_c": SIGMA_C, "joint_mu": MU,
             "joint_l_factor": L_FACTOR, "h": H, "nu": NU})
    rows = (tmp_path / "state.dump").read_text().splitlines()[-2:]
    f1 = [float(v) for v in rows[0].split()[3:6]]
    f2 = [float(v) for v in rows[1].split()[3:6]]
    assert_allclose(f1, [AREA * K_N * speed * 4000 * DT, 0.0, 0.0], rtol=1e-9, atol=1e-9)
    assert_allclose(f2, [-f1[0], 0.0, 0.0], rtol=1e-12, atol=1e-9)


def test_spinning_floe_breaks_the_joint_in_shear(tmp_path):
    """Floe 2 spinning about its centre slips the joint by delta_s = -a_2 sin(phi_2), a_2 = r0 / 2;
    the floe's angle comes from its bpm/sphere quaternion."""
    phi_c = math.asin(MU * SIGMA_T / K_S / (R0 / 2))
    omega = REL_STEP * phi_c / DT
    n_steps = int(1.5 / REL_STEP)
    run_lmp(DECKS / "two_floe_joint.lmp", tmp_path,
            {"path": "rotate", "omega": omega, "dt": DT, "n_steps": n_steps, "n_out": n_steps, "gap": GAP,
             "radius": R, "joint_k_n": K_N, "joint_sigma_t": SIGMA_T, "joint_sigma_c": SIGMA_C,
             "joint_mu": MU, "joint_l_factor": L_FACTOR, "h": H, "nu": NU})
    rec = read_breaks(tmp_path / "breaks.txt").iloc[0]
    assert_allclose(rec["step"] * DT * omega, phi_c, rtol=1e-3)
    assert_allclose(rec["delta_s"], -R0 / 2 * math.sin(rec["step"] * DT * omega), rtol=1e-6)
    assert abs(rec["delta_n"]) < 1e-9
    assert 0.0 <= _on_envelope(rec["delta_n"], rec["delta_s"]) <= 1e-3


def _spin_floe_2(tmp_path, omega, n_steps, bending):
    run_lmp(DECKS / "two_floe_joint.lmp", tmp_path,
            {"path": "rotate", "omega": omega, "dt": DT, "n_steps": n_steps, "n_out": n_steps, "gap": GAP,
             "radius": R, "joint_k_n": K_N, "joint_sigma_t": SIGMA_T, "joint_sigma_c": SIGMA_C,
             "joint_mu": MU, "joint_l_factor": L_FACTOR, "h": H, "nu": NU, "joint_bending": bending})


def test_bending_joint_resists_relative_rotation(tmp_path):
    """With bending F the spun floe 2 feels, besides the slip's torque, the band's moment
    -k_b phi_2, k_b = F k_n h L^3 / 12; held floe 1 gets +k_b phi_2."""
    bending, omega, n_steps = 0.5, 1.0e-4, 2000
    _spin_floe_2(tmp_path, omega, n_steps, bending)
    phi = omega * n_steps * DT
    a = R0 / 2
    slip = K_S * AREA * (-a * math.sin(phi))             # N, the slip force at the joint
    k_b = bending * K_N * H * (L_FACTOR * 2 * R) ** 3 / 12.0
    rows = (tmp_path / "state.dump").read_text().splitlines()[-2:]
    tq1, tq2 = float(rows[0].split()[5]), float(rows[1].split()[5])
    # d(delta_s)/d(phi_1) = -a cos(0), d(delta_s)/d(phi_2) = -a cos(phi)
    assert_allclose(tq1, slip * a + k_b * phi, rtol=1e-6)
    assert_allclose(tq2, slip * a * math.cos(phi) - k_b * phi, rtol=1e-6)


@pytest.mark.parametrize("bending", [1.0, 0.5])
def test_bending_joint_breaks_on_its_edge_stress(tmp_path, bending):
    """Bending opens the joint's edge by F (L/2) phi in stress units of k_n (the moment's stress
    M (L/2) / I): the spun floe breaks the joint where k_s a sin(phi) = mu (sigma_t - F k_n (L/2) phi),
    earlier than without bending."""
    from scipy.optimize import brentq

    a, half_length = R0 / 2, L_FACTOR * R
    phi_c = brentq(lambda p: K_S * a * math.sin(p) - MU * (SIGMA_T - bending * K_N * half_length * p), 0.0, 1.0)
    phi_free = math.asin(MU * SIGMA_T / K_S / a)
    assert phi_c < 0.75 * phi_free    # the edge stress matters at this size
    omega = REL_STEP * phi_c / DT
    _spin_floe_2(tmp_path, omega, int(1.5 / REL_STEP), bending)
    rec = read_breaks(tmp_path / "breaks.txt").iloc[0]
    assert_allclose(rec["step"] * DT * omega, phi_c, rtol=1e-3)
    assert rec["mode"] == 4    # no opening at the centre: shear, closing side of the record
    # the energy it held: slip and bending, (k_s delta_s^2 h L + k_b phi^2) / 2
    phi = rec["step"] * DT * omega
    k_b = bending * K_N * H * (2 * half_length) ** 3 / 12.0
    assert_allclose(rec["energy_J"], 0.5 * AREA * K_S * (a * math.sin(phi)) ** 2 + 0.5 * k_b * phi ** 2, rtol=1e-6)


def test_bending_factor_must_not_be_negative(tmp_path):
    from .conftest import lmp_refusal

    log = lmp_refusal(tmp_path, "\n".join([
        f"plugin load {plugins.PLUGIN_DIR}/floerheoplugin.so", "dimension 2", "atom_style bpm/sphere",
        "region b block 0 1 0 1 -1 1", "create_box 1 b bond/types 1 extra/bond/per/atom 2",
        "bond_style floe/joint bending -1"]))
    assert "bending factor must be >= 0" in log
