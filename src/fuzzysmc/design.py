"""A consistent starting design of a depth controller for a vehicle (``fuzzysmc design``).

From the vehicle's heave model and thrusters (``docs/vehicles.md``) and the size ``Δz`` of a step,
every number follows from the two limits of Theorem 1 (``fuzzysmc.theorem``):

* **slope** ``λ``: a step starts on the sliding line at the speed ``λ Δz``; the thrusters can hold
  at most the terminal speed ``w∞`` at full thrust in that direction (``d_l w + d_q w|w| =
  T_max + (W - B)``). The largest slope is ``λ_max = f w∞ / Δz`` with ``f = SPEED_FRACTION``, so
  that at the start of the slide the drag takes about ``f²`` of the thrust and the rest is left to
  the hitting gain and the deceleration; the nominal ``λ`` (the middle singleton) is ``2/3 λ_max``,
  the paper's ratio (0.2 of 0.3 1/s);
* **hitting gain** ``K``: the model of the vehicle is the controller's (the nominal model is the
  vehicle's, so the mismatch terms vanish), so Theorem 1 needs ``K >= δ + m_max η`` with ``δ`` the
  disturbance bound; the design takes ``K = GAIN_FACTOR`` times that, and the gain singletons
  ``K, 1.5 K, 2 K`` (the paper's 10/20/30 N pattern shifted so that the smallest meets the bound);
* **fuzzy input ranges** scale with the manoeuvre: ``e`` over ``Δz``, ``e_dot`` and ``s`` over the
  nominal sliding speed ``λ Δz`` (the paper: 10 m and 2 m/s for ``0.2 · 10``); the intercept
  singletons are ``±0.25`` of the ``e_dot`` range (the paper's ±0.5 m/s of 2 m/s);
* **boundary layer** ``φ``: 5 % of the nominal sliding speed (at least 0.01 m/s, the paper's), but
  small enough for the thrusters' dead-band: holding the depth needs the command ``u_hold`` (the
  dead-band edge plus ``|W - B|``), which the saturated law gives only at ``s = φ u_hold / K``, a
  depth offset ``s/λ``; ``φ <= 0.01 Δz λ K / u_hold`` keeps it within 1 % of the step;
* **disturbance**: white noise of ``DISTURBANCE_FRACTION`` of the full thrust (the paper's 5 N of
  its 400 N step thrust is 1.25 %), held 0.1 s;
* **duration**: ``6/λ`` (the exponential slide reaches 0.25 % of ``Δz``) plus 10 s.

A vehicle with ideal thrusters (the ``paper`` vehicle) has no terminal-speed limit: the paper's
``λ_max = 0.3 1/s`` is kept.

**For the rate it flies** (a :class:`~fuzzysmc.design_rate.Loop`: ``--rate``, ``--sensor-rate``,
``--delay``, ``--estimator``), the design is instead (docs/vehicles.md):

* **reference shaping**: the step is rate- and acceleration-limited to ``SHAPE_SPEED`` of the
  terminal speed and ``SHAPE_ACCEL`` of the full-thrust acceleration ``T_down / m``, so ``λ`` no
  longer depends on the step size;
* **hitting gain**: the Theorem 1 gain as above plus the wider dead-band edge (outside the layer
  the bias estimate is frozen, so the switching term alone must cross the dead-band);
* **thrusters**: a vehicle that names a measured curve is designed for it at the battery's nominal
  voltage and the scenario flies it (:mod:`fuzzysmc.design_curve`: full thrust, the allocation's
  edge, the blend that keeps the layer's thrust noise inside the dead-band); ``linear_map`` keeps
  the linear map;
* **delay**: written into the ``[sensor]`` table, so the simulation applies it;
* **boundary layer**: inside the layer the law is linear with loop gain ``g = K_max / (m φ)``; the
  effective delay ``τ`` keeps it stable with margin when ``g τ <= 1/2``, so ``φ >= 2 K_max τ / m``
  (``K_max`` the largest hitting gain the law applies), and the estimator's noise stays inside it
  when ``φ >= 3 σ_w``; ``φ`` is the larger;
* **slope** ``λ = g / SLOPE_RATIO`` (the sliding motion slower than the layer's loop);
* **offset removal**: ``rate = m g² / 4`` (the layer's loop with the integrator critically
  damped), the bias limited to ``[-(T_up - K_max), T_down - K_max]`` (the switching term keeps its
  authority; no wind-up against the asymmetric thrust);
* **band check**: the depth band the loop can hold is estimated as ``3 σ_z`` (the depth
  estimate's noise) plus the quasi-sliding band of the discrete law in depth, ``K T_c / (m λ)``
  (Gao, Wang and Homaifa, IEEE Trans. Ind. Electron. 42(2), 1995), scaled by the fraction
  ``min(1, K T_c / (m φ))`` of the layer that one period at full gain crosses (a sign law: 1); a
  warning says when it exceeds the requested ``band``. An estimate, not a bound.

:func:`design` returns the scenario text (with every derivation as a comment) and checks that it
validates and passes Theorem 1.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

from fuzzysmc.design_curve import QUIET_SIGMAS, at_gain, curve_thrusters, quiet_blend
from fuzzysmc.design_lines import estimator_lines as _estimator_lines
from fuzzysmc.design_lines import gain_noise_lines as _gain_noise_lines
from fuzzysmc.design_lines import num as _g
from fuzzysmc.design_lines import tuner_lines as _tuner_lines
from fuzzysmc.design_rate import Loop, depth_noise, estimator_noise
from fuzzysmc.plants.heave import terminal_speed_n
from fuzzysmc.plants.sensors import delay_steps
from fuzzysmc.scenario import Scenario, parse_scenario
from fuzzysmc.theorem import GainCheck, check_gain
from fuzzysmc.vehicles import Vehicle, load_vehicle

__all__ = ["CONTROLLERS", "PAPER_STEP_THRUST", "Design", "DesignError", "design"]

SPEED_FRACTION = 0.7  # of the terminal speed at full thrust
GAIN_FACTOR = 1.5  # K over the Theorem 1 bound
DISTURBANCE_FRACTION = 0.0125  # noise std over the full thrust
PAPER_LAM_MAX = 0.3  # 1/s, the paper's largest slope singleton
PAPER_STEP_THRUST = 400.0  # N, the paper's 10 m step thrust: the full thrust of an ideal thruster
CONTROLLERS = ("smc", "fsmc_slope", "fsmc_intercept", "fsmc_gain", "fsmc_all")
SHAPE_SPEED = 0.5  # of the terminal speed: the shaped reference's largest speed
SHAPE_ACCEL = 0.1  # of the full-thrust acceleration T_down / m: its largest acceleration
LAYER_MARGIN = 0.5  # g tau <= this: the layer's loop gain times the effective delay
NOISE_SIGMAS = 3.0  # phi >= this many standard deviations of the heave-rate estimate
SLOPE_RATIO = 4.0  # lam = g / this
DEFAULT_BAND = 0.05  # m, the hold band the design is checked against


class DesignError(ValueError):
    """A design that cannot be made (bad step, unknown controller)."""


@dataclass(frozen=True, slots=True)
class Design:
    """A derived design: the scenario text and the numbers it was derived from (SI units)."""

    text: str
    scenario: Scenario
    w_terminal: float  # m/s
    lam_max: float  # 1/s
    lam: float  # 1/s
    k: float  # N
    k_required: float  # N
    phi: float  # m/s
    thrust_max: float  # N
    water: str = ""  # the water the net weight was derived for, and the net weight
    loop: Loop | None = None  # the loop the design is for (None: 100 Hz on the true state)
    warnings: tuple[str, ...] = ()  # what the loop cannot do (printed by the CLI)


def _water_toml(water: str | float) -> str:
    return f'"{water}"' if isinstance(water, str) else _g(float(water))


def design(
    vehicle: str | Vehicle,
    step: float = 10.0,
    controller: str = "fsmc_all",
    name: str = "",
    water: str | float | None = None,
    loop: Loop | None = None,
    band: float = DEFAULT_BAND,
    linear_map: bool = False,
    pilot_gain: float = 1.0,
    command_noise: float = math.inf,
    shape_speed: float = SHAPE_SPEED,
    vehicle_ref: str | None = None,
    vary: float | None = None,
) -> Design:
    """Derive the starting design of ``controller`` for a ``step`` (m, positive down) of ``vehicle``.

    Parameters
    ----------
    vehicle
        Shipped vehicle name, vehicle file, or a :class:`~fuzzysmc.vehicles.Vehicle`.
    step
        The step ``Δz`` from the surface (m, > 0: a descent from ``z = 0``).
    controller
        One of :data:`CONTROLLERS`.
    name
        Scenario name (default ``design_<vehicle>_<controller>``).
    water
        Water density, ``"fresh"``, ``"sea"`` or kg/m³ (:mod:`fuzzysmc.vehicles.water`), written
        as the scenario's ``water_density``; ``None``: the vehicle file's. The scenario text says
        which water the net weight was derived for either way.
    loop
        The control rate, sensor rate, delay and estimator to design for
        (:class:`~fuzzysmc.design_rate.Loop`); ``None``: 100 Hz control on the true state, the
        design above.
    band
        The depth band (m) to hold, checked against the loop's quasi-sliding band.
    linear_map
        With ``loop``, design for (and fly) the linear thrust map even when the vehicle names a
        measured thruster curve; by default such a vehicle is designed for its curve at the
        battery's nominal voltage and the scenario flies it (``[actuator] curve = "vehicle"``);
        at a ``pilot_gain`` below 1 the linear map at that gain is designed for (the MAVLink
        bridge allocates through the curve).
    pilot_gain
        The throttle gain the vehicle flies at (ArduSub's pilot gain times ``JS_THR_GAIN``, in
        ``(0, 1]``; rate-aware design only): the thrust available is the thrusters' at command
        ``±pilot_gain`` (through the measured curve, when the vehicle has one).
    command_noise
        The standard deviation (N) of the thrust command that the estimate's noise may cause
        while holding (rate-aware design only; ``inf``: no limit): widens the layer.
    shape_speed
        The shaped reference's largest speed, a fraction of the terminal speed (rate-aware
        design only).
    vehicle_ref
        The vehicle as the scenario's ``vehicle = ...`` names it (default: ``vehicle`` as given,
        or a :class:`~fuzzysmc.vehicles.Vehicle`'s name). A scenario file reads a relative vehicle
        path from its own folder: ``fuzzysmc design FILE --out OUT`` gives FILE's path relative
        to OUT's folder.
    vary
        A relative model error (e.g. ``0.1``: ±10 %): the scenario gets a ``[montecarlo]``
        section whose runs draw the plant's mass ``m + m_a`` and quadratic damping ``d_q`` from
        the vehicle's values ±``vary`` (the controller keeps the vehicle's), for
        ``fuzzysmc montecarlo`` and ``fuzzysmc tune``; ``None``: no section.

    Raises
    ------
    DesignError
        Bad step or controller, or ``water`` with a :class:`~fuzzysmc.vehicles.Vehicle` (give its
        net weight instead).
    fuzzysmc.vehicles.VehicleError
        Unknown or invalid vehicle.
    """
    if not (math.isfinite(step) and step > 0.0):
        raise DesignError(f"--step: must be finite and > 0 m, got {step!r}")
    if controller not in CONTROLLERS:
        raise DesignError(
            f"--controller: expected one of {', '.join(CONTROLLERS)}, got {controller!r}"
        )
    if not (math.isfinite(band) and band > 0.0):
        raise DesignError(f"--band: must be finite and > 0 m, got {band!r}")
    if not (math.isfinite(pilot_gain) and 0.0 < pilot_gain <= 1.0):
        raise DesignError(f"--pilot-gain: must be in (0, 1], got {pilot_gain!r}")
    if not (command_noise > 0.0):  # inf allowed: no limit
        raise DesignError(f"--command-noise: must be > 0 N, got {command_noise!r}")
    if not (math.isfinite(shape_speed) and 0.0 < shape_speed < 1.0):
        raise DesignError(f"--shape-speed: must be in (0, 1), got {shape_speed!r}")
    custom = pilot_gain != 1.0 or math.isfinite(command_noise) or shape_speed != SHAPE_SPEED
    if loop is None and custom:
        raise DesignError(
            "--pilot-gain, --command-noise, --shape-speed: need the rate-aware design (--rate)"
        )
    if isinstance(vehicle, Vehicle) and water is not None:
        raise DesignError("water: give the net weight of a Vehicle value instead of a water")
    v = vehicle if isinstance(vehicle, Vehicle) else load_vehicle(vehicle, water=water)
    if vary is not None and not (math.isfinite(vary) and 0.0 < vary < 1.0):
        raise DesignError(f"--vary: must be between 0 and 100 %, got {100.0 * vary:g} %")
    if loop is not None:
        d = _design_for_loop(
            v, vehicle, step, controller, name, water, loop, band, linear_map, pilot_gain,
            command_noise, shape_speed,
        )  # fmt: skip
        return _referred(
            _varied(d, v, vary), vehicle if isinstance(vehicle, str) else v.name, vehicle_ref
        )
    ref_name = vehicle if isinstance(vehicle, str) else v.name
    down = v.thrust_limits[1]  # N, full thrust down (the step's direction)
    ideal = math.isinf(down)
    w_t = math.inf if ideal else terminal_speed_n(down, v.d_l, v.d_q, v.net_weight)
    lam_max = PAPER_LAM_MAX if ideal else SPEED_FRACTION * w_t / step
    lam = lam_max * 2.0 / 3.0
    w_s = lam * step  # m/s, nominal sliding speed
    full = PAPER_STEP_THRUST if ideal else down  # N
    sigma = DISTURBANCE_FRACTION * full
    eta = 0.05  # m/s², the default sliding margin (controller.eta)
    k_req = 3.0 * sigma + v.mass * eta
    k = GAIN_FACTOR * k_req
    nw = v.net_weight  # N: a buoyant vehicle (W - B < 0) holds its depth with thrust down
    edge = 0.0 if ideal else v.thruster.deadband * (down if nw <= 0.0 else -v.thrust_limits[0])
    u_hold = edge + abs(nw)  # N
    phi_db = 0.01 * step * lam * k / u_hold if u_hold > 0.0 else math.inf
    phi = min(max(0.01, 0.05 * w_s), phi_db)
    t_final = math.ceil(6.0 / lam + 10.0)
    kind = "smc" if controller == "smc" else "fsmc"
    e_rng, ed_rng = step, w_s
    name = name or f"design_{v.name}_{controller}"
    lines = [
        f"# Starting design of `{controller}` for a {step:g} m step of `{v.name}`",
        "# (fuzzysmc design; every number below is derived in the comment beside it).",
        f'vehicle = "{ref_name}"  # plant, thrusters and the nominal model (docs/vehicles.md)',
        *([f"water_density = {_water_toml(water)}"] if water is not None else []),
        f"# water: {v.water} -> net weight W - B = {v.net_weight:+.4g} N (positive sinks)"
        + ("" if math.isnan(v.water_density) else '; water_density = "fresh", "sea" or kg/m^3'),
        f'name = "{name}"',
        f'description = "fuzzysmc design {v.name}: {controller}, {step:g} m step"',
        "seed = 1",
        "",
        "[plant]",
        "z0 = 0.0  # m, at the surface",
        "w0 = 0.0  # m/s",
        "",
        "[disturbance]",
        f"sigma = {_g(sigma)}  # N, {DISTURBANCE_FRACTION:g} of the full thrust {_g(full)} N "
        "(the paper: 5 N of 400 N)",
        "hold = 0.1  # s",
        "",
        "[reference]",
        'kind = "step"',
        "z_start = 0.0  # m",
        f"z_final = {_g(step)}  # m, the step",
        "",
        "[controller]",
        f'kind = "{kind}"',
    ]
    if ideal:
        lines.append(
            f"lam = {_g(lam)}  # 1/s, 2/3 of the paper's lam_max = 0.3 1/s (ideal thrusters: "
            "no terminal-speed limit)"
        )
    else:
        lines += [
            f"# terminal speed at full thrust down: d_l w + d_q w|w| = {_g(down)} N + (W - B) "
            f"-> w_inf = {w_t:.4g} m/s",
            f"# lam_max = {SPEED_FRACTION:g} w_inf / dz = {lam_max:.4g} 1/s (the slide starts at "
            f"{SPEED_FRACTION:g} of w_inf)",
            f"lam = {_g(lam)}  # 1/s, 2/3 lam_max (the paper's 0.2 of 0.3 1/s)",
        ]
    lines += [
        f"# Theorem 1 with the vehicle's own model: K >= delta + m eta = 3 sigma + {_g(v.mass)} kg "
        f"* {eta:g} m/s^2 = {k_req:.4g} N",
        f"k = {_g(k)}  # N, {GAIN_FACTOR:g} x the bound",
        f"# holding the depth needs u_hold = dead-band edge {edge:.4g} N + |W - B| {abs(nw):.4g} N;"
        f" phi <= 0.01 dz lam K / u_hold = {phi_db:.4g} m/s keeps the offset within 1 % of dz",
        f"phi = {_g(phi)}  # m/s, min(5 % of lam dz = 0.05 x {w_s:.4g} m/s = {0.05 * w_s:.4g} m/s "
        "(>= 0.01), the dead-band bound)",
        'switching = "sat"',
        'error = "z_minus_zd"',
        "",
    ]
    lines += _tuner_lines(controller, lam_max, e_rng, ed_rng, k, "dz", "lam dz")
    lines += [
        "[simulation]",
        "dt = 0.01  # s",
        f"t_final = {_g(float(t_final))}  # s, 6/lam + 10 s: the slide reaches 0.25 % of dz",
        "substeps = 10",
        "",
    ]
    text = "\n".join(lines)
    sc, gc = _checked(text, name)
    thrust_max = sc.actuator.thrust_max
    water_line = f"{v.water}, net weight W - B = {v.net_weight:+.4g} N"
    d = Design(text, sc, w_t, lam_max, lam, k, gc.k_required, phi, thrust_max, water_line)
    return _referred(_varied(d, v, vary), ref_name, vehicle_ref)


def _varied(d: Design, v: Vehicle, vary: float | None) -> Design:
    """``d`` with the ``[montecarlo]`` section of ``vary`` (see :func:`design`)."""
    if vary is None:
        return d
    pct = f"{100.0 * vary:g} %"
    text = "\n".join(
        [
            d.text.rstrip("\n"),
            "",
            f"[montecarlo]  # the model's error: m + m_a and d_q +-{pct} (fuzzysmc design --vary)",
            "runs = 200",
            "seed = 7",
            "",
            "[montecarlo.vary]  # the plant varies; the controller keeps the vehicle's model",
            f"mass = {{ low = {_g((1.0 - vary) * v.mass)}, high = {_g((1.0 + vary) * v.mass)}, "
            f'profile = "constant" }}  # kg, m + m_a = {_g(v.mass)} +-{pct}',
            f"damping = {{ low = {_g((1.0 - vary) * v.d_q)}, high = {_g((1.0 + vary) * v.d_q)}, "
            f'profile = "constant" }}  # N s^2/m^2, d_q = {_g(v.d_q)} +-{pct}',
            'seed = "per_run"',
            "",
        ]
    )
    sc, _ = _checked(text, d.scenario.name)
    return dataclasses.replace(d, text=text, scenario=sc)


def _referred(d: Design, loaded_as: str, vehicle_ref: str | None) -> Design:
    """``d`` with its ``vehicle = ...`` line naming ``vehicle_ref`` (checked, the design was
    parsed with the vehicle as it was loaded, ``loaded_as``)."""
    if vehicle_ref is None or vehicle_ref == loaded_as:
        return d
    old = f'vehicle = "{loaded_as}"'
    assert old in d.text
    return dataclasses.replace(d, text=d.text.replace(old, f'vehicle = "{vehicle_ref}"', 1))


def _checked(text: str, name: str) -> tuple[Scenario, GainCheck]:
    """The design's scenario parsed and its Theorem 1 check, which it must pass."""
    sc = parse_scenario(text, source=name)
    gc = check_gain(sc)
    if gc.messages():  # a design that fails its own check is a bug of this module
        raise AssertionError("; ".join(gc.messages()))
    return sc, gc


