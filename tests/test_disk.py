"""Disk a shear run writes (floerheo/disk.py): closed form, and against a real run's files."""

import copy

import numpy as np
import pandas as pd
from numpy.testing import assert_allclose

from floerheo import config, contact, disk, preflight


def test_run_bytes_in_closed_form(raw_default_cfg):
    """Per window: frames x (in-situ row + block header + bins x bin row) and the files' comment
    lines, samples x row; frames add floes x row per frame only when the config asks for them."""
    cfg = config.validate(copy.deepcopy(raw_default_cfg))
    b = disk.RECORD_BYTES
    windows = [(100.0, 300.0)] * 12
    sizes = disk.run_bytes(cfg, 1000, windows)
    assert_allclose(sizes["records"], 12 * 30 * (b["in-situ row"] + b["bin block header"] + 12 * b["bin row"])
                    + 12 * b["records headers"])
    assert_allclose(sizes["timeseries"], 12 * 400 * (1 + 100 / 300) * b["wall time-series row"])
    assert sizes["floe_frames"] == sizes["contact_frames"] == 0.0
    cfg["output"].update(floe_frames=True, contact_frames=True)
    sizes = disk.run_bytes(cfg, 1000, windows)
    assert_allclose(sizes["floe_frames"], 12 * 30 * (b["frame header"] + 1000 * b["floe frame row"]))
    assert_allclose(sizes["contact_frames"], 12 * 30 * (b["frame header"] + 1000 * b["contact frames per floe"]))


def test_predicted_disk_of_a_real_run(sheared_run, prepared_pack, test_cfg):
    """The test config's run (frames and contacts on), every kind of file, against floerheo.disk:
    the default outputs within 5 %, the contact frames within 25 % (their size per floe, measured
    on a demo pack, differs on this softer, denser pack: bench/disk)."""
    radii = pd.read_csv(prepared_pack / "floes.csv").r_m.to_numpy()
    s = next(s for s in preflight.assess(test_cfg).floe_sets)
    assert s.n_floes == len(radii)  # the pre-flight draw is the run's floe set
    dt = contact.time_step_s(test_cfg, radii.min(), 6000.0)
    predicted = disk.run_bytes(test_cfg, len(radii), preflight._windows(test_cfg, s, 6000.0, dt))
    kinds = {"records": ("insitu_", "bins_"), "timeseries": ("timeseries",), "floe_frames": ("frames_",),
             "contact_frames": ("contacts_",), "log": ("log.lammps",)}
    for kind, prefixes in kinds.items():
        measured = sum(f.stat().st_size for f in sheared_run.iterdir() if f.name.startswith(prefixes))
        assert measured > 0
        assert_allclose(predicted[kind], measured, rtol=0.25 if kind == "contact_frames" else 0.05, err_msg=kind)
    total = sum(f.stat().st_size for f in sheared_run.iterdir())
    assert_allclose(sum(predicted.values()), total, rtol=0.1)
    assert np.isclose(predicted["cell"], (sheared_run / "cell.json").stat().st_size, rtol=0.5)
