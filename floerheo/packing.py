"""Random placement of floes without overlap (spec section 3, step 1).

Floes are placed largest first at uniformly random positions in a periodic
square of area S_tot / c0; a candidate is kept if it overlaps no placed floe.
Overlaps are found through a uniform cell grid in which every floe is
registered in each cell its bounding box covers, so a candidate only looks at
the few floes sharing its cells, whatever the size span. If a floe finds no
room after ``max_attempts`` tries (random sequential placement of nearly equal
discs jams near c = 0.55), all positions and the box are dilated by
``dilation`` and placement goes on; the concentration reached is reported and
the compression in LAMMPS brings every pack to the same final state.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.spatial import cKDTree


@dataclass
class Packing:
    x_m: np.ndarray
    y_m: np.ndarray
    r_m: np.ndarray
    box_side_m: float
    concentration_target: float
    dilations: int

    @property
    def concentration(self) -> float:
        return float(np.sum(np.pi * self.r_m**2) / self.box_side_m**2)


class _Raster:
    """Pixels lying wholly inside a placed floe: a candidate centred on one is
    rejected without looking at any floe (most rejections, at c ~ 0.85)."""

    def __init__(self, box_side: float, pixel: float):
        self.n = max(1, int(box_side // pixel))
        self.pixel = box_side / self.n
        self.covered = np.zeros((self.n, self.n), dtype=bool)

    def add(self, x, y, r):
        inner = r - 0.7072 * self.pixel  # pixel centre this deep inside: whole pixel covered
        if inner <= 0:
            return
        n, p = self.n, self.pixel
        i0, i1 = int(np.ceil((x - inner) / p - 0.5)), int(np.floor((x + inner) / p - 0.5))
        j0, j1 = int(np.ceil((y - inner) / p - 0.5)), int(np.floor((y + inner) / p - 0.5))
        if i1 < i0 or j1 < j0:
            return
        ii = np.arange(i0, i1 + 1)
        jj = np.arange(j0, j1 + 1)
        inside = ((ii[:, None] + 0.5) * p - x) ** 2 + ((jj[None, :] + 0.5) * p - y) ** 2 <= inner**2
        self.covered[np.ix_(ii % n, jj % n)] |= inside

    def free(self, pts):
        idx = np.minimum((pts / self.pixel).astype(np.intp), self.n - 1)
        return ~self.covered[idx[:, 0], idx[:, 1]]


class _CellGrid:
    def __init__(self, box_side: float, cell_size: float):
        self.n = max(1, int(box_side // cell_size))
        self.cell = box_side / self.n
        self.box = box_side
        self.cells: list[list[int]] = [[] for _ in range(self.n * self.n)]

    def _cell_ranges(self, x, y, r):
        n, c = self.n, self.cell
        ix0, ix1 = int(np.floor((x - r) / c)), int(np.floor((x + r) / c))
        iy0, iy1 = int(np.floor((y - r) / c)), int(np.floor((y + r) / c))
        # A floe wider than the box would cover cells twice: clip to one period.
        xs = range(ix0, min(ix1, ix0 + n - 1) + 1)
        ys = range(iy0, min(iy1, iy0 + n - 1) + 1)
        return [(ix % n) + n * (iy % n) for iy in ys for ix in xs]

    def add(self, idx, x, y, r):
        for k in self._cell_ranges(x, y, r):
            self.cells[k].append(idx)

    def neighbours(self, x, y, r):
        ks = self._cell_ranges(x, y, r)
        if len(ks) == 1:
            return self.cells[ks[0]]
        out = []
        for k in ks:
            out.extend(self.cells[k])
        return out


def place_floes(radii_m: np.ndarray, concentration: float, rng: np.random.Generator,
                max_attempts: int = 3000, dilation: float = 1.02) -> Packing:
    """Place discs of ``radii_m`` without overlap in a periodic square at ``concentration``."""
    r = np.sort(np.asarray(radii_m, dtype=float))[::-1]
    n = r.size
    box = float(np.sqrt(np.sum(np.pi * r**2) / concentration))
    if 2 * r[0] >= box:
        raise ValueError(f"largest floe (d = {2 * r[0]:.1f} m) does not fit a box of side {box:.1f} m")
    x = np.empty(n)
    y = np.empty(n)
    cell_size = max(2.0 * r[-1], box / 2000.0)
    dilations = 0

    def rebuild(count):
        g = _CellGrid(box, cell_size)
        ras = _Raster(box, 0.5 * r[-1])
        for j in range(count):
            g.add(j, x[j], y[j], r[j])
            ras.add(x[j], y[j], r[j])
        return g, ras

    grid, raster = rebuild(0)
    i = 0
    while i < n:
        ri = r[i]
        placed = False
        # Candidates come in batches so the random draws are vectorised.
        for _ in range(0, max_attempts, 64):
            cand = rng.random((64, 2)) * box
            for cx, cy in cand[raster.free(cand)]:
                nb = grid.neighbours(cx, cy, ri)
                if nb:
                    idx = np.fromiter(nb, dtype=np.intp, count=len(nb))
                    dx = x[idx] - cx
                    dy = y[idx] - cy
                    dx -= box * np.round(dx / box)
                    dy -= box * np.round(dy / box)
                    if np.any(dx * dx + dy * dy < (r[idx] + ri) ** 2):
                        continue
                x[i], y[i] = cx, cy
                grid.add(i, cx, cy, ri)
                raster.add(cx, cy, ri)
                placed = True
                break
            if placed:
                break
        if placed:
            i += 1
            continue
        # No room: dilate the placed floes and the box (overlap-free stays overlap-free).
        x[:i] *= dilation
        y[:i] *= dilation
        box *= dilation
        dilations += 1
        grid, raster = rebuild(i)
    return Packing(x_m=x, y_m=y, r_m=r, box_side_m=box, concentration_target=concentration, dilations=dilations)


def neighbour_pairs_per_floe(p: Packing, gap_m: float, gap_fraction: float = 0.0) -> float:
    """Pairs of floes per floe whose surface gap is below ``gap_m`` + ``gap_fraction`` times their
    centre distance (a compression by a factor s in length closes gaps up to (1 - s) times the
    centre distance). Pairs are looked for between size classes a factor 2 apart, each against
    the classes of larger floes, so a wide size span costs O(N log span), not O(N^2)."""
    box = p.box_side_m
    pts = np.c_[np.mod(p.x_m, box), np.mod(p.y_m, box)]
    classes = np.floor(np.log2(p.r_m / p.r_m.min())).astype(int)
    members = [np.flatnonzero(classes == c) for c in range(classes.max() + 1)]
    trees = [cKDTree(pts[m], boxsize=box) if m.size else None for m in members]
    r_max = [p.r_m[m].max() if m.size else 0.0 for m in members]
    pairs = 0
    for ci, mi in enumerate(members):
        for cj in range(ci, len(members)):
            mj = members[cj]
            if not mi.size or not mj.size:
                continue
            # Largest centre distance a pair of these classes can have and still count.
            reach = (r_max[ci] + r_max[cj] + gap_m) / (1.0 - gap_fraction)
            found = trees[ci].sparse_distance_matrix(trees[cj], reach, output_type="ndarray")
            i, j, dist = mi[found["i"]], mj[found["j"]], found["v"]
            keep = (dist - p.r_m[i] - p.r_m[j] < gap_m + gap_fraction * dist) & ((ci != cj) | (i < j))
            pairs += int(keep.sum())
    return pairs / p.r_m.size


def min_gap_m(p: Packing) -> float:
    """Smallest surface gap between any two floes (negative: overlap) [m]; O(N^2), for tests."""
    dx = p.x_m[:, None] - p.x_m[None, :]
    dy = p.y_m[:, None] - p.y_m[None, :]
    dx -= p.box_side_m * np.round(dx / p.box_side_m)
    dy -= p.box_side_m * np.round(dy / p.box_side_m)
    gap = np.hypot(dx, dy) - (p.r_m[:, None] + p.r_m[None, :])
    np.fill_diagonal(gap, np.inf)
    return float(gap.min())
