"""Refreezing and a turned wind (floerheo/granularisation/refreeze.py)."""

import numpy as np
import pandas as pd

from floerheo.granularisation import config, refreeze, run

from .conftest import REPO


def test_refrozen_cracks_and_new_ones_are_counted_apart(tmp_path):
    cfg = config.load(REPO / ".test" / "granularisation.yaml")
    run.write_pack(cfg, tmp_path / "pack.data", tmp_path / "floes.csv", tmp_path / "joints.csv", tmp_path / "pack.json")
    run.run_wind(cfg, 2.0, tmp_path / "pack.data", tmp_path / "floes.csv", tmp_path / "first",
                 tmp_path / "first" / "log.lammps")
    none = refreeze.run_turned(cfg, 2.0, tmp_path / "first", tmp_path / "joints.csv", tmp_path / "floes.csv", 0.0,
                               tmp_path / "f0")
    full = refreeze.run_turned(cfg, 2.0, tmp_path / "first", tmp_path / "joints.csv", tmp_path / "floes.csv", 1.0,
                               tmp_path / "f1")
    assert none["refrozen"] == 0 and none["breaks_on_old_cracks"] == 0
    assert full["refrozen"] > 0 and full["joints_second_run"] == none["joints_second_run"] + full["refrozen"]
    assert full["breaks_on_old_cracks"] + full["breaks_new_cracks"] == full["breaks_second_run"]
    # every refrozen pair was a broken joint of the first run whose floes stayed close
    first = pd.read_csv(tmp_path / "first" / "breaks.txt", sep=r"\s+")
    pack, chosen = refreeze.refrozen_pack(tmp_path / "first" / "final.dump", first,
                                          pd.read_csv(tmp_path / "joints.csv"), 1.0, 1000.0,
                                          np.random.default_rng(0), 40e3, 40e3)
    assert chosen <= {tuple(sorted(p)) for p in zip(first["id_i"], first["id_j"])}
    assert len(chosen) == full["refrozen"]
