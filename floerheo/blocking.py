"""Standard errors of time averages of correlated samples by block averaging.

Flyvbjerg & Petersen (J. Chem. Phys. 91, 461, 1989): average neighbouring
samples pairwise again and again; the naive standard error grows while blocks
are shorter than the correlation time and levels off beyond it. We report the
largest estimate over levels that keep at least ``min_blocks`` blocks, which is
the plateau value when there is one and an honest upper value when the series
is too short to show it.
"""

from __future__ import annotations

import numpy as np


def block_standard_error(x, min_blocks: int = 8) -> float:
    x = np.asarray(x, dtype=float)
    x = x[np.isfinite(x)]
    n = x.size
    if n < 2:
        return float("nan")
    best = np.std(x, ddof=1) / np.sqrt(n)
    while x.size // 2 >= min_blocks:
        m = x.size // 2
        x = 0.5 * (x[: 2 * m : 2] + x[1 : 2 * m : 2])
        best = max(best, np.std(x, ddof=1) / np.sqrt(x.size))
    return float(best)


def ratio_standard_error(num, den, min_blocks: int = 8) -> float:
    """Standard error of mean(num)/mean(den) by blocking the linearised series
    (num - R den) / mean(den), which carries the correlation of num and den."""
    num, den = np.asarray(num, float), np.asarray(den, float)
    ratio = num.mean() / den.mean()
    return block_standard_error((num - ratio * den) / den.mean(), min_blocks)
