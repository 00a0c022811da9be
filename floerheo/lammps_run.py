"""Run a LAMMPS deck, turn its failures into clear errors, publish outputs atomically.

A run happens in a scratch folder (``.lammps-<host>-<pid>-*``) beside its
outputs. Only when LAMMPS exits cleanly are the declared outputs moved
(``os.replace``, atomic on one file system) to their final names, so a crashed
or interrupted rerun never leaves a half-written file that looks finished, nor
touches an earlier finished result.

The scratch folder is removed on every exit path: errors, timeouts, and SIGTERM
or SIGINT (a scheduler, ``timeout``, Ctrl-C), which stop LAMMPS, remove the
folder and then end the process as the signal would have (SIGTERM: exit status
143 after the callers' own clean-up; SIGINT: KeyboardInterrupt). Only a
SIGKILL leaves a folder behind; the next run in the same place removes it once
its process is gone.

A run given a ``workdir`` (a checkpointed run, floerheo/checkpoint.py) runs there
instead: that folder survives every failure, interruption and kill, so a rerun can
resume from what it holds, and is removed only once the outputs are published.

LAMMPS splits a substituted ``${inputs}`` at spaces, so the decks' folder is
linked into the scratch folder under the space-free name ``inputs``: a checkout
whose path holds spaces works. Any other deck variable
holding a path with white space is refused before LAMMPS starts.
"""

from __future__ import annotations

import contextlib
import os
import re
import shutil
import signal
import socket
import subprocess
import sys
import tempfile
import threading
import time
from dataclasses import dataclass
from pathlib import Path

REPO_ROOT = Path(__file__).resolve().parent.parent


def _inputs_dir() -> Path:
    """The LAMMPS decks: inputs/ of the checkout (a clone, an editable install), else the copy an
    installed package carries as floerheo/inputs (pyproject.toml)."""
    checkout = REPO_ROOT / "inputs"
    return checkout if (checkout / "shear_wall.lmp").is_file() else Path(__file__).resolve().parent / "inputs"


INPUTS_DIR = _inputs_dir()
_SCRATCH_PREFIX = ".lammps-"
_STOP_GRACE_S = 10.0  # how long LAMMPS (or mpiexec and its ranks) gets to stop on SIGTERM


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


DRIVERS = ("lmp", "mpi4py")  # the wheel's lmp binary, or floerheo.lammps_mpi (the Python interface)


