"""Readers of the shear decks' outputs, on the small committed reference run (tests/data/,
values read off the files' text) and on truncated or corrupted copies of it."""

import copy
import shutil
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from numpy.testing import assert_allclose, assert_array_equal

from floerheo import config, dumps, lees_edwards, reduce
from floerheo.dumps import TruncatedOutputError

from .conftest import DECKS, REPO, run_lmp

DATA = Path(__file__).resolve().parent / "data"
# d_min_m / d_max_m: twice the smallest and largest radius in tests/data/wall's frames.
FSD_INFO = {"d_a_closed_form_m": 20.0, "d_a_truncated_m": 20.0, "d_a_sample_m": 20.0,
            "d_min_m": 5.002, "d_max_m": 20.575}


def _copy(mode, tmp_path) -> Path:
    return Path(shutil.copytree(DATA / mode, tmp_path / mode))


def _keep_lines(path: Path, n: int) -> None:
    """Cut a file at a line boundary, keeping its first n lines (n < 0: drop the last -n)."""
    lines = path.read_text().splitlines(keepends=True)
    path.write_text("".join(lines[:n]))


def _keep_fraction(path: Path, fraction: float) -> None:
    """Cut a file anywhere (mid-line), keeping that fraction of its bytes."""
    data = path.read_bytes()
    path.write_bytes(data[:int(len(data) * fraction)])


# --- known values of the reference run ---------------------------------------------------

def test_wall_cell_and_counts():
    cell = dumps.read_cell(DATA / "wall" / "cell.json")
    assert (cell["n_theta"], cell["n_spinup"], cell["n_window"], cell["n_frame"], cell["n_timeseries"]) == \
        (2, 3743, 7488, 1872, 374)
    counts = dumps.wall_counts(cell)
    # Windows [3743, 11231] and [14974, 22462]: dumps at 3744, 5616, 7488, 9360 and
    # 14976 ... 20592; samples every 374 steps, 4114 ... 11220 and 15334 ... 22440.
    assert counts.frames == [4, 4] and counts.window_samples == [20, 20]
    assert dumps.check_run_dir(DATA / "wall") == counts


def test_frames_values_at_full_precision():
    frames = dumps.read_frames(DATA / "wall" / "frames_1.dump", expected_frames=4)
    assert [f.step for f in frames] == [14976, 16848, 18720, 20592]
    first, last = frames[0], frames[-1]
    assert_array_equal(first.ids, np.arange(1, 82))
    assert_array_equal(np.bincount(first.types), [0, 9, 66, 6])
    # Floe 1 of the first frame: "1 2 10.28741804 66.18958543 51.79932263 0 0.009751281166 ..."
    # x2 is measured from the box's lower x2 bound, 3.4857949724363080e-01 m.
    assert (first.radius_m[0], first.vx_m_s[0], first.vy_m_s[0], first.omega_rad_s[0]) == \
        (10.28741804, 0.009751281166, -0.03037431782, 0.009557320109)
    assert first.x_m[0] == 66.18958543
    assert_allclose(first.y_m[0], 51.79932263 - 3.4857949724363080e-01, rtol=0, atol=1e-14)
    # Floe 81, last in the file: "81 2 2.501225978 37.90654971 27.57189333 0 -0.01946926609 ..."
    assert (first.radius_m[80], first.x_m[80], first.vx_m_s[80]) == (2.501225978, 37.90654971, -0.01946926609)
    top = last.types == 3
    assert np.ptp(last.vx_m_s[top]) == 0.0  # one rigid body: the floes share one velocity


def test_contacts_per_frame_counts_and_values():
    contacts = dumps.read_contacts(DATA / "wall" / "contacts_1.dump", expected_frames=4)
    assert {s: len(c) for s, c in contacts.items()} == {14976: 71, 16848: 75, 18720: 76, 20592: 73}
    # First row of the last frame: "33 53 1 2 -7128.551976 -7606.738441 725.2909085 ..."
    assert_array_equal(contacts[20592][0], [33, 53, 1, 2, -7128.551976, -7606.738441, 725.2909085,
                                            -679.6965585, -5.341406385, -5.699710322])
    assert_array_equal(contacts[20592][-1][:4], [30, 2, 2, 3])


def test_timeseries_rows_and_values():
    ts = dumps.read_timeseries(DATA / "wall" / "timeseries.txt", window_samples=[20, 20])
    assert len(ts) == 61 and list(ts.columns[:4]) == ["step", "time_s", "theta_index", "phase"]
    # Rows per (theta_index, phase): spin-ups 11 (step 0 included) and 10, windows 20 each.
    assert ts.groupby(["theta_index", "phase"]).size().to_dict() == {(0, 0): 11, (0, 1): 20, (1, 0): 10, (1, 1): 20}
    row = ts[ts.step == 374].iloc[0]  # "374 0.99924792 0 0 0 0.01209902322 -0.3672343873 87.47006532 ..."
    assert (row.time_s, row.v_top_m_s, row.L_x2_m, row.S_xy_Nm) == (0.99924792, 0.01209902322, 87.47006532,
                                                                    -481006.3291)


