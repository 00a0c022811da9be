"""Comparison rheologies (spec section 8)."""

import numpy as np
from numpy.testing import assert_allclose

from floerheo import rheologies


def _principal(s11, s22, s12):
    """Mean and maximum-shear stress invariants from the eigenvalues of the 2x2 tensor."""
    ev = np.linalg.eigvalsh(np.moveaxis(np.array([[s11, s12], [s12, s22]]), (0, 1), (-2, -1)))
    return ev.mean(axis=-1), (ev[..., 1] - ev[..., 0]) / 2


def test_hibler_vp_stress_lies_on_the_elliptical_yield_curve_with_normal_flow():
    """For any strain rate the plastic stress sits on the ellipse centred at -P/2 with
    semi-axes P/2 (mean stress) and P/(2e) (maximum shear), and the strain-rate invariants
    are normal to it (Hibler 1979)."""
    rng = np.random.default_rng(3)
    P, e = 2.7e4, 2.0
    e11, e22, e12 = rng.normal(0, 1e-6, (3, 200))
    sig_I, sig_II = _principal(*rheologies.hibler_vp_stress(e11, e22, e12, P, e))
    assert_allclose(((sig_I + P / 2) / (P / 2)) ** 2 + (sig_II / (P / (2 * e))) ** 2, 1.0, rtol=1e-10)
    # Normality: the gradient of the yield function is parallel to (eps_I, eps_II).
    eps_I, eps_II = e11 + e22, np.sqrt((e11 - e22) ** 2 + 4 * e12**2)
    grad = np.array([(sig_I + P / 2) / (P / 2) ** 2, sig_II / (P / (2 * e)) ** 2])
    assert_allclose(grad[0] * eps_II, grad[1] * eps_I, atol=1e-12 * np.abs(grad).max() * np.abs(eps_II).max())


def test_hibler_vp_ends_of_the_ellipse():
    """Isotropic convergence: stress -P (the ice strength); isotropic divergence: no stress."""
    P = 1.0e4
    assert_allclose(rheologies.hibler_vp_stress(-1e-6, -1e-6, 0.0, P), (-P, -P, 0.0), atol=1e-9 * P)
    assert_allclose(rheologies.hibler_vp_stress(1e-6, 1e-6, 0.0, P), (0.0, 0.0, 0.0), atol=1e-9 * P)


def test_hibler_vp_simple_shear_friction_is_one_over_e_at_any_rate_and_orientation():
    """Simple shear u1 = gdot x2 in a frame rotated by a: the shear stress on the shear plane
    over the pressure is 1/e (spec section 8: 0.5 for e = 2), independent of the rate."""
    for e in (1.5, 2.0, 3.0):
        for gdot in (1e-7, 1e-3, 1.0):
            for a in (0.0, 0.4, 1.3):
                rot = np.array([[np.cos(a), -np.sin(a)], [np.sin(a), np.cos(a)]])
                grad_u = rot @ np.array([[0.0, gdot], [0.0, 0.0]]) @ rot.T
                eps = (grad_u + grad_u.T) / 2
                s11, s22, s12 = rheologies.hibler_vp_stress(eps[0, 0], eps[1, 1], eps[0, 1], 5.0e3, e)
                sig = rot.T @ np.array([[s11, s12], [s12, s22]]) @ rot  # back to the shear frame
                assert_allclose(sig[0, 1] / (-np.trace(sig) / 2), 1 / e, rtol=1e-10)
        assert_allclose(rheologies.hibler_vp_mu(e), 1 / e, rtol=1e-12)
    assert_allclose(rheologies.hibler_vp_mu(2.0), 0.5, rtol=1e-12)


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
