"""Reduce one shear run to stresses, mu, I and phi per theta step (spec sections 4, 6, 7).

Reading (dumps.py) is kept apart from the maths: the wall deck sums what the reduction needs on
every frame step of a window (its in-situ records, insitu.py); ``reduce_run`` reads them, or makes
the same sums from the floe and contact frames of a run that wrote them (``source="frames"``,
``frame_series``); insitu.series_from_sums turns the sums into per-frame series, ``window_row``
turns those series and the top-body time series into one row of steps.csv, and
``inertial_columns`` and ``usability`` (shared with the Lees-Edwards mode) give the inertial
numbers and the flags. Per averaging window:

  - control volume V = L_x1 H, H the distance between the force-weighted contact lines of
    the layer with the frozen bottom and with the rigid top (stress.contact_line_heights) over
    the window's frames; from floe frames without contact frames, H is the height from the
    frozen line to the top body's lower line;
  - contact stress sigma^c over V from the contact sums (both off-diagonals, not symmetrised),
    or from the summed stress/atom of the time series;
  - kinetic stress with fluctuations about the window's binned mean velocity profile u(x2)
    (mass-weighted, ``reduce.profile_bins`` bins of the layer's reduced height), plus the
    rotational part (1/2V) sum M Omega^2;
  - p^c, tau^c, mu = tau^c/p^c, mu^t from the total stress, phi = floe area between a frame's
    contact lines (disc-strip intersections of every floe) / that strip's area, averaged over frames;
  - gamma_dot two ways: the boundary rate V_top / L_x2 and the layer rate, the mass-weighted
    slope du1/dx2 of the sheared floes' velocities (per frame; mean and block error);
  - I = d gamma_dot sqrt(rho / p^c) for each d_a definition and each rate;
  - standard errors by block averaging over frames (blocking.py);
  - flags: quasi_static, steady (with steady_reason: the failed criteria), pressure_held, phi_valid
    (below the densest packing of the floe set's sizes), enough_floes, homogeneous_shear (the drag's
    share of the applied shear stress), usable.
Body force (version B): tau^c stays the layer average, the stress at the layer's mid-height
under a drag spread through the layer; the steady state's momentum balance that it is held
against includes the drag integrated over the layer (``expected_shear_stress``).
Stresses are in Pa (2d stress divided by h).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd

from . import blocking, dumps, fsd, insitu, stress

KINETIC_REFERENCE = "binned mean velocity profile u(x2) of the averaging window"
CONTROL_VOLUME = {True: "force-weighted contact lines with the frozen bottom and the rigid top",
                  False: "frozen line to the top body's lower line"}
SHEAR_RATES = {"layer": "gamma_dot_layer_per_s", "boundary": "gamma_dot_per_s"}


def frame_series(frames, contacts, cell: dict, cfg: dict, n_bins: int, drag: bool = False):
    """Per-frame series of a window (stresses [Pa], layer height [m], layer rate [1/s], phi,
    drag term [Pa]) and the window's velocity profile from its floe frames and contact frames
    ({step: array} or None), through the sums the in-situ records hold (insitu.py)."""
    sums, bins = insitu.frame_sums(frames, contacts, cell, cfg, n_bins)
    return insitu.series_from_sums(sums, bins, cell, cfg, drag)


def window_layer_lines(frames, contacts, heights, top_line_m) -> tuple[float, float]:
    """Heights [m] of the layer's bottom and top lines over a window (insitu.window_lines) from
    its floe heights and contact frames; without contact frames, the frozen line and the top
    body's lower line."""
    if contacts is None:
        return 0.0, float(np.mean(top_line_m))
    rows = []
    for fr, z in zip(frames, heights):
        c = contacts.get(fr.step)
        if c is None:
            raise ValueError(f"no contact frame at step {fr.step}")
        lines = stress.contact_line_heights(c, fr.ids, z)
        rows.append({"F_bottom_N": lines["force_bottom_N"], "z_lo_m": np.nan_to_num(lines["z_bottom_m"]),
                     "F_top_N": lines["force_top_N"], "z_hi_m": np.nan_to_num(lines["z_top_m"])})
    return insitu.window_lines(pd.DataFrame(rows))


