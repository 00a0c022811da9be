"""Checkpoints of a shear run, and its resume after a kill.

A checkpointed run works in a folder of its own beside its outputs (``folder_for``:
``.<name>.checkpoint`` next to the output folder ``<name>``), which is no declared
output: Snakemake's clean-up of a failed job leaves it, and only a run that publishes
its outputs removes it. The deck (inputs/include/checkpoint.lmp) writes a LAMMPS
restart ``checkpoint-<step>.restart`` there at the end of every theta step or rate
and every ``run.checkpoint_minutes`` of wall time within one; its outputs (time
series, in-situ records, frames) grow in the same folder.

Started again (after kill -9, SIGTERM from a time limit, a crash), ``run`` finds the
newest complete restart, cuts every output back to the records written before that
step (later records came from the lost part of the run and are written again), and
lets the deck resume from the restart: finished theta steps are kept, not computed
again. A checkpoint made with other inputs (config values, decks, pack: ``key``) is
discarded and the run starts afresh.

What "the same" means, measured in tests/test_checkpoint.py (one rank): the finished theta
steps are kept byte for byte; a run resumed from a restart at the end of a theta step
starts as the uninterrupted run (LAMMPS starts a new ``run`` there in both: the first frame
after it has the same contacts, the floes within 1 mm) but parts from it at round-off (the
floes come back from the restart in another order, so forces are summed in another order),
and one resumed from a wall-time restart within a step follows another trajectory from that
step on (the restart's new run also recomputes the dashpot forces with full-step velocities);
the chaos of the flow amplifies both, so the resumed steps' statistics agree within their
statistical error only.
"""

from __future__ import annotations

import hashlib
import json
import logging
import re
import shutil
from pathlib import Path

from . import plugins, windows
from .lammps_run import INPUTS_DIR, run_deck

log = logging.getLogger("floerheo")

KEY = "checkpoint_key.json"
STATE = "checkpoint_state.txt"  # values the deck measured at its start: name value per line
_RESTART = re.compile(r"checkpoint-(\d+)\.restart$")
# Deck variables that change how a run is cut, not what it computes.
_NOT_IN_KEY = ("checkpoint_steps", "checkpoint_s", "checkpoint_check", "restart_step")


def folder_for(out_dir: str | Path) -> Path:
    """The checkpoint folder of a run whose outputs go to ``out_dir``."""
    out_dir = Path(out_dir)
    return out_dir.parent / f".{out_dir.name}.checkpoint"


def key(deck: Path, variables: dict, inputs: dict) -> str:
    """sha256 of what the run computes from: the deck and its includes, the floerheo plugin (its
    styles write the records a resumed run appends to), the variables and the input files' bytes."""
    h = hashlib.sha256()
    plugin = Path(plugins.PLUGIN_DIR) / "floerheoplugin.so"
    for f in [Path(deck)] + sorted((INPUTS_DIR / "include").glob("*.lmp")) + ([plugin] if plugin.is_file() else []):
        h.update(f.read_bytes())
    h.update(json.dumps({k: str(v) for k, v in variables.items() if k not in _NOT_IN_KEY},
                        sort_keys=True).encode())
    for name in sorted(inputs):
        h.update(name.encode() + Path(inputs[name]).read_bytes())
    return h.hexdigest()


def latest(folder: Path) -> tuple[Path, int] | None:
    """The newest complete restart in ``folder`` and its step (a restart still being
    written has the name checkpoint.tmp)."""
    found = [(int(m.group(1)), f) for f in Path(folder).glob("checkpoint-*.restart")
             if (m := _RESTART.search(f.name))]
    if not found:
        return None
    step, path = max(found)
    return path, step


def _complete_lines(path: Path) -> list[str]:
    """The file's lines with their newline; a last line cut short by a kill is left out."""
    lines = path.read_text().splitlines(keepends=True)
    return lines[:-1] if lines and not lines[-1].endswith("\n") else lines


def trim_timeseries(path: Path, step: int) -> None:
    """Keep the header and the rows up to and including ``step`` (fix print wrote the row of
    the restart's step before the restart; a resumed run starting on a sample step writes it
    again at its set-up, and dumps.read_timeseries reads the repeat once)."""
    kept = []
    for line in _complete_lines(path):
        if not line.startswith("#") and int(line.split()[0]) > step:
            break
        kept.append(line)
    path.write_text("".join(kept))


def trim_dump(path: Path, step: int) -> None:
    """Keep the snapshots before ``step`` (the resumed run's dump writes the one at ``step``
    again when it falls on a frame); remove the file when none is left."""
    lines = _complete_lines(path)
    end = len(lines)
    for i, line in enumerate(lines):
        if line.startswith("ITEM: TIMESTEP") and (i + 1 >= len(lines) or int(lines[i + 1]) >= step):
            end = i
            break
    if end == 0:
        path.unlink()
    else:
        path.write_text("".join(lines[:end]))


