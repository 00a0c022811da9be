"""Configuration validation: every bad field is named with its value and allowed range."""

import copy
import re

import numpy as np
import pytest
import yaml
from numpy.testing import assert_allclose

from floerheo import config, contact, disk, fit, preflight

from .conftest import REPO


def _bad(raw, path, value):
    cfg = copy.deepcopy(raw)
    node = cfg
    for key in path[:-1]:
        node = node.setdefault(key, {})
    if value is KeyError:
        del node[path[-1]]
    else:
        node[path[-1]] = value
    with pytest.raises(config.ConfigError) as exc:
        config.validate(cfg)
    return str(exc.value)


def test_default_config_is_valid(raw_default_cfg):
    cfg = config.validate(raw_default_cfg)
    assert cfg["floe"]["youngs_modulus_Pa"] == 5.0e9  # schema default filled in
    assert len(config.run_groups(cfg)) == 8


def test_herman2022_has_252_run_groups_of_17_theta_steps():
    cfg = config.load(REPO / "config" / "herman2022.yaml")
    assert len(config.run_groups(cfg)) == 252
    thetas = config.theta_steps_deg(cfg)
    assert len(thetas) == 17 and thetas[0] == 0.0 and thetas[-1] == pytest.approx(24.0)


@pytest.mark.parametrize("path,value,expected", [
    (("sweep", "alpha"), [-1.2], "sweep.alpha[0] = -1.2 is outside the allowed range (0, 3)"),
    (("sweep", "beta_m"), [20, -5], "sweep.beta_m[1] = -5 is outside the allowed range (0, inf)"),
    (("sweep", "pressure_Pa"), [0], "sweep.pressure_Pa[0] = 0 is outside the allowed range (0, inf)"),
    (("shear", "theta_stop_deg"), 90, "shear.theta_stop_deg = 90 is outside the allowed range [0, 90)"),
    (("shear", "theta_start_deg"), -1.5, "shear.theta_start_deg = -1.5 is outside the allowed range [0, 90)"),
    (("preparation", "concentration_initial"), 1.0,
     "preparation.concentration_initial = 1.0 is outside the allowed range (0, 1)"),
    (("preparation", "concentration_final"), 0.0,
     "preparation.concentration_final = 0.0 is outside the allowed range (0, 1)"),
    (("sweep", "version"), ["C"], "sweep.version[0] = 'C' is outside the allowed range one of 'A', 'B'"),
])
def test_out_of_range_values_are_named(raw_default_cfg, path, value, expected):
    # The whole problem line: field, value and range, nothing after a range without a schema 'limit'.
    assert expected in [line.strip() for line in _bad(raw_default_cfg, path, value).splitlines()]


def test_unknown_key_is_named_with_the_allowed_keys(raw_default_cfg):
    msg = _bad(raw_default_cfg, ("shear", "theta_max"), 24)
    assert "shear: unknown key(s) theta_max" in msg and "theta_stop_deg" in msg


def test_missing_key_is_named(raw_default_cfg):
    assert "sweep: 'alpha' is a required property" in _bad(raw_default_cfg, ("sweep", "alpha"), KeyError)


def test_all_problems_reported_at_once(raw_default_cfg):
    cfg = copy.deepcopy(raw_default_cfg)
    cfg["sweep"]["alpha"] = [-1]
    cfg["sweep"]["pressure_Pa"] = [-6000]
    with pytest.raises(config.ConfigError) as exc:
        config.validate(cfg)
    assert "sweep.alpha[0]" in str(exc.value) and "sweep.pressure_Pa[0]" in str(exc.value)


def test_cross_field_rules(raw_default_cfg):
    assert "must be >= shear.theta_start_deg" in _bad(raw_default_cfg, ("shear", "theta_start_deg"), 45)
    assert "the pack is compressed" in _bad(raw_default_cfg, ("preparation", "concentration_initial"), 0.9)


def test_run_group_paths_carry_parameters(raw_default_cfg):
    g = config.run_groups(config.validate(raw_default_cfg))[0]
    assert g.path == "alpha~1.2/beta~20/p~6000/version~A"
    assert config.RunGroup.from_wildcards("1.2", "20", "6000", "A") == g


def test_config_files_parse_as_yaml():
    for name in ("config/config.yaml", "config/herman2022.yaml", ".test/config.yaml"):
        config.validate(yaml.safe_load((REPO / name).read_text()))


def test_preflight_refuses_a_too_large_time_step(raw_default_cfg):
    msg = _bad(raw_default_cfg, ("numerics", "dt_safety"), 0.3)
    assert "numerics.dt_safety = 0.3 is outside the allowed range (0, 0.2] (the stability limit" in msg


