"""The wall mode's reduction on constructed inputs whose answers are known in closed form:
frames and contacts of a small floe column pack, and window time series."""

import numpy as np
import pandas as pd
import pytest
from numpy.testing import assert_allclose
from scipy import integrate

from floerheo import blocking, reduce, stress
from floerheo.dumps import Frame

RHO, H_ICE = 920.0, 0.5
ALT = np.array([1, -1, 1, -1, 1, -1, 1, -1], float)   # 8 samples
PAIRS = np.array([1, 1, -1, -1, 1, 1, -1, -1], float)


@pytest.fixture(scope="module")
def cfg(test_cfg):
    return test_cfg  # the schema's defaults for floe, ocean and reduce


def se8(x):
    """Standard error of the mean of an 8-sample series (its closed forms: tests/test_blocking.py)."""
    return blocking.block_standard_error(x)


# -- A column pack: frozen floes (type 1), layer floes (2), rigid top floes (3) -----------------
# Column a at x1 = 0: radii 1, 1, 1 at heights 0, 2, 4, compressed by F_a = 2 N.
# Column b at x1 = 10: radii 1, 1.5, 1 at heights 0, 2.5, 5, compressed by F_b = 6 N.
# Each layer floe is in equilibrium: the force from below (+T, +F) balances that from above.
IDS = np.arange(1, 7)
TYPES = np.array([1, 2, 3, 1, 2, 3])
RADII = np.array([1.0, 1.0, 1.0, 1.0, 1.5, 1.0])
X = np.array([0.0, 0.0, 0.0, 10.0, 10.0, 10.0])
Y = np.array([0.0, 2.0, 4.0, 0.0, 2.5, 5.0])
F = {"a": 2.0, "b": 6.0}
T = {"a": 0.5, "b": 1.0}  # x1 force [N] the top passes down each column
G = 0.01                  # u1 = G x2 [1/s]
CELL = {"L_x1_m": 20.0, "L_x2_0_m": 7.0, "y_frozen_m": 0.0, "y_top_m": 3.5, "ycm_top_0_m": 4.5,
        "ycm_bottom_0_m": 0.0, "pressure_target_Pa": 6000.0, "n_theta": 1}


def contact_row(i, j, f_on_i, tangential_on_i):
    """i, j, types, normal and tangential force on i, x_i - x_j."""
    a, b = i - 1, j - 1
    return [i, j, TYPES[a], TYPES[b], 0.0, f_on_i[1], tangential_on_i, 0.0, X[a] - X[b], Y[a] - Y[b]]


def contacts():
    # The top drags the layer along +x1 and the layer the bottom: force on a floe from the
    # one above is (+T, -F). Listed with i below j in column a and above it in column b, so
    # both orientations count.
    return np.array([
        contact_row(1, 2, (0, -F["a"]), T["a"]), contact_row(2, 3, (0, -F["a"]), T["a"]),
        contact_row(5, 4, (0, F["b"]), -T["b"]), contact_row(6, 5, (0, F["b"]), -T["b"]),
    ])


def frame(step=0, vx_layer=None):
    vx = G * Y if vx_layer is None else vx_layer
    vx = np.where(TYPES == 1, 0.0, vx)
    return Frame(step=step, ids=IDS, types=TYPES, radius_m=RADII, x_m=X, y_m=Y, vx_m_s=vx,
                 vy_m_s=np.zeros(6), omega_rad_s=np.zeros(6))


def test_contact_lines_give_the_control_volume_of_the_boundary_forces():
    lines = stress.contact_line_heights(contacts(), IDS, Y)
    # Branch midpoints: bottom 1 (a), 1.25 (b); top 3 (a), 3.75 (b); weighted by F.
    assert_allclose([lines["z_bottom_m"], lines["z_top_m"]], [9.5 / 8, 28.5 / 8])
    assert_allclose([lines["force_bottom_N"], lines["force_top_N"]], [8.0, 8.0])
    H = lines["z_top_m"] - lines["z_bottom_m"]
    sig = stress.contact_stress(contacts(), CELL["L_x1_m"] * H, stress.contact_weights(contacts()))
    # Virial theorem for the layer in equilibrium: sigma_22 = -F_top / L_x1 exactly.
    assert_allclose(sig[1, 1], -8.0 / CELL["L_x1_m"])
    # sigma_12 = (1/V) sum w f_1 l_2: half of T_a 2 + T_a 2 + T_b 2.5 + T_b 2.5.
    assert_allclose(sig[0, 1], 0.5 * (4 * T["a"] + 5 * T["b"]) / (CELL["L_x1_m"] * H))


