"""Block-averaged standard errors of correlated series."""

import numpy as np
from numpy.testing import assert_allclose

from floerheo import blocking


def _ar1(phi, n, rng):
    x = np.empty(n)
    x[0] = rng.normal()
    noise = rng.normal(size=n) * np.sqrt(1 - phi**2)
    for i in range(1, n):
        x[i] = phi * x[i - 1] + noise[i]
    return x


def test_uncorrelated_series_gives_the_naive_error():
    x = np.random.default_rng(1).normal(size=4096)
    assert_allclose(blocking.block_standard_error(x), 1 / np.sqrt(4096), rtol=0.15)


def test_correlated_series_error_matches_ar1_theory():
    """AR(1) with coefficient phi: var(mean) = (1/n)(1 + phi)/(1 - phi) for unit variance."""
    phi, n = 0.9, 2**15
    rng = np.random.default_rng(2)
    estimates = [blocking.block_standard_error(_ar1(phi, n, rng)) for _ in range(8)]
    expected = np.sqrt((1 + phi) / (1 - phi) / n)
    assert_allclose(np.mean(estimates), expected, rtol=0.2)
    naive = 1 / np.sqrt(n)
    assert np.mean(estimates) > 3 * naive  # correlated samples are not counted as independent


def test_ratio_error_by_linearisation():
    rng = np.random.default_rng(3)
    den = 10 + rng.normal(size=2000)
    num = 2 * den + rng.normal(size=2000) * 0.5
    se = blocking.ratio_standard_error(num, den)
    # num/den = 2 + noise/den: the error of the ratio comes from the independent part only.
    assert_allclose(se, 0.5 / 10 / np.sqrt(2000), rtol=0.2)
