"""Config fuzzing: every schema field of the shipped small configs mutated with a wrong type,
NaN, +-inf, a negative, zero, a huge value and a repeated list value; every object given
an unknown key; every given key removed or written twice in the YAML. Each mutation must be
refused by ``config.validate`` / ``config.load`` with a ConfigError that names the field
(no other exception), or be listed in ACCEPTED below with the reason its acceptance is right.

The fields come from the schema itself, so keys added to it are fuzzed too. The normal
suite runs every SAMPLE_EVERY-th mutation; ``make fuzz-config`` (FLOERHEO_FUZZ=full) runs all.
"""

from __future__ import annotations

import copy
import math
import os
from dataclasses import dataclass

import pytest
import yaml

from floerheo import config

from .conftest import REPO

BASES = {name: yaml.safe_load((REPO / path).read_text())
         for name, path in [("test", ".test/config.yaml"), ("default", "config/config.yaml"),
                            ("lees_edwards", ".test/lees_edwards.yaml")]}
SCHEMA = config.load_schema()
FULL = os.environ.get("FLOERHEO_FUZZ") == "full"
SAMPLE_EVERY = 3
MISSING = object()

# Accepted mutations and why that is right: (field, kind) -> reason. "*" matches any field.
ACCEPTED = {
    ("*", "missing"): "an optional key: its schema default applies (validate fills it in)",
    ("*", "zero:default"): "zero is this field's default or its valid lower bound",
    ("fsd.d_max_m", "null"): "null is documented: no cap beyond d_max_box_fraction",
    ("numerics.stiffness_number", "null"): "null is documented: k_n = stiffness_scale E h",
    ("stats.mu_se_target", "null"): "null is documented: fixed windows (the default)",
    ("stats.window_strain_min", "zero"): "no least strain: a window may end on its standard error alone (after "
                                         "stats.min_frames frames)",
    ("fsd.seed", "zero"): "0 is a valid random seed",
    ("fsd.seed", "huge_int"): "any non-negative integer seeds numpy's SeedSequence",
    ("floe.poisson_ratio", "zero"): "nu = 0 is a valid Poisson ratio (k_t = k_n)",
    ("floe.friction", "zero"): "frictionless floes are a valid granular case",
    ("floe.friction", "huge"): "the Coulomb cap is never reached: the no-sliding limit",
    ("floe.tangential_damping_ratio", "zero"): "no tangential damping is valid (the energy tests use it)",
    ("ocean.velocity_m_s", "negative"): "an ocean current towards -x1 or -x2",
    ("ocean.velocity_m_s", "zero"): "ocean at rest (the default)",
    ("shear.theta_start_deg", "zero"): "the default: start from theta = 0",
    ("shear.theta_stop_deg", "zero"): "with theta_start_deg = 0: a single theta step",
    ("shear.spinup_s", "zero"): "no discarded spin-up; the steady flag of each window still tests it",
    ("sweep.beta_m", "huge"): "an untapered power law, truncated at the diameter cap",
    ("fsd.d_max_m", "huge"): "a cap above the box-fraction cap has no effect",
    ("fsd.uniform_d0_m", "huge"): "only read by fsd.kind: uniform",
    ("preparation.compression_friction", "huge"): "compressed in the no-sliding limit; it jams earlier, which "
                                                  "prepare diagnoses",
    ("preparation.relax_speed_tol_m_s", "huge"): "relaxation stops after its first chunk; prepare then checks jamming",
    ("preparation.relax_pressure_tol", "huge"): "relaxation stops after its first chunk; prepare then checks jamming",
    ("numerics.stiffness_number", "huge"): "k_n is capped at the faithful E h (contact.stiffness_scale)",
    ("preparation.stiffness_number", "null"): "null is documented: the run's contact throughout",
    ("preparation.stiffness_number", "huge"): "the preparation's k_n is never stiffer than the run's "
                                              "(contact.preparation_stiffness_scale)",
    ("floe.thickness_m", "huge"): "k_n, the masses and F_ext all scale with h: the same dimensionless run",
    ("floe.youngs_modulus_Pa", "huge:stiffness_number"): "k_n = stiffness_number p h does not depend on E",
    ("floe.density_kg_m3", "huge:lees_edwards"): "rates scale with sqrt(p / rho) and dt with sqrt(rho): the same "
                                                 "dimensionless Lees-Edwards run",
    ("lees_edwards.pressure_time_s", "huge"): "a feedback too slow to hold the pressure: its rows are flagged",
}
@dataclass(frozen=True)
class Mutation:
    base: str
    field: str  # dotted path of the schema field (or object, for an unknown key)
    kind: str
    value: object = None

    @property
    def id(self) -> str:
        return f"{self.base}:{self.field}:{self.kind}"


