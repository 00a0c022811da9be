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


@pytest.mark.parametrize("alpha,beta,r_min,r_max", [(1.2, 20.0, 3.0, 54.0), (1.4, 100.0, 1.0, 252.0),
                                                    (2.0, 50.0, 1.0, 1e4), (0.5, 300.0, 1.0, 450.0)])
def test_d_a_truncated_matches_the_integral_over_the_sampled_range(alpha, beta, r_min, r_max):
    p = lambda r, k: r**k * r**-alpha * np.exp(-r / beta)  # noqa: E731
    num = integrate.quad(p, r_min, r_max, args=(3,), limit=200)[0]
    den = integrate.quad(p, r_min, r_max, args=(2,), limit=200)[0]
    assert_allclose(fsd.area_weighted_mean_diameter_truncated(alpha, beta, r_min, r_max), 2 * num / den, rtol=1e-8)


def test_d_a_truncated_is_what_the_sample_converges_to():
    """The demo's floe set alpha 1.2, beta 20 m: the closed form 2 beta (3 - alpha) = 72 m is
    40 % above the truncated exact value; the sample (~500 floes) lies within its sampling scatter."""
    cfg = _cfg(total_area_m2=160000.0, d_min_m=6.0, d_max_box_fraction=0.25)
    radii, s = fsd.floe_set_radii(cfg, 1.2, 20.0)
    assert_allclose(s.d_a_closed_form_m, 72.0)
    assert 1.3 < s.d_a_closed_form_m / s.d_a_truncated_m < 1.5
    # A large sample of the same distribution converges on the exact value (1 %).
    dist = fsd.TaperedPowerLaw(1.2, 20.0, 3.0, 0.5 * 0.25 * np.sqrt(160000.0 / 0.9))
    big = dist.sample(np.random.default_rng(1), 400_000)
    assert_allclose(fsd.area_weighted_mean_diameter(big),
                    fsd.area_weighted_mean_diameter_truncated(1.2, 20.0, dist.r_min_m, dist.r_max_m), rtol=0.01)


def test_d_a_of_a_uniform_set():
    r = np.random.default_rng(2).uniform(4.0, 6.0, 400_000)
    assert_allclose(fsd.area_weighted_mean_diameter_uniform(4.0, 6.0), fsd.area_weighted_mean_diameter(r), rtol=2e-3)
    cfg = _cfg(kind="uniform", uniform_d0_m=10.0, total_area_m2=1.0e5)
    assert_allclose(fsd.floe_set_radii(cfg, 1.4, 20.0)[1].d_a_truncated_m, 1.5 * (6**4 - 4**4) / (6**3 - 4**3))


def test_inertial_length_is_chosen_in_one_place():
    info = {"d_a_truncated_m": 40.0, "d_a_sample_m": 38.0, "d_a_closed_form_m": 72.0}
    assert fsd.inertial_length_m(info, "truncated") == (40.0, "truncated")
    assert fsd.inertial_length_m(info, "sample") == (38.0, "sample")
    assert fsd.inertial_length_m(info, "closed_form") == (72.0, "closed_form")
    assert fsd.inertial_length_m({**info, "d_a_closed_form_m": None}, "closed_form") == (40.0, "truncated")
    with pytest.raises(ValueError, match="reduce.inertial_length = 'mean'"):
        fsd.inertial_length_m(info, "mean")


# -- Closed forms and edges of the floe-set helpers -------------------------------------------

class _UnitFloes:
    """Every draw a floe of radius 1 m (area pi); r_min 0.5 m. Its claimed mean area keeps
    sample_total_area's batch at its smallest, 64 floes."""
    r_min_m = 0.5

    def sample(self, rng, n):
        return np.ones(n)

    def mean_area_m2(self):
        return 100 * np.pi


@pytest.mark.parametrize("total_over_pi, expected", [
    (3.5, [1, 1, 1, np.sqrt(0.5)]),      # the overshooting floe replaced by one of the rest's area
    (1.5, [1, np.sqrt(0.5)]),
    (3.2, [1, 1, 1]),                    # the rest (0.2 pi) is below pi r_min^2: dropped
    (64.5, [1] * 64 + [np.sqrt(0.5)]),   # a second batch, its first floe overshooting
    (66.5, [1] * 66 + [np.sqrt(0.5)]),
])
def test_sample_total_area_step_by_step(total_over_pi, expected):
    r = fsd.sample_total_area(_UnitFloes(), total_over_pi * np.pi, np.random.default_rng(0))
    assert_allclose(r, expected)  # largest first


