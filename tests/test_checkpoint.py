"""Checkpoints and resume of a shear run (floerheo/checkpoint.py): a run killed mid-step
(kill -9) or mid-window (SIGTERM, as a scheduler's time limit sends) and started again
keeps its finished theta steps byte for byte and gives the remaining ones within their
statistical error of the uninterrupted run (not bit for bit: measured, see the module)."""

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
from numpy.testing import assert_allclose

import yaml

from floerheo import checkpoint, config, dumps, lees_edwards, prepare, reduce

REPO = Path(__file__).resolve().parent.parent

# One wall run of the test config (version A, the session's pack) in a subprocess.
_DRIVER = """
import sys
from pathlib import Path
from floerheo import config, shear
cfg = config.load(sys.argv[1])
pack, out = Path(sys.argv[2]), Path(sys.argv[3])
shear.run_shear(cfg, config.RunGroup(1.5, 10.0, 6000.0, "A"), pack / "floes.csv", pack / "prepared.data",
                out, out / "log.lammps", checkpoint_s=float(sys.argv[4]))
"""


# One Lees-Edwards run of three rates (version A) in a subprocess.
_LE_DRIVER = """
import sys
from pathlib import Path
from floerheo import config, lees_edwards
cfg = config.validate(config.read_yaml(sys.argv[1]))
pack, out = Path(sys.argv[2]), Path(sys.argv[3])
lees_edwards.run_shear(cfg, config.RunGroup(1.5, 10.0, 6000.0, "A"), pack / "floes.csv", pack / "fsd.json",
                       pack / "prepared.data", out, out / "log.lammps")
"""


def _start(pack: Path, out: Path, checkpoint_s: float, driver: str = _DRIVER,
           config_file: Path = REPO / ".test" / "config.yaml") -> subprocess.Popen:
    env = dict(os.environ, PYTHONPATH=str(REPO) + os.pathsep + os.environ.get("PYTHONPATH", ""))
    return subprocess.Popen([sys.executable, "-c", driver, str(config_file), str(pack), str(out), str(checkpoint_s)],
                            env=env, start_new_session=True, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                            text=True)


def _wait_for_checkpoint(folder: Path, accept, proc, timeout_s=120.0) -> int:
    """Poll until a restart whose step passes ``accept`` is complete; its step."""
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        found = checkpoint.latest(folder) if folder.is_dir() else None
        if found and accept(found[1]):
            return found[1]
        assert proc.poll() is None, f"the run ended before the checkpoint: {proc.communicate()[0][-3000:]}"
        time.sleep(0.02)
    raise AssertionError("no checkpoint in time")


def _cell(run_dir: Path) -> dict:
    return json.loads((run_dir / "cell.json").read_text())


def _rows(path: Path, theta_index: int) -> list[str]:
    return [ln for ln in path.read_text().splitlines() if not ln.startswith("#") and ln.split()[2] == str(theta_index)]


def _assert_same_statistics(resumed: Path, reference: Path, prepared_pack, test_cfg, n_se=3.0):
    """mu, p^c, phi and V_top of each theta step within n_se combined standard errors."""
    info = json.loads((prepared_pack / "fsd.json").read_text())
    a, _ = reduce.reduce_run(resumed, info, test_cfg)
    b, _ = reduce.reduce_run(reference, info, test_cfg)
    for col, se_col in (("mu", "mu_se"), ("p_c_Pa", "p_c_se"), ("phi", "phi_se"), ("v_top_mean", "v_top_se")):
        se = np.hypot(a[se_col], b[se_col])
        assert np.all(np.abs(a[col] - b[col]) <= n_se * se), (col, a[col].tolist(), b[col].tolist(), se.tolist())
    return a, b


