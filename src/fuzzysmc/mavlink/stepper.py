"""The controller behind the MAVLink bridge, one control period at a time.

:class:`ControllerStepper` is what :mod:`fuzzysmc.mavlink.bridge` needs of a controller: a scalar
step from the measured depth and heave rate to a thrust request. :class:`CStepper` implements it
with the C runtime through the binding (:class:`fuzzysmc.native.ControllerState` over
``fsmc_sim_ctrl_step``, the dispatcher the C backend's simulations run): what is simulated is what
flies. :class:`PythonStepper` implements it with the project's Python controllers
(:func:`fuzzysmc.build_controller`, the reference the C runtime is tested against to 1e-9), for
user-defined controllers or without the C runtime.

:class:`RateEstimator` gives the heave rate from the depth samples with the scenario's estimator
when the vehicle sends no ``vz``: the C runtime's (``fsmc_sim_est_step``, as the C backend's
simulations step it) by default, or the Python reference.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING, Literal, NamedTuple, Protocol, runtime_checkable

import numpy as np

from fuzzysmc.build import build_controller, build_estimator
from fuzzysmc.control import Controller
from fuzzysmc.cstructs import controller_config, estimator_config
from fuzzysmc.estimators import Estimator
from fuzzysmc.mavlink.imu import ImuEstimator
from fuzzysmc.mavlink.mapping import Z_MAX, Z_MIN, Z_NEUTRAL, thrust_to_z, z_to_thrust
from fuzzysmc.native import ControllerState, EstimatorState, load_library
from fuzzysmc.plan import run_spec
from fuzzysmc.plants.actuator import CURVE_BLEND
from fuzzysmc.reference import RefSample
from fuzzysmc.scenario import EstimatorSpec, Scenario
from fuzzysmc.vehicles import Vehicle

if TYPE_CHECKING:
    from fuzzysmc.native import CLib

__all__ = [
    "CStepper",
    "ControllerStepper",
    "Decision",
    "PythonStepper",
    "RateEstimator",
    "StepStatus",
    "controller_period",
    "decide",
]

StepStatus = Literal["ok", "nonfinite"]
"""``"ok"``, or ``"nonfinite"`` when the controller saw a non-finite input (its command is then 0
and the bridge sends neutral)."""


@runtime_checkable
class ControllerStepper(Protocol):
    """One depth controller, stepped once per control period (scalars, SI units)."""

    def reset(self) -> None:
        """Forget all internal state (integrators, fuzzy gates, the first-step flags)."""

    def step(
        self, t: float, z: float, w: float, z_d: float, zd_dot: float, zd_ddot: float
    ) -> tuple[float, dict[str, float], StepStatus]:
        """Thrust request (N, positive down), the controller's signals and its status.

        Parameters
        ----------
        t
            Time since control started (s).
        z, w
            Measured depth (m, positive down) and heave rate (m/s, positive down).
        z_d, zd_dot, zd_ddot
            Reference depth (m) and its derivatives (m/s, m/s²).
        """
        ...


class PythonStepper:
    """:class:`ControllerStepper` over a Python :class:`~fuzzysmc.control.Controller` (a batch of 1).

    Parameters
    ----------
    controller
        Any controller of the package (or user code) following the ``Controller`` protocol.
    """

    def __init__(self, controller: Controller) -> None:
        self.controller = controller
        self.reset()

    @classmethod
    def from_scenario(cls, scenario: Scenario, dt: float) -> PythonStepper:
        """The scenario's controller at the control period ``dt`` (s)."""
        return cls(build_controller(scenario.controller, dt))

    def reset(self) -> None:
        """Reset the controller for one run."""
        self.controller.reset(1)

    def step(
        self, t: float, z: float, w: float, z_d: float, zd_dot: float, zd_ddot: float
    ) -> tuple[float, dict[str, float], StepStatus]:
        """See :meth:`ControllerStepper.step`."""
        ref = RefSample(np.array([z_d]), np.array([zd_dot]), np.array([zd_ddot]))
        u, sig = self.controller.step(t, np.array([float(z)]), np.array([float(w)]), ref)
        signals = {k: float(v[0]) for k, v in sig.items()}
        u0 = float(u[0])
        bad = signals.get("nonfinite", 0.0) != 0.0 or not math.isfinite(u0)
        return (0.0 if bad else u0), signals, ("nonfinite" if bad else "ok")