def test_preflight_refuses_a_too_soft_contact(raw_default_cfg):
    msg = _bad(raw_default_cfg, ("numerics", "stiffness_scale"), 1e-5)
    assert "stiffness number k_n/(p h) = 8.33 at sweep.pressure_Pa = 6000 is below 100" in msg
    assert "raise numerics.stiffness_scale (now 1e-05) to at least 0.00012" in msg


def test_advice_for_a_too_soft_contact_names_only_allowed_values(raw_default_cfg):
    """At p > E / 100 even the faithful k_n = E h is too soft: no stiffness_scale above 1 is advised."""
    raw = copy.deepcopy(raw_default_cfg)
    raw["sweep"]["pressure_Pa"] = [1e8]  # E / p = 50
    msg = _bad(raw, ("numerics", "stiffness_number"), None)
    assert "stiffness number k_n/(p h) = 50 at sweep.pressure_Pa = 1e+08" in msg
    assert "lower sweep.pressure_Pa to at most 5e+07 Pa" in msg and "stiffness_scale" not in msg


def test_limits_have_one_owner():
    """The schema bounds, the checks and the decks' -var all take the limits from floerheo.contact."""
    numerics = config.load_schema()["properties"]["numerics"]["properties"]
    assert numerics["dt_safety"]["maximum"] == contact.DT_SAFETY_MAX
    assert numerics["stiffness_number"]["minimum"] == contact.STIFFNESS_NUMBER_MIN
    assert numerics["skin_d_min"]["maximum"] == contact.SKIN_D_MIN_MAX
    cfg = config.load(REPO / ".test" / "config.yaml")
    assert contact.material_variables(cfg)["dt_safety_max"] == contact.DT_SAFETY_MAX
    deck = (REPO / "inputs" / "include" / "timestep.lmp").read_text()
    assert f"variable dt_safety_max index {contact.DT_SAFETY_MAX:g}\n" in deck  # hand runs: same default


# --- repeated values and keys -------------------------------------------------------------

@pytest.mark.parametrize("path,value,repeat", [
    (("sweep", "alpha"), [1.5, 1.5], "1.5"),
    (("sweep", "alpha"), [1.2, 1.2000001], "1.2"),  # one results folder alpha~1.2
    (("sweep", "beta_m"), [20, 20.0], "20"),
    (("sweep", "pressure_Pa"), [6000, 600, 6000], "6000"),
    (("sweep", "version"), ["A", "B", "A"], "A"),
    (("lees_edwards", "inertial_numbers"), [0.1, 0.1], "0.1"),
])
def test_repeated_sweep_values_are_refused(raw_default_cfg, path, value, repeat):
    msg = _bad(raw_default_cfg, path, value)
    assert f"{'.'.join(path)} = {value!r} repeats {repeat}:" in msg and "duplicates rows" in msg


def test_yaml_keys_given_twice_are_refused(tmp_path):
    text = (REPO / "config" / "config.yaml").read_text()
    for dup in ("name: other\n", "shear:\n  window_s: 10\n"):
        path = tmp_path / "dup.yaml"
        path.write_text(text + dup)
        with pytest.raises(config.ConfigError, match=f"key '{dup.split(':')[0]}' given twice in one mapping"):
            config.load(path)
    path.write_text(text.replace("  d_min_m: 6.0\n", "  d_min_m: 6.0\n  d_min_m: 8.0\n"))
    line = text.splitlines().index("  d_min_m: 6.0") + 1  # 1-based line of the first one
    with pytest.raises(config.ConfigError,
                       match=rf"key 'd_min_m' given twice in one mapping \(lines {line} and {line + 1}\)"):
        config.load(path)


def test_zero_drag_with_version_b_is_refused(raw_default_cfg):
    msg = _bad(raw_default_cfg, ("ocean", "drag_coefficient"), 0.0)
    assert "makes version B a copy of version A" in msg


# --- non-finite numbers -------------------------------------------------------------------

@pytest.mark.parametrize("old,new,field", [
    ("\nfidelity: quick\n", "\nfidelity: quick\nnumerics:\n  stiffness_number: .nan\n",
     "numerics.stiffness_number = nan"),
    ("  d_min_m: 6.0", "  d_min_m: 6.0\n  d_max_m: .nan", "fsd.d_max_m = nan"),
    ("  theta_step_deg: 3", "  theta_step_deg: .nan", "shear.theta_step_deg = nan"),
    ("  alpha: [1.2, 1.8]", "  alpha: [1.2, .inf]", "sweep.alpha[1] = inf"),
    ("  compress_time_s: 100", "  compress_time_s: -.inf", "preparation.compress_time_s = -inf"),
    ("  frames_per_window: 30", "  frames_per_window: .inf", "output.frames_per_window = inf"),
])
def test_non_finite_numbers_are_refused_with_the_field(tmp_path, old, new, field):
    path = tmp_path / "c.yaml"
    text = (REPO / "config" / "config.yaml").read_text()
    assert old in text
    path.write_text(text.replace(old, new))
    with pytest.raises(config.ConfigError) as exc:
        config.load(path)
    assert f"{field}: numbers must be finite" in str(exc.value)


