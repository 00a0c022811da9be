"""Per-frame sums of a wall-cell window, and the per-frame series the reduction takes from them.

The wall deck sums, on every frame step of a window, what the reduction needs of the floes
and contacts (inputs/include/insitu_wall.lmp, with the plugin's compute floe/contact_sums) and
writes one row per frame (``insitu_<k>.txt``) and one block of velocity moments per x2 bin
(``bins_<k>.txt``): kilobytes per window where the floe and contact frames take megabytes.
:func:`frame_sums` makes the same sums from floe and contact frames (a run that wrote them),
and :func:`series_from_sums` turns either into the per-frame series and the velocity profile
of reduce.window_row, so both reductions share every step after the sums
(tests/test_insitu.py: they agree to 1e-6 on the same LAMMPS run).

Definitions (heights z above the frozen line [m]; layer floes: type 2):
  - layer height thick = frozen line to the top body's lower line, moving with the top body;
  - contact lines z_lo, z_hi of a frame: force-weighted heights of the layer's contacts with the
    frozen bottom and with the rigid top (stress.contact_line_heights), the frozen line and the top
    body's lower line where the frame has no such contact; the window's control volume
    V = L_x1 (Z_hi - Z_lo) takes the lines weighted by force over all its frames (for the contact
    and kinetic stress), each frame's phi and drag term its own lines (LAMMPS sums them on the
    frame's step, when the window's lines are not known yet);
  - velocity profile: mass-weighted mean (u1, u2) in ``reduce.profile_bins`` bins of the reduced
    height xi = z / thick of each frame (floes outside 0..1 in the first or last bin), over the
    window's frames; kinetic stress and the fluctuation speed about it.
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from . import stress
from .dumps import BIN_COLUMNS

_B = {name: k for k, name in enumerate(BIN_COLUMNS)}


def _bin_index(z_m, thick_m: float, n_bins: int):
    """Bin of each height in n_bins bins of z / thick; outside 0..1 the first or last."""
    return np.clip(np.floor(n_bins * np.asarray(z_m) / thick_m), 0, n_bins - 1).astype(int)


def frame_sums(frames, contacts, cell: dict, cfg: dict, n_bins: int):
    """The in-situ records' sums, made from floe frames and (or None) contact frames
    ({step: array}): (DataFrame of RECORD_COLUMNS plus step, array (frames, bins, BIN_COLUMNS)).
    Without contact frames the contact sums are NaN and the lines the frozen line and the top
    body's lower line."""
    areal = cfg["floe"]["density_kg_m3"] * cfg["floe"]["thickness_m"]
    first = frames[0]
    mass = areal * np.pi * first.radius_m**2
    inertia = 0.5 * mass * first.radius_m**2
    mid, top = first.types == 2, first.types == 3
    anchor = cell["ycm_bottom_0_m"] - cell["y_frozen_m"]
    top_line_0 = cell["y_top_m"] - cell["y_frozen_m"]
    ycm_top_0 = cell["ycm_top_0_m"] - cell["y_frozen_m"]
    rows, bins = [], []
    for fr in frames:
        z = fr.height_m(mass, anchor)
        thick = top_line_0 + np.average(z[top], weights=mass[top]) - ycm_top_0
        row = {"step": fr.step, "thick_m": thick, "z_lo_m": 0.0, "z_hi_m": thick}
        if contacts is not None:
            c = contacts.get(fr.step)
            if c is None:
                raise ValueError(f"no contact frame at step {fr.step}")
            w = stress.contact_weights(c)
            s = stress.contact_stress(c, 1.0, w)  # sums [N m]
            lines = stress.contact_line_heights(c, fr.ids, z)
            branch_sum, weight = stress.branch_length_sums(c, w)
            row.update(S_11_Nm=s[0, 0], S_12_Nm=s[0, 1], S_21_Nm=s[1, 0], S_22_Nm=s[1, 1],
                       F_bottom_N=lines["force_bottom_N"], F_top_N=lines["force_top_N"],
                       branch_sum_m=branch_sum, contacts_weight=weight)
            if lines["force_bottom_N"] > 0:
                row["z_lo_m"] = lines["z_bottom_m"]
            if lines["force_top_N"] > 0:
                row["z_hi_m"] = lines["z_top_m"]
        else:
            row.update({k: np.nan for k in ("S_11_Nm", "S_12_Nm", "S_21_Nm", "S_22_Nm", "F_bottom_N", "F_top_N",
                                            "branch_sum_m", "contacts_weight")})
        z_lo, z_hi = row["z_lo_m"], row["z_hi_m"]
        m, zm, vx, vy = mass[mid], z[mid], fr.vx_m_s[mid], fr.vy_m_s[mid]
        drag_mid, drag_top = drag_sums(fr, z - z_lo, z_hi - z_lo, cfg)
        row.update(mass_kg=m.sum(), mz_kg_m=np.sum(m * zm), mzz_kg_m2=np.sum(m * zm * zm), mvx_kg_m_s=np.sum(m * vx),
                   mzvx_kg_m2_s=np.sum(m * zm * vx), rot_J=np.sum(inertia[mid] * fr.omega_rad_s[mid] ** 2),
                   drag_mid_N=drag_mid, drag_top_N=drag_top,
                   strip_area_m2=np.sum(stress.disc_strip_area(z, fr.radius_m, z_lo, z_hi)))
        rows.append(row)
        idx = _bin_index(zm, thick, n_bins)
        moments = [np.ones_like(m), m, m * vx, m * vy, m * vx * vx, m * vy * vy, m * vx * vy, vx, vy, vx * vx, vy * vy]
        bins.append(np.column_stack([np.bincount(idx, weights=w, minlength=n_bins) for w in moments]))
    return pd.DataFrame(rows), np.array(bins).reshape(len(frames), n_bins, len(BIN_COLUMNS))


