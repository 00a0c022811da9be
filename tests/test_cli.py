"""`floerheo validate`: a summary of what a valid config runs, or every problem without a traceback."""

import pytest

from floerheo import cli

from .conftest import REPO


def test_validate_summarises_a_wall_sweep(capsys):
    assert cli.main(["validate", str(REPO / "config" / "herman2022.yaml")]) == 0
    out = capsys.readouterr().out
    assert "252 run groups x 17 theta steps (0 to 24 deg)" in out
    assert "42 floe sets: 89 to 31601 floes" in out
    assert "dt = 0.02 t_c = 3.378e-05 s for the smallest floes (r = 1 m)" in out
    # The published sweep's floe sets too large for its cell are named, not refused.
    assert out.count("its rows will be flagged unusable") == 4


def test_validate_prints_what_a_lees_edwards_config_runs(capsys):
    assert cli.main(["validate", str(REPO / ".test" / "lees_edwards.yaml")]) == 0
    out = capsys.readouterr().out
    assert "2 run groups x 2 target inertial numbers (I = 0.05, 0.2; Lees-Edwards" in out
    assert "theta" not in out


@pytest.mark.parametrize("content,expected", [
    (None, "no such configuration file"),
    ("folder", "not a file"),
    ("name: [x\n", "not valid YAML"),
    ("name: a\nname: b\n", "key 'name' given twice"),
    ("{}\n", "'name' is a required property"),
    ((REPO / "config" / "config.yaml").read_text().replace("\nfidelity: quick\n", "\nfidelity: [quick]\n"),
     "fidelity = ['quick'] is outside the allowed range one of 'quick', 'standard', 'paper'"),
    ((REPO / "config" / "config.yaml").read_text().replace("pressure_Pa: [6000]", "pressure_Pa: [-1]"),
     "sweep.pressure_Pa[0] = -1 is outside the allowed range (0, inf)"),
])
def test_validate_reports_problems_with_exit_code_2(capsys, tmp_path, content, expected):
    path = tmp_path / "c.yaml"
    if content == "folder":
        path.mkdir()
    elif content is not None:
        path.write_text(content)
    assert cli.main(["validate", str(path)]) == 2
    captured = capsys.readouterr()
    assert expected in captured.err and captured.out == ""
