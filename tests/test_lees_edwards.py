"""The rate-controlled (Lees-Edwards) shear mode on the smallest case, and its pressure loop at
faithful stiffness and the smallest published pressure."""

import copy
import json

import numpy as np
import pandas as pd
import pytest
import yaml
from numpy.testing import assert_allclose

from floerheo import blocking, config, fsd, lees_edwards, prepare

from .conftest import REPO

COLUMNS = ["rate_index", "gamma_dot_per_s", "n_steps", "P_xx_Nm", "P_yy_Nm", "P_xy_Nm", "L_x2_m"]


def _window_means(run_dir):
    """Every-step means of each window (the deck's window_means.txt), one row per rate."""
    return dict(zip(COLUMNS, np.loadtxt(run_dir / "window_means.txt", ndmin=2).T))


@pytest.fixture(scope="module")
def le_run(tmp_path_factory):
    raw = yaml.safe_load((REPO / ".test" / "lees_edwards.yaml").read_text())
    # Targets a factor 6 apart and windows of strain 3, so that mu's rise with I stands out of the
    # noise: with 1-strain windows it stood at 3.4 standard errors on one trajectory (granular)
    # and 1.3 on another (floe2d: rise 0.10 +- 0.08); with 3-strain windows 6.8 (floe2d) and 7.9
    # (granular).
    raw["lees_edwards"].update(inertial_numbers=[0.05, 0.3], window_strain=3.0)
    cfg = config.validate(raw)
    d = tmp_path_factory.mktemp("lees_edwards")
    prepare.write_floe_set(cfg, 1.5, 10.0, d / "floes.csv", d / "fsd.json")
    prepare.prepare_pack(cfg, d / "floes.csv", d / "fsd.json", d / "prepared.data", d / "prep.log")
    group = config.RunGroup(1.5, 10.0, 6000.0, "B")
    lees_edwards.run_shear(cfg, group, d / "floes.csv", d / "fsd.json", d / "prepared.data", d / "run",
                           d / "run" / "log.lammps")
    steps, profiles = lees_edwards.reduce_run(d / "run", json.loads((d / "fsd.json").read_text()), cfg)
    return cfg, d, steps, profiles


@pytest.mark.lammps
def test_measured_velocity_gradient_and_inertial_number_hit_the_targets(le_run):
    cfg, d, steps, profiles = le_run
    cell = json.loads((d / "run" / "cell.json").read_text())
    rho = cfg["floe"]["density_kg_m3"]
    for k, row in steps.iterrows():
        prof = profiles[profiles.theta_index == k]
        # The floes' own mean velocity gradient, against gamma_dot = I sqrt(p / rho) / d worked out here.
        slope = np.polyfit(prof.x2_over_H * row.L_x2_m, prof.u1_m_s, 1)[0]
        target = row.inertial_number_target * np.sqrt(6000.0 / rho) / cell["d_inertial_m"]
        # Within 15 % (windows of strain 3: the profile's noise; test_no_shear_band_at_the_periodic_boundary
        # measures the fast end on a longer window).
        assert_allclose(slope, target, rtol=0.15)
        # I from that gradient and the measured contact pressure: within 15 % of the target.
        assert_allclose(cell["d_inertial_m"] * slope * np.sqrt(rho / row.p_c_Pa), row.inertial_number_target,
                        rtol=0.15)


@pytest.fixture(scope="module")
def le_fast(tmp_path_factory):
    """Version A at I = 1, where the cell dilates most (L_x2 +30 % from the prepared pack), on a window
    of strain 6 (the profile's noise then ~3 % of the rate)."""
    raw = yaml.safe_load((REPO / ".test" / "lees_edwards.yaml").read_text())
    raw["lees_edwards"].update(inertial_numbers=[1.0], window_strain=6.0)
    cfg = config.validate(raw)
    d = tmp_path_factory.mktemp("lees_edwards_fast")
    prepare.write_floe_set(cfg, 1.5, 10.0, d / "floes.csv", d / "fsd.json")
    prepare.prepare_pack(cfg, d / "floes.csv", d / "fsd.json", d / "prepared.data", d / "prep.log")
    lees_edwards.run_shear(cfg, config.RunGroup(1.5, 10.0, 6000.0, "A"), d / "floes.csv", d / "fsd.json",
                           d / "prepared.data", d / "run", d / "run" / "log.lammps")
    return (cfg, d) + lees_edwards.reduce_run(d / "run", json.loads((d / "fsd.json").read_text()), cfg)


