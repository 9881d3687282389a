"""What the commands share: the exit codes, the help layout and the options several commands take.

Every option below is declared here once (its name, destination, action, metavar and default);
a command adds it with one call and may word its help for what the option means to that command
(``--set`` of ``suite`` overrides a key of every scenario). The value types ``int_at_least`` and
``name_list`` turn a bad value into argparse's usage error (exit 2) naming the option.
"""

from __future__ import annotations

import argparse
from collections.abc import Callable, Sequence
from typing import Any, get_args

from fuzzysmc.outfile import FORCE_HELP
from fuzzysmc.scenario.specs import Backend

__all__ = [
    "BACKENDS",
    "EXIT_INTERNAL",
    "EXIT_INTERRUPTED",
    "EXIT_OK",
    "EXIT_USAGE",
    "add_backend",
    "add_force",
    "add_no_figures",
    "add_resume",
    "add_set",
    "add_water",
    "add_workers",
    "debug_parent",
    "formatter",
    "int_at_least",
    "name_list",
    "overrides",
    "water_spec",
]

EXIT_OK = 0
EXIT_INTERNAL = 1
EXIT_USAGE = 2  # bad input: every user error
EXIT_INTERRUPTED = 130

#: The simulation backends a command may ask for (the scenario's ``simulation.backend`` values).
BACKENDS: tuple[str, ...] = get_args(Backend)

SET_HELP = (
    "override any scenario key (dotted path; the value is read as TOML, e.g. 30, inf, 'tanh'); "
    "repeatable"
)
BACKEND_HELP = "simulation backend (default: auto, which picks c when it is built)"


def formatter(prog: str) -> argparse.HelpFormatter:
    """The help layout of every command: descriptions and examples as written, 100 columns."""
    return argparse.RawDescriptionHelpFormatter(prog, max_help_position=30, width=100)


def debug_parent() -> argparse.ArgumentParser:
    """The parent parser of every subcommand: ``--debug`` after the command name too."""
    common = argparse.ArgumentParser(add_help=False)
    common.add_argument(
        "--debug",
        action="store_true",
        default=argparse.SUPPRESS,
        help="show the traceback of internal errors",
    )
    return common


def add_set(p: argparse.ArgumentParser, help: str = SET_HELP) -> None:
    """``--set KEY=VALUE`` (repeatable) into ``args.overrides`` (a list of strings)."""
    p.add_argument(
        "--set", dest="overrides", action="append", default=[], metavar="KEY=VALUE", help=help
    )


def overrides(items: Sequence[str]) -> dict[str, Any]:
    """The ``--set`` items as ``{dotted key: value}`` (a bad item: ScenarioError, exit 2)."""
    from fuzzysmc.scenario import parse_override

    return dict(parse_override(item) for item in items)


def add_backend(
    p: argparse.ArgumentParser, default: str | None = "auto", help: str | None = BACKEND_HELP
) -> None:
    """``--backend {auto,python,c}`` (``default=None``: the scenario's or the study's choice)."""
    p.add_argument("--backend", choices=BACKENDS, default=default, help=help)


def add_workers(
    p: argparse.ArgumentParser,
    *,
    type: Callable[[str], int],
    workers_help: str,
    scheduler_help: str,
    scheduler_metavar: str = "ADDRESS",
) -> None:
    """``--workers W`` or ``--scheduler ADDRESS`` (one of them): where Dask runs the work."""
    where = p.add_mutually_exclusive_group()
    where.add_argument("--workers", type=type, default=None, metavar="W", help=workers_help)
    where.add_argument("--scheduler", default=None, metavar=scheduler_metavar, help=scheduler_help)


def add_resume(p: argparse.ArgumentParser, help: str) -> None:
    """``--resume``: complete the interrupted work held in the output directory."""
    p.add_argument("--resume", action="store_true", help=help)


def add_force(p: argparse.ArgumentParser, help: str = FORCE_HELP) -> None:
    """``--force``: replace what the output rules would keep (``docs/cli.md``, "Output rules")."""
    p.add_argument("--force", action="store_true", help=help)


def add_no_figures(p: argparse.ArgumentParser) -> None:
    """``--no-figures``: write no figure."""
    p.add_argument("--no-figures", action="store_true", help="skip the figures")


def int_at_least(lo: int) -> Callable[[str], int]:
    """An argparse type: an integer ``>= lo``."""

    def parse(text: str) -> int:
        try:
            v = int(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"expected an integer, got {text!r}") from None
        if v < lo:
            raise argparse.ArgumentTypeError(f"must be >= {lo}, got {v}")
        return v

    return parse


def name_list(text: str) -> list[str]:
    """An argparse type: ``A,B,...`` as a list of non-empty names."""
    out = [n.strip() for n in text.split(",")]
    if not all(out):
        raise argparse.ArgumentTypeError(f"expected NAME[,NAME...], got {text!r}")
    return out


def water_spec(text: str) -> str | float:
    """An argparse type: a water, ``fresh``, ``sea`` or a density in kg/m^3, checked by
    :func:`fuzzysmc.vehicles.water.water_density` (the one parser of a water); a name stays a
    name (a scenario keeps it so), a number becomes a float."""
    from fuzzysmc.vehicles.errors import VehicleError
    from fuzzysmc.vehicles.water import water_density

    spec: str | float
    try:
        spec = float(text)
    except ValueError:
        spec = text.strip().lower()
    try:
        water_density(spec, key="water")
    except VehicleError as exc:
        raise argparse.ArgumentTypeError("; ".join(exc.problems)) from None
    return spec


def add_water(p: Any, *flags: str, help: str) -> None:
    """``--water WATER`` (or the given ``flags``) into ``args.water`` on a parser or an argument
    group ``p``: :func:`water_spec`, or ``None`` when not given."""
    p.add_argument(
        *(flags or ("--water",)), dest="water", type=water_spec, default=None, metavar="WATER",
        help=help,
    )  # fmt: skip
