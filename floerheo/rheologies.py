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


def hibler_vp_mu(ellipse_ratio: float = 2.0) -> float:
    """Hibler viscous-plastic rheology in simple shear: mu = 2 gdot / (e^2 Delta) with
    Delta = 2 gdot / e, i.e. mu = 1/e, independent of shear rate and floe size."""
    return 1.0 / ellipse_ratio


def collisional_mu(gamma_dot_per_s, d_m, v_fluct_m_s):
    """Shen, Hibler & Lepparanta (1987) collisional stresses in simple shear:
    tau = eta gdot with eta = (psi/3)(v'/d), p = psi/(sqrt(2) pi) (v'/d)^2, so
    mu = tau/p = (sqrt(2) pi / 3) gdot d / v' (psi, hence f(A) and eps, cancel
    once v' is known). With the usual closure v'/d = gdot this is sqrt(2) pi / 3."""
    return np.sqrt(2.0) * np.pi / 3.0 * np.asarray(gamma_dot_per_s) * d_m / np.asarray(v_fluct_m_s)


COLLISIONAL_MU_VPRIME_EQ_GDOT_D = float(np.sqrt(2.0) * np.pi / 3.0)
