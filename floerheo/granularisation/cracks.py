"""Crack orientations of broken joints against the conjugate angle of Coulomb theory.

A broken joint of normal angle psi opens a crack along psi + 90 deg. Its angle is
measured from the most compressive principal axis of the pack's stress (LAMMPS's
pressure tensor, compression > 0, averaged over the breaks considered) and folded to
[-90, 90) deg. Coulomb failure in uniaxial compression puts the conjugate crack lines
at +-theta with tan(2 theta) = 1 / mu (spec section 2).
"""

from __future__ import annotations

import math

import numpy as np
import pandas as pd

from .joints import conjugate_angle_rad

SHEAR_MODES = (3, 4)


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
    error (resampling the cracks). The conjugate lines predict peaks at +-theta."""
    grid = np.linspace(-90.0, 90.0, 721)

    def peaks(a):
        # the kernel density on the circle of period 180 deg (lines are undirected)
        diff = fold_deg(grid[:, None] - a[None, :])
        density = np.exp(-0.5 * (diff / smoothing_deg) ** 2).sum(axis=1)
        pos, neg = grid > 0, grid < 0
        return grid[pos][np.argmax(density[pos])], grid[neg][np.argmax(density[neg])]

    a = np.asarray(angles_deg, dtype=float)
    if a.size < 2:
        return {"n": int(a.size), "mode_pos_deg": math.nan, "mode_neg_deg": math.nan,
                "mode_pos_se_deg": math.nan, "mode_neg_se_deg": math.nan, "bimodal": False}
    pos, neg = peaks(a)
    rng = rng or np.random.default_rng(0)
    boot = np.array([peaks(rng.choice(a, a.size)) for _ in range(n_boot)])
    # a half's maximum on its edge (0 or +-90 deg) is the flank of one peak there, not a second mode
    inside = [smoothing_deg < abs(m) < 90.0 - smoothing_deg for m in (pos, neg)]
    return {"n": int(a.size), "mode_pos_deg": float(pos), "mode_neg_deg": float(neg),
            "mode_pos_se_deg": float(boot[:, 0].std(ddof=1)), "mode_neg_se_deg": float(boot[:, 1].std(ddof=1)),
            "bimodal": bool(all(inside))}


def summary(breaks: pd.DataFrame, series: pd.DataFrame, mu: float, early_fraction: float,
            smoothing_deg: float) -> tuple[dict, pd.DataFrame]:
    """Crack-angle statistics of the first ``early_fraction`` of the breaks (before the broken
    pack flows and turns its pieces) against the conjugate angle: the peaks of the shear
    ruptures (modes 3, 4), which Coulomb theory puts on the conjugate lines; tension breaks
    (leads, axial splitting along the compressive axis) are counted apart.
    Returns the statistics and the early breaks with their angle (column angle_deg)."""
    first = breaks.iloc[: max(2, int(round(early_fraction * len(breaks))))].copy()
    t0, t1 = (first["time"].min(), first["time"].max()) if len(first) else (0.0, 0.0)
    window = series[(series["time"] >= t0) & (series["time"] <= t1)]
    if window.empty:
        window = series.iloc[[-1]]
    pxx, pyy, pxy = (float(window[c].mean()) for c in ("pxx", "pyy", "pxy"))
    axis, major, minor = principal_axes(pxx, pyy, pxy)
    first["angle_deg"] = crack_angles_deg(first, axis)
    shear = first["mode"].isin(SHEAR_MODES).to_numpy()
    theta = math.degrees(conjugate_angle_rad(mu))
    out = {"n_breaks": int(len(breaks)), "n_early": int(len(first)), "early_time_s": [float(t0), float(t1)],
           "compressive_axis_deg": axis, "confinement_ratio": minor / major if major else math.nan,
           "conjugate_angle_deg": theta, "shear": modes_deg(first["angle_deg"].to_numpy()[shear], smoothing_deg),
           "tension_fraction_early": float(np.mean(first["mode"].to_numpy() == 1)) if len(first) else math.nan}
    return out, first