def drag_shear_stress(frame, z_above_bottom_m, H_m: float, L_x1_m: float, cfg: dict) -> float:
    """What the drag takes off the layer-averaged shear stress in steady state [Pa] (< 0 for
    a flow along +x1): (D_top + sum_i D_i z_i / H) / (L_x1 h), D the x1 drag of the top body's
    floes and of each layer floe i at height z_i above the bottom contact line (insitu.drag_sums).
    It follows from d tau/dx2 = -b_1 integrated down from the top, where tau = (F_ext tan(theta) + D_top) / (L_x1 h)."""
    return float(sum(insitu.drag_sums(frame, z_above_bottom_m, H_m, cfg)) / (L_x1_m * cfg["floe"]["thickness_m"]))


def expected_shear_stress(pressure_Pa: float, theta_deg: float, drag_shear_Pa: float = 0.0) -> float:
    """Layer-averaged shear stress of steady simple shear [Pa]: p tan(theta) plus the drag term."""
    return float(pressure_Pa * np.tan(np.radians(theta_deg)) + drag_shear_Pa)


def momentum_balanced(tau_Pa: float, tau_se: float, tau_expected_Pa: float, tolerance: float) -> bool:
    """tau within ``tolerance`` of its steady-state value, sampling error (2 se) allowed on top:
    |tau - tau_expected| <= tolerance |tau_expected| + 2 se."""
    return bool(abs(tau_Pa - tau_expected_Pa) <= tolerance * abs(tau_expected_Pa) + 2 * tau_se)


def steady_columns(failed: list[str]) -> dict:
    """``steady`` and ``steady_reason`` (the failed criteria, "; "-joined; empty when steady)."""
    return {"steady": not failed, "steady_reason": "; ".join(failed)}


def top_body_steady(v_top, theta_deg: float, tau_t_Pa: float, tau_se: float, tau_expected_Pa: float,
                    tolerance: float) -> dict:
    """Steady-state test of a wall-mode window from the top body's velocity V_top [m/s]:
    enough effective samples of V_top to judge it (n / (2 tau_int) >= blocking.MIN_EFFECTIVE_SAMPLES:
    below, its drift test and its error rest on a handful of independent values), no drift of
    V_top, and the momentum balance tau^t against tau_expected (not at theta = 0, where nothing
    drives a flow). Returns ``steady_columns`` and ``v_top_n_effective``."""
    n_eff = blocking.mean_error(v_top).n_effective
    failed = []
    if not n_eff >= blocking.MIN_EFFECTIVE_SAMPLES:
        failed.append(f"{n_eff:.3g} effective samples of V_top (fewer than {blocking.MIN_EFFECTIVE_SAMPLES:g})")
    if not blocking.drift_free(v_top):
        failed.append("V_top drifts through the window")
    if theta_deg != 0 and not momentum_balanced(tau_t_Pa, tau_se, tau_expected_Pa, tolerance):
        failed.append(f"momentum balance tau^t / tau_expected = {tau_t_Pa / tau_expected_Pa:.3g}")
    return {**steady_columns(failed), "v_top_n_effective": float(n_eff)}


