"""Standard errors of time averages of correlated series, against AR(1) series of known
variance of the mean: x_t = a x_{t-1} + sqrt(1 - a^2) e_t (unit variance),
var(mean) = (1/n) [1 + 2 sum_{k<n} (1 - k/n) a^k] -> (1 + a) / ((1 - a) n),
tau_int = (1 + a) / (2 (1 - a)) samples."""

import numpy as np
import pytest
from numpy.testing import assert_allclose
from scipy.signal import lfilter

from floerheo import blocking


def _ar1(a, n, replicas, rng):
    e = rng.normal(size=(replicas, n)) * np.sqrt(1 - a**2)
    e[:, 0] = rng.normal(size=replicas)  # start in the stationary state
    return lfilter([1.0], [1.0, -a], e, axis=1)


def _var_of_mean(a, n):
    k = np.arange(1, n)
    return (1 + 2 * np.sum((1 - k / n) * a**k)) / n


# (a, n): short windows of a few to ten correlation times (the contact frames and
# top-body series of a quick-fidelity window), and long ones.
CASES = [(0.5, 30), (0.7, 30), (0.9, 400), (0.95, 400), (0.9, 4096), (0.98, 4096)]


@pytest.mark.parametrize("a,n", CASES)
def test_two_standard_errors_cover_95_percent_of_ar1_means(a, n):
    """Coverage of +- 1.96 se over 600 replicas: 0.90-0.99 (binomial noise +- 0.009). The
    naive error fails this for every case here, and so did the plateau of the blocking
    curve on the short ones (0.66-0.83, and 0.89 at a = 0.98, n = 4096)."""
    x = _ar1(a, n, 600, np.random.default_rng(int(100 * a) + n))
    means = x.mean(axis=1)
    se = np.array([blocking.block_standard_error(s) for s in x])
    coverage = np.mean(np.abs(means) < 1.96 * se)
    assert 0.90 <= coverage <= 0.99, f"coverage {coverage:.3f}"
    naive = x.std(axis=1, ddof=1) / np.sqrt(n)
    assert np.mean(np.abs(means) < 1.96 * naive) < 0.90  # the criterion rejects the naive error
    # Not bought by inflating every error: the typical se is within 30 % of the truth.
    assert 0.85 <= np.median(se) / np.sqrt(_var_of_mean(a, n)) <= 1.3


def test_integrated_autocorrelation_time_of_a_long_ar1_series():
    a, n = 0.9, 2**15
    errors = [blocking.mean_error(s) for s in _ar1(a, n, 8, np.random.default_rng(2))]
    assert_allclose(np.mean([e.tau_int for e in errors]), (1 + a) / (2 * (1 - a)), rtol=0.1)
    assert_allclose(np.mean([e.se for e in errors]), np.sqrt(_var_of_mean(a, n)), rtol=0.1)
    assert all(e.reliable for e in errors)


def test_uncorrelated_series_gives_the_naive_error():
    x = np.random.default_rng(1).normal(size=4096)
    err = blocking.mean_error(x)
    assert_allclose(err.se, 1 / np.sqrt(4096), rtol=0.1)
    assert_allclose(err.tau_int, 0.5, atol=0.1)


def test_drift_and_short_windows_are_not_reliable():
    rng = np.random.default_rng(4)
    t = np.arange(400)
    drifting = 0.01 * t + rng.normal(size=400)  # the top body accelerating through a window
    assert not blocking.mean_error(drifting).decayed
    assert not blocking.mean_error(drifting).reliable
    few = _ar1(0.98, 200, 1, rng)[0]  # two correlation times
    assert blocking.mean_error(few).n_effective < blocking.MIN_EFFECTIVE_SAMPLES
    assert not blocking.mean_error(few).reliable
    assert blocking.mean_error(_ar1(0.5, 400, 1, rng)[0]).reliable


def test_degenerate_series():
    assert np.isnan(blocking.block_standard_error([1.0]))
    three = blocking.mean_error([1.0, 2.0, 4.0])  # the naive error, scaled by t with 2 degrees of freedom
    assert_allclose(three.se, np.std([1.0, 2.0, 4.0], ddof=1) / np.sqrt(3) * 4.303 / 1.960, rtol=1e-3)
    assert not three.reliable
    assert blocking.block_standard_error(np.full(50, 3.0)) == 0.0
    x = np.random.default_rng(5).normal(size=300)
    with_nan = np.concatenate([x, [np.nan, np.inf]])
    assert blocking.block_standard_error(with_nan) == blocking.block_standard_error(x)


def test_ratio_error_by_linearisation():
    rng = np.random.default_rng(3)
    den = 10 + rng.normal(size=2000)
    num = 2 * den + rng.normal(size=2000) * 0.5
    se = blocking.ratio_standard_error(num, den)
    # num/den = 2 + noise/den: the error of the ratio comes from the independent part only.
    assert_allclose(se, 0.5 / 10 / np.sqrt(2000), rtol=0.2)
