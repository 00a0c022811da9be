"""Standard errors of time averages of correlated samples by block averaging.

Flyvbjerg & Petersen (J. Chem. Phys. 91, 461, 1989): average neighbouring
samples pairwise again and again; the naive standard error grows while blocks
are shorter than the correlation time and levels off beyond it. The reported
value is the first level from which no later level (keeping at least
``min_blocks`` blocks) is higher by more than twice the estimate's own
uncertainty, se / sqrt(2 (n_blocks - 1)): the start of the plateau. A series
too short to show a plateau gets its last (largest-block) estimate.
"""

from __future__ import annotations

import numpy as np


def blocking_levels(x, min_blocks: int = 8) -> list[tuple[int, float, float]]:
    """(n_blocks, standard error, its uncertainty) at each blocking level."""
    x = np.asarray(x, dtype=float)
    x = x[np.isfinite(x)]
    levels = []
    while x.size >= max(min_blocks, 2):
        se = np.std(x, ddof=1) / np.sqrt(x.size)
        levels.append((x.size, float(se), float(se / np.sqrt(2 * (x.size - 1)))))
        m = x.size // 2
        x = 0.5 * (x[: 2 * m : 2] + x[1 : 2 * m : 2])
    return levels


def block_standard_error(x, min_blocks: int = 8) -> float:
    levels = blocking_levels(x, min_blocks)
    if not levels:
        x = np.asarray(x, dtype=float)
        return float(np.std(x, ddof=1) / np.sqrt(x.size)) if x.size > 1 else float("nan")
    for k, (_, se, err) in enumerate(levels):
        if all(later <= se + 2 * err for _, later, _ in levels[k + 1:]):
            return se
    return levels[-1][1]


def ratio_standard_error(num, den, min_blocks: int = 8) -> float:
    """Standard error of mean(num)/mean(den) by blocking the linearised series
    (num - R den) / mean(den), which carries the correlation of num and den."""
    num, den = np.asarray(num, float), np.asarray(den, float)
    ratio = num.mean() / den.mean()
    return block_standard_error((num - ratio * den) / den.mean(), min_blocks)
