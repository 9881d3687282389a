"""The paper's three tuners: slope (Table 1), intercept (Table 2) and hitting gain (Section 4).

The rule bases are the paper's. Its membership functions (Figures 2, 4 and 5) carry no numbers, so
every numeric value here is a parameter with a documented default:

* Inputs are the paper's three-term partitions ``N``, ``Z``, ``P``
  (:meth:`~fuzzysmc.fuzzy.InputVariable.npz`: shoulders and a central triangle over ``[-r, r]``, a
  partition of unity). The half-ranges ``r`` are the values at which a tuner saturates:

  - ``e_range = 10 m``: the order of a depth set-point change, so that the tuners act over the whole
    reaching phase of a step and saturate only beyond it;
  - ``e_dot_range = 2 m/s``: the order of the heave speed of the paper's vehicle; with its quadratic
    damping ``c = 250 kg/m``, a terminal speed of 2 m/s already takes ``c w^2 = 1000 N`` of thrust;
  - ``s_range = 2 m/s``: the scale of ``s = e_dot + lam e`` (m/s), equal to ``lam0 * e_range`` with
    the paper's ``lam0 = 0.2 1/s`` and to ``e_dot_range``.

* Output singletons are evenly spaced and centred on the paper's conventional values (Section 5:
  ``lam = 0.2``, ``K = 20``) or on zero (the intercept), so each tuner departs symmetrically from
  the conventional controller and, with the product t-norm, the slope output is affine in the
  clamped, normalised inputs (see :func:`slope_system`).

Any value can be overridden per call; the scenario files do so.
"""

from __future__ import annotations

from collections.abc import Mapping
from types import MappingProxyType

from fuzzysmc.fuzzy.errors import FuzzyConfigError
from fuzzysmc.fuzzy.system import Conjunction, Defuzzifier, FuzzySystem
from fuzzysmc.fuzzy.variable import InputVariable, OutputVariable

__all__ = [
    "GAIN_RULES",
    "GAIN_SINGLETONS",
    "INTERCEPT_SINGLETONS",
    "SLOPE_SINGLETONS",
    "TABLE1_RULES",
    "TABLE2_RULES",
    "gain_system",
    "intercept_system",
    "slope_system",
]


def _table_rules(output: str, table: Mapping[str, tuple[str, str, str]]) -> tuple[str, ...]:
    """Rules of a 3x3 table: rows ``e_dot`` N/Z/P, columns ``e`` N/Z/P (the paper's layout)."""
    return tuple(
        f"if e is {e} and e_dot is {e_dot} then {output} is {term}"
        for e_dot, row in table.items()
        for e, term in zip(("N", "Z", "P"), row, strict=True)
    )


TABLE1_RULES: tuple[str, ...] = _table_rules(
    "lam",
    {
        "N": ("VS", "S", "M"),
        "Z": ("S", "M", "L"),
        "P": ("M", "L", "VL"),
    },
)
"""Table 1 (slope ``lam``): rows ``e_dot`` N/Z/P, columns ``e`` N/Z/P, in row-major order,
e.g. ``"if e is N and e_dot is N then lam is VS"``."""

TABLE2_RULES: tuple[str, ...] = _table_rules(
    "gamma",
    {
        "N": ("PL", "PM", "PS"),
        "Z": ("PM", "Z", "NM"),
        "P": ("NS", "NM", "NL"),
    },
)
"""Table 2 (intercept ``gamma``): rows ``e_dot`` N/Z/P, columns ``e`` N/Z/P, in row-major order,
e.g. ``"if e is N and e_dot is N then gamma is PL"``."""

GAIN_RULES: tuple[str, ...] = (
    "if s is N then k is S",
    "if s is Z then k is M",
    "if s is P then k is L",
)
"""Section 4, rules 1-3 (hitting gain ``k`` from the sliding variable ``s``)."""

SLOPE_SINGLETONS: Mapping[str, float] = MappingProxyType(
    {"VS": 0.1, "S": 0.15, "M": 0.2, "L": 0.25, "VL": 0.3}
)
"""Default slope singletons (1/s): ``0.2 +/- 50 %`` in steps of 0.05, centred on the paper's
``lam = 0.2``."""

