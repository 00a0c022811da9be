"""An intact pack of floes frozen together (spec section 2): where the floes sit, how big
they are, which pairs are joined, and its LAMMPS data file.

Floe centres are a Poisson-disc sample (Bridson's algorithm, minimum spacing a): a
random tessellation without the preferred directions of a lattice, which would
otherwise bias the crack angles the experiment measures. Each floe is a disc of radius
``radius_fraction`` x half the distance to its nearest neighbour, so discs never
overlap, and then grown, one at a time in random order, until it touches
its closest neighbour (times ``radius_fraction``): the floes fill more of the domain
(disc concentration ~0.65 instead of ~0.55) and come closer to their neighbours. The
thin ice between neighbours is the joint. Joints are the edges of the
Delaunay triangulation shorter than ``max_bond_over_spacing`` x a (the long edges of the
hull are dropped). Floes within ``coast_width_m`` of the downwind edge x = L_x are
land-fast ice (type 2): they never move and confine the pack (the coast).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from scipy.spatial import Delaunay, cKDTree

FLOE, COAST = 1, 2    # LAMMPS atom types


def poisson_disc(width_m: float, height_m: float, spacing_m: float, rng: np.random.Generator,
                 attempts: int = 30) -> np.ndarray:
    """Points in [0, width] x [0, height] at least ``spacing_m`` apart (Bridson 2007), shape (N, 2)."""
    cell = spacing_m / math.sqrt(2.0)
    nx, ny = int(math.ceil(width_m / cell)), int(math.ceil(height_m / cell))
    grid = -np.ones((nx, ny), dtype=int)    # at most one point per cell of side a / sqrt 2
    points = np.empty((nx * ny, 2))
    points[0] = rng.uniform((0.0, 0.0), (width_m, height_m))
    grid[int(points[0, 0] / cell), int(points[0, 1] / cell)] = 0
    n, active = 1, [0]
    while active:
        slot = int(rng.integers(len(active)))
        k = active[slot]
        radius = spacing_m * np.sqrt(rng.uniform(1.0, 4.0, attempts))    # annulus [a, 2a], area-uniform
        angle = rng.uniform(0.0, 2.0 * math.pi, attempts)
        for cand in points[k] + np.column_stack([radius * np.cos(angle), radius * np.sin(angle)]):
            if not (0.0 <= cand[0] < width_m and 0.0 <= cand[1] < height_m):
                continue
            i, j = int(cand[0] / cell), int(cand[1] / cell)
            near = grid[max(i - 2, 0):i + 3, max(j - 2, 0):j + 3]
            near = near[near >= 0]
            if near.size and np.min(np.hypot(*(points[near] - cand).T)) < spacing_m:
                continue
            grid[i, j] = n
            points[n] = cand
            active.append(n)
            n += 1
            break
        else:    # no room left around point k
            active[slot] = active[-1]
            active.pop()
    return points[:n].copy()


def jittered_lattice(width_m: float, height_m: float, spacing_m: float, jitter: float,
                     rng: np.random.Generator) -> np.ndarray:
    """Points of a triangular lattice of side ``spacing_m`` (one bond direction along y, so
    crack segments at 0 and +-60 deg from x), each moved by a Gaussian of ``jitter`` x the
    spacing, shape (N, 2): a pack with little disorder, for comparison with the Poisson disc
    (its lattice directions bias crack angles)."""
    dx = spacing_m * math.sqrt(3.0) / 2.0
    i, j = np.meshgrid(np.arange(int(width_m / dx) + 1), np.arange(int(height_m / spacing_m) + 1), indexing="ij")
    pts = np.column_stack([dx * i.ravel(), spacing_m * (j.ravel() + 0.5 * (i.ravel() % 2))])
    pts = pts[(pts[:, 0] < width_m) & (pts[:, 1] < height_m)]
    return pts + rng.normal(0.0, jitter * spacing_m, pts.shape)


@dataclass
class BondedPack:
    x_m: np.ndarray
    y_m: np.ndarray
    r_m: np.ndarray
    kind: np.ndarray          # FLOE or COAST per floe
    bonds: np.ndarray         # (M, 2) zero-based floe indices, i < j
    width_m: float
    height_m: float

    @property
    def n_floes(self) -> int:
        return int(self.r_m.size)

    @property
    def concentration(self) -> float:
        """Disc area over the domain's area (the joints' thin ice fills the rest)."""
        return float(np.sum(np.pi * self.r_m ** 2) / (self.width_m * self.height_m))


def build_pack(width_m: float, height_m: float, spacing_m: float, rng: np.random.Generator,
               radius_fraction: float = 0.95, max_bond_over_spacing: float = 1.8,
               coast_width_m: float = 0.0, points: np.ndarray | None = None) -> BondedPack:
    """A frozen pack of Poisson-disc floes (see the module docstring), or of floes centred
    on ``points`` (shape (N, 2), e.g. jittered_lattice) where given."""
    pts = poisson_disc(width_m, height_m, spacing_m, rng) if points is None else np.asarray(points, dtype=float)
    dist, idx = cKDTree(pts).query(pts, k=min(13, len(pts)))
    r = 0.5 * radius_fraction * dist[:, 1]
    for i in rng.permutation(len(pts)):    # grow each floe into the room its neighbours leave
        r[i] = max(r[i], radius_fraction * float(np.min(dist[i, 1:] - r[idx[i, 1:]])))
    tri = Delaunay(pts)
    edges = np.concatenate([tri.simplices[:, [0, 1]], tri.simplices[:, [1, 2]], tri.simplices[:, [0, 2]]])
    edges = np.unique(np.sort(edges, axis=1), axis=0)
    length = np.hypot(*(pts[edges[:, 1]] - pts[edges[:, 0]]).T)
    edges = edges[length <= max_bond_over_spacing * spacing_m]
    kind = np.where(pts[:, 0] >= width_m - coast_width_m, COAST, FLOE)
    both_coast = (kind[edges[:, 0]] == COAST) & (kind[edges[:, 1]] == COAST)
    return BondedPack(pts[:, 0], pts[:, 1], r, kind, edges[~both_coast], width_m, height_m)


def joint_points_m(pack: BondedPack) -> np.ndarray:
    """Each joint's point [m], shape (n_joints, 2): on the line between its floes' centres, where
    their discs' radii divide it (where the plugin records a break)."""
    return joint_points_of(pack.x_m, pack.y_m, pack.r_m, pack.bonds)


