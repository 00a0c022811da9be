"""Pre-flight estimates (floerheo.preflight): each refused config names the field, the value
and what to change; each limit sits exactly at the module's constant (a value at the limit
runs, one just past it is refused); the cost of a run uses the time step at its own pressure."""

from __future__ import annotations

import copy
import itertools
import re
import warnings

import numpy as np
import pytest
from numpy.testing import assert_allclose

from floerheo import config, contact, fsd, preflight


@pytest.fixture
def wall_cfg(raw_default_cfg) -> dict:
    """The default config as its wall-mode runs see it (2 alpha x 2 beta x 6 kPa, versions A and B)."""
    return config.for_mode(config.validate(copy.deepcopy(raw_default_cfg)), "wall")


def _with(cfg: dict, **sections) -> dict:
    """A copy of ``cfg`` with ``section={key: value}`` changes."""
    out = copy.deepcopy(cfg)
    for section, changes in sections.items():
        out[section].update(changes)
    return out


def _number(pattern: str, text: str) -> float:
    (value,) = re.findall(pattern, text)
    return float(value)


def _checks(cfg: dict, s: preflight.FloeSet, p: float) -> dict[str, str]:
    """{check: message} of the run at ``p``."""
    problems = []
    preflight._run_problems(cfg, s, p, problems)
    return dict(problems)


def test_runs_are_those_of_every_floe_set_at_every_pressure(wall_cfg):
    cfg = _with(wall_cfg, sweep={"pressure_Pa": [6000, 24000]})
    a = preflight.assess(cfg)
    assert a.problems == []
    assert [(s.alpha, s.beta_m) for s in a.floe_sets] == list(itertools.product([1.2, 1.8], [20.0, 30.0]))
    assert [(r.floe_set, r.pressure_Pa) for r in a.runs] == list(itertools.product(a.floe_sets, [6000.0, 24000.0]))


def test_floe_set_geometry_is_that_of_the_drawn_set(wall_cfg):
    """Box side sqrt(S / c_final) of the drawn floe area S; the sheared layer (1 - 0.1 - 0.1) of it."""
    (s, *_) = preflight.assess(wall_cfg).floe_sets
    radii, summary = fsd.floe_set_radii(wall_cfg, s.alpha, s.beta_m)
    assert_allclose(s.box_side_m, np.sqrt(np.sum(np.pi * radii**2) / 0.85), rtol=1e-12)
    assert_allclose(s.layer_height_m, 0.8 * s.box_side_m, rtol=1e-12)
    assert (s.n_floes, s.r_min_m, s.d_max_m) == (radii.size, radii.min(), summary.d_max_m)


def test_a_floe_set_with_no_weight_is_named_and_the_others_are_still_assessed(wall_cfg):
    """beta = 1 mm puts exp(-r / beta) below the smallest double on [d_min / 2, d_max / 2]:
    refused with the set's name and what to check, without a numpy warning, and the sets
    after it are still drawn."""
    cfg = _with(wall_cfg, sweep={"beta_m": [0.001, 20]})
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        a = preflight.assess(cfg)
    assert a.problems == [f"floe set alpha = {alpha:g}, beta = 0.001 m: p(r) ~ r^-alpha exp(-r/beta) has no weight "
                          "on [d_min/2, d_max/2] (check sweep.beta_m against fsd.d_min_m)" for alpha in (1.2, 1.8)]
    assert [(s.alpha, s.beta_m) for s in a.floe_sets] == [(1.2, 20.0), (1.8, 20.0)]


def test_floes_under_a_square_metre_are_drawn(wall_cfg):
    """Nothing in the check depends on the unit: a set of ~0.6 m^2 floes is drawn like any other."""
    cfg = _with(wall_cfg, sweep={"alpha": [1.8], "beta_m": [0.3]}, fsd={"d_min_m": 0.5, "total_area_m2": 300.0})
    assert fsd.floe_set_distribution(cfg, 1.8, 0.3).mean_area_m2() < 1.0
    a = preflight.assess(cfg)
    assert a.problems == [] and [s.beta_m for s in a.floe_sets] == [0.3]


def test_the_floe_count_limit_is_inclusive(wall_cfg, monkeypatch):
    """S_tot / <floe area> floes at most MAX_FLOES: at the limit the set is drawn, above it refused."""
    cfg = _with(wall_cfg, sweep={"alpha": [1.2], "beta_m": [20]})
    n_estimate = cfg["fsd"]["total_area_m2"] / fsd.floe_set_distribution(cfg, 1.2, 20.0).mean_area_m2()
    monkeypatch.setattr(preflight, "MAX_FLOES", n_estimate)
    assert preflight.assess(cfg).problems == []
    monkeypatch.setattr(preflight, "MAX_FLOES", np.nextafter(n_estimate, 0))
    a = preflight.assess(cfg)
    assert a.floe_sets == [] and len(a.problems) == 1
    assert a.problems[0].startswith("floe set alpha = 1.2, beta = 20 m: fsd.total_area_m2 = 160000 holds ~")
    assert a.problems[0].endswith(": lower fsd.total_area_m2 or raise fsd.d_min_m")


