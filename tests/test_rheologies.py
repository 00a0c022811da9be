"""Comparison rheologies (spec section 8)."""

import numpy as np
from numpy.testing import assert_allclose

from floerheo import rheologies


def test_hibler_vp_simple_shear_from_the_full_formula():
    e = 2.0
    for gdot in (1e-6, 1e-3, 1.0):
        delta = np.sqrt(0.0**2 + e**-2 * (0.0**2 + 4 * gdot**2))  # eps_V = eps_PS = 0 in simple shear
        assert_allclose(2 * gdot / (e**2 * delta), rheologies.hibler_vp_mu(e))
    assert rheologies.hibler_vp_mu(2.0) == 0.5


def test_collisional_mu_with_v_prime_equal_to_d_gamma_dot():
    assert_allclose(rheologies.collisional_mu(1e-3, 50.0, 50.0 * 1e-3), np.sqrt(2) * np.pi / 3)
    assert_allclose(rheologies.COLLISIONAL_MU_VPRIME_EQ_GDOT_D, 1.4810, rtol=1e-4)


def test_mu_of_I_limits():
    assert_allclose(rheologies.mu_of_I(1e-12, 0.3, 0.8, 0.1), 0.3, atol=1e-9)
    assert_allclose(rheologies.mu_of_I(1e12, 0.3, 0.8, 0.1), 0.8, atol=1e-9)
    assert_allclose(rheologies.mu_of_I(0.1, 0.3, 0.8, 0.1), 0.55)


def test_phi_forms():
    assert_allclose(rheologies.phi_linear(0.1, 0.85, 0.5), 0.8)
    assert_allclose(rheologies.phi_tanh(0.25, 0.85, 0.1, 2.0), 0.85 - 0.1 * np.tanh(1.0))