def _fields(schema, path=()):
    """(dotted path, schema node) of every property, objects included (the root as '')."""
    yield ".".join(path), schema
    for key, sub in schema.get("properties", {}).items():
        yield from _fields(sub, (*path, key))


def _types(node) -> set:
    t = node.get("type", [])
    types = set([t] if isinstance(t, str) else t)
    return types | ({"enum"} if "enum" in node else set())


def _get(node, path, default=MISSING):
    for key in path:
        if not isinstance(node, dict) or key not in node:
            return default
        node = node[key]
    return node


def _value_mutations(node, current):
    """(kind, value) for a field of schema ``node`` whose value is ``current``."""
    types = _types(node)
    yield "null", None  # also what YAML makes of a key written without a value
    if "array" in types:
        first = current[0] if current else 0.0
        items = _types(node.get("items", {}))
        yield "wrong_type", first  # a scalar for a list
        yield "duplicate", [first, *current]
        yield "empty", []
        if items & {"number", "integer"}:
            for kind, bad in _numbers(items):
                yield kind, [bad, *current[1:]]
        else:
            yield "wrong_type_item", [12345, *current[1:]]
        return
    if types & {"number", "integer"}:
        yield "wrong_type", "text"
        if "integer" in types:
            yield "wrong_type_float", 2.5
        yield from _numbers(types)
        return
    if "boolean" in types:
        yield "wrong_type", "yes"
        yield "wrong_type_int", 1
        return
    if "object" in types:
        yield "wrong_type", 1.0
        return
    # strings and enums
    yield "wrong_type", 12345
    yield "nan", math.nan
    yield "huge", 1e30


def _numbers(types):
    yield "nan", math.nan
    yield "inf", math.inf
    yield "-inf", -math.inf
    yield "negative", -1.0
    yield "zero", 0
    yield "huge", 1e30
    if "integer" in types:
        yield "huge_int", 10**30


def _set(raw, path, value):
    node = raw
    for key in path[:-1]:
        if not isinstance(node.get(key), dict):
            node[key] = {}
        node = node[key]
    if value is MISSING:
        del node[path[-1]]
    else:
        node[path[-1]] = value


def mutations() -> list[Mutation]:
    out = []
    for base, raw in BASES.items():
        cfg = config.validate(raw)
        for field, node in _fields(SCHEMA):
            path = tuple(field.split(".")) if field else ()
            if "object" in _types(node):
                out.append(Mutation(base, field, "unknown_key"))
            if path:
                if _get(raw, path) is not MISSING:
                    out.append(Mutation(base, field, "missing"))
                    out.append(Mutation(base, field, "yaml_duplicate_key"))
                current = _get(cfg, path, node.get("default"))
                for kind, value in _value_mutations(node, current if current is not None else []):
                    out.append(Mutation(base, field, kind, value))
    return out


def apply(m: Mutation) -> dict:
    raw = copy.deepcopy(BASES[m.base])
    path = tuple(m.field.split(".")) if m.field else ()
    if m.kind == "unknown_key":
        _set(raw, (*path, "unknown_key_x"), 1)
    elif m.kind == "missing":
        _set(raw, path, MISSING)
    else:
        _set(raw, path, m.value)
    return raw


class _Pairs(list):
    """A mapping written as a list of (key, value) pairs, so a key can be written twice."""


