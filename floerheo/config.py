"""Load and validate a workflow configuration; enumerate its run groups.

Every field is checked against ``schemas/config.schema.json`` (defaults are
filled in from the schema) and a few cross-field rules, before any floe is
generated. Errors name the field, the value and the allowed range.
"""

from __future__ import annotations

import copy
import itertools
import json
from dataclasses import dataclass
from pathlib import Path

import jsonschema
import numpy as np
import yaml

from . import contact, fidelity

SCHEMA_PATH = Path(__file__).resolve().parent / "schemas" / "config.schema.json"


class ConfigError(ValueError):
    """A configuration that must not run; the message lists every problem."""


def load_schema() -> dict:
    return json.loads(SCHEMA_PATH.read_text())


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
        return f"{field} = {error.instance!r} is outside the allowed range {_allowed(error.schema)}"
    return f"{field} = {error.instance!r}: {error.message}"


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
    if fsd["kind"] == "tapered_power_law" and np.pi * (fsd["d_min_m"] / 2) ** 2 * 20 > fsd["total_area_m2"]:
        problems.append(f"fsd.total_area_m2 = {fsd['total_area_m2']} holds fewer than 20 floes of d_min_m")
    return problems


def validate(raw: dict) -> dict:
    """Return a validated copy of ``raw`` with defaults filled in, or raise ConfigError."""
    if not isinstance(raw, dict):
        raise ConfigError(f"configuration must be a mapping, got {type(raw).__name__}")
    schema = load_schema()
    cfg = fidelity.apply(raw)
    _fill_defaults(cfg, schema)
    validator = jsonschema.Draft202012Validator(schema)
    errors = sorted(validator.iter_errors(cfg), key=lambda e: list(map(str, e.absolute_path)))
    problems = [_describe(e) for e in errors]
    if not problems:
        problems = _cross_checks(cfg) + contact.preflight_problems(cfg)
    if problems:
        raise ConfigError("invalid configuration:\n  " + "\n  ".join(problems))
    return cfg


def load(path: str | Path) -> dict:
    with open(path) as fh:
        return validate(yaml.safe_load(fh))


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