INTERCEPT_SINGLETONS: Mapping[str, float] = MappingProxyType(
    {
        "NL": -0.5,
        "NM": -1.0 / 3.0,
        "NS": -1.0 / 6.0,
        "Z": 0.0,
        "PS": 1.0 / 6.0,
        "PM": 1.0 / 3.0,
        "PL": 0.5,
    }
)
"""Default intercept singletons (m/s): seven values evenly spaced on ``[-0.5, 0.5]``, a shift of the
surface of at most a quarter of the ``s`` scale (``s_range = 2 m/s``)."""

GAIN_SINGLETONS: Mapping[str, float] = MappingProxyType({"S": 10.0, "M": 20.0, "L": 30.0})
"""Default hitting-gain singletons (N): ``20 +/- 50 %``, centred on the paper's ``K = 20``."""


def _singletons(
    defaults: Mapping[str, float], overrides: Mapping[str, float] | None, output: str
) -> dict[str, float]:
    values = dict(defaults)
    if overrides is None:
        return values
    for term, value in overrides.items():
        if term not in values:
            raise FuzzyConfigError(
                f"singletons: unknown term {term!r} of output variable {output!r} "
                f"(known: {', '.join(defaults)})"
            )
        values[term] = value
    return values


def slope_system(
    e_range: float = 10.0,
    e_dot_range: float = 2.0,
    singletons: Mapping[str, float] | None = None,
    conjunction: Conjunction = "min",
    defuzzifier: Defuzzifier = "weighted_average",
    name: str = "slope",
) -> FuzzySystem:
    """Slope tuner of Table 1: ``lam = FIS(e, e_dot)`` (Section 3, Eq. 8).

    Parameters
    ----------
    e_range : float, default 10.0
        Half-range of the depth error ``e`` (m): universe ``[-e_range, e_range]``, where ``N`` and
        ``P`` saturate.
    e_dot_range : float, default 2.0
        Half-range of the error rate ``e_dot`` (m/s).
    singletons : mapping of str to float, optional
        Values (1/s) replacing some of :data:`SLOPE_SINGLETONS` (``VS, S, M, L, VL`` =
        ``0.1, 0.15, 0.2, 0.25, 0.3``).
    conjunction : {"min", "product"}, default "min"
        T-norm of the two antecedents.
    defuzzifier : {"weighted_average", "max_aggregation"}, default "weighted_average"
        ``weighted_average`` is the paper's Eq. 8.
    name : str, default "slope"
        System name.

    Returns
    -------
    FuzzySystem
        Inputs ``e`` (m) and ``e_dot`` (m/s), output ``lam`` (1/s) whose default (returned if no
        rule fires, which cannot happen with these partitions) is the ``M`` singleton.

    Raises
    ------
    FuzzyConfigError
        For a non-positive range or an unknown singleton name.

    Notes
    -----
    With the product t-norm and evenly spaced singletons ``phi = a + h * idx`` (``idx`` 0..4 for
    ``VS..VL``), the rule ``(i, j)`` (term indices of ``e`` and ``e_dot``, 0..2) has ``idx = i + j``
    and the partitions of unity make the output affine:
    ``lam = a + h * (2 + clamp(e / e_range, -1, 1) + clamp(e_dot / e_dot_range, -1, 1))``.
    With the defaults, ``lam`` spans ``[0.1, 0.3]``: small when both ``e`` and ``e_dot`` are
    negative, large when both are positive.

    Examples
    --------
    >>> fis = slope_system(conjunction="product")
    >>> round(fis.evaluate(e=5.0, e_dot=-1.0), 12)
    0.2
    """
    values = _singletons(SLOPE_SINGLETONS, singletons, "lam")
    return FuzzySystem(
        [InputVariable.npz("e", e_range), InputVariable.npz("e_dot", e_dot_range)],
        OutputVariable("lam", values, default=values["M"]),
        TABLE1_RULES,
        conjunction=conjunction,
        defuzzifier=defuzzifier,
        name=name,
    )