def command(deck: str | Path, variables: dict, mpi_tasks: int = 1, mpi: str = "mpiexec",
            driver: str = "lmp") -> list[str]:
    if driver not in DRIVERS:
        raise ValueError(f"driver = {driver!r}: one of {', '.join(DRIVERS)}")
    program = [lmp_executable()] if driver == "lmp" else [sys.executable, "-m", "floerheo.lammps_mpi"]
    cmd = program + ["-in", str(deck), "-log", "log.lammps", "-screen", "none", "-nocite"]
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
GUARD_HALT = "Fix halt condition for fix-id guard"
_HINTS = {
    GUARD_HALT: (
        "the run went unstable (blow-up guard of the deck, inputs/include/guard.lmp; the halt value says "
        "why: 1 a contact's overlap r_i + r_j - |x_i - x_j| beyond its limit, max(5 % of its smaller floe's "
        "radius, s times its larger floe's radius; the guard line below), compute floe/overlap; 2 the "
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
    if any(GUARD_HALT in ln for ln in err):  # the limits this deck's guard applied, as it printed them
        hints += [ln.replace("floerheo: ", "guard: ", 1) for ln in log_text.splitlines()
                  if ln.startswith("floerheo: blow-up guard every")][:1]
    tail = "\n".join(log_text.splitlines()[-15:])
    return ("\n".join(list(dict.fromkeys(err)) + hints) or "(no ERROR line; see the log tail)") + \
        "\n--- log tail ---\n" + tail


class _Interrupted(BaseException):
    """SIGTERM or SIGINT arrived while LAMMPS ran (BaseException: no ``except Exception`` eats it)."""

    def __init__(self, signum: int):
        super().__init__(signum)
        self.signum = signum


@contextlib.contextmanager
def _signals_interrupt():
    """Turn SIGTERM and SIGINT into :class:`_Interrupted` for the block (main thread only:
    Python takes signals there); afterwards, hand a caught signal on as it would have acted."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    caught = []

    def handler(signum, frame):
        if not caught:  # a second signal must not cut the clean-up short
            caught.append(signum)
            raise _Interrupted(signum)
    previous = {}
    for sig in (signal.SIGTERM, signal.SIGINT):
        if signal.getsignal(sig) is not signal.SIG_IGN:  # an ignored signal stays ignored
            previous[sig] = signal.signal(sig, handler)
    try:
        yield
    except _Interrupted as exc:
        for sig, old in previous.items():
            signal.signal(sig, old)
        previous = {}
        old = signal.getsignal(exc.signum)
        if callable(old):
            old(exc.signum, None)  # e.g. Python's SIGINT handler: KeyboardInterrupt
        raise SystemExit(128 + exc.signum) from None  # SIGTERM's default: end, exit status 143
    finally:
        for sig, old in previous.items():
            signal.signal(sig, old)


def _parent_pid(pid: int) -> int | None:
    """Parent of a running process, from /proc (Linux); None once it is gone (or a zombie)."""
    try:
        state, ppid = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[:2]
    except (OSError, ValueError):
        return None
    return int(ppid) if state != "Z" else None


def _descendants(pid: int) -> list[int]:
    """Live child processes of ``pid``, recursively: the wheel's `lmp` is a Python wrapper
    that starts the LAMMPS binary (or mpiexec its ranks) as its own child."""
    children: dict[int, list[int]] = {}
    for d in Path("/proc").glob("[0-9]*"):
        ppid = _parent_pid(int(d.name))
        if ppid is not None:
            children.setdefault(ppid, []).append(int(d.name))
    out, todo = [], [pid]
    while todo:
        kids = children.get(todo.pop(), [])
        out += kids
        todo += kids
    return out


def _stop(proc: subprocess.Popen) -> None:
    """Stop LAMMPS and everything it started: SIGTERM (mpiexec passes it to its ranks), then
    SIGKILL after a grace time; return once none of them runs (nothing writes to scratch)."""
    if proc.poll() is not None:
        return
    tree = [proc.pid] + _descendants(proc.pid)
    for sig in (signal.SIGTERM, signal.SIGKILL):
        for pid in tree:
            with contextlib.suppress(ProcessLookupError):
                os.kill(pid, sig)
        deadline = time.monotonic() + _STOP_GRACE_S
        while (proc.poll() is None or any(_parent_pid(pid) is not None for pid in tree)) and time.monotonic() < deadline:
            time.sleep(0.05)
        if proc.poll() is not None and not any(_parent_pid(pid) is not None for pid in tree):
            break
    proc.wait()


def run_environment(mpi_tasks: int, base: dict | None = None) -> dict:
    """The environment LAMMPS starts in. A one-rank run is an MPI singleton: it gets no PMI
    variables, since a job step launched with PMI (SLURM MpiDefault=pmi2 sets PMI_FD, PMI_RANK,
    ...) hands down a connection that belongs to the step's own task, and MPICH's MPI_Init
    aborts on it (``PMI_Init failed``). A multi-rank run gets them from its launcher."""
    env = dict(os.environ if base is None else base)
    env.setdefault("OMP_NUM_THREADS", "1")
    if mpi_tasks == 1:
        env = {k: v for k, v in env.items() if not k.startswith(("PMI_", "PMIX_"))}
    return env


def _remove_orphaned_scratch(folder: Path) -> None:
    """Remove scratch folders of this host whose process is gone (it was SIGKILLed)."""
    host = socket.gethostname()
    for d in folder.glob(f"{_SCRATCH_PREFIX}{host}-*-*"):
        pid = d.name[len(f"{_SCRATCH_PREFIX}{host}-"):].split("-")[0]
        if not pid.isdigit():
            continue
        try:
            os.kill(int(pid), 0)
        except ProcessLookupError:
            shutil.rmtree(d, ignore_errors=True)
        except PermissionError:
            pass  # alive, another user's


def _deck_variables(variables: dict) -> dict:
    """Variables as the deck sees them from its scratch folder, ``inputs`` a relative link."""
    variables = {"inputs": "inputs", **{k: v for k, v in variables.items() if k != "inputs"}}
    for name, value in variables.items():
        for v in value if isinstance(value, (list, tuple)) else [value]:
            # A path is one word to the deck; (a list of numbers in one string is meant to split)
            if (isinstance(v, Path) or "/" in str(v)) and re.search(r"\s", str(v)):
                raise ValueError(f"deck variable {name} = {str(v)!r}: a path holding white space, which "
                                 "LAMMPS splits into several words; pass it in `inputs` (linked into the "
                                 "scratch folder under a name without spaces)")
    return variables


def _earlier_logs(folder: Path) -> str:
    """LAMMPS logs of earlier attempts in a work folder (``log.lammps.<n>``), in order."""
    parts = sorted(folder.glob("log.lammps.[0-9]*"), key=lambda f: int(f.suffix[1:]))
    return "".join(f.read_text(errors="replace") + "\n" for f in parts)


def _wait(proc: subprocess.Popen, timeout_s: float | None, progress, progress_s: float):
    """proc.communicate, calling ``progress()`` every ``progress_s`` seconds while it runs."""
    deadline = None if timeout_s is None else time.monotonic() + timeout_s
    while True:
        wait_s = progress_s if progress else None
        if deadline is not None:
            wait_s = max(0.0, deadline - time.monotonic()) if wait_s is None else \
                min(wait_s, max(0.0, deadline - time.monotonic()))
        try:
            return proc.communicate(timeout=wait_s)
        except subprocess.TimeoutExpired:
            if deadline is not None and time.monotonic() >= deadline:
                raise
            progress()


def run_deck(deck: str | Path, variables: dict, outputs: dict[str, str | Path], log_path: str | Path,
             inputs: dict[str, str | Path] | None = None, mpi_tasks: int = 1, mpi: str = "mpiexec",
             timeout_s: float | None = None, workdir: str | Path | None = None, finish=None,
             progress=None, progress_s: float = 60.0, driver: str = "lmp") -> LammpsRun:
    """Run ``deck`` with ``-var`` ``variables`` in a scratch folder.

    ``inputs`` maps a file name seen by the deck to a path (linked into the
    scratch folder); ``outputs`` maps a file name written by the deck to its
    final path. The variable ``inputs`` (default: the package's decks folder)
    is linked in as ``inputs``. The LAMMPS log is kept at ``log_path`` whether
    the run succeeds or fails (a failed run's log goes to ``<log_path>.failed``,
    removed again by a later successful run).

    ``workdir``: run in this persistent folder instead of a scratch folder (kept on any
    failure, removed after publishing; its earlier attempts' logs lead the kept log);
    ``finish(folder)`` is called after a clean exit, before the outputs are published;
    ``progress(folder)`` every ``progress_s`` seconds of wall time while LAMMPS runs;
    ``driver``: ``lmp`` or ``mpi4py`` (:data:`DRIVERS`).
    """
    log_path = Path(log_path)
    log_path.parent.mkdir(parents=True, exist_ok=True)
    inputs_dir = Path(variables.get("inputs", INPUTS_DIR)).resolve()
    deck_vars = _deck_variables(variables)
    links = {"inputs": inputs_dir, **{name: Path(src).resolve() for name, src in (inputs or {}).items()}}
    if "inputs" in (inputs or {}):
        raise ValueError("'inputs' is the name of the decks' folder in the scratch folder; name the file otherwise")
    failed = log_path.with_name(log_path.name + ".failed")
    _remove_orphaned_scratch(log_path.parent)
    prefix = f"{_SCRATCH_PREFIX}{socket.gethostname()}-{os.getpid()}-"
    with _signals_interrupt():
        if workdir is None:
            scratch = Path(tempfile.mkdtemp(prefix=prefix, dir=log_path.parent))
        else:
            scratch = Path(workdir)
            scratch.mkdir(parents=True, exist_ok=True)
        published = False
        proc = None
        try:
            for name, src in links.items():
                (scratch / name).unlink(missing_ok=True)  # a link left by an earlier attempt
                os.symlink(src, scratch / name)
            cmd = command(Path(deck).resolve(), deck_vars, mpi_tasks, mpi, driver)
            proc = subprocess.Popen(cmd, cwd=scratch, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                                    text=True, env=run_environment(mpi_tasks))
            try:
                out, err = _wait(proc, timeout_s, progress and (lambda: progress(scratch)), progress_s)
                returncode, stderr = proc.returncode, out + err
            except subprocess.TimeoutExpired as exc:
                _stop(proc)
                returncode, stderr = -9, f"timed out after {timeout_s} s: {exc}"
            log_file = scratch / "log.lammps"
            log_text = log_file.read_text(errors="replace") if log_file.exists() else ""
            if returncode != 0 or "\nERROR" in "\n" + log_text:
                failed.write_text(log_text + "\n--- stdout/stderr ---\n" + stderr)
                raise LammpsError(f"LAMMPS run of {Path(deck).name} failed (exit {returncode}); log: {failed}\n"
                                  + _diagnosis(log_text, stderr))
            if finish is not None:
                finish(scratch)
            missing = [name for name in outputs if not (scratch / name).exists()]
            if missing:
                raise LammpsError(f"LAMMPS run of {Path(deck).name} finished without writing {missing}")
            for name, dest in outputs.items():
                Path(dest).parent.mkdir(parents=True, exist_ok=True)
                os.replace(scratch / name, dest)
            if workdir is not None:
                log_text = _earlier_logs(scratch) + log_text
            write_atomically(log_path, log_text)
            published = True
            failed.unlink(missing_ok=True)  # an earlier failure's log no longer describes this result
            return LammpsRun(log_path=log_path, log_text=log_text, outputs=dict(outputs))
        finally:
            if proc is not None:
                _stop(proc)
            if workdir is None or published:
                shutil.rmtree(scratch, ignore_errors=True)


def write_atomically(path: str | Path, text: str) -> None:
    """Write a text file under a temporary name and rename it into place."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(f".{path.name}.tmp")
    tmp.write_text(text)
    os.replace(tmp, path)
