"""The stress-controlled shear cell: geometry, forcing, momentum balance, guards."""

import json

import numpy as np
import pandas as pd
import pytest
from numpy.testing import assert_allclose

from floerheo import config, contact, dumps, reduce, shear
from floerheo.lammps_run import INPUTS_DIR, LammpsError, run_deck


def test_cell_forcing_and_time_step(sheared_run, test_cfg):
    cell = json.loads((sheared_run / "cell.json").read_text())
    assert_allclose(cell["F_ext_N"], 6000.0 * test_cfg["floe"]["thickness_m"] * cell["L_x1_m"], rtol=1e-12)
    assert_allclose(cell["dt_s"], cell["dt_safety"] * cell["t_contact_s"], rtol=1e-12)
    assert cell["n_top"] > 0 and cell["n_theta"] == 3
    log = (sheared_run / "log.lammps").read_text()
    assert "dt = 0.02 t_c" in log
    assert "floe/drag" not in log.split("read_data")[1]  # version A computes no drag


def test_layers_frozen_rigid_and_sheared(sheared_run):
    frames = dumps.read_frames(sheared_run / "frames_2.dump")
    first, last = frames[0], frames[-1]
    bottom, top = first.types == 1, first.types == 3
    assert np.all(last.vx_m_s[bottom] == 0) and np.all(last.vy_m_s[bottom] == 0)
    # The top moves as one body without rotation: one velocity for all its floes.
    assert np.ptp(last.vx_m_s[top]) < 1e-6 * max(1.0, abs(last.vx_m_s[top]).max())
    assert np.all(np.abs(last.omega_rad_s[top]) < 1e-9)  # rad/s: round-off of fix rigid only
    ts = dumps.read_timeseries(sheared_run / "timeseries.txt")
    assert sorted(ts.theta_index.unique()) == [0, 1, 2]
    assert ts[ts.theta_index == 2].v_top_m_s.mean() > ts[ts.theta_index == 0].v_top_m_s.mean()


def test_reduced_momentum_balance_sigma22_holds_the_pressure(sheared_run, prepared_pack, test_cfg):
    """sigma_22 of the sheared layer balances the top force, -F_ext/(L_x1 h): with the control
    volume between the force-weighted contact lines only the layer's inertia (transients,
    kinetic stress) is left; measured -sigma^c_22/p = 0.990-1.038 on this run's 40 s windows (the
    largest where the cell flows at theta = 20 deg): within 5 %, half the flag's tolerance."""
    info = json.loads((prepared_pack / "fsd.json").read_text())
    steps, profiles = reduce.reduce_run(sheared_run, info, test_cfg)
    assert len(steps) == 3
    assert_allclose(steps.sigma_22_over_p, 1.0, atol=0.05)
    assert steps.pressure_held.all() and steps.phi_valid.all() and steps.enough_floes.all()
    assert set(steps.control_volume) == {reduce.CONTROL_VOLUME[True]}
    assert np.all(steps.p_c_Pa > 0) and np.all((steps.phi > 0.7) & (steps.phi < 0.95))
    # mu grows with the forcing angle; in creep it sits near tan(theta) p / p_c.
    assert steps.mu.iloc[2] > steps.mu.iloc[1] > steps.mu.iloc[0]
    assert np.all(steps.mu_se > 0) and np.all(np.isfinite(steps.inertial_number))
    assert set(steps.kinetic_stress_reference) == {reduce.KINETIC_REFERENCE}
    assert len(profiles) == 3 * test_cfg["reduce"]["profile_bins"]


def test_blow_up_stops_the_run_with_a_diagnosis(tmp_path, test_cfg, prepared_pack):
    radii = pd.read_csv(prepared_pack / "floes.csv").r_m
    variables = shear.shear_variables(test_cfg, config.RunGroup(1.5, 10.0, 6000.0, "A"), radii)
    # Far beyond any stable step; the deck's pre-flight limit is lifted to let it blow up.
    variables.update(dt_safety=3.0, dt_safety_max=10.0, theta_start=20.0, n_theta=1)
    with pytest.raises(LammpsError) as exc:
        run_deck(INPUTS_DIR / "shear_wall.lmp", {**variables, "data_in": "prepared.data"},
                 {"timeseries.txt": tmp_path / "timeseries.txt"}, tmp_path / "log.lammps",
                 inputs={"prepared.data": prepared_pack / "prepared.data"})
    assert "diagnosis: the run went unstable" in str(exc.value)
    assert not (tmp_path / "timeseries.txt").exists()


def test_time_step_is_a_fraction_of_the_smallest_contact_time(test_cfg, prepared_pack):
    r_min = pd.read_csv(prepared_pack / "floes.csv").r_m.min()
    dt = contact.time_step_s(test_cfg, r_min)
    m_min = contact.disc_mass_kg(r_min, test_cfg)
    assert_allclose(dt, 0.02 * np.pi * np.sqrt(m_min / 2 / (1e-3 * 5e9 * 0.5)))