def inertial_columns(lengths_m: dict, rates: dict, rho: float, p_Pa: float, p_se: float, cfg: dict) -> dict:
    """The inertial numbers I = d gamma_dot sqrt(rho / p) of a row, and the one the fits use.

    ``lengths_m``: {definition: d [m]} as fsd.INERTIAL_LENGTHS (None where undefined);
    ``rates``: {"layer": (gamma_dot, se), "boundary": (gamma_dot, se)} [1/s]. The configured
    length (``reduce.inertial_length``, chosen by fsd.inertial_length_m) and rate
    (``reduce.shear_rate``) give ``inertial_number``; its standard error combines the rate's
    and half the pressure's relative errors."""
    d, d_name = fsd.inertial_length_m({fsd.INERTIAL_LENGTHS[k]: v for k, v in lengths_m.items()},
                                      cfg["reduce"]["inertial_length"])
    rate_name = cfg["reduce"]["shear_rate"]
    gamma, gamma_se = rates[rate_name]
    scale = np.sqrt(rho / p_Pa) if p_Pa > 0 else np.nan

    def inertial(length, rate):
        return float(length * rate * scale) if length is not None else np.nan

    I = inertial(d, gamma)
    rel = np.hypot(gamma_se / gamma if gamma else np.inf, 0.5 * p_se / p_Pa if p_Pa > 0 else np.inf)
    out = {"inertial_length_m": d, "inertial_length_definition": d_name,
           "shear_rate_per_s": float(gamma), "shear_rate_definition": rate_name,
           "inertial_number": I, "inertial_number_se": float(abs(I) * rel)}
    for name, length in lengths_m.items():
        out[f"inertial_number_{name}"] = inertial(length, gamma)
    for name, (rate, _) in rates.items():
        out[f"inertial_number_{name}_rate"] = inertial(d, rate)
    return out


# Densest packings of discs whose radii lie in [q r_max, r_max]: pi / (2 sqrt 3) (the hexagonal
# packing of equal discs) for q > 0.742 (Blind 1969), and for any q at most the density of the
# triangle of one disc of radius 1 and two of radius q touching each other (Florian 1960),
# which tends to 1 as q -> 0: polydisperse packings fill the gaps of the large discs.
HEXAGONAL_PACKING = np.pi / (2 * np.sqrt(3))
BLIND_RADIUS_RATIO = 0.742


def max_packing_fraction(radius_ratio: float) -> float:
    """Upper bound of the area fraction phi of any packing of discs with radii between
    ``radius_ratio`` x r_max and r_max (r_min / r_max of the floe set): pi / (2 sqrt 3) = 0.9069
    above a ratio of 0.742 (Blind 1969: no mix of such sizes packs denser than equal discs),
    else Florian's (1960) bound, the covered fraction of the triangle joining the centres of
    a disc of radius 1 and two of radius q = ``radius_ratio``, all touching (0.973-0.978 for
    the demo's floe sets, q ~ 0.06; 1 as q -> 0)."""
    q = float(radius_ratio)
    if not 0 < q <= 1:
        raise ValueError(f"radius ratio r_min / r_max = {q!r} outside (0, 1]")
    if q > BLIND_RADIUS_RATIO:
        return float(HEXAGONAL_PACKING)
    apex = 2 * np.arcsin(q / (1 + q))  # at the large disc's centre
    base = (np.pi - apex) / 2  # at each small disc's centre
    return float((apex / 2 + base * q**2) / (0.5 * (1 + q) ** 2 * np.sin(apex)))


def drag_share(row: dict) -> float:
    """|drag term| / (p tan theta): the fraction of the applied shear stress that the ocean
    drag takes off the layer-averaged shear stress (``drag_shear_Pa``, see
    :func:`drag_shear_stress`) in a wall-mode row. The shear stress then varies through the layer
    by about this fraction about its mean, so the row averages different local stresses. 0
    without drag; NaN at theta = 0 (nothing applied) and for rows without a drag term (Lees-Edwards:
    its ocean moves with the mean shear, so the drag has no mean part across the cell)."""
    drag = row.get("drag_shear_Pa", np.nan)
    if not np.isfinite(drag):
        return np.nan
    if drag == 0:
        return 0.0
    applied = row["tau_expected_Pa"] - drag
    return float(abs(drag) / abs(applied)) if applied != 0 else np.nan