def test_disc_strip_area_closed_forms():
    r = 2.0
    assert_allclose(stress.disc_strip_area(0.0, r, -5.0, 5.0), np.pi * r**2)       # inside
    assert_allclose(stress.disc_strip_area(0.0, r, 0.0, 5.0), np.pi * r**2 / 2)    # centre on a line
    assert_allclose(stress.disc_strip_area(0.0, r, 3.0, 5.0), 0.0)                 # outside
    # Cap of height r/2: r^2 (pi/3 - sqrt(3)/4).
    assert_allclose(stress.disc_strip_area(0.0, r, r / 2, 5.0), r**2 * (np.pi / 3 - np.sqrt(3) / 4))
    assert_allclose(stress.disc_strip_area(0.0, r, -r / 2, r / 2), np.pi * r**2 - 2 * r**2 * (np.pi / 3 - np.sqrt(3) / 4))


def test_frame_series_of_the_column_pack(cfg):
    frames = [frame(0), frame(10)]
    series, profile = reduce.frame_series(frames, {0: contacts(), 10: contacts()}, CELL, cfg, 12)
    lo, hi = 9.5 / 8, 28.5 / 8
    V = CELL["L_x1_m"] * (hi - lo)
    assert_allclose(series.layer_height_m, hi - lo)
    assert_allclose(series.sigma_c_22_Pa, -8.0 / CELL["L_x1_m"] / H_ICE)
    assert_allclose(series.tau_c_Pa, 0.5 * (4 * T["a"] + 5 * T["b"]) / V / H_ICE)
    # Two layer floes on u1 = G x2: the layer's slope is G; no fluctuation about the binned profile.
    assert_allclose(series.gamma_dot_layer_per_s, G)
    assert_allclose(series.p_k_Pa, 0.0, atol=1e-15)
    # phi: every floe's area inside the strip [lo, hi], by integrating chord lengths.
    def inside(yc, r):
        return integrate.quad(lambda y: 2 * np.sqrt(max(r**2 - (y - yc) ** 2, 0.0)), lo, hi, points=[yc - r, yc + r])[0]
    area = sum(inside(yc, r) for yc, r in zip(Y, RADII))
    assert_allclose(series.phi, area / V, rtol=1e-7)
    assert_allclose(series.drag_shear_Pa, 0.0)


def test_drag_term_of_version_b(cfg):
    """(D_top + sum_i D_i z_i / H) / (L_x1 h), D = -pi r^2 rho_w C_dw |u| u."""
    lo, hi = 9.5 / 8, 28.5 / 8
    series, _ = reduce.frame_series([frame(0)], {0: contacts()}, CELL, cfg, 12, drag=True)
    k = np.pi * RADII**2 * 1027.0 * 5e-3
    D = -k * (G * Y) ** 2
    expected = (D[[2, 5]].sum() + np.sum(D[[1, 4]] * (Y[[1, 4]] - lo)) / (hi - lo)) / (CELL["L_x1_m"] * H_ICE)
    assert_allclose(series.drag_shear_Pa, expected)
    assert expected < 0


def window(theta=np.degrees(np.arctan(0.5)), v_top=2.0 + 0.1 * ALT, p=6000 + 100 * ALT,
           tau=3000 + 60 * PAIRS, s22=-5940.0, phi=0.8, layer_rate=0.03 + 0.001 * ALT, drag=0.0):
    """Series for window_row: 8 frames, 8 top-body samples, L_x2 = 100 m, layer height 50 m."""
    n = 8
    series = pd.DataFrame({"p_c_Pa": p, "tau_c_Pa": tau, "sigma_c_11_Pa": -2 * p - s22, "sigma_c_22_Pa": s22,
                           "tau_c_antisym_Pa": 0.0, "p_k_Pa": 0.0, "tau_k_Pa": 0.0, "p_rot_Pa": 0.0, "sigma_k_22_Pa": -30.0, "phi": phi,
                           "v_fluct_rms_m_s": 0.0, "layer_height_m": 50.0, "gamma_dot_layer_per_s": layer_rate,
                           "drag_shear_Pa": drag}, index=range(n))
    win = pd.DataFrame({"time_s": np.arange(n) * 10.0, "theta_deg": theta, "v_top_m_s": v_top, "L_x2_m": 100.0})
    return series, win


LENGTHS = {"truncated": 10.0, "sample": 9.0, "closed_form": 15.0}


def row(cfg, **kw):
    series, win = window(**kw)
    return reduce.window_row(series, series, win, CELL, cfg, LENGTHS)


