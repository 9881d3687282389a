"""Writing scenario sections back to plain data in the TOML schema."""

from __future__ import annotations

import math
from dataclasses import asdict
from typing import Any

from fuzzysmc.plants.actuator import CURVE_BLEND
from fuzzysmc.scenario.kinds import KINDS, TUNERS, ControllerSpec
from fuzzysmc.scenario.specs import TunerSpec

__all__ = ["controller_to_dict", "without_off"]

OFF_WHEN = {
    "payload_drop": None,
    "waves": None,
    "current": None,
    "thrust_map": None,
    "deadband": 0.0,
    "linear_damping": 0.0,
    "net_weight": 0.0,
    "surface": False,
    "rate_limit": float("inf"),
    "accel_limit": float("inf"),
    "offset": None,
    "curve": "none",
    "thrusters": 1,
    "supply_voltage": math.nan,
    "supply_voltage_end": math.nan,
    "allocation_voltage": math.nan,
    "curve_blend": CURVE_BLEND,
}


def _same(v: Any, off: Any) -> bool:
    if isinstance(off, float) and math.isnan(off):
        return isinstance(v, float) and math.isnan(v)
    return bool(v == off)


def without_off(section: dict[str, Any]) -> dict[str, Any]:
    """Drop the realism keys that are off, so that older scenarios keep their form and digest."""
    return {k: v for k, v in section.items() if not (k in OFF_WHEN and _same(v, OFF_WHEN[k]))}


def tuner_to_dict(spec: TunerSpec) -> dict[str, Any]:
    inputs: dict[str, Any] = {}
    for inp in spec.inputs:
        entry: dict[str, Any] = {"range": inp.half_range}
        if inp.terms is not None:
            entry["terms"] = {k: v for k, v in inp.terms}
        inputs[inp.name] = entry
    out: dict[str, Any] = {
        "inputs": inputs,
        "singletons": dict(spec.singletons),
        "rules": list(spec.rules),
        "conjunction": spec.conjunction,
        "defuzzifier": spec.defuzzifier,
    }
    if spec.default is not None:
        out["default"] = spec.default
    return out


def controller_to_dict(c: ControllerSpec) -> dict[str, Any]:
    """The ``[controller]`` table of a controller spec."""
    ctrl: dict[str, Any] = {
        "kind": c.kind,
        "lam": c.lam,
        "k": c.k,
        "phi": c.phi,
        "eta": c.eta,
        "switching": c.switching,
        "error": c.error,
        "gating": c.gating,
        "nominal": without_off(asdict(c.nominal)),
    }
    if c.offset is not None:
        ctrl["offset"] = asdict(c.offset)
    for which in TUNERS:
        t = getattr(c, which)
        if t is not None:
            ctrl[which] = tuner_to_dict(t)
    for kind in KINDS.values():
        if kind.section is not None and getattr(c, kind.section) is not None:
            ctrl[kind.section] = asdict(getattr(c, kind.section))
    return ctrl
