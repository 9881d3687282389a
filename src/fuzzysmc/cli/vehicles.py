"""Command-line commands of the vehicle library: ``identify`` and ``excite`` (and the vehicle list).

Registered by :mod:`fuzzysmc.cli` (:func:`register`); :func:`write_vehicle_list` gives the vehicles
shown by ``fuzzysmc list``. User errors print ``error: ...`` lines on stderr and return exit code 2
(no traceback), as the rest of the CLI does. Outputs are written atomically.
"""

from __future__ import annotations

import argparse
import math
from collections.abc import Sequence
from pathlib import Path
from typing import Any, TextIO

from fuzzysmc.cli.options import EXIT_OK, add_force, add_no_figures, add_water, formatter
from fuzzysmc.errors import CommandError
from fuzzysmc.limits import MAGNITUDE_MAX, number_problem
from fuzzysmc.outfile import claim

__all__ = ["cmd_excite", "cmd_identify", "register", "write_vehicle_list"]


def register(sub: Any, parents: Sequence[argparse.ArgumentParser] = ()) -> None:
    """Add ``identify`` and ``excite`` to the ``fuzzysmc`` subparsers."""
    p = sub.add_parser(
        "identify",
        help="fit a vehicle's heave model (m + m_a, d_l, d_q, W - B) to logs",
        description="Output-error fit of the general heave model to one or more CSV logs (time, "
        "depth, thrust in N or a normalised command, optional heave speed): writes the vehicle "
        "file with 95 % intervals as sources, and a report (NRMSE on a held-out part, "
        "measured-vs-predicted and residual figures). Refuses (exit 2) when the log does not "
        "excite a parameter, and says which.",
        epilog="examples:\n"
        "  fuzzysmc excite bluerov2_heavy --out log.csv --noise 0.01\n"
        "  fuzzysmc identify log.csv --time time --depth depth --thrust command "
        "--vehicle bluerov2_heavy --out fitted.toml\n"
        "  fuzzysmc identify a.csv b.csv --thrust 'u [N]' --fix d_l=0 --out mine.toml\n",
        formatter_class=formatter,
        parents=list(parents),
    )
    p.add_argument(
        "logs",
        nargs="+",
        type=Path,
        metavar="LOG",
        help="log file(s): CSV, or ArduSub DataFlash .bin / telemetry .tlog (needs --vehicle)",
    )
    p.add_argument("--time", default="time", metavar="COL", help="time column (default: time)")
    p.add_argument("--depth", default="depth", metavar="COL", help="depth column (default: depth)")
    p.add_argument(
        "--thrust",
        default="thrust",
        metavar="COL",
        help="thrust or command column (default: thrust)",
    )
    p.add_argument("--speed", default=None, metavar="COL", help="optional heave speed column")
    p.add_argument("--segment", default=None, metavar="COL", help="optional segment id column")
    p.add_argument(
        "--thrust-unit",
        default=None,
        metavar="UNIT",
        help="unit of a thrust column without one in its header: N, kgf, or 1 for a command",
    )
    p.add_argument(
        "--vehicle",
        default=None,
        metavar="VEHICLE",
        help="vehicle (name or .toml) whose thrust map converts commands and whose thrusters "
        "the output keeps",
    )
    g = p.add_argument_group("autopilot logs (.bin, .tlog)")
    g.add_argument(
        "--depth-source",
        choices=("auto", "pressure", "ekf"),
        default="auto",
        help="depth from the external pressure sensor or the EKF (default: pressure when logged)",
    )
    g.add_argument(
        "--thrust-source",
        choices=("auto", "servo", "manual", "rpm"),
        default="auto",
        help="thrust from the motor outputs, the pilot input or the ESC rpm (T200 thrusters; "
        "default: motor outputs when logged, checked against the rpm when logged)",
    )
    g.add_argument(
        "--servos",
        default=None,
        metavar="N,N,...",
        help="vertical motor outputs, 1-based (default: 5,6 for 2 vertical thrusters, 5-8 for 4)",
    )
    g.add_argument(
        "--servo-signs",
        default=None,
        metavar="S,S,...",
        help="+1 or -1 per output: +1 when a higher output pushes down (default: ArduSub's "
        "vectored frames)",
    )
    g.add_argument(
        "--pilot-gain", type=float, default=None, help="ArduSub's JS_GAIN, for the pilot input"
    )
    add_water(
        g, "--water", "--water-density",
        help="water of the pressure depth: fresh, sea or kg/m^3 (default: the vehicle's, else sea)",
    )  # fmt: skip
    g.add_argument(
        "--from", dest="t_from", type=float, default=None, metavar="S", help="start (s since boot)"
    )
    g.add_argument(
        "--to", dest="t_to", type=float, default=None, metavar="S", help="end (s since boot)"
    )
    g.add_argument(
        "--mode",
        action="append",
        default=[],
        metavar="MODE",
        help="keep samples flown in this ArduSub mode (MANUAL, STABILIZE, ALT_HOLD, ...); repeatable",
    )
    g.add_argument(
        "--include-disarmed",
        action="store_true",
        help="keep disarmed samples (default: armed only)",
    )
    p.add_argument(
        "--fit-lag",
        action=argparse.BooleanOptionalAction,
        default=None,
        help="fit the first-order thrust lag (s) (default: for autopilot logs only)",
    )
    p.add_argument(
        "--fit-delay",
        action=argparse.BooleanOptionalAction,
        default=None,
        help="fit the transport delay (s) between logged thrust and depth (default: for autopilot "
        "logs only; otherwise the residuals are checked for one)",
    )
    p.add_argument(
        "--fix",
        action="append",
        default=[],
        metavar="NAME=VALUE",
        help="hold a parameter (mass, d_l, d_q, net_weight, lag, delay) at VALUE (SI); repeatable",
    )
    p.add_argument(
        "--holdout",
        type=float,
        default=0.2,
        metavar="FRACTION",
        help="end fraction of every segment left out of the fit and predicted (default: 0.2)",
    )
    p.add_argument(
        "--validate",
        action="append",
        default=[],
        metavar="OTHER",
        help="a separate log (.csv, .bin, .tlog; repeatable) the identified model predicts, or "
        "'descents' ('ascents'): fit the log's ascents (descents) and predict the other half; "
        "its NRMSE and residual figures join the report",
    )
    p.add_argument("--name", default=None, help="name of the identified vehicle")
    p.add_argument("--out", type=Path, required=True, metavar="VEHICLE.toml", help="vehicle file")
    p.add_argument(
        "--report",
        type=Path,
        default=None,
        metavar="DIR",
        help="report directory (default: next to --out, named <stem>_report)",
    )
    add_no_figures(p)
    add_force(p)
    p.set_defaults(func=cmd_identify)

    p = sub.add_parser(
        "excite",
        help="write a recommended identification manoeuvre (thrust steps within the limits)",
        description="Design open-loop thrust steps (several levels, both directions, coasting) "
        "within the vehicle's thrust limits and write them as CSV with the depth the vehicle's "
        "model predicts; --noise turns the prediction into a synthetic log.",
        epilog="examples:\n  fuzzysmc excite bluerov2_heavy --out manoeuvre.csv\n"
        "  fuzzysmc excite remus100_prestero --out log.csv --noise 0.01 --seed 3\n",
        formatter_class=formatter,
        parents=list(parents),
    )
    p.add_argument("vehicle", metavar="VEHICLE", help="shipped vehicle name or .toml file")
    p.add_argument("--out", type=Path, required=True, metavar="FILE.csv", help="output CSV")
    p.add_argument(
        "--levels",
        default="0.3,0.6,0.9",
        metavar="L1,L2,...",
        help="thrust levels, fractions of the maximum (default: 0.3,0.6,0.9)",
    )
    p.add_argument("--dt", type=float, default=0.1, metavar="SECONDS", help="sample period")
    p.add_argument(
        "--z-start", type=float, default=None, metavar="M",
        help="start depth (m; default: 5, and 0, the surface, with --closed-loop)",
    )  # fmt: skip
    p.add_argument(
        "--noise",
        type=float,
        default=0.0,
        metavar="M",
        help="add white depth noise of this std (m): a synthetic log (default: 0, the prediction)",
    )
    p.add_argument(
        "--seed", type=int, default=0, help="seed of the noise and the PRBS (default: 0)"
    )
    g = p.add_argument_group(
        "closed loop",
        "a weak depth loop holding --hold-depth plus a PRBS thrust (docs/vehicles.md)",
    )
    g.add_argument("--closed-loop", action="store_true", help="closed-loop-safe excitation")
    g.add_argument("--hold-depth", type=float, default=3.5, metavar="M", help="depth held (m)")
    g.add_argument("--duration", type=float, default=80.0, metavar="S", help="length (s)")
    g.add_argument(
        "--amplitude", type=float, default=0.3, metavar="F",
        help="PRBS amplitude, fraction of the smaller thrust limit (default: 0.3)",
    )  # fmt: skip
    g.add_argument("--bit", type=float, default=2.0, metavar="S", help="PRBS bit (s, default: 2)")
    g.add_argument(
        "--omega", type=float, default=0.8, metavar="RAD/S",
        help="the weak loop's natural frequency (default: 0.8)",
    )  # fmt: skip
    add_force(p)
    p.set_defaults(func=cmd_excite)


