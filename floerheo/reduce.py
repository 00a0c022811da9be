"""Reduce one shear run to stresses, mu, I and phi per theta step (spec sections 4, 6, 7).

Per averaging window (theta step):
  - contact stress sigma^c over the sheared middle layer, from the per-contact frames;
  - kinetic stress with fluctuations about the window's binned mean velocity
    profile u(x2) (mass-weighted, ``reduce.profile_bins`` bins), plus the
    rotational part (1/2V) sum M Omega^2;
  - p^c, tau^c, mu = tau^c/p^c, mu^t from the total stress, phi = floe area / V;
  - V_top mean and variance from the top-body time series, gamma_dot = V_top/L_x2,
    I = d_a gamma_dot sqrt(rho/p^c);
  - standard errors by block averaging over frames (blocking.py).
Stresses are in Pa (2d stress divided by h). The control volume V is the middle
layer: L_x1 times the height between the frozen line and the top body's lower
line (which moves with the top body).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd

from . import blocking, dumps, stress

KINETIC_REFERENCE = "binned mean velocity profile u(x2) of the averaging window"


def reduce_window(frames, contacts, cell: dict, cfg: dict, n_bins: int):
    """Per-frame stress series and the window's velocity profile."""
    h = cfg["floe"]["thickness_m"]
    areal = cfg["floe"]["density_kg_m3"] * h
    first = frames[0]
    mass = areal * np.pi * first.radius_m**2
    inertia = 0.5 * mass * first.radius_m**2
    mid = first.types == 2
    top = first.types == 3
    anchor = cell["ycm_bottom_0_m"] - cell["y_frozen_m"]
    top_line_0 = cell["y_top_m"] - cell["y_frozen_m"]
    ycm_top_0 = cell["ycm_top_0_m"] - cell["y_frozen_m"]

    heights, thick = [], []
    for fr in frames:
        z = fr.height_m(mass, anchor)
        heights.append(z)
        thick.append(top_line_0 + np.average(z[top], weights=mass[top]) - ycm_top_0)
    thick = np.asarray(thick)
    edges = np.linspace(0.0, thick.mean(), n_bins + 1)

    # Window-mean profile from all frames together, then fluctuations about it.
    z_all = np.concatenate([z[mid] for z in heights])
    vx_all = np.concatenate([fr.vx_m_s[mid] for fr in frames])
    vy_all = np.concatenate([fr.vy_m_s[mid] for fr in frames])
    m_all = np.tile(mass[mid], len(frames))
    ux, uy, idx_all = stress.binned_mean_velocity(z_all, vx_all, vy_all, m_all, edges)
    dvx, dvy = vx_all - ux[idx_all], vy_all - uy[idx_all]
    nb = len(edges) - 1
    count = np.bincount(idx_all, minlength=nb)
    with np.errstate(invalid="ignore", divide="ignore"):
        var_u1 = np.bincount(idx_all, weights=dvx**2, minlength=nb) / count
        var_u2 = np.bincount(idx_all, weights=dvy**2, minlength=nb) / count
    profile = pd.DataFrame({"x2_m": 0.5 * (edges[1:] + edges[:-1]), "x2_over_H": 0.5 * (edges[1:] + edges[:-1]) / edges[-1],
                            "u1_m_s": ux, "u2_m_s": uy, "var_u1_m2_s2": var_u1, "var_u2_m2_s2": var_u2, "n_samples": count})

    rows = []
    n_mid = int(mid.sum())
    for k, fr in enumerate(frames):
        area = cell["L_x1_m"] * thick[k]
        if contacts is not None:
            c = contacts.get(fr.step)
            if c is None:
                raise ValueError(f"no contact frame at step {fr.step}")
            sig_c = stress.contact_stress(c, area, stress.contact_weights(c)) / h
        else:
            sig_c = np.full((2, 2), np.nan)  # from the time series instead (reduce_run)
        sl = slice(k * n_mid, (k + 1) * n_mid)
        sig_k = stress.kinetic_stress(mass[mid], dvx[sl], dvy[sl], area) / h
        sig_r = stress.rotational_stress(inertia[mid], fr.omega_rad_s[mid], area) / h
        rows.append({
            "step": fr.step, "area_m2": area,
            "p_c_Pa": stress.pressure(sig_c), "tau_c_Pa": stress.shear_stress(sig_c),
            "sigma_c_11_Pa": sig_c[0, 0], "sigma_c_22_Pa": sig_c[1, 1],
            "tau_c_antisym_Pa": 0.5 * (sig_c[0, 1] - sig_c[1, 0]),
            "p_k_Pa": stress.pressure(sig_k), "tau_k_Pa": stress.shear_stress(sig_k),
            "p_rot_Pa": stress.pressure(sig_r),
            "phi": np.sum(np.pi * fr.radius_m[mid] ** 2) / area,
            "v_fluct_rms_m_s": float(np.sqrt(np.mean(dvx[sl] ** 2 + dvy[sl] ** 2))),
        })
    return pd.DataFrame(rows), profile


def layer_thickness_m(L_x2_m, cell: dict):
    """Height of the sheared layer: frozen line to the top body's lower line, which moves
    with the top body (L_x2 - L_x2_0 is its displacement) [m]."""
    return cell["y_top_m"] - cell["y_frozen_m"] + np.asarray(L_x2_m) - cell["L_x2_0_m"]