yaml.SafeDumper.add_representer(_Pairs, lambda dumper, pairs: dumper.represent_mapping(
    "tag:yaml.org,2002:map", list(pairs)))


def _with_duplicate_key(raw, path):
    """YAML text of ``raw`` with the key at ``path`` written twice."""
    def build(node, rest):
        pairs = _Pairs((k, build(v, rest[1:]) if rest and k == rest[0] and len(rest) > 1 else v)
                       for k, v in node.items())
        if len(rest) == 1:
            pairs.append((rest[0], node[rest[0]]))
        return pairs
    return yaml.safe_dump(build(raw, list(path)), sort_keys=False)


def _acceptance_reason(m: Mutation, raw: dict):
    field = m.field
    if m.kind == "missing" and field.split(".")[-1] not in _required(field):
        return ACCEPTED[("*", "missing")]
    if m.kind == "zero" and _get(config.validate(BASES[m.base]), tuple(field.split(".")), None) == 0:
        return ACCEPTED[("*", "zero:default")]
    if (field, m.kind) in ACCEPTED:
        return ACCEPTED[(field, m.kind)]
    if field == "floe.youngs_modulus_Pa" and m.kind == "huge" and config.validate(BASES[m.base])[
            "numerics"]["stiffness_number"] is not None:
        return ACCEPTED[(field, "huge:stiffness_number")]
    if m.base != "lees_edwards" and field.startswith("lees_edwards."):
        return "lees_edwards.* is only read in shear_mode: lees_edwards"
    if m.base == "lees_edwards" and (field, m.kind) == ("floe.density_kg_m3", "huge"):
        return ACCEPTED[(field, "huge:lees_edwards")]
    if m.base == "lees_edwards" and field.startswith("shear."):
        return "shear.* (theta steps, wall layers) is only read in wall mode"
    if m.base == "lees_edwards" and field.startswith("stats."):
        return "stats.* (statistics-driven theta steps) is only read in wall mode"
    if m.base == "lees_edwards" and field in ("output.frames_per_window", "reduce.profile_bins"):
        return "only read in wall mode"
    return None


def _required(field: str) -> set:
    parent = tuple(field.split(".")[:-1])
    node = SCHEMA
    for key in parent:
        node = node["properties"][key]
    return set(node.get("required", []))


def check(m: Mutation) -> str:
    """'refused' or 'accepted: <reason>'; fails the test otherwise."""
    if m.kind == "yaml_duplicate_key":
        text = _with_duplicate_key(BASES[m.base], m.field.split("."))
        with pytest.raises(config.ConfigError) as exc:
            config.validate(config.parse_yaml(text))
        assert f"key {m.field.split('.')[-1]!r} given twice" in str(exc.value), (m.id, str(exc.value))
        return "refused"
    raw = apply(m)
    try:
        config.validate(raw)
    except config.ConfigError as exc:
        msg = str(exc)
        expected = m.field.split(".")[-1] if m.field else "unknown_key_x"
        assert expected in msg, f"{m.id}: refused without naming {expected!r}:\n{msg}"
        return "refused"
    reason = _acceptance_reason(m, raw)
    assert reason, f"{m.id}: accepted {m.value!r} but not listed as reasonable"
    return f"accepted: {reason}"


ALL = mutations()
CASES = ALL if FULL else ALL[::SAMPLE_EVERY]


@pytest.mark.parametrize("m", CASES, ids=[m.id for m in CASES])
def test_mutation_is_refused_or_accepted_for_a_listed_reason(m):
    check(m)


def test_the_fuzz_covers_every_schema_field_and_kind():
    fields = {m.field for m in ALL}
    assert {f for f, _ in _fields(SCHEMA)} <= fields
    kinds = {m.kind for m in ALL}
    assert {"wrong_type", "null", "nan", "inf", "negative", "zero", "huge", "duplicate", "empty", "unknown_key",
            "missing", "yaml_duplicate_key"} <= kinds
    assert len(ALL) > 1000
