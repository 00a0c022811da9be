"""Run a LAMMPS deck, turn its failures into clear errors, publish outputs atomically.

A run happens in a scratch folder beside its outputs. Only when LAMMPS exits
cleanly are the declared outputs moved (``os.replace``, atomic on one file
system) to their final names, so a crashed or interrupted rerun never leaves a
half-written file that looks finished, nor touches an earlier finished result.
"""

from __future__ import annotations

import os
import re
import shutil
import subprocess
import sys
import tempfile
from dataclasses import dataclass
from pathlib import Path

REPO_ROOT = Path(__file__).resolve().parent.parent
INPUTS_DIR = REPO_ROOT / "inputs"


class LammpsError(RuntimeError):
    """LAMMPS failed; the message carries its error lines and the log's tail."""


@dataclass
class LammpsRun:
    log_path: Path
    log_text: str
    outputs: dict


def lmp_executable() -> str:
    """The wheel's `lmp` beside this interpreter (it sets up MPICH and plugin paths)."""
    candidate = Path(sys.executable).parent / "lmp"
    return str(candidate) if candidate.exists() else "lmp"


def command(deck: str | Path, variables: dict, mpi_tasks: int = 1, mpi: str = "mpiexec") -> list[str]:
    cmd = [lmp_executable(), "-in", str(deck), "-log", "log.lammps", "-screen", "none", "-nocite"]
    for name, value in variables.items():
        cmd += ["-var", name, *(str(v) for v in (value if isinstance(value, (list, tuple)) else [value]))]
    if mpi_tasks > 1:
        # The wheel's LAMMPS is built against MPICH: use the mpiexec of the mpich wheel beside
        # this interpreter before any other on PATH (an Open MPI mpiexec cannot start it).
        beside = Path(sys.executable).parent / mpi
        mpiexec = str(beside) if beside.exists() else (shutil.which(mpi) or mpi)
        cmd = [mpiexec, "-n", str(mpi_tasks)] + cmd
    return cmd


# LAMMPS errors that have a known cause in floe runs, and what to do about them.
_HINTS = {
    "Fix halt condition for fix-id guard": (
        "the run went unstable (blow-up guard of the deck, inputs/include/guard.lmp; the halt value says "
        "why: 1 a contact overlap beyond the limit the deck printed, in radii of the smallest floe; 2 the "
        "kinetic energy grew more than 10-fold within 2 contact times (on step 0: it starts above 10x the "
        "guard's floor); 4 NaN; sums: several): lower "
        "numerics.dt_safety, check the contact stiffness, or a floe placed or moving far out of line"),
    "Lost atoms": "floes left the box: the integration blew up or a boundary is wrong; lower numerics.dt_safety",
    "Unrecognized fix style 'floe/drag'": "the drag plugin is not built or not found: run `make plugins`",
}


def _diagnosis(log_text: str, stderr: str) -> str:
    err = [ln for ln in log_text.splitlines() if re.match(r"^(ERROR|floerheo: ERROR)", ln)]
    err += [ln for ln in stderr.splitlines() if "ERROR" in ln]
    hints = [f"diagnosis: {hint}" for key, hint in _HINTS.items() if any(key in ln for ln in err)]
    tail = "\n".join(log_text.splitlines()[-15:])
    return ("\n".join(list(dict.fromkeys(err)) + hints) or "(no ERROR line; see the log tail)") + \
        "\n--- log tail ---\n" + tail


def run_deck(deck: str | Path, variables: dict, outputs: dict[str, str | Path], log_path: str | Path,
             inputs: dict[str, str | Path] | None = None, mpi_tasks: int = 1, mpi: str = "mpiexec",
             timeout_s: float | None = None) -> LammpsRun:
    """Run ``deck`` with ``-var`` ``variables`` in a scratch folder.

    ``inputs`` maps a file name seen by the deck to a path (linked into the
    scratch folder); ``outputs`` maps a file name written by the deck to its
    final path. The LAMMPS log is kept at ``log_path`` whether the run
    succeeds or fails (a failed run's log goes to ``<log_path>.failed``).
    """
    log_path = Path(log_path)
    log_path.parent.mkdir(parents=True, exist_ok=True)
    variables = {"inputs": str(INPUTS_DIR), **variables}
    scratch = Path(tempfile.mkdtemp(prefix=".lammps-", dir=log_path.parent))
    try:
        for name, src in (inputs or {}).items():
            os.symlink(Path(src).resolve(), scratch / name)
        cmd = command(Path(deck).resolve(), variables, mpi_tasks, mpi)
        env = dict(os.environ, OMP_NUM_THREADS=os.environ.get("OMP_NUM_THREADS", "1"))
        try:
            proc = subprocess.run(cmd, cwd=scratch, capture_output=True, text=True, timeout=timeout_s, env=env)
            returncode, stderr = proc.returncode, proc.stdout + proc.stderr
        except subprocess.TimeoutExpired as exc:
            returncode, stderr = -9, f"timed out after {timeout_s} s: {exc}"
        log_file = scratch / "log.lammps"
        log_text = log_file.read_text(errors="replace") if log_file.exists() else ""
        if returncode != 0 or "\nERROR" in "\n" + log_text:
            failed = log_path.with_name(log_path.name + ".failed")
            failed.write_text(log_text + "\n--- stdout/stderr ---\n" + stderr)
            raise LammpsError(f"LAMMPS run of {Path(deck).name} failed (exit {returncode}); log: {failed}\n"
                              + _diagnosis(log_text, stderr))
        missing = [name for name in outputs if not (scratch / name).exists()]
        if missing:
            raise LammpsError(f"LAMMPS run of {Path(deck).name} finished without writing {missing}")
        for name, dest in outputs.items():
            Path(dest).parent.mkdir(parents=True, exist_ok=True)
            os.replace(scratch / name, dest)
        tmp_log = log_path.with_name(log_path.name + ".tmp")
        tmp_log.write_text(log_text)
        os.replace(tmp_log, log_path)
        return LammpsRun(log_path=log_path, log_text=log_text, outputs=dict(outputs))
    finally:
        shutil.rmtree(scratch, ignore_errors=True)


def write_atomically(path: str | Path, text: str) -> None:
    """Write a text file under a temporary name and rename it into place."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(f".{path.name}.tmp")
    tmp.write_text(text)
    os.replace(tmp, path)
