"""Standard errors of time averages of correlated samples.

The variance of the mean of n correlated samples is var(x) 2 tau_int / n, with
tau_int = 1/2 + sum_{t >= 1} rho(t) the integrated autocorrelation time (in
samples). ``mean_error`` estimates it as in Wolff (Comput. Phys. Commun. 156,
143, 2004; Madras & Sokal, J. Stat. Phys. 50, 109, 1988):
  - the autocorrelation rho(t) from the series (FFT, mean subtracted);
  - the sum cut at the smallest window W with W >= c tau_int(W) (c = 5), where
    the tail is negligible against the noise of the sum;
  - the bias of subtracting the series' own mean, which pulls every rho(t) down
    by about 2 tau_int / n, corrected by dividing by 1 - (2W + 1)/n;
  - the estimate rests on about nu = 2 n / (2W + 1) degrees of freedom (Madras &
    Sokal's variance of tau_int's estimate gives n / (2W + 1); twice that gives
    the coverage measured on AR(1) series, tests/test_blocking.py): the reported
    standard error is scaled by t_nu / z at 97.5 %, so that +- 1.96 se is a 95 %
    interval also when the window holds few correlation times.
A window holding fewer than ``MIN_EFFECTIVE_SAMPLES`` effective samples
n / (2 tau_int), or one whose autocorrelation has not decayed within a quarter of
it (a drift, or a correlation time longer than the window allows), is not
``reliable``: its standard error is itself uncertain (a drift inflates it, an
undetected correlation hides part of it), and replicas (independent runs) are
the way to its error. bench/replicas/README.md measures the coverage of
these errors against the scatter of replica runs.

This replaces the plateau of the blocking curve (Flyvbjerg & Petersen, J. Chem.
Phys. 91, 461, 1989), which, picked from a few hundred samples, underestimated
the error by 2-5x when the window held only a few correlation times.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy import stats

WINDOW_FACTOR = 5.0  # c of the automatic window W >= c tau_int(W)
MIN_EFFECTIVE_SAMPLES = 10.0  # below, a window is too short for its own error bar


@dataclass(frozen=True)
class MeanError:
    """Error of the mean of a correlated series (times in samples)."""
    se: float  # standard error, scaled for its degrees of freedom (+- 1.96 se: 95 %)
    se_unscaled: float  # bias-corrected estimate of sqrt(var(mean)) itself
    tau_int: float  # integrated autocorrelation time [samples]
    window: int  # summation window W [samples]
    dof: float  # degrees of freedom of the estimate
    n: int
    decayed: bool  # the window W >= c tau_int(W) was found below n / min_blocks

    @property
    def n_effective(self) -> float:
        return self.n / (2.0 * self.tau_int)

    @property
    def reliable(self) -> bool:
        """Enough effective samples, and the autocorrelation decayed inside the window."""
        return bool(np.isfinite(self.se) and self.decayed and self.n_effective >= MIN_EFFECTIVE_SAMPLES)


def autocorrelation(x) -> np.ndarray:
    """rho(t), t = 0 .. n-1, normalised per lag by the n - t pairs it has."""
    x = np.asarray(x, dtype=float)
    n = x.size
    d = x - x.mean()
    f = np.fft.rfft(d, 2 * n)
    acov = np.fft.irfft(f * np.conj(f), 2 * n)[:n] / np.arange(n, 0, -1)
    return acov / acov[0] if acov[0] > 0 else np.zeros(n)


def mean_error(x, min_blocks: int = 4) -> MeanError:
    """Error of the mean of series ``x`` (non-finite samples dropped). The window W
    is at most n / ``min_blocks`` samples: the estimate needs at least that many
    windows of data."""
    x = np.asarray(x, dtype=float)
    x = x[np.isfinite(x)]
    n = x.size
    if n < 2:
        return MeanError(np.nan, np.nan, np.nan, 0, 0.0, n, False)
    var = np.var(x, ddof=1)
    rho = autocorrelation(x)
    w_max = max(1, min(n - 1, n // max(min_blocks, 2)))
    tau = 0.5 + np.cumsum(rho[1: w_max + 1])  # tau_int(W), W = 1 .. w_max
    windows = np.arange(1, w_max + 1)
    decayed = windows >= WINDOW_FACTOR * tau
    w = int(windows[decayed][0]) if decayed.any() else w_max
    # Anticorrelated samples (tau_int < 1/2) are not credited: no error below the naive one.
    tau_w = max(float(tau[w - 1]), 0.5)
    if 2 * w + 1 < n:
        se0 = np.sqrt(var * 2.0 * tau_w / n / (1.0 - (2 * w + 1) / n))
        dof = 2.0 * n / (2 * w + 1)
    else:  # a handful of samples: nothing to learn about their correlation
        se0, dof, tau_w, decayed = np.sqrt(var / n), n - 1.0, 0.5, np.zeros(1, bool)
    scale = stats.t.ppf(0.975, max(dof, 1.0)) / stats.norm.ppf(0.975)
    return MeanError(float(se0 * scale), float(se0), tau_w, w, dof, n, bool(decayed.any()))


def block_standard_error(x, min_blocks: int = 4) -> float:
    """Standard error of the mean of a correlated series (``mean_error(x).se``)."""
    return mean_error(x, min_blocks).se


def ratio_standard_error(num, den, min_blocks: int = 4) -> float:
    """Standard error of mean(num)/mean(den) from the linearised series
    (num - R den) / mean(den), which carries the correlation of num and den."""
    num, den = np.asarray(num, float), np.asarray(den, float)
    ratio = num.mean() / den.mean()
    return block_standard_error((num - ratio * den) / den.mean(), min_blocks)


def drift_free(series) -> bool:
    """No drift: the change of the series' mean between the window's two halves, measured as the
    least-squares trend (slope x n/2 samples), is within twice its standard error.

    The trend's error comes from the detrended residuals (their variance and integrated
    autocorrelation time, mean_error): comparing the halves' own means instead would
    let a drift inflate each half's error and hide itself."""
    x = np.asarray(series, dtype=float)
    x = x[np.isfinite(x)]
    n = x.size
    if n < 4:
        return False  # too short to tell
    t = np.arange(n) - (n - 1) / 2
    slope, intercept = np.polyfit(t, x, 1)
    resid = x - (slope * t + intercept)
    # var(slope) = 2 tau_int var(resid) / sum(t^2); mean_error(resid).se^2 = 2 tau_int var(resid) / n.
    se_slope = mean_error(resid).se * np.sqrt(n / np.sum(t**2))
    return bool(abs(slope) <= 2 * se_slope) if np.isfinite(se_slope) else False