def usability(row: dict, sigma_22_over_p: float, height_m: float, cfg: dict, radius_ratio: float) -> dict:
    """Physical-validity flags of a row: pressure held, 0 < phi < ``phi_max`` (the densest
    packing of the floe set's sizes, :func:`max_packing_fraction` of ``radius_ratio`` = r_min /
    r_max; phi counts the floes' full disc areas, so overlaps count twice, ~1e-3 of phi at the
    softest allowed stiffness), enough floes across the layer (height / inertial length >=
    ``reduce.min_floes_across``), homogeneous shear (:func:`drag_share` at most
    ``reduce.max_drag_share``; NaN passes), finite mu, mu_se > 0, I; ``usable`` when all hold
    (steadiness and creep are flagged apart), else the reasons."""
    red = cfg["reduce"]
    across = height_m / row["inertial_length_m"]
    phi_max = max_packing_fraction(radius_ratio)
    share = drag_share(row)
    flags = {"sigma_22_over_p": float(sigma_22_over_p),
             "pressure_held": bool(abs(sigma_22_over_p - 1) <= red["pressure_tolerance"]),
             "phi_max": phi_max, "phi_valid": bool(0 < row["phi"] < phi_max),
             "floes_across_layer": float(across),
             "enough_floes": bool(across >= red["min_floes_across"]),
             "drag_share": share, "homogeneous_shear": not share > red["max_drag_share"]}
    reasons = [text for key, text in (("pressure_held", "pressure not held"), ("phi_valid", "phi outside (0, phi_max)"),
                                      ("enough_floes", "too few floes across the layer"),
                                      ("homogeneous_shear", "drag share above reduce.max_drag_share")) if not flags[key]]
    if not all(np.isfinite(row[k]) for k in ("mu", "mu_se", "inertial_number")):
        reasons.append("mu or I not finite")
    elif not row["mu_se"] > 0:
        reasons.append("mu_se not positive")
    flags.update(usable=not reasons, unusable_reason="; ".join(reasons))
    return flags


