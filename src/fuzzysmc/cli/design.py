"""``fuzzysmc design VEHICLE``: a consistent starting design written as a scenario TOML.

Registered by :mod:`fuzzysmc.cli` (:func:`register`); user errors print ``error: ...`` on stderr and
return exit code 2 (no traceback). The output file is written under the single-file output rule
(:mod:`fuzzysmc.outfile`); without ``--out`` the scenario goes to stdout.
"""

from __future__ import annotations

import argparse
import math
import os
from collections.abc import Sequence
from pathlib import Path
from typing import Any, TextIO

from fuzzysmc.cli.options import EXIT_OK, EXIT_USAGE, add_force, add_water
from fuzzysmc.design import CONTROLLERS, DEFAULT_BAND, SHAPE_SPEED, DesignError, design
from fuzzysmc.design_rate import DESIGN_ESTIMATORS, Loop, LoopError
from fuzzysmc.outfile import write_text
from fuzzysmc.vehicles import VehicleError

__all__ = ["cmd_design", "register"]


def register(sub: Any, parents: Sequence[argparse.ArgumentParser] = ()) -> None:
    """Add ``design`` to the ``fuzzysmc`` subparsers."""
    p = sub.add_parser(
        "design",
        help="derive a starting controller design for a vehicle (a scenario TOML)",
        description="Derive a consistent starting design for VEHICLE: the slope from the terminal "
        "speed at the thrust limit, the hitting gain from the Theorem 1 bound, the fuzzy input "
        "ranges and singletons scaled to the step; written as a scenario TOML whose comments "
        "explain every derived number (fuzzysmc.design).",
        epilog="examples:\n"
        "  fuzzysmc design bluerov2_heavy --out rov.toml && fuzzysmc run rov.toml --out runs/rov\n"
        "  fuzzysmc design remus100_prestero --step 20 --controller smc\n"
        "  fuzzysmc design bluerov2_heavy --water sea --out rov_sea.toml\n"
        "  fuzzysmc design bluerov2_heavy --rate 20 --sensor-rate 10 --delay 0.15 --out rov20.toml\n",
        formatter_class=argparse.RawDescriptionHelpFormatter,
        parents=list(parents),
    )
    p.add_argument("vehicle", metavar="VEHICLE", help="shipped vehicle name or .toml file")
    p.add_argument(
        "--step", type=float, default=10.0, metavar="M", help="step from the surface (m)"
    )
    p.add_argument(
        "--controller",
        default="fsmc_all",
        choices=CONTROLLERS,
        help="controller to design (default: fsmc_all)",
    )
    add_water(p, help="water density: fresh, sea or kg/m^3 (default: the vehicle file's)")
    loop = p.add_argument_group(
        "the loop it flies in (any of these: the rate-aware design, docs/vehicles.md)"
    )
    loop.add_argument(
        "--rate", type=float, default=None, metavar="HZ", help="control rate (default 100 Hz)"
    )
    loop.add_argument(
        "--sensor-rate",
        type=float,
        default=None,
        metavar="HZ",
        help="depth sensor rate; must divide --rate (default: the control rate)",
    )
    loop.add_argument(
        "--delay", type=float, default=None, metavar="S", help="transport delay (default 0 s)"
    )
    loop.add_argument(
        "--estimator",
        default=None,
        choices=DESIGN_ESTIMATORS,
        help="heave-rate estimator (default: kalman; none: the true state)",
    )
    loop.add_argument(
        "--sensor-noise",
        type=float,
        default=None,
        metavar="M",
        help="depth sensor noise standard deviation (default 0.01 m: an MS5837-class sensor; "
        "measure yours at rest)",
    )
    loop.add_argument(
        "--jerk-psd",
        type=float,
        default=None,
        metavar="M2/S5",
        help="the kalman estimator's jerk noise density (default 0.2 m^2/s^5; smaller: a "
        "smoother, slower estimate)",
    )
    for flag, what in (("--accel-psd", "acceleration (m^2/s^3)"), ("--bias-psd", "bias (m^2/s^5)")):
        loop.add_argument(
            flag,
            type=float,
            default=None,
            metavar="PSD",
            help=f"the model estimator's {what} noise density (default 1e-3; smaller: it leans "
            "on the model more)",
        )
    loop.add_argument(
        "--pilot-gain",
        type=float,
        default=1.0,
        metavar="G",
        help="throttle gain it flies at (ArduSub's PilotGain x JS_THR_GAIN, default 1): the "
        "thrust available is the thrusters' at command +-G",
    )
    loop.add_argument(
        "--command-noise",
        type=float,
        default=math.inf,
        metavar="N",
        help="largest standard deviation of the thrust command the estimate's noise may cause "
        "while holding (default: no limit); widens the boundary layer",
    )
    loop.add_argument(
        "--shape-speed",
        type=float,
        default=SHAPE_SPEED,
        metavar="F",
        help=f"the shaped step's largest speed, a fraction of the terminal speed (default "
        f"{SHAPE_SPEED:g})",
    )
    loop.add_argument(
        "--band",
        type=float,
        default=DEFAULT_BAND,
        metavar="M",
        help=f"depth band to hold, checked against the rate (default {DEFAULT_BAND:g} m)",
    )
    loop.add_argument(
        "--linear-map",
        action="store_true",
        help="design for the linear thrust map even when the vehicle names a measured curve "
        "(default: its curve at the battery's nominal voltage, flown by the scenario)",
    )
    p.add_argument(
        "--vary",
        type=float,
        default=None,
        metavar="PCT",
        help="add a [montecarlo] section: the plant's m + m_a and d_q +-PCT %% of the vehicle's "
        "(its fit's uncertainty), the controller's model kept (default: none)",
    )
    p.add_argument("--out", type=Path, default=None, metavar="FILE", help="scenario TOML to write")
    add_force(p)
    p.set_defaults(func=cmd_design)