def test_a_diameter_cap_at_d_min_is_refused_and_the_advice_works(wall_cfg):
    """d_max capped at exactly d_min leaves no sizes to draw; the advised d_max_box_fraction does."""
    cfg = _with(wall_cfg, sweep={"alpha": [1.2], "beta_m": [20]})
    cfg["fsd"]["d_min_m"] = fsd.diameter_cap_m(cfg)
    (msg,) = preflight.assess(cfg).problems
    assert msg.startswith("fsd.d_max_box_fraction = 0.25 caps d_max at ")
    advised = _number(r"raise it above (\S+) \(or lower fsd\.d_min_m\)$", msg)
    cfg["fsd"]["d_max_box_fraction"] = 1.01 * advised
    assert not any("d_max_box_fraction" in p for p in preflight.assess(cfg).problems)


def test_time_step_and_its_words_at_the_run_pressure(wall_cfg):
    """k_n = kappa p h: at 4x the smallest pressure k_n is 4x and dt = 0.02 t_c half."""
    cfg = _with(wall_cfg, sweep={"pressure_Pa": [6000, 24000]})
    s = preflight.assess(cfg).floe_sets[0]
    problems = []
    low, high = (preflight._run_problems(cfg, s, p, problems) for p in (6000.0, 24000.0))
    assert problems == []
    assert_allclose(high.dt_s, low.dt_s / 2, rtol=1e-12)
    assert_allclose(high.dt_s, contact.time_step_s(cfg, s.r_min_m, 24000.0), rtol=1e-12)
    h = cfg["floe"]["thickness_m"]
    words = preflight._time_step_words(cfg, s, 24000.0, high.dt_s)
    assert_allclose(_number(r"k_n = (\S+) N/m", words), 800 * 24000 * h, rtol=5e-3)
    assert_allclose(_number(r"t_c = (\S+) s", words), high.dt_s, rtol=5e-3)


def test_refused_runs_name_the_time_step_of_their_pressure(wall_cfg):
    """The shear-step and output messages of the 24 kPa run give k_n at 24 kPa; the preparation's
    at the sweep's smallest pressure, where it is prepared."""
    cfg = _with(wall_cfg, sweep={"pressure_Pa": [24000, 6000]}, shear={"window_s": 1e9},
                preparation={"compress_time_s": 1e9},
                output={"frames_per_window": 10**15, "timeseries_per_window": 10**15})
    s = preflight.assess(wall_cfg).floe_sets[0]
    problems = []
    preflight._shear_steps(cfg, s, 24000.0, contact.time_step_s(cfg, s.r_min_m, 24000.0), problems)
    msg = {**dict(problems), **_checks(cfg, s, 24000.0)}
    h = cfg["floe"]["thickness_m"]
    for check in ("shear steps", "output.frames_per_window", "output.timeseries_per_window"):
        assert_allclose(_number(r"k_n = (\S+) N/m", msg[check]), 800 * 24000 * h, rtol=5e-3)
    assert_allclose(_number(r"k_n = (\S+) N/m", msg["prepare steps"]), 800 * 6000 * h, rtol=5e-3)
    assert "in a window of shear.window_s = 1e+09 s (floe set alpha = 1.2, beta = 20 m, p = 24000 Pa, dt = " \
        in msg["output.frames_per_window"]


@pytest.mark.parametrize("check,limit,value", [
    ("shear steps", "MAX_STEPS_PER_RUN", lambda run: run.shear_steps),
    ("prepare steps", "MAX_STEPS_PER_RUN", lambda run: run.prepare_steps),
    ("output bytes", "MAX_OUTPUT_BYTES_PER_RUN", lambda run: run.output_bytes),
])
def test_cost_limits_are_inclusive(wall_cfg, monkeypatch, check, limit, value):
    """A run of exactly the limit's steps (bytes) runs; one more is refused by that check."""
    cfg = _with(wall_cfg, preparation={"compress_time_s": 1e4} if check == "prepare steps" else {})
    s = preflight.assess(wall_cfg).floe_sets[0]
    run = preflight._run_problems(cfg, s, 6000.0, [])
    assert run.prepare_steps > run.shear_steps if check == "prepare steps" else run.shear_steps > run.prepare_steps
    monkeypatch.setattr(preflight, limit, value(run))
    assert check not in _checks(cfg, s, 6000.0)
    monkeypatch.setattr(preflight, limit, np.nextafter(value(run), 0))
    assert check in _checks(cfg, s, 6000.0)


def test_the_drag_limit_is_inclusive_and_the_relaxation_time_is_named(wall_cfg, monkeypatch):
    """Version B refuses drag_rate x dt above DRAG_RATE_DT_MAX (at it, it runs); the message gives
    the velocity relaxation time 1 / drag_rate."""
    s = preflight.assess(wall_cfg).floe_sets[0]
    run = preflight._run_problems(wall_cfg, s, 6000.0, [])
    rate = contact.drag_rate_per_s(wall_cfg, 6000.0)
    monkeypatch.setattr(contact, "DRAG_RATE_DT_MAX", rate * run.dt_s)
    assert "drag" not in _checks(wall_cfg, s, 6000.0)
    monkeypatch.setattr(contact, "DRAG_RATE_DT_MAX", np.nextafter(rate * run.dt_s, 0))
    msg = _checks(wall_cfg, s, 6000.0)["drag"]
    assert_allclose(_number(r"relaxes a floe's velocity in (\S+) s", msg), 1 / rate, rtol=5e-3)