def window_row(series: pd.DataFrame, cstress: pd.DataFrame, win: pd.DataFrame, cell: dict, cfg: dict,
               lengths_m: dict, radius_ratio: float) -> dict:
    """One steps.csv row from a window's per-frame series (frame_series), its contact stress
    series [Pa] (the frame series or the summed stress/atom) and its top-body time series;
    ``radius_ratio``: r_min / r_max of the floe set (:func:`usability`)."""
    rho, p_target = cfg["floe"]["density_kg_m3"], cell["pressure_target_Pa"]
    v_top, L_x2 = win.v_top_m_s.to_numpy(), win.L_x2_m.to_numpy()
    gamma_dot = v_top.mean() / L_x2.mean()
    se_gamma = blocking.block_standard_error(v_top) / L_x2.mean()
    layer_rate = series.gamma_dot_layer_per_s.to_numpy()
    p_c, tau_c = cstress.p_c_Pa.to_numpy(), cstress.tau_c_Pa.to_numpy()
    p_mean, se_p = p_c.mean(), blocking.block_standard_error(p_c)
    tau_k, p_k, p_rot = (series[k].mean() for k in ("tau_k_Pa", "p_k_Pa", "p_rot_Pa"))
    theta = float(win.theta_deg.iloc[0])
    tau_se = blocking.block_standard_error(tau_c)
    tau_expected = expected_shear_stress(p_target, theta, series.drag_shear_Pa.mean())
    row = {
        "theta_deg": theta,
        "n_frames": len(series), "window_s": float(win.time_s.iloc[-1] - win.time_s.iloc[0]),
        "v_top_mean": float(v_top.mean()), "v_top_var": float(v_top.var(ddof=1)),
        "v_top_se": blocking.block_standard_error(v_top),
        "L_x2_m": float(L_x2.mean()), "layer_height_m": float(series.layer_height_m.mean()),
        "gamma_dot_per_s": float(gamma_dot), "gamma_dot_se": float(se_gamma),
        "gamma_dot_layer_per_s": float(layer_rate.mean()),
        "gamma_dot_layer_se": blocking.block_standard_error(layer_rate),
        "p_c_Pa": float(p_mean), "p_c_se": se_p,
        "tau_c_Pa": float(tau_c.mean()), "tau_c_se": tau_se,
        "tau_c_antisym_Pa": float(series.tau_c_antisym_Pa.mean()),
        "sigma_c_11_Pa": float(cstress.sigma_c_11_Pa.mean()), "sigma_c_22_Pa": float(cstress.sigma_c_22_Pa.mean()),
        "p_k_Pa": float(p_k), "tau_k_Pa": float(tau_k), "p_rot_Pa": float(p_rot),
        "sigma_t_22_over_p": float(-(cstress.sigma_c_22_Pa.mean() + series.sigma_k_22_Pa.mean()) / p_target),
        "p_t_Pa": float(p_mean + p_k + p_rot), "tau_t_Pa": float(tau_c.mean() + tau_k),
        "mu": float(tau_c.mean() / p_mean), "mu_se": blocking.ratio_standard_error(tau_c, p_c),
        "mu_t": float((tau_c.mean() + tau_k) / (p_mean + p_k + p_rot)),
        "phi": float(series.phi.mean()), "phi_se": blocking.block_standard_error(series.phi.to_numpy()),
        "v_fluct_rms_m_s": float(series.v_fluct_rms_m_s.mean()),
        "branch_length_m": float(series.branch_length_m.mean()),
        "drag_shear_Pa": float(series.drag_shear_Pa.mean()), "tau_expected_Pa": tau_expected,
        "momentum_balance": float((tau_c.mean() + tau_k) / tau_expected) if theta else np.nan,
        # Spec section 4: quasi-static where the variance of V_top exceeds its mean.
        # Read dimensionally (a variance against a squared mean), i.e. the top body's
        # velocity fluctuations exceed its mean velocity: creep, not steady flow.
        "quasi_static": bool(v_top.var(ddof=1) > v_top.mean() ** 2),
        **top_body_steady(v_top, theta, tau_c.mean() + tau_k, tau_se, tau_expected,
                          cfg["reduce"]["momentum_balance_tolerance"]),
        "kinetic_stress_reference": KINETIC_REFERENCE,
    }
    rates = {"layer": (row["gamma_dot_layer_per_s"], row["gamma_dot_layer_se"]), "boundary": (gamma_dot, se_gamma)}
    row.update(inertial_columns(lengths_m, rates, rho, p_mean, se_p, cfg))
    # I with the mean branch length of the window's contacts in place of d_a (the length that a
    # contact-scale argument would pick; compared with the d_a's in floerheo.measures).
    row["inertial_number_branch"] = (float(row["branch_length_m"] * row["shear_rate_per_s"] * np.sqrt(rho / p_mean))
                                     if p_mean > 0 else np.nan)
    row.update(usability(row, -row["sigma_c_22_Pa"] / p_target, row["layer_height_m"], cfg, radius_ratio))
    return row


NO_FLOW_REASON = "no flow: statistics-driven window cut to stats.min_frames"


def run_length_columns(spinup, cell: dict, cfg: dict, theta_index: int) -> dict:
    """How theta step ``theta_index`` was cut: why its spin-up and window ended (windows.py's
    reasons, ``fixed`` for fixed windows), the spin-up's duration [s] and boundary strain, the
    window's block standard error of mu when it ended (statistics-driven), and ``no_flow``: the
    strain rate would not shear the layer stats.spinup_strain within shear.spinup_s +
    shear.window_s (windows.no_flow: statistics-driven, the window ended on it; fixed windows,
    the test applied to the spin-up at its end; not the quasi-static flag, which compares
    V_top's fluctuations with its mean)."""
    from . import windows
    if cell.get("stats_driven"):
        out = windows.window_columns(cell["windows"], theta_index)
        spin = next(w for w in cell["windows"] if w["theta_index"] == theta_index and w["phase"] == 0)
        return {**out, "spinup_s": (spin["end_step"] - spin["start_step"]) * cell["dt_s"]}
    strain = windows.boundary_strain(spinup.time_s, spinup.v_top_m_s, spinup.L_x2_m)
    rules = windows.Rules.from_config(cfg)
    return {"spinup_end_reason": "fixed", "spinup_strain": strain, "window_end_reason": "fixed",
            "window_end_mu_se": np.nan, "no_flow": windows.no_flow(strain, rules.spinup_s, rules)}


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


