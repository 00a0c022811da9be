"""Contact law, time step and LAMMPS variables shared by every deck.

The decks compute the same quantities themselves (inputs/include/); these
Python versions feed the pre-run checks, the tests and the run metadata.
"""

from __future__ import annotations

import numpy as np


def stiffness_scale(cfg: dict, pressure_Pa: float | None = None) -> float:
    """k_n / (E h) of a run at ``pressure_Pa``: from numerics.stiffness_number when set
    (k_n = kappa p h, never stiffer than E h), else numerics.stiffness_scale.
    Without a pressure, the sweep's smallest (the softest contact, the longest dt)."""
    kappa = cfg["numerics"].get("stiffness_number")
    if kappa is None:
        return cfg["numerics"]["stiffness_scale"]
    p = min(cfg["sweep"]["pressure_Pa"]) if pressure_Pa is None else pressure_Pa
    return min(1.0, kappa * p / cfg["floe"]["youngs_modulus_Pa"])


def normal_stiffness_N_m(cfg: dict, pressure_Pa: float | None = None) -> float:
    """k_n = stiffness_scale * E * h for the line contact of two disc edges [N/m]."""
    return stiffness_scale(cfg, pressure_Pa) * cfg["floe"]["youngs_modulus_Pa"] * cfg["floe"]["thickness_m"]


def tangential_stiffness_N_m(cfg: dict, pressure_Pa: float | None = None) -> float:
    nu = cfg["floe"]["poisson_ratio"]
    return normal_stiffness_N_m(cfg, pressure_Pa) * 2 * (1 - nu**2) / ((2 - nu) * (1 + nu))


def disc_mass_kg(radius_m, cfg: dict):
    """m = rho h pi r^2."""
    return cfg["floe"]["density_kg_m3"] * cfg["floe"]["thickness_m"] * np.pi * np.asarray(radius_m) ** 2


def binary_contact_time_s(m_eff_kg: float, k_n_N_m: float, restitution: float | None = None) -> float:
    """Duration of a binary collision of the linear spring-dashpot.

    Undamped: pi sqrt(m_eff/k_n). With restitution e the damped oscillator
    lasts pi / omega_d = sqrt(pi^2 + ln^2 e) / omega_0.
    """
    omega0 = np.sqrt(k_n_N_m / m_eff_kg)
    if restitution is None or restitution >= 1.0:
        return float(np.pi / omega0)
    return float(np.sqrt(np.pi**2 + np.log(restitution) ** 2) / omega0)


def time_step_s(cfg: dict, r_min_m: float, pressure_Pa: float | None = None) -> float:
    """dt = dt_safety * t_c of two floes of the smallest radius (as inputs/include/timestep.lmp)."""
    m_min = float(disc_mass_kg(r_min_m, cfg))
    return cfg["numerics"]["dt_safety"] * binary_contact_time_s(m_min / 2, normal_stiffness_N_m(cfg, pressure_Pa))


def collection_bounds_m(d_min_m: float, d_max_m: float) -> list[float]:
    """Upper diameters of the `neighbor multi` size collections: factors of 2 from d_min,
    the last one just above the largest floe (a loose last bound inflates the ghost cutoff)."""
    bounds = []
    d = 2.0 * d_min_m
    while d < d_max_m:
        bounds.append(d)
        d *= 2.0
    bounds.append(d_max_m * 1.001)
    return bounds


def material_variables(cfg: dict, pressure_Pa: float | None = None) -> dict:
    """-var values of inputs/include/floe_params.lmp (the contact stiffness of a run at ``pressure_Pa``)."""
    fl, nm = cfg["floe"], cfg["numerics"]
    return {
        "h": fl["thickness_m"],
        "rho": fl["density_kg_m3"],
        "E": fl["youngs_modulus_Pa"],
        "nu": fl["poisson_ratio"],
        "mu_g": fl["friction"],
        "e_n": fl["restitution"],
        "x_gamma_t": fl["tangential_damping_ratio"],
        "stiffness_scale": stiffness_scale(cfg, pressure_Pa),
        "dt_safety": nm["dt_safety"],
    }


def neighbor_variables(cfg: dict, radii_m) -> dict:
    r = np.asarray(radii_m)
    d_min, d_max = 2 * r.min(), 2 * r.max()
    nm = cfg["numerics"]
    out = {"neighbor_style": nm["neighbor"], "skin": nm["skin_d_min"] * d_min}
    if nm["neighbor"] == "multi":
        bounds = collection_bounds_m(d_min, d_max)
        out["n_collections"] = len(bounds)
        out["collection_bounds"] = " ".join(f"{b:.8g}" for b in bounds)
    return out


# Pre-flight limits (README, "Numerical stability"). dt beyond 0.2 t_c is refused:
# a binary collision then loses or gains energy by tens of per cent, and dense
# sheared packs blew up at 0.5 t_c (bench/stability). A stiffness number
# k_n / (p h) below 100 means overlaps above ~1 % of a diameter.
DT_SAFETY_MAX = 0.2
STIFFNESS_NUMBER_MIN = 100.0


def stiffness_number(cfg: dict, pressure_Pa: float) -> float:
    """kappa = k_n / (p h): the inverse of the typical overlap / diameter of a line contact."""
    return normal_stiffness_N_m(cfg, pressure_Pa) / (pressure_Pa * cfg["floe"]["thickness_m"])


def preflight_problems(cfg: dict) -> list[str]:
    """Numerical settings that must not run, each with the limit it breaks."""
    problems = []
    s = cfg["numerics"]["dt_safety"]
    if s > DT_SAFETY_MAX:
        problems.append(f"numerics.dt_safety = {s} exceeds the stability limit {DT_SAFETY_MAX} "
                        f"(dt must stay below {DT_SAFETY_MAX} of the binary contact time of the smallest floes)")
    for p in cfg["sweep"]["pressure_Pa"]:
        kappa = stiffness_number(cfg, p)
        if kappa < STIFFNESS_NUMBER_MIN:
            problems.append(f"stiffness number k_n/(p h) = {kappa:.3g} at sweep.pressure_Pa = {p:g} is below "
                            f"{STIFFNESS_NUMBER_MIN:g}: overlaps would exceed ~1 % of a diameter; raise "
                            f"numerics.stiffness_scale (now {stiffness_scale(cfg, p):g}) to at least "
                            f"{STIFFNESS_NUMBER_MIN * p / cfg['floe']['youngs_modulus_Pa']:.3g}")
    return problems
