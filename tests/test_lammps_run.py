"""Running LAMMPS: errors reach the user, crashed or interrupted reruns never touch finished
results and leave no scratch behind, odd paths work."""

import contextlib
import json
import os
import shutil
import signal
import socket
import subprocess
import sys
import time
from pathlib import Path

import pandas as pd
import pytest

from floerheo import prepare
from floerheo.lammps_run import INPUTS_DIR, LammpsError, run_deck

from .conftest import DECKS, REPO


def test_success_publishes_outputs_and_log(tmp_path):
    out = tmp_path / "results" / "result.txt"
    run_deck(DECKS / "write_file.lmp", {"text": "first"}, {"result.txt": out}, tmp_path / "results" / "log.lammps")
    assert out.read_text().strip() == "first"
    assert (tmp_path / "results" / "log.lammps").exists()
    assert not list((tmp_path / "results").glob(".lammps-*"))  # scratch folder removed


def test_crashed_rerun_keeps_the_finished_result(tmp_path):
    out = tmp_path / "result.txt"
    log = tmp_path / "log.lammps"
    run_deck(DECKS / "write_file.lmp", {"text": "first"}, {"result.txt": out}, log)
    finished_log = log.read_text()
    with pytest.raises(LammpsError) as exc:
        run_deck(DECKS / "write_file.lmp", {"text": "second", "fail": 1}, {"result.txt": out}, log)
    assert "floerheo: ERROR: asked to fail" in str(exc.value)
    assert out.read_text().strip() == "first"  # the crashed run wrote 'second' only in its scratch folder
    assert log.read_text() == finished_log
    assert (tmp_path / "log.lammps.failed").exists()
    assert not list(tmp_path.glob(".lammps-*"))


def test_lammps_error_is_in_the_message(tmp_path):
    with pytest.raises(LammpsError) as exc:
        run_deck(DECKS / "lose_floe.lmp", {}, {}, tmp_path / "log.lammps")
    msg = str(exc.value)
    assert "ERROR: Lost atoms" in msg and "diagnosis: floes left the box" in msg


def test_missing_deck_output_is_an_error(tmp_path):
    with pytest.raises(LammpsError, match="without writing"):
        run_deck(DECKS / "write_file.lmp", {}, {"other.txt": tmp_path / "other.txt"}, tmp_path / "log.lammps")


def test_successful_rerun_removes_the_failed_log(tmp_path):
    out, log = tmp_path / "result.txt", tmp_path / "log.lammps"
    with pytest.raises(LammpsError):
        run_deck(DECKS / "write_file.lmp", {"fail": 1}, {"result.txt": out}, log)
    assert (tmp_path / "log.lammps.failed").exists()
    run_deck(DECKS / "write_file.lmp", {"text": "second"}, {"result.txt": out}, log)
    assert out.read_text().strip() == "second" and log.exists()
    assert not (tmp_path / "log.lammps.failed").exists()


# A python process running a long deck (two floes, outputs every 10 000 steps, 1e9 steps).
_LONG_RUN = f"""
import sys
sys.path.insert(0, {str(REPO)!r})
from floerheo.lammps_run import run_deck
out = sys.argv[1]
run_deck({str(DECKS / "output_steps.lmp")!r}, {{"n_spinup": 0, "n_window": 10**9, "n_out": 10000}},
         {{"frames.dump": out + "/frames.dump", "series.txt": out + "/series.txt"}}, out + "/log.lammps")
"""


def _running_in_group(pgid: int) -> list[str]:
    running = []
    for stat in Path("/proc").glob("[0-9]*/stat"):
        with contextlib.suppress(OSError):
            name, fields = stat.read_text().rsplit(")", 1)
            if int(fields.split()[2]) == pgid and fields.split()[0] != "Z":
                running.append(name)
    return running


@pytest.mark.parametrize("signum, whom, exit_status", [
    (signal.SIGTERM, "process group", 128 + signal.SIGTERM),
    (signal.SIGTERM, "python only", 128 + signal.SIGTERM),  # LAMMPS is stopped by the runner
    (signal.SIGINT, "process group", -signal.SIGINT),       # KeyboardInterrupt: Python ends by SIGINT
])
def test_signal_leaves_no_scratch_no_partial_outputs_no_process(tmp_path, signum, whom, exit_status):
    proc = subprocess.Popen([sys.executable, "-c", _LONG_RUN, str(tmp_path)], start_new_session=True,
                            stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    try:
        deadline = time.monotonic() + 60
        while not any(f.stat().st_size > 0 for f in tmp_path.glob(".lammps-*/frames.dump")):
            assert proc.poll() is None and time.monotonic() < deadline, proc.communicate()[0]
            time.sleep(0.05)
        (os.killpg if whom == "process group" else os.kill)(proc.pid, signum)
        output = proc.communicate(timeout=60)[0]
        assert proc.returncode == exit_status, output
        assert list(tmp_path.iterdir()) == []  # no scratch folder, no partial dump, no log
        assert _running_in_group(proc.pid) == []  # LAMMPS stopped too (a zombie is not running)
    finally:
        with contextlib.suppress(ProcessLookupError):
            os.killpg(proc.pid, signal.SIGKILL)


def test_scratch_of_a_killed_process_is_removed_by_the_next_run(tmp_path):
    dead = subprocess.run([sys.executable, "-c", "import os; print(os.getpid())"], capture_output=True, text=True)
    host = socket.gethostname()
    orphan = tmp_path / f".lammps-{host}-{int(dead.stdout)}-abc"
    alive = tmp_path / f".lammps-{host}-{os.getppid()}-abc"  # a running process's: kept
    for d in (orphan, alive):
        d.mkdir()
        (d / "frames.dump").write_text("partial")
    run_deck(DECKS / "write_file.lmp", {}, {"result.txt": tmp_path / "result.txt"}, tmp_path / "log.lammps")
    assert not orphan.exists() and alive.exists()


def test_checkout_path_with_spaces(tmp_path, test_cfg, prepared_pack):
    """The real preparation deck, its includes and its outputs all under paths with spaces."""
    inputs = Path(shutil.copytree(INPUTS_DIR, tmp_path / "a check out" / "inputs"))
    info = json.loads((prepared_pack / "fsd.json").read_text())
    radii = pd.read_csv(prepared_pack / "floes.csv").r_m
    variables = {**prepare.prepare_variables(test_cfg, radii, info["box_side_final_m"]), "inputs": inputs,
                 "data_in": "floes.data", "data_out": "prepared.data", "compress_time": 1.0}
    out = tmp_path / "my results" / "prepared.data"
    run = run_deck(inputs / "prepare.lmp", variables, {"prepared.data": out}, out.parent / "log.lammps",
                   inputs={"floes.data": prepared_pack / "prepared.data"})
    assert "floerheo: relaxed" in run.log_text and out.stat().st_size > 0


def test_path_variable_with_white_space_is_refused_before_lammps(tmp_path):
    with pytest.raises(ValueError, match="deck variable text = '/a b/c': a path holding white space"):
        run_deck(DECKS / "write_file.lmp", {"text": "/a b/c"}, {}, tmp_path / "log.lammps")
    assert not (tmp_path / "log.lammps.failed").exists()  # LAMMPS never started