# --- inputs that cannot work ----------------------------------------------------------------

@pytest.mark.parametrize("name", ["..", ".", ".hidden", "-rf", "a/b", "a b", "x" * 101, ""])
def test_names_that_are_not_a_plain_folder_name_are_refused(raw_default_cfg, name):
    assert "name = " in _bad(raw_default_cfg, ("name",), name)


def test_plain_names_are_accepted(raw_default_cfg):
    for name in ("run-1.2_b", "A", "2026"):
        assert config.validate({**raw_default_cfg, "name": name})["name"] == name


def test_whole_numbers_written_as_floats_are_refused(raw_default_cfg):
    msg = _bad(raw_default_cfg, ("output", "frames_per_window"), 40.0)
    assert "output.frames_per_window = 40.0 must be a whole number" in msg


def _uniform(total_area_m2, **sections):
    raw = {"name": "u", "sweep": {"alpha": [1.5], "beta_m": [10], "pressure_Pa": [6000], "version": ["A"]},
           "fsd": {"kind": "uniform", "uniform_d0_m": 10.0, "total_area_m2": total_area_m2},
           "numerics": {"stiffness_number": 800}}
    raw.update(sections)
    return raw


@pytest.mark.parametrize("n_floes", [18, 19, 20])
def test_too_few_floes_for_the_rigid_top_are_refused(n_floes):
    """LAMMPS stops with 'One or zero atoms in rigid body' at 18-19 floes."""
    with pytest.raises(config.ConfigError) as exc:
        config.validate(_uniform(n_floes * 79.0))  # mean floe area of d in [8, 12] m: 79.6 m^2
    msg = str(exc.value)
    assert "in the rigid top (shear.top_fraction = 0.1)" in msg and "each needs at least 5" in msg
    assert "raise fsd.total_area_m2 to at least" in msg


def test_enough_floes_for_the_boundary_layers_are_accepted():
    cfg = config.validate(_uniform(60 * 79.6, reduce={"profile_bins": 6}))
    assert min(s.n_floes for s in preflight.assess(cfg).floe_sets) >= 50


def test_a_diameter_cap_below_d_min_is_refused(raw_default_cfg):
    msg = _bad(raw_default_cfg, ("fsd", "d_max_box_fraction"), 0.01)
    assert "fsd.d_max_box_fraction = 0.01 caps d_max at 4.339 m" in msg and "not above fsd.d_min_m = 6" in msg
    assert "raise it above 0.0138" in msg


def test_a_huge_skin_is_refused(raw_default_cfg):
    msg = _bad(raw_default_cfg, ("numerics", "skin_d_min"), 1000)
    assert "numerics.skin_d_min = 1000 is outside the allowed range (0, 2.0]" in msg and "overflow" in msg


def test_more_frames_than_the_window_has_steps_are_refused(raw_default_cfg):
    """frames_per_window 100000 would lengthen the 300 s window 6.7x (one frame per step) and write GB."""
    msg = _bad(raw_default_cfg, ("output", "frames_per_window"), 100000)
    assert "output.frames_per_window = 100000 puts outputs less than 10 time steps apart" in msg
    assert "(9.16e+04 steps): at most 9159" in msg


def test_too_many_mpi_ranks_are_refused(raw_default_cfg):
    msg = _bad(raw_default_cfg, ("run", "mpi_tasks"), 64)
    assert "run.mpi_tasks = 64 exceeds one rank per 10 floes of the smallest floe set (210 floes): at most 21" in msg


def test_a_run_of_too_many_time_steps_is_refused(raw_default_cfg):
    msg = _bad(raw_default_cfg, ("shear", "window_s"), 1e9)
    assert "more than 1e+10 (years of compute; shear.spinup_s = 100 s + shear.window_s = 1e+09 s, 12 theta" in msg


def test_a_floe_set_too_large_to_draw_is_refused(raw_default_cfg):
    msg = _bad(raw_default_cfg, ("fsd", "total_area_m2"), 1e12)
    assert "fsd.total_area_m2 = 1e+12 holds ~" in msg and "more than 1e+06" in msg


# --- configs that cannot give usable rows (cells too few floes high) -----------------------

