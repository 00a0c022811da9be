"""Read what the shear decks write, and refuse files that are not what the run said it wrote.

Files: LAMMPS dumps (per-floe frames of `dump custom`, per-contact frames of
`dump local`), the `fix print` time series, the wall deck's in-situ records (`fix
ave/time`, floerheo/insitu.py), the `fix ave/chunk` profiles of the Lees-Edwards deck,
and cell.json (the deck's geometry and step counts).

A file cut short (a killed run, a full disk, a copy interrupted) parses as a
shorter but plausible run. Every reader therefore checks what it reads against
what the run declared: each dump frame against its own header (`ITEM: NUMBER OF
ATOMS` / `ENTRIES`), the number of frames and of window samples against the
counts of cell.json (``expected_*`` arguments, from :func:`wall_counts` or
:func:`lees_edwards_counts`), and refuses with :class:`TruncatedOutputError`
naming the file. :func:`check_run_dir` checks a whole run folder.

Numbers are read at full (float64) precision. The reduction reads the dumps here
rather than through MDAnalysis, whose LAMMPS dump reader keeps positions in float32,
does not read `dump local` (the contacts) and takes a frame cut short as a shorter
trajectory; MDAnalysis stays the tool for exploring a run's floe frames by hand.
"""

from __future__ import annotations

import itertools
import json
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd

CONTACT_COLUMNS = ["i", "j", "type_i", "type_j", "fn_x", "fn_y", "ft_x", "ft_y", "dx", "dy"]
FRAME_COLUMNS = ["id", "type", "radius", "x", "y", "vx", "vy", "omegaz"]
# The wall deck's in-situ records (floerheo/insitu.py): the columns of insitu_<k>.txt after its step (the deck's fix ave/time insitu_frame, in order).
RECORD_COLUMNS = ["S_11_Nm", "S_12_Nm", "S_21_Nm", "S_22_Nm",  # sum w f_a l_b over contacts [N m]
                  "F_bottom_N", "Z_bottom_Nm", "F_top_N", "Z_top_Nm",  # contact-line sums (absolute x2)
                  "branch_sum_m", "contacts_weight",  # sum w |l| [m] and sum w: the mean branch length
                  "bottom_shift_m", "thick_m", "z_lo_m", "z_hi_m",
                  "mass_kg", "mz_kg_m", "mzz_kg_m2", "mvx_kg_m_s", "mzvx_kg_m2_s",  # layer floes
                  "rot_J",  # sum over layer floes of M Omega^2, M = m r^2 / 2
                  "drag_mid_N", "drag_top_N",  # x1 drag: layer floes at their share z / H, top body
                  "strip_area_m2"]  # floe area between the frame's lines z_lo, z_hi
# The columns of each bin's row in bins_<k>.txt (layer floes of the bin; v in m/s, m in kg).
BIN_COLUMNS = ["n", "m", "mvx", "mvy", "mvxx", "mvyy", "mvxy", "vx", "vy", "vxx", "vyy"]


class TruncatedOutputError(ValueError):
    """An output file is cut short or corrupted: it does not hold what its run said it wrote."""

    def __init__(self, path: str | Path, problem: str):
        self.path = Path(path)
        super().__init__(f"{self.path}: {problem}; the file is truncated or corrupted "
                         "(rerun the job that writes it)")


# --- what a run writes --------------------------------------------------------------------

