"""The rate-controlled (Lees-Edwards) shear mode on the smallest case, and its pressure loop at
faithful stiffness and the smallest published pressure."""

import copy
import json

import numpy as np
import pytest
import yaml
from numpy.testing import assert_allclose

from floerheo import blocking, config, lees_edwards, prepare

from .conftest import REPO

COLUMNS = ["rate_index", "gamma_dot_per_s", "n_steps", "P_xx_Nm", "P_yy_Nm", "P_xy_Nm", "L_x2_m"]


def _window_means(run_dir):
    """Every-step means of each window (the deck's window_means.txt), one row per rate."""
    return dict(zip(COLUMNS, np.loadtxt(run_dir / "window_means.txt", ndmin=2).T))


@pytest.fixture(scope="module")
def le_run(tmp_path_factory):
    raw = yaml.safe_load((REPO / ".test" / "lees_edwards.yaml").read_text())
    # Targets a factor 6 apart, so that mu's rise with I stands out of the noise of 1-strain windows.
    raw["lees_edwards"]["inertial_numbers"] = [0.05, 0.3]
    cfg = config.validate(raw)
    d = tmp_path_factory.mktemp("lees_edwards")
    prepare.write_floe_set(cfg, 1.5, 10.0, d / "floes.csv", d / "fsd.json")
    prepare.prepare_pack(cfg, d / "floes.csv", d / "fsd.json", d / "prepared.data", d / "prep.log")
    group = config.RunGroup(1.5, 10.0, 6000.0, "B")
    lees_edwards.run_shear(cfg, group, d / "floes.csv", d / "fsd.json", d / "prepared.data", d / "run",
                           d / "run" / "log.lammps")
    steps, profiles = lees_edwards.reduce_run(d / "run", json.loads((d / "fsd.json").read_text()), cfg)
    return cfg, d, steps, profiles


def test_measured_velocity_gradient_and_inertial_number_hit_the_targets(le_run):
    cfg, d, steps, profiles = le_run
    cell = json.loads((d / "run" / "cell.json").read_text())
    rho = cfg["floe"]["density_kg_m3"]
    for k, row in steps.iterrows():
        prof = profiles[profiles.theta_index == k]
        # The floes' own mean velocity gradient, against gamma_dot = I sqrt(p / rho) / d worked out here.
        slope = np.polyfit(prof.x2_over_H * row.L_x2_m, prof.u1_m_s, 1)[0]
        target = row.inertial_number_target * np.sqrt(6000.0 / rho) / cell["d_inertial_m"]
        # Within 20 %: at high I part of the imposed shear concentrates in a band at the cell's
        # periodic x2 boundary (the height feedback's fix deform remaps velocities, not positions),
        # so the interior gradient is 0.84-0.95 of the imposed one (measured on the demo's packs).
        assert_allclose(slope, target, rtol=0.2)
        # I from that gradient and the measured contact pressure: within 20 % of the target.
        assert_allclose(cell["d_inertial_m"] * slope * np.sqrt(rho / row.p_c_Pa), row.inertial_number_target,
                        rtol=0.2)


def test_sigma22_holds_the_target_pressure(le_run):
    _, d, steps, _ = le_run
    # Every-step window means: the feedback holds the time mean of sigma_22 to 2 % (its steady error
    # tau_p ln(L_end / L_start) / window plus the edges of its p_yy average).
    held = _window_means(d / "run")["P_yy_Nm"] / 0.5 / 6000.0
    print(f"-sigma_22 / p over every step of each window: {held}")
    assert_allclose(held, 1.0, atol=0.02)
    # The sampled time series agree within their noise (5 %).
    assert_allclose(-steps.sigma_c_22_Pa, 6000.0, rtol=0.05)
    assert steps.pressure_held.all()


def test_time_averaged_velocity_profile_is_linear(le_run):
    _, d, steps, profiles = le_run
    for k, row in steps.iterrows():
        prof = profiles[profiles.theta_index == k]
        dev = lees_edwards.profile_linearity(prof, row.gamma_dot_per_s, row.L_x2_m)
        # Largest deviation from a straight line below 10 % of gamma_dot L_x2 (the
        # imposed velocity difference across the cell).
        assert dev < 0.10, f"rate step {k}: profile deviates by {dev:.2%} of gamma_dot L"


def test_mu_positive_and_rises_with_I(le_run):
    _, _, steps, _ = le_run
    assert np.all(steps.mu > 0) and np.all(steps.p_c_Pa > 0)
    rise = steps.mu.iloc[-1] - steps.mu.iloc[0]
    se = np.hypot(steps.mu_se.iloc[0], steps.mu_se.iloc[-1])
    print(f"mu {steps.mu.iloc[0]:.3f} -> {steps.mu.iloc[-1]:.3f}: rise {rise:.3f} +- {se:.3f}")
    assert rise > 2 * se, "mu does not rise significantly from the lowest to the highest I"


# ---- the pressure loop at faithful stiffness (k_n = E h) and 600 Pa -------------------------------

