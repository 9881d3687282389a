"""Command-line command of the MAVLink deployment: ``mavlink`` (``mavlink-sim``: ``cli.mavlink_sim``).

Registered by :mod:`fuzzysmc.cli` (:func:`register`). User errors print ``error: ...`` lines on stderr
and return exit code 2 (no traceback); a missing ``pymavlink`` names the ``mavlink`` extra (through
``fuzzysmc.extras``). Exit codes of ``mavlink``: 0 at ``--duration``, 3 stopped by a failsafe, 130
on SIGINT, 143 on SIGTERM (after sending neutral). The contract: ``docs/mavlink.md``.
"""

from __future__ import annotations

import argparse
import json
import math
from collections.abc import Sequence
from pathlib import Path
from typing import Any, TextIO

from fuzzysmc.cli.options import add_force, add_set, formatter, overrides
from fuzzysmc.errors import CommandError
from fuzzysmc.outfile import claim
from fuzzysmc.plants.actuator import CURVE_BLEND

__all__ = ["cmd_mavlink", "register", "vehicle_named"]

_STEPPER_TEXT = {"c": "C runtime", "python": "Python reference"}

IMU_CHOICES = ("SCALED_IMU2", "SCALED_IMU", "RAW_IMU", "HIGHRES_IMU")  # fuzzysmc.mavlink.imu's


