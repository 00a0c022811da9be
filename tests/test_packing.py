"""Random placement without overlap."""

import numpy as np
import pytest
from scipy.spatial import cKDTree

from floerheo import config, fsd, packing


def _radii(total_area, alpha=1.4, beta=20.0, d_min=2.0, kind="tapered_power_law"):
    cfg = config.validate({"name": "t",
                           "sweep": {"alpha": [alpha], "beta_m": [beta], "pressure_Pa": [1], "version": ["A"]},
                           "fsd": {"total_area_m2": total_area, "d_min_m": d_min, "kind": kind, "uniform_d0_m": 10.0}})
    return fsd.floe_set_radii(cfg, alpha, beta)[0]


def test_wide_fsd_placed_at_085_without_overlap():
    r = _radii(300.0**2)
    p = packing.place_floes(r, 0.85, np.random.default_rng(1))
    assert p.dilations == 0 and p.concentration == pytest.approx(0.85)
    assert packing.min_gap_m(p) >= 0.0
    assert np.all((p.x_m >= 0) & (p.x_m < p.box_side_m) & (p.y_m >= 0) & (p.y_m < p.box_side_m))


def test_narrow_fsd_dilates_and_stays_overlap_free():
    # Random sequential placement of nearly equal discs jams near c = 0.55.
    r = _radii(2.0e4, kind="uniform")
    p = packing.place_floes(r, 0.85, np.random.default_rng(2), max_attempts=500)
    assert p.dilations > 0 and p.concentration < 0.85
    assert packing.min_gap_m(p) >= 0.0


def _min_gap_m(p: packing.Packing) -> float:
    """Smallest surface gap [m] for a large pack: an overlap of i and j needs a centre distance
    below r_i + r_j <= 2 max(r_i, r_j), so each floe looks within twice its radius."""
    tree = cKDTree(np.column_stack([p.x_m, p.y_m]), boxsize=p.box_side_m)
    gap = np.inf
    for i, near in enumerate(tree.query_ball_point(np.column_stack([p.x_m, p.y_m]), 2 * p.r_m)):
        j = np.array([k for k in near if k != i], dtype=int)
        if j.size:
            d = np.column_stack([p.x_m[j] - p.x_m[i], p.y_m[j] - p.y_m[i]])
            d -= p.box_side_m * np.round(d / p.box_side_m)
            gap = min(gap, float(np.min(np.hypot(d[:, 0], d[:, 1]) - p.r_m[i] - p.r_m[j])))
    return gap


def test_30000_floes_placed_at_085_without_overlap():
    r = _radii(1500.0**2, alpha=2.0, beta=20.0)
    assert r.size > 30000
    p = packing.place_floes(r, 0.85, np.random.default_rng(3))
    assert p.concentration == pytest.approx(0.85) and p.dilations == 0
    assert _min_gap_m(p) >= 0.0
    assert np.all((p.x_m >= 0) & (p.x_m < p.box_side_m) & (p.y_m >= 0) & (p.y_m < p.box_side_m))


def test_overlap_search_looks_at_a_bounded_number_of_floes(monkeypatch):
    """Placement scales with N: a candidate is compared with the floes of its grid cells only,
    as many (some 15) in a pack ten times larger, where a search over every placed
    floe would compare with ten times more."""
    found = []
    original = packing._CellGrid.neighbours

    def counting(self, x, y, r):
        nb = original(self, x, y, r)
        found.append(len(nb))
        return nb

    monkeypatch.setattr(packing._CellGrid, "neighbours", counting)
    mean_compared = []
    for area in (1500.0**2 / 100, 1500.0**2 / 10):
        r = _radii(area, alpha=2.0, beta=20.0)
        found.clear()
        packing.place_floes(r, 0.85, np.random.default_rng(3))
        mean_compared.append(np.mean(found))
        assert np.mean(found) < 0.05 * r.size
    assert mean_compared[1] < 1.5 * mean_compared[0], mean_compared


def _pairs_brute_force(p, gap_m, gap_fraction):
    """Pairs with surface gap < gap_m + gap_fraction x centre distance, all N^2 pairs looked at."""
    dx = p.x_m[:, None] - p.x_m[None, :]
    dy = p.y_m[:, None] - p.y_m[None, :]
    dx -= p.box_side_m * np.round(dx / p.box_side_m)
    dy -= p.box_side_m * np.round(dy / p.box_side_m)
    dist = np.hypot(dx, dy)
    close = dist - (p.r_m[:, None] + p.r_m[None, :]) < gap_m + gap_fraction * dist
    return np.triu(close, k=1).sum() / p.r_m.size


@pytest.mark.parametrize("gap_m, gap_fraction", [(0.0, 0.0), (1.0, 0.0), (1.0, 0.028), (0.0, 0.1)])
def test_neighbour_pairs_of_a_wide_fsd_equal_the_all_pairs_count(gap_m, gap_fraction):
    p = packing.place_floes(_radii(300.0**2), 0.85, np.random.default_rng(3))
    assert p.r_m.max() / p.r_m.min() > 16  # several size classes, searched class against class
    assert packing.neighbour_pairs_per_floe(p, gap_m, gap_fraction) == _pairs_brute_force(p, gap_m, gap_fraction)


def test_neighbour_pairs_of_a_square_lattice():
    """Equal discs of radius 1 m on a periodic square lattice of spacing 2.5 m (gap 0.5 m): four
    neighbours each, two pairs per floe, once the gap counts, across the periodic boundary too."""
    n = 6
    x, y = np.meshgrid(np.arange(n) * 2.5, np.arange(n) * 2.5)
    p = packing.Packing(x_m=x.ravel(), y_m=y.ravel(), r_m=np.ones(n * n), box_side_m=n * 2.5,
                        concentration_target=0.5, dilations=0)
    assert packing.neighbour_pairs_per_floe(p, 0.4) == 0.0
    assert packing.neighbour_pairs_per_floe(p, 0.6) == 2.0
    assert packing.neighbour_pairs_per_floe(p, 0.0, gap_fraction=0.21) == 2.0  # 0.5 < 0.21 x 2.5
    assert packing.neighbour_pairs_per_floe(p, 0.0, gap_fraction=0.19) == 0.0
    # diagonal neighbours at 2.5 sqrt(2) m (gap 1.54 m) count from gap 1.54 m: four pairs per floe
    assert packing.neighbour_pairs_per_floe(p, 1.6) == 4.0