def write_vehicle_list(out: TextIO, heading: bool = True) -> None:
    """The shipped vehicles, one line each saying what the vehicle is, then the aliases (for
    ``fuzzysmc list``; ``heading=False`` for ``fuzzysmc list --vehicles``)."""
    from fuzzysmc.vehicles import ALIASES, list_vehicles

    names = list_vehicles()
    width = max((len(n) for n in (*names, *ALIASES)), default=0)
    if heading:
        out.write("\nvehicles:\n")
    for name, desc in names.items():
        out.write(f"{name:<{width}}  {desc}\n")
    for alias, target in ALIASES.items():
        out.write(f"{alias:<{width}}  = {target} (its former name, still accepted)\n")


def _user_error(exc: ValueError) -> CommandError:
    problems = getattr(exc, "problems", [str(exc)])
    source = getattr(exc, "source", "")
    head = f"{source}: " if source else ""
    return CommandError(*(head + p for p in problems))


def _parse_fix(items: Sequence[str]) -> dict[str, float]:
    out: dict[str, float] = {}
    for item in items:
        key, sep, val = item.partition("=")
        try:
            if not sep:
                raise ValueError
            out[key.strip()] = float(val)
        except ValueError:
            raise CommandError(f"--fix {item!r}: expected NAME=VALUE with a number") from None
        bad = number_problem(out[key.strip()])
        if bad is not None:
            raise CommandError(f"--fix {item!r}: {bad}")
    return out