def test_killed_mid_step_resumes_from_the_end_of_the_last_finished_step(tmp_path, sheared_run, prepared_pack,
                                                                        test_cfg):
    out = tmp_path / "run"
    folder = checkpoint.folder_for(out)
    cell = _cell(sheared_run)
    n_per = cell["n_spinup"] + cell["n_window"]
    proc = _start(prepared_pack, out, checkpoint_s=3600.0)
    _wait_for_checkpoint(folder, lambda s: s == n_per, proc)  # the end of theta step 0
    os.killpg(proc.pid, signal.SIGKILL)  # at once: inside theta step 1 (a step lasts ~0.5 s or more)
    proc.wait()
    assert not out.exists() or not list(out.iterdir())  # nothing published
    left = checkpoint.latest(folder)
    step = left[1]
    # The newest checkpoint is the end of a finished step before the last (step 0's, unless the
    # poll came late), never a state inside a step.
    assert step == n_per, f"killed after step {step // n_per - 1} ended, not inside step 1"
    rerun = _start(prepared_pack, out, checkpoint_s=3600.0)
    assert rerun.wait(timeout=300) == 0, rerun.communicate()[0][-3000:]
    assert not folder.exists()  # removed once the outputs are published
    log = (out / "log.lammps").read_text()
    # The kept log: both attempts, the second from the restart on, theta step 0 not run again.
    first, second = log.split("LAMMPS (")[1:]
    assert "floerheo: theta step 0:" in first and f"read_restart checkpoint-{step}.restart" in second
    assert "floerheo: theta step 0:" not in second and "floerheo: theta step 1:" in second
    # The finished step is kept byte for byte.
    for name in ("insitu_0.txt", "bins_0.txt", "frames_0.dump", "contacts_0.dump", "cell.json"):
        assert (out / name).read_bytes() == (sheared_run / name).read_bytes(), name
    assert _rows(out / "timeseries.txt", 0) == _rows(sheared_run / "timeseries.txt", 0)
    # The resumed steps: the same samples and frames; the history and contact lists come back
    # from the restart (the first frame after it has the same contacts, the floes within 1 mm).
    ts, ref_ts = dumps.read_timeseries(out / "timeseries.txt"), dumps.read_timeseries(sheared_run / "timeseries.txt")
    assert ts.step.tolist() == ref_ts.step.tolist()
    frames, ref_frames = dumps.read_frames(out / "frames_1.dump"), dumps.read_frames(sheared_run / "frames_1.dump")
    assert [f.step for f in frames] == [f.step for f in ref_frames]
    assert_allclose(frames[0].x_m, ref_frames[0].x_m, atol=1e-3)
    contacts = (out / "contacts_1.dump").read_text().split("ITEM: NUMBER OF ENTRIES\n")[1].split()[0]
    ref_contacts = (sheared_run / "contacts_1.dump").read_text().split("ITEM: NUMBER OF ENTRIES\n")[1].split()[0]
    assert contacts == ref_contacts
    _assert_same_statistics(out, sheared_run, prepared_pack, test_cfg)


def test_sigterm_mid_window_resumes_from_a_wall_time_checkpoint(tmp_path, sheared_run, prepared_pack, test_cfg):
    out = tmp_path / "run"
    folder = checkpoint.folder_for(out)
    cell = _cell(sheared_run)
    n_per, n_spinup = cell["n_spinup"] + cell["n_window"], cell["n_spinup"]
    # A wall-time checkpoint inside the window of theta step 1: every 0.05 s, as on an idle
    # machine that window passes in well under a second (0.3 s let it pass unseen).
    proc = _start(prepared_pack, out, checkpoint_s=0.05)
    step = _wait_for_checkpoint(folder, lambda s: n_per + n_spinup < s < 2 * n_per, proc)
    proc.send_signal(signal.SIGTERM)  # to the driver: it stops LAMMPS and ends as SIGTERM would
    assert proc.wait(timeout=60) == 128 + signal.SIGTERM
    kept = checkpoint.latest(folder)
    assert kept is not None and kept[1] >= step
    partial = _rows(folder / "timeseries.txt", 0)
    rerun = _start(prepared_pack, out, checkpoint_s=0.05)
    assert rerun.wait(timeout=300) == 0, rerun.communicate()[0][-3000:]
    log = (out / "log.lammps").read_text()
    assert f"read_restart checkpoint-{kept[1]}.restart" in log
    assert partial == _rows(out / "timeseries.txt", 0)  # rows of the step finished before the kill
    ts, ref_ts = dumps.read_timeseries(out / "timeseries.txt"), dumps.read_timeseries(sheared_run / "timeseries.txt")
    assert ts.step.tolist() == ref_ts.step.tolist()  # no sample lost or written twice
    for k in range(3):
        frames = dumps.read_frames(out / f"frames_{k}.dump")
        assert [f.step for f in frames] == [f.step for f in dumps.read_frames(sheared_run / f"frames_{k}.dump")]
        # The in-situ records too: cut back at the restart, continued on the same frame steps.
        record, _ = dumps.read_insitu_window(out, k, len(frames))
        assert record.step.tolist() == [f.step for f in frames]
    _assert_same_statistics(out, sheared_run, prepared_pack, test_cfg)


