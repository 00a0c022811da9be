"""Load and validate a workflow configuration; enumerate its run groups.

Every field is checked before any floe is generated, in this order: YAML syntax and
duplicate keys (:func:`read_yaml`), non-finite numbers anywhere, the JSON schema
``schemas/config.schema.json`` (defaults are filled in from it), repeated sweep values,
cross-field rules, the contact limits (``contact.preflight_problems``) and the
pre-flight estimates from the floe sets themselves (``preflight.assess``). Errors name
the field, the value and the allowed range or what to change.
"""

from __future__ import annotations

import copy
import itertools
import json
import math
from dataclasses import dataclass
from pathlib import Path

import jsonschema
import numpy as np
import yaml

from . import contact, fidelity, lees_edwards, preflight  # lees_edwards: used at call time only

SCHEMA_PATH = Path(__file__).resolve().parent / "schemas" / "config.schema.json"


class ConfigError(ValueError):
    """A configuration that must not run; the message lists every problem."""


def load_schema() -> dict:
    return json.loads(SCHEMA_PATH.read_text())


# JSON Schema counts 40.0 as an integer; a float reaching the decks or a seed is refused instead.
_Validator = jsonschema.validators.extend(
    jsonschema.Draft202012Validator,
    type_checker=jsonschema.Draft202012Validator.TYPE_CHECKER.redefine(
        "integer", lambda _, value: isinstance(value, int) and not isinstance(value, bool)))


class _UniqueKeyLoader(yaml.SafeLoader):
    """PyYAML's safe loader, refusing a key given twice in one mapping (safe_load keeps the last)."""

    def construct_mapping(self, node, deep=False):
        # Always deep: a self-referencing alias (a: &x {b: *x}) is then refused as YAML
        # (ConstructorError) instead of giving a mapping with no end. ``deep`` is unused.
        seen = {}
        for key_node, _ in node.value:
            key = self.construct_object(key_node, deep=True)
            try:
                first = seen.setdefault(key, key_node)
            except TypeError:  # an unhashable key: the base class reports it
                break
            if first is not key_node:
                raise ConfigError(f"key {key!r} given twice in one mapping (lines {first.start_mark.line + 1} and "
                                  f"{key_node.start_mark.line + 1}): remove one")
        return super().construct_mapping(node, deep=True)


def parse_yaml(stream):
    """The YAML document in a string or open file (ConfigError for a YAML error or a repeated key)."""
    try:
        return yaml.load(stream, Loader=_UniqueKeyLoader)
    except yaml.YAMLError as exc:
        raise ConfigError(f"not valid YAML:\n{exc}") from None


def read_yaml(path: str | Path):
    """The YAML document in ``path``, or ConfigError for a missing file, a folder, a YAML error
    or a key given twice."""
    path = Path(path)
    if not path.exists():
        raise ConfigError(f"{path}: no such configuration file")
    if not path.is_file():
        raise ConfigError(f"{path}: not a file (give a YAML configuration file)")
    try:
        with open(path) as fh:
            return parse_yaml(fh)
    except (OSError, UnicodeDecodeError) as exc:
        raise ConfigError(f"{path}: cannot be read ({exc})") from None
    except ConfigError as exc:
        raise ConfigError(f"{path}: {exc}") from None


def check_configfiles(paths) -> None:
    """Read each config file as :func:`load` does (YAML errors, duplicate keys, a file that is
    not a mapping): a workflow engine merging the files itself would let such files through."""
    for path in paths:
        raw = read_yaml(path)
        if not isinstance(raw, dict) or not raw:
            raise ConfigError(f"{path}: a configuration must be a non-empty mapping of keys, got {raw!r}")


def _field_name(path) -> str:
    name = ""
    for part in path:
        name += f"[{part}]" if isinstance(part, int) else (f".{part}" if name else str(part))
    return name or "<config>"


def _allowed(schema: dict) -> str:
    """The allowed range of a schema node, in words."""
    if "enum" in schema:
        return "one of " + ", ".join(repr(v) for v in schema["enum"])
    lo = ("(", schema["exclusiveMinimum"]) if "exclusiveMinimum" in schema else (
        ("[", schema["minimum"]) if "minimum" in schema else ("(", "-inf"))
    hi = (")", schema["exclusiveMaximum"]) if "exclusiveMaximum" in schema else (
        ("]", schema["maximum"]) if "maximum" in schema else (")", "inf"))
    if lo[1] == "-inf" and hi[1] == "inf":
        return f"type {schema.get('type', 'any')}"
    return f"{lo[0]}{lo[1]}, {hi[1]}{hi[0]}"


