"""The scenario reference, generated from the schema: a Markdown page and a JSON Schema.

Every key of every section, with its type, unit, default, bounds and meaning, is read from the
:class:`~fuzzysmc.scenario.schema.Field` tables of :mod:`~fuzzysmc.scenario.schema` and the defaults
of the section value types; nothing is written twice. ``scripts/gen_scenario_reference.py`` writes
the two files (``docs/reference/scenario.md``, ``docs/reference/scenario.schema.json``);
``tests/docs`` regenerates them and compares.

Examples
--------
>>> from fuzzysmc.scenario.keyref import reference_rows
>>> row = next(r for r in reference_rows() if r.key == "plant.mass")
>>> row.unit, row.default, row.bounds
('kg', '50.0', '> 0')
"""

from __future__ import annotations

import json
import math
from collections.abc import Iterator, Mapping
from dataclasses import dataclass
from typing import Any

from fuzzysmc.control.smc import NominalModel, OffsetRemoval
from fuzzysmc.plants.actuator import Actuator
from fuzzysmc.plants.depth import DepthPlant
from fuzzysmc.plants.disturbance import Disturbance
from fuzzysmc.plants.sensors import DepthSensor
from fuzzysmc.reference import Reference
from fuzzysmc.scenario.document import Scenario
from fuzzysmc.scenario.kinds import KINDS, ControllerSpec
from fuzzysmc.scenario.schema import (
    ACTUATOR_FIELDS,
    CONTROLLER_FIELDS,
    DISTURBANCE_FIELDS,
    ESTIMATOR_FIELDS,
    ESTIMATOR_KIND,
    NOMINAL_FIELDS,
    OFFSET_FIELDS,
    PLANT_FIELDS,
    REFERENCE_FIELDS,
    SENSOR_FIELDS,
    SIMULATION_FIELDS,
    TOP_FIELDS,
    TUNER_FIELDS,
    Field,
)
from fuzzysmc.scenario.specs import (
    ESTIMATOR_KEYS,
    EstimatorSpec,
    SimulationSpec,
)
from fuzzysmc.scenario.tuners import DEFAULT_TUNERS
from fuzzysmc.vehicles.water import WATER_DENSITIES

__all__ = [
    "SECTIONS",
    "KeyRow",
    "Section",
    "json_schema",
    "json_schema_text",
    "reference_markdown",
    "reference_rows",
]


@dataclass(frozen=True)
class Section:
    """One TOML table of a scenario: its path, meaning, keys and the object holding the defaults."""

    path: str
    doc: str
    fields: Mapping[str, Field]
    defaults: Any
    optional: bool = False  # a table that is off unless present (``enabled = false`` too)


_TUNER_DOCS = {
    "slope": "fuzzy tuner of the slope lambda (Table 1): inputs e, e_dot; output lam (1/s)",
    "intercept": "fuzzy tuner of the intercept gamma (Table 2): inputs e, e_dot; output (m/s)",
    "gain": "fuzzy tuner of the hitting gain K (Section 4): input s; output k (N)",
}


def _tuner_defaults(which: str) -> dict[str, Any]:
    base = DEFAULT_TUNERS[which]
    return {
        "enabled": True,  # a tuner table present is on
        "singletons": dict(base["singletons"]),
        "inputs": {k: {"range": float(v)} for k, v in base["inputs"].items()},
        "rules": "the paper's table",
        "conjunction": "min",
        "defuzzifier": "weighted_average",
    }


SECTIONS: tuple[Section, ...] = (
    Section("", "top-level keys", TOP_FIELDS, Scenario()),
    Section(
        "plant", "the true vehicle: Eq. (11) with quadratic damping", PLANT_FIELDS, DepthPlant()
    ),
    Section("actuator", "thrust limits and thruster non-idealities", ACTUATOR_FIELDS, Actuator()),
    Section(
        "disturbance",
        "the disturbance force d (N), positive UP (towards the surface), unlike depth and thrust: "
        "the paper's Eq. (11)",
        DISTURBANCE_FIELDS,
        Disturbance(),
    ),
    Section("reference", "the depth reference z_d(t)", REFERENCE_FIELDS, Reference()),
    Section("controller", "the control law", CONTROLLER_FIELDS, ControllerSpec()),
    Section("controller.nominal", "the controller's model", NOMINAL_FIELDS, NominalModel()),
    Section(
        "controller.offset",
        "offset removal: a conditional integrator of s inside the boundary layer, fed forward as "
        "a bias estimate (kind = 'smc' or 'fsmc')",
        OFFSET_FIELDS,
        OffsetRemoval(),
        True,
    ),
    *(
        Section(f"controller.{w}", _TUNER_DOCS[w], TUNER_FIELDS, _tuner_defaults(w), True)
        for w in ("slope", "intercept", "gain")
    ),
    *(
        Section(
            f"controller.{k.section}", f"{k.doc} (kind = {k.name!r})", k.fields, k.spec_type(), True
        )
        for k in KINDS.values()
        if k.section is not None and k.fields is not None and k.spec_type is not None
    ),
    Section("simulation", "the time grid and the backend", SIMULATION_FIELDS, SimulationSpec()),
    Section(
        "sensor", "a depth sensor (absent: the true state)", SENSOR_FIELDS, DepthSensor(), True
    ),
    Section(
        "estimator",
        "the heave-velocity estimator (needed with a [sensor])",
        {"kind": ESTIMATOR_KIND, **ESTIMATOR_FIELDS},
        EstimatorSpec(),
    ),
)


