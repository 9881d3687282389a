"""``fuzzysmc design VEHICLE``: a consistent starting design written as a scenario TOML.

Registered by :mod:`fuzzysmc.cli` (:func:`register`); user errors print ``error: ...`` on stderr and
return exit code 2 (no traceback). The output file is written under the single-file output rule
(:mod:`fuzzysmc.outfile`); without ``--out`` the scenario goes to stdout.
"""

from __future__ import annotations

import argparse
from collections.abc import Sequence
from pathlib import Path
from typing import Any, TextIO

from fuzzysmc.cli.options import EXIT_OK, EXIT_USAGE, add_force
from fuzzysmc.design import CONTROLLERS, DesignError, design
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
        "  fuzzysmc design bluerov2_heavy --water sea --out rov_sea.toml\n",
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
    p.add_argument(
        "--water",
        default=None,
        metavar="WATER",
        help="water density: fresh, sea or kg/m^3 (default: the vehicle file's)",
    )
    p.add_argument("--out", type=Path, default=None, metavar="FILE", help="scenario TOML to write")
    add_force(p)
    p.set_defaults(func=cmd_design)


def _water(args: argparse.Namespace) -> str | float | None:
    """``--water``: a name stays a string, a number becomes one (kg/m^3)."""
    if args.water is None:
        return None
    try:
        return float(args.water)
    except ValueError:
        return str(args.water)


def cmd_design(args: argparse.Namespace, out: TextIO, err: TextIO) -> int:
    """``fuzzysmc design``."""
    try:
        d = design(args.vehicle, step=args.step, controller=args.controller, water=_water(args))
    except (DesignError, VehicleError) as exc:
        for line in getattr(exc, "problems", None) or [str(exc)]:
            err.write(f"error: {line}\n")
        return EXIT_USAGE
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