def test_window_row_closed_forms(cfg):
    r = row(cfg)
    assert_allclose([r["gamma_dot_per_s"], r["gamma_dot_se"]], [2.0 / 100, se8(0.1 * ALT) / 100])
    assert_allclose([r["gamma_dot_layer_per_s"], r["gamma_dot_layer_se"]], [0.03, se8(0.001 * ALT)])
    assert_allclose([r["p_c_Pa"], r["p_c_se"], r["tau_c_Pa"]], [6000.0, se8(100 * ALT), 3000.0])
    assert_allclose(r["mu"], 0.5)
    # se of a ratio: the linearised series (tau - mu p) / mean(p).
    assert_allclose(r["mu_se"], se8((60 * PAIRS - 0.5 * 100 * ALT) / 6000.0))
    scale = np.sqrt(RHO / 6000.0)
    # Configured: truncated d_a and the layer rate.
    assert r["inertial_length_definition"] == "truncated" and r["shear_rate_definition"] == "layer"
    assert_allclose(r["inertial_number"], 10.0 * 0.03 * scale)
    rel = np.hypot(se8(0.001 * ALT) / 0.03, 0.5 * se8(100 * ALT) / 6000.0)
    assert_allclose(r["inertial_number_se"], r["inertial_number"] * rel)
    assert_allclose([r["inertial_number_truncated"], r["inertial_number_sample"], r["inertial_number_closed_form"]],
                    [10.0 * 0.03 * scale, 9.0 * 0.03 * scale, 15.0 * 0.03 * scale])
    assert_allclose([r["inertial_number_layer_rate"], r["inertial_number_boundary_rate"]],
                    [10.0 * 0.03 * scale, 10.0 * 0.02 * scale])
    assert_allclose([r["phi"], r["sigma_22_over_p"], r["sigma_t_22_over_p"], r["floes_across_layer"]],
                    [0.8, 0.99, 0.995, 5.0])
    assert_allclose([r["tau_expected_Pa"], r["momentum_balance"]], [3000.0, 1.0])
    assert not r["quasi_static"] and r["steady"]
    assert r["pressure_held"] and r["phi_valid"] and r["enough_floes"] and r["usable"] and r["unusable_reason"] == ""


def test_configured_length_and_rate(cfg):
    other = {**cfg, "reduce": {**cfg["reduce"], "inertial_length": "closed_form", "shear_rate": "boundary"}}
    series, win = window()
    r = reduce.window_row(series, series, win, CELL, other, LENGTHS)
    assert r["inertial_length_definition"] == "closed_form" and r["shear_rate_definition"] == "boundary"
    assert_allclose([r["inertial_length_m"], r["shear_rate_per_s"]], [15.0, 0.02])
    assert_allclose(r["inertial_number"], 15.0 * 0.02 * np.sqrt(RHO / 6000.0))
    # A floe set without a closed form (uniform sizes) falls back on the truncated exact d_a.
    r = reduce.window_row(series, series, win, CELL, other, {**LENGTHS, "closed_form": None})
    assert r["inertial_length_definition"] == "truncated" and np.isnan(r["inertial_number_closed_form"])


def test_creep_is_quasi_static(cfg):
    r = row(cfg, v_top=1e-3 + 0.01 * ALT)  # fluctuations of V_top larger than its mean
    assert r["quasi_static"] and r["steady"]


def test_accelerating_top_is_not_steady(cfg):
    r = row(cfg, v_top=2.0 + 0.05 * ALT + 1.0 * (np.arange(8) >= 4))  # V_top jumps halfway through
    assert not r["steady"] and not r["quasi_static"] and r["usable"]


def test_momentum_balance_out_of_tolerance_is_not_steady(cfg):
    assert not row(cfg, tau=0.85 * 3000 + 0 * PAIRS)["steady"]        # 15 % short of p tan(theta)
    assert row(cfg, tau=0.95 * 3000 + 0 * PAIRS)["steady"]            # within the 10 % default
    # Version B: the drag (here -300 Pa) lowers the layer's shear stress in steady state.
    r = row(cfg, tau=2700 + 0 * PAIRS, drag=-300.0)
    assert r["steady"] and r["tau_expected_Pa"] == pytest.approx(2700.0)
    assert row(cfg, theta=0.0, tau=50 + 0 * PAIRS)["steady"]          # no forcing: the drift test alone


@pytest.mark.parametrize("kw,reason", [({"s22": -5000.0}, "pressure not held"),
                                       ({"phi": 1.2}, "phi outside (0, 1)"),
                                       ({"p": np.full(8, -1e-3)}, "mu or I not finite"),
                                       ({"tau": 3000.0 + 0 * PAIRS, "p": np.full(8, 6000.0)}, "mu_se not positive")])
def test_unusable_rows_say_why(cfg, kw, reason):
    r = row(cfg, **kw)
    assert not r["usable"] and reason in r["unusable_reason"]


def test_too_few_floes_across_the_layer(cfg):
    series, win = window()
    r = reduce.window_row(series, series, win, CELL, cfg, {**LENGTHS, "truncated": 20.0})  # 50 m / 20 m = 2.5
    assert not r["enough_floes"] and not r["usable"] and r["unusable_reason"] == "too few floes across the layer"
