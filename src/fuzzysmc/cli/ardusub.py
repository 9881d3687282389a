"""Command-line commands flown on ArduSub: ``mavlink-outer`` and ``mavlink-excite``.

Registered in ``fuzzysmc.cli.COMMANDS`` by :func:`register`; thin layers over :mod:`fuzzysmc.mavlink.outer`
(the outer-loop mode: the scenario's depth trajectory as ALT_HOLD's target) and
:mod:`fuzzysmc.mavlink.manual` (an excitation manoeuvre flown in MANUAL, logged as a ``.tlog``
that ``fuzzysmc identify`` reads). Both read pressure depth from ``SCALED_PRESSURE2``, zeroed
where the command starts (start it at the surface), confirm arming and the mode by the heartbeat,
and exit 2 when they do not take. ``docs/mavlink.md`` ("ArduSub's own depth hold", "Excitation
over MAVLink").
"""

from __future__ import annotations

import argparse
import json
import math
from collections.abc import Sequence
from pathlib import Path
from typing import Any, TextIO

from fuzzysmc.cli.mavlink import vehicle_named
from fuzzysmc.cli.options import add_force, formatter
from fuzzysmc.errors import CommandError
from fuzzysmc.outfile import claim

__all__ = ["cmd_mavlink_excite", "cmd_mavlink_outer", "register"]


def _common(p: argparse.ArgumentParser) -> None:
    p.add_argument("--connect", required=True, metavar="URL", help="pymavlink URL (tcp:, udpin:)")
    p.add_argument("--rate", type=float, default=20.0, metavar="HZ",
                   help="command and stream rate on the autopilot's clock (default: 20)")  # fmt: skip
    p.add_argument("--max-depth", type=float, default=math.inf, metavar="M",
                   help="stop (MANUAL, neutral) below this depth (default: none)")  # fmt: skip
    p.add_argument("--arm", action="store_true", help="arm the vehicle (never without this)")
    p.add_argument("--wait", type=float, default=60.0, metavar="S",
                   help="wait for the heartbeat, and for arming while the autopilot boots")  # fmt: skip
    p.add_argument("--log", type=Path, default=None, metavar="FILE", help="CSV flight log")
    add_force(p)


def register(sub: Any, parents: Sequence[argparse.ArgumentParser] = ()) -> None:
    """Add ``mavlink-outer`` and ``mavlink-excite`` to the ``fuzzysmc`` subparsers."""
    p = sub.add_parser(
        "mavlink-outer",
        help="fly a scenario's depth trajectory as ArduSub ALT_HOLD's depth target",
        description="The outer-loop mode: ArduSub's own depth controller (ALT_HOLD) follows the "
        "scenario's reference, sent as SET_POSITION_TARGET_GLOBAL_INT (GLOBAL_RELATIVE_ALT_INT, "
        "only z) below the surface's relative_alt read at the start. Start at the surface.",
        epilog="example:\n  fuzzysmc mavlink-outer rov5.toml --connect tcp:127.0.0.1:5760 --arm "
        "--duration 90 --json outer.json\n",
        formatter_class=formatter,
        parents=list(parents),
    )
    p.add_argument("scenario", metavar="SCENARIO", help="scenario whose reference is flown")
    _common(p)
    p.add_argument("--duration", type=float, default=90.0, metavar="S", help="flight time (s)")
    p.add_argument("--json", type=Path, default=None, metavar="FILE", help="summary as JSON")
    p.add_argument("--vehicle", default="bluerov2_heavy", metavar="VEHICLE",
                   help="its water density gives the pressure depth (default: bluerov2_heavy)")  # fmt: skip
    p.set_defaults(func=cmd_mavlink_outer)

    p = sub.add_parser(
        "mavlink-excite",
        help="fly an identification manoeuvre on ArduSub in MANUAL, logged for fuzzysmc identify",
        description="Fly the closed-loop-safe excitation (--closed-loop: a weak depth loop plus a "
        "PRBS, as fuzzysmc excite --closed-loop) or an open-loop manoeuvre CSV written by "
        "fuzzysmc excite (--manoeuvre) as MANUAL_CONTROL z through ArduSub's pilot gain; every "
        "message received goes to --tlog, which fuzzysmc identify reads.",
        epilog="example:\n  fuzzysmc mavlink-excite bluerov2_heavy --connect tcp:127.0.0.1:5760 "
        "--arm --closed-loop --tlog excite.tlog\n"
        "  fuzzysmc identify excite.tlog --vehicle bluerov2_heavy --out mine.toml\n",
        formatter_class=formatter,
        parents=list(parents),
    )
    p.add_argument("vehicle", metavar="VEHICLE", help="the vehicle (the prior of the weak loop)")
    _common(p)
    p.add_argument("--tlog", type=Path, required=True, metavar="FILE.tlog", help="telemetry log")
    src = p.add_mutually_exclusive_group(required=True)
    src.add_argument("--closed-loop", action="store_true", help="closed-loop-safe excitation")
    src.add_argument("--manoeuvre", type=Path, metavar="FILE.csv",
                     help="open loop: the thrust column of a fuzzysmc excite CSV")  # fmt: skip
    p.add_argument("--hold-depth", type=float, default=3.5, metavar="M", help="depth held (m)")
    p.add_argument("--duration", type=float, default=80.0, metavar="S", help="length (s)")
    p.add_argument("--amplitude", type=float, default=0.3, metavar="F",
                   help="PRBS amplitude, fraction of the smaller thrust limit (default: 0.3)")  # fmt: skip
    p.add_argument("--bit", type=float, default=0.5, metavar="S", help="PRBS bit (default: 0.5)")
    p.add_argument("--omega", type=float, default=0.8, metavar="RAD/S",
                   help="the weak loop's natural frequency (default: 0.8)")  # fmt: skip
    p.add_argument("--seed", type=int, default=0, help="seed of the PRBS (default: 0)")
    p.set_defaults(func=cmd_mavlink_excite)