def test_a_cell_two_floes_high_is_refused():
    """The published floe set alpha = 1, beta = 200 m alone: 89 floes, d_a = 494 m (exact,
    truncated distribution) in a sheared layer 1265 m high (2.6 floes): no usable row can come out."""
    raw = yaml.safe_load((REPO / "config" / "herman2022.yaml").read_text())
    raw["sweep"].update(alpha=[1.0], beta_m=[200])
    with pytest.raises(config.ConfigError) as exc:
        config.validate(raw)
    assert ("no floe set can give usable rows: floe set alpha = 1, beta = 200 m: the sheared layer is 1265 m high, "
            "2.56 floes of d_a = 494 m (89 floes); at least 3 are needed (reduce.min_floes_across)") in str(exc.value)


def test_a_sweep_with_some_usable_floe_sets_runs_and_names_the_others():
    """The published sweep keeps its 42 floe sets; the 4 whose sheared layer holds fewer than
    3 floes of d_a are named (their rows are flagged), the rest are usable."""
    a = preflight.assess(config.load(REPO / "config" / "herman2022.yaml"))
    assert len(a.floe_sets) == 42 and len(a.notes) == 4
    assert any(n.startswith("floe set alpha = 1, beta = 200 m: the sheared layer is 1265 m high, 2.56 floes")
               for n in a.notes)
    assert all(s.floes_across_layer >= s.min_floes_across for s in a.floe_sets if not s.unusable_reason)


def test_preflight_uses_the_floe_sets_the_jobs_draw(test_cfg):
    from floerheo import fsd

    (s,) = preflight.assess(test_cfg).floe_sets
    radii, summary = fsd.floe_set_radii(test_cfg, 1.5, 10.0)
    # d of the inertial number as the reduction takes it (reduce.inertial_length: truncated)
    assert (s.n_floes, s.r_min_m, s.d_a_m) == (summary.n_floes, radii.min(), summary.d_a_truncated_m)
    assert s.layer_height_m == pytest.approx(0.8 * (summary.total_area_m2 / 0.84) ** 0.5)


# --- files ----------------------------------------------------------------------------------

def test_files_that_are_no_config_are_refused(tmp_path):
    cases = {tmp_path / "missing.yaml": "no such configuration file", tmp_path: "not a file",
             tmp_path / "bad.yaml": "not valid YAML", tmp_path / "empty.yaml": "must be a mapping",
             tmp_path / "list.yaml": "must be a mapping", tmp_path / "braces.yaml": "'name' is a required property"}
    (tmp_path / "bad.yaml").write_text("name: [x\n")
    (tmp_path / "empty.yaml").write_text("")
    (tmp_path / "list.yaml").write_text("- 1\n")
    (tmp_path / "braces.yaml").write_text("{}\n")
    for path, expected in cases.items():
        with pytest.raises(config.ConfigError, match=expected):
            config.load(path)


def test_config_files_handed_to_the_workflow_are_checked(tmp_path):
    """The workflow merges --configfile files itself: an empty mapping must not run the default."""
    (tmp_path / "braces.yaml").write_text("{}\n")
    with pytest.raises(config.ConfigError, match="must be a non-empty mapping"):
        config.check_configfiles([REPO / "config" / "config.yaml", tmp_path / "braces.yaml"])
    config.check_configfiles([REPO / "config" / "config.yaml"])


# -- Helpers of the checks, in closed form --------------------------------------------------------

def test_field_names_and_allowed_ranges_in_words():
    assert config._field_name(("sweep", "alpha", 0)) == "sweep.alpha[0]"
    assert config._field_name(()) == "<config>"
    assert config._allowed({"enum": [1, "a"]}) == "one of 1, 'a'"
    assert config._allowed({"minimum": 0, "exclusiveMaximum": 1}) == "[0, 1)"
    assert config._allowed({"exclusiveMinimum": 0, "maximum": 2}) == "(0, 2]"
    assert config._allowed({"exclusiveMinimum": 0}) == "(0, inf)"
    assert config._allowed({"maximum": 5}) == "(-inf, 5]"
    assert config._allowed({"type": "number"}) == "type number"
    assert config._allowed({}) == "type any"


def test_theta_steps_and_run_groups():
    cfg = {"shear": {"theta_start_deg": 0.0, "theta_stop_deg": 10.0, "theta_step_deg": 2.5}}
    assert_allclose(config.theta_steps_deg(cfg), [0.0, 2.5, 5.0, 7.5, 10.0])  # stop inclusive
    cfg["shear"]["theta_stop_deg"] = 9.99
    assert_allclose(config.theta_steps_deg(cfg), [0.0, 2.5, 5.0, 7.5])
    g = config.RunGroup.from_wildcards("1.4", "20", "6000", "A")
    assert g == config.RunGroup(1.4, 20.0, 6000.0, "A")
    assert (g.path, g.floe_set) == ("alpha~1.4/beta~20/p~6000/version~A", "alpha~1.4/beta~20")
    sweep = {"sweep": {"alpha": [1.4, 2], "beta_m": [20], "pressure_Pa": [6000, 2000], "version": ["A", "B"]}}
    groups = config.run_groups(sweep)
    assert [(x.alpha, x.pressure_Pa, x.version) for x in groups[:3]] == [(1.4, 6000.0, "A"), (1.4, 6000.0, "B"),
                                                                        (1.4, 2000.0, "A")]
    assert len(groups) == 8 and all(isinstance(x.alpha, float) for x in groups)


