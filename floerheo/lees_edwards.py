"""The rate-controlled shear mode: a fully periodic cell sheared at imposed rates with
the box height holding sigma_22 at the target pressure (inputs/shear_lees_edwards.lmp).

Each run steps through the target inertial numbers of ``lees_edwards.inertial_numbers``;
a target I becomes a shear rate gamma_dot = I sqrt(p / rho) / d_a. Each step has a
strain-based spin-up (discarded) and an averaging window; the reduction tests the
window for steady state (no drift between its halves) and for the held pressure.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pandas as pd

from . import blocking, checkpoint, config, contact, dumps, fsd, progress, reduce
from .lammps_run import INPUTS_DIR


def shear_rates_per_s(cfg: dict, pressure_Pa: float, d_a_m: float) -> list[float]:
    """gamma_dot = I sqrt(p/rho) / d_a for each target inertial number (ascending)."""
    rho = cfg["floe"]["density_kg_m3"]
    return [float(I * np.sqrt(pressure_Pa / rho) / d_a_m) for I in sorted(cfg["lees_edwards"]["inertial_numbers"])]


# The height feedback (inputs/shear_lees_edwards.lmp) relaxes with tau_p = n t_i, t_i = d_a sqrt(rho / p)
# the inertial time of the target rates (gamma_dot = I / t_i), and averages p_yy over tau_p / 30.
# Measured (I = 0.1-0.2): with p_yy averaged over a fixed 200 steps, tau_p = 0.1-0.3 t_i ran away at
# stiffness number 833 and at k_n = E h alike (not with dt x stiffness); with the tau_p / 30 average,
# the rms of L_y through the window at k_n = E h, 600 Pa (81 discs) was 12 % at n = 0.1 (the pack
# blew apart to phi ~ 0.5), 5 % at 0.3, 3 % at 1 and 1 % at 3, and 2.2 %, 1.4 %, 0.7 %, 0.3 % at
# stiffness number 833 (257 floes, 6 kPa). At n = 1 the same faithful cell, with its rates set
# from the exact truncated d_a, ran away into a burst of kinetic energy (caught by the guard)
# while n = 1.5, 2 and 3 held: the limit keeps a margin of 2 above that.
PRESSURE_TIME_INERTIAL_MIN = 2.0
# Every rate's spin-up lasts at least lees_edwards.spinup_feedback_times loop times tau_p (and at
# least spinup_strain), and no fewer than this: with one loop time at I ~ 1 the demo's cells
# entered the window with the height still oscillating (quarter means 555, 660, 606, 585 m) and
# phi drifting through it.
SPINUP_LOOP_TIMES_MIN = 2.0


def pressure_time_s(cfg: dict, pressure_Pa: float, d_a_m: float) -> float:
    """tau_p of the height feedback: lees_edwards.pressure_time_inertial x d_a sqrt(rho / p) [s]."""
    return cfg["lees_edwards"]["pressure_time_inertial"] * d_a_m * np.sqrt(cfg["floe"]["density_kg_m3"] / pressure_Pa)


def spinup_s(cfg: dict, gamma_dot_per_s, tau_p_s: float):
    """Spin-up of each rate [s]: spinup_strain / gamma_dot, and at least spinup_feedback_times
    feedback times tau_p (so the height has settled at high rates, where the strain passes fast)."""
    le = cfg["lees_edwards"]
    return np.maximum(le["spinup_strain"] / np.asarray(gamma_dot_per_s, dtype=float),
                      le["spinup_feedback_times"] * tau_p_s)


def window_s(cfg: dict, gamma_dot_per_s, tau_p_s: float):
    """Averaging window of each rate [s]: window_strain / gamma_dot, and at least
    window_feedback_times feedback times tau_p. phi and the cell height follow the loop, so a
    window of a fraction of tau_p (the demo's strain 2 at I >= 0.4) holds too few independent
    loop swings for their block standard errors: measured in bench/replicas, phi at I = 2 had
    rms z 2.4 on a strain-2 window and 0.67 on one of 10 loop times."""
    le = cfg["lees_edwards"]
    return np.maximum(le["window_strain"] / np.asarray(gamma_dot_per_s, dtype=float),
                      le["window_feedback_times"] * tau_p_s)


def preflight_problems(cfg: dict) -> list[str]:
    """Settings of the rate-controlled mode whose pressure loop would not hold sigma_22, each with
    the limit it breaks (empty for the wall mode)."""
    if cfg.get("shear_mode") != "lees_edwards":
        return []
    le = cfg["lees_edwards"]
    n, problems = le["pressure_time_inertial"], []
    if n < PRESSURE_TIME_INERTIAL_MIN:
        problems.append(f"lees_edwards.pressure_time_inertial = {n:g} is below {PRESSURE_TIME_INERTIAL_MIN:g}: "
                        "the box-height feedback oscillates and runs away when it is faster than the floes "
                        "can rearrange (inertial time d_a sqrt(rho/p))")
    if le["spinup_feedback_times"] < SPINUP_LOOP_TIMES_MIN:
        problems.append(f"lees_edwards.spinup_feedback_times = {le['spinup_feedback_times']:g} is below "
                        f"{SPINUP_LOOP_TIMES_MIN:g}: the cell height has not settled when the window starts")
    return problems


def output_names(cfg: dict) -> list[str]:
    n = len(cfg["lees_edwards"]["inertial_numbers"])
    return ["timeseries.txt", "cell.json", "window_means.txt"] + [f"profile_{k}.txt" for k in range(n)]


def variables(cfg: dict, group: config.RunGroup, radii_m, d_a_m: float) -> dict:
    le, oc, out = cfg["lees_edwards"], cfg["ocean"], cfg["output"]
    rates = shear_rates_per_s(cfg, group.pressure_Pa, d_a_m)
    return {
        **contact.material_variables(cfg, group.pressure_Pa),
        **contact.neighbor_variables(cfg, radii_m),
        "version": group.version,
        "pressure": group.pressure_Pa,
        "gamma_dots": [f"{g:.10g}" for g in rates],
        "n_rates": len(rates),
        "spinup_strain": le["spinup_strain"],
        "spinup_feedback_times": le["spinup_feedback_times"],
        "window_strain": le["window_strain"],
        "window_feedback_times": le["window_feedback_times"],
        "pressure_time_inertial": le["pressure_time_inertial"],
        "d_inertial": d_a_m,
        "timeseries_per_window": out["timeseries_per_window"],
        "thermo_per_step": out["thermo_per_step"],
        "rho_w": oc["density_kg_m3"],
        "cdw": oc["drag_coefficient"],
    }


def _resume_after(rates: list[str]):
    """The deck variables of a run resumed from the restart at the end of a rate: the rates
    still to run, and the one the restart's velocities carry (floerheo/checkpoint.py)."""
    def resume(folder: Path) -> dict:
        done = int(dumps.read_timeseries(folder / "timeseries.txt").rate_index.iloc[-1]) + 1
        means = folder / "window_means.txt"  # a rate finished after the restart is run again
        means.write_text("".join(ln for ln in means.read_text().splitlines(keepends=True)
                                 if ln.startswith("#") or int(ln.split()[0]) < done))
        return {"rate_first": done, "g_prev_first": rates[done - 1], "gamma_dots": rates[done:]}
    return resume


def run_shear(cfg: dict, group: config.RunGroup, floes_csv, fsd_json, prepared_data, out_dir, log_path,
              mpi_tasks: int = 1, mpi: str = "mpiexec") -> None:
    """One run of the Lees-Edwards cell, with a restart at the end of every rate; a rerun after
    a kill resumes from the newest (floerheo/checkpoint.py; no restarts within a rate: its box
    height feedback lives in fix deform and a moving average that a restart does not keep)."""
    radii = pd.read_csv(floes_csv).r_m.to_numpy()
    info = json.loads(Path(fsd_json).read_text())
    d_a, _ = fsd.inertial_length_m(info, cfg["reduce"]["inertial_length"])
    out_dir = Path(out_dir)
    deck_vars = {**variables(cfg, group, radii, d_a), "data_in": "prepared.data"}
    checkpoint.run(INPUTS_DIR / "shear_lees_edwards.lmp", deck_vars,
                   outputs={name: out_dir / name for name in output_names(cfg)}, log_path=log_path,
                   inputs={"prepared.data": prepared_data}, folder=checkpoint.folder_for(out_dir), checkpoint_s=0,
                   mpi_tasks=mpi_tasks, mpi=mpi, progress=progress.Reporter("rate step"),
                   progress_s=progress.INTERVAL_S, resume=_resume_after(deck_vars["gamma_dots"]))


def read_profile(path, expected_frames: int | None = None) -> pd.DataFrame:
    """Window-mean u1 per x2 bin (and its standard error) from the deck's fix ave/chunk file
    (instantaneous profiles, ``expected_frames`` of them: one per window sample of the time series)."""
    arr = dumps.read_chunk_profiles(path, expected_frames)  # (frames, chunks: chunk, x2/H, count, vx)
    return pd.DataFrame({"x2_over_H": arr[0, :, 1], "u1_m_s": arr[:, :, 3].mean(axis=0),
                         "u1_se": arr[:, :, 3].std(axis=0, ddof=1) / np.sqrt(arr.shape[0]),
                         "n_samples": arr[:, :, 2].sum(axis=0)})


def profile_rates_per_s(blocks: np.ndarray, height_m: float) -> np.ndarray:
    """Slope du1/dx2 [1/s] of each instantaneous profile (dumps.read_chunk_profiles), fitted
    over the cell's height ``height_m`` with each chunk weighted by its floe count."""
    x = blocks[0, :, 1] * height_m
    return np.array([np.polyfit(x, b[:, 3], 1, w=np.sqrt(np.maximum(b[:, 2], 0)))[0] for b in blocks])


def reduce_run(shear_dir, fsd_info: dict, cfg: dict):
    """steps.csv rows (one per target I) in the rheology.csv contract, and the profiles."""
    shear_dir = Path(shear_dir)
    cell = dumps.read_cell(shear_dir / "cell.json")
    ts = dumps.read_timeseries(shear_dir / "timeseries.txt", dumps.lees_edwards_counts(cell).window_samples)
    h, rho = cfg["floe"]["thickness_m"], cfg["floe"]["density_kg_m3"]
    targets = sorted(cfg["lees_edwards"]["inertial_numbers"])
    out, profiles = [], []
    for k, I_target in enumerate(targets):
        w = ts[(ts.rate_index == k) & (ts.phase == 1)]
        # LAMMPS's pressure tensor P = sum r (x) f / V (pxy = r_x f_y); sigma = -P / h [Pa].
        s11, s22 = -w.P_xx_Nm.to_numpy() / h, -w.P_yy_Nm.to_numpy() / h
        tau = -w.P_xy_Nm.to_numpy() / h  # sigma_21: the pressure tensor keeps r_x f_y only
        p = -(s11 + s22) / 2
        area = (w.L_x1_m * w.L_x2_m).to_numpy()
        p_k = ((w.Pk_xx_Nm + w.Pk_yy_Nm) / 2).to_numpy() / h
        tau_k = -w.Pk_xy_Nm.to_numpy() / h
        p_rot = -(w.erot_J.to_numpy() / area) / h  # rotational part: tensile
        gdot = float(w.gamma_dot_per_s.iloc[0])
        p_mean = p.mean()
        se_p = blocking.block_standard_error(p)
        mu_series = tau / p
        layer_rates = profile_rates_per_s(dumps.read_chunk_profiles(shear_dir / f"profile_{k}.txt", len(w)), w.L_x2_m.mean())
        row = {
            "theta_index": k, "theta_deg": np.nan, "inertial_number_target": I_target,
            "n_frames": len(w), "window_s": float(w.time_s.iloc[-1] - w.time_s.iloc[0]),
            "strain_window": float(w.strain.iloc[-1] - w.strain.iloc[0]),
            "v_top_mean": np.nan, "v_top_var": np.nan, "v_top_se": np.nan,
            "L_x2_m": float(w.L_x2_m.mean()),
            "gamma_dot_per_s": gdot, "gamma_dot_se": 0.0,
            "gamma_dot_layer_per_s": float(layer_rates.mean()),
            "gamma_dot_layer_se": blocking.block_standard_error(layer_rates),
            "p_c_Pa": float(p_mean), "p_c_se": se_p,
            "tau_c_Pa": float(tau.mean()), "tau_c_se": blocking.block_standard_error(tau),
            "tau_c_antisym_Pa": np.nan,
            "sigma_c_11_Pa": float(s11.mean()), "sigma_c_22_Pa": float(s22.mean()),
            "p_k_Pa": float(p_k.mean()), "tau_k_Pa": float(tau_k.mean()), "p_rot_Pa": float(p_rot.mean()),
            "p_t_Pa": float(p_mean + p_k.mean() + p_rot.mean()), "tau_t_Pa": float(tau.mean() + tau_k.mean()),
            "mu": float(tau.mean() / p_mean), "mu_se": blocking.ratio_standard_error(tau, p),
            "mu_t": float((tau.mean() + tau_k.mean()) / (p_mean + p_k.mean() + p_rot.mean())),
            "contact_stress_source": "pressure tensor (pair) of the whole cell",
            "phi": float(w.phi.mean()), "phi_se": blocking.block_standard_error(w.phi.to_numpy()),
            "v_fluct_rms_m_s": np.nan,
            "quasi_static": False,
            # Steady: no drift of mu, of the pressure, nor of the cell height the loop sets.
            **reduce.steady_columns([f"{name} drifts through the window" for name, x in
                                     (("mu", mu_series), ("p^c", p), ("L_x2", w.L_x2_m)) if not blocking.drift_free(x)]),
            "v_top_n_effective": np.nan,
            "kinetic_stress_reference": "imposed linear profile (compute temp/deform)",
            "control_volume": "the whole periodic cell",
        }
        rates = {"layer": (row["gamma_dot_layer_per_s"], row["gamma_dot_layer_se"]), "boundary": (gdot, 0.0)}
        row.update(reduce.inertial_columns(reduce.lengths_of(fsd_info), rates, rho, p_mean, se_p, cfg))
        row.update(reduce.usability(row, -row["sigma_c_22_Pa"] / cell["pressure_target_Pa"], row["L_x2_m"], cfg,
                                    reduce.radius_ratio_of(fsd_info)))
        out.append(row)
        prof = read_profile(shear_dir / f"profile_{k}.txt", expected_frames=len(w))
        prof.insert(0, "gamma_dot_per_s", gdot)
        prof.insert(0, "theta_deg", np.nan)
        prof.insert(0, "theta_index", k)
        profiles.append(prof)
    return pd.DataFrame(out), pd.concat(profiles, ignore_index=True)


def profile_linearity(profile: pd.DataFrame, gamma_dot: float, height_m: float) -> float:
    """Largest deviation of the mean profile from its best straight line, relative to the
    imposed velocity difference gamma_dot * height across the cell."""
    x = profile.x2_over_H.to_numpy()
    u = profile.u1_m_s.to_numpy()
    fit = np.polyval(np.polyfit(x, u, 1), x)
    return float(np.max(np.abs(u - fit)) / (gamma_dot * height_m))
