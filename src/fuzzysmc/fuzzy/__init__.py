"""Zero-order Sugeno fuzzy inference for the sliding-mode tuners.

* :mod:`~fuzzysmc.fuzzy.membership`: canonical :class:`Trapezoid` and the shapes
  :func:`Triangle`, :func:`TrapezoidMF`, :func:`LeftShoulder`, :func:`RightShoulder`;
* :mod:`~fuzzysmc.fuzzy.variable`: :class:`InputVariable` (universe and terms) and
  :class:`OutputVariable` (singletons);
* :mod:`~fuzzysmc.fuzzy.rules`: textual rules, :func:`parse_rule`;
* :mod:`~fuzzysmc.fuzzy.system`: :class:`FuzzySystem` (``evaluate``, ``evaluate_array``,
  ``firing_strengths``, ``check``, ``to_arrays``);
* :mod:`~fuzzysmc.fuzzy.presets`: the paper's tables (slope, intercept, hitting gain).

The inference procedure is specified in ``docs/architecture.md`` ("Fuzzy inference") and described
in ``docs/fuzzy.md``.
"""

from fuzzysmc.fuzzy.errors import FuzzyConfigError
from fuzzysmc.fuzzy.membership import (
    LeftShoulder,
    MembershipKind,
    MembershipSpec,
    RightShoulder,
    Trapezoid,
    TrapezoidMF,
    Triangle,
    membership_from_spec,
)
from fuzzysmc.fuzzy.presets import (
    GAIN_RULES,
    GAIN_SINGLETONS,
    INTERCEPT_SINGLETONS,
    SLOPE_SINGLETONS,
    TABLE1_RULES,
    TABLE2_RULES,
    gain_system,
    intercept_system,
    slope_system,
)
from fuzzysmc.fuzzy.rules import Rule, parse_rule
from fuzzysmc.fuzzy.system import (
    CONJUNCTIONS,
    DEFUZZIFIERS,
    Conjunction,
    Defuzzifier,
    FISArrays,
    FuzzySystem,
)
from fuzzysmc.fuzzy.variable import InputVariable, OutputVariable

__all__ = [
    "CONJUNCTIONS",
    "DEFUZZIFIERS",
    "GAIN_RULES",
    "GAIN_SINGLETONS",
    "INTERCEPT_SINGLETONS",
    "SLOPE_SINGLETONS",
    "TABLE1_RULES",
    "TABLE2_RULES",
    "Conjunction",
    "Defuzzifier",
    "FISArrays",
    "FuzzyConfigError",
    "FuzzySystem",
    "InputVariable",
    "LeftShoulder",
    "MembershipKind",
    "MembershipSpec",
    "OutputVariable",
    "RightShoulder",
    "Rule",
    "Trapezoid",
    "TrapezoidMF",
    "Triangle",
    "gain_system",
    "intercept_system",
    "membership_from_spec",
    "parse_rule",
    "slope_system",
]