@pytest.mark.lammps
def test_no_shear_band_at_the_periodic_boundary(le_fast):
    """The time-averaged u1(x2) has the imposed slope over the whole cell. Without the affine remap of
    the height change (fix floe/remap_y) and with the tilt moving at gamma_dot times the height at the
    start of the run ("xy erate"), the dilating cell sheared in a band at its periodic x2 boundary:
    slopes 0.80-0.89 of the imposed rate on this pack; 0.95-1.01 with the remap of positions alone
    (the floes kept the old height's streaming velocity), 1.006 with the streaming velocity too."""
    _, _, steps, profiles = le_fast
    (row,) = steps.itertuples()
    slope = np.polyfit(profiles.x2_over_H * row.L_x2_m, profiles.u1_m_s, 1)[0]
    print(f"profile slope / imposed rate {slope / row.gamma_dot_per_s:.3f}, L_x2 {row.L_x2_m:.1f} m")
    assert_allclose(slope, row.gamma_dot_per_s, rtol=0.06)
    assert_allclose(row.gamma_dot_layer_per_s, row.gamma_dot_per_s, rtol=0.06)


@pytest.mark.lammps
def test_window_lasts_at_least_its_feedback_times(le_fast):
    """At I = 1 the strain-6 window (6 inertial times) is shorter than window_feedback_times loop
    times: the deck runs the floor, as lees_edwards.window_s (and so the pre-flight) says; the
    measured window spans its samples, one sample interval less."""
    cfg, d, steps, _ = le_fast
    cell = json.loads((d / "run" / "cell.json").read_text())
    (row,) = steps.itertuples()
    le = cfg["lees_edwards"]
    assert le["window_feedback_times"] * cell["tau_p_s"] > le["window_strain"] / row.gamma_dot_per_s  # it binds
    configured = float(lees_edwards.window_s(cfg, row.gamma_dot_per_s, cell["tau_p_s"]))
    assert_allclose(configured, le["window_feedback_times"] * cell["tau_p_s"])
    # The deck rounds the sample interval up to whole time steps: n intervals, at most n dt longer.
    n = cfg["output"]["timeseries_per_window"]
    interval = np.ceil(configured / cell["dt_s"] / n) * cell["dt_s"]
    assert configured <= n * interval < configured + n * cell["dt_s"]
    assert_allclose(row.window_s, (n - 1) * interval, rtol=1e-6)


@pytest.mark.lammps
def test_sigma22_holds_the_target_pressure(le_run):
    _, d, steps, _ = le_run
    # Every-step window means: the feedback holds the time mean of sigma_22 as its own equation says,
    # <p_yy>/p - 1 = tau_p ln(L_end / L_start) / window (to 1 %: the edges of its p_yy average), which
    # is within a few per cent of the target where the height settles within a window (strain 3 here).
    held = _window_means(d / "run")["P_yy_Nm"] / 0.5 / 6000.0
    cell = json.loads((d / "run" / "cell.json").read_text())
    ts = pd.DataFrame(np.loadtxt(d / "run" / "timeseries.txt")[:, [1, 2, 3, 7]], columns=["t", "k", "phase", "L"])
    loop = []
    for k in range(len(held)):
        w = ts[(ts.k == k) & (ts.phase == 1)]
        loop.append(cell["tau_p_s"] * np.log(w.L.iloc[-1] / w.L.iloc[0]) / (w.t.iloc[-1] - w.t.iloc[0]))
    print(f"-sigma_22 / p over every step of each window: {held}; the loop's equation: {1 + np.array(loop)}")
    assert_allclose(held - 1, loop, atol=0.01)
    # The target itself to 5 %: the second rate's 1-strain window measured 0.991, 1.028 and 1.049 in
    # three runs parted only by round-off (none, a restart written, or a `run 0`, between the rates);
    # its 3-strain window 1.000 (floe2d).
    assert_allclose(held, 1.0, atol=0.05)
    # The sampled time series agree within their noise (5 %).
    assert_allclose(-steps.sigma_c_22_Pa, 6000.0, rtol=0.05)
    assert steps.pressure_held.all()


