"""Random placement without overlap."""

import time

import numpy as np
import pytest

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


def test_30000_floes_placed_in_under_a_minute():
    r = _radii(1500.0**2, alpha=2.0, beta=20.0)
    assert r.size > 30000
    t0 = time.perf_counter()
    p = packing.place_floes(r, 0.85, np.random.default_rng(3))
    elapsed = time.perf_counter() - t0
    assert elapsed < 60.0, f"placing {r.size} floes took {elapsed:.1f} s"
    assert p.concentration > 0.8
