"""Standard errors of time averages of correlated series, against AR(1) series of known
variance of the mean: x_t = a x_{t-1} + sqrt(1 - a^2) e_t (unit variance),
var(mean) = (1/n) [1 + 2 sum_{k<n} (1 - k/n) a^k] -> (1 + a) / ((1 - a) n),
tau_int = (1 + a) / (2 (1 - a)) samples."""

import numpy as np
import pytest
from numpy.testing import assert_allclose
from scipy import stats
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


# -- The estimator step by step, against a direct (loop, no FFT) evaluation of its formulas ----

def _reference(x, min_blocks=4):
    """(se, se_unscaled, tau_int, window, dof, decayed) of the module docstring's recipe."""
    x = np.asarray(x, float)
    n = len(x)
    d = x - x.mean()
    acov = [np.sum(d[: n - t] * d[t:]) / (n - t) for t in range(n)]
    rho = np.array(acov) / acov[0]
    w_max = max(1, n // max(min_blocks, 2))
    tau = {W: 0.5 + rho[1: W + 1].sum() for W in range(1, w_max + 1)}
    found = [W for W in tau if W >= 5.0 * tau[W]]
    w = found[0] if found else w_max
    if 2 * w + 1 < n:
        tau_w = max(tau[w], 0.5)
        se0 = np.sqrt(np.var(x, ddof=1) * 2 * tau_w / n / (1 - (2 * w + 1) / n))
        dof, decayed = 2 * n / (2 * w + 1), bool(found)
    else:
        tau_w, se0, dof, decayed = 0.5, np.sqrt(np.var(x, ddof=1) / n), n - 1.0, False
    return se0, tau_w, w, dof, decayed, stats.t.ppf(0.975, dof) / stats.norm.ppf(0.975)


SERIES = {"alternating": [1.0, -1.0] * 4, "two samples": [1.0, 3.0], "three samples": [1.0, 2.0, 4.0],
          "four samples": [1.0, 2.0, 4.0, 3.0],
          "slow wave": [1.0, 1.0, 1.0, -1.0, -1.0, -1.0] * 2, "trend": list(np.arange(12.0))}


@pytest.mark.parametrize("name", SERIES)
@pytest.mark.parametrize("min_blocks", [2, 4, 5])
def test_mean_error_step_by_step(name, min_blocks):
    se0, tau_w, w, dof, decayed, scale = _reference(SERIES[name], min_blocks)
    e = blocking.mean_error(SERIES[name], min_blocks)
    assert_allclose([e.se_unscaled, e.tau_int, e.window, e.dof], [se0, tau_w, w, dof], rtol=1e-12)
    assert e.decayed is decayed and e.n == len(SERIES[name])
    assert_allclose(e.se, se0 * scale, rtol=1e-12)
    assert_allclose(blocking.block_standard_error(SERIES[name], min_blocks), e.se)


def test_closed_forms_of_the_shortest_series():
    """Alternating 8 samples: rho(1) = -1 (per-lag normalisation), no credit for the
    anticorrelation: tau_int 1/2, W = 1, se^2 = var / n / (1 - 3/8), 16/3 degrees of freedom."""
    assert_allclose(blocking.autocorrelation([1.0, -1.0] * 4)[:3], [1.0, -1.0, 1.0])
    e = blocking.mean_error([1.0, -1.0] * 4)
    assert_allclose([e.se_unscaled, e.tau_int, e.window, e.dof], [np.sqrt(8 / 7 / 8 / (5 / 8)), 0.5, 1, 16 / 3])
    one = blocking.mean_error([5.0])
    assert np.isnan([one.se, one.se_unscaled, one.tau_int]).all()
    assert (one.window, one.dof, one.n, one.decayed) == (0, 0.0, 1, False)
    # Two samples: the naive error, scaled by t at 1 degree of freedom.
    two = blocking.mean_error([1.0, 3.0])
    assert_allclose([two.se_unscaled, two.se], [1.0, 12.7062 / 1.959964], rtol=1e-4)


def test_defaults_are_four_blocks():
    x = SERIES["slow wave"]
    assert blocking.mean_error(x) == blocking.mean_error(x, 4) != blocking.mean_error(x, 5)
    assert blocking.block_standard_error(x) == blocking.mean_error(x, 4).se
    assert blocking.block_standard_error(x, 5) == blocking.mean_error(x, 5).se
    num, den = np.array(x) + 3.0, np.full(12, 2.0) + 0.1 * np.arange(12)
    lin = (num - num.mean() / den.mean() * den) / den.mean()
    assert_allclose(blocking.ratio_standard_error(num, den), blocking.block_standard_error(lin))
    assert_allclose(blocking.ratio_standard_error(num, den, 5), blocking.block_standard_error(lin, 5))


# -- The drift test (blocking.drift_free): the steady-state test of reduce and the spin-up rule of windows --


def test_drift_test_false_alarms_and_power():
    """drift_free on AR(1) noise (a = 0.7, 64 samples): a stationary series is called drifting in
    about 5 % of replicas (2 sigma; accepted 1-12 % over 400), and a trend of 3 noise standard
    deviations over the window (11 effective samples) is caught in most (measured 81 %; > 70 %)."""
    rng = np.random.default_rng(7)
    n, a, reps = 64, 0.7, 400

    def ar1():
        e = rng.normal(size=n + 50)
        x = np.zeros_like(e)
        for k in range(1, e.size):
            x[k] = a * x[k - 1] + e[k]
        return x[50:] / np.sqrt(1 / (1 - a**2))   # unit variance

    false_alarms = np.mean([not blocking.drift_free(ar1()) for _ in range(reps)])
    caught = np.mean([not blocking.drift_free(ar1() + 3.0 * np.linspace(0, 1, n)) for _ in range(reps)])
    assert 0.01 <= false_alarms <= 0.12, false_alarms
    assert caught > 0.7, caught


def test_drift_test_compares_the_halves_within_twice_their_errors():
    """Halves of 12 correlated samples (the error's window depends on min_blocks = 4: 3 samples,
    2 with min_blocks = 5); a step between the halves of 1.96 combined errors is no drift,
    2.5 is."""
    noise = np.tile([1.0, 1.0, 1.0, -1.0, -1.0, -1.0], 2)
    err = np.hypot(blocking.block_standard_error(noise, 4), blocking.block_standard_error(noise, 4))
    for jump, drift_free in ((1.96, True), (2.5, False)):
        series = np.concatenate([noise, noise + jump * err])
        assert blocking.drift_free(series) is drift_free
    assert blocking.block_standard_error(noise, 4) != blocking.block_standard_error(noise, 5)


def test_drift_test_on_its_edges():
    """Four samples can be judged, three cannot (not drift-free, too short to tell); a trend of
    0.998 of its allowance (twice its standard error from the blocked error of the residuals,
    over the centred sample times) is no drift, 1.002 of it is."""
    assert blocking.drift_free([10.0, 9.0, 9.0, 10.0]) and not blocking.drift_free([10.0, 9.0, 10.0])
    n = 16
    t = np.arange(n) - (n - 1) / 2
    noise = np.tile([1.0, -1.0, -1.0, 1.0], 4)  # mean 0, no trend of its own
    allowance = 2 * blocking.mean_error(noise).se * np.sqrt(n / np.sum(t**2))
    assert blocking.drift_free(5.0 + noise + 0.998 * allowance * t)
    assert not blocking.drift_free(5.0 + noise + 1.002 * allowance * t)
