"""Rheologies to compare the DEM with (spec sections 7 and 8)."""

from __future__ import annotations

import numpy as np


def mu_of_I(inertial_number, mu_0, mu_inf, I_0):
    """mu(I) = mu_0 + (mu_inf - mu_0) / (I_0 / I + 1)."""
    I = np.asarray(inertial_number, dtype=float)
    return mu_0 + (mu_inf - mu_0) / (I_0 / I + 1.0)


def phi_linear(inertial_number, phi_0, c_phi):
    """phi = phi_0 - c_phi I."""
    return phi_0 - c_phi * np.asarray(inertial_number, dtype=float)


def phi_tanh(inertial_number, phi_0, c_1, c_2):
    """phi = phi_0 - c_1 tanh(c_2 I^(1/2))."""
    return phi_0 - c_1 * np.tanh(c_2 * np.sqrt(np.asarray(inertial_number, dtype=float)))


def hibler_vp_stress(eps_11, eps_22, eps_12, strength, ellipse_ratio: float = 2.0):
    """Hibler (1979) viscous-plastic stress (s11, s22, s12) in the plastic regime, in the
    units of ``strength`` P (N/m per unit length, or Pa), for strain rates eps_ij [1/s]:
    sigma_ij = 2 eta eps_ij + (zeta - eta) eps_kk delta_ij - (P/2) delta_ij with
    zeta = P / (2 Delta), eta = zeta / e^2 and
    Delta^2 = eps_V^2 + e^-2 (eps_PS^2 + 4 eps_12^2), eps_V = eps_11 + eps_22,
    eps_PS = eps_11 - eps_22. The stress lies on the elliptical yield curve of axis ratio e.
    The viscous cap on zeta at small Delta is left out: it acts only below ~1e-9 s^-1."""
    e11, e22, e12 = (np.asarray(v, dtype=float) for v in (eps_11, eps_22, eps_12))
    e = float(ellipse_ratio)
    eps_v = e11 + e22
    delta = np.sqrt(eps_v**2 + ((e11 - e22) ** 2 + 4 * e12**2) / e**2)
    zeta = strength / (2 * delta)
    eta = zeta / e**2
    iso = (zeta - eta) * eps_v - strength / 2
    return 2 * eta * e11 + iso, 2 * eta * e22 + iso, 2 * eta * e12


def hibler_vp_mu(ellipse_ratio: float = 2.0, gamma_dot_per_s: float = 1e-3) -> float:
    """tau / p of the Hibler VP stress in simple shear u1 = gamma_dot x2 (eps_12 = gamma_dot / 2,
    p = -(s11 + s22) / 2); spec section 8: mu = 1/e, independent of rate and floe size."""
    s11, s22, s12 = hibler_vp_stress(0.0, 0.0, gamma_dot_per_s / 2, 1.0, ellipse_ratio)
    return float(s12 / (-(s11 + s22) / 2))


def collisional_mu(gamma_dot_per_s, d_m, v_fluct_m_s):
    """Shen, Hibler & Lepparanta (1987) collisional stresses in simple shear:
    tau = eta gdot with eta = (psi/3)(v'/d), p = psi/(sqrt(2) pi) (v'/d)^2, so
    mu = tau/p = (sqrt(2) pi / 3) gdot d / v' (psi, hence f(A) and eps, cancel
    once v' is known). With the usual closure v'/d = gdot this is sqrt(2) pi / 3."""
    return np.sqrt(2.0) * np.pi / 3.0 * np.asarray(gamma_dot_per_s) * d_m / np.asarray(v_fluct_m_s)


COLLISIONAL_MU_VPRIME_EQ_GDOT_D = float(np.sqrt(2.0) * np.pi / 3.0)
