"""The scenario schema: a table reader with precise errors, and every section's keys and bounds.

Each ``*_FIELDS`` table maps a key of a TOML section to its :class:`Field`: the reader that checks
its type, unit and bounds (``_pos``: > 0, ``_nonneg``: >= 0, ``_any``: any finite number, ``_rel``:
in [0, 0.99]) and its meaning, from which the scenario reference is generated.
A problem is reported as ``"dotted.key: message"`` and all problems of a file are collected.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass, replace
from typing import Any, TypeVar

from fuzzysmc import limits, tomlinput
from fuzzysmc.errors import did_you_mean
from fuzzysmc.plants.current import Current
from fuzzysmc.plants.depth import PayloadDrop
from fuzzysmc.plants.waves import Waves
from fuzzysmc.scenario.specs import CONTROLLER_KINDS
from fuzzysmc.vehicles.curve import CURVES

__all__ = [
    "ACTUATOR_FIELDS",
    "CASCADED_FIELDS",
    "CONTROLLER_FIELDS",
    "CURRENT_FIELDS",
    "DISTURBANCE_FIELDS",
    "ESTIMATOR_FIELDS",
    "ESTIMATOR_KIND",
    "INTEGRAL_SMC_FIELDS",
    "NOMINAL_FIELDS",
    "OFFSET_FIELDS",
    "PAYLOAD_DROP_FIELDS",
    "PID_FIELDS",
    "PLANT_FIELDS",
    "REFERENCE_FIELDS",
    "SENSOR_FIELDS",
    "SIMULATION_FIELDS",
    "SUPER_TWISTING_FIELDS",
    "TOP_FIELDS",
    "TUNER_FIELDS",
    "WAVES_FIELDS",
    "Field",
    "Reader",
    "read_flag",
    "read_optional",
    "read_section",
    "show",
    "unit_suffix",
]

T = TypeVar("T")


class Reader:
    """Walks one TOML table, collecting problems as ``"dotted.key: message"``."""

    def __init__(self, data: Mapping[str, Any], path: str, problems: list[str]) -> None:
        self.data = data
        self.path = path
        self.problems = problems
        self.seen: set[str] = set()

    def key(self, name: str) -> str:
        return f"{self.path}.{name}" if self.path else name

    def fail(self, name: str, message: str) -> None:
        self.problems.append(f"{self.key(name)}: {message}")

    def has(self, name: str) -> bool:
        return name in self.data

    def raw(self, name: str) -> Any:
        self.seen.add(name)
        return self.data.get(name)

    def number(
        self,
        name: str,
        default: float,
        *,
        lo: float | None = None,
        lo_open: bool = False,
        hi: float | None = None,
        allow_inf: bool = False,
        allow_nan: bool = False,
        unit: str = "",
    ) -> float:
        if name not in self.data:
            return default
        v = self.raw(name)
        if isinstance(v, bool) or not isinstance(v, int | float):
            self.fail(name, f"expected a number{unit_suffix(unit)}, got {show(v)}")
            return default
        x = float(v)
        if math.isnan(x):
            if not allow_nan:
                self.fail(name, "must be a finite number, got nan")
            return x if allow_nan else default
        if math.isinf(x) and not allow_inf:
            self.fail(name, f"must be finite, got {show(v)}")
            return default
        if math.isfinite(x) and abs(x) > limits.MAGNITUDE_MAX:  # sane bound for every number
            self.fail(
                name, f"must be within +-{limits.MAGNITUDE_MAX:g}{unit_suffix(unit)}, got {x:g}"
            )
            return default
        if lo is not None and (x < lo or (lo_open and x == lo)):
            rel = ">" if lo_open else ">="
            self.fail(name, f"must be {rel} {lo:g}{unit_suffix(unit)}, got {show(v)}")
            return default
        if hi is not None and x > hi:
            self.fail(name, f"must be <= {hi:g}{unit_suffix(unit)}, got {show(v)}")
            return default
        return x

    def integer(self, name: str, default: int, *, lo: int | None = None) -> int:
        if name not in self.data:
            return default
        v = self.raw(name)
        if isinstance(v, bool) or not isinstance(v, int):
            self.fail(name, f"expected an integer, got {show(v)}")
            return default
        if lo is not None and v < lo:
            self.fail(name, f"must be >= {lo}, got {v}")
            return default
        return v

    def choice(self, name: str, default: T, choices: tuple[T, ...]) -> T:
        if name not in self.data:
            return default
        v = self.raw(name)
        if v not in choices:
            guess = did_you_mean(v, [str(c) for c in choices]) if isinstance(v, str) else ""
            opts = ", ".join(repr(c) for c in choices)
            self.fail(name, f"must be one of {opts}, got {show(v)}{guess}")
            return default
        return v  # type: ignore[no-any-return]

    def string(self, name: str, default: str) -> str:
        if name not in self.data:
            return default
        v = self.raw(name)
        if not isinstance(v, str):
            self.fail(name, f"expected a string, got {show(v)}")
            return default
        return v

    def table(self, name: str) -> Reader | None:
        if name not in self.data:
            return None
        v = self.raw(name)
        if not isinstance(v, dict):
            self.fail(name, f"expected a table, got {show(v)}")
            return None
        return Reader(v, self.key(name), self.problems)

    def finish(self) -> None:
        for extra in sorted(set(self.data) - self.seen):
            names = sorted(self.seen | set(self._known))
            shown = tomlinput.key_text(extra)  # quoted unless a bare TOML key
            guess = did_you_mean(extra, names)
            if guess:
                self.fail(shown, f"unknown key{guess}")
            else:
                known = ", ".join(names)
                self.fail(shown, f"unknown key (known here: {known})" if known else "unknown key")

    _known: tuple[str, ...] = ()

    def expect(self, *names: str) -> None:
        """Declare the keys this table may hold (for the unknown-key message)."""
        self._known = names


def unit_suffix(unit: str) -> str:
    return f" {unit}" if unit else ""


def show(v: Any) -> str:
    if isinstance(v, str):
        return repr(v)
    if isinstance(v, dict):
        return "a table"
    if isinstance(v, list):
        return "an array"
    if isinstance(v, bool):
        return "true" if v else "false"
    return repr(v)


def read_section(
    r: Reader | None, cls: type[T], spec: Mapping[str, Callable[[Reader, str, Any], Any]]
) -> T:
    """Read the scalar fields of a dataclass section; ``spec`` maps field → reader."""
    default = cls()
    if r is None:
        return default
    r.expect(*spec)
    kw = {name: fn(r, name, getattr(default, name)) for name, fn in spec.items() if r.has(name)}
    r.finish()
    try:
        return replace(default, **kw)  # type: ignore[type-var]
    except ValueError as exc:  # a cross-key rule of the value type: "Cls.key must be ..."
        own = f"{cls.__name__}."
        text = str(exc)
        key, _, rest = text[len(own) :].partition(" ") if text.startswith(own) else ("", "", text)
        r.fail(key if key in spec else next(iter(kw), "?"), rest)
        return default


@dataclass(frozen=True)
class Field:
    """One key of a section: how it is read and what the scenario reference says about it.

    Calling it reads the key (``field(reader, name, default)``); the other attributes describe it
    (``kind``: number, integer, string, boolean, table or array; ``lo``/``hi``: bounds, ``lo_open``
    for ``> lo``; ``allow_inf``/``allow_nan``; ``choices``; ``table``: the keys of a sub-table,
    ``section``: its value type).
    ``doc`` is the key's meaning, the one place it is written (``fuzzysmc.scenario.keyref``
    renders the reference page and the JSON Schema from these tables).
    """

    read: Callable[[Reader, str, Any], Any] | None
    doc: str
    kind: str = "number"
    unit: str = ""
    lo: float | None = None
    lo_open: bool = False
    hi: float | None = None
    allow_inf: bool = False
    allow_nan: bool = False
    choices: tuple[Any, ...] = ()
    table: Mapping[str, Field] | None = None
    section: type[Any] | None = None  # the value type of a sub-table (its defaults)

    def __call__(self, r: Reader, name: str, default: Any) -> Any:
        if self.read is None:
            raise TypeError(f"{r.key(name)}: read by its section, not by this field")
        return self.read(r, name, default)


def _num(
    doc: str,
    unit: str = "",
    *,
    lo: float | None = None,
    lo_open: bool = False,
    hi: float | None = None,
    allow_inf: bool = False,
    allow_nan: bool = False,
) -> Field:
    def read(r: Reader, n: str, d: Any) -> float:
        return r.number(
            n, d, lo=lo, lo_open=lo_open, hi=hi, allow_inf=allow_inf, allow_nan=allow_nan, unit=unit
        )

    return Field(read, doc, "number", unit, lo, lo_open, hi, allow_inf, allow_nan)


def _pos(unit: str, doc: str, allow_inf: bool = False) -> Field:
    return _num(doc, unit, lo=0.0, lo_open=True, allow_inf=allow_inf)


def _nonneg(unit: str, doc: str, allow_inf: bool = False) -> Field:
    return _num(doc, unit, lo=0.0, allow_inf=allow_inf)


def _any(unit: str, doc: str) -> Field:
    return _num(doc, unit)


def _rel(doc: str) -> Field:
    return _num(doc, lo=0.0, hi=0.99)


def _choice(doc: str, choices: tuple[Any, ...]) -> Field:
    return Field(lambda r, n, d: r.choice(n, d, choices), doc, "string", choices=choices)


def _flag(doc: str) -> Field:
    return Field(lambda r, n, d: read_flag(r, n, d), doc, "boolean")


def _int(doc: str, lo: int, hi: int | None = None) -> Field:
    def read(r: Reader, n: str, d: Any) -> int:
        v = r.integer(n, d, lo=lo)
        if hi is not None and v > hi:
            r.fail(n, f"must be <= {hi}, got {v}")
            return int(d)
        return v

    return Field(read, doc, "integer", lo=lo, hi=hi)


def _sub(doc: str, cls: type[Any], spec: Mapping[str, Field]) -> Field:
    """An optional sub-table (``enabled = false`` switches it off)."""
    return Field(
        lambda r, n, d: read_optional(r, n, cls, spec), doc, "table", table=spec, section=cls
    )


def read_flag(r: Reader, name: str, default: bool) -> bool:
    if not r.has(name):
        return default
    v = r.raw(name)
    if not isinstance(v, bool):
        r.fail(name, f"expected true or false, got {show(v)}")
        return default
    return v


def read_optional(
    parent: Reader, name: str, cls: type[T], spec: Mapping[str, Callable[[Reader, str, Any], Any]]
) -> T | None:
    """An optional sub-table (``enabled = false`` switches it off); ``None`` when off or malformed."""
    r = parent.table(name)
    if r is None:
        return None
    r.expect("enabled", *spec)
    if not read_flag(r, "enabled", True):
        r.seen.update(r.data)
        return None
    default = cls()
    kw = {n: fn(r, n, getattr(default, n)) for n, fn in spec.items() if r.has(n)}
    r.finish()
    return replace(default, **kw)  # type: ignore[type-var]


def _read_thrust_map(
    r: Reader, name: str, default: tuple[tuple[float, float], ...] | None
) -> tuple[tuple[float, float], ...] | None:
    v = r.raw(name)
    if not isinstance(v, list | tuple) or len(v) < 2:
        r.fail(name, f"expected an array of at least 2 [command, thrust] pairs (N), got {show(v)}")
        return default
    points: list[tuple[float, float]] = []
    for i, p in enumerate(v):
        ok = isinstance(p, list | tuple) and len(p) == 2
        ok = ok and all(
            isinstance(x, int | float) and not isinstance(x, bool) and math.isfinite(x) for x in p
        )
        if not ok:
            r.fail(
                f"{name}[{i}]", f"expected [command, thrust], two finite numbers in N, got {p!r}"
            )
            return default
        points.append((float(p[0]), float(p[1])))
    good = True
    for i in range(1, len(points)):
        if points[i][0] <= points[i - 1][0]:
            r.fail(f"{name}[{i}]", "commands must be strictly increasing")
            good = False
        elif points[i][1] < points[i - 1][1]:
            r.fail(f"{name}[{i}]", "thrust must not decrease as the command grows (a monotone map)")
            good = False
    return tuple(points) if good else default


PAYLOAD_DROP_FIELDS: dict[str, Field] = {
    "time": _nonneg("s", "when the payload is released"),
    "delta_mass": _any("kg", "mass change at the release (negative: the vehicle gets lighter)"),
    "delta_buoyancy": _any("N", "net buoyancy change at the release (positive: upwards)"),
}
WAVES_FIELDS: dict[str, Field] = {
    "hs": _pos("m", "significant wave height"),
    "tp": _pos("s", "peak period of the wave spectrum"),
    "spectrum": _choice("wave spectrum", ("jonswap", "pierson_moskowitz")),
    "gamma": _num("JONSWAP peak enhancement factor", lo=1.0, hi=7.0),
    "n_components": _int("number of sinusoidal wave components", 1, 4096),
    "band_low": _pos("x omega_p", "lowest component frequency, as a multiple of the peak"),
    "band_high": _pos("x omega_p", "highest component frequency, as a multiple of the peak"),
    "inertia_mass": _nonneg("kg", "mass in the Froude-Krylov and added-mass wave force"),
    "gravity": _pos("m/s^2", "gravitational acceleration of the wave dispersion relation"),
}
CURRENT_FIELDS: dict[str, Field] = {
    "mean": _any("m/s", "mean vertical current (positive down)"),
    "sigma": _nonneg("m/s", "standard deviation of the current's random part"),
    "time_constant": _pos("s", "correlation time of the current's random part (first order)"),
    "hold": _pos("s", "hold of each random sample; a multiple of the integration step"),
}
SENSOR_FIELDS: dict[str, Field] = {
    "rate": _num(
        "sample rate; nan samples at every control instant",
        "Hz",
        lo=limits.RATE_MIN,
        allow_nan=True,
    ),
    "noise_std": _nonneg("m", "standard deviation of the white measurement noise"),
    "bias": _any("m", "constant offset added to every sample"),
    "quantisation": _nonneg("m", "resolution of the reading; 0 for none"),
    "delay": _nonneg(
        "s",
        "transport delay from the sample to the estimator (sensor, filter and link), rounded to "
        "whole control periods; 0 for none",
    ),
}
ESTIMATOR_KIND = _choice(
    "velocity estimator: none (the true velocity), difference, levant, kalman, model",
    ("none", "difference", "levant", "kalman", "model"),
)
ESTIMATOR_FIELDS: dict[str, Field] = {
    "lipschitz": _pos("m/s^2", "Levant differentiator: Lipschitz bound L of the velocity"),
    "lambda0": _pos("", "Levant differentiator: gain lambda0"),
    "lambda1": _pos("", "Levant differentiator: gain lambda1"),
    "jerk_psd": _pos("m^2/s^5", "constant-acceleration Kalman filter: jerk noise density"),
    "accel_psd": _nonneg("m^2/s^3", "model Kalman filter: acceleration noise density"),
    "bias_psd": _nonneg("m^2/s^5", "model Kalman filter: force-bias noise density"),
    "noise_std": _num(
        "Kalman filters: measurement noise; nan uses the run's sensor",
        "m",
        lo=0.0,
        lo_open=True,
        allow_nan=True,
    ),
    "init_std_w": _pos("m/s", "Kalman filters: initial standard deviation of the velocity"),
    "init_std_a": _pos("m/s^2", "Kalman filter: initial standard deviation of the acceleration"),
    "init_std_b": _pos("m/s^2", "model Kalman filter: initial standard deviation of the bias"),
}
SUPER_TWISTING_FIELDS: dict[str, Field] = {
    "k1": _pos("N (m/s)^-1/2", "super-twisting gain of the square-root term"),
    "k2": _pos("N/s", "super-twisting gain of the integral term"),
}
INTEGRAL_SMC_FIELDS: dict[str, Field] = {
    "initial": _choice(
        "initial integral state: zero_surface starts on the surface", ("zero_surface", "zero")
    ),
}
CASCADED_FIELDS: dict[str, Field] = {
    "kp_depth": _pos("1/s", "outer loop: depth error to heave-rate command"),
    "kp_rate": _pos("N s/m", "inner loop: proportional gain on the heave-rate error"),
    "ki_rate": _nonneg("N/m", "inner loop: integral gain on the heave-rate error"),
    "rate_max": _pos("m/s", "limit of the heave-rate command"),
    "u_limit": _pos("N", "limit of the thrust command", allow_inf=True),
    "feedforward": _flag("add the nominal model's damping and disturbance feed-forward"),
}
PLANT_FIELDS: dict[str, Field] = {
    "mass": _pos("kg", "true mass of the vehicle, added mass included"),
    "damping": _nonneg("kg/m", "true quadratic heave damping c (drag c w|w|)"),
    "mass_amplitude": _rel("relative amplitude of the sinusoidal mass variation"),
    "mass_period": _pos("s", "period of the mass variation"),
    "damping_amplitude": _rel("relative amplitude of the sinusoidal damping variation"),
    "damping_period": _pos("s", "period of the damping variation"),
    "z0": _any("m", "initial depth (positive down)"),
    "w0": _any("m/s", "initial heave velocity (positive down)"),
    "depth_limit": _pos("m", "the run stops as diverged beyond this depth"),
    "payload_drop": _sub(
        "a payload released during the run: mass and buoyancy step",
        PayloadDrop,
        PAYLOAD_DROP_FIELDS,
    ),
    "linear_damping": _nonneg("N s/m", "linear heave damping d_l (the general heave model)"),
    "net_weight": _any("N", "net weight W - B, positive sinks (the general heave model)"),
    "surface": _flag("the vehicle cannot rise above z = 0 (clamped, w = max(w, 0))"),
}
ACTUATOR_FIELDS: dict[str, Field] = {
    "thrust_max": _pos("N", "thrust saturation |u| <= thrust_max; inf: ideal", allow_inf=True),
    "rate_max": _pos("N/s", "slew-rate limit of the thrust; inf: none", allow_inf=True),
    "tau": _nonneg("s", "first-order thruster lag time constant; 0: none"),
    "deadband": _nonneg("N", "dead-zone half-width: smaller commands give no thrust"),
    "thrust_map": Field(
        lambda r, n, d: _read_thrust_map(r, n, d),
        "piecewise-linear map [[command, thrust], ...] from command to produced thrust",
        "array",
        "N",
    ),
    "curve": _choice(
        "measured thruster curve the total thrust is allocated through (none: the map above)",
        ("none", "vehicle", *CURVES),
    ),
    "thrusters": _int("thrusters sharing the vertical thrust (with a curve)", 1, 64),
    "supply_voltage": _num(
        "supply voltage at t = 0 (with a curve); a vehicle gives its battery's nominal",
        "V",
        lo=0.0,
        lo_open=True,
        allow_nan=True,
    ),
    "supply_voltage_end": _num(
        "supply voltage at the end of the run, linear in between (battery sag); nan: constant",
        "V",
        lo=0.0,
        lo_open=True,
        allow_nan=True,
    ),
    "allocation_voltage": _num(
        "voltage the allocation's inverse of the curve assumes; nan: the supply voltage",
        "V",
        lo=0.0,
        lo_open=True,
        allow_nan=True,
    ),
    "curve_blend": _nonneg(
        "N", "per thruster: below it the curve's inverse ramps through the dead-band"
    ),
}
DISTURBANCE_FIELDS: dict[str, Field] = {
    "sigma": _nonneg("N", "standard deviation of the sampled Gaussian force noise"),
    "hold": _pos("s", "each noise sample is held this long; a multiple of the integration step"),
    "bias": _any(
        "N", "constant disturbance force, positive UP (towards the surface), as in Eq. 11"
    ),
    "amplitude": _any("N", "amplitude of a sinusoidal disturbance force"),
    "period": _pos("s", "period of the sinusoidal disturbance"),
    "phase": _any("rad", "phase of the sinusoidal disturbance"),
    "bound": _num(
        "bound on |d| for the Theorem 1 check; nan: derived from the disturbance",
        "N",
        lo=0.0,
        allow_nan=True,
    ),
    "waves": _sub("wave-induced heave force (a sum of sinusoids)", Waves, WAVES_FIELDS),
    "current": _sub("vertical current: drag on the relative velocity", Current, CURRENT_FIELDS),
}
REFERENCE_FIELDS: dict[str, Field] = {
    "kind": _choice("shape of the depth reference", ("step", "smooth_step", "sine")),
    "z_start": _any("m", "step and smooth_step: depth before the step"),
    "z_final": _any("m", "step and smooth_step: depth after the step"),
    "t_step": _nonneg("s", "step and smooth_step: time of the step"),
    "tau": _pos("s", "smooth_step: time constant of the critically damped prefilter"),
    "offset": _any("m", "sine: mean depth"),
    "amplitude": _any("m", "sine: amplitude"),
    "period": _pos("s", "sine: period"),
    "phase": _any("rad", "sine: phase"),
    "rate_limit": _pos(
        "m/s", "step: largest speed of the shaped reference; inf: no shaping", allow_inf=True
    ),
    "accel_limit": _pos(
        "m/s^2",
        "step: largest acceleration of the shaped reference; inf: no shaping",
        allow_inf=True,
    ),
}
SIMULATION_FIELDS: dict[str, Field] = {
    "dt": _num("control period", "s", lo=limits.DT_MIN, hi=limits.DT_MAX),
    "t_final": _pos("s", "duration of the run"),
    "substeps": _int("RK4 integration steps per control period", 1, limits.SUBSTEPS_MAX),
    "backend": _choice("simulation backend; auto: c when built", ("auto", "python", "c")),
}
OFFSET_FIELDS: dict[str, Field] = {
    "rate": _pos(
        "N/m", "integration gain of the bias estimate (N/s per m/s of s), inside |s| < phi"
    ),
    "bias_min": _num("lower limit of the bias estimate", "N", allow_inf=True),
    "bias_max": _num("upper limit of the bias estimate", "N", allow_inf=True),
    "initial": _any("N", "bias estimate at the start of a run"),
}
NOMINAL_FIELDS: dict[str, Field] = {
    "mass": _pos("kg", "the controller's model of the mass, m_hat"),
    "damping": _nonneg("kg/m", "the controller's model of the damping, c_hat"),
    "disturbance": _any("N", "the controller's estimate of a constant disturbance, d_hat"),
    "linear_damping": _nonneg("N s/m", "the controller's model of the linear damping, d_l_hat"),
    "net_weight": _any("N", "the controller's model of the net weight W - B, net_weight_hat"),
}
PID_FIELDS: dict[str, Field] = {
    "kp": _nonneg("N/m", "proportional gain"),
    "ki": _nonneg("N/(m s)", "integral gain"),
    "kd": _nonneg("N s/m", "derivative gain (on the heave-rate error)"),
    "u_limit": _pos("N", "output limit; integration stops while it saturates", allow_inf=True),
}
CONTROLLER_FIELDS: dict[str, Field] = {
    "kind": _choice("the control law", CONTROLLER_KINDS),
    "lam": _pos("1/s", "nominal slope lambda0 of the sliding line s = e_dot + lam e"),
    "k": _pos("N", "hitting gain K; not used when [controller.gain] is on"),
    "phi": _pos("m/s", "boundary-layer width of the switching function"),
    "eta": _nonneg("m/s^2", "reaching margin eta of the Theorem 1 check"),
    "switching": _choice("switching function of s/phi", ("sat", "sign", "tanh")),
    "error": _choice("error convention: e = z - z_d or z_d - z", ("z_minus_zd", "zd_minus_z")),
    "gating": _choice(
        "when the intercept tuner acts: e e_dot > 0 now, at t = 0, or always",
        ("current", "initial", "always"),
    ),
}
TUNER_FIELDS: dict[str, Field] = {
    "enabled": Field(None, "false switches the tuner off", "boolean"),
    "file": Field(None, "a fuzzylite FLL or MATLAB .fis file holding the tuner", "string"),
    "inputs": Field(
        None, "per input: range (half-width of N/Z/P) and optional terms (memberships)", "table"
    ),
    "singletons": Field(None, "value of each output term (unit of the tuned parameter)", "table"),
    "rules": Field(None, "rule strings such as 'if s is N then k is S'", "array"),
    "conjunction": _choice("AND operator of the rules", ("min", "product")),
    "defuzzifier": _choice("defuzzification", ("weighted_average", "max_aggregation")),
    "default": Field(None, "output when no rule fires", "number"),
}
TOP_FIELDS: dict[str, Field] = {
    "name": Field(
        lambda r, n, d: r.string(n, d), "scenario name (names run directories)", "string"
    ),
    "description": Field(
        lambda r, n, d: r.string(n, d), "one line shown by fuzzysmc list", "string"
    ),
    "seed": _int("seed of the disturbance noise", 0),
}