def drag_sums(frame, z_above_bottom_m, H_m: float, cfg: dict) -> tuple[float, float]:
    """x1 ice-ocean drag [N] (stress.drag_force) of a frame's layer floes, each at its share
    z / H of the layer's height (z clipped to 0..H), and of the top body's floes."""
    oc = cfg["ocean"]
    dx, _ = stress.drag_force(frame.radius_m, frame.vx_m_s, frame.vy_m_s, oc["density_kg_m3"],
                              oc["drag_coefficient"], oc["velocity_m_s"])
    mid, top = frame.types == 2, frame.types == 3
    return (float(np.sum(dx[mid] * np.clip(z_above_bottom_m[mid], 0.0, H_m)) / H_m), float(dx[top].sum()))


def window_lines(sums: pd.DataFrame) -> tuple[float, float] | None:
    """The window's control-volume lines (Z_lo, Z_hi) [m]: each frame's contact lines weighted
    by the force through them (so the window-mean contact stress of a layer in equilibrium has
    -sigma_22 = F_top / L_x1 exactly, frames with a lost contact included); None without
    contact sums."""
    if sums.F_bottom_N.isna().all():
        return None
    w_lo, w_hi = sums.F_bottom_N.abs().to_numpy(), sums.F_top_N.abs().to_numpy()
    if not (w_lo > 0).any() or not (w_hi > 0).any():
        raise ValueError("no contact between the sheared layer and the frozen bottom or the rigid top "
                         "in a whole window: the layer has come apart")
    return (float(np.sum(w_lo * sums.z_lo_m) / w_lo.sum()), float(np.sum(w_hi * sums.z_hi_m) / w_hi.sum()))