def register(sub: Any, parents: Sequence[argparse.ArgumentParser] = ()) -> None:
    """Add ``mavlink`` to the ``fuzzysmc`` subparsers."""
    p = sub.add_parser(
        "mavlink",
        help="fly a scenario's depth controller on an ArduSub vehicle over MAVLink",
        description="Run the scenario's controller as a companion-computer depth controller: "
        "a preflight (streams requested and measured, mode and arming confirmed, the pilot gain "
        "read, depth from SCALED_PRESSURE2 zeroed at the start), then MANUAL_CONTROL z at --rate "
        "while the vehicle is armed in MANUAL or STABILIZE, failsafes (no plausible depth > 0.5 s, "
        "no heartbeat > 2 s, --max-depth, non-finite values, Ctrl-C/SIGTERM -> neutral). Never "
        "arms nor changes mode unless asked. Contract: docs/mavlink.md.",
        epilog="examples:\n"
        "  fuzzysmc design bluerov2_heavy --step 5 --out rov5.toml\n"
        "  fuzzysmc mavlink-sim bluerov2_heavy --listen udpin:127.0.0.1:14660 --ekf-delay 2 &\n"
        "  fuzzysmc mavlink rov5.toml --connect udpout:127.0.0.1:14660 --arm --duration 60\n"
        "  fuzzysmc mavlink rov5.toml --connect udpin:0.0.0.0:14550 --target 2 "
        "--max-depth 4 --log dive.csv\n"
        "exit codes: 0 done, 2 usage or refused by the preflight, 3 failsafe stop, 130 SIGINT, "
        "143 SIGTERM\n",
        formatter_class=formatter,
        parents=list(parents),
    )
    p.add_argument("scenario", metavar="SCENARIO", help="shipped scenario name or .toml file")
    p.add_argument("--connect", required=True, metavar="URL", help="pymavlink connection URL")
    p.add_argument(
        "--vehicle",
        default=None,
        metavar="VEHICLE",
        help="vehicle file giving the vertical thrust map (default: the scenario file's "
        "vehicle = ..., else bluerov2_heavy)",
    )
    p.add_argument(
        "--rate",
        type=float,
        default=20.0,
        metavar="HZ",
        help="MANUAL_CONTROL and control rate (default: 20)",
    )
    p.add_argument(
        "--duration",
        type=float,
        default=math.inf,
        metavar="S",
        help="control time before a normal stop (default: until Ctrl-C)",
    )
    p.add_argument("--log", type=Path, default=None, metavar="FILE", help="CSV log")
    p.add_argument(
        "--json",
        type=Path,
        default=None,
        metavar="FILE",
        help="summary (metrics, events, counters) as JSON",
    )
    add_force(p)
    p.add_argument(
        "--arm",
        action="store_true",
        help="arm the vehicle, confirmed by its heartbeat, retried while it boots (never without "
        "this; without it the bridge waits for the pilot to arm)",
    )
    p.add_argument(
        "--set-mode",
        default=None,
        metavar="MODE",
        help="set MANUAL or STABILIZE first, confirmed by the heartbeat (never without this)",
    )
    p.add_argument(
        "--max-depth",
        type=float,
        default=math.inf,
        metavar="M",
        help="neutral and stop below this depth (default: none)",
    )
    p.add_argument(
        "--max-speed",
        type=float,
        default=None,
        metavar="M/S",
        help="heave speed bound of the plausibility check: faster depth jumps and vz are bad "
        "data (default: twice the vehicle's terminal speed)",
    )
    p.add_argument(
        "--depth-margin",
        type=float,
        default=0.5,
        metavar="M",
        help="depths above the surface by more than this are bad data; also the slack of the "
        "jump bound (default: 0.5)",
    )
    p.add_argument(
        "--target",
        type=float,
        default=None,
        metavar="M",
        help="hold this depth instead of the scenario's reference",
    )
    p.add_argument(
        "--depth-source",
        choices=("auto", "scaled_pressure2", "global_position_int", "vfr_hud"),
        default="auto",
        help="depth message: SCALED_PRESSURE2 zeroed at the start, GLOBAL_POSITION_INT.relative_alt "
        "checked at the start, VFR_HUD.alt zeroed at the start (default auto: the pressure when it "
        "comes at the rate, else relative_alt)",
    )
    p.add_argument(
        "--start-depth",
        type=float,
        default=0.0,
        metavar="M",
        help="the vehicle's depth when the bridge starts: the pressure's zero, what relative_alt "
        "must read (default: 0, at the surface)",
    )
    p.add_argument(
        "--density",
        type=float,
        default=None,
        metavar="KG/M3",
        help="water density of the pressure depth (default: the vehicle file's)",
    )
    p.add_argument(
        "--telemetry",
        type=float,
        default=10.0,
        metavar="HZ",
        help="rate requested for the depth streams, MAV_CMD_SET_MESSAGE_INTERVAL (default: 10)",
    )
    p.add_argument(
        "--min-rate",
        type=float,
        default=None,
        metavar="HZ",
        help="refuse below this measured depth rate (default: the scenario's sensor.rate, else "
        "--telemetry)",
    )
    p.add_argument(
        "--measure",
        type=float,
        default=5.0,
        metavar="S",
        help="measurement window before control: rates, the pressure's zero (default: 5)",
    )
    p.add_argument(
        "--rate-source",
        choices=("auto", "vz", "estimator"),
        default="auto",
        help="heave rate: GLOBAL_POSITION_INT.vz or the scenario's estimator "
        "(default: vz when present)",
    )
    p.add_argument(
        "--system",
        type=int,
        default=None,
        metavar="ID",
        help="the vehicle's system id (default: the first submarine heartbeat's)",
    )
    p.add_argument(
        "--source-system",
        type=int,
        default=255,
        metavar="ID",
        help="our system id; ArduSub takes MANUAL_CONTROL from SYSID_MYGCS only (default: 255)",
    )
    p.add_argument(
        "--wait",
        type=float,
        default=30.0,
        metavar="S",
        help="time each preflight step may take: heartbeat, mode, arming, first depth (default: 30)",
    )
    p.add_argument(
        "--speed",
        type=float,
        default=1.0,
        metavar="X",
        help="clock speed factor, only against mavlink-sim --speed X or a SITL's --speedup X "
        "(default: 1)",
    )
    p.add_argument("--clock", choices=("wall", "autopilot"), default="wall",
                   help="the loop's time: the wall clock (at --speed), or the autopilot's "
                   "time_boot_ms (a SITL at --speedup X: a loaded machine does not keep its "
                   "speed) (default: wall)")  # fmt: skip
    p.add_argument("--thrust-map", choices=("linear", "curve"), default="linear",
                   help="thrust to z: the vehicle file's linear limits and dead-band, or its "
                   "measured thruster curve at the battery voltage SYS_STATUS reports "
                   "(default: linear)")  # fmt: skip
    p.add_argument(
        "--curve-blend",
        type=float,
        default=CURVE_BLEND,
        metavar="N",
        help="with --thrust-map curve: the inverse's ramp through its dead-band, N per "
        f"thruster (default: {CURVE_BLEND:g}; 0 for a dead zone known exactly, e.g. SITL's)",
    )
    p.add_argument(
        "--rest",
        type=int,
        choices=(-1, 0, 1),
        default=0,
        help="with --thrust-map curve: the side of its dead zone a small request rests "
        "on, +1 down (a buoyant vehicle), -1 up, 0 the exact inverse (default: 0)",
    )
    p.add_argument(
        "--stepper",
        choices=("c", "python"),
        default="c",
        help="the controller and the heave-rate estimator: c, the C runtime through the binding, "
        "as simulated (default); python, the Python references",
    )
    p.add_argument(
        "--estimator",
        choices=("scenario", "imu"),
        default="scenario",
        help="depth and heave-rate estimator: the scenario's [estimator] on the depth samples "
        "(default), or imu, a Kalman filter fusing the IMU's vertical acceleration with the "
        "pressure depth (docs/mavlink.md, 'The IMU filter')",
    )
    p.add_argument(
        "--imu-message",
        choices=IMU_CHOICES,
        default="SCALED_IMU2",
        help="with --estimator imu: the IMU message read (default: SCALED_IMU2)",
    )
    p.add_argument("--imu-rate", type=float, default=50.0, metavar="HZ",
                   help="with --estimator imu: the IMU and ATTITUDE streams' rate (default: 50)")  # fmt: skip
    p.add_argument("--imu-depth-noise", type=float, default=0.12, metavar="M",
                   help="with --estimator imu: the pressure depth's noise std (default: 0.12)")  # fmt: skip
    p.add_argument("--imu-accel-noise", type=float, default=0.02, metavar="M/S2",
                   help="with --estimator imu: one acceleration sample's noise std "
                   "(default: 0.02)")  # fmt: skip
    p.add_argument("--imu-bias-walk", type=float, default=0.0002, metavar="M/S2/SQRT(S)",
                   help="with --estimator imu: the accelerometer bias's random walk "
                   "(default: 0.0002)")  # fmt: skip
    add_set(p, "override a scenario key (repeatable)")
    p.set_defaults(func=cmd_mavlink)