class CStepper:
    """:class:`ControllerStepper` over the C runtime (``fsmc_sim_ctrl_init`` / ``_step``).

    The signals are those the Python controller of the same kind logs, as the C backend's
    results name them (the runtime's per-kind table), plus ``nonfinite``.

    Parameters
    ----------
    state
        The C controller (:class:`fuzzysmc.native.ControllerState`).
    kind
        The scenario's controller kind (``"fsmc"``, ``"smc"``, ``"pid"``, ...): which signals
        are returned.
    """

    def __init__(self, state: ControllerState, kind: str) -> None:
        # the signals the runtime states for the C kind, under their names in the results
        pairs = state.clib.ctrl_signals.get(state.kind)
        if pairs is None or kind not in {*state.clib.enums["fsmc_ctrl_kind_t"], "fsmc"}:
            raise ValueError(f"controller.kind = {kind!r} is not implemented by the C runtime")
        self.state = state
        self.kind = kind
        self._pairs = tuple(dict.fromkeys((*pairs, ("nonfinite", "nonfinite"))))
        self._ok = state.clib.enums["fsmc_status_t"]["ok"]
        self.reset()

    @classmethod
    def from_scenario(cls, scenario: Scenario, dt: float, lib: CLib | None = None) -> CStepper:
        """The scenario's controller on the C runtime at the control period ``dt`` (s).

        Raises :class:`fuzzysmc.native.CBackendUnavailable` without a loadable runtime and
        ``ValueError`` for a controller the runtime does not implement or rejects.
        """
        clib = lib if lib is not None else load_library()
        kinds = {*clib.enums["fsmc_ctrl_kind_t"], "fsmc"}
        kind = scenario.controller.kind
        if kind not in kinds:
            raise ValueError(f"controller.kind = {kind!r} is not implemented by the C runtime")
        return cls(ControllerState(controller_config(scenario.controller, dt), dt, clib), kind)

    def reset(self) -> None:
        """Reset the controller for one run."""
        self.state.reset()

    def step(
        self, t: float, z: float, w: float, z_d: float, zd_dot: float, zd_ddot: float
    ) -> tuple[float, dict[str, float], StepStatus]:
        """See :meth:`ControllerStepper.step`."""
        sig, code = self.state.step(t, z, w, z_d, zd_dot, zd_ddot)
        signals = {name: sig[c_name] for name, c_name in self._pairs}
        u0 = sig["u"]
        bad = code != self._ok or sig["nonfinite"] != 0.0 or not math.isfinite(u0)
        return (0.0 if bad else u0), signals, ("nonfinite" if bad else "ok")


def controller_period(rate: float) -> float:
    """The control period (s) of a command rate (Hz), checked finite and positive."""
    if not (math.isfinite(rate) and rate > 0.0):
        raise ValueError(f"rate: must be finite and > 0 Hz, got {rate!r}")
    return 1.0 / rate


class RateEstimator:
    """The heave rate from depth samples, with the scenario's ``[estimator]``.

    Called once per control period; ``fresh`` says a new depth sample arrived since the last call.
    A scenario without an estimator gets the ``difference`` estimator (``w = Δz / Δt`` between
    fresh samples). ``backend = "c"`` (the default) steps the C runtime's estimator, built as the C
    backend's simulations build it (:class:`fuzzysmc.native.EstimatorState` over
    ``fsmc_sim_est_step``); ``"python"`` the Python reference (:mod:`fuzzysmc.estimators`), which
    the C one equals to 1e-9 (``tests/parity/test_est_step.py``).

    Parameters
    ----------
    scenario
        Its ``[estimator]``, ``[sensor]`` (the filters' ``R`` when ``noise_std`` is ``nan``) and
        controller's nominal model.
    dt
        Control period (s).
    backend
        ``"c"`` or ``"python"``.
    lib
        The C library (default: :func:`fuzzysmc.native.load_library`).

    Raises
    ------
    fuzzysmc.native.CBackendUnavailable
        ``backend = "c"`` without a loadable runtime.
    """

    def __init__(
        self,
        scenario: Scenario,
        dt: float,
        backend: Literal["c", "python"] = "c",
        lib: CLib | None = None,
    ) -> None:
        spec = scenario.estimator
        if spec.kind == "none":
            spec = EstimatorSpec(kind="difference")
        self.kind = spec.kind
        self.backend = backend
        self._c: EstimatorState | None = None
        self._py: Estimator | None = None
        if backend == "c":
            cfg = estimator_config(spec, scenario.controller, [run_spec(scenario)])
            assert cfg is not None  # kind != "none"
            self._c = EstimatorState(cfg, dt, lib)
        elif backend == "python":
            self._py = build_estimator(spec, scenario.sensor, scenario.controller.nominal, dt)
        else:
            raise ValueError(f"backend: expected 'c' or 'python', got {backend!r}")
        self.reset()

    def reset(self) -> None:
        """Forget the estimator's state (the next call initialises it)."""
        if self._c is not None:
            self._c.reset()
        if self._py is not None:
            self._py.reset(1)

    def update(self, z: float, fresh: bool, u_prev: float) -> tuple[float, float]:
        """``(z_hat, w_hat)`` (m, m/s) for the depth ``z`` (m) and last thrust ``u_prev`` (N)."""
        if self._c is not None:
            out, _ = self._c.step(z, fresh, u_prev)
            return out["z_hat"], out["w_hat"]
        assert self._py is not None
        z_hat, w_hat, _ = self._py.update(
            np.array([float(z)]), np.array([bool(fresh)]), np.array([float(u_prev)])
        )
        return float(z_hat[0]), float(w_hat[0])