def _floe_set(**kw):
    base = dict(alpha=1.4, beta_m=20.0, n_floes=100, r_min_m=1.0, d_max_m=20.0, d_a_m=10.0, box_side_m=100.0,
                layer_height_m=50.0, min_floes_across=5.0)
    return preflight.FloeSet(**{**base, **kw})


def test_floe_set_usability_in_words():
    s = _floe_set()
    assert s.label == "floe set alpha = 1.4, beta = 20 m" and s.floes_across_layer == 5.0
    assert s.unusable_reason == ""  # exactly the 5 floes across needed
    assert _floe_set(min_floes_across=6.0).unusable_reason == (
        "the sheared layer is 50 m high, 5 floes of d_a = 10 m (100 floes); at least 6 are needed "
        "(reduce.min_floes_across)")
    assert _floe_set(d_max_m=50.0).unusable_reason == (
        "its largest floe (d_max = 50 m) spans the whole sheared layer (50 m)")


def test_layer_height_and_boundary_floes():
    wall = {"shear_mode": "wall", "shear": {"frozen_fraction": 0.2, "top_fraction": 0.1},
            "fsd": {"total_area_m2": 1.0e5}}
    assert_allclose(preflight._layer_height_m(wall, 100.0), 70.0)
    assert preflight._layer_height_m({**wall, "shear_mode": "lees_edwards"}, 100.0) == 100.0
    assert preflight._boundary_problems(wall, _floe_set(n_floes=50)) == []  # 5 floes in the top: enough
    assert preflight._boundary_problems({**wall, "shear_mode": "lees_edwards"}, _floe_set(n_floes=10)) == []
    assert preflight._boundary_problems(wall, _floe_set(n_floes=40)) == [
        "floe set alpha = 1.4, beta = 20 m: 40 floes leave ~4.0 in the rigid top (shear.top_fraction = 0.1) and "
        "~8.0 in the frozen bottom (shear.frozen_fraction = 0.2); each needs at least 5: raise fsd.total_area_m2 "
        "to at least ~1.25e+05 m^2 (~50 floes)"]


def test_cross_checks_on_their_edges(raw_default_cfg):
    base = config.validate(copy.deepcopy(raw_default_cfg))

    def problems(changes):
        cfg = copy.deepcopy(base)
        for (section, key), value in changes.items():
            cfg[section][key] = value
        return config._cross_checks(cfg)

    assert problems({("shear", "theta_stop_deg"): base["shear"]["theta_start_deg"]}) == []  # one theta step
    c0 = base["preparation"]["concentration_initial"]
    assert problems({("preparation", "concentration_final"): c0}) == []  # no compression
    assert problems({("shear", "frozen_fraction"): 0.4, ("shear", "top_fraction"): 0.4}) == [
        "shear.frozen_fraction + shear.top_fraction must be < 0.8 so a sheared region remains"]  # 0.8 exactly
    d_min = base["fsd"]["d_min_m"]
    assert problems({("fsd", "d_max_m"): d_min}) == [f"fsd.d_max_m = {d_min} must be > fsd.d_min_m = {d_min}"]


def test_messages_name_keys_patterns_and_types(raw_default_cfg):
    cfg = copy.deepcopy(raw_default_cfg)
    cfg["shear"]["theta_max"] = 1
    cfg["shear"]["theta_min"] = 2
    with pytest.raises(config.ConfigError) as err:
        config.validate(cfg)
    assert "shear: unknown key(s) theta_max, theta_min; allowed keys: frozen_fraction, " in str(err.value)
    cfg = {**copy.deepcopy(raw_default_cfg), "name": "a b"}
    with pytest.raises(config.ConfigError, match="name = 'a b': results go to results/<name>/: a plain folder name"):
        config.validate(cfg)
    with pytest.raises(config.ConfigError) as err:
        config.validate({**copy.deepcopy(raw_default_cfg), "name": 1.5})
    assert "name = 1.5: 1.5 is not of type 'string'" in str(err.value) and "whole number" not in str(err.value)