def test_deck_refuses_a_too_large_time_step_before_running(tmp_path, test_cfg, prepared_pack):
    radii = pd.read_csv(prepared_pack / "floes.csv").r_m
    variables = shear.shear_variables(test_cfg, config.RunGroup(1.5, 10.0, 6000.0, "A"), radii)
    variables.update(dt_safety=0.5)
    with pytest.raises(LammpsError) as exc:
        run_deck(INPUTS_DIR / "shear_wall.lmp", {**variables, "data_in": "prepared.data"},
                 {"timeseries.txt": tmp_path / "timeseries.txt"}, tmp_path / "log.lammps",
                 inputs={"prepared.data": prepared_pack / "prepared.data"})
    assert "dt_safety = 0.5 exceeds the stability limit 0.2" in str(exc.value)
    assert "theta step 0" not in (tmp_path / "log.lammps.failed").read_text()  # refused before any step


def test_contact_stress_without_contact_frames_matches(sheared_run, prepared_pack, test_cfg, tmp_path):
    """With contact frames off, the summed stress/atom time series gives the same p^c
    (to sampling: many more samples) and tau^c = sigma_21 (the antisymmetric part apart)."""
    info = json.loads((prepared_pack / "fsd.json").read_text())
    with_contacts, _ = reduce.reduce_run(sheared_run, info, test_cfg)
    # Same run, contact frames hidden: the reduction falls back on the time series.
    lean = tmp_path / "lean"
    lean.mkdir()
    for f in sheared_run.iterdir():
        if not f.name.startswith("contacts_"):
            (lean / f.name).symlink_to(f)
    without, _ = reduce.reduce_run(lean, info, test_cfg, source="frames")
    assert set(without.contact_stress_source) == {"summed stress/atom time series"}
    assert_allclose(without.p_c_Pa, with_contacts.p_c_Pa, rtol=0.05)
    assert_allclose(without.sigma_c_22_Pa, -6000.0, rtol=0.06)
    tau_scale = np.abs(with_contacts.tau_c_Pa).max()
    assert_allclose(without.tau_c_Pa, with_contacts.tau_c_Pa - 2 * with_contacts.tau_c_antisym_Pa,
                    atol=0.05 * tau_scale)


def _one_step(directory, cfg, pack, version, theta_deg, spinup_s, window_s):
    """One theta step of the shear deck on the session's prepared pack, reduced."""
    variables = shear.shear_variables(cfg, config.RunGroup(1.5, 10.0, 6000.0, version),
                                      pd.read_csv(pack / "floes.csv").r_m)
    variables.update(theta_start=theta_deg, n_theta=1, spinup_time=spinup_s, window_time=window_s)
    names = ["timeseries.txt", "cell.json", "insitu_0.txt", "bins_0.txt", "frames_0.dump", "contacts_0.dump"]
    run_deck(INPUTS_DIR / "shear_wall.lmp", {**variables, "data_in": "prepared.data"},
             {name: directory / name for name in names}, directory / "log.lammps",
             inputs={"prepared.data": pack / "prepared.data"})
    info = json.loads((pack / "fsd.json").read_text())
    return reduce.reduce_run(directory, info, cfg, version=version)


def test_steady_flag_on_an_accelerating_and_a_creeping_cell(tmp_path, test_cfg, prepared_pack):
    """At 45 deg (far above the pack's friction) the top accelerates through the window and
    the layer carries only part of p tan(theta) (measured 0.46); at 5 deg after a 100 s
    spin-up the cell creeps steadily with the balance held over a 200 s window.

    5 deg, not 10: at 10 deg this pack sits near its yield point, where one trajectory creeps
    (var(V_top) / mean^2 = 185) and a trajectory differing at round-off flows (0.16, with
    floe2d). At 5 deg, over 6 trajectories (granular and floe2d, spin-up 80-120 s), measured
    var(V_top) / mean^2 = 41-21 000 (the flag's threshold is 1) and a momentum balance of
    0.92-0.98, all steady."""
    (tmp_path / "fast").mkdir()
    (tmp_path / "creep").mkdir()
    fast, profile = _one_step(tmp_path / "fast", test_cfg, prepared_pack, "A", 45.0, 20, 40)
    creep, _ = _one_step(tmp_path / "creep", test_cfg, prepared_pack, "A", 5.0, 100, 200)
    assert not fast.steady[0] and not fast.quasi_static[0] and fast.momentum_balance[0] < 0.7
    assert creep.steady[0] and creep.quasi_static[0]
    assert abs(creep.momentum_balance[0] - 1) < test_cfg["reduce"]["momentum_balance_tolerance"]
    # The layer rate is the slope of the window's mean profile (measured within 0.3 se, 3 %).
    ok = profile.n_samples > 0
    slope = np.polyfit(profile.x2_m[ok], profile.u1_m_s[ok], 1, w=np.sqrt(profile.n_samples[ok]))[0]
    assert abs(slope - fast.gamma_dot_layer_per_s[0]) < 2 * fast.gamma_dot_layer_se[0]
    assert_allclose(slope, fast.gamma_dot_layer_per_s[0], rtol=0.1)
    assert fast.inertial_number_layer_rate[0] == fast.inertial_number[0]
    assert_allclose(fast.inertial_number_boundary_rate[0] / fast.inertial_number[0],
                    fast.gamma_dot_per_s[0] / fast.gamma_dot_layer_per_s[0])
