"""Crack orientations against the conjugate angle of Coulomb theory.

Two measures, both as angles from the most compressive principal axis of the pack's
stress (LAMMPS's pressure tensor, compression > 0, averaged over the breaks considered),
folded to [-90, 90) deg:

- per joint: a broken joint of normal angle psi opens a crack segment along psi + 90 deg.
  In a random pack a straight fault crosses joints of every orientation (the segments
  zigzag about it), so these angles spread over +-60 deg about the fault; two conjugate
  faults at +-theta add up to a single broad peak at 0. They say which joints fail first,
  not where the faults run.
- crack lines (``line_angles``): the direction of the straight run of connected breaks
  through each break, the principal axis of the joint points of the breaks reached from it
  through shared floes within ``radius`` (consecutive segments of a crack path bound a
  common floe), kept where that run is straight (linearity 1 - lambda_2 / lambda_1).

- lineation (``lineation``): the whole pattern at once, a Radon transform of the break
  points: for each direction, how unevenly the breaks fall across strips one floe spacing wide
  running that way (the std / mean of broken over all joints per strip). A fault concentrates
  breaks in a few strips along its direction; diffuse, floe-by-floe damage leaves every
  direction as even as a random draw of as many joints (``lineation_null``).

Coulomb failure in uniaxial compression puts the conjugate crack lines at +-theta with
tan(2 theta) = 1 / mu (spec section 2).
"""

from __future__ import annotations

import math

import numpy as np
import pandas as pd

from .joints import conjugate_angle_rad
from .pack import joint_points_m

SHEAR_MODES = (3, 4)
MAX_DIP_RATIO = 0.8    # bimodal: the density between the two peaks falls below 0.8 of the lower peak


def principal_axes(pxx: float, pyy: float, pxy: float) -> tuple[float, float, float]:
    """(angle of the most compressive axis from +x [deg], its stress, the other's): pressure
    convention, compression > 0."""
    values, vectors = np.linalg.eigh(np.array([[pxx, pxy], [pxy, pyy]]))
    major = vectors[:, 1]    # the larger pressure: the more compressive
    return math.degrees(math.atan2(major[1], major[0])), float(values[1]), float(values[0])


def confinement_ratio(pxx: float, pyy: float, pxy: float) -> float:
    """sigma_1 / sigma_2: the less compressive principal stress over the more compressive one
    (0: uniaxial compression; negative: the other axis in tension)."""
    _, major, minor = principal_axes(pxx, pyy, pxy)
    return minor / major


def fold_deg(angle_deg):
    """An undirected line's angle folded to [-90, 90) deg."""
    return np.mod(np.asarray(angle_deg) + 90.0, 180.0) - 90.0


def crack_angles_deg(breaks: pd.DataFrame, axis_deg: float) -> np.ndarray:
    """Angle of each crack (psi + 90) from the compressive axis, in [-90, 90) deg."""
    return fold_deg(breaks["psi_deg"].to_numpy() + 90.0 - axis_deg)


def line_angles(breaks: pd.DataFrame, radius_m: float, band_m: float, min_breaks: int = 5,
                min_linearity: float = 0.8) -> pd.DataFrame:
    """The crack line through each break (see the module docstring): one row per break with
    ``line_deg`` (direction from +x, in [-90, 90)), ``linearity`` (1 - lambda_2 / lambda_1 of the
    line's joint points) and ``n_line`` (breaks on it).

    Of the breaks connected to this one through shared floes within ``radius_m``, the line
    keeps those within ``band_m`` of the straight line through this break that holds the most
    of them (a local Hough transform: at a crossing of two faults, the longer arm), and its
    direction is their principal axis. ``line_deg`` is NaN where fewer than ``min_breaks``
    breaks lie on it or they are less straight than ``min_linearity`` (a compact cluster of
    floe-by-floe breaks)."""
    xy = breaks[["x", "y"]].to_numpy(dtype=float)
    ids = breaks[["id_i", "id_j"]].to_numpy()
    by_floe: dict[int, list[int]] = {}
    for k, pair in enumerate(ids):
        for f in pair:
            by_floe.setdefault(int(f), []).append(k)
    trial = np.radians(np.arange(0.0, 180.0, 1.0))
    normals = np.column_stack([-np.sin(trial), np.cos(trial)])
    angle, linearity, count = np.full(len(xy), math.nan), np.full(len(xy), math.nan), np.zeros(len(xy), int)
    for k in range(len(xy)):
        seen, front = {k}, [k]    # breaks connected to k through shared floes, within radius_m of it
        while front:
            front = [c for b in front for f in ids[b] for c in by_floe[int(f)]
                     if c not in seen and np.hypot(*(xy[c] - xy[k])) <= radius_m and not seen.add(c)]
        rel = xy[sorted(seen)] - xy[k]
        on_line = np.abs(rel @ normals.T) <= band_m    # (breaks, trial angles)
        best = on_line[:, np.argmax(on_line.sum(axis=0))]
        count[k] = int(best.sum())
        if count[k] < min_breaks:
            continue
        pts = rel[best]
        values, vectors = np.linalg.eigh(np.cov((pts - pts.mean(axis=0)).T))
        linearity[k] = 1.0 - values[0] / values[1] if values[1] > 0 else 0.0
        if linearity[k] >= min_linearity:
            angle[k] = math.degrees(math.atan2(vectors[1, 1], vectors[0, 1]))
    return pd.DataFrame({"line_deg": fold_deg(angle), "linearity": linearity, "n_line": count},
                        index=breaks.index)