def test_whole_message_of_a_refused_config(raw_default_cfg):
    cfg = copy.deepcopy(raw_default_cfg)
    cfg["sweep"]["version"] = ["A", "B"]
    cfg.setdefault("ocean", {})["drag_coefficient"] = 0
    cfg["fsd"]["d_max_m"] = cfg["fsd"]["d_min_m"]
    with pytest.raises(config.ConfigError) as err:
        config.validate(cfg)
    d = cfg["fsd"]["d_min_m"]
    assert str(err.value).startswith(
        f"invalid configuration:\n  fsd.d_max_m = {d} must be > fsd.d_min_m = {d}\n  ocean.drag_coefficient = 0 makes "
        "version B a copy of version A (duplicate rows): give a drag coefficient above 0 or drop B from sweep.version")
    with pytest.raises(config.ConfigError, match=r"^configuration must be a mapping of keys, got list \[1\]$"):
        config.validate([1])
    steps = {"shear": {"theta_start_deg": 5.0, "theta_stop_deg": 10.0, "theta_step_deg": 2.5}}
    assert_allclose(config.theta_steps_deg(steps), [5.0, 7.5, 10.0])


def test_cost_of_a_wall_run_in_closed_form(raw_default_cfg):
    """Steps: 12 theta steps of ceil(spin-up / dt) + window / dt; preparation: ceil(compress / dt')
    + 2 relax_max_chunks ceil(chunk / dt') at the sweep's smallest pressure; disk as floerheo.disk
    predicts it for the run's windows (tests/test_disk.py)."""
    cfg = config.validate(copy.deepcopy(raw_default_cfg))
    s = _floe_set(n_floes=1000, r_min_m=1.0)
    problems = []
    run = preflight._run_problems(cfg, s, 6000.0, problems)
    dt = contact.time_step_s(cfg, 1.0, 6000.0)
    assert problems == [] and run.dt_s == dt
    assert run.shear_steps == 12 * (np.ceil(100.0 / dt) + 300.0 / dt)
    dt_p = contact.time_step_s(cfg, 1.0)
    # two relaxation phases of up to 50 chunks: frictionless (compression_friction 0), then floe.friction
    assert run.prepare_steps == np.ceil(100 / dt_p) + 2 * 50 * np.ceil(20.0 / dt_p)
    assert run.disk == disk.run_bytes(cfg, 1000, [(np.ceil(100.0 / dt), 300.0 / dt)] * 12)
    assert run.output_bytes == sum(run.disk.values())


def test_refused_runs_say_why(raw_default_cfg):
    cfg = copy.deepcopy(config.validate(copy.deepcopy(raw_default_cfg)))
    cfg["shear"]["window_s"] = 1.0e9
    cfg["preparation"]["compress_time_s"] = 1.0e9
    cfg["output"]["frames_per_window"] = 1.0e7
    cfg["ocean"]["drag_coefficient"] = 1.0e3
    problems = []
    preflight._run_problems(cfg, _floe_set(n_floes=1000, r_min_m=1.0), 6000.0, problems)
    checks = [c for c, _ in problems]
    assert checks == ["shear steps", "prepare steps", "output bytes", "drag"]
    msg = dict(problems)
    label = "floe set alpha = 1.4, beta = 20 m"
    assert msg["shear steps"].startswith(f"shear run of {label}, p = 6000 Pa: ~")
    assert "more than 1e+10 (years of compute; shear.spinup_s = 100 s + shear.window_s = 1e+09 s, 12 theta steps): " \
           "shorten the spin-up and window or soften the contact (numerics.stiffness_number)" in msg["shear steps"]
    assert msg["prepare steps"].startswith(f"preparation of {label}: up to ~")
    assert msg["prepare steps"].endswith("(preparation.compress_time_s + 100 chunks of relax_chunk_s: relax_max_chunks per relaxation phase), more "
                                         "than 1e+10: shorten them")
    written = disk.run_bytes(cfg, 1000, preflight._windows(cfg, _floe_set(n_floes=1000, r_min_m=1.0), 6000.0,
                                                          contact.time_step_s(cfg, 1.0, 6000.0)))
    assert msg["output bytes"] == (f"shear run of {label}, p = 6000 Pa: ~{sum(written.values()) / 1e9:.3g} GB of "
                                   "outputs, more than 100 GB: lower output.frames_per_window")
    assert msg["drag"].startswith(f"version B at {label}, p = 6000 Pa: the ocean drag relaxes a floe's velocity in ")
    assert msg["drag"].endswith("(unstable): lower ocean.drag_coefficient, ocean.density_kg_m3 or ocean.velocity_m_s")
    assert "under 10 time steps of" in msg["drag"]
    # The frames, samples and log lines of a window: at least 10 steps apart.
    out = preflight._output_problem("output.frames_per_window", 11, 100.0, "a window")
    assert out == [("output.frames_per_window", "output.frames_per_window = 11 puts outputs less than 10 time steps "
                    "apart in a window (100 steps): at most 10 (the deck would lengthen the window to fit and write "
                    "a frame or sample every few steps)")]
    assert preflight._output_problem("output.frames_per_window", 10, 100.0, "a window") == []