def radius_ratio_of(fsd_info: dict) -> float:
    """r_min / r_max of a floe set's fsd.json (the sample's smallest and largest diameter)."""
    return fsd_info["d_min_m"] / fsd_info["d_max_m"]


def lengths_of(fsd_info: dict) -> dict:
    """{definition: d_a [m]} of a floe set's fsd.json (None where it has none)."""
    return {name: fsd_info.get(key) for name, key in fsd.INERTIAL_LENGTHS.items()}


SOURCES = ("in-situ", "frames")
CONTACT_STRESS_SOURCES = {"in-situ": "in-situ contact sums", "frames": "contact frames",
                          "stress/atom": "summed stress/atom time series"}


def reduce_run(shear_dir: str | Path, fsd_info: dict, cfg: dict, version: str = "A", source: str = "in-situ"):
    """Rows of steps.csv (one per theta step) and the velocity profiles of a run; ``version``
    "B" takes the drag into the momentum balance of the steady-state test. ``source``: the
    in-situ records every run writes ("in-situ"), or the floe frames and, where written, the
    contact frames ("frames": the run's config had output.floe_frames; without contact frames
    the contact stress comes from the layer's summed stress/atom)."""
    if source not in SOURCES:
        raise ValueError(f"reduce_run: source = {source!r}, not one of {SOURCES}")
    shear_dir = Path(shear_dir)
    cell = dumps.read_cell(shear_dir / "cell.json")
    counts = dumps.wall_counts(cell)
    ts = dumps.read_timeseries(shear_dir / "timeseries.txt", counts.window_samples)
    n_bins = cfg["reduce"]["profile_bins"]
    out, profiles = [], []
    for k in range(int(cell["n_theta"])):
        contacts = None
        if source == "in-situ":
            sums, bins = dumps.read_insitu_window(shear_dir, k, counts.frames[k])
            stress_source = source
        else:
            frame_file, contact_file = shear_dir / f"frames_{k}.dump", shear_dir / f"contacts_{k}.dump"
            if not frame_file.exists():
                raise FileNotFoundError(f"{frame_file}: the run wrote no floe frames (set output.floe_frames: "
                                        "true to write them, or reduce its in-situ records)")
            frames = dumps.read_frames(frame_file, counts.frames[k])
            contacts = dumps.read_contacts(contact_file, counts.frames[k]) if contact_file.exists() else None
            sums, bins = insitu.frame_sums(frames, contacts, cell, cfg, n_bins)
            stress_source = "frames" if contacts is not None else "stress/atom"
        series, profile = insitu.series_from_sums(sums, bins, cell, cfg, version == "B")
        win = ts[(ts.theta_index == k) & (ts.phase == 1)]
        # Contact stress: from the contact sums, else the layer's summed stress/atom.
        cstress = series if stress_source != "stress/atom" else layer_stress_series(win, cell, cfg["floe"]["thickness_m"])
        row = {"theta_index": k,
               **window_row(series, cstress, win, cell, cfg, lengths_of(fsd_info), radius_ratio_of(fsd_info)),
               "contact_stress_source": CONTACT_STRESS_SOURCES[stress_source],
               "control_volume": CONTROL_VOLUME[stress_source != "stress/atom"],
               **run_length_columns(ts[(ts.theta_index == k) & (ts.phase == 0)], cell, cfg, k)}
        if row["window_end_reason"] == "no_flow":  # a window cut to its least length: no steady-state value
            row.update(steady_columns([r for r in (row["steady_reason"], NO_FLOW_REASON) if r]))
        out.append(row)
        profile.insert(0, "theta_deg", row["theta_deg"])
        profile.insert(0, "theta_index", k)
        profiles.append(profile)
    return pd.DataFrame(out), pd.concat(profiles, ignore_index=True)