def synthetic_faults(pack, segments) -> pd.DataFrame:
    """Broken-joint records of the joints of ``pack`` (floerheo.granularisation.pack.BondedPack)
    that straight faults cross, as the plugin writes them (joint point x, y, normal angle
    psi_deg, floe ids): a crack pattern of known angles. ``segments``: (x0, y0, angle_deg,
    length_m) of each fault, its centre, direction from +x and length."""
    i, j = pack.bonds.T
    broken = np.zeros(len(i), bool)
    for x0, y0, angle, length in segments:
        d = np.array([math.cos(math.radians(angle)), math.sin(math.radians(angle))])
        side_i = (pack.x_m[i] - x0) * -d[1] + (pack.y_m[i] - y0) * d[0]
        side_j = (pack.x_m[j] - x0) * -d[1] + (pack.y_m[j] - y0) * d[0]
        along = (0.5 * (pack.x_m[i] + pack.x_m[j]) - x0) * d[0] + (0.5 * (pack.y_m[i] + pack.y_m[j]) - y0) * d[1]
        broken |= (side_i * side_j < 0) & (np.abs(along) <= 0.5 * length)
    k = np.flatnonzero(broken)
    points = joint_points_m(pack)[k]
    dx, dy = pack.x_m[j[k]] - pack.x_m[i[k]], pack.y_m[j[k]] - pack.y_m[i[k]]
    return pd.DataFrame({"x": points[:, 0], "y": points[:, 1],
                         "psi_deg": np.degrees(np.arctan2(dy, dx)), "id_i": i[k] + 1, "id_j": j[k] + 1})


def histogram(angles_deg: np.ndarray, bin_deg: float) -> pd.DataFrame:
    edges = np.arange(-90.0, 90.0 + 0.5 * bin_deg, bin_deg)
    counts, _ = np.histogram(angles_deg, bins=edges)
    width = np.diff(edges)
    return pd.DataFrame({"angle_lo_deg": edges[:-1], "angle_hi_deg": edges[1:], "count": counts,
                         "density_per_deg": counts / max(1, counts.sum()) / width})


def modes_deg(angles_deg: np.ndarray, smoothing_deg: float, rng: np.random.Generator | None = None,
              n_boot: int = 200) -> dict:
    """The peak of each half of the folded distribution (positive and negative angles): the
    maximum of a Gaussian-kernel density of width ``smoothing_deg``, with a bootstrap standard
    error (resampling the cracks). Bimodal: both peaks away from 0 and +-90 deg and a dip
    between them (``dip_ratio`` <= MAX_DIP_RATIO). NaN angles are left out. The conjugate
    lines predict peaks at +-theta."""
    grid = np.linspace(-90.0, 90.0, 721)

    pos_half, neg_half = grid > 0, grid < 0

    def density_of(a):
        # the kernel density on the circle of period 180 deg (lines are undirected)
        diff = fold_deg(grid[:, None] - a[None, :])
        return np.exp(-0.5 * (diff / smoothing_deg) ** 2).sum(axis=1)

    def peaks(a):
        density = density_of(a)
        return grid[pos_half][np.argmax(density[pos_half])], grid[neg_half][np.argmax(density[neg_half])]

    a = np.asarray(angles_deg, dtype=float)
    a = a[np.isfinite(a)]
    if a.size < 2:
        return {"n": int(a.size), "mode_pos_deg": math.nan, "mode_neg_deg": math.nan,
                "mode_pos_se_deg": math.nan, "mode_neg_se_deg": math.nan, "dip_ratio": math.nan, "bimodal": False}
    density = density_of(a)
    pos, neg = peaks(a)
    rng = rng or np.random.default_rng(0)
    boot = np.array([peaks(rng.choice(a, a.size)) for _ in range(n_boot)])
    # a half's maximum on its edge (0 or +-90 deg) is the flank of one peak there, not a second mode
    inside = [smoothing_deg < abs(m) < 90.0 - smoothing_deg for m in (pos, neg)]
    # two modes need a dip between them: the least density between the peaks (across the axis)
    between = (grid >= neg) & (grid <= pos)
    dip = float(density[between].min() / min(density[grid == pos][0], density[grid == neg][0]))
    return {"n": int(a.size), "mode_pos_deg": float(pos), "mode_neg_deg": float(neg),
            "mode_pos_se_deg": float(boot[:, 0].std(ddof=1)), "mode_neg_se_deg": float(boot[:, 1].std(ddof=1)),
            "dip_ratio": dip, "bimodal": bool(all(inside) and dip <= MAX_DIP_RATIO)}