def _describe(error: jsonschema.ValidationError) -> str:
    field = _field_name(error.absolute_path)
    if error.validator == "additionalProperties":
        allowed = sorted(error.schema.get("properties", {}))
        extra = sorted(set(error.instance) - set(allowed))
        return f"{field}: unknown key(s) {', '.join(extra)}; allowed keys: {', '.join(allowed)}"
    if error.validator == "required":
        return f"{field}: {error.message}"
    if error.validator in ("minimum", "maximum", "exclusiveMinimum", "exclusiveMaximum", "enum"):
        why = f" ({error.schema['limit']})" if "limit" in error.schema else ""
        return f"{field} = {error.instance!r} is outside the allowed range {_allowed(error.schema)}{why}"
    if error.validator == "oneOf":
        return f"{field} = {error.instance!r} takes none of the allowed forms: {error.schema.get('description', '')}"
    if error.validator == "pattern":
        return f"{field} = {error.instance!r}: {error.schema.get('description', error.message)}"
    if error.validator == "type" and error.validator_value == "integer" and isinstance(error.instance, float):
        return f"{field} = {error.instance!r} must be a whole number (written without a decimal point)"
    return f"{field} = {error.instance!r}: {error.message}"


def _non_finite(node, path=()) -> list[str]:
    """NaN and +-inf anywhere (JSON Schema range checks are false for NaN, so they pass)."""
    if isinstance(node, float) and not math.isfinite(node):
        return [f"{_field_name(path)} = {node!r}: numbers must be finite"]
    if isinstance(node, dict):
        return [msg for key, value in node.items() for msg in _non_finite(value, (*path, key))]
    if isinstance(node, list):
        return [msg for k, value in enumerate(node) for msg in _non_finite(value, (*path, k))]
    return []


# Lists whose values each make a run group, a folder (named with :g) or a row.
_UNIQUE_LISTS = [("sweep", "alpha"), ("sweep", "beta_m"), ("sweep", "pressure_Pa"), ("sweep", "version"),
                 ("lees_edwards", "inertial_numbers")]


def _repeated_values(cfg: dict) -> list[str]:
    problems = []
    for section, key in _UNIQUE_LISTS:
        values = cfg[section][key]
        names = [f"{v:g}" if isinstance(v, (int, float)) else str(v) for v in values]
        repeated = sorted({n for n in names if names.count(n) > 1})
        if repeated:
            problems.append(f"{section}.{key} = {values!r} repeats {', '.join(repeated)}: every value makes its own "
                            f"runs and rows, so a repeat duplicates rows (fake precision); give each value once "
                            f"(values equal to 6 significant digits share a results folder)")
    return problems


def _fill_defaults(instance: dict, schema: dict) -> None:
    for key, sub in schema.get("properties", {}).items():
        if key not in instance and "default" in sub:
            instance[key] = copy.deepcopy(sub["default"])
        if isinstance(instance.get(key), dict) and sub.get("type") == "object":
            _fill_defaults(instance[key], sub)


def _cross_checks(cfg: dict) -> list[str]:
    problems = []
    sh, prep, fsd = cfg["shear"], cfg["preparation"], cfg["fsd"]
    if sh["theta_stop_deg"] < sh["theta_start_deg"]:
        problems.append(f"shear.theta_stop_deg = {sh['theta_stop_deg']} must be >= "
                        f"shear.theta_start_deg = {sh['theta_start_deg']}")
    if prep["concentration_final"] < prep["concentration_initial"]:
        problems.append(f"preparation.concentration_final = {prep['concentration_final']} must be >= "
                        f"preparation.concentration_initial = {prep['concentration_initial']} (the pack is compressed)")
    if sh["frozen_fraction"] + sh["top_fraction"] >= 0.8:
        problems.append("shear.frozen_fraction + shear.top_fraction must be < 0.8 so a sheared region remains")
    if fsd["d_max_m"] is not None and fsd["d_max_m"] <= fsd["d_min_m"]:
        problems.append(f"fsd.d_max_m = {fsd['d_max_m']} must be > fsd.d_min_m = {fsd['d_min_m']}")
    if "B" in cfg["sweep"]["version"] and cfg["ocean"]["drag_coefficient"] == 0:
        problems.append("ocean.drag_coefficient = 0 makes version B a copy of version A (duplicate rows): "
                        "give a drag coefficient above 0 or drop B from sweep.version")
    st = cfg["stats"]
    if st["mu_se_target"] is not None and cfg["run"]["driver"] != "mpi4py" and "wall" in shear_modes(cfg):
        problems.append(f"stats.mu_se_target = {st['mu_se_target']:g} (statistics-driven windows) needs "
                        f"run.driver: mpi4py (it decides inside LAMMPS's run), not {cfg['run']['driver']!r}")
    if st["min_frames"] > cfg["output"]["frames_per_window"]:
        problems.append(f"stats.min_frames = {st['min_frames']} must be <= output.frames_per_window = "
                        f"{cfg['output']['frames_per_window']} (the frames of the longest window)")
    if st["window_strain_min"] > st["window_strain_max"]:
        problems.append(f"stats.window_strain_min = {st['window_strain_min']:g} must be <= "
                        f"stats.window_strain_max = {st['window_strain_max']:g}")
    law_mode = cfg["fit"]["law_shear_mode"]
    if law_mode in ("lees_edwards", "wall") and law_mode not in shear_modes(cfg):
        problems.append(f"fit.law_shear_mode = {law_mode!r} names a shear mode this config does not run "
                        f"(shear_mode = {cfg['shear_mode']!r}): give one of its modes, 'auto' or 'pooled'")
    return problems