def series_from_sums(sums: pd.DataFrame, bins: np.ndarray, cell: dict, cfg: dict, drag: bool = False):
    """Per-frame series of a window (stresses [Pa], layer height [m], layer rate [1/s], phi,
    drag term [Pa]) and its velocity profile, from :func:`frame_sums` or the in-situ records.
    ``drag``: version B (else the drag term is 0)."""
    h, L_x1 = cfg["floe"]["thickness_m"], cell["L_x1_m"]
    lines = window_lines(sums)
    z_lo, z_hi = lines if lines is not None else (0.0, float(sums.thick_m.mean()))
    area = L_x1 * (z_hi - z_lo)
    n_bins = bins.shape[1]
    b = {name: bins[:, :, k] for name, k in _B.items()}  # (frames, bins)
    xi = (np.arange(n_bins) + 0.5) / n_bins
    ux, uy = stress.profile_from_sums(b["m"].sum(0), b["mvx"].sum(0), b["mvy"].sum(0), xi)

    def fluct(vv, va, vb, w, ua, ub):
        """sum w (v_a - u_a)(v_b - u_b) per frame and bin, from the bin's sums of w v_a v_b, w v_a, w v_b, w."""
        return vv - ub * va - ua * vb + ua * ub * w

    kxx = fluct(b["mvxx"], b["mvx"], b["mvx"], b["m"], ux, ux).sum(1)
    kyy = fluct(b["mvyy"], b["mvy"], b["mvy"], b["m"], uy, uy).sum(1)
    kxy = fluct(b["mvxy"], b["mvx"], b["mvy"], b["m"], ux, uy).sum(1)
    dvx2 = fluct(b["vxx"], b["vx"], b["vx"], b["n"], ux, ux)
    dvy2 = fluct(b["vyy"], b["vy"], b["vy"], b["n"], uy, uy)
    sig_c = np.stack([[sums.S_11_Nm, sums.S_12_Nm], [sums.S_21_Nm, sums.S_22_Nm]]).transpose(2, 0, 1) / area / h
    sig_k = -np.stack([[kxx, kxy], [kxy, kyy]]).transpose(2, 0, 1) / area / h
    sig_r = 0.5 * sums.rot_J.to_numpy() / area / h  # (1/2V) sum M Omega^2 on the diagonal
    strip_h = (sums.z_hi_m - sums.z_lo_m).to_numpy()
    series = pd.DataFrame({
        "step": sums.step.astype(int), "area_m2": area, "layer_height_m": z_hi - z_lo,
        "p_c_Pa": -(sig_c[:, 0, 0] + sig_c[:, 1, 1]) / 2, "tau_c_Pa": sig_c[:, 0, 1],
        "sigma_c_11_Pa": sig_c[:, 0, 0], "sigma_c_22_Pa": sig_c[:, 1, 1],
        "tau_c_antisym_Pa": 0.5 * (sig_c[:, 0, 1] - sig_c[:, 1, 0]),
        "p_k_Pa": -(sig_k[:, 0, 0] + sig_k[:, 1, 1]) / 2, "tau_k_Pa": sig_k[:, 0, 1],
        "sigma_k_22_Pa": sig_k[:, 1, 1], "p_rot_Pa": -sig_r,
        "phi": sums.strip_area_m2.to_numpy() / (L_x1 * strip_h),
        "gamma_dot_layer_per_s": stress.slope_from_sums(sums.mass_kg, sums.mz_kg_m, sums.mzz_kg_m2, sums.mvx_kg_m_s,
                                                         sums.mzvx_kg_m2_s),
        "drag_shear_Pa": (sums.drag_top_N + sums.drag_mid_N).to_numpy() / (L_x1 * h) if drag else 0.0,
        "v_fluct_rms_m_s": np.sqrt((dvx2 + dvy2).sum(1) / b["n"].sum(1)),
        # Mean distance between the centres of touching floes [m] (NaN: no contact sums, or none).
        "branch_length_m": (sums.branch_sum_m / sums.contacts_weight.where(sums.contacts_weight > 0)).to_numpy(),
    })
    count = b["n"].sum(0)
    with np.errstate(invalid="ignore", divide="ignore"):
        var_u1, var_u2 = dvx2.sum(0) / count, dvy2.sum(0) / count
    profile = pd.DataFrame({"x2_m": xi * sums.thick_m.mean(), "x2_over_H": xi, "u1_m_s": ux, "u2_m_s": uy,
                            "var_u1_m2_s2": var_u1, "var_u2_m2_s2": var_u2, "n_samples": count.astype(int)})
    return series, profile