def summary(breaks: pd.DataFrame, series: pd.DataFrame, mu: float, early_fraction: float,
            smoothing_deg: float, line_radius_m: float, line_band_m: float) -> tuple[dict, pd.DataFrame]:
    """Crack-angle statistics of the first ``early_fraction`` of the breaks (before the broken
    pack flows and turns its pieces) against the conjugate angle: the peaks of the crack lines
    through the early breaks of every mode (``lines``: where the faults run, which Coulomb
    theory puts at +-theta), and of the per-joint angles of the shear ruptures (``shear``,
    modes 3, 4: which joints fail first); tension breaks are counted apart.
    Returns the statistics and the early breaks with their angles (columns angle_deg, the
    joint's crack, and line_deg, its crack line, both from the compressive axis)."""
    first = breaks.iloc[: max(2, int(round(early_fraction * len(breaks))))].copy()
    t0, t1 = (first["time"].min(), first["time"].max()) if len(first) else (0.0, 0.0)
    window = series[(series["time"] >= t0) & (series["time"] <= t1)]
    if window.empty:
        window = series.iloc[[-1]]
    pxx, pyy, pxy = (float(window[c].mean()) for c in ("pxx", "pyy", "pxy"))
    axis, major, minor = principal_axes(pxx, pyy, pxy)
    first["angle_deg"] = crack_angles_deg(first, axis)
    lines = line_angles(first, line_radius_m, line_band_m)
    first["line_deg"] = fold_deg(lines["line_deg"].to_numpy() - axis)
    shear = first["mode"].isin(SHEAR_MODES).to_numpy()
    theta = math.degrees(conjugate_angle_rad(mu))
    out = {"n_breaks": int(len(breaks)), "n_early": int(len(first)), "early_time_s": [float(t0), float(t1)],
           "compressive_axis_deg": axis, "confinement_ratio": minor / major if major else math.nan,
           "conjugate_angle_deg": theta, "lines": modes_deg(first["line_deg"].to_numpy(), smoothing_deg),
           "line_fraction": float(np.isfinite(first["line_deg"]).mean()) if len(first) else math.nan,
           "shear": modes_deg(first["angle_deg"].to_numpy()[shear], smoothing_deg),
           "tension_fraction_early": float(np.mean(first["mode"].to_numpy() == 1)) if len(first) else math.nan}
    return out, first


def lineation(break_xy: np.ndarray, joint_xy: np.ndarray, spacing_m: float, step_deg: float = 1.0,
              min_joints: int = 5) -> pd.DataFrame:
    """Contrast of the breaks across strips of width ``spacing_m`` [m] along each direction
    ``angle_deg`` (from +x, [-90, 90)): the std / mean over strips of the broken share of the
    joints in each strip (strips with at least ``min_joints`` joints). ``break_xy``: the broken
    joints' points, ``joint_xy``: every joint's (the pack the breaks could have come from)."""
    angles = np.arange(-90.0, 90.0, step_deg)
    out = np.empty(angles.size)
    for k, angle in enumerate(np.radians(angles)):
        normal = np.array([-math.sin(angle), math.cos(angle)])
        on_joints, on_breaks = joint_xy @ normal, break_xy @ normal
        edges = np.arange(on_joints.min(), on_joints.max() + spacing_m, spacing_m)
        joints_in, _ = np.histogram(on_joints, edges)
        breaks_in, _ = np.histogram(on_breaks, edges)
        full = joints_in >= min_joints
        share = breaks_in[full] / joints_in[full]
        out[k] = share.std() / share.mean() if share.mean() > 0 else math.nan
    return pd.DataFrame({"angle_deg": angles, "contrast": out})


def lineation_null(joint_xy: np.ndarray, n_breaks: int, spacing_m: float, rng: np.random.Generator,
                   n_draw: int = 40, step_deg: float = 3.0) -> float:
    """The 95th percentile, over ``n_draw`` random draws of ``n_breaks`` joints, of the largest
    contrast over directions (``lineation``): what diffuse damage of as many breaks reaches by chance."""
    peaks = [lineation(joint_xy[rng.choice(len(joint_xy), n_breaks, replace=False)], joint_xy, spacing_m,
                       step_deg)["contrast"].max() for _ in range(n_draw)]
    return float(np.percentile(peaks, 95))


def lineation_modes(profile: pd.DataFrame, null: float) -> dict:
    """The direction of largest contrast on each side of the axis (positive and negative
    angles) and whether both stand out of the random-draw level ``null`` (two fault sets)."""
    pos = profile[profile["angle_deg"] > 0]
    neg = profile[profile["angle_deg"] < 0]
    ip, ineg = pos["contrast"].idxmax(), neg["contrast"].idxmax()
    out = {"lineation_pos_deg": float(pos.loc[ip, "angle_deg"]), "lineation_pos": float(pos.loc[ip, "contrast"]),
           "lineation_neg_deg": float(neg.loc[ineg, "angle_deg"]), "lineation_neg": float(neg.loc[ineg, "contrast"]),
           "lineation_null": null}
    out["lineation_two_sets"] = bool(out["lineation_pos"] > null and out["lineation_neg"] > null)
    return out