FAITHFUL = {
    "name": "test_le_faithful", "shear_mode": "lees_edwards",
    "sweep": {"alpha": [1.5], "beta_m": [10], "pressure_Pa": [600], "version": ["A"]},
    # 81 nearly equal discs (d 8-12 m), a cell ~9 floes high: tiny, fast and nearly monodisperse.
    "fsd": {"kind": "uniform", "uniform_d0_m": 10.0, "total_area_m2": 6300.0},
    "numerics": {"stiffness_scale": 1e-4, "neighbor": "bin"},
    "preparation": {"concentration_initial": 0.74, "concentration_final": 0.78, "compress_time_s": 40,
                    "relax_chunk_s": 10},
    # The fastest loop the pre-flight check accepts (tau_p = 2 t_i, a strain of 2 I = 0.2 at the target
    # rate); spin-up of 3 loop times, window of 4.
    "lees_edwards": {"inertial_numbers": [0.1], "pressure_time_inertial": lees_edwards.PRESSURE_TIME_INERTIAL_MIN,
                     "spinup_strain": 0.6, "window_strain": 0.8},
    "output": {"timeseries_per_window": 100},
}


@pytest.fixture(scope="module")
def faithful_run(tmp_path_factory):
    d = tmp_path_factory.mktemp("le_faithful")
    soft = config.validate(FAITHFUL)  # prepared soft (stiffness number 833), quick to relax
    prepare.write_floe_set(soft, 1.5, 10.0, d / "floes.csv", d / "fsd.json")
    prepare.prepare_pack(soft, d / "floes.csv", d / "fsd.json", d / "prepared.data", d / "prep.log")
    cfg = config.validate({**FAITHFUL, "numerics": {"stiffness_scale": 1.0, "neighbor": "bin"}})
    lees_edwards.run_shear(cfg, config.RunGroup(1.5, 10.0, 600.0, "A"), d / "floes.csv", d / "fsd.json",
                           d / "prepared.data", d / "run", d / "run" / "log.lammps")
    return cfg, d / "run"


def test_pressure_loop_holds_sigma22_at_faithful_stiffness_and_600_Pa(faithful_run):
    cfg, run = faithful_run
    cell = json.loads((run / "cell.json").read_text())
    assert cell["k_n_N_m"] == 5e9 * 0.5 and cell["pressure_target_Pa"] == 600.0
    # The deck's loop time is the one the pre-flight check judged: 2 inertial times d sqrt(rho / p).
    assert_allclose(cell["tau_p_s"], lees_edwards.pressure_time_s(cfg, 600.0, cell["d_inertial_m"]), rtol=1e-9)
    means = _window_means(run)
    held = float(means["P_yy_Nm"][0] / 0.5 / 600.0)
    # The pack starts far from the target (prepared soft, its residual overlaps give ~35 p at
    # k_n = E h) and the flow dilates it. Over the window the loop's own equation fixes the mean:
    # <p_yy> / p - 1 = tau_p ln(L_end / L_start) / window; the height wanders by a few per cent in
    # this 9-floe-high cell (sampled sigma_22 has an rms of ~3 p), hence 5 %.
    ts = np.loadtxt(run / "timeseries.txt")
    window = ts[ts[:, 3] == 1]
    ly = window[:, 7]
    sampled = window[:, 9] / 0.5 / 600.0  # -sigma_22 / p = P_yy / (h p) at the sampled frames
    print(f"-sigma_22/p: every-step window mean {held:.4f}; sampled {sampled.mean():.3f} "
          f"+- {blocking.block_standard_error(sampled):.3f} (rms {sampled.std():.2f}); "
          f"L_x2 {ts[0, 7]:.2f} -> {ly.mean():.2f} m, rms {ly.std() / ly.mean():.2%} in the window")
    assert abs(held - 1.0) < 0.05
    # No runaway: the height stays within 6 % rms of its mean through the window (it went to 12 %,
    # the pack blown apart, with a loop 10 times faster).
    assert ly.std() / ly.mean() < 0.06


def test_preflight_accepts_the_default_and_refuses_an_unstable_or_unsettled_loop():
    raw = yaml.safe_load((REPO / ".test" / "lees_edwards.yaml").read_text())
    cfg = config.validate(raw)
    assert lees_edwards.preflight_problems(cfg) == []
    default = copy.deepcopy(raw)
    default["lees_edwards"] = {}  # the schema's defaults: I up to 0.3, spin-up strain 1, tau_p = 3 t_i
    assert lees_edwards.preflight_problems(config.validate(default)) == []
    # Bad settings set on a validated copy (the config validation itself refuses them too).
    fast = copy.deepcopy(cfg)
    fast["lees_edwards"]["pressure_time_inertial"] = 1.0
    (problem,) = lees_edwards.preflight_problems(fast)
    assert problem.startswith("lees_edwards.pressure_time_inertial = 1 is below 2")
    short = copy.deepcopy(cfg)
    short["lees_edwards"].update(spinup_feedback_times=1.0)
    (problem,) = lees_edwards.preflight_problems(short)
    assert problem.startswith("lees_edwards.spinup_feedback_times = 1 is below 2")
    wall = copy.deepcopy(fast)
    wall["shear_mode"] = "wall"
    assert lees_edwards.preflight_problems(wall) == []


def test_spinup_lasts_the_strain_and_at_least_the_feedback_times():
    cfg = config.validate(yaml.safe_load((REPO / ".test" / "lees_edwards.yaml").read_text()))
    le = cfg["lees_edwards"]
    tau_p = 10.0
    slow, fast = 0.1 * le["spinup_strain"] / (le["spinup_feedback_times"] * tau_p), 1e3
    # Slow rate: the strain takes 10 feedback-floor times; fast rate: the floor of k tau_p.
    assert_allclose(lees_edwards.spinup_s(cfg, [slow, fast], tau_p),
                    [le["spinup_strain"] / slow, le["spinup_feedback_times"] * tau_p])
