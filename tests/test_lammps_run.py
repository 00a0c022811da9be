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

from floerheo import config, lammps_run, prepare, shear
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
import faulthandler, signal, sys
faulthandler.register(signal.SIGUSR1)  # where it is, should a signal go unanswered (the test asks)
# SIGINT live, as in a terminal's job, whatever started the tests (a shell's background job
# inherits SIGINT ignored, and the runner rightly leaves an ignored signal ignored).
signal.signal(signal.SIGINT, signal.default_int_handler)
sys.path.insert(0, {str(REPO)!r})
from floerheo.lammps_run import run_deck
out = sys.argv[1]
run_deck({str(DECKS / "output_steps.lmp")!r}, {{"n_spinup": 0, "n_window": 10**9, "n_out": 10000}},
         {{"frames.dump": out + "/frames.dump", "series.txt": out + "/series.txt"}}, out + "/log.lammps")
"""


def _signal_masks(pid: int) -> dict:
    """SigBlk, SigIgn and SigCgt of a process (hex masks from /proc), {} once it is gone."""
    with contextlib.suppress(OSError):
        lines = Path(f"/proc/{pid}/status").read_text().splitlines()
        return dict(line.split(":\t") for line in lines if line.startswith(("SigBlk", "SigIgn", "SigCgt")))
    return {}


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
        try:
            output = proc.communicate(timeout=60)[0]
        except subprocess.TimeoutExpired:
            status = _signal_masks(proc.pid)
            os.kill(proc.pid, signal.SIGUSR1)  # the Python stack of the runner, then give up
            time.sleep(1.0)
            os.killpg(proc.pid, signal.SIGKILL)
            pytest.fail(f"no exit 60 s after signal {signum!r} to the {whom}; the runner's signal masks {status}; "
                        f"output:\n{proc.communicate()[0]}")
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


def test_one_rank_run_ignores_a_job_steps_pmi_connection(tmp_path, monkeypatch):
    """Under SLURM with MpiDefault=pmi2 a job step hands PMI_FD (its own, closed for a child) to
    every process it starts; MPICH's singleton init used it and aborted with "PMI_Init failed"
    (measured with PMI_FD of a closed descriptor). One-rank runs start without PMI variables."""
    deck = tmp_path / "hello.lmp"
    deck.write_text('print "hello" file hello.txt\n')
    monkeypatch.setenv("PMI_FD", "57")  # no such descriptor
    monkeypatch.setenv("PMI_RANK", "0")
    monkeypatch.setenv("PMI_SIZE", "1")
    run_deck(deck, {}, {"hello.txt": tmp_path / "out.txt"}, tmp_path / "log.lammps")
    assert (tmp_path / "out.txt").read_text() == "hello\n"
    # A multi-rank launcher keeps them: its ranks need them.
    env = lammps_run.run_environment(2, {"PMI_FD": "5", "PATH": "/bin"})
    assert env["PMI_FD"] == "5" and env["OMP_NUM_THREADS"] == "1"
    assert "PMI_FD" not in lammps_run.run_environment(1, {"PMI_FD": "5", "PMIX_RANK": "0", "PATH": "/bin"})
    assert "PMIX_RANK" not in lammps_run.run_environment(1, {"PMIX_RANK": "0"})


def test_work_folder_is_kept_on_failure_and_removed_on_success(tmp_path):
    """A checkpointed run's folder (run_deck workdir) survives a failed run with what the deck
    wrote, and goes once the outputs are published; the earlier attempt's log leads the kept log."""
    work = tmp_path / ".out.checkpoint"
    deck = tmp_path / "fail.lmp"
    deck.write_text('print "partial" file partial.txt\nvariable x equal 1/0\nprint "$(v_x)"\n')
    with pytest.raises(LammpsError):
        run_deck(deck, {}, {"partial.txt": tmp_path / "partial.txt"}, tmp_path / "log.lammps", workdir=work)
    assert (work / "partial.txt").read_text() == "partial\n" and not (tmp_path / "partial.txt").exists()
    (work / "log.lammps").rename(work / "log.lammps.1")
    deck.write_text('print "done" file done.txt\n')
    run_deck(deck, {}, {"done.txt": tmp_path / "done.txt"}, tmp_path / "log.lammps", workdir=work,
             finish=lambda folder: (folder / "done.txt").write_text("finished\n"))
    assert not work.exists() and (tmp_path / "done.txt").read_text() == "finished\n"
    log = (tmp_path / "log.lammps").read_text()
    assert log.index("1/0") < log.index('print "done"')


@pytest.mark.parametrize("mpi_tasks", [1, 2])
def test_mpi4py_driver_gives_the_lmp_binarys_run(tmp_path, test_cfg, prepared_pack, mpi_tasks):
    """floerheo.lammps_mpi (LAMMPS's Python interface on an mpi4py communicator, under mpiexec
    for 2 ranks) runs the shear deck as the lmp binary does: the same time series and frames,
    byte for byte, at the same rank count (measured: also at 2 ranks); version B loads the
    drag plugin."""
    variables = shear.shear_variables(test_cfg, config.RunGroup(1.5, 10.0, 6000.0, "B"),
                                      pd.read_csv(prepared_pack / "floes.csv").r_m)
    variables.update(theta_start=20.0, n_theta=1, spinup_time=2.0, window_time=4.0, data_in="prepared.data")
    out = {}
    for driver in lammps_run.DRIVERS:
        d = tmp_path / driver
        run = run_deck(INPUTS_DIR / "shear_wall.lmp", variables,
                       {"timeseries.txt": d / "timeseries.txt", "frames_0.dump": d / "frames_0.dump"},
                       d / "log.lammps", inputs={"prepared.data": prepared_pack / "prepared.data"},
                       mpi_tasks=mpi_tasks, driver=driver)
        assert f"with {mpi_tasks} MPI tasks" in run.log_text and "fix ocean_drag mobile floe/drag" in run.log_text
        out[driver] = [(d / name).read_bytes() for name in ("timeseries.txt", "frames_0.dump")]
    assert out["mpi4py"] == out["lmp"]


def test_mpi4py_driver_reports_a_lammps_error(tmp_path):
    deck = tmp_path / "bad.lmp"
    deck.write_text("variable x equal 1/0\nprint $(v_x)\n")
    with pytest.raises(LammpsError) as exc:
        run_deck(deck, {}, {}, tmp_path / "log.lammps", mpi_tasks=2, driver="mpi4py")
    assert "Divide by 0" in str(exc.value)
    with pytest.raises(ValueError, match="driver = 'mpi': one of lmp, mpi4py"):
        lammps_run.command(deck, {}, driver="mpi")
