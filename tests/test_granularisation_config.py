"""Validation of granularisation configurations (floerheo/granularisation/config.py)."""

import copy

import pytest

from floerheo.config import ConfigError
from floerheo.granularisation import config

from .conftest import REPO

SHIPPED = ["config/granularisation.yaml", "config/granularisation_full.yaml", ".test/granularisation.yaml"]


@pytest.mark.parametrize("path", SHIPPED)
def test_shipped_configs_are_valid(path):
    cfg = config.load(REPO / path)
    assert cfg["experiment"] == "granularisation"
    assert cfg["joints"]["friction"] == 0.6 and cfg["numerics"]["dt_safety"] == 0.05    # defaults filled in



@pytest.mark.parametrize("change, field", [
    (lambda c: c["wind"].update(stress_Pa=[-1.0]), "wind.stress_Pa[0]"),
    (lambda c: c["wind"].update(stress_Pa=[1.0, 1.0]), "wind.stress_Pa"),
    (lambda c: c["joints"].update(friction=5.0), "joints.friction"),
    (lambda c: c["joints"].update(tensile_strength_Pa=float("nan")), "joints.tensile_strength_Pa"),
    (lambda c: c["domain"].update(width_m=10000), "domain.width_m"),
    (lambda c: c["domain"].update(coast_width_m=1000), "domain.coast_width_m"),
    (lambda c: c["ice"].update(poisson_ratio=0.5), "ice.poisson_ratio"),
    (lambda c: c.update(experiment="shear"), "experiment"),
    (lambda c: c.update(colour="blue"), "colour"),
    (lambda c: c["numerics"].update(mpi_tasks=1.5), "numerics.mpi_tasks"),
])
def test_bad_input_is_refused_naming_the_field(change, field):
    from floerheo.config import read_yaml
    raw = read_yaml(REPO / ".test/granularisation.yaml")
    for section in ("numerics", "joints", "ice", "domain"):
        raw.setdefault(section, {})
    change(raw)
    with pytest.raises(ConfigError) as err:
        config.validate(raw)
    assert field in str(err.value)


def test_wind_folders_name_the_stress():
    assert config.wind_folder(0.5) == "wind~0.5" and config.wind_folder(1.0) == "wind~1"


def test_cli_validates_a_granularisation_config(tmp_path, capsys):
    from floerheo import cli

    assert cli.main(["validate", str(REPO / "config/granularisation.yaml")]) == 0
    assert "conjugate angle 29.5 deg" in capsys.readouterr().out
    (tmp_path / "bad.yaml").write_text("experiment: granularisation\nname: x\nwind: {stress_Pa: [0]}\n")
    assert cli.main(["validate", str(tmp_path / "bad.yaml")]) == 2
    assert "wind.stress_Pa[0] = 0 is outside the allowed range (0, 10]" in capsys.readouterr().err