def test_lees_edwards_run_killed_mid_rate_resumes_from_the_end_of_the_last_rate(tmp_path):
    """Restarts at the end of each rate (none within one: fix deform's height feedback and its
    moving average are not in a restart). The finished rate is kept byte for byte; the resumed
    rates agree with the uninterrupted run in mu and p^c within 3 combined standard errors
    (measured: 1.2 at most; phi 3.1 in one of two rates: its height feedback restarts its
    moving average of p_yy, and a window of strain 1 holds few independent samples of phi)."""
    raw = yaml.safe_load((REPO / ".test" / "lees_edwards.yaml").read_text())
    raw["lees_edwards"]["inertial_numbers"] = [0.3, 0.6, 1.0]
    raw["sweep"]["version"] = ["A"]
    cfg = config.validate(raw)
    config_file = tmp_path / "lees_edwards.yaml"
    config_file.write_text(yaml.safe_dump(raw))
    pack = tmp_path / "pack"
    pack.mkdir()
    prepare.write_floe_set(cfg, 1.5, 10.0, pack / "floes.csv", pack / "fsd.json")
    prepare.prepare_pack(cfg, pack / "floes.csv", pack / "fsd.json", pack / "prepared.data", pack / "log.lammps")
    reference, out = tmp_path / "reference", tmp_path / "run"
    ref = _start(pack, reference, 0, _LE_DRIVER, config_file)
    assert ref.wait(timeout=300) == 0, ref.communicate()[0][-3000:]
    proc = _start(pack, out, 0, _LE_DRIVER, config_file)
    step = _wait_for_checkpoint(checkpoint.folder_for(out), lambda s: True, proc)  # the end of rate 0
    time.sleep(1.0)  # into rate 1
    os.killpg(proc.pid, signal.SIGKILL)
    proc.wait()
    rerun = _start(pack, out, 0, _LE_DRIVER, config_file)
    assert rerun.wait(timeout=300) == 0, rerun.communicate()[0][-3000:]
    log = (out / "log.lammps").read_text()
    assert f"read_restart checkpoint-{step}.restart" in log and "floerheo: rate step 0:" not in log.split("LAMMPS (")[2]
    for name in ("cell.json", "profile_0.txt"):
        assert (out / name).read_bytes() == (reference / name).read_bytes(), name
    assert _rows(out / "timeseries.txt", 0) == _rows(reference / "timeseries.txt", 0)
    means = [(d / "window_means.txt").read_text().splitlines() for d in (out, reference)]
    assert means[0][:2] == means[1][:2] and len(means[0]) == len(means[1]) == 4
    ts, ref_ts = dumps.read_timeseries(out / "timeseries.txt"), dumps.read_timeseries(reference / "timeseries.txt")
    assert ts.step.tolist() == ref_ts.step.tolist()
    info = json.loads((pack / "fsd.json").read_text())
    a, _ = lees_edwards.reduce_run(out, info, cfg)
    b, _ = lees_edwards.reduce_run(reference, info, cfg)
    for col, se_col in (("mu", "mu_se"), ("p_c_Pa", "p_c_se")):
        se = np.hypot(a[se_col], b[se_col])
        assert np.all(np.abs(a[col] - b[col]) <= 3.0 * se), (col, a[col].tolist(), b[col].tolist(), se.tolist())


def test_a_checkpoint_of_other_inputs_is_discarded(tmp_path):
    folder = tmp_path / ".run.checkpoint"
    assert checkpoint.resume_variables(folder, "key-a") == {}
    (folder / "checkpoint-100.restart").write_text("restart")
    (folder / checkpoint.STATE).write_text("L_x2_0 218.2\nstep_0 0\n")
    (folder / "timeseries.txt").write_text("# step time\n0 0\n50 1\n100 2\n150 3\n2")
    assert checkpoint.resume_variables(folder, "key-a") == {"restart_step": 100, "L_x2_0": "218.2", "step_0": "0"}
    assert (folder / "timeseries.txt").read_text() == "# step time\n0 0\n50 1\n100 2\n"
    assert checkpoint.resume_variables(folder, "key-b") == {}  # another config, deck or pack
    assert sorted(f.name for f in folder.iterdir()) == [checkpoint.KEY]


def test_key_covers_the_deck_the_variables_the_inputs_and_the_plugin(tmp_path, monkeypatch):
    """A rebuilt plugin (its computes write the records a resumed run appends to) is another key."""
    from floerheo import plugins
    from floerheo.lammps_run import INPUTS_DIR

    deck, pack = INPUTS_DIR / "shear_wall.lmp", tmp_path / "pack.data"
    pack.write_text("pack")
    monkeypatch.setattr(plugins, "PLUGIN_DIR", tmp_path)
    (tmp_path / "floerheoplugin.so").write_bytes(b"build 1")
    base = checkpoint.key(deck, {"theta": 1}, {"pack": pack})
    assert checkpoint.key(deck, {"theta": 1, "checkpoint_s": 5}, {"pack": pack}) == base  # how it is cut: same
    assert checkpoint.key(deck, {"theta": 2}, {"pack": pack}) != base
    (tmp_path / "floerheoplugin.so").write_bytes(b"build 2")
    assert checkpoint.key(deck, {"theta": 1}, {"pack": pack}) != base
    pack.write_text("other pack")
    assert len({base, checkpoint.key(deck, {"theta": 1}, {"pack": pack})}) == 2


def test_dumps_are_cut_before_the_restart_step(tmp_path):
    def block(step):
        return f"ITEM: TIMESTEP\n{step}\nITEM: NUMBER OF ATOMS\n1\nITEM: ATOMS id\n1\n"
    dump = tmp_path / "frames_1.dump"
    dump.write_text(block(100) + block(200) + block(300)[:20])  # the last cut short by a kill
    checkpoint.trim_dump(dump, 200)  # the resumed dump writes step 200 again
    assert dump.read_text() == block(100)
    checkpoint.trim_dump(dump, 50)
    assert not dump.exists()
