"""Progress lines of a running shear job (floerheo/progress.py) in its log."""

import json
import logging
import re
import time

from floerheo import config, progress, shear


def test_a_running_shear_job_reports_its_step_time_and_eta(tmp_path, test_cfg, prepared_pack, monkeypatch, caplog):
    # An interval well below the run's ~2 s (the lean cell runs the test config's 3 theta steps in
    # about that): several lines, each at most every interval.
    interval = 0.1
    monkeypatch.setattr(progress, "INTERVAL_S", interval)
    caplog.set_level(logging.INFO, logger="floerheo")
    start = time.monotonic()
    shear.run_shear(test_cfg, config.RunGroup(1.5, 10.0, 6000.0, "A"), prepared_pack / "floes.csv",
                    prepared_pack / "prepared.data", tmp_path, tmp_path / "log.lammps")
    elapsed = time.monotonic() - start
    cell = json.loads((tmp_path / "cell.json").read_text())
    total = 3 * (cell["n_spinup"] + cell["n_window"])
    pattern = (rf"progress: theta step (\d) of 3, simulated time ([\d.e+-]+) s, step (\d+) of {total} "
               r"\(([\d.]+) %\)(, ETA \d+:\d\d:\d\d)?, elapsed \d+:\d\d:\d\d$")
    lines = [r.getMessage() for r in caplog.records if r.getMessage().startswith("progress:")]
    found = [re.match(pattern, ln) for ln in lines]
    assert len(lines) >= 2 and all(found), lines
    # At a modest interval, not every step; steps and simulated time only grow.
    assert len(lines) <= elapsed / interval + 1
    steps = [int(m.group(3)) for m in found]
    assert steps == sorted(steps) and steps[-1] < total
    for m in found:
        assert abs(float(m.group(2)) - int(m.group(3)) * cell["dt_s"]) <= 5e-6 * float(m.group(2)) + 1e-12  # 6 digits
        assert abs(float(m.group(4)) - 100 * int(m.group(3)) / total) < 0.06
    assert any(m.group(5) for m in found[1:])  # an ETA once a rate is measured


def test_a_statistics_driven_job_reports_its_strain_and_the_standard_error_of_mu(tmp_path):
    """The line of a statistics-driven run (floerheo/windows.py): its total is an upper bound,
    and the latest decision's strain and se(mu) against the target follow."""
    (tmp_path / "cell.json").write_text(json.dumps({"n_theta": 2, "n_spinup": 95, "n_frame": 20,
                                                    "n_window": 400, "stats_driven": 1}))
    (tmp_path / "log.lammps").write_text("floerheo: theta step 0: theta = 30 deg\n")
    (tmp_path / "timeseries.txt").write_text("# step time_s\n250 2.5\n")
    (tmp_path / "window_state.txt").write_text(json.dumps({"step": 250, "theta_index": 0, "phase": 1, "strain": 0.4321,
                                                           "mu_se": 0.01234, "mu_se_target": 0.01}))
    line = progress.Reporter("theta step").line(tmp_path)
    assert line.startswith("theta step 1 of 2, simulated time 2.5 s, step 250 of at most 1000 (25.0 %)")
    assert ", window strain 0.432, se(mu) 0.0123 (target 0.01), elapsed 0:00:00" in line
