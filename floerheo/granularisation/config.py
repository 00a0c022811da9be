"""Load and validate a granularisation configuration (``experiment: granularisation``).

The same checks as the shear experiment's configurations (floerheo.config), against
its own schema ``schemas/granularisation.schema.json``: YAML syntax and repeated keys,
non-finite numbers, the schema (defaults filled in), repeated sweep values, then the
cross-field rules below. Errors name the field, the value and the allowed range.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

from .. import config as shared
from ..config import ConfigError

SCHEMA_PATH = Path(__file__).resolve().parent.parent / "schemas" / "granularisation.schema.json"
EXPERIMENT = "granularisation"
MIN_FLOES_ACROSS = 5          # fewer floes across the pack cannot show a crack pattern
MAX_FLOES = 200_000           # the Poisson-disc placement is Python: ~1 min per 10^5 floes
POISSON_DISC_DENSITY = 0.63   # floes per spacing^2 of a Bridson sample (measured: 0.62-0.65)


def is_granularisation(raw) -> bool:
    return isinstance(raw, dict) and raw.get("experiment") == EXPERIMENT


def load_schema() -> dict:
    return json.loads(SCHEMA_PATH.read_text())


def expected_floes(cfg: dict) -> int:
    d = cfg["domain"]
    return int(POISSON_DISC_DENSITY * d["width_m"] * d["height_m"] / d["floe_spacing_m"] ** 2)


def _cross_checks(cfg: dict) -> list[str]:
    d, problems = cfg["domain"], []
    for side in ("width_m", "height_m"):
        if d[side] < MIN_FLOES_ACROSS * d["floe_spacing_m"]:
            problems.append(f"domain.{side} = {d[side]} is less than {MIN_FLOES_ACROSS} x domain.floe_spacing_m = "
                            f"{d['floe_spacing_m']}: too few floes across to break into aggregates")
    if d["coast_width_m"] >= 0.5 * d["width_m"]:
        problems.append(f"domain.coast_width_m = {d['coast_width_m']} must be < half of "
                        f"domain.width_m = {d['width_m']}")
    if d["coast_width_m"] < d["floe_spacing_m"]:
        problems.append(f"domain.coast_width_m = {d['coast_width_m']} must be >= domain.floe_spacing_m = "
                        f"{d['floe_spacing_m']} so the coast holds at least one row of floes")
    if expected_floes(cfg) > MAX_FLOES:
        problems.append(f"domain: about {expected_floes(cfg)} floes, more than {MAX_FLOES}: enlarge "
                        f"domain.floe_spacing_m or shrink the domain")
    stresses = [f"{v:g}" for v in cfg["wind"]["stress_Pa"]]
    repeated = sorted({s for s in stresses if stresses.count(s) > 1})
    if repeated:
        problems.append(f"wind.stress_Pa = {cfg['wind']['stress_Pa']!r} repeats {', '.join(repeated)}: each value "
                        f"is a run and a row; give each once")
    return problems


def validate(raw: dict) -> dict:
    """A validated copy of ``raw`` with defaults filled in, or ConfigError listing every problem."""
    if not isinstance(raw, dict):
        raise ConfigError(f"configuration must be a mapping of keys, got {type(raw).__name__} {raw!r}")
    schema = load_schema()
    cfg = json.loads(json.dumps(raw))
    shared._fill_defaults(cfg, schema)
    errors = sorted(shared._Validator(schema).iter_errors(cfg), key=lambda e: list(map(str, e.absolute_path)))
    problems = shared._non_finite(raw) + [shared._describe(e) for e in errors]
    if not problems:
        problems = _cross_checks(cfg)
    if problems:
        raise ConfigError("invalid granularisation configuration:\n  " + "\n  ".join(problems))
    return cfg


def load(path: str | Path) -> dict:
    return validate(shared.read_yaml(path))


def wind_folder(stress_pa: float) -> str:
    """The run folder of one wind stress, e.g. ``wind~0.5``."""
    return f"wind~{stress_pa:g}"


def joint_stiffness_N_m(cfg: dict, radius_m: float) -> float:
    """Normal stiffness h L k_n of a joint between floes of this radius [N m^-1]."""
    j = cfg["joints"]
    return cfg["ice"]["thickness_m"] * j["length_factor"] * 2.0 * radius_m * j["k_n_Pa_m"]


def shear_stiffness_Pa_m(cfg: dict) -> float:
    j = cfg["joints"]
    return j["k_s_Pa_m"] if j["k_s_Pa_m"] is not None else j["k_n_Pa_m"] / (2.0 * (1.0 + cfg["ice"]["poisson_ratio"]))


def describe(cfg: dict) -> str:
    """What a configuration will run, for ``floerheo validate``."""
    w = cfg["wind"]
    return (f"granularisation '{cfg['name']}': ~{expected_floes(cfg)} floes of ~{cfg['domain']['floe_spacing_m']:g} m "
            f"over {cfg['domain']['width_m']:g} x {cfg['domain']['height_m']:g} m; wind stresses "
            f"{', '.join(f'{v:g}' for v in w['stress_Pa'])} Pa, ramp {w['ramp_s']:g} s + hold {w['hold_s']:g} s; "
            f"conjugate angle {math.degrees(0.5 * math.atan(1.0 / cfg['joints']['friction'])):.1f} deg")