def trim_records(path: Path, step: int) -> None:
    """Keep a fix ave/time file's records before ``step`` (the resumed run's fix writes the one at
    ``step`` again when it falls on a frame): rows of one record each, or (mode vector) blocks
    headed by a "step rows" line; comment lines stay."""
    lines = _complete_lines(path)
    blocks = any(line.startswith("# TimeStep Number-of-rows") for line in lines)
    end = len(lines)
    for i, line in enumerate(lines):
        parts = line.split()
        if not line.startswith("#") and (len(parts) == 2 or not blocks) and int(parts[0]) >= step:
            end = i
            break
    path.write_text("".join(lines[:end]))


def drop_repeated_headers(path: Path) -> None:
    """A resumed run's fix print appends its title line again: keep the first only."""
    lines = path.read_text().splitlines(keepends=True)
    path.write_text("".join(lines[:1] + [ln for ln in lines[1:] if ln != lines[0]]))


def _theta_index_of(path: Path) -> int:
    """k of a per-step output ``<kind>_<k>.<ext>``."""
    return int(path.stem.rsplit("_", 1)[1])


def current_theta_step(folder: Path, step: int, state: dict) -> int:
    """The theta step a wall run's restart at ``step`` is in (the next one when the restart ends a
    step): from windows.txt (statistics-driven), else from the fixed step counts of cell.json and
    the run's first step (``state``: checkpoint_state.txt). 0 for a run without either (a
    Lees-Edwards run: its outputs are cut back whole)."""
    if (folder / windows.WINDOWS_FILE).is_file():
        return windows.resume_variables(folder)["resume_theta"]
    try:
        cell = json.loads((folder / "cell.json").read_text())
        return (step - int(state["step_0"])) // (int(cell["n_spinup"]) + int(cell["n_window"]))
    except (OSError, ValueError, KeyError):
        return 0


def resume_variables(folder: Path, run_key: str) -> dict:
    """Prepare ``folder`` for the next attempt; the deck variables that resume it (none for a
    fresh start, after which the folder is emptied)."""
    folder = Path(folder)
    key_file = folder / KEY
    found = latest(folder) if folder.is_dir() else None
    if found and key_file.is_file() and json.loads(key_file.read_text())["key"] == run_key \
            and (folder / STATE).is_file():
        restart, step = found
        for f in folder.iterdir():
            if f.name.startswith("checkpoint") and f.name not in (restart.name, KEY, STATE):
                f.unlink()  # an older restart, or one cut short while written
        if (folder / "timeseries.txt").is_file():
            trim_timeseries(folder / "timeseries.txt", step)
        if (folder / windows.WINDOWS_FILE).is_file():  # statistics-driven phases
            windows.trim_windows(folder / windows.WINDOWS_FILE, step)
        # The frames and records of the theta step the restart is in are cut back; those of the
        # steps finished before it are complete (their last frame may fall on the restart's step).
        state = dict(line.split(maxsplit=1) for line in (folder / STATE).read_text().splitlines()
                     if line.strip() and not line.startswith("#"))
        current = current_theta_step(folder, step, state)
        for dump in folder.glob("*.dump"):
            if _theta_index_of(dump) >= current:
                trim_dump(dump, step)
        for record in [*folder.glob("insitu_*.txt"), *folder.glob("bins_*.txt")]:
            if _theta_index_of(record) >= current:
                trim_records(record, step)
        if (folder / "log.lammps").is_file():  # this attempt's log follows the earlier ones
            n = len(list(folder.glob("log.lammps.[0-9]*"))) + 1
            (folder / "log.lammps").rename(folder / f"log.lammps.{n}")
        log.info("resuming from %s (step %d) in %s", restart.name, step, folder)
        return {"restart_step": step, **{k: v.strip() for k, v in state.items()}}
    if folder.is_dir():
        if found:
            log.info("discarding the checkpoint in %s: made with other inputs", folder)
        shutil.rmtree(folder)
    folder.mkdir(parents=True)
    key_file.write_text(json.dumps({"key": run_key}))
    return {}


def _finish(folder: Path) -> None:
    if (folder / "timeseries.txt").is_file():
        drop_repeated_headers(folder / "timeseries.txt")


def run(deck: Path, variables: dict, outputs: dict, log_path, inputs: dict, folder: Path,
        checkpoint_s: float, mpi_tasks: int = 1, mpi: str = "mpiexec", progress=None, progress_s: float = 60.0,
        driver: str = "lmp", resume=None):
    """Run a deck with checkpoints in ``folder``, resuming from its newest one if it holds
    one of the same inputs; the outputs are published (and the folder removed) at the end.
    ``resume(folder)``: the deck's own variables of a resume (after the outputs are cut back)."""
    extra = resume_variables(folder, key(deck, variables, inputs))
    if extra and resume is not None:
        extra.update(resume(Path(folder)))
    return run_deck(deck, {**variables, "checkpoint_steps": 1, "checkpoint_s": checkpoint_s, **extra}, outputs,
                    log_path, inputs=inputs, mpi_tasks=mpi_tasks, mpi=mpi, workdir=folder, finish=_finish,
                    progress=progress, progress_s=progress_s, driver=driver)
