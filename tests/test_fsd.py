"""Floe size distributions: closed forms, inverse-CDF sampling, total area."""

import numpy as np
import pytest
from numpy.testing import assert_allclose
from scipy import integrate, stats

from floerheo import config, fsd


def _cfg(**fsd_over):
    raw = {"name": "t", "sweep": {"alpha": [1.4], "beta_m": [20], "pressure_Pa": [6000], "version": ["A"]},
           "fsd": {"total_area_m2": 1500.0**2, "d_min_m": 2.0, **fsd_over}}
    return config.validate(raw)


@pytest.mark.parametrize("alpha,beta", [(1.0, 20.0), (1.4, 50.0), (2.0, 200.0)])
def test_d_a_closed_form_matches_integral(alpha, beta):
    p = lambda r, k: r**k * r**-alpha * np.exp(-r / beta)  # noqa: E731
    num = integrate.quad(p, 0, np.inf, args=(3,))[0]
    den = integrate.quad(p, 0, np.inf, args=(2,))[0]
    assert_allclose(fsd.area_weighted_mean_diameter_closed_form(alpha, beta), 2 * num / den, rtol=1e-8)


def test_inverse_cdf_sample_follows_the_tapered_power_law():
    dist = fsd.TaperedPowerLaw(1.4, 30.0, 1.0, 600.0)
    r = dist.sample(np.random.default_rng(3), 20000)
    norm = integrate.quad(dist.pdf_unnormalised, 1.0, 600.0, limit=200)[0]
    def cdf(x):
        return np.array([integrate.quad(dist.pdf_unnormalised, 1.0, xi, limit=200)[0] / norm
                         for xi in np.atleast_1d(x)])

    # Kolmogorov-Smirnov against the exact CDF: the sample must not be rejected at 1 %.
    assert stats.kstest(r, cdf).pvalue > 0.01
    assert r.min() >= 1.0 and r.max() <= 600.0


@pytest.mark.parametrize("alpha,beta", [(1.0, 20.0), (1.6, 75.0), (2.0, 200.0)])
def test_total_area_exact_and_smallest_floe(alpha, beta):
    cfg = _cfg()
    radii, s = fsd.floe_set_radii(cfg, alpha, beta)
    assert abs(s.total_area_m2 / 1500.0**2 - 1) < 1e-3
    assert_allclose(s.d_min_m, 2.0, rtol=0.05)  # smallest diameter ~2 m
    # Published sets: span above 0.98; one draw of the largest floe moves it by ~0.005.
    assert s.size_span > 0.97 and s.n_floes == radii.size
    assert s.d_a_closed_form_m == pytest.approx(2 * beta * (3 - alpha))
    assert_allclose(s.d_a_sample_m, fsd.area_weighted_mean_diameter(radii))


def test_largest_floe_grows_with_beta_like_the_published_sets():
    cfg = _cfg()
    d20 = fsd.floe_set_radii(cfg, 1.0, 20.0)[1].d_max_m
    d200 = fsd.floe_set_radii(cfg, 1.0, 200.0)[1].d_max_m
    assert 150 < d20 < 300  # published: ~220 m
    assert d200 > 3 * d20


def test_size_span_formula():
    assert fsd.size_span(2.0, 200.0) == pytest.approx((1 - 0.01) / (1 + 0.01))


def test_uniform_distribution_is_narrow():
    cfg = _cfg(kind="uniform", uniform_d0_m=10.0, total_area_m2=1.0e5)
    radii, s = fsd.floe_set_radii(cfg, 1.4, 20.0)
    assert 8.0 <= s.d_min_m and s.d_max_m <= 12.0
    assert abs(s.total_area_m2 / 1.0e5 - 1) < 1e-3
    assert s.d_a_closed_form_m is None


def test_same_seed_same_floe_set():
    cfg = _cfg()
    assert_allclose(fsd.floe_set_radii(cfg, 1.4, 20.0)[0], fsd.floe_set_radii(cfg, 1.4, 20.0)[0], rtol=0)