def test_uniform_mean_area_closed_form():
    """d uniform in [8, 12] m: <pi r^2> = pi (6^3 - 4^3) / (3 (6 - 4)) m^2."""
    assert_allclose(fsd.UniformDiameter(10.0).mean_area_m2(), np.pi * (216 - 64) / 6)


def test_tapered_mean_area_and_table():
    dist = fsd.TaperedPowerLaw(1.4, 20.0, 1.0, 50.0)
    num = integrate.quad(lambda r: np.pi * r**2 * dist.pdf_unnormalised(r), 1.0, 50.0)[0]
    den = integrate.quad(lambda r: dist.pdf_unnormalised(r), 1.0, 50.0)[0]
    assert_allclose(dist.mean_area_m2(), num / den, rtol=1e-4)
    assert_allclose(dist.inverse_cdf(np.array([0.0, 1.0])), [1.0, 50.0])
    assert fsd.TaperedPowerLaw(1.4, 20.0, 1.0).r_max_m == 1.0 + 40 * 20.0  # uncapped: 40 beta
    fsd.TaperedPowerLaw(1.4, 0.5, 0.5)  # small positive beta and r_min are fine


@pytest.mark.parametrize("args", [(0.0, 20.0, 1.0), (1.4, 0.0, 1.0), (1.4, 20.0, 0.0), (-1, 20.0, 1.0)])
def test_tapered_power_law_refuses_non_positive_parameters(args):
    with pytest.raises(ValueError, match=r"need alpha > 0, beta > 0, r_min > 0; got "):
        fsd.TaperedPowerLaw(*args)


def test_tapered_power_law_refuses_an_empty_range():
    with pytest.raises(ValueError, match="r_max 1.0 must exceed r_min 1.0"):
        fsd.TaperedPowerLaw(1.4, 20.0, 1.0, 1.0)


def test_inertial_length_falls_back_truncated_then_sample():
    info = {"d_a_closed_form_m": None, "d_a_truncated_m": None, "d_a_sample_m": 7.0}
    assert fsd.inertial_length_m(info, "closed_form") == (7.0, "sample")
    assert fsd.inertial_length_m({**info, "d_a_truncated_m": 8.0}, "closed_form") == (8.0, "truncated")
    with pytest.raises(ValueError, match="reduce.inertial_length = 'mean': one of truncated, sample, closed_form"):
        fsd.inertial_length_m(info, "mean")
    with pytest.raises(ValueError, match="^the floe set's fsd.json has no area-weighted mean diameter$"):
        fsd.inertial_length_m({}, "sample")


def test_summary_of_a_small_set():
    dist = fsd.TaperedPowerLaw(1.4, 20.0, 0.5, 5.0)
    s = fsd.summarise([3.0, 2.0, 1.0], "tapered_power_law", 1.4, 20.0, 15 * np.pi, dist).as_dict()
    assert (s["kind"], s["alpha"], s["beta_m"], s["n_floes"]) == ("tapered_power_law", 1.4, 20.0, 3)
    assert_allclose([s["total_area_m2"], s["total_area_target_m2"], s["largest_floe_area_fraction"]],
                    [14 * np.pi, 15 * np.pi, 9 / 14])
    assert_allclose([s["d_min_m"], s["d_max_m"], s["d_a_sample_m"]], [2.0, 6.0, 2 * 36 / 14])


def test_diameter_cap_is_the_smaller_of_the_box_fraction_and_d_max():
    cfg = _cfg(d_max_box_fraction=0.25)
    box_cap = 0.25 * np.sqrt(1500.0**2 / cfg["preparation"]["concentration_final"])
    assert_allclose(fsd.diameter_cap_m(cfg), box_cap)
    assert_allclose(fsd.diameter_cap_m(_cfg(d_max_box_fraction=0.25, d_max_m=100.0)), 100.0)
    assert_allclose(fsd.diameter_cap_m(_cfg(d_max_box_fraction=0.25, d_max_m=1000.0)), box_cap)


def test_uniform_floe_set_is_summarised_as_uniform():
    cfg = _cfg(kind="uniform", uniform_d0_m=10.0, total_area_m2=1.0e5)
    _, summary = fsd.floe_set_radii(cfg, 1.4, 20.0)
    assert summary.kind == "uniform" and summary.alpha is None and summary.d_a_closed_form_m is None