def joint_points_of(x_m, y_m, r_m, bonds) -> np.ndarray:
    """joint_points_m from floe centres and radii [m] (arrays by floe index) and the (n_joints, 2)
    floe-index pairs of the joints."""
    x_m, y_m, r_m = (np.asarray(a, dtype=float) for a in (x_m, y_m, r_m))
    i, j = np.asarray(bonds).T
    w = r_m[i] / (r_m[i] + r_m[j])
    return np.column_stack([x_m[i] + w * (x_m[j] - x_m[i]), y_m[i] + w * (y_m[j] - y_m[i])])


def max_bonds_per_floe(pack: BondedPack) -> int:
    return int(np.bincount(pack.bonds[:, 0], minlength=pack.n_floes).max())


def write_data(path: str | Path, pack: BondedPack, areal_density_kg_m2: float, margin_m: float) -> None:
    """LAMMPS data file, atom_style bpm/sphere (id molecule type diameter density x y z), with one
    Bonds line per joint, stored on its lower-numbered floe. The density column only satisfies
    the format: the deck sets the disc mass rho h pi r^2. The box leaves ``margin_m`` of open
    water around the pack (non-periodic in x and y)."""
    n = pack.n_floes
    zh = 2.0 * float(pack.r_m.max())
    lines = ["floerheo frozen floe pack (atom_style bpm/sphere)", "",
             f"{n} atoms", f"{len(pack.bonds)} bonds", "2 atom types", "1 bond types",
             f"{max_bonds_per_floe(pack) + 2} extra bond per atom", "",
             f"{-margin_m:.10g} {pack.width_m + margin_m:.10g} xlo xhi",
             f"{-margin_m:.10g} {pack.height_m + margin_m:.10g} ylo yhi",
             f"{-zh:.10g} {zh:.10g} zlo zhi", "", "Atoms # bpm/sphere", ""]
    lines += [f"{k + 1} {k + 1} {pack.kind[k]} {2 * pack.r_m[k]:.12g} {areal_density_kg_m2:.6g} "
              f"{pack.x_m[k]:.12g} {pack.y_m[k]:.12g} 0" for k in range(n)]
    lines += ["", "Bonds", ""]
    lines += [f"{m + 1} 1 {i + 1} {j + 1}" for m, (i, j) in enumerate(pack.bonds)]
    Path(path).write_text("\n".join(lines) + "\n")


def time_step_s(pack: BondedPack, areal_density_kg_m2: float, joint_stiffness_N_m: float,
                contact_stiffness_N_m: float, dt_safety: float) -> float:
    """dt = dt_safety x pi sqrt(m_eff / (K_joint + K_contact)) for two of the lightest floes
    (m_eff = m_min / 2): a compressed joint and a contact act in parallel."""
    m_min = areal_density_kg_m2 * math.pi * float(pack.r_m.min()) ** 2
    return dt_safety * math.pi * math.sqrt(0.5 * m_min / (joint_stiffness_N_m + contact_stiffness_N_m))
