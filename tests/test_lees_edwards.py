"""The rate-controlled (Lees-Edwards) shear mode on the smallest case."""

import json

import numpy as np
import pytest
from numpy.testing import assert_allclose

from floerheo import config, fsd, lees_edwards, prepare

from .conftest import REPO


@pytest.fixture(scope="module")
def le_run(tmp_path_factory):
    cfg = config.load(REPO / ".test" / "lees_edwards.yaml")
    d = tmp_path_factory.mktemp("lees_edwards")
    prepare.write_floe_set(cfg, 1.5, 10.0, d / "floes.csv", d / "fsd.json")
    prepare.prepare_pack(cfg, d / "floes.csv", d / "fsd.json", d / "prepared.data", d / "prep.log")
    group = config.RunGroup(1.5, 10.0, 6000.0, "B")
    lees_edwards.run_shear(cfg, group, d / "floes.csv", d / "fsd.json", d / "prepared.data", d / "run",
                           d / "run" / "log.lammps")
    steps, profiles = lees_edwards.reduce_run(d / "run", json.loads((d / "fsd.json").read_text()), cfg)
    return cfg, d, steps, profiles


@pytest.mark.lammps
def test_target_inertial_numbers_become_shear_rates(le_run):
    cfg, d, steps, _ = le_run
    info = json.loads((d / "fsd.json").read_text())
    rates = lees_edwards.shear_rates_per_s(cfg, 6000.0, fsd.inertial_length_m(info, cfg["reduce"]["inertial_length"])[0])
    assert_allclose(steps.gamma_dot_per_s, rates, rtol=1e-9)
    # Measured I uses the measured p^c: within the pressure tolerance of the target.
    assert_allclose(steps.inertial_number, steps.inertial_number_target, rtol=0.1)


@pytest.mark.lammps
def test_sigma22_holds_the_target_pressure(le_run):
    _, _, steps, _ = le_run
    # Tolerance 5 %: the height feedback's steady error plus window noise.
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
        slope = np.polyfit(prof.x2_over_H * row.L_x2_m, prof.u1_m_s, 1)[0]
        assert_allclose(slope, row.gamma_dot_per_s, rtol=0.15)


@pytest.mark.lammps
def test_mu_positive_and_rises_with_I(le_run):
    _, _, steps, _ = le_run
    assert np.all(steps.mu > 0) and np.all(steps.p_c_Pa > 0)
    assert steps.mu.iloc[-1] > steps.mu.iloc[0] - 2 * np.hypot(steps.mu_se.iloc[0], steps.mu_se.iloc[-1])