@pytest.mark.lammps
def test_time_averaged_velocity_profile_is_linear(le_run):
    _, d, steps, profiles = le_run
    for k, row in steps.iterrows():
        prof = profiles[profiles.theta_index == k]
        dev = lees_edwards.profile_linearity(prof, row.gamma_dot_per_s, row.L_x2_m)
        # Largest deviation from a straight line below 10 % of gamma_dot L_x2 (the
        # imposed velocity difference across the cell).
        assert dev < 0.10, f"rate step {k}: profile deviates by {dev:.2%} of gamma_dot L"


@pytest.mark.lammps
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


@pytest.mark.lammps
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


@pytest.mark.parametrize("phase,duration", [("spinup", lees_edwards.spinup_s), ("window", lees_edwards.window_s)])
def test_phase_lasts_its_strain_and_at_least_its_feedback_times(phase, duration):
    """Spin-up and window of a rate: their strain over gamma_dot, and at least their feedback
    times k tau_p (the window's floor 0: the strain alone)."""
    cfg = config.validate(yaml.safe_load((REPO / ".test" / "lees_edwards.yaml").read_text()))
    le = cfg["lees_edwards"]
    strain, times = le[f"{phase}_strain"], le[f"{phase}_feedback_times"]
    tau_p = 10.0
    # Slow rate: the strain takes 10 feedback-floor times; fast rate: the floor of k tau_p.
    slow, fast = 0.1 * strain / (times * tau_p), 1e3
    assert_allclose(duration(cfg, [slow, fast], tau_p), [strain / slow, times * tau_p])
    if phase == "window":
        off = copy.deepcopy(cfg)
        off["lees_edwards"]["window_feedback_times"] = 0.0
        assert_allclose(duration(off, [slow, fast], tau_p), strain / np.array([slow, fast]))


H_ICE, RHO = 0.5, 920.0
ALT = np.array([1, -1, 1, -1, 1, -1, 1, -1], float)
PAIRS = np.array([1, 1, -1, -1, 1, 1, -1, -1], float)
STEP = (np.arange(8) >= 4) - 0.5  # a jump of the pressure halfway through the window
TARGETS = [0.05, 0.01]            # unsorted on purpose: rate k is the k-th smallest
GDOT = [0.004, 0.02]              # imposed rates [1/s]
LAYER = [0.0041, 0.0195]          # mean profile slopes [1/s]
TAU = [1800.0, 2400.0]            # contact shear stress [Pa]: mu 0.3 and 0.4
FSD_INFO = {"d_a_truncated_m": 2.0, "d_a_sample_m": 1.8, "d_a_closed_form_m": 2.5, "d_min_m": 1.0, "d_max_m": 3.0}
X_OVER_H = np.array([0.125, 0.375, 0.625, 0.875])
COUNTS = np.array([2, 3, 3, 0])  # the empty top chunk's (outlier) value must not count


def _pressure(k):
    """Rate 0 holds 6000 Pa; rate 1 jumps by 1000 Pa halfway (not steady)."""
    return 6000 + 100 * ALT + (1000 * STEP if k else 0)


