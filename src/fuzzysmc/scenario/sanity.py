"""Warnings for valid scenarios that are probably not what was meant.

A scenario that passes validation can still fly something other than intended: a fuzzy tuner
whose singletons no longer grow in the order of their terms (``--set
controller.gain.singletons.S=30`` makes ``S`` larger than ``M``, inverting the rules), or a step
above the water on a vehicle that cannot leave it. These are warnings, not errors (an inverted
rule base can be an experiment; ``fuzzysmc validate --strict`` refuses warnings); see
``docs/assumptions.md``, "Warnings of a valid scenario".

Examples
--------
>>> from fuzzysmc.scenario import load_scenario
>>> sc = load_scenario("paper_case1_fsmc_all", {"controller.gain.singletons.S": 30.0})
>>> scenario_warnings(sc)[0].split(":")[0]
'controller.gain.singletons'
>>> scenario_warnings(load_scenario("paper_case1_fsmc_all"))
[]
"""

from __future__ import annotations

from collections.abc import Mapping

from fuzzysmc.fuzzy import presets
from fuzzysmc.scenario.document import Scenario

__all__ = ["scenario_warnings"]

#: The default terms of each tuner in increasing order of their output.
_ORDER: Mapping[str, tuple[str, ...]] = {
    "slope": tuple(presets.SLOPE_SINGLETONS),
    "intercept": tuple(presets.INTERCEPT_SINGLETONS),
    "gain": tuple(presets.GAIN_SINGLETONS),
}
_UNIT = {"slope": "1/s", "intercept": "m/s", "gain": "N"}


def _singleton_warnings(sc: Scenario) -> list[str]:
    out = []
    for which, order in _ORDER.items():
        spec = getattr(sc.controller, which)
        if spec is None:
            continue
        values = dict(spec.singletons)
        if set(values) != set(order):  # terms of the user's own rules: no order to check
            continue
        ranked = [values[t] for t in order]
        if any(b <= a for a, b in zip(ranked, ranked[1:], strict=False)):
            shown = ", ".join(f"{t} = {values[t]:g}" for t in order)
            out.append(
                f"controller.{which}.singletons: {shown} {_UNIT[which]} do not increase in the "
                f"order of the terms ({' < '.join(order)}): the rules, written for that order, "
                "then act the other way round"
            )
    return out


def _surface_warnings(sc: Scenario) -> list[str]:
    if not sc.plant.surface:
        return []
    ref = sc.reference
    if ref.kind == "sine":
        top = ref.offset - abs(ref.amplitude)
        where = "reference.offset - |reference.amplitude|"
    else:
        top = min(ref.z_start, ref.z_final)
        where = "reference.z_final" if ref.z_final <= ref.z_start else "reference.z_start"
    if top >= 0.0:
        return []
    return [
        f"{where}: {top:g} m is above the surface (depth is positive down) and the vehicle "
        "cannot rise above z = 0 (plant.surface = true): the run cannot reach its target "
        "(status never_reached or never_in_band)"
    ]


def scenario_warnings(sc: Scenario) -> list[str]:
    """The warnings of a valid scenario, each ``"dotted.key: message"``; empty when none."""
    return _singleton_warnings(sc) + _surface_warnings(sc)