def test_time_step_in_words(raw_default_cfg):
    cfg = config.validate(copy.deepcopy(raw_default_cfg))
    s = _floe_set(r_min_m=1.0)
    dt = contact.time_step_s(cfg, 1.0, 6000.0)
    words = preflight._time_step_words(cfg, s, 6000.0, dt)
    m = float(contact.disc_mass_kg(1.0, cfg))
    assert words == (f"dt = 0.02 t_c = {dt:.3g} s for floes of r = 1 m (mass {m:.3g} kg from floe.density_kg_m3, "
                     f"floe.thickness_m) and k_n = {contact.normal_stiffness_N_m(cfg, 6000.0):.3g} N/m "
                     "(numerics.stiffness_number x p h)")
    cfg["numerics"]["stiffness_number"] = None
    assert preflight._time_step_words(cfg, s, 6000.0, dt).endswith(
        "(numerics.stiffness_scale x floe.youngs_modulus_Pa x h)")


def test_steps_of_a_lees_edwards_run_in_closed_form():
    """Per target I: gamma_dot = I sqrt(p / rho) / d_a; ceil(spin-up / dt) + window strain /
    gamma_dot / dt steps, the spin-up being spin-up strain / gamma_dot and at least
    spinup_feedback_times loop times tau_p = pressure_time_inertial d_a sqrt(rho / p); no floe frames."""
    cfg = config.load(REPO / ".test" / "lees_edwards.yaml")
    s = _floe_set(d_a_m=2.0)
    le = cfg["lees_edwards"]
    rho = cfg["floe"]["density_kg_m3"]
    rates = [I * np.sqrt(6000.0 / rho) / 2.0 for I in le["inertial_numbers"]]
    tau_p = le["pressure_time_inertial"] * 2.0 * np.sqrt(rho / 6000.0)
    problems = []
    total, frames, length = preflight._shear_steps(cfg, s, 6000.0, 1e-4, problems)
    assert_allclose(total, sum(np.ceil(max(le["spinup_strain"] / g, le["spinup_feedback_times"] * tau_p) / 1e-4)
                               + max(le["window_strain"] / g, le["window_feedback_times"] * tau_p) / 1e-4
                               for g in rates))
    # The floor binds at the highest rate of the test config, so the check can tell it is there.
    assert le["spinup_feedback_times"] * tau_p > le["spinup_strain"] / max(rates)
    assert le["window_feedback_times"] * tau_p > le["window_strain"] / max(rates)
    assert frames == 0.0 and problems == []
    assert length.startswith("lees_edwards.spinup_strain = 1 (at least spinup_feedback_times = 3 x tau_p = ")
    assert "lees_edwards.pressure_time_inertial" in length and length.endswith(
        f"window_strain = 1 (at least window_feedback_times = {le['window_feedback_times']:g} x tau_p) at each of "
        "lees_edwards.inertial_numbers")
    # A time step so long that the shortest window holds under 10 steps per sample and log line.
    preflight._shear_steps(cfg, s, 6000.0, 1.0, problems)
    assert [c for c, _ in problems] == ["output.timeseries_per_window", "output.thermo_per_step"]
    where = f"the shortest window (floe set alpha = 1.4, beta = 20 m, p = 6000 Pa, dt = "
    assert all(where in m for _, m in problems)
    assert "k_n = " in problems[0][1] and f"{contact.normal_stiffness_N_m(cfg, 6000.0):.3g} N/m" in problems[0][1]


def test_log_lines_of_a_wall_run_at_least_10_steps_apart(raw_default_cfg):
    cfg = copy.deepcopy(config.validate(copy.deepcopy(raw_default_cfg)))
    cfg["output"]["thermo_per_step"] = 10**9
    problems = []
    preflight._shear_steps(cfg, _floe_set(r_min_m=1.0), 6000.0, 0.01, problems)
    assert [c for c, _ in problems] == ["output.thermo_per_step"]
    assert "in a theta step (floe set alpha = 1.4, beta = 20 m, p = 6000 Pa, dt = " in problems[0][1]


# -- YAML the loader refuses, and messages that carry the schema's own words -------------------

