"""Running LAMMPS: errors reach the user, crashed reruns never touch finished results."""

import pytest

from floerheo.lammps_run import LammpsError, run_deck

from .conftest import DECKS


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
