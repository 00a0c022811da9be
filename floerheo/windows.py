"""Statistics-driven run length of the wall cell's theta steps (config ``stats``, wall mode).

With ``stats.mu_se_target`` set, each theta step's spin-up and averaging window end when the
statistics say so, not after fixed seconds; ``shear.spinup_s`` and ``shear.window_s`` become
their longest. Decided every frame interval (n_frame steps) from the rows of the time series
written so far (the layer's summed contact stress and the top body's V_top, L_x2), by the
rules of :func:`spinup_decision` and :func:`window_decision`; the strain is the boundary's,
integral of V_top / L_x2 dt (as gamma_dot of reduce.window_row).

Spin-up ends (reason recorded in windows.txt and in the row):
  ``drift_free``  the layer has sheared ``stats.spinup_strain`` and mu over the spin-up's second
                  half shows no drift (blocking.drift_free: trend within 2 standard errors);
  ``no_flow``     after a quarter of shear.spinup_s the strain rate so far would not shear the
                  layer ``stats.spinup_strain`` within shear.spinup_s + shear.window_s: the step
                  does not flow (its mu is set by theta, not by a flow; not the same test as the
                  row's ``quasi_static``, V_top's fluctuations beyond its mean);
  ``time_max``    shear.spinup_s has passed.
Window ends, after at least ``stats.min_frames`` frames:
  ``se_target``   the block standard error of mu (blocking.ratio_standard_error of tau^c over
                  p^c, on the rows thinned to one per frame, the sampling of the row's own se)
                  is at most ``stats.mu_se_target`` and the window has sheared
                  ``stats.window_strain_min``;
  ``strain_max``  the window has sheared ``stats.window_strain_max``;
  ``no_flow``     the spin-up ended on no flow and the window, at its least length, still does
                  not flow by the same test on its own strain and time: it stops there;
  ``time_max``    shear.window_s has passed.
Windows bounded in strain give every pressure the same statistics per unit of strain.

The decisions run inside LAMMPS's run through the mpi4py driver (floerheo/lammps_mpi.py): the
deck (inputs/include/theta_steps_stats.lmp) defines ``fix window_stats external pf/callback``,
whose callback (:class:`WindowStats`) reads the new time-series rows on rank 0, decides, and
broadcasts the decision; every rank sets the same internal variables (``phase_done``,
``end_reason``), and ``fix halt`` ends the phase on all ranks at once. Every decision is a function
of the time-series rows alone, so a run resumed from a checkpoint decides the same way on the
rows it shares with the interrupted one.
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from . import blocking

SPINUP_REASONS = {1: "drift_free", 2: "time_max", 3: "no_flow"}
WINDOW_REASONS = {1: "se_target", 2: "strain_max", 3: "time_max", 4: "no_flow"}
CONTINUE = 0
NO_FLOW_TEST_FRACTION = 0.25  # of shear.spinup_s: the no-flow test starts then
WINDOWS_FILE = "windows.txt"
STATE_FILE = "window_state.txt"  # the latest decision's numbers, for the progress lines


@dataclass
class Rules:
    """The config's stats section and the longest phases [s]."""
    mu_se_target: float
    spinup_strain: float
    window_strain_min: float
    window_strain_max: float
    min_frames: int
    spinup_s: float
    window_s: float

    @classmethod
    def from_config(cls, cfg: dict) -> "Rules":
        st, sh = cfg["stats"], cfg["shear"]
        return cls(st["mu_se_target"], st["spinup_strain"], st["window_strain_min"], st["window_strain_max"],
                   st["min_frames"], sh["spinup_s"], sh["window_s"])

    @classmethod
    def from_deck(cls, value) -> "Rules":
        """The rules a deck was given (deck_variables; spinup_time and window_time are the deck's
        shear.spinup_s and shear.window_s), from ``value(name)``: a deck variable's value."""
        return cls(float(value("mu_se_target")), float(value("spinup_strain")), float(value("window_strain_min")),
                   float(value("window_strain_max")), int(float(value("min_frames"))), float(value("spinup_time")),
                   float(value("window_time")))

    def deck_variables(self) -> dict:
        return {"stats_driven": 1, "mu_se_target": self.mu_se_target, "spinup_strain": self.spinup_strain,
                "window_strain_min": self.window_strain_min, "window_strain_max": self.window_strain_max,
                "min_frames": self.min_frames}