def _numbers_list(text: str | None, option: str, kind: type[Any]) -> list[Any] | None:
    if text is None:
        return None
    try:
        return [kind(x) for x in text.split(",") if x.strip()]
    except ValueError:
        raise CommandError(
            f"{option}: expected numbers separated by commas, got {text!r}"
        ) from None


def _read_autopilot(path: Path, vehicle: Any, args: argparse.Namespace) -> Any:
    """An ArduSub log read with the command line's options (``--vehicle`` required)."""
    from fuzzysmc.identify.autopilot_log import read_autopilot_log
    from fuzzysmc.vehicles.water import water_density

    if vehicle is None:
        raise CommandError(
            f"{path.name}: an autopilot log needs --vehicle (its thrust map converts the motor "
            "outputs to newtons)"
        )
    return read_autopilot_log(
        path,
        vehicle,
        depth_source=args.depth_source,
        thrust_source=args.thrust_source,
        servos=_numbers_list(args.servos, "--servos", int),
        servo_signs=_numbers_list(args.servo_signs, "--servo-signs", float),
        pilot_gain=args.pilot_gain,
        water_density=None if args.water is None else water_density(args.water),
        t_from=args.t_from,
        t_to=args.t_to,
        modes=args.mode,
        armed_only=not args.include_disarmed,
    )


#: The ``kind`` of an identification report directory's manifest.
IDENTIFY_KIND = "fuzzysmc.identify"