def _design_for_loop(
    v: Vehicle,
    vehicle: str | Vehicle,
    step: float,
    controller: str,
    name: str,
    water: str | float | None,
    loop: Loop,
    band: float,
    linear_map: bool = False,
    pilot_gain: float = 1.0,
    command_noise: float = math.inf,
    shape_speed: float = SHAPE_SPEED,
) -> Design:
    """The design for the rate it flies (module docstring, second list)."""
    ref_name = vehicle if isinstance(vehicle, str) else v.name
    full = v
    v = at_gain(v, pilot_gain)
    down, up = v.thrust_limits[1], -v.thrust_limits[0]  # N, full thrust down and up
    if math.isinf(down) or math.isinf(up):
        raise DesignError(
            f"--rate: {v.name} has ideal thrusters; the rate-aware design needs thrust limits"
        )
    m = v.mass  # kg, added mass included
    gain_tuned = controller in ("fsmc_gain", "fsmc_all")
    tau = loop.effective_delay
    sigma_w = estimator_noise(loop)
    phi_noise = NOISE_SIGMAS * sigma_w
    sigma_z = depth_noise(loop)
    eta = 0.05  # m/s^2, the default sliding margin (controller.eta)

    def layer(edge: float, down: float) -> tuple[float, float, float, float, float]:
        """``(K_req, K, K_max, φ_delay, φ0)`` of the design whose gain adds ``edge`` (N)."""
        k_req = 3.0 * DISTURBANCE_FRACTION * down + m * eta  # 3 sigma + m eta
        k = GAIN_FACTOR * k_req + edge
        k_max = 2.0 * k if gain_tuned else k  # N, the largest gain singleton
        phi_delay = k_max * tau / (LAYER_MARGIN * m)
        return k_req, k, k_max, phi_delay, max(phi_delay, phi_noise, 0.01)

    edge = v.thruster.deadband * max(down, up)  # N, the wider dead-band edge
    edge_why = "the linear map's dead-band edge"
    act_lines: list[str] = []
    if v.curve != "linear" and not linear_map and pilot_gain == 1.0:  # the curve at the battery
        down = curve_thrusters(v)[0]  # N, full thrust down (the blend does not change it)

        def noise(e: float) -> float:  # N, the layer's thrust noise K sigma_w / phi
            _, k_e, _, _, phi_e = layer(e, down)
            return k_e * sigma_w / phi_e

        blend, (down, up, edge) = quiet_blend(v, noise)
        volts = v.battery_voltage
        edge_why = f"the edge the {v.curve} allocation leaves at {volts:g} V"
        act_lines = [
            f"[actuator]  # the {v.n_thrusters} thrusters on the measured {v.curve} curve at the "
            f"battery's {volts:g} V: {_g(down)} N down, {_g(up)} N up",
            'curve = "vehicle"',
            f"curve_blend = {_g(blend)}  # N per thruster: the allocation's dead zone {edge:.4g} N "
            f"holds {QUIET_SIGMAS:g} x the layer's thrust noise K sigma_w / phi = "
            f"{noise(edge):.4g} N (it rarely crosses zero while holding)",
            "",
        ]
    w_t = terminal_speed_n(down, v.d_l, v.d_q, v.net_weight)
    v_ref = shape_speed * w_t  # m/s
    a_ref = SHAPE_ACCEL * down / m  # m/s^2
    sigma = DISTURBANCE_FRACTION * down
    k_req, k, k_max, phi_delay, phi0 = layer(edge, down)
    lam = k_max / (m * phi0) / SLOPE_RATIO  # the sliding motion slower than the layer's loop
    # the command noise while holding, (K/phi)(sigma_w + lam sigma_z), within the budget: the
    # layer widens (softer hold), the slope stays (the sliding motion as fast as the loop allows)
    phi_cmd = k_max * (sigma_w + lam * sigma_z) / command_noise
    phi = max(phi0, phi_cmd)
    g = k_max / (m * phi)  # 1/s, the layer's loop gain
    lam_max = 1.5 * lam
    rho = m * g * g / 4.0  # N/m
    b_lo, b_hi = -(up - k_max), down - k_max
    step_frac = min(1.0, k * loop.period / (m * phi))  # of the layer one period's full gain moves
    band_qs = 3.0 * sigma_z + k * loop.period / (m * lam) * step_frac  # m
    warnings = []
    est = loop.estimator
    if band_qs > band:
        warnings.append(
            f"at {loop.rate:g} Hz the hold band 3 sigma_z + K T_c / (m lam) x min(1, K T_c / "
            f"(m phi)) = {band_qs:.3g} m is "
            f"wider than the band {band:g} m: the rate cannot hold it (raise --rate, or accept "
            "--band)"
        )
    if b_lo >= 0.0 or b_hi <= 0.0:
        warnings.append(
            f"the largest hitting gain {k_max:.4g} N leaves no thrust for the bias estimate "
            f"(range [{b_lo:.4g}, {b_hi:.4g}] N)"
        )
        b_lo, b_hi = min(b_lo, 0.0), max(b_hi, 0.0)
    if est == "none" and loop.delay > 0.0:
        warnings.append(
            f"--estimator none: the scenario flies the true state, so its --delay {loop.delay:g} s "
            "is designed for but not simulated (a [sensor] carries the delay)"
        )
    dt = loop.period
    substeps = max(1, math.ceil(dt / 0.001 - 1e-9))  # RK4 at 1 kHz or finer
    hold = max(1, round(0.1 / dt)) * dt  # s, the disturbance hold nearest 0.1 s
    t_ref = _shaped_duration(step, v_ref, a_ref)
    t_final = math.ceil(t_ref + 6.0 / lam + 30.0)
    kind = "smc" if controller == "smc" else "fsmc"
    e_rng, ed_rng = v_ref / lam, v_ref
    name = name or f"design_{v.name}_{controller}"
    lines = [
        f"# Starting design of `{controller}` for a {step:g} m step of `{v.name}` at "
        f"{loop.rate:g} Hz",
        f"# (fuzzysmc design; sensor {loop.sensor_hz:g} Hz, delay {loop.delay:g} s, estimator "
        f"{est}; every number below is derived in the comment beside it).",
        f'vehicle = "{ref_name}"  # plant, thrusters and the nominal model (docs/vehicles.md)',
        *([f"water_density = {_water_toml(water)}"] if water is not None else []),
        f"# water: {v.water} -> net weight W - B = {v.net_weight:+.4g} N (positive sinks)",
        f'name = "{name}"',
        f'description = "fuzzysmc design {v.name}: {controller}, {step:g} m step at '
        f'{loop.rate:g} Hz"',
        "seed = 1",
        "",
        "[plant]",
        "z0 = 0.0  # m, at the surface",
        "w0 = 0.0  # m/s",
        "",
        *act_lines,
        "[disturbance]",
        f"sigma = {_g(sigma)}  # N, {DISTURBANCE_FRACTION:g} of the full thrust {_g(down)} N",
        f"hold = {_g(hold)}  # s, the whole number of control periods nearest 0.1 s",
        "",
        "[reference]",
        'kind = "step"',
        "z_start = 0.0  # m",
        f"z_final = {_g(step)}  # m, the step",
        f"# terminal speed at full thrust down: d_l w + d_q w|w| = {_g(down)} N + (W - B) "
        f"-> w_inf = {w_t:.4g} m/s",
        f"rate_limit = {_g(v_ref)}  # m/s, {shape_speed:g} w_inf (shaped: lam is not tied to "
        "the step)",
        f"accel_limit = {_g(a_ref)}  # m/s^2, {SHAPE_ACCEL:g} of T_down / m = {_g(down)} N / "
        f"{_g(m)} kg",
        f"# the shaped step takes {t_ref:.4g} s",
        "",
        "[controller]",
        f'kind = "{kind}"',
        f"# Theorem 1 with the vehicle's own model: K >= delta + m eta = 3 sigma + {_g(m)} kg "
        f"* {eta:g} m/s^2 = {k_req:.4g} N",
        f"k = {_g(k)}  # N, {GAIN_FACTOR:g} x the bound + {edge_why} {edge:.4g} N "
        "(outside the layer the bias estimate waits: the switching term alone crosses the band)"
        + (f"; the gain tuner reaches K_max = 2 K = {_g(k_max)} N" if gain_tuned else ""),
        f"# effective delay tau = T_c/2 + T_s/2 + delay = {_g(0.5 * dt)} + "
        f"{_g(tau - 0.5 * dt - loop.delay)} + {_g(loop.delay)} = {tau:.4g} s; heave-rate "
        f"estimate noise sigma_w = {sigma_w:.4g} m/s ({est})",
        f"# layer: g tau <= {LAYER_MARGIN:g} -> phi >= K_max tau / ({LAYER_MARGIN:g} m) = "
        f"{phi_delay:.4g} m/s; noise inside it: phi >= {NOISE_SIGMAS:g} sigma_w = "
        f"{phi_noise:.4g} m/s",
        *_gain_noise_lines(full, v, pilot_gain, command_noise, phi_cmd),
        f"phi = {_g(phi)}  # m/s, the largest (>= 0.01); layer loop gain g = K_max / (m phi) = "
        f"{g:.4g} 1/s",
        f"lam = {_g(lam)}  # 1/s, g / {SLOPE_RATIO:g}: the sliding motion slower than the layer"
        + (f" (g of phi = {phi0:.4g} m/s, before the command-noise limit)" if phi > phi0 else ""),
        f"# hold band: 3 sigma_z (depth estimate {sigma_z:.3g} m) + the quasi-sliding band "
        f"K T_c / (m lam) x min(1, K T_c / (m phi)) = {band_qs:.4g} m (requested {band:g} m)",
        'switching = "sat"',
        'error = "z_minus_zd"',
        "",
        "[controller.offset]  # offset removal: integrates s inside the layer, fed forward",
        f"rate = {_g(rho)}  # N/m, m g^2 / 4: the layer's loop with the integrator critically "
        "damped",
        f"bias_min = {_g(b_lo)}  # N, -(T_up - K_max): the switching term keeps its authority",
        f"bias_max = {_g(b_hi)}  # N, T_down - K_max",
        "initial = 0.0  # N",
        "",
    ]
    lines += _tuner_lines(controller, lam_max, e_rng, ed_rng, k, "v_ref / lam", "v_ref")
    if est != "none":
        lines += [
            "[sensor]  # the depth sensor (default: the shipped MS5837-class one)",
            f"rate = {_g(loop.sensor_hz)}  # Hz",
            f"noise_std = {_g(loop.noise_std)}  # m",
            f"quantisation = {_g(loop.quantisation)}  # m",
            f"delay = {_g(loop.delay)}  # s, the transport delay (sensor, filter, link), simulated "
            f"as {delay_steps(loop.delay, dt)} control periods",
            "",
            "[estimator]",
            f'kind = "{est}"' if est != "imu" else 'kind = "model"  # flown: --estimator imu',
            *_estimator_lines(loop),
            "",
        ]
    lines += [
        "[simulation]",
        f"dt = {_g(dt)}  # s, {loop.rate:g} Hz control",
        f"t_final = {_g(float(t_final))}  # s, the shaped step + 6/lam + 30 s",
        f"substeps = {substeps}  # RK4 at 1 kHz or finer",
        "",
    ]
    text = "\n".join(lines)
    sc, gc = _checked(text, name)
    water_line = f"{v.water}, net weight W - B = {v.net_weight:+.4g} N"
    return Design(
        text,
        sc,
        w_t,
        lam_max,
        lam,
        k,
        gc.k_required,
        phi,
        sc.actuator.thrust_max,
        water_line,
        loop,
        tuple(warnings),
    )


def _shaped_duration(step: float, v_ref: float, a_ref: float) -> float:
    """Duration (s) of the shaped step (trapezoidal speed, :mod:`fuzzysmc.reference`)."""
    vp = min(v_ref, math.sqrt(step * a_ref))
    return 2.0 * vp / a_ref + (step - vp * vp / a_ref) / vp
