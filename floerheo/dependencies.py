"""What the result of each workflow stage depends on: the config knobs it reads, the
floerheo modules it runs and the LAMMPS decks (and plugin) it uses.

The Snakemake rules declare the first as ``params`` and the others as inputs, so a
stage reruns when one of them changes, and only then (README, "When a stage reruns").
The stage functions receive only their part of the config (``stage_config``): a knob
a stage reads but does not declare is a KeyError in the tests, never a silent miss.
"""

from __future__ import annotations

import ast
import re
from pathlib import Path

from . import plugins, shear_modes
from .lammps_run import INPUTS_DIR

PACKAGE_DIR = Path(__file__).resolve().parent

# Config knobs per stage: a whole section ("floe") or one key ("fsd.seed"). Sections are
# whole where the stage's code reads most of them; the shear mode adds its own knobs to
# shear and reduce (shear_modes.ShearMode.config_keys). Left out on purpose: name and
# description (the results folder), run.mpi_tasks (how many ranks, not what is computed)
# and fidelity (its knobs are filled in by validation and appear as themselves).
STAGE_CONFIG = {
    "floes": ("fsd", "preparation.concentration_initial", "preparation.concentration_final"),
    # The pack is relaxed against the sweep's smallest pressure (and with the contact
    # stiffness at that pressure): that pressure is a knob of prepare, the others are not.
    "prepare": ("floe", "numerics", "preparation", "sweep.pressure_Pa:min"),
    "shear": ("floe", "numerics", "ocean", "shear_mode"),
    # ocean: version B's drag enters the momentum balance of the steady-state test.
    "reduce": ("floe", "numerics", "ocean", "reduce", "shear_mode", "fsd.seed"),
    "collect": (),
    "fit": ("fit",),
    "figures": (),
    "provenance": ("*",),  # the whole validated config, which the record holds
}

# floerheo modules whose code a stage runs, besides stages.py (the stage functions);
# each brings the modules it imports. The shear mode adds its run or reduce modules.
STAGE_MODULES = {
    "floes": ("prepare",),
    "prepare": ("prepare",),
    "shear": ("shear_modes",),
    "reduce": ("shear_modes",),
    "collect": ("lammps_run",),
    "fit": ("fit",),
    "figures": ("figures", "results"),
    "provenance": ("provenance",),
}


def _mode_config_keys(cfg: dict, stage: str) -> tuple[str, ...]:
    return shear_modes.of(cfg).config_keys if stage in ("shear", "reduce") else ()


def _sorted(value):
    """Nested dicts with sorted keys: the params a rule declares compare by their text."""
    if isinstance(value, dict):
        return {k: _sorted(value[k]) for k in sorted(value)}
    return value


def stage_config(cfg: dict, stage: str) -> dict:
    """The part of a validated config that ``stage`` reads, keys sorted."""
    if STAGE_CONFIG[stage] == ("*",):
        return _sorted(cfg)
    out: dict = {}
    for key in STAGE_CONFIG[stage] + _mode_config_keys(cfg, stage):
        path, _, reduction = key.partition(":")
        section, _, name = path.partition(".")
        if not name:
            out[section] = cfg[section]
            continue
        value = cfg[section][name]
        out.setdefault(section, {})[name] = [min(value)] if reduction == "min" else value
    return _sorted(out)


def _imports(module: str) -> set[str]:
    """floerheo modules imported by ``module`` (relative or absolute imports)."""
    tree = ast.parse((PACKAGE_DIR / f"{module}.py").read_text())
    found = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.ImportFrom) and (node.level == 1 or (node.module or "").startswith("floerheo")):
            base = (node.module or "").removeprefix("floerheo").lstrip(".")
            found |= {base} if base else {alias.name for alias in node.names}
        elif isinstance(node, ast.Import):
            found |= {a.name.split(".")[1] for a in node.names if a.name.startswith("floerheo.")}
    return {m.split(".")[0] for m in found if (PACKAGE_DIR / f"{m.split('.')[0]}.py").exists()}


def module_closure(modules, exclude=()) -> list[str]:
    """``modules`` and every floerheo module they import, directly or not, except ``exclude``."""
    seen, todo = set(), list(modules)
    while todo:
        module = todo.pop()
        if module not in seen:
            seen.add(module)
            todo += sorted(_imports(module) - seen - set(exclude))
    return sorted(seen)


def deck_files(deck: Path) -> list[Path]:
    """A deck and the deck files it names as ``${inputs}/...lmp`` (includes, also as a command of
    an ``if``, and the file the mpi4py driver runs next)."""
    files, todo = [], [deck]
    while todo:
        path = todo.pop()
        if path in files:
            continue
        files.append(path)
        # Every deck file named from ${inputs}: includes, and files a driver runs next (driver_continue).
        todo += [INPUTS_DIR / m for m in re.findall(r'\$\{inputs\}/([^\s"\']+\.lmp)', path.read_text())]
    return sorted(files)


def code_files(cfg: dict, stage: str) -> list[str]:
    """Absolute paths of the code, decks and plugin the result of ``stage`` depends on
    (for shear and reduce, ``cfg`` is one shear mode's view, config.for_mode)."""
    mode = shear_modes.of(cfg) if stage in ("shear", "reduce") else None
    own = {"shear": mode.run_modules, "reduce": mode.reduce_modules}.get(stage, ()) if mode else ()
    # shear_modes imports the run and reduce modules of both modes; a stage depends on
    # those of its own mode and side only.
    others = {m for md in shear_modes.MODES.values() for m in md.run_modules + md.reduce_modules} - set(own)
    closure = module_closure(set(STAGE_MODULES[stage]) | set(own), exclude=others)
    files = [PACKAGE_DIR / f"{m}.py" for m in sorted(set(closure) | {"stages"})]
    if stage == "prepare":
        files += deck_files(INPUTS_DIR / "prepare.lmp")
    elif stage == "shear":
        # The drag fix (version B) is the plugin's; preparation does not use it.
        files += deck_files(mode.deck_path) + [Path(plugins.PLUGIN_DIR) / "floerheoplugin.so"]
    return [str(f) for f in files]