def _scenario_vehicle(scenario: str, err: TextIO) -> str:
    """``--vehicle``'s default: the ``vehicle = ...`` of the scenario file (a relative path from
    the file's folder), else ``bluerov2_heavy``, said on ``err``."""
    from fuzzysmc import tomlinput
    from fuzzysmc.scenario import resolve_scenario_path
    from fuzzysmc.scenario.vehicle import vehicle_location

    path = resolve_scenario_path(scenario)
    try:
        named = tomlinput.loads(path.read_text(encoding="utf-8")).get("vehicle")
    except (OSError, ValueError):  # the scenario's own load reports it
        named = None
    if isinstance(named, str) and named:
        return str(vehicle_location(named, path.parent))
    err.write(f"note: {scenario} names no vehicle: --vehicle bluerov2_heavy assumed\n")
    return "bluerov2_heavy"


def vehicle_named(name: str) -> Any:
    """The vehicle ``name`` (shipped or a file); its problems as a :class:`CommandError` (exit 2)."""
    from fuzzysmc.vehicles import VehicleError, load_vehicle

    try:
        return load_vehicle(name)
    except VehicleError as exc:
        raise CommandError(*[f"{name}: {p}" for p in exc.problems]) from None
    except (OSError, ValueError) as exc:
        raise CommandError(f"vehicle {name!r}: {exc}") from None


def _finite_positive(flag: str, value: float, allow_inf: bool = False) -> None:
    ok = value > 0.0 and (math.isfinite(value) or (allow_inf and math.isinf(value)))
    if not ok:
        raise CommandError(
            f"{flag}: must be {'> 0' if allow_inf else 'finite and > 0'}, got {value}"
        )


def _fmt(x: float | None, unit: str) -> str:
    return "never" if x is None or not math.isfinite(x) else f"{x:.3f} {unit}"


def _stepper(which: str, scenario: Any, dt: float) -> Any:
    """The controller of ``--stepper``: ``c`` (the C runtime) or ``python``."""
    from fuzzysmc.mavlink import CStepper, PythonStepper
    from fuzzysmc.native import CBackendUnavailable

    if which == "python":
        return PythonStepper.from_scenario(scenario, dt)
    try:
        return CStepper.from_scenario(scenario, dt)
    except CBackendUnavailable as exc:
        raise CommandError(
            f"--stepper c: the C runtime is not available: {exc}",
            "build it (pip install -e . builds it with CMake) or fly the Python controller "
            "with --stepper python",
        ) from None
    except ValueError as exc:
        raise CommandError(f"--stepper c: {exc}; use --stepper python") from None


