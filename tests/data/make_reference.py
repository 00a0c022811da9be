"""Regenerate the reference outputs in this folder with a real, tiny LAMMPS run.

    PYTHONPATH=$PWD .venv/bin/python tests/data/make_reference.py

Writes wall/ (inputs/shear_wall.lmp: 2 theta steps, frames and contacts) and
lees_edwards/ (inputs/shear_lees_edwards.lmp: 1 shear rate). The values that
tests/test_dumps.py asserts were read from these files once (see README.md);
rerunning this script changes the files, so update those values with them.
"""

from __future__ import annotations

import shutil
import sys
import tempfile
from pathlib import Path

import yaml

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent.parent))

from floerheo import config, lees_edwards, prepare, shear  # noqa: E402

SMALL = {
    "fsd": {"total_area_m2": 6000, "d_min_m": 5.0, "d_max_box_fraction": 0.25},
    "preparation": {"concentration_initial": 0.70, "concentration_final": 0.78,
                    "compress_time_s": 20, "relax_chunk_s": 10},
}


def _cfg(path: Path, **overrides) -> dict:
    raw = yaml.safe_load(path.read_text())
    for section, values in {**SMALL, **overrides}.items():
        raw.setdefault(section, {}).update(values)
    return config.validate(raw)


def main() -> None:
    repo = HERE.parent.parent
    group = config.RunGroup(1.5, 10.0, 6000.0, "A")
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        wall = _cfg(repo / ".test" / "config.yaml",
                    shear={"theta_start_deg": 0, "theta_stop_deg": 10, "theta_step_deg": 10,
                           "spinup_s": 10, "window_s": 20},
                    output={"frames_per_window": 4, "timeseries_per_window": 20})
        prepare.write_floe_set(wall, 1.5, 10.0, tmp / "floes.csv", tmp / "fsd.json")
        prepare.prepare_pack(wall, tmp / "floes.csv", tmp / "fsd.json", tmp / "prepared.data", tmp / "prep.log")
        shear.run_shear(wall, group, tmp / "floes.csv", tmp / "prepared.data", tmp / "wall", tmp / "wall" / "log")
        le = _cfg(repo / ".test" / "lees_edwards.yaml",
                  lees_edwards={"inertial_numbers": [0.2], "spinup_strain": 0.2, "window_strain": 0.2},
                  output={"timeseries_per_window": 20})
        lees_edwards.run_shear(le, group, tmp / "floes.csv", tmp / "fsd.json", tmp / "prepared.data",
                               tmp / "lees_edwards", tmp / "lees_edwards" / "log")
        for mode, names in (("wall", shear.output_names(wall)), ("lees_edwards", lees_edwards.output_names(le))):
            (HERE / mode).mkdir(exist_ok=True)
            for name in names:
                shutil.copy(tmp / mode / name, HERE / mode / name)


if __name__ == "__main__":
    main()
