"""Fidelity levels fill in their knobs; explicit knobs win; stiffness numbers carry across pressures."""

import pytest

from floerheo import config, contact, fidelity


def _raw(**extra):
    return {"name": "t", "sweep": {"alpha": [1.4], "beta_m": [20], "pressure_Pa": [600, 6000, 60000], "version": ["A"]},
            "fsd": {"total_area_m2": 1e5}, **extra}


def test_level_fills_knobs():
    cfg = config.validate(_raw(fidelity="standard"))
    assert cfg["numerics"]["stiffness_number"] == fidelity.LEVELS["standard"]["numerics"]["stiffness_number"]
    assert cfg["shear"]["window_s"] == fidelity.LEVELS["standard"]["shear"]["window_s"]


def test_explicit_knob_wins():
    cfg = config.validate(_raw(fidelity="quick", numerics={"dt_safety": 0.01}))
    assert cfg["numerics"]["dt_safety"] == 0.01
    assert cfg["numerics"]["stiffness_number"] == 800.0


def test_stiffness_number_gives_the_same_kappa_at_every_pressure():
    cfg = config.validate(_raw(fidelity="quick"))
    for p in (600, 6000, 60000):
        assert contact.stiffness_number(cfg, p) == pytest.approx(800.0)
    assert contact.normal_stiffness_N_m(cfg, 60000) == pytest.approx(100 * contact.normal_stiffness_N_m(cfg, 600))


def test_paper_level_is_faithful():
    cfg = config.validate(_raw(fidelity="paper"))
    assert contact.normal_stiffness_N_m(cfg, 6000) == pytest.approx(5e9 * 0.5)


def test_unknown_level_is_named():
    with pytest.raises(config.ConfigError, match="fidelity = 'fast' is outside the allowed range one of 'quick'"):
        config.validate(_raw(fidelity="fast"))


def test_explicit_stiffness_scale_overrides_the_levels_stiffness_number():
    cfg = config.validate(_raw(fidelity="quick", numerics={"stiffness_scale": 1.0}))
    assert cfg["numerics"]["stiffness_number"] is None
    assert contact.normal_stiffness_N_m(cfg, 6000) == pytest.approx(5e9 * 0.5)