@dataclass(frozen=True)
class KeyRow:
    """One row of the reference: every value already rendered as text."""

    key: str
    type: str
    unit: str
    default: str
    bounds: str
    meaning: str


def _value(v: Any) -> str:
    if v is None:
        return "absent"
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, float):
        return "nan" if math.isnan(v) else ("inf" if v == math.inf else repr(v))
    if isinstance(v, str):
        return v if " " in v else f'"{v}"'
    if isinstance(v, dict):
        return "{" + ", ".join(f"{k} = {_value(x)}" for k, x in v.items()) + "}"
    if isinstance(v, list | tuple):
        return "[" + ", ".join(_value(x) for x in v) + "]"
    return str(v)


def _bounds(f: Field) -> str:
    if f.choices:
        return "one of " + ", ".join(f'"{c}"' for c in f.choices)
    parts = []
    if f.lo is not None and f.hi is not None:
        parts.append(f"[{f.lo:g}, {f.hi:g}]")
    elif f.lo is not None:
        parts.append(f"{'>' if f.lo_open else '>='} {f.lo:g}")
    elif f.hi is not None:
        parts.append(f"<= {f.hi:g}")
    elif f.kind == "number":
        parts.append("finite")
    if f.allow_inf:
        parts.append("inf allowed")
    if f.allow_nan:
        parts.append("nan allowed")
    return ", ".join(parts)


def _default(defaults: Any, name: str) -> Any:
    if isinstance(defaults, Mapping):
        return defaults.get(name)
    return getattr(defaults, name, None)


def _meaning(section: str, name: str, f: Field) -> str:
    if section == "estimator" and name != "kind":
        kinds = [k for k, keys in ESTIMATOR_KEYS.items() if name in keys]
        return f"{f.doc} (kind = {', '.join(kinds)})"
    return f.doc


def _walk(path: str, fields: Mapping[str, Field], defaults: Any) -> Iterator[KeyRow]:
    for name, f in fields.items():
        key = f"{path}.{name}" if path else name
        if f.table is not None:
            yield KeyRow(key, "table", "", "absent", "", f.doc)
            yield KeyRow(f"{key}.enabled", "boolean", "", "true", "", "false switches it off")
            sub = f.section() if f.section is not None else None
            yield from _walk(key, f.table, sub)
            continue
        yield KeyRow(
            key,
            f.kind,
            f.unit,
            _value(_default(defaults, name)),
            _bounds(f),
            _meaning(path, name, f),
        )


def reference_rows() -> list[KeyRow]:
    """Every key of a scenario (``[montecarlo]`` aside), in the order of the sections."""
    rows: list[KeyRow] = []
    for sec in SECTIONS:
        rows += _walk(sec.path, sec.fields, sec.defaults)
    return rows


_INTRO = """\
# Scenario keys

Generated from the schema (`fuzzysmc.scenario.schema`) by `python scripts/gen_scenario_reference.py`;
a test keeps this page and the JSON Schema in step with the code. Units are SI, depth positive down.
Every key is optional (absent: the default); unknown keys are errors. A tuner section
(`[controller.slope]`, `.intercept`, `.gain`) switches its tuner on; `[sensor]`, the `payload_drop`,
`waves` and `current` tables switch their model on (`enabled = false` switches it off again). The
`[montecarlo]` section of a study is described in [Monte Carlo studies](../montecarlo.md).

Two more top-level keys choose a vehicle ([Vehicles](../vehicles.md)): `vehicle = "NAME"` (a
shipped vehicle, `fuzzysmc list --vehicles`, or a vehicle file) fills `[plant]`, `[actuator]` and
`[controller.nominal]` with its values before the keys below override them, and
`water_density = "fresh"`, `"sea"` or a number in kg/m³ (beside `vehicle` only) derives its net
weight for that water.

**Sign of the disturbance.** Every quantity here is positive down (depth, speed, thrust, net
weight) except the disturbance force `d` of `[disturbance]` (and its estimate
`controller.nominal.disturbance`): **`d` is positive UP**, as in the paper's Eq. (11),
`m w' = u - c w|w| - d`. A positive `bias` pushes the vehicle towards the surface.
"""

_EDITOR = """\
## Editor support

[`scenario.schema.json`](scenario.schema.json) (in `docs/reference/`) is a JSON Schema of these
keys, for editors that complete and check TOML from a schema, such as Taplo and the Even Better TOML
extension of VS Code (which uses Taplo). Associate it with one file by a first line

```toml
#:schema ../docs/reference/scenario.schema.json
```

(the path is relative to the TOML file), or with many files by a `.taplo.toml` at the top of your
project:

```toml
[[rule]]
include = ["scenarios/*.toml"]

[rule.schema]
path = "docs/reference/scenario.schema.json"
```
"""