def boundary_strain(time_s, v_top_m_s, L_x2_m) -> float:
    """Shear strain of the rows: integral of V_top / L_x2 dt (trapezoids)."""
    t, rate = np.asarray(time_s, float), np.asarray(v_top_m_s, float) / np.asarray(L_x2_m, float)
    return float(np.sum(0.5 * (rate[1:] + rate[:-1]) * np.diff(t))) if t.size > 1 else 0.0


def mu_series(S_xx, S_yy, S_xy) -> tuple[np.ndarray, np.ndarray]:
    """tau^c and p^c of the layer from its summed stress/atom S [N m], up to the common factor
    1 / (area h) that cancels in mu: tau^c = S_xy, p^c = -(S_xx + S_yy) / 2, the sign convention of
    reduce.stress_from_layer_sums (kept in step by tests/test_windows.py). This module runs inside
    the shear run and imports no reduction module, so a change of the reduction reruns no run."""
    S_xx, S_yy, S_xy = (np.asarray(S, float) for S in (S_xx, S_yy, S_xy))
    return S_xy, -(S_xx + S_yy) / 2


def mu_standard_error(S_xx, S_yy, S_xy) -> float:
    tau, p = mu_series(S_xx, S_yy, S_xy)
    return float(blocking.ratio_standard_error(tau, p)) if tau.size >= 8 else np.inf


