"""How far a running shear job is, for its rule log: step k of n (theta step or rate),
simulated time, the fraction of its time steps done, elapsed wall time and ETA.

Read from the run's folder while LAMMPS runs (the deck's ``floerheo: theta step k`` lines
in log.lammps, the last row of timeseries.txt, the step counts of cell.json), every
``INTERVAL_S`` seconds: LAMMPS itself runs with ``-screen none``.
"""

from __future__ import annotations

import json
import logging
import re
import time
from pathlib import Path

from . import windows

log = logging.getLogger("floerheo")

INTERVAL_S = 60.0  # between progress lines of a running job [s of wall time]


def _tail_line(path: Path, chunk: int = 4096) -> str | None:
    """The last complete non-comment line of a text file, read from its end."""
    try:
        with open(path, "rb") as f:
            f.seek(0, 2)
            f.seek(max(0, f.tell() - chunk))
            lines = f.read().decode(errors="replace").split("\n")[:-1]
    except OSError:
        return None
    lines = [ln for ln in lines if ln.strip() and not ln.startswith("#")]
    return lines[-1] if lines else None


def _format_s(seconds: float) -> str:
    h, rest = divmod(int(round(seconds)), 3600)
    return f"{h}:{rest // 60:02d}:{rest % 60:02d}"


def _window_state(folder: Path) -> str:
    """The statistics-driven windows' latest decision (floerheo/windows.py): phase, strain, the
    standard error of mu against its target."""
    try:
        state = json.loads((folder / "window_state.txt").read_text())
    except (OSError, ValueError):
        return ""
    text = f", {'window' if state['phase'] else 'spin-up'} strain {state['strain']:.3g}"
    if state.get("mu_se") is not None:
        text += f", se(mu) {state['mu_se']:.3g} (target {state['mu_se_target']:g})"
    return text


class Reporter:
    """``Reporter(label)(folder)`` logs one progress line of the run in ``folder``; ``label``
    names the deck's steps as its log lines do (``theta step``, ``rate step``)."""

    def __init__(self, label: str):
        self.label = label
        self.started = time.monotonic()
        self.first_step: int | None = None  # this attempt's first step seen (a resumed run starts late)

    def line(self, folder: Path) -> str | None:
        folder = Path(folder)
        try:
            cell = json.loads((folder / "cell.json").read_text())
            log_text = (folder / "log.lammps").read_text(errors="replace")
        except (OSError, ValueError):
            return None  # not started yet
        steps = re.findall(rf"^floerheo: {self.label} (\d+):", log_text, re.M)
        row = _tail_line(folder / "timeseries.txt")
        if not steps or row is None:
            return None
        n = cell.get("n_theta", cell.get("n_rates"))
        step, time_s = int(row.split()[0]), float(row.split()[1])
        text = f"{self.label} {int(steps[-1]) + 1} of {n}, simulated time {time_s:.6g} s, step {step}"
        elapsed = time.monotonic() - self.started
        if self.first_step is None:
            self.first_step = step
        if "n_spinup" in cell and "n_window" in cell:
            # Statistics-driven phases end early: the total is the longest the run can be.
            spinup = windows.longest_spinup_steps(cell) if cell.get("stats_driven") else cell["n_spinup"]
            total = n * (spinup + cell["n_window"])
            text += f" of {'at most ' if cell.get('stats_driven') else ''}{total} ({100.0 * step / total:.1f} %)"
            rate = (step - self.first_step) / elapsed if elapsed > 0 else 0.0
            if rate > 0:
                text += f", ETA {'at most ' if cell.get('stats_driven') else ''}{_format_s((total - step) / rate)}"
        text += _window_state(folder)
        return text + f", elapsed {_format_s(elapsed)}"

    def __call__(self, folder: Path) -> None:
        text = self.line(folder)
        if text:
            log.info("progress: %s", text)