def stress_from_layer_sums(S_xx, S_yy, S_xy, area_m2, h: float) -> pd.DataFrame:
    """Contact stress [Pa] from the layer's summed per-floe stress/atom S [N m].

    LAMMPS stores S_xy = -(1/2) sum r_x f_y only, so the shear stress here is
    sigma_21 = sum f_2 l_1 / V, which differs from the spec's sigma_12 by twice
    the antisymmetric part (below 1 % of tau^c in the default sweep, see
    tau_c_antisym_Pa of a run with contact frames)."""
    s11, s22, s21 = (np.asarray(S) / area_m2 / h for S in (S_xx, S_yy, S_xy))
    return pd.DataFrame({"p_c_Pa": -(s11 + s22) / 2, "tau_c_Pa": s21, "sigma_c_11_Pa": s11, "sigma_c_22_Pa": s22})


def layer_stress_series(win, cell: dict, h: float) -> pd.DataFrame:
    """Contact stress of the sheared layer from the time series' summed stress/atom [Pa]."""
    area = cell["L_x1_m"] * layer_thickness_m(win.L_x2_m.to_numpy(), cell)
    return stress_from_layer_sums(win.S_xx_Nm, win.S_yy_Nm, win.S_xy_Nm, area, h)


def reduce_run(shear_dir: str | Path, fsd_info: dict, cfg: dict):
    """Rows of steps.csv (one per theta step) and the velocity profiles of a run."""
    shear_dir = Path(shear_dir)
    cell = dumps.read_cell(shear_dir / "cell.json")
    counts = dumps.wall_counts(cell)
    ts = dumps.read_timeseries(shear_dir / "timeseries.txt", counts.window_samples)
    rho = cfg["floe"]["density_kg_m3"]
    d_a = fsd_info["d_a_closed_form_m"] or fsd_info["d_a_sample_m"]
    out, profiles = [], []
    for k in range(int(cell["n_theta"])):
        frames = dumps.read_frames(shear_dir / f"frames_{k}.dump", counts.frames[k])
        contact_file = shear_dir / f"contacts_{k}.dump"
        contacts = dumps.read_contacts(contact_file, counts.frames[k]) if contact_file.exists() else None
        series, profile = reduce_window(frames, contacts, cell, cfg, cfg["reduce"]["profile_bins"])
        win = ts[(ts.theta_index == k) & (ts.phase == 1)]
        # Contact stress: from the contact frames when written, else the layer's summed stress/atom.
        cstress = series if contacts is not None else layer_stress_series(win, cell, cfg["floe"]["thickness_m"])
        v_top, L_x2 = win.v_top_m_s.to_numpy(), win.L_x2_m.to_numpy()
        gamma_dot = v_top.mean() / L_x2.mean()
        se_gamma = blocking.block_standard_error(v_top) / L_x2.mean()
        p_c, tau_c = cstress.p_c_Pa.to_numpy(), cstress.tau_c_Pa.to_numpy()
        p_mean = p_c.mean()
        mu = tau_c.mean() / p_mean
        inertial = d_a * gamma_dot * np.sqrt(rho / p_mean) if p_mean > 0 else np.nan
        se_p = blocking.block_standard_error(p_c)
        se_inertial = abs(inertial) * np.hypot(se_gamma / gamma_dot if gamma_dot else np.inf, 0.5 * se_p / p_mean)
        theta = float(win.theta_deg.iloc[0])
        out.append({
            "theta_index": k, "theta_deg": theta,
            "n_frames": len(series), "window_s": float(win.time_s.iloc[-1] - win.time_s.iloc[0]),
            "v_top_mean": float(v_top.mean()), "v_top_var": float(v_top.var(ddof=1)),
            "v_top_se": blocking.block_standard_error(v_top),
            "L_x2_m": float(L_x2.mean()),
            "gamma_dot_per_s": float(gamma_dot), "gamma_dot_se": float(se_gamma),
            "p_c_Pa": float(p_mean), "p_c_se": se_p,
            "tau_c_Pa": float(tau_c.mean()), "tau_c_se": blocking.block_standard_error(tau_c),
            "tau_c_antisym_Pa": float(series.tau_c_antisym_Pa.mean()),
            "sigma_c_11_Pa": float(cstress.sigma_c_11_Pa.mean()), "sigma_c_22_Pa": float(cstress.sigma_c_22_Pa.mean()),
            "p_k_Pa": float(series.p_k_Pa.mean()), "tau_k_Pa": float(series.tau_k_Pa.mean()),
            "p_rot_Pa": float(series.p_rot_Pa.mean()),
            "p_t_Pa": float(p_mean + series.p_k_Pa.mean() + series.p_rot_Pa.mean()),
            "tau_t_Pa": float(tau_c.mean() + series.tau_k_Pa.mean()),
            "mu": float(mu), "mu_se": blocking.ratio_standard_error(tau_c, p_c),
            "mu_t": float((tau_c.mean() + series.tau_k_Pa.mean())
                          / (p_mean + series.p_k_Pa.mean() + series.p_rot_Pa.mean())),
            "contact_stress_source": "contact frames" if contacts is not None else "summed stress/atom time series",
            "inertial_number": float(inertial), "inertial_number_se": float(se_inertial),
            "phi": float(series.phi.mean()), "phi_se": blocking.block_standard_error(series.phi.to_numpy()),
            "v_fluct_rms_m_s": float(series.v_fluct_rms_m_s.mean()),
            # Spec section 4: quasi-static where the variance of V_top exceeds its mean.
            # Read dimensionally (a variance against a squared mean), i.e. the top body's
            # velocity fluctuations exceed its mean velocity: creep, not steady flow.
            "quasi_static": bool(v_top.var(ddof=1) > v_top.mean() ** 2),
            "kinetic_stress_reference": KINETIC_REFERENCE,
        })
        profile.insert(0, "theta_deg", theta)
        profile.insert(0, "theta_index", k)
        profiles.append(profile)
    return pd.DataFrame(out), pd.concat(profiles, ignore_index=True)