def one_per_frame(rows: dict, frames: int) -> dict:
    """The rows thinned to one per frame interval (the last of each), the sampling of the
    reduction's in-situ frames whose se(mu) the row reports. Blocked on the dense time series
    (about ten samples per frame) the se of mu came out 2-4 times below the frames' on the same
    flowing windows (bench/accuracy/statistics_driven.md): the windows stopped early."""
    n = len(rows["step"])
    every = max(1, n // max(frames, 1))
    return {name: col[every - 1::every] for name, col in rows.items()}


def spinup_decision(rows: dict, elapsed_s: float, rules: Rules) -> tuple[int, float]:
    """(reason code or CONTINUE, strain so far) of a spin-up from its rows (arrays time_s,
    v_top_m_s, L_x2_m, S_xx_Nm, S_yy_Nm, S_xy_Nm)."""
    strain = boundary_strain(rows["time_s"], rows["v_top_m_s"], rows["L_x2_m"])
    n = len(rows["time_s"])
    if strain >= rules.spinup_strain and n >= 8:
        tau, p = mu_series(rows["S_xx_Nm"][n // 2:], rows["S_yy_Nm"][n // 2:], rows["S_xy_Nm"][n // 2:])
        if blocking.drift_free(tau / p):
            return 1, strain
    if no_flow(strain, elapsed_s, rules):
        return 3, strain
    return CONTINUE, strain


def no_flow(strain: float, elapsed_s: float, rules: Rules) -> bool:
    """The no-flow test: after a quarter of shear.spinup_s, the boundary strain rate so far would not
    shear the layer stats.spinup_strain within shear.spinup_s + shear.window_s."""
    return bool(elapsed_s >= NO_FLOW_TEST_FRACTION * rules.spinup_s and elapsed_s > 0
                and strain / elapsed_s * (rules.spinup_s + rules.window_s) < rules.spinup_strain)


def window_decision(rows: dict, frames: int, elapsed_s: float, spinup_reason: int,
                    rules: Rules) -> tuple[int, float, float]:
    """(reason code or CONTINUE, strain so far, se of mu so far) of a window after ``frames``
    frames and ``elapsed_s`` [s]; the se from the rows thinned to one per frame
    (:func:`one_per_frame`). After a spin-up without flow the window ends at its least length
    only if it still does not flow by the same test (:func:`no_flow` on the window's own strain
    and time): a flow that starts late (creep giving way near the yield angle) goes on as any
    window."""
    strain = boundary_strain(rows["time_s"], rows["v_top_m_s"], rows["L_x2_m"])
    sampled = one_per_frame(rows, frames)
    se = mu_standard_error(sampled["S_xx_Nm"], sampled["S_yy_Nm"], sampled["S_xy_Nm"])
    if frames < rules.min_frames:
        return CONTINUE, strain, se
    if SPINUP_REASONS.get(spinup_reason) == "no_flow" and no_flow(strain, elapsed_s, rules):
        return 4, strain, se
    if strain >= rules.window_strain_max:
        return 2, strain, se
    if se <= rules.mu_se_target and strain >= rules.window_strain_min:
        return 1, strain, se
    return CONTINUE, strain, se


_COLUMNS = ("step", "time_s", "theta_index", "phase", "v_top_m_s", "L_x2_m", "S_xx_Nm", "S_yy_Nm", "S_xy_Nm")


class TimeSeriesTail:
    """The rows of the phase being run, read on from a growing timeseries.txt where the last call
    stopped; the rows of earlier phases are let go (a run's phases only move forward)."""

    def __init__(self, path: Path):
        self.path, self.pos, self.names, self.rows = Path(path), 0, None, []

    def read(self) -> None:
        with open(self.path, "rb") as f:
            f.seek(self.pos)
            data = f.read()
        end = data.rfind(b"\n") + 1  # complete lines only
        self.pos += end
        for line in data[:end].decode().splitlines():
            if line.startswith("#"):
                self.names = self.names or line.lstrip("#").split()
            elif line.strip():
                self.rows.append([float(v) for v in line.split()])

    def phase_rows(self, theta_index: int, phase: int, start_step: int) -> dict:
        """Columns of the rows of one phase, steps after ``start_step`` (its set-up row repeats
        the step before it), a sample written twice at a chunk's set-up read once
        (dumps.read_timeseries does the same)."""
        self.read()
        col = {name: i for i, name in enumerate(self.names or [])}
        self.rows = [r for r in self.rows if int(r[col["theta_index"]]) == theta_index
                     and int(r[col["phase"]]) == phase and r[col["step"]] > start_step]
        a = np.array(self.rows, float).reshape(len(self.rows), len(col))
        a = a[np.concatenate([[True], np.diff(a[:, col["step"]]) != 0])] if len(a) else a
        return {name: a[:, col[name]] for name in _COLUMNS}


class WindowStats:
    """The callback of ``fix window_stats external pf/callback``: decides on rank 0 (the rows
    of the time series it writes), broadcasts, sets ``phase_done`` and ``end_reason`` on every
    rank. Deck variables read: theta_index, phase, phase_start, spinup_reason, n_frame, dt."""

    def __init__(self, lmp, comm, folder: Path, rules: Rules):
        self.lmp, self.comm, self.folder, self.rules = lmp, comm, Path(folder), rules
        self.tail = TimeSeriesTail(self.folder / "timeseries.txt") if comm.Get_rank() == 0 else None
        self.decided = set()

    def _var(self, name: str) -> float:
        return float(self.lmp.extract_variable(name))

    def decide(self, step: int) -> tuple[int, float, float]:
        k, phase, start = int(self._var("theta_index")), int(self._var("phase")), int(self._var("phase_start"))
        rows = self.tail.phase_rows(k, phase, start)
        if phase == 0:
            reason, strain = spinup_decision(rows, (step - start) * self._var("dt"), self.rules)
            se = np.nan
        else:
            frames = (step - start) // int(self._var("n_frame"))
            reason, strain, se = window_decision(rows, frames, (step - start) * self._var("dt"),
                                                 int(self._var("spinup_reason")), self.rules)
        (self.folder / STATE_FILE).write_text(json.dumps(
            {"step": step, "theta_index": k, "phase": phase, "strain": strain,
             "mu_se": None if not np.isfinite(se) else se, "mu_se_target": self.rules.mu_se_target}))
        return reason, strain, se

    def __call__(self, caller, step, nlocal, tag, x, f):
        f[:] = 0.0  # the fix's group is empty; nothing is added to any force
        if step in self.decided:
            return  # the set-up of the next run calls again on the step that ended the last
        self.decided.add(step)
        decision = self.decide(step) if self.comm.Get_rank() == 0 else None
        reason, strain, se = self.comm.bcast(decision, root=0)
        self.lmp.set_internal_variable("phase_strain", strain)
        self.lmp.set_internal_variable("phase_mu_se", se if np.isfinite(se) else -1.0)
        if reason != CONTINUE:
            self.lmp.set_internal_variable("end_reason", float(reason))
            self.lmp.set_internal_variable("phase_done", 1.0)


# --- windows.txt: one row per finished phase ---------------------------------------------------

def read_windows(path: Path) -> list[dict]:
    """The finished phases of a statistics-driven run: theta_index, phase (0 spin-up, 1 window),
    start_step, end_step, reason (text), strain, mu_se (nan in a spin-up)."""
    rows = []
    for line in Path(path).read_text().splitlines():
        if line.startswith("#") or not line.strip():
            continue
        k, phase, start, end, reason, strain, se = line.split()
        names = WINDOW_REASONS if int(phase) == 1 else SPINUP_REASONS
        rows.append({"theta_index": int(k), "phase": int(phase), "start_step": int(start), "end_step": int(end),
                     "reason": names[int(float(reason))], "strain": float(strain),
                     "mu_se": float(se) if float(se) >= 0 else np.nan})
    return rows


def window_columns(windows: list[dict], theta_index: int) -> dict:
    """The columns a steps.csv row takes from windows.txt."""
    spin = next(w for w in windows if w["theta_index"] == theta_index and w["phase"] == 0)
    win = next(w for w in windows if w["theta_index"] == theta_index and w["phase"] == 1)
    return {"spinup_end_reason": spin["reason"], "spinup_strain": spin["strain"],
            "window_end_reason": win["reason"], "window_end_mu_se": win["mu_se"], "no_flow": win["reason"] == "no_flow"}


def longest_spinup_steps(cell: dict) -> int:
    """The steps of a statistics-driven spin-up at most: n_spinup rounded up to whole frame
    intervals (the deck's n_spinup_max: every phase ends on a frame step)."""
    return -(-int(cell["n_spinup"]) // int(cell["n_frame"])) * int(cell["n_frame"])


def trim_windows(path: Path, step: int) -> None:
    """Keep the phases that ended at or before ``step`` (a resume from a restart there)."""
    lines = Path(path).read_text().splitlines(keepends=True)
    Path(path).write_text("".join(ln for ln in lines if ln.startswith("#") or not ln.strip()
                                  or int(ln.split()[3]) <= step))


def resume_variables(folder: Path) -> dict:
    """Where a resumed statistics-driven run stands (its windows.txt cut back to the restart):
    the theta step and phase to go on with, the phase's start step, the spin-up's reason."""
    path = Path(folder) / WINDOWS_FILE
    done = read_windows(path) if path.is_file() else []
    if not done:
        return {"resume_theta": 0, "resume_phase": 0, "resume_phase_start": -1, "resume_spinup_reason": 0}
    last = done[-1]
    if last["phase"] == 0:
        code = next(c for c, name in SPINUP_REASONS.items() if name == last["reason"])
        return {"resume_theta": last["theta_index"], "resume_phase": 1, "resume_phase_start": last["end_step"],
                "resume_spinup_reason": code}
    return {"resume_theta": last["theta_index"] + 1, "resume_phase": 0, "resume_phase_start": last["end_step"],
            "resume_spinup_reason": 0}
