"""The wall mode's reduction on constructed inputs whose answers are known in closed form:
frames and contacts of a small floe column pack, and window time series."""

import json
import shutil
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from numpy.testing import assert_allclose
from scipy import integrate

from floerheo import blocking, dumps, insitu, reduce, stress, windows
from floerheo.dumps import Frame, TruncatedOutputError

RHO, H_ICE = 920.0, 0.5
ALT = np.array([1, -1, 1, -1, 1, -1, 1, -1], float)   # 8 samples
PAIRS = np.array([1, 1, -1, -1, 1, 1, -1, -1], float)
# 16 top-body samples: 16 effective ones (anticorrelated samples are not credited), above the
# 10 a steady window needs.
ALT16 = np.tile(ALT, 2)


@pytest.fixture(scope="module")
def cfg(test_cfg):
    return test_cfg  # the schema's defaults for floe, ocean and reduce


def se8(x):
    """The standard error the reduction must report for a window series (the estimator
    itself is tested against known variances of the mean in tests/test_blocking.py)."""
    return blocking.block_standard_error(np.asarray(x, float))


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


def test_a_frame_without_a_bottom_contact_takes_the_frozen_line_for_its_phi(cfg):
    """phi of each frame is the floe area between that frame's contact lines over the strip's
    area; frame 10 has only the contacts with the top (line at 28.5/8 m), so its strip starts at
    the frozen line (0). The window's control volume weighs each frame's lines by their force."""
    top_only = contacts()[[1, 3]]
    series, _ = reduce.frame_series([frame(0), frame(10)], {0: contacts(), 10: top_only}, CELL, cfg, 12)
    for k, lo in enumerate([9.5 / 8, 0.0]):
        area = np.sum(stress.disc_strip_area(Y, RADII, lo, 28.5 / 8))
        assert_allclose(series.phi[k], area / (CELL["L_x1_m"] * (28.5 / 8 - lo)), rtol=1e-12)
    assert_allclose(series.layer_height_m, 28.5 / 8 - 9.5 / 8)  # the bottom line of frame 0 only


def test_drag_term_of_version_b(cfg):
    """(D_top + sum_i D_i z_i / H) / (L_x1 h), D = -pi r^2 rho_w C_dw |u| u."""
    lo, hi = 9.5 / 8, 28.5 / 8
    series, _ = reduce.frame_series([frame(0)], {0: contacts()}, CELL, cfg, 12, drag=True)
    k = np.pi * RADII**2 * 1027.0 * 5e-3
    D = -k * (G * Y) ** 2
    expected = (D[[2, 5]].sum() + np.sum(D[[1, 4]] * (Y[[1, 4]] - lo)) / (hi - lo)) / (CELL["L_x1_m"] * H_ICE)
    assert_allclose(series.drag_shear_Pa, expected)
    assert expected < 0


def window(theta=np.degrees(np.arctan(0.5)), v_top=2.0 + 0.1 * ALT16, p=6000 + 100 * ALT,
           tau=3000 + 60 * PAIRS, s22=-5940.0, phi=0.8, layer_rate=0.03 + 0.001 * ALT, drag=0.0,
           branch=12.0 + 0.5 * ALT):
    """Series for window_row: 8 frames, len(v_top) top-body samples over 70 s, L_x2 = 100 m, layer
    height 50 m."""
    n = 8
    series = pd.DataFrame({"p_c_Pa": p, "tau_c_Pa": tau, "sigma_c_11_Pa": -2 * p - s22, "sigma_c_22_Pa": s22,
                           "tau_c_antisym_Pa": 0.0, "p_k_Pa": 0.0, "tau_k_Pa": 0.0, "p_rot_Pa": 0.0, "sigma_k_22_Pa": -30.0, "phi": phi,
                           "v_fluct_rms_m_s": 0.0, "layer_height_m": 50.0, "gamma_dot_layer_per_s": layer_rate,
                           "drag_shear_Pa": drag, "branch_length_m": branch}, index=range(n))
    win = pd.DataFrame({"time_s": np.linspace(0.0, 70.0, len(v_top)), "theta_deg": theta, "v_top_m_s": v_top,
                        "L_x2_m": 100.0})
    return series, win


LENGTHS = {"truncated": 10.0, "sample": 9.0, "closed_form": 15.0}
RADIUS_RATIO = 0.1  # r_min / r_max of the floe set


def row(cfg, **kw):
    series, win = window(**kw)
    return reduce.window_row(series, series, win, CELL, cfg, LENGTHS, RADIUS_RATIO)


def test_window_row_closed_forms(cfg):
    r = row(cfg)
    assert_allclose([r["gamma_dot_per_s"], r["gamma_dot_se"]], [2.0 / 100, se8(0.1 * ALT16) / 100])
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
    # The mean branch length (12 m) in place of d_a, with the configured rate.
    assert_allclose([r["branch_length_m"], r["inertial_number_branch"]], [12.0, 12.0 * 0.03 * scale])
    assert_allclose([r["phi"], r["sigma_22_over_p"], r["sigma_t_22_over_p"], r["floes_across_layer"]],
                    [0.8, 0.99, 0.995, 5.0])
    assert_allclose([r["tau_expected_Pa"], r["momentum_balance"]], [3000.0, 1.0])
    assert not r["quasi_static"] and r["steady"]
    assert r["pressure_held"] and r["phi_valid"] and r["enough_floes"] and r["usable"] and r["unusable_reason"] == ""


def test_configured_length_and_rate(cfg):
    other = {**cfg, "reduce": {**cfg["reduce"], "inertial_length": "closed_form", "shear_rate": "boundary"}}
    series, win = window()
    r = reduce.window_row(series, series, win, CELL, other, LENGTHS, RADIUS_RATIO)
    assert r["inertial_length_definition"] == "closed_form" and r["shear_rate_definition"] == "boundary"
    assert_allclose([r["inertial_length_m"], r["shear_rate_per_s"]], [15.0, 0.02])
    assert_allclose(r["inertial_number"], 15.0 * 0.02 * np.sqrt(RHO / 6000.0))
    # A floe set without a closed form (uniform sizes) falls back on the truncated exact d_a.
    r = reduce.window_row(series, series, win, CELL, other, {**LENGTHS, "closed_form": None}, RADIUS_RATIO)
    assert r["inertial_length_definition"] == "truncated" and np.isnan(r["inertial_number_closed_form"])