def write_run(d):
    """cell.json, timeseries.txt and profile_k.txt of a two-rate run, 8 window samples per rate
    (after two spin-up rows whose values must not count)."""
    d.mkdir(parents=True, exist_ok=True)
    (d / "cell.json").write_text(json.dumps({"L_x1_m": 100.0, "L_x2_0_m": 50.0, "n_rates": 2,
                                             "timeseries_per_window": 8, "pressure_target_Pa": 6000.0}))
    cols = ("step time_s rate_index phase gamma_dot_per_s strain L_x1_m L_x2_m P_xx_Nm P_yy_Nm P_xy_Nm "
            "Pk_xx_Nm Pk_yy_Nm Pk_xy_Nm erot_J phi")
    rows, step = [], 0
    for k in range(2):
        p = _pressure(k)
        L_x2 = 50.0 + 0.5 * ALT
        window = np.column_stack([
            L_x2, H_ICE * (p - 100), H_ICE * (p + 100), -H_ICE * (TAU[k] + 60 * PAIRS),  # s11 = -(p - 100), s22 = -(p + 100)
            np.full(8, H_ICE * 20), np.full(8, H_ICE * 40), np.full(8, -H_ICE * 5),  # p_k 30 Pa, tau_k 5 Pa
            100.0 * L_x2 * H_ICE * 10, 0.8 + 0.01 * ALT])  # p_rot -10 Pa, phi
        spin = np.full((2, 9), 9e3)
        for phase, block in ((0, spin), (1, window)):
            for values in block:
                step += 100
                t = step * 0.1
                rows.append([step, t, k, phase, GDOT[k], GDOT[k] * t, 100.0, *values])
    (d / "timeseries.txt").write_text(f"# {cols}\n" + "\n".join(" ".join(f"{v:.12g}" for v in r) for r in rows) + "\n")
    for k in range(2):
        lines = ["# Chunk-averaged data", "# Timestep Number-of-chunks Total-count", "# Chunk Coord1 Ncount vx"]
        for j in range(8):
            u = (LAYER[k] + 1e-4 * ALT[j]) * X_OVER_H * 50.0
            u[-1] = 99.0
            lines.append(f"{j} 4 {COUNTS.sum()}")
            lines += [f"  {c + 1} {X_OVER_H[c]} {COUNTS[c]} {u[c]:.12g}" for c in range(4)]
        (d / f"profile_{k}.txt").write_text("\n".join(lines) + "\n")
    return d


def constructed_cfg(test_cfg, **reduce_options):
    return {**test_cfg, "lees_edwards": {**test_cfg["lees_edwards"], "inertial_numbers": TARGETS},
            "reduce": {**test_cfg["reduce"], **reduce_options}}


@pytest.fixture
def constructed(tmp_path, test_cfg):
    """The constructed run, reduced (per test: each test that checks a value runs the reduction)."""
    cfg = constructed_cfg(test_cfg)
    steps, profiles = lees_edwards.reduce_run(write_run(tmp_path / "run"), FSD_INFO, cfg)
    return cfg, steps, profiles


def se8(x):
    """Standard error of the mean of an 8-sample series (its closed forms: tests/test_blocking.py)."""
    return blocking.block_standard_error(x)


def test_lees_edwards_rows_in_closed_form(constructed):
    _, steps, _ = constructed
    assert steps.theta_index.tolist() == [0, 1] and steps.theta_deg.isna().all()
    assert_allclose(steps.inertial_number_target, [0.01, 0.05])
    assert steps.n_frames.tolist() == [8, 8]
    assert_allclose(steps.window_s, 70.0)
    assert_allclose(steps.strain_window, [GDOT[0] * 70, GDOT[1] * 70])
    assert_allclose(steps.L_x2_m, 50.0)
    assert_allclose(steps.gamma_dot_per_s, GDOT)
    assert_allclose(steps.gamma_dot_se, 0.0)
    assert_allclose(steps.gamma_dot_layer_per_s, LAYER)
    assert_allclose(steps.gamma_dot_layer_se, se8(1e-4 * ALT))
    assert_allclose(steps.p_c_Pa, 6000.0)
    assert_allclose(steps.p_c_se, [se8(100 * ALT), se8(100 * ALT + 1000 * STEP)])
    assert_allclose(steps.tau_c_Pa, TAU)
    assert_allclose(steps.tau_c_se, se8(60 * PAIRS))
    assert_allclose(steps.sigma_c_11_Pa, -5900.0)
    assert_allclose(steps.sigma_c_22_Pa, -6100.0)
    assert_allclose(steps[["p_k_Pa", "tau_k_Pa", "p_rot_Pa"]].to_numpy(), [[30.0, 5.0, -10.0]] * 2)
    assert_allclose(steps.p_t_Pa, 6020.0)
    assert_allclose(steps.tau_t_Pa, np.add(TAU, 5.0))
    assert_allclose(steps.mu, [0.3, 0.4])
    assert_allclose(steps.mu_t, (np.add(TAU, 5.0)) / 6020.0)
    assert_allclose(steps.mu_se[0], se8((60 * PAIRS - 0.3 * 100 * ALT) / 6000.0))
    assert_allclose([steps.phi[0], steps.phi_se[0]], [0.8, se8(0.01 * ALT)])
    assert steps.steady.tolist() == [True, False]  # the jump of rate 1's pressure is a drift
    assert not steps.quasi_static.any()
    # I = d gamma_dot sqrt(rho / p): truncated d_a (2 m) and the layer rate by default.
    scale = np.sqrt(RHO / 6000.0)
    assert_allclose(steps.inertial_number, 2.0 * np.array(LAYER) * scale)
    assert_allclose(steps.inertial_number_boundary_rate, 2.0 * np.array(GDOT) * scale)
    assert_allclose(steps.inertial_number_sample, 1.8 * np.array(LAYER) * scale)
    assert_allclose(steps.inertial_number_closed_form, 2.5 * np.array(LAYER) * scale)
    assert_allclose(steps.sigma_22_over_p, 6100.0 / 6000.0)
    assert_allclose(steps.floes_across_layer, 25.0)
    assert steps.usable.all() and steps.pressure_held.all()
    # The wall mode's columns that have no meaning here are there, empty.
    assert steps[["v_top_mean", "v_top_var", "v_top_se", "tau_c_antisym_Pa", "v_fluct_rms_m_s"]].isna().all().all()
    assert (steps.contact_stress_source == "pressure tensor (pair) of the whole cell").all()
    assert (steps.kinetic_stress_reference == "imposed linear profile (compute temp/deform)").all()
    assert (steps.control_volume == "the whole periodic cell").all()


