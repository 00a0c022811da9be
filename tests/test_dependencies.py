"""What each workflow stage depends on: its config knobs, its code, its decks."""

from pathlib import Path

from floerheo import config, dependencies
from floerheo.lammps_run import INPUTS_DIR

from .conftest import REPO


def _names(files):
    return {Path(f).name for f in files}


def test_prepare_sees_the_smallest_pressure_only(test_cfg):
    cfg = config.validate({**test_cfg, "sweep": {**test_cfg["sweep"], "pressure_Pa": [9000, 3000, 6000]}})
    part = dependencies.stage_config(cfg, "prepare")
    assert part["sweep"] == {"pressure_Pa": [3000]}
    assert set(part) == {"floe", "numerics", "preparation", "sweep"}


def test_stage_config_is_the_stage_part_only_with_sorted_keys(test_cfg):
    shear = dependencies.stage_config(test_cfg, "shear")
    assert set(shear) == {"floe", "numerics", "ocean", "output", "reduce", "shear", "shear_mode", "stats"}
    assert shear["reduce"] == {"profile_bins": test_cfg["reduce"]["profile_bins"]}  # the in-situ bins
    assert list(shear) == sorted(shear) and list(shear["shear"]) == sorted(shear["shear"])
    reduce = dependencies.stage_config(test_cfg, "reduce")
    assert reduce["fsd"] == {"seed": test_cfg["fsd"]["seed"]} and "sweep" not in reduce
    assert dependencies.stage_config(test_cfg, "fit") == {"fit": test_cfg["fit"]}
    assert dependencies.stage_config(test_cfg, "provenance") == dependencies.stage_config(
        dict(reversed(list(test_cfg.items()))), "provenance")  # the order of the config file does not count


def test_a_lees_edwards_run_depends_on_its_knobs_not_the_wall_ones():
    cfg = config.load(REPO / ".test" / "lees_edwards.yaml")
    part = dependencies.stage_config(cfg, "shear")
    assert "lees_edwards" in part and "shear" not in part
    files = _names(dependencies.code_files(cfg, "shear"))
    assert {"lees_edwards.py", "shear_lees_edwards.lmp"} <= files
    assert not {"shear.py", "reduce.py", "shear_wall.lmp"} & files


def test_wall_code_of_each_stage(test_cfg):
    shear = _names(dependencies.code_files(test_cfg, "shear"))
    # The deck, every include it reads, the plugin (version B's drag) and the run's modules.
    assert {"shear_wall.lmp", "floe_contact.lmp", "timestep.lmp", "floerheoplugin.so", "shear.py", "contact.py",
            "lammps_run.py", "stages.py", "shear_modes.py"} <= shear
    assert not {"reduce.py", "dumps.py", "lees_edwards.py", "fit.py", "figures.py"} & shear  # reduction, fits
    reduce = _names(dependencies.code_files(test_cfg, "reduce"))
    assert {"reduce.py", "dumps.py", "stress.py", "blocking.py"} <= reduce
    assert "shear.py" not in reduce and not any(name.endswith(".lmp") for name in reduce)
    prepare = _names(dependencies.code_files(test_cfg, "prepare"))
    assert {"prepare.lmp", "neighbors.lmp", "prepare.py", "packing.py"} <= prepare
    assert "floerheoplugin.so" not in prepare and "shear_wall.lmp" not in prepare
    assert _names(dependencies.code_files(test_cfg, "fit")) >= {"fit.py", "stages.py"}


def test_deck_includes_are_followed():
    files = dependencies.deck_files(INPUTS_DIR / "prepare.lmp")
    text = (INPUTS_DIR / "prepare.lmp").read_text()
    includes = {f.name for f in files} - {"prepare.lmp"}
    assert includes and all(f"include ${{inputs}}/include/{name}" in text for name in includes)


def test_module_closure_follows_imports():
    closure = dependencies.module_closure(["prepare"])
    # prepare imports contact, fsd, lammps_data, packing and lammps_run.
    assert {"prepare", "contact", "fsd", "lammps_data", "packing", "lammps_run"} <= set(closure)
    assert "reduce" not in closure and "stages" not in closure
    assert "contact" not in dependencies.module_closure(["prepare"], exclude=["contact"])