def _check_thruster(scenario: Any, vehicle: Any, err: TextIO) -> None:
    """Warn when the scenario simulates another thruster than ``--vehicle``'s (what flies would
    then differ from what was simulated)."""
    from fuzzysmc.scenario.vehicle import thruster_actuator

    table = thruster_actuator(vehicle).get("thrust_map")
    expected = None if table is None else tuple(tuple(float(x) for x in p) for p in table)
    if scenario.actuator.thrust_map != expected:
        err.write(
            f"warning: {scenario.name} simulates another thruster (actuator.thrust_map) than "
            f"--vehicle {vehicle.name}'s, which MANUAL_CONTROL z is mapped through\n"
        )


def _estimator(which: str, scenario: Any, dt: float, args: Any = None) -> Any:
    """The heave-rate estimator of ``--stepper`` (the C runtime's or the Python reference), or
    the IMU filter of ``--estimator imu``."""
    from fuzzysmc.mavlink import RateEstimator
    from fuzzysmc.mavlink.imu import ImuEstimator
    from fuzzysmc.native import CBackendUnavailable

    if args is not None and getattr(args, "estimator", "scenario") == "imu":
        try:
            return ImuEstimator(args.imu_depth_noise, args.imu_accel_noise, args.imu_bias_walk,
                                message=args.imu_message, rate=args.imu_rate)  # fmt: skip
        except ValueError as exc:
            raise CommandError(f"--estimator imu: {exc}") from None
    try:
        return RateEstimator(scenario, dt, backend="python" if which == "python" else "c")
    except CBackendUnavailable as exc:  # the stepper was built: not expected, but say so
        raise CommandError(f"--stepper c: the C runtime is not available: {exc}") from None
    except ValueError as exc:
        raise CommandError(f"estimator: {exc}") from None