def test_a_sample_written_twice_at_a_chunk_boundary_is_read_once(tmp_path):
    """fix print prints again at the set-up of a run that starts on a sample step (a wall-time
    checkpoint's chunk, a resume from one): the repeat, whose forces were re-evaluated at set-up,
    is dropped and the first kept; a repeat across the spin-up / window boundary stays."""
    path = _copy("wall", tmp_path) / "timeseries.txt"
    lines = path.read_text().splitlines(keepends=True)
    window_1 = [i for i, ln in enumerate(lines) if not ln.startswith("#") and ln.split()[2:4] == ["1", "1"]]
    repeat = lines[window_1[5]].split()
    repeat[-1] = "-1.0"  # the set-up's re-evaluated stress
    path.write_text("".join(lines[:window_1[5] + 1] + [" ".join(repeat) + "\n"] + lines[window_1[5] + 1:]))
    ref = dumps.read_timeseries(DATA / "wall" / "timeseries.txt", window_samples=[20, 20])
    pd.testing.assert_frame_equal(dumps.read_timeseries(path, window_samples=[20, 20]), ref)
    # The window's set-up row repeating the spin-up's last step (phase 0 -> 1) is kept.
    setup = lines[window_1[0] - 1].split()
    setup[3] = "1"
    path.write_text("".join(lines[:window_1[0]] + [" ".join(setup) + "\n"] + lines[window_1[0]:]))
    assert len(dumps.read_timeseries(path, window_samples=[20, 20])) == len(ref) + 1


def test_lees_edwards_counts_profiles_and_timeseries():
    cell = dumps.read_cell(DATA / "lees_edwards" / "cell.json")
    assert dumps.lees_edwards_counts(cell).window_samples == [20]
    ts = dumps.read_timeseries(DATA / "lees_edwards" / "timeseries.txt", window_samples=[20])
    assert len(ts) == 40 and ts.rate_index.eq(0).all()
    assert ts.iloc[-1].step == 8580 and ts.iloc[-1].phi == 0.80193458
    prof = dumps.read_chunk_profiles(DATA / "lees_edwards" / "profile_0.txt", expected_frames=20)
    assert prof.shape == (20, 10, 4)
    assert_array_equal(prof[0, 0], [1, 0.05, 9, 0.198436])   # "  1 0.05 9 0.198436"
    assert_array_equal(prof[-1, -1], [10, 0.95, 7, 1.55428])  # last line of the file
    assert dumps.check_run_dir(DATA / "lees_edwards").window_samples == [20]


@pytest.mark.lammps
def test_output_counts_are_what_lammps_writes(tmp_path):
    """Outputs every n steps land on the multiples of n in [start, end] of each run, the
    set-up step included, so a window starting on a multiple repeats the spin-up's last row."""
    for n_spinup, n_window, n_out in [(7, 10, 5), (10, 10, 5), (3, 4, 5)]:
        d = tmp_path / f"{n_spinup}_{n_window}_{n_out}"
        d.mkdir()
        run_lmp(DECKS / "output_steps.lmp", d, {"n_spinup": n_spinup, "n_window": n_window, "n_out": n_out})
        n_frames = dumps.outputs_in_run(n_spinup, n_window, n_out)
        dumps.read_timeseries(d / "series.txt", window_samples=[dumps.new_samples(n_spinup, n_window, n_out)])
        assert len(dumps.read_frames(d / "frames.dump", n_frames)) == n_frames
        assert len(dumps.read_dump(d / "contacts.dump", n_frames)) == n_frames
        assert len(dumps.read_chunk_profiles(d / "profile.txt", n_frames)) == n_frames
    assert (dumps.outputs_in_run(10, 10, 5), dumps.new_samples(10, 10, 5)) == (3, 2)


# --- truncated and corrupted copies ------------------------------------------------------

@pytest.mark.parametrize("cut, message", [
    (lambda p: _keep_lines(p, 3 * (9 + 81) + 9 + 40), "step 20592 declares 81 rows, the file ends after 40"),
    (lambda p: _keep_fraction(p, 0.6), "the last line is cut"),
    (lambda p: _keep_lines(p, 3 * (9 + 81)), "holds 3 frames, the run wrote 4"),  # at a frame boundary
    (lambda p: _keep_lines(p, 3 * (9 + 81) + 5), "no complete frame header"),
])
def test_truncated_frames_are_refused(tmp_path, cut, message):
    run = _copy("wall", tmp_path)
    cut(run / "frames_1.dump")
    with pytest.raises(TruncatedOutputError, match=message) as exc:
        dumps.check_run_dir(run)
    assert exc.value.path == run / "frames_1.dump" and "frames_1.dump" in str(exc.value)


