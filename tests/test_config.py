"""Configuration validation: every bad field is named with its value and allowed range."""

import copy

import pytest
import yaml

from floerheo import config

from .conftest import REPO


def _bad(raw, path, value):
    cfg = copy.deepcopy(raw)
    node = cfg
    for key in path[:-1]:
        node = node.setdefault(key, {})
    if value is KeyError:
        del node[path[-1]]
    else:
        node[path[-1]] = value
    with pytest.raises(config.ConfigError) as exc:
        config.validate(cfg)
    return str(exc.value)


def test_default_config_is_valid(raw_default_cfg):
    cfg = config.validate(raw_default_cfg)
    assert cfg["floe"]["youngs_modulus_Pa"] == 5.0e9  # schema default filled in
    assert len(config.run_groups(cfg)) == 8


def test_herman2022_has_252_run_groups_of_17_theta_steps():
    cfg = config.load(REPO / "config" / "herman2022.yaml")
    assert len(config.run_groups(cfg)) == 252
    thetas = config.theta_steps_deg(cfg)
    assert len(thetas) == 17 and thetas[0] == 0.0 and thetas[-1] == pytest.approx(24.0)


@pytest.mark.parametrize("path,value,expected", [
    (("sweep", "alpha"), [-1.2], "sweep.alpha[0] = -1.2 is outside the allowed range (0, 3)"),
    (("sweep", "beta_m"), [20, -5], "sweep.beta_m[1] = -5 is outside the allowed range (0, inf)"),
    (("sweep", "pressure_Pa"), [0], "sweep.pressure_Pa[0] = 0 is outside the allowed range (0, inf)"),
    (("shear", "theta_stop_deg"), 90, "shear.theta_stop_deg = 90 is outside the allowed range [0, 90)"),
    (("shear", "theta_start_deg"), -1.5, "shear.theta_start_deg = -1.5 is outside the allowed range [0, 90)"),
    (("preparation", "concentration_initial"), 1.0,
     "preparation.concentration_initial = 1.0 is outside the allowed range (0, 1)"),
    (("preparation", "concentration_final"), 0.0,
     "preparation.concentration_final = 0.0 is outside the allowed range (0, 1)"),
    (("sweep", "version"), ["C"], "sweep.version[0] = 'C' is outside the allowed range one of 'A', 'B'"),
])
def test_out_of_range_values_are_named(raw_default_cfg, path, value, expected):
    assert expected in _bad(raw_default_cfg, path, value)


def test_unknown_key_is_named_with_the_allowed_keys(raw_default_cfg):
    msg = _bad(raw_default_cfg, ("shear", "theta_max"), 24)
    assert "shear: unknown key(s) theta_max" in msg and "theta_stop_deg" in msg


def test_missing_key_is_named(raw_default_cfg):
    assert "sweep: 'alpha' is a required property" in _bad(raw_default_cfg, ("sweep", "alpha"), KeyError)


def test_all_problems_reported_at_once(raw_default_cfg):
    cfg = copy.deepcopy(raw_default_cfg)
    cfg["sweep"]["alpha"] = [-1]
    cfg["sweep"]["pressure_Pa"] = [-6000]
    with pytest.raises(config.ConfigError) as exc:
        config.validate(cfg)
    assert "sweep.alpha[0]" in str(exc.value) and "sweep.pressure_Pa[0]" in str(exc.value)


def test_cross_field_rules(raw_default_cfg):
    assert "must be >= shear.theta_start_deg" in _bad(raw_default_cfg, ("shear", "theta_start_deg"), 45)
    assert "the pack is compressed" in _bad(raw_default_cfg, ("preparation", "concentration_initial"), 0.9)


def test_run_group_paths_carry_parameters(raw_default_cfg):
    g = config.run_groups(config.validate(raw_default_cfg))[0]
    assert g.path == "alpha~1.2/beta~20/p~6000/version~A"
    assert config.RunGroup.from_wildcards("1.2", "20", "6000", "A") == g


def test_config_files_parse_as_yaml():
    for name in ("config/config.yaml", "config/herman2022.yaml", ".test/config.yaml"):
        config.validate(yaml.safe_load((REPO / name).read_text()))


def test_cli_validate(capsys, tmp_path):
    from floerheo import cli

    assert cli.main(["validate", str(REPO / "config" / "herman2022.yaml")]) == 0
    assert "252 run groups x 17 theta steps" in capsys.readouterr().out
    bad = tmp_path / "bad.yaml"
    bad.write_text((REPO / "config" / "config.yaml").read_text().replace("pressure_Pa: [6000]", "pressure_Pa: [-1]"))
    assert cli.main(["validate", str(bad)]) == 2
    assert "sweep.pressure_Pa[0] = -1 is outside the allowed range (0, inf)" in capsys.readouterr().err


def test_preflight_refuses_a_too_large_time_step(raw_default_cfg):
    msg = _bad(raw_default_cfg, ("numerics", "dt_safety"), 0.3)
    assert "numerics.dt_safety = 0.3 exceeds the stability limit 0.2" in msg


def test_preflight_refuses_a_too_soft_contact(raw_default_cfg):
    msg = _bad(raw_default_cfg, ("numerics", "stiffness_scale"), 1e-5)
    assert "stiffness number k_n/(p h) = 8.33 at sweep.pressure_Pa = 6000 is below 100" in msg
    assert "to at least 0.00012" in msg
