"""floerheo plan: cost per run group in closed form from the pre-flight draw, and the
groups beyond a SLURM profile's time limit."""

import math
import re
from pathlib import Path

import pandas as pd
import yaml
from numpy.testing import assert_allclose

from floerheo import cli, config, packing, plan, preflight, prepare

from .conftest import REPO


TEST_CONFIG = Path(__file__).resolve().parent.parent / ".test" / "config.yaml"


def _cfg(**shear):
    raw = yaml.safe_load(TEST_CONFIG.read_text())
    raw["shear"].update(shear)
    raw["run"] = {"mpi_tasks": 2}
    return config.validate(raw)


def test_core_hours_wall_time_and_disk_in_closed_form():
    cfg = _cfg()
    groups = plan.plan(cfg, profile=None)
    runs = preflight.assess(config.for_mode(cfg, "wall")).runs
    assert len(groups) == len(runs) * len(cfg["sweep"]["version"]) == 2
    for g in groups:
        run = runs[0]
        assert g.n_floes == run.floe_set.n_floes and g.shear_steps == run.shear_steps
        # the cost model with the floe set's neighbour estimate, floe2d (the default pair style)
        assert cfg["numerics"]["contact_pair"] == "floe2d"
        k = plan.neighbours_per_floe(config.for_mode(cfg, "wall"), g.alpha, g.beta_m)
        assert g.neighbours_per_floe == k > 0
        ns = plan.STEP_NS / g.n_floes + plan.FLOE_NS + plan.NEIGHBOUR_NS * k
        assert_allclose(g.core_hours, run.shear_steps * run.floe_set.n_floes * ns * 1e-9 / 3600, rtol=1e-12)
        assert_allclose(g.wall_hours, g.core_hours / 2, rtol=1e-12)  # two ranks
        assert g.disk == run.disk and g.disk_bytes == run.output_bytes and g.submissions == 1


def test_groups_beyond_the_time_limit_need_resubmission(tmp_path):
    profile = tmp_path / "profile"
    profile.mkdir()
    (profile / "config.yaml").write_text(yaml.safe_dump({"default-resources": {"runtime": 600},
                                                         "set-resources": {"shear_wall": {"runtime": 1}}}))
    assert plan.time_limit_minutes(profile, "shear_wall") == 1.0
    assert plan.time_limit_minutes(profile, "prepare") == 600.0
    cfg = _cfg(window_s=20000)  # ~500 x the test run: minutes
    g = plan.plan(cfg, profile)[0]
    assert g.wall_hours * 60 > 1.0
    assert g.submissions == math.ceil(g.wall_hours * 60 / 1.0)
    text = plan.report(cfg, profile)
    assert f"beyond the 1 min limit: {g.submissions} submissions" in text
    assert "2 run(s) beyond the time limit" in text


def test_cli_prints_every_group_and_the_total(capsys):
    assert cli.main(["plan", str(TEST_CONFIG), "--profile", str(plan.DEFAULT_PROFILE)]) == 0
    out = capsys.readouterr().out
    assert out.count("\nwall ") == 2 and "total: " in out and "0 run(s) beyond the time limit" in out


def test_totals_at_each_fidelity_level_grow_with_the_level():
    """Without knobs of its own the config takes each level's: quick (300 s windows, stiffness
    number 800) < standard (600 s, 2500) < paper (1000 s, faithful stiffness: a smaller dt)."""
    raw = yaml.safe_load(TEST_CONFIG.read_text())
    for key in ("spinup_s", "window_s"):
        raw["shear"].pop(key)
    raw["numerics"].pop("stiffness_scale")
    lines = plan.level_totals(raw, profile=None)
    core_hours = [float(line.split(": ")[1].split()[0]) for line in lines]
    assert [line.split(":")[0] for line in lines] == ["fidelity quick", "fidelity standard", "fidelity paper"]
    assert core_hours[0] < core_hours[1] < core_hours[2]
    quick = plan.plan(config.validate({**raw, "fidelity": "quick"}), profile=None)
    assert_allclose(core_hours[0], sum(g.core_hours for g in quick), rtol=1e-3)  # printed to 4 digits