def intercept_system(
    e_range: float = 10.0,
    e_dot_range: float = 2.0,
    singletons: Mapping[str, float] | None = None,
    conjunction: Conjunction = "min",
    defuzzifier: Defuzzifier = "weighted_average",
    name: str = "intercept",
) -> FuzzySystem:
    """Intercept tuner of Table 2: ``gamma = FIS(e, e_dot)`` (Section 3, Eq. 9).

    Parameters
    ----------
    e_range : float, default 10.0
        Half-range of the depth error ``e`` (m).
    e_dot_range : float, default 2.0
        Half-range of the error rate ``e_dot`` (m/s).
    singletons : mapping of str to float, optional
        Values (m/s) replacing some of :data:`INTERCEPT_SINGLETONS` (``NL..PL`` evenly spaced on
        ``[-0.5, 0.5]``).
    conjunction : {"min", "product"}, default "min"
        T-norm of the two antecedents.
    defuzzifier : {"weighted_average", "max_aggregation"}, default "weighted_average"
        ``weighted_average`` is the paper's centre of gravity of singletons.
    name : str, default "intercept"
        System name.

    Returns
    -------
    FuzzySystem
        Inputs ``e`` (m) and ``e_dot`` (m/s), output ``gamma`` (m/s), default 0 (no shift).

    Raises
    ------
    FuzzyConfigError
        For a non-positive range or an unknown singleton name.

    Notes
    -----
    Table 2 is antisymmetric: the rule for ``(-e, -e_dot)`` (terms mirrored, ``N <-> P``) has the
    mirrored consequent (``PL <-> NL``, ``PM <-> NM``, ``PS <-> NS``). With symmetric singletons, as
    the defaults, ``gamma(-e, -e_dot) = -gamma(e, e_dot)`` and ``gamma(0, 0) = 0``: the surface is
    shifted up (``gamma > 0``) when the error and its rate are negative. The controller applies
    it only where ``e * e_dot > 0`` (the gate, architecture.md).

    Examples
    --------
    >>> intercept_system().evaluate(e=0.0, e_dot=0.0)
    0.0
    """
    values = _singletons(INTERCEPT_SINGLETONS, singletons, "gamma")
    return FuzzySystem(
        [InputVariable.npz("e", e_range), InputVariable.npz("e_dot", e_dot_range)],
        OutputVariable("gamma", values, default=0.0),
        TABLE2_RULES,
        conjunction=conjunction,
        defuzzifier=defuzzifier,
        name=name,
    )


def gain_system(
    s_range: float = 2.0,
    singletons: Mapping[str, float] | None = None,
    conjunction: Conjunction = "min",
    defuzzifier: Defuzzifier = "weighted_average",
    name: str = "gain",
) -> FuzzySystem:
    """Hitting-gain tuner of Section 4: ``k = FIS(s)`` (rules 1-3, Eq. 10).

    Parameters
    ----------
    s_range : float, default 2.0
        Half-range of the sliding variable ``s`` (m/s).
    singletons : mapping of str to float, optional
        Values (N) replacing some of :data:`GAIN_SINGLETONS` (``S, M, L`` = ``10, 20, 30``).
    conjunction : {"min", "product"}, default "min"
        Irrelevant here (one antecedent per rule); kept for a uniform signature.
    defuzzifier : {"weighted_average", "max_aggregation"}, default "weighted_average"
        Both give the same values here: every output term is the consequent of one rule only.
    name : str, default "gain"
        System name.

    Returns
    -------
    FuzzySystem
        Input ``s`` (m/s), output ``k`` (N) whose default is the ``M`` singleton. With the default
        singletons, ``k = 20 + 10 * clamp(s / s_range, -1, 1)``.

    Raises
    ------
    FuzzyConfigError
        For a non-positive range or an unknown singleton name.

    Examples
    --------
    >>> gain_system().evaluate(s=1.0)
    25.0
    """
    values = _singletons(GAIN_SINGLETONS, singletons, "k")
    return FuzzySystem(
        [InputVariable.npz("s", s_range)],
        OutputVariable("k", values, default=values["M"]),
        GAIN_RULES,
        conjunction=conjunction,
        defuzzifier=defuzzifier,
        name=name,
    )