def cmd_identify(args: argparse.Namespace, out: TextIO, err: TextIO) -> int:
    """``fuzzysmc identify``."""
    from fuzzysmc.identify import IdentifyError, fit, read_log
    from fuzzysmc.identify.direction import DIRECTIONS, other_direction, split_by_direction
    from fuzzysmc.identify.report import to_vehicle, write_report
    from fuzzysmc.identify.validate import validate
    from fuzzysmc.rundir import RunDirError, atomic_dir, base_manifest, check_target, write_json
    from fuzzysmc.vehicles import VehicleError, load_vehicle, write_vehicle

    if not (0.0 <= args.holdout < 0.9):
        raise CommandError(f"--holdout: must be in [0, 0.9), got {args.holdout}")
    if args.out.suffix != ".toml":
        raise CommandError(f"--out: a vehicle file ends in .toml, got {str(args.out)!r}")
    fix = _parse_fix(args.fix)
    halves = [v for v in args.validate if v in DIRECTIONS]
    files = [Path(v) for v in args.validate if v not in DIRECTIONS]
    if len(halves) > 1:
        raise CommandError(
            f"--validate: {' and '.join(halves)}: give one half (the other one is fitted)"
        )
    report_dir = (
        args.report if args.report is not None else args.out.with_name(f"{args.out.stem}_report")
    )
    inputs = [*args.logs, *([args.vehicle] if args.vehicle else [])]
    try:
        check_target(Path(report_dir), kind=IDENTIFY_KIND, inputs=[*args.logs, *files])
        claim(args.out, force=args.force, inputs=[*inputs, *files])  # before the fit
    except RunDirError as exc:
        raise CommandError(str(exc)) from None
    try:
        base = load_vehicle(args.vehicle) if args.vehicle is not None else None

        def read(p: Path) -> Any:
            if p.suffix.lower() in (".bin", ".tlog"):
                return _read_autopilot(p, base, args)
            return read_log(
                p,
                time=args.time,
                depth=args.depth,
                thrust=args.thrust,
                speed=args.speed,
                segment=args.segment,
                thrust_unit=args.thrust_unit,
                vehicle=base,
            )

        logs = [read(p) for p in args.logs]
        others = [read(p) for p in files]
        if halves:  # fit one direction of motion, predict the other
            others.insert(0, split_by_direction(logs, halves[0]))
            logs = [split_by_direction(logs, other_direction(halves[0]))]
        res = fit(
            logs, fit_lag=args.fit_lag, fit_delay=args.fit_delay, fix=fix, holdout=args.holdout
        )
        checked = validate(res, others) if others else None
        vehicle = to_vehicle(res, base, args.name or args.out.stem)
    except (VehicleError, IdentifyError) as exc:
        raise _user_error(exc) from None
    with atomic_dir(report_dir, inputs=[*args.logs, *files]) as tmp:
        write_report(res, tmp, figures=not args.no_figures, validation=checked)
        write_json(
            tmp / "manifest.json",
            base_manifest(
                IDENTIFY_KIND,
                backend="python",
                extra={
                    "logs": [str(p) for p in args.logs],
                    "validation_logs": [str(p) for p in files],
                    "validation_half": halves[0] if halves else None,
                    "vehicle_file": str(args.out),
                    "command": ["fuzzysmc", *getattr(args, "argv", [])],
                },
            ),
        )
    write_vehicle(
        args.out,
        vehicle,
        notes=f"identified by fuzzysmc identify from {res.source}",
        force=args.force,
    )
    report = report_dir / "report.md"
    out.write(f"identified {vehicle.name!r} from {res.source}:\n")
    for p in res.parameters:
        iv = "fixed" if p.fixed else f"95 % [{p.low:.5g}, {p.high:.5g}]"
        out.write(f"  {p.label:<8} {p.value:>11.5g} {p.unit:<10} {iv}\n")
    hold = "—" if math.isnan(res.nrmse_holdout) else f"{res.nrmse_holdout:.4f}"
    out.write(
        f"  NRMSE fit {res.nrmse_fit:.4f}, held out {hold}; residual RMS "
        f"{res.sigma_depth * 100:.3g} cm\n"
    )
    if checked is not None:
        out.write(
            f"  validation on {checked.source}: NRMSE {checked.nrmse_fit:.4f}, residual RMS "
            f"{checked.sigma_depth * 100:.3g} cm\n"
        )
    for n in res.notes:
        if n.startswith("warning"):
            err.write(f"{n}\n")
    out.write(f"wrote {args.out} and {report}\n")
    return EXIT_OK


def cmd_excite(args: argparse.Namespace, out: TextIO, err: TextIO) -> int:
    """``fuzzysmc excite``."""
    from fuzzysmc.identify import IdentifyError, excite, synthetic_depth, write_manoeuvre
    from fuzzysmc.identify.closed_loop import ClosedLoopExcitation, closed_loop_manoeuvre
    from fuzzysmc.vehicles import VehicleError, load_vehicle

    try:
        levels = [float(x) for x in args.levels.split(",") if x.strip()]
    except ValueError:
        raise CommandError(
            f"--levels: expected numbers separated by commas, got {args.levels!r}"
        ) from None
    if not (math.isfinite(args.noise) and 0 <= args.noise <= MAGNITUDE_MAX):
        raise CommandError(f"--noise: must be in [0, {MAGNITUDE_MAX:g}] m, got {args.noise}")
    try:
        v = load_vehicle(args.vehicle)
        claim(args.out, force=args.force, inputs=[args.vehicle])  # before the work
        if args.closed_loop:
            plan = ClosedLoopExcitation(
                v, depth=args.hold_depth, z_start=0.0 if args.z_start is None else args.z_start,
                omega=args.omega, amplitude=args.amplitude, bit=args.bit,
                duration=args.duration, seed=args.seed,
            )  # fmt: skip
            man = closed_loop_manoeuvre(plan, dt=args.dt)
        else:
            z0 = 5.0 if args.z_start is None else args.z_start
            man = excite(v, levels=levels, dt=args.dt, z_start=z0)
        depth = synthetic_depth(v, man, args.noise, args.seed)[0] if args.noise > 0 else None
    except (VehicleError, IdentifyError) as exc:
        raise _user_error(exc) from None
    write_manoeuvre(args.out, man, depth, force=args.force)
    lo, hi = float(man.thrust.min()), float(man.thrust.max())
    kind = (
        f"synthetic log (depth noise {args.noise:g} m, seed {args.seed})"
        if depth is not None
        else ("manoeuvre with the predicted depth")
    )
    out.write(
        f"{v.name}: {man.t.size} samples over {man.t[-1]:.1f} s, thrust {lo:.4g} to {hi:.4g} N, "
        f"depth {man.z.min():.3g} to {man.z.max():.3g} m\nwrote {args.out} ({kind})\n"
    )
    return EXIT_OK