def test_lees_edwards_rows_have_the_steps_columns(constructed):
    from .test_reduce import STEPS_COLUMNS
    assert sorted(constructed[1]) == sorted(STEPS_COLUMNS + ["inertial_number_target", "strain_window"])


def test_lees_edwards_inertial_number_on_the_imposed_rate(tmp_path, test_cfg):
    """The imposed rate has no sampling error: I's error is half the pressure's relative one."""
    cfg = constructed_cfg(test_cfg, shear_rate="boundary")
    steps, _ = lees_edwards.reduce_run(write_run(tmp_path / "run"), FSD_INFO, cfg)
    assert_allclose(steps.inertial_number, 2.0 * np.array(GDOT) * np.sqrt(RHO / 6000.0))
    assert_allclose(steps.inertial_number_se, steps.inertial_number * 0.5 * steps.p_c_se / 6000.0)


def test_lees_edwards_profiles_in_closed_form(constructed):
    _, _, profiles = constructed
    assert list(profiles.columns) == ["theta_index", "theta_deg", "gamma_dot_per_s", "x2_over_H", "u1_m_s", "u1_se",
                                      "n_samples"]
    assert profiles.index.tolist() == list(range(8))
    assert profiles.theta_index.tolist() == [0] * 4 + [1] * 4 and profiles.theta_deg.isna().all()
    assert_allclose(profiles.gamma_dot_per_s, np.repeat(GDOT, 4))
    first = profiles[profiles.theta_index == 0]
    assert_allclose(first.x2_over_H, X_OVER_H)
    assert_allclose(first.u1_m_s[:3], LAYER[0] * X_OVER_H[:3] * 50.0)
    assert_allclose(first.u1_se[:3], 1e-4 * X_OVER_H[:3] * 50.0 * np.std(ALT, ddof=1) / np.sqrt(8))
    assert_allclose(first.n_samples, 8 * COUNTS)


def test_shear_rates_from_the_target_inertial_numbers(test_cfg):
    cfg = {**test_cfg, "lees_edwards": {**test_cfg["lees_edwards"], "inertial_numbers": TARGETS}}
    assert_allclose(lees_edwards.shear_rates_per_s(cfg, 6000.0, 2.0), [I * np.sqrt(6000.0 / RHO) / 2.0 for I in (0.01, 0.05)])


def test_profile_linearity_closed_form():
    """u = x^2 on x = 0, 1/2, 1: the best line is x - 1/12; the largest residual is 1/6."""
    profile = pd.DataFrame({"x2_over_H": [0.0, 0.5, 1.0], "u1_m_s": [0.0, 0.25, 1.0]})
    assert_allclose(lees_edwards.profile_linearity(profile, 0.1, 20.0), (1 / 6) / (0.1 * 20.0))
    profile["u1_m_s"] = 3.0 - 2.0 * profile.x2_over_H
    assert_allclose(lees_edwards.profile_linearity(profile, 0.1, 20.0), 0.0, atol=1e-12)


