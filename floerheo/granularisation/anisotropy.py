"""Anisotropy of the breaking pack: structure tensors over time (spec section 3).

Two 2D tensors, each normalised to unit trace (isotropic: I/2; one direction: diag(1, 0)):

- the crack structure tensor A = <tau (x) tau> over the cracks (leads) opened so far, tau the
  crack direction (the joint normal turned by 90 deg): the EAP model's A;
- the joint fabric F = <n (x) n> over the joints still intact, n the joint normal at the
  joint's break or, for intact ones, in the initial pack (floe rotations are small while
  joints hold).

The EAP evolution dA/dt = -k_mech (A - S) relaxes A towards the crack orientation S that
the stress selects; ``relaxation_rate`` fits it to the crack tensor's approach to its
final value.
"""

from __future__ import annotations

import math

import numpy as np
import pandas as pd


def tensor(angles_rad) -> np.ndarray:
    """<e (x) e> of unit vectors at these angles; (2, 2); NaN if there are none."""
    a = np.asarray(angles_rad, dtype=float)
    if a.size == 0:
        return np.full((2, 2), math.nan)
    c, s = np.cos(a), np.sin(a)
    return np.array([[np.mean(c * c), np.mean(c * s)], [np.mean(c * s), np.mean(s * s)]])


def anisotropy(t: np.ndarray) -> tuple[float, float]:
    """(difference of the eigenvalues: 0 isotropic, 1 one direction; major direction [deg])."""
    if not np.isfinite(t).all():
        return math.nan, math.nan
    values, vectors = np.linalg.eigh(t)
    return float(values[1] - values[0]), float(np.degrees(np.arctan2(vectors[1, 1], vectors[0, 1])))


def series(breaks: pd.DataFrame, floes: pd.DataFrame, joints: pd.DataFrame, times_s) -> pd.DataFrame:
    """Crack tensor A and intact-joint fabric F at each time."""
    x = floes.set_index("id")[["x_m", "y_m"]]
    xi, xj = x.loc[joints["id_i"]].to_numpy(), x.loc[joints["id_j"]].to_numpy()
    normal0 = np.arctan2(xj[:, 1] - xi[:, 1], xj[:, 0] - xi[:, 0])
    key = pd.MultiIndex.from_arrays([joints[["id_i", "id_j"]].min(axis=1), joints[["id_i", "id_j"]].max(axis=1)])
    bkey = pd.MultiIndex.from_arrays([breaks[["id_i", "id_j"]].min(axis=1), breaks[["id_i", "id_j"]].max(axis=1)])
    break_time = pd.Series(breaks["time"].to_numpy(), index=bkey)
    joint_break = break_time.reindex(key).to_numpy()    # NaN: never broke
    crack = np.radians(breaks["psi_deg"].to_numpy()) + 0.5 * np.pi
    rows = []
    for t in times_s:
        a = tensor(crack[breaks["time"].to_numpy() <= t])
        f = tensor(normal0[~(joint_break <= t)])
        (a_aniso, a_dir), (f_aniso, f_dir) = anisotropy(a), anisotropy(f)
        rows.append({"time_s": t, "A_xx": a[0, 0], "A_xy": a[0, 1], "A_yy": a[1, 1], "A_anisotropy": a_aniso,
                     "A_direction_deg": a_dir, "F_xx": f[0, 0], "F_xy": f[0, 1], "F_yy": f[1, 1],
                     "F_anisotropy": f_aniso, "F_direction_deg": f_dir,
                     "n_cracks": int(np.sum(breaks["time"].to_numpy() <= t))})
    return pd.DataFrame(rows)


def relaxation_rate(table: pd.DataFrame) -> dict:
    """k_mech of dA/dt = -k_mech (A - S) with S the final crack tensor: the slope of
    -ln |A_xx - S_xx| against time over the times with cracks, by least squares.
    A transient number: S is taken as the run's last state, not a steady one."""
    ok = table.dropna(subset=["A_xx"])
    if len(ok) < 4:
        return {"k_mech_per_s": math.nan, "status": "not constrained: fewer than 4 times with cracks"}
    dev = np.abs(ok["A_xx"].to_numpy() - ok["A_xx"].iloc[-1])[:-1]
    t = ok["time_s"].to_numpy()[:-1]
    keep = dev > 1e-3
    if keep.sum() < 3:
        return {"k_mech_per_s": math.nan, "status": "not constrained: A already at its final value"}
    slope = np.polyfit(t[keep], np.log(dev[keep]), 1)[0]
    return {"k_mech_per_s": float(-slope), "status": "transient: S is the last state of the run"}