def test_contacts_cut_at_a_line_boundary_are_refused(tmp_path):
    run = _copy("wall", tmp_path)
    _keep_lines(run / "contacts_1.dump", -2)  # two contacts of the last frame lost
    with pytest.raises(TruncatedOutputError, match="step 20592 declares 73 rows, the file ends after 71"):
        dumps.read_contacts(run / "contacts_1.dump", expected_frames=4)
    _keep_fraction(run / "contacts_0.dump", 0.999)
    with pytest.raises(TruncatedOutputError, match="contacts_0.dump: the last line is cut"):
        dumps.read_contacts(run / "contacts_0.dump")


def test_corrupted_rows_are_refused(tmp_path):
    run = _copy("wall", tmp_path)
    dump = run / "frames_1.dump"
    dump.write_text(dump.read_text().replace(" 0.009751281166 ", " ", 1))  # a value lost mid-file
    with pytest.raises(TruncatedOutputError, match="a row does not hold 10 values"):
        dumps.read_frames(dump)
    contacts = run / "contacts_1.dump"
    contacts.write_text(contacts.read_text().replace("-7128.551976", "-7128.5\x0051976"))  # a NUL byte
    with pytest.raises(TruncatedOutputError, match="contacts_1.dump: frame at step 20592: a value is not a number"):
        dumps.read_contacts(contacts)
    ts = run / "timeseries.txt"
    ts.write_text(ts.read_text().replace("0.99924792", "0.999x4792"))
    with pytest.raises(TruncatedOutputError, match="timeseries.txt: a value is not a number"):
        dumps.read_timeseries(ts)


@pytest.mark.parametrize("cut, message", [
    (lambda p: _keep_lines(p, int(0.8 * 62)), "holds 7 window samples for theta_index 1, the run wrote 20"),
    (lambda p: _keep_lines(p, 30), r"holds the theta_index values \[0\], the run wrote 0..1"),
    (lambda p: _keep_fraction(p, 0.95), "the last line is cut"),
])
def test_truncated_timeseries_is_refused(tmp_path, cut, message):
    run = _copy("wall", tmp_path)
    cut(run / "timeseries.txt")
    with pytest.raises(TruncatedOutputError, match=message):
        dumps.check_run_dir(run)


def test_truncated_cell_and_lees_edwards_outputs_are_refused(tmp_path):
    run = _copy("lees_edwards", tmp_path)
    _keep_lines(run / "cell.json", 2)
    with pytest.raises(TruncatedOutputError, match="cell.json: not valid JSON"):
        dumps.check_run_dir(run)
    shutil.copy(DATA / "lees_edwards" / "cell.json", run / "cell.json")
    prof = run / "profile_0.txt"
    prof.write_text(prof.read_text().replace("0.198436", "0.19-8436"))
    with pytest.raises(TruncatedOutputError, match="profile_0.txt: unexpected line '  1 0.05 9 0.19-8436'"):
        dumps.check_run_dir(run)
    shutil.copy(DATA / "lees_edwards" / "profile_0.txt", prof)
    _keep_lines(run / "profile_0.txt", -3)
    with pytest.raises(TruncatedOutputError, match="profile_0.txt: frame 20 holds 7 of its 10 chunks"):
        dumps.check_run_dir(run)
    _keep_lines(run / "profile_0.txt", -8)
    with pytest.raises(TruncatedOutputError, match="profile_0.txt: holds 19 frames, the run wrote 20"):
        dumps.check_run_dir(run)
    _keep_lines(run / "timeseries.txt", -1)
    with pytest.raises(TruncatedOutputError, match="timeseries.txt: holds 19 window samples for rate_index 0"):
        dumps.check_run_dir(run)


def test_reducers_refuse_truncated_runs(tmp_path, test_cfg):
    wall = _copy("wall", tmp_path)
    steps, _ = reduce.reduce_run(wall, FSD_INFO, test_cfg, source="frames")  # the intact run reduces
    assert len(steps) == 2 and (steps.n_frames == 4).all() and (steps.p_c_Pa > 0).all()
    _keep_lines(wall / "frames_1.dump", 3 * (9 + 81))
    with pytest.raises(TruncatedOutputError, match="frames_1.dump"):
        reduce.reduce_run(wall, FSD_INFO, test_cfg, source="frames")

    le_cfg = copy.deepcopy(config.load(REPO / ".test" / "lees_edwards.yaml"))
    le_cfg["lees_edwards"]["inertial_numbers"] = [0.2]  # the reference run's single rate
    le = _copy("lees_edwards", tmp_path)
    assert len(lees_edwards.reduce_run(le, FSD_INFO, le_cfg)[0]) == 1
    _keep_lines(le / "timeseries.txt", 30)
    with pytest.raises(TruncatedOutputError, match="timeseries.txt"):
        lees_edwards.reduce_run(le, FSD_INFO, le_cfg)