def test_a_level_that_makes_the_config_invalid_names_its_problem():
    """A level whose knobs the pre-flight refuses prints the first problem, not the heading alone."""
    raw = yaml.safe_load(TEST_CONFIG.read_text())
    raw["numerics"].pop("stiffness_scale")
    raw["shear"]["window_s"] = 1e9  # years of compute at every level
    lines = plan.level_totals(raw, profile=None)
    assert len(lines) == 3
    for line in lines:
        assert re.match(r"fidelity \w+: not valid \(shear run of floe set alpha = .* more than 1e\+10", line), line


def test_cost_per_floe_step_is_the_fitted_model():
    """STEP_NS / N + FLOE_NS + NEIGHBOUR_NS k per floe-step; pair_style granular FLOE2D_SPEEDUP
    times that (constants fitted in bench/plan/README.md)."""
    for n, k in ((89, 0.7), (536, 2.4), (31601, 1.5)):
        ns = plan.STEP_NS / n + plan.FLOE_NS + plan.NEIGHBOUR_NS * k
        assert_allclose(plan.ns_per_floe_step(n, k, "floe2d"), ns, rtol=1e-12)
        assert_allclose(plan.ns_per_floe_step(n, k, "granular"), plan.FLOE2D_SPEEDUP * ns, rtol=1e-12)
    # the per-step overhead spreads over more floes; each neighbour pair costs its share
    assert plan.ns_per_floe_step(100, 1.0, "floe2d") > plan.ns_per_floe_step(10_000, 1.0, "floe2d")
    assert plan.ns_per_floe_step(1000, 2.0, "floe2d") > plan.ns_per_floe_step(1000, 1.0, "floe2d")


def test_neighbours_are_counted_on_the_pack_the_floes_stage_writes(tmp_path):
    """The plan's estimate: pairs of floes.csv's placement within the skin once the compression
    from the placement's concentration c_0 to c_final has closed gaps by 1 - sqrt(c_0 / c_final)
    of the centre distance."""
    cfg = config.for_mode(_cfg(), "wall")
    alpha, beta = cfg["sweep"]["alpha"][0], cfg["sweep"]["beta_m"][0]
    info = prepare.write_floe_set(cfg, alpha, beta, tmp_path / "floes.csv", tmp_path / "fsd.json")
    floes = pd.read_csv(tmp_path / "floes.csv")
    pack = packing.Packing(x_m=floes.x_m.to_numpy(), y_m=floes.y_m.to_numpy(), r_m=floes.r_m.to_numpy(),
                           box_side_m=info["box_side_initial_m"], concentration_target=0.0, dilations=0)
    prep = cfg["preparation"]
    shrink = 1 - math.sqrt(info["concentration_initial"] / prep["concentration_final"])
    skin = cfg["numerics"]["skin_d_min"] * 2 * floes.r_m.min()
    # floes.csv holds 10 significant digits: the count agrees exactly unless a gap sits on the edge
    assert_allclose(plan.neighbours_per_floe(cfg, alpha, beta),
                    packing.neighbour_pairs_per_floe(pack, skin, shrink), atol=1.0 / len(floes))


def test_the_lees_edwards_cell_costs_its_measured_factor_more_per_floe_step():
    assert_allclose(plan.ns_per_floe_step(536, 2.0, "floe2d", "lees_edwards"),
                    plan.LEES_EDWARDS_COST_FACTOR * plan.ns_per_floe_step(536, 2.0, "floe2d"), rtol=1e-12)
    assert plan.ns_per_floe_step(536, 2.0, "floe2d", "wall") == plan.ns_per_floe_step(536, 2.0, "floe2d")
    cfg = config.validate(yaml.safe_load((REPO / "config" / "config.yaml").read_text()))
    for g in plan.plan(cfg, profile=None):
        ns = g.core_hours * 3600 / (g.shear_steps * g.n_floes) * 1e9
        assert_allclose(ns, plan.ns_per_floe_step(g.n_floes, g.neighbours_per_floe, "floe2d", g.mode), rtol=1e-12)