def _cell(text: str) -> str:
    return text.replace("|", "\\|")


def reference_markdown() -> str:
    """The reference page (Markdown): one table per section, then editor support."""
    out = [_INTRO]
    for sec in SECTIONS:
        title = f"[{sec.path}]" if sec.path else "Top level"
        out += [f"## {title}", "", sec.doc[0].upper() + sec.doc[1:] + ".", ""]
        out += ["| key | type | unit | default | bounds | meaning |", "|---|---|---|---|---|---|"]
        for row in _walk(sec.path, sec.fields, sec.defaults):
            short = row.key[len(sec.path) + 1 :] if sec.path else row.key
            cells = (f"`{short}`", row.type, row.unit, f"`{row.default}`", row.bounds, row.meaning)
            out.append("| " + " | ".join(_cell(c) for c in cells) + " |")
        out.append("")
    out.append(_EDITOR)
    return "\n".join(out)


def _json_default(v: Any) -> Any:
    if isinstance(v, float) and not math.isfinite(v):
        return None
    if isinstance(v, bool | int | float | str):
        return v
    return None


def _field_schema(f: Field, default: Any) -> dict[str, Any]:
    desc = f.doc + (f" ({f.unit})" if f.unit else "")
    extra = [x for x, on in (("inf allowed", f.allow_inf), ("nan allowed", f.allow_nan)) if on]
    if extra:
        desc += "; " + ", ".join(extra)
    out: dict[str, Any] = {"description": desc}
    if f.table is not None:
        sub = f.section() if f.section is not None else None
        out |= _object_schema(f.table, sub, optional=True)
        return out
    if f.choices:
        out["enum"] = list(f.choices)
    elif f.kind == "array" and f.unit:  # the thrust map: [[command, thrust], ...]
        pair = {"type": "array", "items": {"type": "number"}, "minItems": 2, "maxItems": 2}
        out |= {"type": "array", "items": pair, "minItems": 2}
    elif f.kind == "array":
        out |= {"type": "array", "items": {"type": "string"}}
    elif f.kind == "table":
        out["type"] = "object"
    else:
        out["type"] = f.kind
    if f.kind in ("number", "integer") and not (f.allow_inf or f.allow_nan):
        if f.lo is not None:
            out["exclusiveMinimum" if f.lo_open else "minimum"] = f.lo
        if f.hi is not None:
            out["maximum"] = f.hi
    d = _json_default(default)
    if d is not None:
        out["default"] = d
    return out


def _object_schema(fields: Mapping[str, Field], defaults: Any, optional: bool) -> dict[str, Any]:
    props = {n: _field_schema(f, _default(defaults, n)) for n, f in fields.items()}
    if optional and "enabled" not in props:
        props["enabled"] = {"description": "false switches it off", "type": "boolean"}
    return {"type": "object", "additionalProperties": False, "properties": props}


def json_schema() -> dict[str, Any]:
    """A JSON Schema (draft-07) of a scenario file, for editors."""
    root: dict[str, Any] = {
        "$schema": "http://json-schema.org/draft-07/schema#",
        "title": "fuzzysmc scenario",
        "description": "A fuzzysmc scenario file (SI units, depth positive down).",
    }
    top = _object_schema(TOP_FIELDS, Scenario(), optional=False)
    nodes: dict[str, dict[str, Any]] = {"": top}
    for sec in SECTIONS[1:]:
        parent, _, name = sec.path.rpartition(".")
        node = {"description": sec.doc} | _object_schema(sec.fields, sec.defaults, sec.optional)
        if parent == "controller" and name in _TUNER_DOCS:
            _tuner_shapes(node)
        nodes[parent]["properties"][name] = node
        nodes[sec.path] = node
    top["properties"]["montecarlo"] = {
        "type": "object",
        "description": "a Monte Carlo study: docs/montecarlo.md",
    }
    top["properties"]["vehicle"] = {
        "type": "string",
        "description": "a shipped vehicle (fuzzysmc list --vehicles) or a vehicle file: its values "
        "as the defaults (docs/vehicles.md)",
    }
    top["properties"]["water_density"] = {
        "description": "beside vehicle: the water its net weight is derived for, 'fresh' "
        "(1000 kg/m^3), 'sea' (1025 kg/m^3) or kg/m^3",
        "anyOf": [
            {"type": "string", "enum": sorted(WATER_DENSITIES)},
            {"type": "number", "minimum": 900, "maximum": 1100},
        ],
    }
    return root | top


def _tuner_shapes(node: dict[str, Any]) -> None:
    p = node["properties"]
    p["singletons"] |= {"additionalProperties": {"type": "number"}}
    p["inputs"] |= {
        "additionalProperties": {
            "type": "object",
            "properties": {"range": {"type": "number", "exclusiveMinimum": 0}, "terms": {}},
            "additionalProperties": False,
        }
    }
    p["default"]["type"] = "number"


def json_schema_text() -> str:
    """The JSON Schema as the committed file holds it (sorted keys, 2-space indent)."""
    return json.dumps(json_schema(), indent=2, sort_keys=True, allow_nan=False) + "\n"