def validate(raw: dict) -> dict:
    """Return a validated copy of ``raw`` with defaults filled in, or raise ConfigError."""
    if not isinstance(raw, dict):
        raise ConfigError(f"configuration must be a mapping of keys, got {type(raw).__name__} {raw!r}")
    schema = load_schema()
    cfg = fidelity.apply(raw)
    _fill_defaults(cfg, schema)
    errors = sorted(_Validator(schema).iter_errors(cfg), key=lambda e: list(map(str, e.absolute_path)))
    problems = _non_finite(raw) + [_describe(e) for e in errors]
    if not problems:
        problems = _repeated_values(cfg) + _cross_checks(cfg)
    views = [] if problems else [for_mode(cfg, mode) for mode in shear_modes(cfg)]
    if not problems:
        problems = contact.preflight_problems(cfg) + [p for v in views for p in lees_edwards.preflight_problems(v)]
    if not problems:
        problems = list(dict.fromkeys(p for v in views for p in preflight.assess(v).problems))
    if problems:
        raise ConfigError("invalid configuration:\n  " + "\n  ".join(problems))
    return cfg


def load(path: str | Path) -> dict:
    """The validated configuration of a YAML file (ConfigError for any problem, the file's included)."""
    return validate(read_yaml(path))


def shear_modes(cfg: dict) -> list[str]:
    """The shear modes a validated config runs (``shear_mode``: one name or a list)."""
    mode = cfg["shear_mode"]
    return [mode] if isinstance(mode, str) else list(mode)


def for_mode(cfg: dict, mode: str) -> dict:
    """The config as one shear mode's runs see it: ``shear_mode`` set to that mode alone."""
    if mode not in shear_modes(cfg):
        raise ValueError(f"shear_mode {mode!r} is not run by this config ({cfg['shear_mode']!r})")
    return {**cfg, "shear_mode": mode}


def theta_steps_deg(cfg: dict) -> np.ndarray:
    """Theta values [deg] stepped through inside one shear run (stop inclusive)."""
    sh = cfg["shear"]
    n = int(np.floor((sh["theta_stop_deg"] - sh["theta_start_deg"]) / sh["theta_step_deg"] + 1e-9)) + 1
    return sh["theta_start_deg"] + sh["theta_step_deg"] * np.arange(n)


@dataclass(frozen=True)
class RunGroup:
    """One LAMMPS shear run: a floe set, a confining pressure and a forcing version."""

    alpha: float
    beta_m: float
    pressure_Pa: float
    version: str

    @property
    def path(self) -> str:
        """Folder name that carries the parameters (Snakemake Paramspace style)."""
        return f"alpha~{self.alpha:g}/beta~{self.beta_m:g}/p~{self.pressure_Pa:g}/version~{self.version}"

    @property
    def floe_set(self) -> str:
        """Folder of the floe set (shared by pressures and versions)."""
        return f"alpha~{self.alpha:g}/beta~{self.beta_m:g}"

    @classmethod
    def from_wildcards(cls, alpha, beta, p, version) -> "RunGroup":
        return cls(float(alpha), float(beta), float(p), str(version))


def run_groups(cfg: dict) -> list[RunGroup]:
    sw = cfg["sweep"]
    return [RunGroup(float(a), float(b), float(p), v)
            for a, b, p, v in itertools.product(sw["alpha"], sw["beta_m"], sw["pressure_Pa"], sw["version"])]
