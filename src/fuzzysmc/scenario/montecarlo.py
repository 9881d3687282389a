"""The ``[montecarlo]`` section of a scenario: what a robustness study varies, and how it is judged.

A scenario file may hold a top-level ``[montecarlo]`` table (schema in ``docs/montecarlo.md``); it is
read by :func:`read_montecarlo` with the scenario reader, so every problem names its dotted key
(``montecarlo.vary.mass.low: must be > 0 kg, got -1``). The values become the frozen dataclasses below,
stored in :attr:`fuzzysmc.Scenario.montecarlo`.

A sampled quantity (:class:`Range`) is written in TOML as

* a number: fixed for every run (``sigma = 5.0``),
* ``{ low = a, high = b }``: uniform on ``[a, b]``,
* ``{ values = [x, y, ...] }``: one of the values, each equally likely (``inf`` allowed).

Examples
--------
>>> from fuzzysmc.scenario.montecarlo import Range
>>> Range.uniform(45.0, 55.0).sample(0.5)
50.0
>>> Range.choice((100.0, float("inf"))).sample(0.75)
inf
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass, field
from typing import Any, Literal

from fuzzysmc.scenario.kinds import ControllerSpec
from fuzzysmc.scenario.reading import read_controller
from fuzzysmc.scenario.schema import Reader, show, unit_suffix
from fuzzysmc.scenario.writing import controller_to_dict

__all__ = [
    "BootstrapSpec",
    "FailureSpec",
    "MISMATCH_FIELDS",
    "MismatchSpec",
    "MonteCarloSpec",
    "PlantVariation",
    "Range",
    "VarySpec",
    "read_montecarlo",
]

RangeKind = Literal["fixed", "uniform", "choice"]
Profile = Literal["constant", "sine"]
Direction = Literal["as_is", "down", "up", "random"]
SeedMode = Literal["per_run", "fixed"]

#: Controller names are used in file names, plot legends and ``--controllers A,B``.
NAME_PATTERN = re.compile(r"^[A-Za-z][A-Za-z0-9_\-]*$")


@dataclass(frozen=True, slots=True)
class Range:
    """A quantity sampled once per run.

    Parameters
    ----------
    kind
        ``"fixed"`` (always ``low``), ``"uniform"`` on ``[low, high]`` or ``"choice"`` among ``values``.
    low, high
        Bounds (same unit as the quantity); for ``"choice"``, the smallest and largest value.
    values
        The candidates of ``"choice"``.
    """

    kind: RangeKind
    low: float
    high: float
    values: tuple[float, ...] = ()

    def __post_init__(self) -> None:
        if self.kind == "choice":
            if not self.values or any(math.isnan(v) for v in self.values):
                raise ValueError("a choice needs at least one value, none of them nan")
        elif self.kind == "uniform":
            if not (math.isfinite(self.low) and math.isfinite(self.high)) or self.low > self.high:
                raise ValueError(f"need finite low <= high, got [{self.low}, {self.high}]")
        elif math.isnan(self.low) or self.low != self.high:
            raise ValueError(f"a fixed value needs low == high, got [{self.low}, {self.high}]")

    @classmethod
    def fixed(cls, value: float) -> Range:
        """Always ``value``."""
        return cls("fixed", value, value)

    @classmethod
    def uniform(cls, low: float, high: float) -> Range:
        """Uniform on ``[low, high]``."""
        return cls("uniform", low, high)

    @classmethod
    def choice(cls, values: tuple[float, ...]) -> Range:
        """One of ``values``, each equally likely."""
        return cls("choice", min(values), max(values), tuple(values))

    def sample(self, u: float) -> float:
        """The value for a uniform variate ``u`` in ``[0, 1)`` (inverse-transform sampling)."""
        if self.kind == "fixed":
            return self.low
        if self.kind == "uniform":
            return self.low + (self.high - self.low) * u
        return self.values[min(int(u * len(self.values)), len(self.values) - 1)]

    def to_toml(self) -> float | dict[str, Any]:
        """The TOML form this range is read from."""
        if self.kind == "fixed":
            return self.low
        if self.kind == "uniform":
            return {"low": self.low, "high": self.high}
        return {"values": list(self.values)}


@dataclass(frozen=True, slots=True)
class PlantVariation:
    """A plant parameter inside its Assumption 1 (mass) or 2 (damping) bounds ``[low, high]``.

    ``profile = "constant"``: the parameter is uniform on ``[low, high]`` and constant in time.
    ``profile = "sine"``: ``p(t) = p0 (1 + a sin(2π t / T))`` with ``p0`` uniform on ``[low, high]``,
    ``a`` uniform on ``[0, min(p0 - low, high - p0) / p0]`` (so ``p(t)`` never leaves the bounds) and
    the period ``T`` (s) drawn from ``period``.
    """

    low: float
    high: float
    profile: Profile = "constant"
    period: Range = field(default_factory=lambda: Range.fixed(20.0))

    def __post_init__(self) -> None:
        if not (math.isfinite(self.low) and math.isfinite(self.high)) or self.low > self.high:
            raise ValueError(f"need finite low <= high, got [{self.low}, {self.high}]")

    def to_toml(self) -> dict[str, Any]:
        """The TOML form."""
        out: dict[str, Any] = {"low": self.low, "high": self.high, "profile": self.profile}
        if self.profile == "sine":
            out["period"] = self.period.to_toml()
        return out


@dataclass(frozen=True, slots=True)
class MismatchSpec:
    """Model uncertainty (``[montecarlo.vary.mismatch]``): how far the true vehicle of a run is
    from the design values, which the controller's ``[controller.nominal]`` model keeps.

    Each field is a :class:`Range` (``None``: no mismatch of that quantity), drawn once per run from
    its own seed stream (``docs/montecarlo.md``) and applied on top of the other variations.

    Parameters
    ----------
    mass, damping, linear_damping
        Relative deviations ``x`` of the true mass (added mass included), quadratic damping
        ``d_q`` and linear damping ``d_l``: the run's value is ``design * (1 + x)``.
    net_weight
        Offset (N) added to the net weight ``W - B`` (positive sinks).
    thrust_scale
        Relative deviation ``x`` of the produced thrust: ``(1 + x)`` times what the thruster
        model gives (a command-to-thrust map; with a measured curve, the supply voltage).
    tau
        Thruster lag (s) added to the design's first-order time constant.
    sensor_rate
        The depth sensor's sample rate (Hz); its period must be a multiple of ``simulation.dt``.
    sensor_noise
        Relative deviation ``x`` of the sensor's noise standard deviation (the estimator's input):
        ``noise_std * (1 + x)``.
    """

    mass: Range | None = None
    damping: Range | None = None
    linear_damping: Range | None = None
    net_weight: Range | None = None
    thrust_scale: Range | None = None
    tau: Range | None = None
    sensor_rate: Range | None = None
    sensor_noise: Range | None = None

    def to_toml(self) -> dict[str, Any]:
        """The TOML form (only the quantities that are set)."""
        return {n: r.to_toml() for n in MISMATCH_FIELDS if (r := getattr(self, n)) is not None}


#: The quantities of :class:`MismatchSpec`, in slot order (stable: only append).
MISMATCH_FIELDS: tuple[str, ...] = (
    "mass",
    "damping",
    "linear_damping",
    "net_weight",
    "thrust_scale",
    "tau",
    "sensor_rate",
    "sensor_noise",
)


@dataclass(frozen=True, slots=True)
class VarySpec:
    """What differs between runs (``[montecarlo.vary]``); ``None`` keeps the scenario's value.

    Parameters
    ----------
    mass, damping
        True plant mass (kg) and quadratic damping (kg/m), Assumptions 1-2.
    sigma, bias
        Disturbance noise standard deviation and constant force (N).
    seed
        ``"per_run"``: every run draws its own disturbance noise seed; ``"fixed"``: all runs use the
        scenario's ``seed`` (only the parameters vary).
    initial_depth
        Initial depth (m): sets both ``plant.z0`` and the step reference's ``z_start``.
    depth_change
        Size of the set-point change ``|z_final - z_start|`` (m); step references only.
    direction
        Sign of the set-point change: ``"as_is"`` (the scenario's), ``"down"`` (deeper), ``"up"`` or
        ``"random"`` (down or up, each with probability 1/2).
    thrust_max
        Thrust saturation (N); ``inf`` allowed in a ``values`` list.
    mismatch
        Model uncertainty of the true vehicle (:class:`MismatchSpec`); ``None`` for none.
    """

    mass: PlantVariation | None = None
    damping: PlantVariation | None = None
    sigma: Range | None = None
    bias: Range | None = None
    seed: SeedMode = "per_run"
    initial_depth: Range | None = None
    depth_change: Range | None = None
    direction: Direction = "as_is"
    thrust_max: Range | None = None
    mismatch: MismatchSpec | None = None

    def to_toml(self) -> dict[str, Any]:
        """The TOML form (only the keys that are set)."""
        out: dict[str, Any] = {}
        for name in ("mass", "damping", "sigma", "bias", "initial_depth", "depth_change"):
            v = getattr(self, name)
            if v is not None:
                out[name] = v.to_toml()
        out["seed"] = self.seed
        out["direction"] = self.direction
        if self.thrust_max is not None:
            out["thrust_max"] = self.thrust_max.to_toml()
        if self.mismatch is not None:
            out["mismatch"] = self.mismatch.to_toml()
        return out

    def varied(self) -> tuple[str, ...]:
        """Names of the quantities that actually differ between runs."""
        out = [
            n
            for n in ("mass", "damping")
            if getattr(self, n) is not None
            and (getattr(self, n).low < getattr(self, n).high or getattr(self, n).profile == "sine")
        ]
        for n in ("sigma", "bias", "initial_depth", "depth_change", "thrust_max"):
            r = getattr(self, n)
            if r is not None and r.kind != "fixed" and (r.low < r.high or len(r.values) > 1):
                out.append(n)
        if self.seed == "per_run":
            out.append("seed")
        if self.direction == "random":
            out.append("direction")
        for n in MISMATCH_FIELDS if self.mismatch is not None else ():
            r = getattr(self.mismatch, n)
            if r is not None and r.kind != "fixed" and (r.low < r.high or len(r.values) > 1):
                out.append(f"mismatch.{n}")
        return tuple(out)


@dataclass(frozen=True, slots=True)
class FailureSpec:
    """When a run counts as failed (``[montecarlo.failure]``).

    A run fails when it diverged, never reached (its sliding surface, or for a controller without one
    the 2 % band of the set point), or spent more than ``saturated_fraction`` of its duration at the
    thrust limit.
    """

    saturated_fraction: float = 0.5

    def to_toml(self) -> dict[str, Any]:
        """The TOML form."""
        return {"saturated_fraction": self.saturated_fraction}


@dataclass(frozen=True, slots=True)
class BootstrapSpec:
    """Paired bootstrap of the differences against the baseline (``[montecarlo.bootstrap]``).

    ``seed = None`` uses the study's root seed; the seed used is recorded in ``summary.json``.
    """

    resamples: int = 2000
    confidence: float = 0.95
    seed: int | None = None

    def to_toml(self) -> dict[str, Any]:
        """The TOML form."""
        out: dict[str, Any] = {"resamples": self.resamples, "confidence": self.confidence}
        if self.seed is not None:
            out["seed"] = self.seed
        return out


@dataclass(frozen=True, slots=True)
class MonteCarloSpec:
    """A Monte Carlo robustness study (the ``[montecarlo]`` table).

    Parameters
    ----------
    runs
        Number of sampled runs (``--runs`` overrides).
    seed
        Root seed: run ``i`` uses ``numpy.random.SeedSequence(seed).spawn(runs)[i]`` (``--seed``).
    chunk_size
        Runs per chunk of work (one Parquet file each); ``0`` picks it from the horizon and ``runs``.
    controllers
        Named controllers, each a table of the ``[controller]`` schema; every one sees the same runs.
        Empty: the scenario's own ``[controller]``, named after the scenario.
    baseline
        The controller the others are compared with (default: the first).
    vary, failure, bootstrap
        See :class:`VarySpec`, :class:`FailureSpec`, :class:`BootstrapSpec`.
    """

    runs: int = 100
    seed: int = 0
    chunk_size: int = 0
    controllers: tuple[tuple[str, ControllerSpec], ...] = ()
    baseline: str | None = None
    vary: VarySpec = field(default_factory=VarySpec)
    failure: FailureSpec = field(default_factory=FailureSpec)
    bootstrap: BootstrapSpec = field(default_factory=BootstrapSpec)

    def to_toml(self) -> dict[str, Any]:
        """The TOML form (``[montecarlo]`` table)."""
        out: dict[str, Any] = {
            "runs": self.runs,
            "seed": self.seed,
            "chunk_size": self.chunk_size,
        }
        if self.baseline is not None:
            out["baseline"] = self.baseline
        if self.controllers:
            out["controllers"] = {name: controller_to_dict(spec) for name, spec in self.controllers}
        out["vary"] = self.vary.to_toml()
        out["failure"] = self.failure.to_toml()
        out["bootstrap"] = self.bootstrap.to_toml()
        return out


# --------------------------------------------------------------------------------------------------
# Reader
# --------------------------------------------------------------------------------------------------


def _is_number(v: Any) -> bool:
    return not isinstance(v, bool) and isinstance(v, int | float)


def _bound(r: Reader, name: str, lo: float | None, lo_open: bool, unit: str) -> float | None:
    if not r.has(name):
        r.fail(name, "missing")
        return None
    before = len(r.problems)
    x = r.number(name, math.nan, lo=lo, lo_open=lo_open, unit=unit)
    return None if len(r.problems) > before else x


def _read_range(
    r: Reader,
    name: str,
    *,
    lo: float | None = None,
    lo_open: bool = False,
    unit: str = "",
    allow_inf: bool = False,
) -> Range | None:
    """A number, ``{low, high}`` or ``{values = [...]}``."""
    if not r.has(name):
        return None
    v = r.raw(name)
    if _is_number(v):
        before = len(r.problems)
        x = r.number(name, math.nan, lo=lo, lo_open=lo_open, unit=unit, allow_inf=allow_inf)
        return None if len(r.problems) > before else Range.fixed(x)
    sub = r.table(name)
    if sub is None:
        return None
    if not isinstance(v, dict):  # pragma: no cover - table() reported it
        return None
    if "values" in v:
        sub.expect("values")
        vals = sub.raw("values")
        sub.finish()
        if not isinstance(vals, list) or not vals:
            sub.fail("values", f"expected a non-empty array of numbers, got {show(vals)}")
            return None
        good: list[float] = []
        for i, x in enumerate(vals):
            key = f"values[{i}]"
            if not _is_number(x) or math.isnan(float(x)):
                sub.fail(key, f"expected a number{unit_suffix(unit)}, got {show(x)}")
            elif math.isinf(float(x)) and not allow_inf:
                sub.fail(key, f"must be finite, got {show(x)}")
            elif lo is not None and (float(x) < lo or (lo_open and float(x) == lo)):
                rel = ">" if lo_open else ">="
                sub.fail(key, f"must be {rel} {lo:g}{unit_suffix(unit)}, got {show(x)}")
            else:
                good.append(float(x))
        return Range.choice(tuple(good)) if len(good) == len(vals) else None
    sub.expect("low", "high")
    low = _bound(sub, "low", lo, lo_open, unit)
    high = _bound(sub, "high", lo, lo_open, unit)
    sub.finish()
    if low is None or high is None:
        return None
    if low > high:
        sub.fail("high", f"must be >= low = {low:g}{unit_suffix(unit)}, got {high:g}")
        return None
    return Range.uniform(low, high)


def _read_plant_variation(r: Reader, name: str, lo_open: bool, unit: str) -> PlantVariation | None:
    if not r.has(name):
        return None
    sub = r.table(name)
    if sub is None:
        return None
    sub.expect("low", "high", "profile", "period")
    low = _bound(sub, "low", 0.0, lo_open, unit)
    high = _bound(sub, "high", 0.0, lo_open, unit)
    profile: Profile = sub.choice("profile", "constant", ("constant", "sine"))
    period = _read_range(sub, "period", lo=0.0, lo_open=True, unit="s")
    if period is not None and profile != "sine":
        sub.fail("period", "only used with profile = 'sine'")
    sub.finish()
    if low is None or high is None:
        return None
    if low > high:
        sub.fail("high", f"must be >= low = {low:g} {unit}, got {high:g}")
        return None
    return PlantVariation(low, high, profile, period or Range.fixed(20.0))


def _read_vary(r: Reader | None) -> VarySpec:
    if r is None:
        return VarySpec()
    r.expect(
        "mass",
        "damping",
        "sigma",
        "bias",
        "seed",
        "initial_depth",
        "depth_change",
        "direction",
        "thrust_max",
        "mismatch",
    )
    out = VarySpec(
        mass=_read_plant_variation(r, "mass", True, "kg"),
        damping=_read_plant_variation(r, "damping", False, "kg/m"),
        sigma=_read_range(r, "sigma", lo=0.0, unit="N"),
        bias=_read_range(r, "bias", unit="N"),
        seed=r.choice("seed", "per_run", ("per_run", "fixed")),
        initial_depth=_read_range(r, "initial_depth", unit="m"),
        depth_change=_read_range(r, "depth_change", lo=0.0, unit="m"),
        direction=r.choice("direction", "as_is", ("as_is", "down", "up", "random")),
        thrust_max=_read_range(r, "thrust_max", lo=0.0, lo_open=True, unit="N", allow_inf=True),
        mismatch=_read_mismatch(r.table("mismatch")),
    )
    r.finish()
    return out


def _read_mismatch(r: Reader | None) -> MismatchSpec | None:
    if r is None:
        return None
    r.expect(*MISMATCH_FIELDS)
    rel = -0.99  # the smallest relative deviation: (1 + x) stays > 0
    out = MismatchSpec(
        mass=_read_range(r, "mass", lo=rel),
        damping=_read_range(r, "damping", lo=rel),
        linear_damping=_read_range(r, "linear_damping", lo=rel),
        net_weight=_read_range(r, "net_weight", unit="N"),
        thrust_scale=_read_range(r, "thrust_scale", lo=rel),
        tau=_read_range(r, "tau", lo=0.0, unit="s"),
        sensor_rate=_read_range(r, "sensor_rate", lo=0.0, lo_open=True, unit="Hz"),
        sensor_noise=_read_range(r, "sensor_noise", lo=rel),
    )
    r.finish()
    return out


def _read_controllers(r: Reader | None) -> tuple[tuple[str, ControllerSpec], ...]:
    if r is None:
        return ()
    out = []
    for name in list(r.data):
        sub = r.table(name)
        if not NAME_PATTERN.match(name):
            r.fail(
                name,
                "a controller name must start with a letter and hold only letters, digits, _ -",
            )
        if sub is not None:
            out.append((name, read_controller(sub)))
    if not r.data:
        r.problems.append(f"{r.path}: expected at least one named controller table")
    return tuple(out)


def read_montecarlo(r: Reader) -> MonteCarloSpec:
    """Read a ``[montecarlo]`` table; problems go to ``r.problems`` with their dotted keys."""
    default = MonteCarloSpec()
    r.expect(
        "runs",
        "seed",
        "chunk_size",
        "controllers",
        "baseline",
        "vary",
        "failure",
        "bootstrap",
    )
    runs = r.integer("runs", default.runs, lo=1)
    seed = r.integer("seed", default.seed, lo=0)
    chunk = r.integer("chunk_size", default.chunk_size, lo=0)
    controllers = _read_controllers(r.table("controllers"))
    baseline = r.string("baseline", "") or None
    if baseline is not None and controllers and baseline not in dict(controllers):
        r.fail("baseline", f"{baseline!r} is not one of {', '.join(n for n, _ in controllers)}")
    if baseline is not None and not controllers:
        r.fail("baseline", "needs [montecarlo.controllers] to choose from")
    vary = _read_vary(r.table("vary"))
    failure = FailureSpec()
    f_tab = r.table("failure")
    if f_tab is not None:
        f_tab.expect("saturated_fraction")
        failure = FailureSpec(
            saturated_fraction=f_tab.number(
                "saturated_fraction", failure.saturated_fraction, lo=0.0, hi=1.0
            )
        )
        f_tab.finish()
    boot = BootstrapSpec()
    b_tab = r.table("bootstrap")
    if b_tab is not None:
        b_tab.expect("resamples", "confidence", "seed")
        boot = BootstrapSpec(
            resamples=b_tab.integer("resamples", boot.resamples, lo=100),
            confidence=b_tab.number("confidence", boot.confidence, lo=0.5, hi=0.999),
            seed=b_tab.integer("seed", 0, lo=0) if b_tab.has("seed") else None,
        )
        b_tab.finish()
    r.finish()
    return MonteCarloSpec(
        runs=runs,
        seed=seed,
        chunk_size=chunk,
        controllers=controllers,
        baseline=baseline,
        vary=vary,
        failure=failure,
        bootstrap=boot,
    )
