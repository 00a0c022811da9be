"""Fidelity levels set the speed knobs the README documents; explicit knobs win;
stiffness numbers carry across pressures."""

import pytest

from floerheo import config, contact


def _raw(**extra):
    return {"name": "t", "sweep": {"alpha": [1.4], "beta_m": [20], "pressure_Pa": [600, 6000, 60000], "version": ["A"]},
            "fsd": {"total_area_m2": 1e5}, **extra}


# The levels as the README's table documents them (bench/accuracy measured their price):
# stiffness number k_n / (p h) (None: faithful k_n = E h), dt / t_c, spin-up and window [s].
DOCUMENTED = {"quick": (800.0, 0.02, 100.0, 300.0), "standard": (2500.0, 0.02, 100.0, 600.0),
              "paper": (None, 0.02, 500.0, 1000.0)}


@pytest.mark.parametrize("level", DOCUMENTED)
def test_a_level_runs_the_documented_contact_time_step_and_windows(level):
    kappa, dt_safety, spinup, window = DOCUMENTED[level]
    cfg = config.validate(_raw(fidelity=level))
    for p in (600, 6000, 60000):
        # faithful: k_n = E h, whatever the pressure
        expected = kappa if kappa is not None else 5e9 / p
        assert contact.stiffness_number(cfg, p) == pytest.approx(expected)
    r_min = 1.0  # fsd.d_min_m default 2 m
    m_eff = 920 * 0.5 * 3.141592653589793 * r_min**2 / 2
    k_n = contact.normal_stiffness_N_m(cfg, 6000)
    assert contact.time_step_s(cfg, r_min, 6000) == pytest.approx(dt_safety * 3.141592653589793 * (m_eff / k_n) ** 0.5)
    assert (cfg["shear"]["spinup_s"], cfg["shear"]["window_s"]) == (spinup, window)


def test_explicit_knob_wins():
    cfg = config.validate(_raw(fidelity="quick", numerics={"dt_safety": 0.01}, shear={"window_s": 50.0}))
    assert cfg["numerics"]["dt_safety"] == 0.01 and cfg["shear"]["window_s"] == 50.0
    assert contact.stiffness_number(cfg, 6000) == pytest.approx(800.0)  # the level's knob where the config is silent
    assert cfg["shear"]["spinup_s"] == 100.0


def test_without_a_level_the_schema_defaults_run_faithful_stiffness():
    cfg = config.validate(_raw())
    assert contact.normal_stiffness_N_m(cfg, 6000) == pytest.approx(5e9 * 0.5)
    assert (cfg["shear"]["spinup_s"], cfg["shear"]["window_s"]) == (200.0, 400.0)


def test_stiffness_number_scales_k_n_with_pressure():
    cfg = config.validate(_raw(fidelity="quick"))
    assert contact.normal_stiffness_N_m(cfg, 60000) == pytest.approx(100 * contact.normal_stiffness_N_m(cfg, 600))
    assert contact.normal_stiffness_N_m(cfg, 6000) == pytest.approx(800 * 6000 * 0.5)


@pytest.mark.parametrize("level", ["fast", ["quick"], 1])
def test_an_unknown_level_is_named(level):
    with pytest.raises(config.ConfigError, match=r"fidelity = .* is outside the allowed range one of 'quick'"):
        config.validate(_raw(fidelity=level))


def test_explicit_stiffness_scale_overrides_the_levels_stiffness_number():
    cfg = config.validate(_raw(fidelity="quick", numerics={"stiffness_scale": 1.0}))
    assert cfg["numerics"]["stiffness_number"] is None
    assert contact.normal_stiffness_N_m(cfg, 6000) == pytest.approx(5e9 * 0.5)