def _loop(args: argparse.Namespace) -> Loop | None:
    """The loop of ``--rate``, ``--sensor-rate``, ``--delay``, ``--estimator``, ``--sensor-noise``
    (None: none given)."""
    given = (args.rate, args.sensor_rate, args.delay, args.estimator, args.sensor_noise,
             args.jerk_psd, args.accel_psd, args.bias_psd)  # fmt: skip
    if all(x is None for x in given):
        return None
    noise = args.sensor_noise
    if noise is not None and not (math.isfinite(noise) and noise >= 0.0):
        raise LoopError(f"--sensor-noise: must be finite and >= 0 m, got {noise!r}")
    extra: dict[str, float] = {} if noise is None else {"noise_std": noise}
    for key in ("jerk_psd", "accel_psd", "bias_psd"):
        value = getattr(args, key)
        if value is not None:
            if not (math.isfinite(value) and value > 0.0):
                raise LoopError(f"--{key.replace('_', '-')}: must be finite and > 0, got {value!r}")
            extra[key] = value
    return Loop(
        **extra,
        rate=100.0 if args.rate is None else args.rate,
        sensor_rate=math.nan if args.sensor_rate is None else args.sensor_rate,
        delay=0.0 if args.delay is None else args.delay,
        estimator="kalman" if args.estimator is None else args.estimator,
    )


def _vehicle_ref(vehicle: str, target: Path | None) -> str | None:
    """A vehicle file's path as the scenario written to ``target`` names it: relative to
    ``target``'s folder, where the scenario loader reads it (None: a shipped name, or stdout)."""
    p = Path(vehicle)
    if target is None or not (p.suffix == ".toml" or p.is_file()):
        return None
    return Path(os.path.relpath(p.resolve(), target.resolve().parent)).as_posix()


def cmd_design(args: argparse.Namespace, out: TextIO, err: TextIO) -> int:
    """``fuzzysmc design``."""
    try:
        d = design(
            args.vehicle,
            step=args.step,
            controller=args.controller,
            water=args.water,
            loop=_loop(args),
            band=args.band,
            linear_map=args.linear_map,
            pilot_gain=args.pilot_gain,
            command_noise=args.command_noise,
            shape_speed=args.shape_speed,
            vehicle_ref=_vehicle_ref(args.vehicle, args.out),
            vary=None if args.vary is None else args.vary / 100.0,
        )
    except (DesignError, LoopError, VehicleError) as exc:
        for line in getattr(exc, "problems", None) or [str(exc)]:
            err.write(f"error: {line}\n")
        return EXIT_USAGE
    for line in d.warnings:
        err.write(f"warning: {line}\n")
    if args.out is None:
        out.write(d.text)
        return EXIT_OK
    target: Path = args.out
    write_text(target, d.text, force=args.force, inputs=[args.vehicle])  # OutputFileError: 2
    out.write(
        f"{d.scenario.name}: lam {d.lam:.4g} 1/s (lam_max {d.lam_max:.4g}, terminal speed "
        f"{d.w_terminal:.4g} m/s), K {d.k:.4g} N (Theorem 1 needs {d.k_required:.4g} N), "
        f"phi {d.phi:.4g} m/s\nwater: {d.water}\nwrote {target}\n"
    )
    return EXIT_OK
