"""Helpers shared by the benchmarks: configs, prepared packs, timed shear runs."""

from __future__ import annotations

import copy
import os
import re
import time
from pathlib import Path

import numpy as np
import pandas as pd
import yaml

from floerheo import config, prepare, results, shear
from floerheo.lammps_run import INPUTS_DIR, run_deck

REPO = Path(__file__).resolve().parent.parent


def default_raw() -> dict:
    return yaml.safe_load((REPO / "config" / "config.yaml").read_text())


def make_cfg(base: dict | None = None, **sections) -> dict:
    """Validated config from the default one with sections updated, e.g. fsd={"d_min_m": 4}."""
    raw = copy.deepcopy(base or default_raw())
    for section, values in sections.items():
        if isinstance(values, dict):
            raw.setdefault(section, {}).update(values)
        else:
            raw[section] = values
    return config.validate(raw)


def prepared(cfg: dict, alpha: float, beta: float, work: Path) -> Path:
    """Floe set and prepared pack in ``work`` (reused when already there)."""
    work.mkdir(parents=True, exist_ok=True)
    if not (work / "prepared.data").exists():
        prepare.write_floe_set(cfg, alpha, beta, work / "floes.csv", work / "fsd.json")
        prepare.prepare_pack(cfg, work / "floes.csv", work / "fsd.json", work / "prepared.data", work / "log.lammps")
    return work


def loop_times(log_text: str) -> list[tuple[float, int, int]]:
    """(seconds, steps, atoms) of every 'Loop time' line of a LAMMPS log."""
    return [(float(m.group(1)), int(m.group(3)), int(m.group(4)))
            for m in re.finditer(r"Loop time of ([0-9.eE+-]+) on (\d+) procs for (\d+) steps with (\d+) atoms", log_text)]


# A loop's 'Loop time' line (its seconds and steps) and the lines after it up to a given one.
_LOOP = r"Loop time of ([0-9.eE+-]+) on \d+ procs for (\d+) steps.*\n(?:(?!Loop time).*\n)*?"


def loop_cpu_seconds(log_text: str) -> list[tuple[float, int]]:
    """(CPU seconds, steps) of every loop of a LAMMPS log: its wall time times the CPU use
    LAMMPS printed after it (on a shared machine the wall time counts other jobs' turns too)."""
    return [(float(m.group(1)) * float(m.group(3)) / 100.0, int(m.group(2))) for m in re.finditer(
        _LOOP + r"([0-9.]+)% CPU use", log_text)]


def neighbours_per_floe(log_text: str) -> float | None:
    """Neighbour pairs per floe of a LAMMPS log's loops ('Ave neighs/atom' of a half list after
    each loop), weighted by the loops' time steps; None without any."""
    pairs = [(int(m.group(2)), float(m.group(3))) for m in re.finditer(
        _LOOP + r"Ave neighs/atom = ([0-9.eE+-]+)", log_text)]
    steps = sum(n for n, _ in pairs)
    return sum(n * k for n, k in pairs) / steps if steps else None


def host() -> str:
    """The CPU model and core count of this machine (timings compare only on one host)."""
    model = next((line.split(":", 1)[1].strip() for line in Path("/proc/cpuinfo").read_text().splitlines()
                  if line.startswith("model name")), "unknown CPU")
    return f"{model}, {os.cpu_count()} cores"


def cpu_seconds(log_text: str) -> float:
    """CPU seconds of all loops of a LAMMPS log (loop_cpu_seconds)."""
    return sum(t for t, _ in loop_cpu_seconds(log_text))


LEAN_OUTPUTS = ["timeseries.txt", "cell.json"]


def timed_shear(cfg: dict, pack: Path, out: Path, group: config.RunGroup, extra: dict | None = None,
                mpi_tasks: int = 1, publish: list[str] | None = None, deck: Path | None = None) -> dict:
    """Run the shear deck once; return its log, wall time, cell.json and the run's folder read
    through the results API (``"run"``: floerheo.results.Run, its time series with p^c, tau^c [Pa]
    and windows). ``publish``: the
    outputs to keep (default: all the config asks for; a run whose ``extra`` changes the
    theta steps or dumps should name its own, e.g. LEAN_OUTPUTS); ``deck``: a variant of
    inputs/shear_wall.lmp to run instead (its includes read from inputs/)."""
    out.mkdir(parents=True, exist_ok=True)
    radii = pd.read_csv(pack / "floes.csv").r_m
    variables = {**shear.shear_variables(cfg, group, radii), **(extra or {}), "data_in": "prepared.data"}
    t0 = time.perf_counter()
    names = shear.output_names(cfg) if publish is None else publish
    run = run_deck(deck or INPUTS_DIR / "shear_wall.lmp", variables, {n: out / n for n in names},
                   out / "log.lammps", inputs={"prepared.data": pack / "prepared.data"}, mpi_tasks=mpi_tasks,
                   driver=cfg["run"]["driver"])
    wall_s = time.perf_counter() - t0
    folder = results.Run.from_dir(out, cfg["floe"]["thickness_m"], cfg["floe"]["density_kg_m3"])
    return {"log": run.log_text, "wall_s": wall_s, "cell": folder.cell, "run": folder}


def markdown_table(frame: pd.DataFrame, columns, digits: int = 3, exact=(), missing: str | None = None) -> list[str]:
    """The lines of a markdown table of ``frame``: ``columns`` a list of its columns (headed by their
    names) or a dict column -> header; floats to ``digits`` significant digits, those in ``exact``
    in full (:g); NaN as ``missing`` (None: as any float, 'nan')."""
    headers = columns if isinstance(columns, dict) else {c: c for c in columns}

    def cell(v, c):
        if not isinstance(v, (float, np.floating)):
            return str(v)
        if missing is not None and np.isnan(v):
            return missing
        return f"{v:g}" if c in exact else f"{v:.{digits}g}"

    return (["| " + " | ".join(headers.values()) + " |", "|" + " --- |" * len(headers)]
            + ["| " + " | ".join(cell(row[c], c) for c in headers) + " |" for _, row in frame.iterrows()])


def write_markdown(folder: Path, lines: list[str]) -> None:
    """Write a benchmark's README.md and echo it."""
    text = "\n".join(lines) + "\n"
    (folder / "README.md").write_text(text)
    print(text, end="")