def test_a_self_referencing_alias_is_refused_as_yaml(tmp_path):
    """An anchor inside its own value has no end: refused with the line, not a RecursionError."""
    for text in ("a: &x\n  b: *x\n", "a: &x [1, *x]\n"):
        with pytest.raises(config.ConfigError, match=r"^not valid YAML:\n.*recursive.*\n.*line 1"):
            config.parse_yaml(text)
    path = tmp_path / "loop.yaml"
    path.write_text((REPO / "config" / "config.yaml").read_text() + "extra: &x\n  b: *x\n")
    with pytest.raises(config.ConfigError, match=rf"^{path}: not valid YAML"):
        config.load(path)
    # Anchors and aliases that do end load as copies.
    assert config.parse_yaml("a: &x {b: 1}\nc: *x\n") == {"a": {"b": 1}, "c": {"b": 1}}


def test_a_key_that_is_a_list_or_mapping_is_refused_as_yaml():
    for text in ("[1, 2]: x\n", "? {a: 1}\n: x\n"):
        with pytest.raises(config.ConfigError, match=r"^not valid YAML:\n(.|\n)*found unhashable key"):
            config.parse_yaml(text)


def test_an_unreadable_file_is_named(tmp_path):
    path = tmp_path / "latin1.yaml"
    path.write_bytes("name: caf\u00e9\n".encode("latin-1"))  # not UTF-8
    with pytest.raises(config.ConfigError, match=rf"^{path}: cannot be read \(.*codec can't decode"):
        config.load(path)


def test_a_value_of_no_allowed_form_is_named_with_the_forms(raw_default_cfg):
    forms = config.load_schema()["properties"]["shear_mode"]["description"]
    for value in (5, "both", ["wall", 3]):
        lines = [line.strip() for line in _bad(raw_default_cfg, ("shear_mode",), value).splitlines()]
        assert f"shear_mode = {value!r} takes none of the allowed forms: {forms}" in lines


def test_every_repeated_value_is_named(raw_default_cfg):
    msg = _bad(raw_default_cfg, ("sweep", "alpha"), [1.2, 1.8, 1.2, 1.5, 1.8])
    (named,) = re.findall(r"sweep\.alpha = \[[^]]*\] repeats (.*?): every value", msg)
    assert named.split(", ") == ["1.2", "1.8"]


def test_the_schema_words_every_message_reads():
    """What the messages take from the schema is there: every object lists its properties
    (unknown-key messages and default filling read them), every oneOf and pattern node has a
    description (the allowed forms in words)."""
    def nodes(node):
        if isinstance(node, dict):
            yield node
            for value in node.values():
                yield from nodes(value)
        elif isinstance(node, list):
            for value in node:
                yield from nodes(value)

    for node in nodes(config.load_schema()):
        if node.get("type") == "object" or "additionalProperties" in node:
            assert "properties" in node, node
        if "oneOf" in node or "pattern" in node:
            assert node.get("description"), node


def test_shear_modes_and_the_view_of_one_mode(raw_default_cfg):
    assert config.shear_modes({"shear_mode": "wall"}) == ["wall"]
    assert config.shear_modes({"shear_mode": ["wall", "lees_edwards"]}) == ["wall", "lees_edwards"]
    cfg = config.validate(copy.deepcopy(raw_default_cfg))
    view = config.for_mode(cfg, "lees_edwards")
    assert view == {**cfg, "shear_mode": "lees_edwards"} and cfg["shear_mode"] == ["wall", "lees_edwards"]
    wall = config.for_mode(cfg, "wall")
    with pytest.raises(ValueError, match=r"^shear_mode 'lees_edwards' is not run by this config \('wall'\)$"):
        config.for_mode(wall, "lees_edwards")


def test_law_shear_mode_must_be_a_mode_the_config_runs(raw_default_cfg):
    raw = copy.deepcopy(raw_default_cfg)
    raw["shear_mode"] = "wall"
    raw.setdefault("fit", {})["law_shear_mode"] = "lees_edwards"
    with pytest.raises(config.ConfigError, match="fit.law_shear_mode = 'lees_edwards' names a shear mode this "
                                                 "config does not run"):
        config.validate(raw)
    raw["fit"]["law_shear_mode"] = "both"
    with pytest.raises(config.ConfigError, match="fit.law_shear_mode = 'both' is outside the allowed range one of "
                                                 "'auto', 'lees_edwards', 'wall', 'pooled'"):
        config.validate(raw)
    assert config.validate(raw_default_cfg)["fit"]["law_shear_mode"] == "auto"
    assert config.validate(raw_default_cfg)["fit"]["floe_set_offsets"] is True


def test_the_law_shear_modes_of_the_schema_are_the_fit_modules():
    assert tuple(config.load_schema()["properties"]["fit"]["properties"]["law_shear_mode"]["enum"]) == \
        fit.LAW_SHEAR_MODES