def test_creep_is_quasi_static(cfg):
    r = row(cfg, v_top=1e-3 + 0.01 * ALT16)  # fluctuations of V_top larger than its mean
    assert r["quasi_static"] and r["steady"]


def test_accelerating_top_is_not_steady(cfg):
    # V_top drifts through the window: 2.0 -> 2.62 m/s over 32 top-body samples (small noise on top).
    series, win = window()
    n = 32
    v_top = 2.0 + 0.02 * np.arange(n) + 0.01 * np.tile(ALT, n // 8)
    win = pd.DataFrame({"time_s": np.arange(n) * 2.5, "theta_deg": win.theta_deg.iloc[0], "v_top_m_s": v_top,
                        "L_x2_m": 100.0})
    r = reduce.window_row(series, series, win, CELL, cfg, LENGTHS, RADIUS_RATIO)
    assert not r["steady"] and not r["quasi_static"] and r["usable"]
    # The same samples without the drift are steady.
    win["v_top_m_s"] = 2.0 + 0.01 * np.tile(ALT, n // 8)
    assert reduce.window_row(series, series, win, CELL, cfg, LENGTHS, RADIUS_RATIO)["steady"]


def test_too_few_effective_samples_of_v_top_is_not_steady(cfg):
    """400 samples of V_top in 5 plateaus of 80 (levels +1 -1 -1 +1 +1, no trend): the drift test
    passes them, but their integrated autocorrelation time (~43 samples) leaves ~4.6 effective
    samples, too few to call the window steady; the same values alternating are 400 effective ones."""
    slow = 2.0 + 0.05 * np.repeat([1.0, -1.0, -1.0, 1.0, 1.0], 80)
    assert blocking.drift_free(slow)
    r = row(cfg, v_top=slow)
    assert_allclose(r["v_top_n_effective"], blocking.mean_error(slow).n_effective)
    assert r["v_top_n_effective"] < blocking.MIN_EFFECTIVE_SAMPLES
    assert not r["steady"]
    assert r["steady_reason"] == f"{r['v_top_n_effective']:.3g} effective samples of V_top (fewer than 10)"
    fast = 2.0 + 0.05 * np.tile(ALT, 50)
    r = row(cfg, v_top=fast)
    assert_allclose(r["v_top_n_effective"], 400.0)
    assert r["steady"] and r["steady_reason"] == ""
    # The threshold itself: 8 anticorrelated samples are 8 effective ones, 16 are 16.
    assert not row(cfg, v_top=2.0 + 0.1 * ALT)["steady"]
    assert row(cfg, v_top=2.0 + 0.1 * ALT16)["steady"]


def test_steady_reason_names_each_failed_criterion(cfg):
    drift = 2.0 + 0.02 * np.arange(32) + 0.01 * np.tile(ALT, 4)
    r = row(cfg, v_top=drift, tau=0.85 * 3000 + 0 * PAIRS)
    # A drift also stretches the autocorrelation: too few effective samples, named first.
    assert r["steady_reason"] == (f"{r['v_top_n_effective']:.3g} effective samples of V_top (fewer than 10); "
                                  "V_top drifts through the window; momentum balance tau^t / tau_expected = 0.85")
    assert row(cfg, tau=0.85 * 3000 + 0 * PAIRS)["steady_reason"] == "momentum balance tau^t / tau_expected = 0.85"


def test_momentum_balance_out_of_tolerance_is_not_steady(cfg):
    assert not row(cfg, tau=0.85 * 3000 + 0 * PAIRS)["steady"]        # 15 % short of p tan(theta)
    assert row(cfg, tau=0.95 * 3000 + 0 * PAIRS)["steady"]            # within the 10 % default
    # Version B: the drag (here -300 Pa) lowers the layer's shear stress in steady state.
    r = row(cfg, tau=2700 + 0 * PAIRS, drag=-300.0)
    assert r["steady"] and r["tau_expected_Pa"] == pytest.approx(2700.0)
    assert row(cfg, theta=0.0, tau=50 + 0 * PAIRS)["steady"]          # no forcing: the drift test alone


@pytest.mark.parametrize("kw,reason", [({"s22": -5000.0}, "pressure not held"),
                                       ({"phi": 0.97}, "phi outside (0, phi_max)"),  # bound at r_min/r_max 0.1: 0.966
                                       ({"p": np.full(8, -1e-3)}, "mu or I not finite"),
                                       ({"tau": 3000.0 + 0 * PAIRS, "p": np.full(8, 6000.0)}, "mu_se not positive")])
def test_unusable_rows_say_why(cfg, kw, reason):
    r = row(cfg, **kw)
    assert not r["usable"] and reason in r["unusable_reason"]


def test_too_few_floes_across_the_layer(cfg):
    series, win = window()
    # 50 m / 20 m = 2.5
    r = reduce.window_row(series, series, win, CELL, cfg, {**LENGTHS, "truncated": 20.0}, RADIUS_RATIO)
    assert not r["enough_floes"] and not r["usable"] and r["unusable_reason"] == "too few floes across the layer"


# -- Closed forms that single out each factor of the reduction (bench/mutation/README.md) --------

C_FLUCT, D_FLUCT, W_SPIN = 0.1, 0.05, 0.2  # [m/s], [m/s], [rad/s]
U_MEAN = (0.02, 0.03)  # the layer's mean velocity [m/s]
M_LAYER = RHO * H_ICE * np.pi * RADII[[1, 4]] ** 2  # masses [kg] of the layer floes 2 (r 1) and 5 (r 1.5)


def fluctuating_frame(step=0):
    """The column pack with the layer moving at U_MEAN plus fluctuations whose mass-weighted
    mean is zero (floe 2: 2.25 (c, d), floe 5: -(c, d)), floes 2 and 5 spinning at W_SPIN and
    2 W_SPIN; the frozen and top floes spin too, but are not in the layer."""
    vx = np.array([0.0, 2.25 * C_FLUCT, 0.0, 0.0, -C_FLUCT, 0.0]) + U_MEAN[0] * (TYPES == 2)
    vy = np.array([0.0, 2.25 * D_FLUCT, 0.0, 0.0, -D_FLUCT, 0.0]) + U_MEAN[1] * (TYPES == 2)
    omega = np.array([W_SPIN, W_SPIN, W_SPIN, 0.0, 2 * W_SPIN, W_SPIN])
    return Frame(step=step, ids=IDS, types=TYPES, radius_m=RADII, x_m=X, y_m=Y, vx_m_s=vx, vy_m_s=vy, omega_rad_s=omega)


def test_kinetic_and_rotational_stress_of_the_column_pack(cfg):
    """Two profile bins over the layer's 3.5 m; both layer floes (at 2 and 2.5 m) in the upper
    one, so the fluctuations are the velocities less U_MEAN: p_k = sum m |u'|^2 / (2 V h),
    tau_k = -sum m u'1 u'2 / (V h), p_rot = -sum I w^2 / (2 V h) with I = m r^2 / 2."""
    series, profile = reduce.frame_series([fluctuating_frame(0), fluctuating_frame(10)],
                                          {0: contacts(), 10: contacts()}, CELL, cfg, 2)
    V = CELL["L_x1_m"] * (28.5 / 8 - 9.5 / 8)
    u1, u2 = np.array([2.25 * C_FLUCT, -C_FLUCT]), np.array([2.25 * D_FLUCT, -D_FLUCT])
    assert_allclose(series.p_k_Pa, np.sum(M_LAYER * (u1**2 + u2**2)) / (2 * V * H_ICE))
    assert_allclose(series.tau_k_Pa, -np.sum(M_LAYER * u1 * u2) / (V * H_ICE))
    assert_allclose(series.sigma_k_22_Pa, -np.sum(M_LAYER * u2**2) / (V * H_ICE))
    inertia = 0.5 * M_LAYER * np.array([1.0, 1.5]) ** 2
    assert_allclose(series.p_rot_Pa, -np.sum(inertia * np.array([W_SPIN, 2 * W_SPIN]) ** 2) / (2 * V * H_ICE))
    assert_allclose(series.v_fluct_rms_m_s, np.sqrt(np.mean(u1**2 + u2**2)))
    # The profile: the empty lower bin takes the filled one's mean; variances are unweighted.
    assert_allclose(profile[["x2_m", "x2_over_H"]].to_numpy(), [[0.875, 0.25], [2.625, 0.75]])
    assert_allclose(profile[["u1_m_s", "u2_m_s"]].to_numpy(), [U_MEAN, U_MEAN], atol=1e-15)
    assert np.isnan(profile.var_u1_m2_s2[0])
    assert_allclose([profile.var_u1_m2_s2[1], profile.var_u2_m2_s2[1]], [np.mean(u1**2), np.mean(u2**2)])
    assert profile.n_samples.tolist() == [0, 4]
    assert series.step.tolist() == [0, 10]


def test_phi_without_contact_frames_counts_the_floe_area_inside_the_layer(cfg):
    """Layer from the frozen line (0) to the top body's lower line (3.5 m). Floes crossing a
    line count with the part inside, from the circular-segment area A(t) = r^2 (pi/2 + asin(t/r))
    + t sqrt(r^2 - t^2) of a disc below a line t above its centre."""
    series, _ = reduce.frame_series([frame(0)], None, CELL, cfg, 12)
    col_a = np.pi / 2 + np.pi + (np.pi / 3 - 0.5 * np.sqrt(0.75))              # r 1 at 0, 2, 4 (top cut at -0.5)
    col_b = np.pi / 2 + 2.25 * (np.pi / 2 + np.arcsin(1 / 1.5)) + np.sqrt(1.25)  # r 1 at 0, r 1.5 at 2.5, r 1 at 5
    assert_allclose(series.layer_height_m, 3.5)
    assert_allclose(series.phi, (col_a + col_b) / (CELL["L_x1_m"] * 3.5), rtol=1e-12)
    assert series.p_c_Pa.isna().all()  # no contact stress without contact frames


def test_stress_from_the_summed_stress_atom():
    """Layer height: frozen line (1 m) to the top's lower line (4.5 m) plus the top's
    displacement L_x2 - L_x2_0; sigma = S / (L_x1 H h)."""
    cell = {**CELL, "y_frozen_m": 1.0, "y_top_m": 4.5, "L_x2_0_m": 7.0}
    win = pd.DataFrame({"L_x2_m": [7.0, 7.5], "S_xx_Nm": [-140.0, -200.0], "S_yy_Nm": [-280.0, -400.0],
                        "S_xy_Nm": [70.0, 80.0]})
    assert_allclose(reduce.layer_thickness_m(win.L_x2_m, cell), [3.5, 4.0])
    s = reduce.layer_stress_series(win, cell, H_ICE)
    V = CELL["L_x1_m"] * np.array([3.5, 4.0])  # 70, 80 m^2
    assert_allclose(s.sigma_c_11_Pa, [-140 / 70 / H_ICE, -200 / 80 / H_ICE])
    assert_allclose(s.sigma_c_22_Pa, [-280 / 70 / H_ICE, -400 / 80 / H_ICE])
    assert_allclose(s.p_c_Pa, [3 / H_ICE, 3.75 / H_ICE])
    assert_allclose(s.tau_c_Pa, [1 / H_ICE, 1 / H_ICE])
    assert list(s.columns) == ["p_c_Pa", "tau_c_Pa", "sigma_c_11_Pa", "sigma_c_22_Pa"]


def test_drag_term_clips_floes_outside_the_layer_and_uses_the_ocean_velocity(cfg):
    """Layer floes below the bottom line count at z = 0, above the top at z = H; the drag is
    on the velocity relative to the ocean."""
    moving = {**cfg, "ocean": {**cfg["ocean"], "velocity_m_s": [0.5, 0.0]}}
    fr = frame(0, vx_layer=np.full(6, 1.0))
    z = np.array([0.0, -1.0, 9.0, 0.0, 5.0, 9.0])  # layer floes 2 (below) and 5 (above H = 2)
    k = np.pi * RADII**2 * 1027.0 * 5e-3
    D = -k * 0.5**2  # |u - u_w| (u - u_w) with u - u_w = 0.5 m/s
    expected = (D[[2, 5]].sum() + D[4] * 2.0 / 2.0) / (CELL["L_x1_m"] * H_ICE)
    assert_allclose(reduce.drag_shear_stress(fr, z, 2.0, CELL["L_x1_m"], moving), expected)


# The columns of steps.csv, the same in both shear modes (rheology.csv is built from them);
# the Lees-Edwards mode adds its target I and window strain, the wall mode its kinetic
# stress reference's details are the same words.
STEPS_COLUMNS = sorted("""theta_index theta_deg n_frames window_s v_top_mean v_top_var v_top_se L_x2_m
    gamma_dot_per_s gamma_dot_se gamma_dot_layer_per_s gamma_dot_layer_se p_c_Pa p_c_se tau_c_Pa tau_c_se
    tau_c_antisym_Pa sigma_c_11_Pa sigma_c_22_Pa p_k_Pa tau_k_Pa p_rot_Pa p_t_Pa tau_t_Pa mu mu_se mu_t phi
    phi_se v_fluct_rms_m_s quasi_static steady steady_reason v_top_n_effective kinetic_stress_reference contact_stress_source control_volume
    inertial_length_m inertial_length_definition shear_rate_per_s shear_rate_definition inertial_number
    inertial_number_se inertial_number_truncated inertial_number_sample inertial_number_closed_form
    inertial_number_layer_rate inertial_number_boundary_rate sigma_22_over_p pressure_held phi_valid
    floes_across_layer enough_floes phi_max drag_share homogeneous_shear usable unusable_reason""".split())
WALL_ONLY = sorted(("layer_height_m sigma_t_22_over_p drag_shear_Pa tau_expected_Pa momentum_balance branch_length_m "
                    "inertial_number_branch").split())
# How each theta step was cut (reduce.run_length_columns): reduce_run adds them to window_row's.
RUN_LENGTH = sorted("spinup_end_reason spinup_strain window_end_reason window_end_mu_se no_flow".split())


def test_window_row_has_the_steps_columns(cfg):
    assert sorted(row(cfg)) == sorted(set(STEPS_COLUMNS + WALL_ONLY) - {"theta_index", "contact_stress_source",
                                                                       "control_volume"})


def test_kinetic_and_rotational_parts_enter_the_total_stress(cfg):
    series, win = window()
    series = series.assign(p_k_Pa=30.0, tau_k_Pa=5.0, p_rot_Pa=-10.0, v_fluct_rms_m_s=0.25)
    r = reduce.window_row(series, series, win, CELL, cfg, LENGTHS, RADIUS_RATIO)
    assert_allclose([r["p_k_Pa"], r["tau_k_Pa"], r["p_rot_Pa"], r["v_fluct_rms_m_s"]], [30.0, 5.0, -10.0, 0.25])
    assert_allclose([r["p_t_Pa"], r["tau_t_Pa"]], [6020.0, 3005.0])
    assert_allclose([r["mu"], r["mu_t"]], [0.5, 3005.0 / 6020.0])
    assert_allclose(r["momentum_balance"], 3005.0 / 3000.0)
    assert_allclose([r["window_s"], r["v_top_mean"], r["v_top_var"], r["L_x2_m"], r["layer_height_m"]],
                    [70.0, 2.0, np.var(0.1 * ALT16, ddof=1), 100.0, 50.0])
    assert_allclose([r["v_top_se"], r["tau_c_se"], r["phi_se"]], [se8(0.1 * ALT16), se8(60 * PAIRS), 0.0])
    assert_allclose([r["sigma_c_11_Pa"], r["sigma_c_22_Pa"], r["tau_c_antisym_Pa"]], [-12000 + 5940.0, -5940.0, 0.0])
    # The momentum balance counts tau^c + tau^k: 2700 + 300 is in balance, 2700 alone is not.
    kinetic = series.assign(tau_c_Pa=2700.0 + 0 * PAIRS, tau_k_Pa=300.0)
    assert reduce.window_row(kinetic, kinetic, win, CELL, cfg, LENGTHS, RADIUS_RATIO)["steady"]
    assert not row(cfg, tau=2650.0 + 0 * PAIRS)["steady"]


def test_quasi_static_threshold_is_the_squared_mean_velocity(cfg):
    """var(V_top) (ddof 1) against mean(V_top)^2, on either side of the threshold."""
    var = np.var(ALT, ddof=1)  # 8/7
    assert row(cfg, v_top=np.sqrt(var) * 1.01 + ALT)["quasi_static"] is False
    assert row(cfg, v_top=np.sqrt(var) * 0.99 + ALT)["quasi_static"] is True
    # ddof = 2 gives 8/6 > 1.01^2 8/7: the estimator matters.
    assert row(cfg, v_top=np.sqrt(8 / 6.5) + ALT)["quasi_static"] is False


def test_the_reduction_does_not_depend_on_where_the_cell_sits(cfg):
    """The same pack 1 m higher (frozen line at 1 m): the same series."""
    shifted = {**CELL, "y_frozen_m": 1.0, "y_top_m": 4.5, "ycm_top_0_m": 5.5, "ycm_bottom_0_m": 1.0}
    up = Frame(step=0, ids=IDS, types=TYPES, radius_m=RADII, x_m=X, y_m=Y + 1.0, vx_m_s=G * Y, vy_m_s=np.zeros(6),
               omega_rad_s=np.zeros(6))
    for contacts_of in ({0: contacts()}, None):
        a, _ = reduce.frame_series([frame(0)], contacts_of, CELL, cfg, 12)
        b, _ = reduce.frame_series([up], contacts_of, shifted, cfg, 12)
        pd.testing.assert_frame_equal(a, b)


def test_the_top_bodys_height_is_mass_weighted(cfg):
    """Without contact frames the layer ends at the top body's lower line, which moves with
    the top's centre of mass: top floes of radii 1 and 2 at 4.2 and 5 m (centre of mass 4.84 m,
    4.5 m at the start) put it at 3.5 + 0.34 m."""
    radii = np.array([1.0, 1.0, 1.0, 1.0, 1.5, 2.0])
    y = np.array([0.0, 2.0, 4.2, 0.0, 2.5, 5.0])
    fr = Frame(step=0, ids=IDS, types=TYPES, radius_m=radii, x_m=X, y_m=y, vx_m_s=np.zeros(6), vy_m_s=np.zeros(6),
               omega_rad_s=np.zeros(6))
    series, _ = reduce.frame_series([fr], None, CELL, cfg, 12)
    assert_allclose(series.layer_height_m, 3.5 + (4.2 * 1 + 5.0 * 4) / 5 - 4.5)


def test_contact_stress_components_of_the_column_pack(cfg):
    """Vertical branches: sigma_11 = sigma_21 = 0, so the antisymmetric part is sigma_12 / 2."""
    series, _ = reduce.frame_series([frame(0)], {0: contacts()}, CELL, cfg, 12)
    assert_allclose(series.sigma_c_11_Pa, 0.0, atol=1e-15)
    assert_allclose(series.tau_c_antisym_Pa, 0.5 * series.tau_c_Pa)
    assert_allclose(series.area_m2, CELL["L_x1_m"] * (28.5 / 8 - 9.5 / 8))


# -- reduce_run on the committed reference run (tests/data/wall) ----------------------------------

WALL = Path(__file__).resolve().parent / "data" / "wall"
FSD_INFO = {"d_a_closed_form_m": 20.0, "d_a_truncated_m": 20.0, "d_a_sample_m": 20.0, "d_min_m": 6.0, "d_max_m": 60.0}


def test_reduce_run_takes_each_theta_steps_window(cfg):
    steps, profiles = reduce.reduce_run(WALL, FSD_INFO, cfg, source="frames")
    ts = dumps.read_timeseries(WALL / "timeseries.txt")
    assert sorted(steps) == sorted(STEPS_COLUMNS + WALL_ONLY + RUN_LENGTH)
    assert steps.theta_index.tolist() == [0, 1] and (steps.n_frames == 4).all()
    for k in (0, 1):
        win = ts[(ts.theta_index == k) & (ts.phase == 1)]
        assert_allclose(steps.theta_deg[k], win.theta_deg.iloc[0])
        assert_allclose([steps.v_top_mean[k], steps.L_x2_m[k]], [win.v_top_m_s.mean(), win.L_x2_m.mean()])
        assert_allclose(steps.window_s[k], win.time_s.iloc[-1] - win.time_s.iloc[0])
    assert (steps.contact_stress_source == "contact frames").all()
    assert (steps.control_volume == reduce.CONTROL_VOLUME[True]).all()
    assert (steps.drag_shear_Pa == 0).all()  # version A: no drag
    assert list(profiles.columns[:2]) == ["theta_index", "theta_deg"]
    n_bins = cfg["reduce"]["profile_bins"]
    assert profiles.theta_index.tolist() == [0] * n_bins + [1] * n_bins
    assert_allclose(profiles.theta_deg, np.repeat(steps.theta_deg, n_bins))
    assert profiles.index.tolist() == list(range(2 * n_bins))


def test_reduce_run_of_version_b_takes_the_drag_into_the_balance(cfg):
    steps, _ = reduce.reduce_run(WALL, FSD_INFO, cfg, version="B", source="frames")
    assert (steps.drag_shear_Pa != 0).all()  # the ocean current of the test config drags the floes along
    assert_allclose(steps.tau_expected_Pa, 6000.0 * np.tan(np.radians(steps.theta_deg)) + steps.drag_shear_Pa)


def test_reduce_run_without_contact_frames_uses_the_summed_stress_atom(cfg, tmp_path):
    """p^c = -(S_xx + S_yy) / (2 L_x1 H h), H = y_top - y_frozen + L_x2 - L_x2_0 per sample."""
    run = Path(shutil.copytree(WALL, tmp_path / "wall"))
    for f in run.glob("contacts_*.dump"):
        f.unlink()
    steps, _ = reduce.reduce_run(run, FSD_INFO, cfg, source="frames")
    assert (steps.contact_stress_source == "summed stress/atom time series").all()
    assert (steps.control_volume == reduce.CONTROL_VOLUME[False]).all()
    ts = dumps.read_timeseries(run / "timeseries.txt")
    cell = dumps.read_cell(run / "cell.json")
    for k in (0, 1):
        w = ts[(ts.theta_index == k) & (ts.phase == 1)]
        V = cell["L_x1_m"] * (cell["y_top_m"] - cell["y_frozen_m"] + w.L_x2_m - cell["L_x2_0_m"])
        assert_allclose(steps.p_c_Pa[k], np.mean(-(w.S_xx_Nm + w.S_yy_Nm) / (2 * V * H_ICE)))
        assert_allclose(steps.tau_c_Pa[k], np.mean(w.S_xy_Nm / (V * H_ICE)))


def _drop_last_frame(path: Path) -> None:
    lines = path.read_text().splitlines(keepends=True)
    last = max(i for i, line in enumerate(lines) if line.startswith("ITEM: TIMESTEP"))
    path.write_text("".join(lines[:last]))


def test_reduce_run_counts_the_contact_frames_and_samples(cfg, tmp_path):
    run = Path(shutil.copytree(WALL, tmp_path / "wall"))
    _drop_last_frame(run / "contacts_1.dump")
    with pytest.raises(TruncatedOutputError, match="contacts_1.dump"):
        reduce.reduce_run(run, FSD_INFO, cfg, source="frames")
    run = Path(shutil.copytree(WALL, tmp_path / "wall2"))
    lines = (run / "timeseries.txt").read_text().splitlines(keepends=True)
    (run / "timeseries.txt").write_text("".join(lines[:-1]))
    with pytest.raises(TruncatedOutputError, match="timeseries.txt"):
        reduce.reduce_run(run, FSD_INFO, cfg, source="frames")


# -- Thresholds and messages at their edges -------------------------------------------------------

def test_expected_shear_stress_and_momentum_balance_edges():
    assert_allclose(reduce.expected_shear_stress(6000.0, 45.0), 6000.0)  # no drag by default
    assert_allclose(reduce.expected_shear_stress(6000.0, 45.0, -500.0), 5500.0)
    # |tau - tau_e| <= tol |tau_e| + 2 se: 10 <= 5 + 5.2, but not 11.
    assert reduce.momentum_balanced(110.0, 2.6, 100.0, 0.05)
    assert not reduce.momentum_balanced(111.0, 2.6, 100.0, 0.05)


def test_no_forcing_has_no_momentum_balance(cfg):
    assert np.isnan(row(cfg, theta=0.0, tau=50 + 0 * PAIRS)["momentum_balance"])


def test_inertial_number_edges(cfg):
    lengths = {"truncated": 10.0, "sample": 9.0, "closed_form": 15.0}
    # A pressure below 1 Pa still gives an inertial number; none at zero pressure.
    out = reduce.inertial_columns(lengths, {"layer": (0.03, 0.001), "boundary": (0.02, 0.0)}, RHO, 0.5, 0.01, cfg)
    assert_allclose(out["inertial_number"], 10.0 * 0.03 * np.sqrt(RHO / 0.5))
    assert_allclose(out["inertial_number_se"], out["inertial_number"] * np.hypot(0.001 / 0.03, 0.5 * 0.01 / 0.5))
    out = reduce.inertial_columns(lengths, {"layer": (0.03, 0.001), "boundary": (0.02, 0.0)}, RHO, 0.0, 0.01, cfg)
    assert np.isnan(out["inertial_number"]) and np.isnan(out["inertial_number_se"])
    # No flow: I = 0, its relative error undefined (0 x inf).
    with np.errstate(invalid="ignore"):
        out = reduce.inertial_columns(lengths, {"layer": (0.0, 0.001), "boundary": (0.02, 0.0)}, RHO, 6000.0, 10.0, cfg)
    assert out["inertial_number"] == 0.0 and np.isnan(out["inertial_number_se"])


def test_usability_edges_and_reasons(cfg):
    red = {**cfg["reduce"], "pressure_tolerance": 0.25, "min_floes_across": 5.0, "max_drag_share": 0.2}
    edge = {**cfg, "reduce": red}
    good = {"phi": 0.5, "mu": 0.5, "mu_se": 0.01, "inertial_number": 0.1, "inertial_length_m": 10.0}
    flags = reduce.usability(good, 1.25, 50.0, edge, 0.1)  # on the edges: |1.25 - 1| = 0.25, 50 / 10 = 5
    assert flags["pressure_held"] and flags["enough_floes"] and flags["usable"]
    assert flags["homogeneous_shear"] and np.isnan(flags["drag_share"])  # no drag term (Lees-Edwards)
    phi_max = reduce.max_packing_fraction(0.1)
    assert flags["phi_max"] == phi_max
    for phi in (0.0, phi_max):
        assert not reduce.usability({**good, "phi": phi}, 1.0, 50.0, edge, 0.1)["phi_valid"]
    assert reduce.usability({**good, "phi": phi_max - 1e-9}, 1.0, 50.0, edge, 0.1)["phi_valid"]
    bad = reduce.usability({**good, "phi": 1.0}, 1.5, 40.0, edge, 0.1)
    assert bad["unusable_reason"] == "pressure not held; phi outside (0, phi_max); too few floes across the layer"
    assert reduce.usability({**good, "mu": np.nan}, 1.0, 50.0, edge, 0.1)["unusable_reason"] == "mu or I not finite"
    assert reduce.usability({**good, "mu_se": 0.0}, 1.0, 50.0, edge, 0.1)["unusable_reason"] == "mu_se not positive"
    # Homogeneous shear: the drag takes at most reduce.max_drag_share of p tan(theta) = 100 Pa.
    for drag, ok in ((-20.0, True), (-20.0001, False), (0.0, True)):
        wall = {**good, "drag_shear_Pa": drag, "tau_expected_Pa": 100.0 + drag}
        f = reduce.usability(wall, 1.0, 50.0, edge, 0.1)
        assert f["homogeneous_shear"] == ok and f["usable"] == ok, drag
        assert f["drag_share"] == pytest.approx(-drag / 100.0)
    f = reduce.usability({**good, "drag_shear_Pa": -30.0, "tau_expected_Pa": 70.0}, 1.0, 50.0, edge, 0.1)
    assert f["unusable_reason"] == "drag share above reduce.max_drag_share"
    # theta = 0: nothing applied, no share (the row creeps and is flagged so).
    assert np.isnan(reduce.drag_share({"drag_shear_Pa": -1e-3, "tau_expected_Pa": -1e-3}))


def test_max_packing_fraction_from_the_radius_ratio():
    """Equal discs and sizes within a ratio 0.742: the hexagonal packing pi / (2 sqrt 3) (Blind 1969).
    Below, Florian's triangle bound, checked in closed form at q = 1 (where it is the hexagonal
    packing) and q = sqrt(2) - 1 (a small disc fitting a square's hole: apex angle 2 arcsin(q / (1 + q))
    = 2 arcsin(1 - 1/sqrt 2)), and rising to 1 as q -> 0: wide power-law floe sets may exceed 0.907."""
    hexagonal = np.pi / (2 * np.sqrt(3))
    assert_allclose(reduce.max_packing_fraction(1.0), hexagonal, rtol=1e-12)
    assert_allclose(reduce.max_packing_fraction(0.743), hexagonal, rtol=1e-12)
    q = np.sqrt(2) - 1
    apex = 2 * np.arcsin(q / (1 + q))
    expected = (apex / 2 + (np.pi - apex) / 2 * q**2) / (0.5 * (1 + q) ** 2 * np.sin(apex))
    assert_allclose(reduce.max_packing_fraction(q), expected, rtol=1e-12)
    # Florian's bound is continuous with the hexagonal one at q = 1 and lies above it below 0.742.
    qs = np.linspace(0.01, 0.742, 50)
    bound = np.array([reduce.max_packing_fraction(x) for x in qs])
    assert np.all(bound > hexagonal) and np.all(np.diff(bound) < 0) and bound[0] > 0.99
    assert reduce.max_packing_fraction(1e-6) < 1.0
    # Sizes 6-108 m (the demo's d_min and diameter cap): 0.979; the 15-floe uniform pack of phi 1.675 is refused.
    assert 0.978 < reduce.max_packing_fraction(6 / 108) < 0.980
    for bad in (0.0, -0.1, 1.5, np.nan):
        with pytest.raises(ValueError, match="radius ratio"):
            reduce.max_packing_fraction(bad)


def _scaled(c, factor):
    c = c.copy()
    c[:, 4:8] *= factor  # forces
    return c


def test_layer_lines_of_weak_contacts_and_their_failures(cfg):
    """Forces below 1 N weigh the lines as well; a missing contact frame or a layer without a
    contact to the bottom is refused with the reason."""
    weak = _scaled(contacts(), 0.1)
    heights = [Y]
    frames = [frame(0)]
    assert_allclose(reduce.window_layer_lines(frames, {0: weak}, heights, [3.5]), [9.5 / 8, 28.5 / 8])
    one_newton = _scaled(contacts(), 1 / 8)  # 1 N through each line, exactly
    assert_allclose(reduce.window_layer_lines(frames, {0: one_newton}, heights, [3.5]), [9.5 / 8, 28.5 / 8])
    assert_allclose(stress.contact_line_heights(one_newton, IDS, Y)["z_top_m"], 28.5 / 8)
    with pytest.raises(ValueError, match="no contact frame at step 0"):
        reduce.window_layer_lines(frames, {10: weak}, heights, [3.5])
    top_only = contacts()[[1, 3]]
    with pytest.raises(ValueError, match="no contact between the sheared layer and the frozen bottom or the "
                                         "rigid top in a whole window: the layer has come apart"):
        reduce.window_layer_lines(frames, {0: top_only}, heights, [3.5])
    with pytest.raises(ValueError, match="the layer has come apart"):
        reduce.window_layer_lines(frames, {0: contacts()[[0, 2]]}, heights, [3.5])


def test_contact_inside_the_layer_adds_all_four_components(cfg):
    """A contact between the layer floes 2 and 5 (weight 1; branch (10, 0.5) m, force (-1, 0.2) N
    on floe 2) adds f_a l_b / V: sigma_11 -10/V, sigma_12 -0.5/V, sigma_21 2/V, sigma_22 0.1/V."""
    inner = np.array([[2, 5, 2, 2, -1.0, 0.0, 0.0, 0.2, X[1] - X[4], Y[1] - Y[4]]])
    c = np.vstack([contacts(), inner])
    series, _ = reduce.frame_series([frame(0)], {0: c}, CELL, cfg, 12)
    V = CELL["L_x1_m"] * (28.5 / 8 - 9.5 / 8)
    s12 = 0.5 * (4 * T["a"] + 5 * T["b"]) / V - 0.5 / V
    assert_allclose(series.sigma_c_11_Pa, -10 / V / H_ICE)
    assert_allclose(series.sigma_c_22_Pa, (-8.0 / CELL["L_x1_m"] + 0.1 / V) / H_ICE)
    assert_allclose(series.tau_c_Pa, s12 / H_ICE)
    assert_allclose(series.tau_c_antisym_Pa, 0.5 * (s12 - 2 / V) / H_ICE)


def test_reduce_run_with_contact_frames_uses_them(cfg):
    steps, _ = reduce.reduce_run(WALL, FSD_INFO, cfg, source="frames")
    cell = dumps.read_cell(WALL / "cell.json")
    counts = dumps.wall_counts(cell)
    frames = dumps.read_frames(WALL / "frames_0.dump", counts.frames[0])
    contacts_0 = dumps.read_contacts(WALL / "contacts_0.dump", counts.frames[0])
    series, _ = reduce.frame_series(frames, contacts_0, cell, cfg, cfg["reduce"]["profile_bins"])
    assert_allclose([steps.p_c_Pa[0], steps.tau_c_Pa[0]], [series.p_c_Pa.mean(), series.tau_c_Pa.mean()])


def test_top_body_steady_on_its_edges():
    """Exactly MIN_EFFECTIVE_SAMPLES effective samples of V_top are enough; the momentum balance
    is not asked at theta = 0 (nothing drives a flow) and is at any other theta."""
    v_top = 1.0 + 0.01 * np.tile([1.0, -1.0], 5)
    assert blocking.mean_error(v_top).n_effective == blocking.MIN_EFFECTIVE_SAMPLES
    at_rest = reduce.top_body_steady(v_top, 0.0, 100.0, 1.0, 50.0, 0.1)
    assert at_rest["steady"] and at_rest["steady_reason"] == ""
    tilted = reduce.top_body_steady(v_top, 1.0, 100.0, 1.0, 50.0, 0.1)
    assert tilted["steady_reason"] == "momentum balance tau^t / tau_expected = 2"


def test_fixed_windows_record_how_each_step_was_cut_and_whether_it_flows(cfg):
    """Fixed windows: reasons ``fixed``, the spin-up's boundary strain from the time series, and
    the no-flow test of floerheo/windows.py applied at the spin-up's end."""
    spinup = pd.DataFrame({"time_s": [0.0, 10.0, 20.0], "v_top_m_s": [0.01, 0.01, 0.01], "L_x2_m": [100.0] * 3})
    out = reduce.run_length_columns(spinup, {}, cfg, 0)
    assert out["spinup_end_reason"] == out["window_end_reason"] == "fixed" and np.isnan(out["window_end_mu_se"])
    assert_allclose(out["spinup_strain"], 0.01 * 20.0 / 100.0, rtol=1e-12)
    budget = cfg["shear"]["spinup_s"] + cfg["shear"]["window_s"]
    assert out["no_flow"] == bool(out["spinup_strain"] / cfg["shear"]["spinup_s"] * budget < cfg["stats"]["spinup_strain"])


def test_statistics_driven_rows_take_how_each_step_was_cut_from_windows_txt(cfg, tmp_path):
    """The committed wall run read as a statistics-driven one (windows.txt with its own phases):
    the same counts and statistics, the reasons and spin-up length from windows.txt, and a window
    ended on no flow flagged not steady with its reason (the fixed run's own reasons kept)."""
    run = tmp_path / "wall"
    shutil.copytree(WALL, run)
    cell = json.loads((WALL / "cell.json").read_text())
    (run / "cell.json").write_text(json.dumps({**cell, "stats_driven": 1}))
    n_spin, n_win = cell["n_spinup"], cell["n_window"]
    (run / "windows.txt").write_text(
        "# theta_index phase start_step end_step reason strain mu_se\n"
        f"0 0 0 {n_spin} 3 0.004 -1\n0 1 {n_spin} {n_spin + n_win} 4 0.01 0.05\n"
        # (theta step 1's spin-up recorded shorter: its length is its own)
        f"1 0 {n_spin + n_win + 1000} {2 * n_spin + n_win} 1 0.6 -1\n1 1 {2 * n_spin + n_win} {2 * (n_spin + n_win)} 1 1.5 0.02\n")
    fixed, _ = reduce.reduce_run(WALL, FSD_INFO, cfg, source="frames")  # the committed run has frames only
    driven, _ = reduce.reduce_run(run, FSD_INFO, cfg, source="frames")
    assert_allclose(driven.mu, fixed.mu, rtol=0) and (driven.n_frames == fixed.n_frames).all()
    assert driven.spinup_end_reason.tolist() == ["no_flow", "drift_free"]
    assert driven.window_end_reason.tolist() == ["no_flow", "se_target"]
    assert driven.no_flow.tolist() == [True, False] and driven.window_end_mu_se.tolist() == [0.05, 0.02]
    assert_allclose(driven.spinup_s, [n_spin * cell["dt_s"], (n_spin - 1000) * cell["dt_s"]], rtol=1e-15)
    assert driven.spinup_strain.tolist() == [0.004, 0.6]
    assert not driven.steady[0] and driven.steady_reason[0].endswith(reduce.NO_FLOW_REASON)
    before = [r for r in (fixed.steady_reason[0],) if r]
    assert driven.steady_reason[0] == "; ".join(before + [reduce.NO_FLOW_REASON])
    assert driven.steady[1] == fixed.steady[1] and driven.steady_reason[1] == fixed.steady_reason[1]
    assert fixed.window_end_reason.tolist() == ["fixed", "fixed"] and fixed.spinup_end_reason.tolist() == ["fixed"] * 2
    # Fixed windows: each step's own spin-up rows give its strain.
    ts = dumps.read_timeseries(WALL / "timeseries.txt")
    for k in (0, 1):
        spin = ts[(ts.theta_index == k) & (ts.phase == 0)]
        assert fixed.spinup_strain[k] == windows.boundary_strain(spin.time_s, spin.v_top_m_s, spin.L_x2_m)


def test_layer_lines_without_contact_frames_and_the_drag_share_of_one_pascal():
    assert reduce.window_layer_lines([], None, [], [3.0, 5.0]) == (0.0, 4.0)  # the frozen line, the top's mean
    assert_allclose(reduce.drag_share({"drag_shear_Pa": 1.0, "tau_expected_Pa": 11.0}), 0.1, rtol=1e-15)
    assert reduce.drag_share({"drag_shear_Pa": 0.0, "tau_expected_Pa": 11.0}) == 0.0


def _with_insitu_records(run: Path, cfg) -> None:
    """The committed run's in-situ records, written as the deck's fix ave/time would from the sums
    the frames give (insitu.frame_sums: the same sums, tests/test_insitu.py checks them against
    LAMMPS's own records to 1e-6)."""
    cell = dumps.read_cell(run / "cell.json")
    counts = dumps.wall_counts(cell)
    for k in range(cell["n_theta"]):
        frames = dumps.read_frames(run / f"frames_{k}.dump", counts.frames[k])
        contacts = dumps.read_contacts(run / f"contacts_{k}.dump", counts.frames[k])
        sums, bins = insitu.frame_sums(frames, contacts, cell, cfg, cfg["reduce"]["profile_bins"])
        # What frame_sums keeps as heights the deck sums as force-weighted absolute x2 (frozen layer at rest).
        sums = sums.assign(Z_bottom_Nm=sums.F_bottom_N * (sums.z_lo_m + cell["y_frozen_m"]),
                           Z_top_Nm=sums.F_top_N * (sums.z_hi_m + cell["y_frozen_m"]), bottom_shift_m=0.0)
        (run / f"insitu_{k}.txt").write_text("# in-situ record\n" + "".join(
            f"{int(r.step)} " + " ".join(f"{r[c]:.17g}" for c in dumps.RECORD_COLUMNS) + "\n" for _, r in sums.iterrows()))
        (run / f"bins_{k}.txt").write_text("# bins\n" + "".join(
            f"{int(step)} {len(b)}\n" + "".join(f"{i + 1} " + " ".join(f"{v:.17g}" for v in row) + "\n"
                                                 for i, row in enumerate(b))
            for step, b in zip(sums.step, bins)))


def test_the_in_situ_records_are_the_default_source_and_give_the_frames_numbers(cfg, tmp_path):
    run = tmp_path / "wall"
    shutil.copytree(WALL, run)
    _with_insitu_records(run, cfg)
    from_records, _ = reduce.reduce_run(run, FSD_INFO, cfg)  # default: the in-situ records
    from_frames, _ = reduce.reduce_run(run, FSD_INFO, cfg, source="frames")
    assert from_records.contact_stress_source.tolist() == [reduce.CONTACT_STRESS_SOURCES["in-situ"]] * 2
    numeric = [c for c in from_frames.columns if pd.api.types.is_float_dtype(from_frames[c])]
    assert_allclose(from_records[numeric].to_numpy(float), from_frames[numeric].to_numpy(float), rtol=1e-12, atol=1e-12)
    with pytest.raises(ValueError, match="source = 'logs', not one of"):
        reduce.reduce_run(run, FSD_INFO, cfg, source="logs")
    # A window's records one frame short (the last one lost) do not pass for a window.
    cut = run.parent / "cut"
    shutil.copytree(run, cut)
    lines = (cut / "insitu_1.txt").read_text().splitlines(keepends=True)
    (cut / "insitu_1.txt").write_text("".join(lines[:-1]))
    blocks = (cut / "bins_1.txt").read_text().splitlines(keepends=True)
    (cut / "bins_1.txt").write_text("".join(blocks[:-(cfg["reduce"]["profile_bins"] + 1)]))
    with pytest.raises(TruncatedOutputError, match="insitu_1.txt: holds 3 frames, the run wrote 4"):
        reduce.reduce_run(cut, FSD_INFO, cfg)
    for k in (0, 1):
        (run / f"frames_{k}.dump").unlink()
    with pytest.raises(FileNotFoundError, match=r"frames_0.dump: the run wrote no floe frames \(set output.floe_frames: "
                                                r"true to write them, or reduce its in-situ records\)"):
        reduce.reduce_run(run, FSD_INFO, cfg, source="frames")