def outputs_in_run(start_step: int, n_steps: int, every: int) -> int:
    """Number of outputs of a LAMMPS dump / fix print / fix ave/chunk every ``every`` steps during
    one run of ``n_steps`` from ``start_step``: one per multiple of ``every`` in
    [start, start + n_steps], the first step included (LAMMPS writes it at the run's set-up)."""
    first = -(-start_step // every) * every
    last = (start_step + n_steps) // every * every
    return max(0, (last - first) // every + 1)


def new_samples(start_step: int, n_steps: int, every: int) -> int:
    """Outputs of a run after its first step, i.e. without the set-up sample that repeats the
    previous run's last one: the multiples of ``every`` in (start, start + n_steps]."""
    return (start_step + n_steps) // every - start_step // every


@dataclass(frozen=True)
class RunCounts:
    """What a shear run declares it wrote, per window (theta step or shear rate)."""
    frames: list[int] | None      # frames of each window's dumps (None: the mode writes no dumps)
    window_samples: list[int]     # time-series rows of each window after the spin-up's last one


_WALL_KEYS = ("n_theta", "n_spinup", "n_window", "n_frame", "n_timeseries")
_LE_KEYS = ("n_rates", "timeseries_per_window")


def wall_counts(cell: dict) -> RunCounts:
    """Counts of the wall-driven deck (inputs/shear_wall.lmp): theta step k runs a spin-up of
    n_spinup steps then a window of n_window steps, one after the other from step 0; with
    statistics-driven windows, the windows of windows.txt (``cell["windows"]``, read_cell)."""
    n_spin, n_win = int(cell["n_spinup"]), int(cell["n_window"])
    if cell.get("stats_driven"):
        spans = [(w["start_step"], w["end_step"] - w["start_step"]) for w in cell["windows"] if w["phase"] == 1]
        if len(spans) != int(cell["n_theta"]):
            raise TruncatedOutputError(Path("windows.txt"), f"holds {len(spans)} windows, the run has {cell['n_theta']}")
    else:
        spans = [(k * (n_spin + n_win) + n_spin, n_win) for k in range(int(cell["n_theta"]))]
    return RunCounts(frames=[outputs_in_run(s, n, int(cell["n_frame"])) for s, n in spans],
                     window_samples=[new_samples(s, n, int(cell["n_timeseries"])) for s, n in spans])


def lees_edwards_counts(cell: dict) -> RunCounts:
    """Counts of the Lees-Edwards deck: each rate's window is timeseries_per_window sampling
    intervals long, so it holds that many samples after its first step."""
    return RunCounts(frames=None, window_samples=[int(cell["timeseries_per_window"])] * int(cell["n_rates"]))


# --- readers ------------------------------------------------------------------------------

def read_cell(path: str | Path) -> dict:
    """cell.json of a shear run (geometry in m, forces in N, step counts)."""
    path = Path(path)
    try:
        cell = json.loads(path.read_text())
    except json.JSONDecodeError as exc:
        raise TruncatedOutputError(path, f"not valid JSON ({exc})") from None
    keys = _WALL_KEYS if "n_theta" in cell else _LE_KEYS
    missing = [k for k in keys if k not in cell]
    if missing:
        raise TruncatedOutputError(path, f"lacks {missing}")
    if cell.get("stats_driven"):  # the phases as they ended (floerheo/windows.py)
        from . import windows
        found = path.parent / windows.WINDOWS_FILE
        if not found.is_file():
            raise TruncatedOutputError(found, "missing: a statistics-driven run writes its windows there")
        cell["windows"] = windows.read_windows(found)
    return cell


def run_counts(cell: dict) -> RunCounts:
    """The counts of whichever deck wrote ``cell``."""
    return wall_counts(cell) if "n_theta" in cell else lees_edwards_counts(cell)


@dataclass
class DumpFrame:
    step: int
    box_lo: np.ndarray     # lower box bounds (x1, x2, x3) [m]
    box_hi: np.ndarray
    columns: list[str]
    data: np.ndarray       # (rows, columns), float64


def _lines(path: Path) -> list[str]:
    text = path.read_text()
    if text and not text.endswith("\n"):
        raise TruncatedOutputError(path, "the last line is cut (no end of line)")
    return text.splitlines()


def _check_count(path: Path, what: str, found: int, expected: int | None) -> None:
    if expected is not None and found != expected:
        raise TruncatedOutputError(path, f"holds {found} {what}, the run wrote {expected}")


def read_dump(path: str | Path, expected_frames: int | None = None) -> list[DumpFrame]:
    """Frames of a LAMMPS text dump (`dump custom` or `dump local`), each checked against its
    header's row count; ``expected_frames``: the number of frames the run wrote. The file is
    read one frame at a time (dumps can be large)."""
    path = Path(path)
    frames, line_no = [], 0
    with open(path) as fh:
        while head := list(itertools.islice(fh, 9)):
            if not head[-1].endswith("\n"):
                raise TruncatedOutputError(path, "the last line is cut (no end of line)")
            if len(head) < 9 or head[0].strip() != "ITEM: TIMESTEP" or not head[2].startswith("ITEM: NUMBER OF"):
                raise TruncatedOutputError(path, f"no complete frame header at line {line_no + 1}")
            try:
                step, n = int(head[1]), int(head[3])
            except ValueError:
                raise TruncatedOutputError(path, f"no step or row count in the frame header at line "
                                                 f"{line_no + 1}") from None
            columns = head[8].split()[2:]
            rows = list(itertools.islice(fh, n))
            if rows and not rows[-1].endswith("\n"):
                raise TruncatedOutputError(path, "the last line is cut (no end of line)")
            if len(rows) < n:
                raise TruncatedOutputError(path, f"frame at step {step} declares {n} rows, "
                                                 f"the file ends after {len(rows)}")
            try:
                values = np.array(" ".join(rows).split(), dtype=float)
            except ValueError as exc:
                raise TruncatedOutputError(path, f"frame at step {step}: a value is not a number ({exc})") from None
            if values.size != n * len(columns):
                raise TruncatedOutputError(path, f"frame at step {step}: a row does not hold {len(columns)} values")
            bounds = np.array([[float(v) for v in ln.split()[:2]] for ln in head[5:8]])
            frames.append(DumpFrame(step, bounds[:, 0], bounds[:, 1], columns, values.reshape(n, len(columns))))
            line_no += 9 + n
    _check_count(path, "frames", len(frames), expected_frames)
    return frames


def read_custom_dump(path: str | Path, expected_frames: int | None = None) -> dict:
    """{step: (columns, array)} of a LAMMPS dump."""
    return {f.step: (f.columns, f.data) for f in read_dump(path, expected_frames)}


def column(frames: dict, name: str):
    """(steps, values[step, row]) of one column of :func:`read_custom_dump`'s frames."""
    steps = sorted(frames)
    j = frames[steps[0]][0].index(name)
    return np.array(steps), np.array([frames[s][1][:, j] for s in steps])


@dataclass
class Frame:
    step: int
    ids: np.ndarray        # atom ids, sorted
    types: np.ndarray      # 1 frozen bottom, 2 middle, 3 rigid top
    radius_m: np.ndarray
    x_m: np.ndarray        # x1 above the box's lower x1 bound
    y_m: np.ndarray        # x2 above the box's lower x2 bound (shrink-wrapped: it moves)
    vx_m_s: np.ndarray
    vy_m_s: np.ndarray
    omega_rad_s: np.ndarray

    def height_m(self, mass_kg: np.ndarray, bottom_anchor_m: float) -> np.ndarray:
        """x2 above the frozen line. ``bottom_anchor_m`` is the height of the frozen
        floes' centre of mass above that line (constant: they never move)."""
        bottom = self.types == 1
        ycm_bottom = np.average(self.y_m[bottom], weights=mass_kg[bottom])
        return self.y_m - (ycm_bottom - bottom_anchor_m)


def read_frames(path: str | Path, expected_frames: int | None = None) -> list[Frame]:
    """Floe frames of the wall-driven deck's `dump custom` (id type radius x y z vx vy vz omegaz)."""
    path = Path(path)
    out = []
    for f in read_dump(path, expected_frames):
        missing = [c for c in FRAME_COLUMNS if c not in f.columns]
        if missing:
            raise TruncatedOutputError(path, f"frame at step {f.step} lacks the columns {missing}")
        d = f.data[np.argsort(f.data[:, f.columns.index("id")])]
        col = {name: d[:, f.columns.index(name)] for name in FRAME_COLUMNS}
        if out and not np.array_equal(col["id"], out[0].ids):
            raise TruncatedOutputError(path, f"frame at step {f.step} holds other floes than the first frame")
        out.append(Frame(step=f.step, ids=col["id"].astype(int), types=col["type"].astype(int),
                         radius_m=col["radius"], x_m=col["x"] - f.box_lo[0], y_m=col["y"] - f.box_lo[1],
                         vx_m_s=col["vx"], vy_m_s=col["vy"], omega_rad_s=col["omegaz"]))
    return out


def read_contacts(path: str | Path, expected_frames: int | None = None) -> dict[int, np.ndarray]:
    """Contact frames of a `dump local`: {step: array (n_contacts, 10)} in CONTACT_COLUMNS order.

    Forces [N] act on floe i; (dx, dy) = x_i - x_j [m] (periodic image resolved by LAMMPS).
    """
    path = Path(path)
    out = {}
    for f in read_dump(path, expected_frames):
        if f.data.shape[0] and f.data.shape[1] != len(CONTACT_COLUMNS):
            raise TruncatedOutputError(path, f"frame at step {f.step} holds {f.data.shape[1]} columns, "
                                             f"not {len(CONTACT_COLUMNS)}")
        out[f.step] = f.data if f.data.shape[0] else np.zeros((0, len(CONTACT_COLUMNS)))
    return out


def _window_index_column(ts: pd.DataFrame) -> str:
    return "theta_index" if "theta_index" in ts.columns else "rate_index"


def read_timeseries(path: str | Path, window_samples: Sequence[int] | None = None) -> pd.DataFrame:
    """A deck's `fix print` time series; columns named by its header line.

    Wall-driven: step, time_s, theta_index, phase (0 spin-up, 1 window), theta_deg,
    v_top_m_s, v_top_y_m_s, L_x2_m, ke_middle_J, S_xx_Nm, S_yy_Nm, S_xy_Nm. Lees-Edwards: see
    its deck. ``window_samples``: the rows each window (theta step or rate, in order) holds
    after the spin-up's last row (:class:`RunCounts`); the file must hold exactly those windows.
    """
    path = Path(path)
    lines = _lines(path)
    if not lines or not lines[0].startswith("#"):
        raise TruncatedOutputError(path, "no header line")
    header = lines[0].lstrip("#").split()
    rows = [ln.split() for ln in lines[1:] if ln.strip() and not ln.startswith("#")]
    bad = next((i for i, r in enumerate(rows) if len(r) != len(header)), None)
    if bad is not None:
        raise TruncatedOutputError(path, f"data row {bad + 1} holds {len(rows[bad])} values, not {len(header)}")
    try:
        ts = pd.DataFrame(np.array(rows, dtype=float).reshape(len(rows), len(header)), columns=header)
    except ValueError as exc:
        raise TruncatedOutputError(path, f"a value is not a number ({exc})") from None
    for name in ("step", "theta_index", "rate_index", "phase"):
        if name in ts.columns:
            ts[name] = ts[name].astype(int)
    ts = _drop_repeated_samples(ts)
    if window_samples is not None:
        _check_windows(path, ts, window_samples)
    return ts


def _drop_repeated_samples(ts: pd.DataFrame) -> pd.DataFrame:
    """Without the rows that repeat the step of the row before them in the same theta step or
    rate and phase. `fix print` prints at the set-up of every `run` that starts on one of its
    output steps: a run cut into chunks (a wall-time checkpoint, a resume from one) starting on
    a sample step writes that sample twice, the second time with forces re-evaluated at set-up.
    The first is the sample an uncut run writes; the window's own set-up row (phase 0 -> 1) stays
    (see _check_windows). windows.TimeSeriesTail reads a running phase the same way."""
    if "step" not in ts.columns or "phase" not in ts.columns or len(ts) < 2:
        return ts
    idx = _window_index_column(ts)
    same = ["step", idx, "phase"] if idx in ts.columns else ["step", "phase"]
    repeated = (ts[same].to_numpy()[1:] == ts[same].to_numpy()[:-1]).all(axis=1)
    return ts[~np.concatenate([[False], repeated])].reset_index(drop=True)


def _check_windows(path: Path, ts: pd.DataFrame, window_samples: Sequence[int]) -> None:
    idx = _window_index_column(ts)
    found = sorted(int(i) for i in ts[idx].unique())
    if found != list(range(len(window_samples))):
        raise TruncatedOutputError(path, f"holds the {idx} values {found}, the run wrote 0..{len(window_samples) - 1}")
    steps, index, phase = ts.step.to_numpy(), ts[idx].to_numpy(), ts.phase.to_numpy()
    for k, expected in enumerate(window_samples):
        rows = np.flatnonzero((index == k) & (phase == 1))
        # The window's set-up row repeats the step of the row before it when that step
        # was an output step of both runs: it is not a new sample.
        before = steps[rows[0] - 1] if rows.size and rows[0] > 0 else -1
        _check_count(path, f"window samples for {idx} {k}", int(np.sum(steps[rows] > before)), expected)


def read_chunk_profiles(path: str | Path, expected_frames: int | None = None) -> np.ndarray:
    """Frames of a `fix ave/chunk` file with one value: array (frames, chunks, 4) of chunk,
    coordinate (reduced), count, value; each frame checked against its header's chunk count."""
    path = Path(path)
    frames, n_chunks = [], None
    for line in _lines(path):
        if line.startswith("#"):
            continue
        parts = line.split()
        if len(parts) == 3:  # frame header: step, number of chunks, total count
            if frames and len(frames[-1]) != n_chunks:
                break  # a frame cut short, followed by another: reported below
            n_chunks = int(parts[1])
            frames.append([])
        else:
            try:
                if len(parts) != 4 or not frames:
                    raise ValueError
                frames[-1].append([float(p) for p in parts])  # chunk, coordinate, count, value
            except ValueError:
                raise TruncatedOutputError(path, f"unexpected line {line!r}") from None
    if frames and len(frames[-1]) != n_chunks:
        raise TruncatedOutputError(path, f"frame {len(frames)} holds {len(frames[-1])} of its {n_chunks} chunks")
    _check_count(path, "frames", len(frames), expected_frames)
    return np.array(frames).reshape(len(frames), n_chunks or 0, 4)


def _data_lines(path: Path) -> list[list[str]]:
    """The split data lines of a fix ave/time file (its comment lines, repeated where a
    resumed run appended to it, left out)."""
    return [ln.split() for ln in _lines(path) if ln.strip() and not ln.startswith("#")]


def _floats(path: Path, rows: list[list[str]], what: str) -> np.ndarray:
    try:
        return np.array(rows, dtype=float)
    except ValueError as exc:
        raise TruncatedOutputError(path, f"{what}: a value is not a number ({exc})") from None


def _check_steps(path: Path, steps: np.ndarray) -> None:
    if steps.size > 1 and np.any(np.diff(steps) <= 0):
        raise TruncatedOutputError(path, "its steps do not increase (a record written twice)")


def read_insitu(path: str | Path, expected_frames: int | None = None) -> pd.DataFrame:
    """The wall deck's per-frame in-situ record of one window (insitu_<k>.txt, fix ave/time):
    step and RECORD_COLUMNS."""
    path = Path(path)
    rows = _data_lines(path)
    bad = next((i for i, r in enumerate(rows) if len(r) != 1 + len(RECORD_COLUMNS)), None)
    if bad is not None:
        raise TruncatedOutputError(path, f"data row {bad + 1} holds {len(rows[bad])} values, "
                                         f"not {1 + len(RECORD_COLUMNS)}")
    data = _floats(path, rows, "a row").reshape(len(rows), 1 + len(RECORD_COLUMNS))
    _check_steps(path, data[:, 0])
    _check_count(path, "frames", len(rows), expected_frames)
    out = pd.DataFrame(data[:, 1:], columns=RECORD_COLUMNS)
    out.insert(0, "step", data[:, 0].astype(int))
    return out


def read_insitu_bins(path: str | Path, expected_frames: int | None = None) -> tuple[np.ndarray, np.ndarray]:
    """The wall deck's per-frame velocity moments per x2 bin of one window (bins_<k>.txt, fix
    ave/time mode vector): (steps, array (frames, bins, BIN_COLUMNS))."""
    path = Path(path)
    rows, steps, blocks, i = _data_lines(path), [], [], 0
    while i < len(rows):
        if len(rows[i]) != 2:
            raise TruncatedOutputError(path, f"no block header (step, number of bins) at data row {i + 1}")
        step, n = (int(v) for v in _floats(path, [rows[i]], "a block header")[0])
        block = rows[i + 1:i + 1 + n]
        if len(block) < n or any(len(r) != 1 + len(BIN_COLUMNS) for r in block):
            raise TruncatedOutputError(path, f"the block of step {step} does not hold {n} rows of "
                                             f"{1 + len(BIN_COLUMNS)} values")
        if blocks and n != blocks[0].shape[0]:
            raise TruncatedOutputError(path, f"the block of step {step} holds {n} bins, the first {blocks[0].shape[0]}")
        steps.append(step)
        blocks.append(_floats(path, block, f"the block of step {step}")[:, 1:])
        i += 1 + n
    steps = np.array(steps, dtype=int)
    _check_steps(path, steps)
    _check_count(path, "frames", len(blocks), expected_frames)
    return steps, np.array(blocks).reshape(len(blocks), blocks[0].shape[0] if blocks else 0, len(BIN_COLUMNS))


def read_insitu_window(run_dir: str | Path, window: int, expected_frames: int | None = None):
    """(record, bins) of one window of a wall run, checked against each other: the same frame steps."""
    run_dir = Path(run_dir)
    record = read_insitu(run_dir / f"insitu_{window}.txt", expected_frames)
    steps, bins = read_insitu_bins(run_dir / f"bins_{window}.txt", expected_frames)
    if not np.array_equal(steps, record.step.to_numpy()):
        raise TruncatedOutputError(run_dir / f"bins_{window}.txt", f"its steps differ from insitu_{window}.txt's")
    return record, bins


# --- a whole run folder -------------------------------------------------------------------

def check_run_dir(run_dir: str | Path) -> RunCounts:
    """Check every output of a shear run folder (either deck) against its cell.json; return
    the counts. Raises :class:`TruncatedOutputError` naming the first bad file, or
    FileNotFoundError for a missing one."""
    run_dir = Path(run_dir)
    cell = read_cell(run_dir / "cell.json")
    counts = run_counts(cell)
    ts = read_timeseries(run_dir / "timeseries.txt", counts.window_samples)
    for k in range(len(counts.window_samples)):
        if counts.frames is not None:
            written = [f for f in (f"insitu_{k}.txt", f"frames_{k}.dump") if (run_dir / f).exists()]
            if not written:
                raise FileNotFoundError(f"{run_dir}: neither in-situ records (insitu_{k}.txt) nor floe frames "
                                        f"(frames_{k}.dump) of theta step {k}")
            if (run_dir / f"insitu_{k}.txt").exists():
                read_insitu_window(run_dir, k, counts.frames[k])
            if (run_dir / f"frames_{k}.dump").exists():
                read_frames(run_dir / f"frames_{k}.dump", counts.frames[k])
            if (run_dir / f"contacts_{k}.dump").exists():
                read_contacts(run_dir / f"contacts_{k}.dump", counts.frames[k])
        else:
            window = ts[(ts.rate_index == k) & (ts.phase == 1)]
            read_chunk_profiles(run_dir / f"profile_{k}.txt", len(window))
    return counts
