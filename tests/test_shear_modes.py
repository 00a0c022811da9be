"""One interface per shear mode: its outputs, knobs, run and reduction; steps.csv built once."""

import json

import numpy as np
import pytest
import yaml
import pandas as pd
from numpy.testing import assert_allclose

from floerheo import config, shear_modes

from .conftest import REPO

FSD_INFO = {"n_floes": 120, "d_a_closed_form_m": 30.0, "d_a_sample_m": 28.0, "size_span": 0.4}


def test_the_config_picks_the_mode(test_cfg):
    assert shear_modes.of(test_cfg) is shear_modes.WALL
    le = config.load(REPO / ".test" / "lees_edwards.yaml")
    assert shear_modes.of(le) is shear_modes.LEES_EDWARDS
    single, several = config.load_schema()["properties"]["shear_mode"]["oneOf"]
    assert set(shear_modes.MODES) == set(single["enum"]) == set(several["items"]["enum"])
    # A config running both modes: each mode's view picks its own; the whole config picks none.
    both = config.validate({**yaml.safe_load((REPO / ".test" / "config.yaml").read_text()),
                            "shear_mode": ["wall", "lees_edwards"]})
    assert config.shear_modes(both) == ["wall", "lees_edwards"]
    assert [shear_modes.of(config.for_mode(both, m)) for m in config.shear_modes(both)] == \
        [shear_modes.WALL, shear_modes.LEES_EDWARDS]
    with pytest.raises(ValueError, match="names several modes"):
        shear_modes.of(both)
    assert shear_modes.LEES_EDWARDS.deck_path.is_file() and shear_modes.WALL.deck_path.is_file()


def test_wall_run_writes_exactly_its_output_names(sheared_run, test_cfg):
    written = {p.name for p in sheared_run.iterdir() if p.name != "log.lammps"}
    assert written == set(shear_modes.WALL.output_names(test_cfg))
    # 3 theta steps with in-situ records (2 files), frames and contact frames, the time series and the cell.
    assert len(written) == 2 + 4 * 3


def test_wall_reduction_rows_carry_the_run_and_its_protocol(sheared_run, prepared_pack, test_cfg):
    group = config.RunGroup(1.5, 10.0, 6000.0, "A")
    steps, profiles = shear_modes.reduce_group(test_cfg, group, sheared_run, prepared_pack / "fsd.json")
    info = json.loads((prepared_pack / "fsd.json").read_text())
    assert len(steps) == 3 and list(steps.columns[:5]) == ["shear_mode", "alpha", "beta", "pressure_target_Pa",
                                                          "version"]
    assert (steps.spinup_s == 20.0).all() and (steps.window_configured_s == 40.0).all()
    assert (steps.fsd_seed == test_cfg["fsd"]["seed"]).all() and (steps.n_floes == info["n_floes"]).all()
    # The measured window spans the samples of the configured one: one sample interval shorter.
    interval = 40.0 / test_cfg["output"]["timeseries_per_window"]
    assert_allclose(steps.window_s, 40.0 - interval, rtol=0.05)
    assert (profiles.version == "A").all() and (profiles.fsd_seed == test_cfg["fsd"]["seed"]).all()


def test_lees_edwards_protocol_is_strain_over_rate():
    cfg = config.load(REPO / ".test" / "lees_edwards.yaml")
    steps = pd.DataFrame({"theta_index": [0, 1], "gamma_dot_per_s": [0.01, 0.04]})
    table = shear_modes.steps_table(cfg, config.RunGroup(1.5, 10.0, 6000.0, "B"), FSD_INFO, steps)
    # Window: window_strain / rate (1 here), and at least window_feedback_times (3 here) loop times;
    # spin-up: spinup_strain / rate (1 here), and at least spinup_feedback_times (3) loop times;
    # tau_p = 3 d sqrt(rho / p), d the sample's (no truncated d_a).
    tau_p = 3 * FSD_INFO["d_a_sample_m"] * np.sqrt(920.0 / 6000.0)
    assert_allclose(table.window_configured_s, [max(1.0 / 0.01, 3 * tau_p), max(1.0 / 0.04, 3 * tau_p)])
    assert_allclose(table.spinup_s, [1.0 / 0.01, 3 * tau_p])
    assert list(table.shear_mode) == ["lees_edwards"] * 2 and list(table.theta_index) == [0, 1]


def test_a_column_the_reduction_writes_is_kept(test_cfg):
    steps = pd.DataFrame({"n_floes": [99], "mu": [0.3]})
    table = shear_modes.steps_table(test_cfg, config.RunGroup(1.5, 10.0, 6000.0, "A"), FSD_INFO, steps)
    assert list(table.n_floes) == [99] and list(table.columns).count("n_floes") == 1
    assert np.isfinite(table.stiffness_number).all() and table.d_a_closed_form_m.iloc[0] == FSD_INFO["d_a_closed_form_m"]
