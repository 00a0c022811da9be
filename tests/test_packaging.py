"""An installed (non-editable) floerheo carries what it runs: the decks, the schema."""

import subprocess
import sys
from pathlib import Path

from .conftest import REPO


def test_a_wheel_carries_the_decks_and_finds_them(tmp_path):
    wheels, target = tmp_path / "wheels", tmp_path / "site"
    build = subprocess.run([sys.executable, "-m", "pip", "wheel", "--no-deps", "-q", "-w", str(wheels), str(REPO)],
                           capture_output=True, text=True)
    assert build.returncode == 0, build.stderr[-2000:]
    (wheel,) = wheels.glob("floerheo-*.whl")
    install = subprocess.run([sys.executable, "-m", "pip", "install", "--no-deps", "-q", "--target", str(target),
                              str(wheel)], capture_output=True, text=True)
    assert install.returncode == 0, install.stderr[-2000:]
    # From a folder outside the checkout, with only the installed copy on the path.
    probe = ("from floerheo import config, lammps_run; "
             "print(lammps_run.INPUTS_DIR); print(config.SCHEMA_PATH.is_file())")
    out = subprocess.run([sys.executable, "-c", probe], capture_output=True, text=True, cwd=tmp_path,
                         env={"PYTHONPATH": str(target), "PATH": "/usr/bin:/bin"})
    assert out.returncode == 0, out.stderr[-2000:]
    inputs, schema_found = out.stdout.split()
    assert Path(inputs) == target / "floerheo" / "inputs" and schema_found == "True"
    decks = {p.relative_to(REPO / "inputs") for p in (REPO / "inputs").rglob("*.lmp")}
    assert decks == {p.relative_to(Path(inputs)) for p in Path(inputs).rglob("*.lmp")}