def test_a_check_broken_by_several_runs_is_given_once_with_their_count(wall_cfg):
    one = _with(wall_cfg, sweep={"alpha": [1.2], "beta_m": [20]}, shear={"window_s": 1e9})
    a = preflight.assess(one)
    (s,) = a.floe_sets
    assert a.problems == [_checks(one, s, 6000.0)["shear steps"]]  # one run: its message as it is
    two = _with(one, sweep={"pressure_Pa": [6000, 12000]})
    (msg,) = preflight.assess(two).problems
    assert msg == _checks(two, s, 6000.0)["shear steps"] + " (and 1 other run(s))"
    four = _with(wall_cfg, shear={"window_s": 1e9})
    (msg,) = preflight.assess(four).problems
    assert msg.endswith(" (and 3 other run(s))")


def test_no_usable_floe_set_is_said_beside_the_other_problems(wall_cfg):
    cfg = _with(wall_cfg, reduce={"min_floes_across": 100.0}, shear={"window_s": 1e9})
    a = preflight.assess(cfg)
    assert len(a.notes) == 4
    assert [p for p in a.problems if "time steps" in p] and len(a.problems) == 5
    assert a.problems[1:] == [f"no floe set can give usable rows: {note}" for note in a.notes]


def test_the_advised_rank_count_runs_and_one_more_does_not(wall_cfg, monkeypatch):
    """At most one MPI rank per MIN_FLOES_PER_RANK floes of the smallest set, the limit included;
    the message advises that many (a whole number, at least 1)."""
    fewest = min(s.n_floes for s in preflight.assess(wall_cfg).floe_sets)
    for per_rank in (preflight.MIN_FLOES_PER_RANK, fewest):  # the real limit, and one giving 1 rank
        monkeypatch.setattr(preflight, "MIN_FLOES_PER_RANK", per_rank)
        (msg,) = preflight.assess(_with(wall_cfg, run={"mpi_tasks": 1000})).problems
        (advised,) = re.findall(r"\): at most (\d+)$", msg)
        assert int(advised) == fewest // per_rank
        assert preflight.assess(_with(wall_cfg, run={"mpi_tasks": int(advised)})).problems == []
        assert preflight.assess(_with(wall_cfg, run={"mpi_tasks": int(advised) + 1})).problems != []


def test_profile_bins_no_thinner_than_the_smallest_floe_in_the_wall_cell(wall_cfg):
    """Wall mode: bins of the sheared layer at least 2 r_min high; the Lees-Edwards cell (whole
    box, its own profile) is not held to it."""
    sets = preflight.assess(wall_cfg).floe_sets
    thinnest = min(s.layer_height_m / (2 * s.r_min_m) for s in sets)
    assert preflight.assess(_with(wall_cfg, reduce={"profile_bins": int(thinnest)})).problems == []
    (msg,) = preflight.assess(_with(wall_cfg, reduce={"profile_bins": int(thinnest) + 1})).problems
    assert msg == (f"reduce.profile_bins = {int(thinnest) + 1} makes velocity-profile bins thinner than the "
                   f"smallest floe: at most {int(thinnest)}")
    le = _with({**wall_cfg, "shear_mode": "lees_edwards"}, reduce={"profile_bins": int(thinnest) + 1})
    assert not any("profile_bins" in p for p in preflight.assess(le).problems)


@pytest.mark.parametrize("compression_friction,relax_height,phases", [
    (0.0, False, 2),   # frictionless, then floe.friction
    (0.0, True, 4),    # each of those may go on with as many height steps
    (0.7, False, 1),   # compressed with the floes' friction: one phase
    (0.7, True, 2),
])
def test_preparation_counts_every_relaxation_phase_of_the_deck(wall_cfg, compression_friction, relax_height, phases):
    """inputs/prepare.lmp relaxes with the compression friction, then (if it differs) with
    floe.friction, each phase up to relax_max_chunks chunks plus, with relax_height, as many
    height steps: the pre-flight step count is the most it can run."""
    cfg = _with(wall_cfg, floe={"friction": 0.7},
                preparation={"compression_friction": compression_friction, "relax_height": relax_height})
    assert preflight.relaxation_chunks_max(cfg) == phases * cfg["preparation"]["relax_max_chunks"]
    s = preflight.assess(wall_cfg).floe_sets[0]
    run = preflight._run_problems(cfg, s, 6000.0, [])
    dt_p = contact.time_step_s(cfg, s.r_min_m)
    prep = cfg["preparation"]
    assert run.prepare_steps == (np.ceil(prep["compress_time_s"] / dt_p)
                                 + phases * prep["relax_max_chunks"] * np.ceil(prep["relax_chunk_s"] / dt_p))