class Decision(NamedTuple):
    """One control period's outcome (see :func:`decide`)."""

    z_m: float  # m, the depth the controller used
    w_m: float  # m/s, the heave rate it used (vz or the estimator's)
    request: float  # N, the controller's thrust request
    signals: dict[str, float]
    z: int  # MANUAL_CONTROL.z sent
    thrust: float  # N, what z produces
    saturated: bool
    status: str  # "ok" or "controller_nonfinite"
    commanded: float = 0.0  # N, the request saturated to the vehicle's limits (the next u_prev)


def decide(
    stepper: ControllerStepper,
    estimator: RateEstimator | ImuEstimator,
    vehicle: Vehicle,
    t: float,
    ref: tuple[float, float, float],
    depth: float,
    vz: float,
    fresh: bool,
    u_prev: float,
    use_vz: bool,
    gain: float = 1.0,
    voltage: float | None = None,
    blend: float = CURVE_BLEND,
    rest: int = 0,
) -> Decision:
    """One control period of the bridge: heave rate, controller step, ``z`` command.

    Parameters
    ----------
    stepper, estimator, vehicle
        The controller, the heave-rate estimator (used when ``use_vz`` is false) and the vehicle
        whose thrust map gives ``z``.
    t
        Time since control started (s).
    ref
        ``(z_d, zd_dot, zd_ddot)`` (m, m/s, m/s²).
    depth, vz
        The latest depth sample (m) and its heave rate (m/s, ``nan`` when absent).
    fresh
        A new sample arrived since the last period.
    u_prev
        The last period's saturated command (N, its :attr:`Decision.commanded`; 0 at the first
        period and after neutral): the model-based estimator's input, as the simulation feeds it
        the actuator's saturated command.
    use_vz
        Use ``vz`` instead of the estimator.
    gain
        The vehicle's pilot gain times ``JS_THR_GAIN`` (:func:`~fuzzysmc.mavlink.mapping.thrust_to_z`):
        the authority is ``gain`` times the vehicle's thrust limits.
    voltage, blend, rest
        With ``voltage`` (V), ``z`` inverts the vehicle's measured curve (``blend``: N per
        thruster; ``rest``: the side of its dead zone a request rests on;
        :func:`~fuzzysmc.mavlink.mapping.allocate`) and the authority is the curve's at ``gain``.
    """
    if use_vz:
        z_m, w_m = depth, vz
    else:
        z_m, w_m = estimator.update(depth, fresh, u_prev)
    u, sig, st = stepper.step(t, z_m, w_m, *ref)
    if st != "ok":
        return Decision(z_m, w_m, u, sig, Z_NEUTRAL, 0.0, False, "controller_nonfinite")
    cmd = thrust_to_z(vehicle, u, gain, voltage, blend, rest)
    if voltage is None or vehicle.curve == "linear":
        lo, hi = (gain * limit for limit in vehicle.thrust_limits)
    else:
        lo, hi = (
            z_to_thrust(vehicle, Z_MAX, gain, voltage),
            z_to_thrust(vehicle, Z_MIN, gain, voltage),
        )
    commanded = min(max(u, lo), hi)
    return Decision(z_m, w_m, u, sig, cmd.z, cmd.thrust, cmd.saturated, "ok", commanded)
