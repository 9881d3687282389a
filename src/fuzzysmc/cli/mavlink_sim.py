"""Command-line command of the MAVLink vehicle simulator: ``mavlink-sim``.

Registered by :mod:`fuzzysmc.cli` (:func:`register`). User errors print ``error: ...`` lines on stderr
and return exit code 2 (no traceback); a missing ``pymavlink`` names the ``mavlink`` extra. The
simulator's contract: ``docs/mavlink.md``.
"""

from __future__ import annotations

import argparse
import math
from collections.abc import Sequence
from pathlib import Path
from typing import Any, TextIO

from fuzzysmc.cli.mavlink import vehicle_named
from fuzzysmc.cli.options import add_force, formatter
from fuzzysmc.errors import CommandError
from fuzzysmc.outfile import claim

__all__ = ["cmd_mavlink_sim", "register"]


def register(sub: Any, parents: Sequence[argparse.ArgumentParser] = ()) -> None:
    """Add ``mavlink-sim`` to the ``fuzzysmc`` subparsers."""
    p = sub.add_parser(
        "mavlink-sim",
        help="a MAVLink vehicle simulator (the vehicle file's heave model, ArduSub-like)",
        description="Simulate a vehicle's heave behind a MAVLink endpoint: HEARTBEAT "
        "(MAV_TYPE_SUBMARINE) at 1 Hz, GLOBAL_POSITION_INT and VFR_HUD at --rate with depth "
        "noise; MANUAL_CONTROL z -> thrust through the vehicle file, held for at most 1 s.",
        epilog="examples:\n"
        "  fuzzysmc mavlink-sim bluerov2_heavy --listen udpin:127.0.0.1:14660\n"
        "  fuzzysmc mavlink-sim bluerov2_heavy --listen udpin:127.0.0.1:14660 --speed 10 "
        "--noise 0 --fault depth@20+2\n",
        formatter_class=formatter,
        parents=list(parents),
    )
    p.add_argument("vehicle", metavar="VEHICLE", help="shipped vehicle name or .toml file")
    p.add_argument("--listen", required=True, metavar="URL", help="pymavlink URL, e.g. udpin:")
    p.add_argument(
        "--speed",
        type=float,
        default=1.0,
        metavar="X",
        help="time runs X times faster than the wall clock (default: 1)",
    )
    p.add_argument(
        "--noise",
        type=float,
        default=0.01,
        metavar="M",
        help="depth noise standard deviation (default: 0.01 m)",
    )
    p.add_argument(
        "--rate",
        type=float,
        default=None,
        metavar="HZ",
        help="default rate of the three depth streams (default: ArduSub's, GLOBAL_POSITION_INT "
        "3 Hz, VFR_HUD 10 Hz, SCALED_PRESSURE2 2 Hz; the bridge requests its own)",
    )
    p.add_argument(
        "--home-alt",
        type=float,
        default=584.0,
        metavar="M",
        help="altitude above sea level of the surface (default: 584, ArduSub SITL's home)",
    )
    p.add_argument(
        "--origin-alt",
        type=float,
        default=0.0,
        metavar="M",
        help="altitude relative_alt is measured from (default: 0, as SITL reports it)",
    )
    p.add_argument("--vz-lag", type=float, default=0.3, metavar="S", help="vz lag (default: 0.3 s)")
    p.add_argument(
        "--vz-noise",
        type=float,
        default=0.02,
        metavar="M/S",
        help="vz noise standard deviation (default: 0.02 m/s)",
    )
    p.add_argument("--imu-noise", type=float, default=0.02, metavar="M/S2",
                   help="IMU vertical acceleration noise std (default: 0.02 m/s2)")  # fmt: skip
    p.add_argument("--imu-bias", type=float, default=0.05, metavar="M/S2",
                   help="IMU vertical acceleration bias (default: 0.05 m/s2)")  # fmt: skip
    p.add_argument(
        "--ekf-delay",
        type=float,
        default=18.0,
        metavar="S",
        help="EKF ready (arming allowed, altitudes set) this long after the start (default: 18)",
    )
    p.add_argument(
        "--param",
        action="append",
        default=[],
        metavar="NAME=VALUE",
        help="an autopilot parameter: JS_GAIN_DEFAULT (default 0.5), JS_THR_GAIN (default 1)",
    )
    p.add_argument(
        "--duration",
        type=float,
        default=math.inf,
        metavar="S",
        help="stop after this simulated time (default: until Ctrl-C)",
    )
    p.add_argument("--z0", type=float, default=0.0, metavar="M", help="initial depth (m)")
    p.add_argument(
        "--voltage",
        type=float,
        default=None,
        metavar="V",
        help="battery voltage sent in SYS_STATUS (1 Hz); a vehicle with a measured thruster curve "
        "then thrusts by that curve at it (default: none sent, the linear map)",
    )
    p.add_argument("--seed", type=int, default=1, help="noise seed (default: 1)")
    p.add_argument("--system", type=int, default=1, metavar="ID", help="system id (default: 1)")
    p.add_argument(
        "--fault",
        action="append",
        default=[],
        metavar="KIND@START[+DURATION]",
        help="inject a fault: depth, heartbeat, nan, foreign, jump, deep or vz (repeatable)",
    )
    p.add_argument(
        "--log",
        type=Path,
        default=None,
        metavar="FILE",
        help="CSV of every command received and telemetry sent",
    )
    add_force(p)
    p.set_defaults(func=cmd_mavlink_sim)  # fmt: skip


def cmd_mavlink_sim(args: argparse.Namespace, out: TextIO, err: TextIO) -> int:
    """``fuzzysmc mavlink-sim``."""
    from fuzzysmc.mavlink import AutopilotOptions, SimOptions, parse_fault, run_sim
    from fuzzysmc.mavlink.sim_autopilot import DEFAULT_PARAMS

    vehicle = vehicle_named(args.vehicle)
    if args.log is not None:
        claim(args.log, force=args.force, inputs=[args.vehicle], option="--log")
    try:
        faults = tuple(parse_fault(f) for f in args.fault)
        params = dict(DEFAULT_PARAMS)
        for item in args.param:
            name, sep, value = item.partition("=")
            if not sep or name not in DEFAULT_PARAMS:
                raise ValueError(f"--param {item!r}: expected NAME=VALUE with NAME one of "
                                 f"{', '.join(DEFAULT_PARAMS)}")  # fmt: skip
            try:
                params[name] = float(value)
            except ValueError:
                raise ValueError(f"--param {item!r}: VALUE must be a number") from None
        opts = SimOptions(
            listen=args.listen,
            speed=args.speed,
            noise=args.noise,
            rate=args.rate,
            home_alt=args.home_alt,
            origin_alt=args.origin_alt,
            vz_lag=args.vz_lag,
            vz_noise=args.vz_noise,
            imu_noise=args.imu_noise,
            imu_bias=args.imu_bias,
            autopilot=AutopilotOptions(ekf_delay=args.ekf_delay, params=params),
            duration=args.duration,
            z0=args.z0,
            voltage=args.voltage,
            seed=args.seed,
            system=args.system,
            faults=faults,
            log=args.log,
        )
        res = run_sim(vehicle, opts, err)
    except ValueError as exc:
        raise CommandError(str(exc)) from None
    out.write(
        f"mavlink-sim: {vehicle.name}: {res.commands} commands received, "
        f"{res.timeouts} command timeouts, {res.disarms} disarms by the input hold "
        f"(exit {res.code})\n"
    )
    return res.code