# ---- fix floe/remap_y (the plugin): the height change carries the floes affinely ----------------

def _remap_y_run(tmp_path, remap: int):
    from floerheo.lammps_run import run_deck
    out = tmp_path / f"remap_y_{remap}.txt"
    run_deck(REPO / "tests" / "decks" / "remap_y.lmp", {"ly_rate": -2.0, "remap": remap}, {"remap_y.txt": out},
             tmp_path / f"log_{remap}.lammps")
    return np.loadtxt(out)  # rows: start, end; ylo, L_y, y of discs 1-3, vy of disc 3, vx of disc 1


@pytest.mark.lammps
def test_remap_y_keeps_reduced_heights_and_x2_velocities(tmp_path):
    """The box shrinks from 100 m at r = -2 m/s for 5 s (about its centre). A disc at rest keeps its
    reduced height lambda = (y - ylo) / L_y; one moving at v_y has d lambda / dt = v_y / L_y(t), so
    lambda = lambda_0 + (v_y / r) ln(L_y / L_0); disc 3 crosses the x2 boundary and keeps its v_y
    (with remap v alone, fix deform gives it the box's rate as a jump: v_y - r). The box is sheared at
    gdot = 0.01/s: disc 1, at rest at lambda = 0.1, gains the change of the streaming velocity at its
    lambda, gdot lambda (L_y - L_0) = -0.01 m/s, and keeps the old profile's 0 without the fix."""
    start, end = _remap_y_run(tmp_path, 1)
    assert_allclose(end[1], 90.0, rtol=1e-9)
    lam0 = (start[2:5] - start[0]) / start[1]
    lam = (end[2:5] - end[0]) / end[1]
    expected = lam0 + np.array([0.0, 0.3, 0.4]) / -2.0 * np.log(end[1] / start[1])
    assert expected[2] > 1.0 and lam[2] < 0.1  # disc 3 crossed the top and came in at the bottom
    assert_allclose(lam[0], lam0[0], atol=1e-12)  # at rest: exactly
    # Moving: to first order in dt (the remap follows each step's drift; 1e-4 of the change here).
    assert_allclose(lam % 1.0, expected % 1.0, atol=1e-5)
    assert_allclose(end[5], 0.4, rtol=1e-12)
    assert_allclose(end[6], 0.01 * 0.1 * (90.0 - 100.0), rtol=1e-3)  # h_rate is a step behind: O(dt)
    # Without the fix the disc at rest stays where it was, and the crossing one gets the jump.
    start, end = _remap_y_run(tmp_path, 0)
    assert_allclose(end[2], start[2], atol=1e-12)
    assert_allclose(end[5], 0.4 + 2.0, rtol=1e-9)
    assert end[6] == 0.0


def test_a_drifting_friction_is_not_steady_though_its_stresses_are(tmp_path, test_cfg):
    """Rate 0 with mu = tau / p rising 2 % through the window (exactly linear) under a pressure
    alternating by +-10 %: neither tau nor p drifts beyond its noise, mu does, so the row is not
    steady (the drift test is on mu itself). The reason names each quantity that drifts."""
    from floerheo import reduce

    d = write_run(tmp_path / "run")
    head, *lines = (d / "timeseries.txt").read_text().splitlines()
    cols = head.lstrip("# ").split()
    data = np.array([line.split() for line in lines], float)
    window = (data[:, cols.index("rate_index")] == 0) & (data[:, cols.index("phase")] == 1)
    p = 6000.0 * (1 + 0.1 * ALT)
    tau = 0.3 * (1 + 0.02 * (np.arange(8) - 3.5) / 3.5) * p
    assert blocking.drift_free(p) and blocking.drift_free(tau) and not blocking.drift_free(tau / p)
    for col, value in (("P_xx_Nm", H_ICE * p), ("P_yy_Nm", H_ICE * p), ("P_xy_Nm", -H_ICE * tau)):
        data[window, cols.index(col)] = value
    # Rate 1: mu = 0.4 throughout, the pressure rising 2 % and the cell height 6 m through the window.
    window_1 = (data[:, cols.index("rate_index")] == 1) & (data[:, cols.index("phase")] == 1)
    p_1 = 6000.0 * (1 + 0.02 * (np.arange(8) - 3.5) / 3.5) + 30.0 * PAIRS
    for col, value in (("P_xx_Nm", H_ICE * p_1), ("P_yy_Nm", H_ICE * p_1), ("P_xy_Nm", -H_ICE * 0.4 * p_1)):
        data[window_1, cols.index(col)] = value
    data[window_1, cols.index("L_x2_m")] += np.linspace(0.0, 6.0, 8)
    (d / "timeseries.txt").write_text(f"{head}\n" + "\n".join(" ".join(f"{v:.12g}" for v in r) for r in data) + "\n")
    steps, _ = lees_edwards.reduce_run(d, FSD_INFO, constructed_cfg(test_cfg))
    assert_allclose(steps.p_c_Pa[0], 6000.0)
    assert steps.steady.tolist() == [False, False]
    assert steps.steady_reason.tolist() == ["mu drifts through the window",
                                            "p^c drifts through the window; L_x2 drifts through the window"]


