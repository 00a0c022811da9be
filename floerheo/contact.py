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
    return _number_scale(cfg, kappa, min(cfg["sweep"]["pressure_Pa"]) if pressure_Pa is None else pressure_Pa)


def _number_scale(cfg: dict, kappa: float, pressure_Pa: float) -> float:
    """k_n / (E h) of k_n = kappa p h, never stiffer than E h."""
    return min(1.0, kappa * pressure_Pa / cfg["floe"]["youngs_modulus_Pa"])


def preparation_stiffness_scale(cfg: dict) -> float:
    """k_n / (E h) while the pack is compressed and relaxed (inputs/prepare.lmp): from
    preparation.stiffness_number at the sweep's smallest pressure when set and softer than the
    run's contact there, else the run's. A softer contact lets a pack that jams below the final
    concentration stop under a pressure the blow-up guard allows; prepare.lmp then relaxes the
    pack once more at the run's stiffness."""
    run_scale = stiffness_scale(cfg)
    kappa = cfg["preparation"].get("stiffness_number")
    if kappa is None:
        return run_scale
    return min(run_scale, _number_scale(cfg, kappa, min(cfg["sweep"]["pressure_Pa"])))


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
        "dt_safety_max": DT_SAFETY_MAX,  # the deck's own refusal (inputs/include/timestep.lmp)
        "contact_pair": nm["contact_pair"],  # pair_style of inputs/include/floe_contact.lmp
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


# Pre-flight limits (README, "Numerical stability"), the one place they are set: the
# schema's bounds equal them (tests/test_config.py) and the decks receive DT_SAFETY_MAX
# as -var dt_safety_max. dt beyond 0.2 t_c is refused: a binary collision then loses or
# gains energy by tens of per cent, and dense sheared packs blew up at 0.5 t_c
# (bench/stability). A stiffness number k_n / (p h) below 100 means overlaps above
# ~1 % of a diameter.
DT_SAFETY_MAX = 0.2
STIFFNESS_NUMBER_MIN = 100.0
# Neighbour skin [d_min]: floes move far less than d_min between list rebuilds, so a
# larger skin only adds neighbours (at 1000 d_min every floe neighbours every other
# and the lists overflow).
SKIN_D_MIN_MAX = 2.0
# Version B drag relaxes a floe's velocity at the rate rho_w C_dw |u| / (rho h): it must
# take at least 10 time steps (explicit integration of a stiff drag oscillates).
DRAG_RATE_DT_MAX = 0.1


def stiffness_number(cfg: dict, pressure_Pa: float) -> float:
    """kappa = k_n / (p h): the inverse of the typical overlap / diameter of a line contact."""
    return normal_stiffness_N_m(cfg, pressure_Pa) / (pressure_Pa * cfg["floe"]["thickness_m"])


def _stiffness_advice(cfg: dict, pressure_Pa: float) -> str:
    """How to reach STIFFNESS_NUMBER_MIN at ``pressure_Pa``, naming only values the schema allows."""
    E = cfg["floe"]["youngs_modulus_Pa"]
    scale_needed = STIFFNESS_NUMBER_MIN * pressure_Pa / E
    if scale_needed > 1.0:  # even the faithful k_n = E h is too soft
        return (f"even the faithful k_n = E h gives only E/p = {E / pressure_Pa:.3g}: lower sweep.pressure_Pa "
                f"to at most {E / STIFFNESS_NUMBER_MIN:.4g} Pa or raise floe.youngs_modulus_Pa to at least "
                f"{scale_needed * E:.4g} Pa")
    return (f"raise numerics.stiffness_scale (now {stiffness_scale(cfg, pressure_Pa):g}) to at least "
            f"{scale_needed:.3g}, or set numerics.stiffness_number (at least {STIFFNESS_NUMBER_MIN:g})")


def drag_rate_per_s(cfg: dict, pressure_Pa: float) -> float:
    """rho_w C_dw |u| / (rho h) [1/s] at the relative speed |u_ocean| + sqrt(p / rho) (the
    inertial speed scale of the cell)."""
    fl, oc = cfg["floe"], cfg["ocean"]
    speed = float(np.hypot(*oc["velocity_m_s"])) + np.sqrt(pressure_Pa / fl["density_kg_m3"])
    return oc["density_kg_m3"] * oc["drag_coefficient"] * speed / (fl["density_kg_m3"] * fl["thickness_m"])


def preflight_problems(cfg: dict) -> list[str]:
    """Numerical settings that must not run, each with the limit it breaks.
    (dt_safety and skin_d_min are bounded by the schema, from the constants above.)"""
    problems = []
    for p in cfg["sweep"]["pressure_Pa"]:
        kappa = stiffness_number(cfg, p)
        if kappa < STIFFNESS_NUMBER_MIN:
            problems.append(f"stiffness number k_n/(p h) = {kappa:.3g} at sweep.pressure_Pa = {p:g} is below "
                            f"{STIFFNESS_NUMBER_MIN:g}: overlaps would exceed ~1 % of a diameter; "
                            + _stiffness_advice(cfg, p))
    return problems