def cmd_mavlink(args: argparse.Namespace, out: TextIO, err: TextIO) -> int:
    """``fuzzysmc mavlink``."""
    import fuzzysmc
    from fuzzysmc.mavlink import BridgeOptions, run_bridge
    from fuzzysmc.mavlink.records import write_text_atomic

    _finite_positive("--rate", args.rate)
    _finite_positive("--duration", args.duration, allow_inf=True)
    _finite_positive("--wait", args.wait)
    _finite_positive("--speed", args.speed)
    if math.isnan(args.max_depth):
        raise CommandError("--max-depth: must be a number, got nan")
    if args.max_speed is not None:
        _finite_positive("--max-speed", args.max_speed, allow_inf=True)
    if not (math.isfinite(args.depth_margin) and args.depth_margin >= 0.0):
        raise CommandError(f"--depth-margin: must be finite and >= 0 m, got {args.depth_margin}")
    if args.target is not None and not math.isfinite(args.target):
        raise CommandError(f"--target: must be finite, got {args.target}")
    if not math.isfinite(args.start_depth):
        raise CommandError(f"--start-depth: must be finite, got {args.start_depth}")
    if args.density is not None:
        _finite_positive("--density", args.density)
    _finite_positive("--telemetry", args.telemetry)
    _finite_positive("--measure", args.measure)
    if args.min_rate is not None and not (math.isfinite(args.min_rate) and args.min_rate >= 0):
        raise CommandError(f"--min-rate: must be finite and >= 0, got {args.min_rate}")
    if args.vehicle is None:
        args.vehicle = _scenario_vehicle(args.scenario, err)
    for option, path in (("--log", args.log), ("--json", args.json)):
        if path is not None:  # before the flight: a refusal comes first
            inputs = [args.scenario, *([args.vehicle] if args.vehicle else [])]
            claim(path, force=args.force, inputs=inputs, option=option)
    sc = fuzzysmc.load_scenario(args.scenario, overrides=overrides(args.overrides) or None)
    vehicle = vehicle_named(args.vehicle)
    dt = 1.0 / args.rate
    if abs(sc.simulation.dt - dt) > 1e-9 * dt:
        err.write(
            f"WARNING: {sc.name} was designed at {1.0 / sc.simulation.dt:g} Hz, "
            f"flown at --rate {args.rate:g} Hz: its boundary layer (and offset removal) "
            f"were sized for the other rate; redesign with fuzzysmc design VEHICLE --rate "
            f"{args.rate:g}\n"
        )
    _check_thruster(sc, vehicle, err)
    stepper = _stepper(args.stepper, sc, dt)
    min_rate = args.min_rate
    if min_rate is None:
        sensor_rate = sc.sensor.rate if sc.sensor is not None else math.nan
        min_rate = sensor_rate if math.isfinite(sensor_rate) else args.telemetry
    opts = BridgeOptions(
        connect=args.connect,
        rate=args.rate,
        duration=args.duration,
        max_depth=args.max_depth,
        target=args.target,
        depth_source=args.depth_source,
        start_depth=args.start_depth,
        density=args.density,
        telemetry=args.telemetry,
        min_rate=min_rate,
        measure=args.measure,
        rate_source=args.rate_source,
        arm=args.arm,
        set_mode=args.set_mode,
        system=args.system,
        source_system=args.source_system,
        wait=args.wait,
        speed=args.speed,
        clock=args.clock,
        thrust_map=args.thrust_map,
        blend=args.curve_blend,
        rest=args.rest,
        max_speed=args.max_speed,
        depth_margin=args.depth_margin,
        log=args.log,
    )
    try:
        res = run_bridge(
            opts,
            stepper,
            _estimator(args.stepper, sc, dt, args),
            vehicle,
            sc.reference,
            err,
        )
    except ValueError as exc:
        raise CommandError(str(exc)) from None
    metrics = res.log.metrics(sc.reference, dt, sc.controller.phi) if args.target is None else None
    rows = res.log.rows
    n_sat = sum(r[7] for r in rows)
    c = res.counters
    out.write(f"mavlink: {sc.name} on {args.connect}: {res.reason} (exit {res.code})\n")
    out.write(f"  controller: {sc.controller.kind} on the {_STEPPER_TEXT[args.stepper]}\n")
    out.write(
        f"  vehicle system {res.vehicle_system}, {len(rows)} control periods at {args.rate:g} Hz, "
        f"worst tick lateness {res.max_lateness:.3f} s\n"
        f"  messages: {c['depth_samples']} depth samples, {c['heartbeats']} heartbeats, "
        f"{c['foreign']} foreign ignored, {c['bad_data']} bad data ignored\n"
        f"  implausible samples rejected: {c['implausible_above_surface']} above the surface, "
        f"{c['implausible_depth_jump']} depth jumps, {c['implausible_rate']} rates\n"
    )
    if res.rates:
        gain = "unknown" if res.gain is None else f"{res.gain:g}"
        rates = ", ".join(f"{k} {v:g} Hz" for k, v in res.rates.items())
        out.write(f"  preflight: measured {rates}; throttle gain {gain}\n")
    fails = [f"{t:.2f} s {text}" for t, text in res.events if text.startswith("failsafe")]
    out.write(f"  failsafes: {'; '.join(fails) if fails else 'none'}\n")
    if metrics is not None:
        out.write(
            f"  metrics: IAE {metrics.iae:.3f} m s, settling {_fmt(metrics.t_settle, 's')}, "
            f"band {_fmt(metrics.t_band, 's')}, overshoot {metrics.overshoot_pct:.2f} %, "
            f"peak thrust {metrics.u_peak:.1f} N, saturated {n_sat} of {len(rows)} periods\n"
        )
    if args.log is not None:
        out.write(f"  log: {args.log}\n")
    if args.json is not None:
        doc = {
            "scenario": sc.name,
            "stepper": args.stepper,
            "exit_code": res.code,
            "reason": res.reason,
            "vehicle_system": res.vehicle_system,
            "rate": args.rate,
            "periods": len(rows),
            "saturated_periods": n_sat,
            "max_lateness": res.max_lateness,
            "clock_start": res.clock_start if math.isfinite(res.clock_start) else None,
            "counters": c,
            "rates": res.rates,
            "gain": res.gain,
            "events": [[t, text] for t, text in res.events],
            "metrics": None if metrics is None else metrics.to_dict(),
        }
        write_text_atomic(args.json, json.dumps(doc, indent=2, allow_nan=False) + "\n")
    return res.code