def test_pressure_loop_time_and_its_limits_in_closed_form(test_cfg):
    """tau_p = pressure_time_inertial d_a sqrt(rho / p); a loop of exactly the smallest allowed
    spin-up (SPINUP_LOOP_TIMES_MIN feedback times) passes, and a too fast loop is refused in units
    of the inertial time."""
    cfg = {"lees_edwards": {"pressure_time_inertial": 2.5}, "floe": {"density_kg_m3": 920.0}}
    assert_allclose(lees_edwards.pressure_time_s(cfg, 6000.0, 4.0), 2.5 * 4.0 * np.sqrt(920.0 / 6000.0), rtol=1e-12)
    raw = yaml.safe_load((REPO / ".test" / "lees_edwards.yaml").read_text())
    edge = config.validate(raw)
    edge["lees_edwards"].update(spinup_feedback_times=lees_edwards.SPINUP_LOOP_TIMES_MIN)
    assert lees_edwards.preflight_problems(edge) == []
    edge["lees_edwards"].update(pressure_time_inertial=1.0)
    (problem,) = lees_edwards.preflight_problems(edge)
    assert problem.endswith("(inertial time d_a sqrt(rho/p))")


def test_resume_after_a_finished_rate_keeps_its_window_means_and_runs_the_rest(tmp_path):
    """The resume hook of a Lees-Edwards run killed after rate 0 ended: rates 1.. still to run,
    the restart's velocities are rate 0's, and window means of rates run after the restart go."""
    import shutil

    shutil.copy(REPO / "tests" / "data" / "lees_edwards" / "timeseries.txt", tmp_path / "timeseries.txt")
    (tmp_path / "window_means.txt").write_text("# rate_index P_yy_Nm\n0 1.0\n1 2.0\n2 3.0\n")
    rates = ["0.01", "0.02", "0.04"]
    deck = lees_edwards._resume_after(rates)(tmp_path)
    assert deck == {"rate_first": 1, "g_prev_first": "0.01", "gamma_dots": ["0.02", "0.04"]}
    assert (tmp_path / "window_means.txt").read_text() == "# rate_index P_yy_Nm\n0 1.0\n"
    # Killed after rate 1 ended: its last sample decides, not the earlier ones of rate 0.
    lines = (tmp_path / "timeseries.txt").read_text().splitlines(keepends=True)
    last = lines[-1].split()
    last[0], last[2] = str(int(last[0]) + 10), "1"
    (tmp_path / "timeseries.txt").write_text("".join(lines) + " ".join(last) + "\n")
    (tmp_path / "window_means.txt").write_text("# rate_index P_yy_Nm\n0 1.0\n1 2.0\n2 3.0\n")
    deck = lees_edwards._resume_after(rates)(tmp_path)
    assert deck == {"rate_first": 2, "g_prev_first": "0.02", "gamma_dots": ["0.04"]}
    assert (tmp_path / "window_means.txt").read_text() == "# rate_index P_yy_Nm\n0 1.0\n1 2.0\n"