def _check(args: argparse.Namespace) -> None:
    if not (math.isfinite(args.rate) and args.rate > 0.0):
        raise CommandError(f"--rate: must be finite and > 0 Hz, got {args.rate}")
    if not (math.isfinite(args.duration) and args.duration > 0.0):
        raise CommandError(f"--duration: must be finite and > 0 s, got {args.duration}")
    if math.isnan(args.max_depth) or args.max_depth <= 0.0:
        raise CommandError(f"--max-depth: must be > 0 m, got {args.max_depth}")
    if not (math.isfinite(args.wait) and args.wait > 0.0):
        raise CommandError(f"--wait: must be finite and > 0 s, got {args.wait}")


def _start(args: argparse.Namespace, vehicle: Any, mode: str) -> Any:
    """An open session: streams requested, depth zeroed, armed (``--arm``) in ``mode``."""
    from fuzzysmc.mavlink.session import ArduSubSession, SessionError, StreamRates

    s = ArduSubSession(args.connect, vehicle)
    try:
        s.open(wait=args.wait)
        s.request_streams(StreamRates(args.rate, args.rate, args.rate))
        s.zero_depth()
        if args.arm:
            s.arm(wait=args.wait)
        if not s.armed:
            raise SessionError("the vehicle is disarmed (give --arm to arm it)")
        s.set_mode(mode)
    except (SessionError, ValueError) as exc:
        s.close()
        raise CommandError(str(exc)) from None
    return s


def cmd_mavlink_outer(args: argparse.Namespace, out: TextIO, err: TextIO) -> int:
    """``fuzzysmc mavlink-outer``."""
    import fuzzysmc
    from fuzzysmc.mavlink.judge import judge_step
    from fuzzysmc.mavlink.outer import fly_outer
    from fuzzysmc.mavlink.records import write_text_atomic
    from fuzzysmc.mavlink.session import SessionError

    _check(args)
    for option, path in (("--log", args.log), ("--json", args.json)):
        if path is not None:
            claim(path, force=args.force, inputs=[args.scenario], option=option)
    sc = fuzzysmc.load_scenario(args.scenario)
    s = _start(args, vehicle_named(args.vehicle), "ALT_HOLD")
    try:
        res = fly_outer(s, sc.reference, args.duration, args.rate, None, args.max_depth, args.log)
    except SessionError as exc:
        raise CommandError(str(exc)) from None
    finally:
        s.close()
    ref = sc.reference
    doc: dict[str, Any] = {"scenario": sc.name, "end": res.reason, "periods": len(res.log.rows)}
    out.write(f"mavlink-outer: {sc.name} on {args.connect}: {res.reason}, "
              f"{len(res.log.rows)} periods at {args.rate:g} Hz\n")  # fmt: skip
    if ref.is_step and len(res.log.rows) > 1:
        r = judge_step(res.log.column("time"), res.log.column("depth"), res.log.column("pwm"),
                       ref.z_final, z_start=ref.z_start)  # fmt: skip
        doc["judge"] = r
        out.write(f"  IAE {r['iae_target']:.3f} m s, settling {r['settling']:.3f} s, overshoot "
                  f"{r['overshoot_pct']:.2f} %, final error {r['final_error']:.4f} m, PWM std "
                  f"{r['pwm_std']:.2f} us\n")  # fmt: skip
    if args.json is not None:
        write_text_atomic(args.json, json.dumps(doc, indent=2, default=str) + "\n")
    return 0 if res.reason == "duration" else 3


def cmd_mavlink_excite(args: argparse.Namespace, out: TextIO, err: TextIO) -> int:
    """``fuzzysmc mavlink-excite``."""
    from fuzzysmc.identify import IdentifyError, read_log
    from fuzzysmc.identify.closed_loop import ClosedLoopExcitation
    from fuzzysmc.mavlink.manual import ClosedLoopThrust, ScheduleThrust, ThrustPolicy, fly_manual
    from fuzzysmc.mavlink.session import SessionError

    _check(args)
    vehicle = vehicle_named(args.vehicle)
    for option, path in (("--log", args.log), ("--tlog", args.tlog)):
        if path is not None:
            claim(path, force=args.force, inputs=[args.vehicle], option=option)
    policy: ThrustPolicy
    try:
        if args.closed_loop:
            plan = ClosedLoopExcitation(
                vehicle, depth=args.hold_depth, omega=args.omega, amplitude=args.amplitude,
                bit=args.bit, duration=args.duration, seed=args.seed,
            )  # fmt: skip
            policy = ClosedLoopThrust(plan)
        else:
            seg = read_log(args.manoeuvre, thrust="thrust").segments[0]
            policy = ScheduleThrust([float(x) for x in seg.t - seg.t[0]],
                                    [float(x) for x in seg.u])  # fmt: skip
    except IdentifyError as exc:
        raise CommandError(*exc.problems) from None
    s = _start(args, vehicle, "MANUAL")
    try:
        s.record(args.tlog)
        res = fly_manual(s, policy, args.duration, args.rate, args.max_depth, args.log)
    except SessionError as exc:
        raise CommandError(str(exc)) from None
    finally:
        s.close()
    depth = res.log.column("depth")
    out.write(
        f"mavlink-excite: {vehicle.name} on {args.connect}: {res.reason}, {len(depth)} periods, "
        f"depth {min(depth, default=math.nan):.3g} to {max(depth, default=math.nan):.3g} m\n"
        f"wrote {args.tlog} (fuzzysmc identify {args.tlog} --vehicle {args.vehicle} ...)\n"
    )
    return 0 if res.reason == "duration" else 3
