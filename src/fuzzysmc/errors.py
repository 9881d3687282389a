"""The package's user-input error: one class that carries every problem found, each naming its key.

:class:`ProblemsError` is the base of :class:`~fuzzysmc.scenario.ScenarioError`,
:class:`~fuzzysmc.vehicles.VehicleError` and :class:`~fuzzysmc.identify.IdentifyError` (the CLI
prints each problem as one ``error:`` line and exits 2); :func:`did_you_mean` the hint for a
mistyped name.
"""

from __future__ import annotations

import difflib

__all__ = ["CommandError", "ProblemsError", "did_you_mean"]


class ProblemsError(ValueError):
    """Input that cannot be used; ``problems`` lists each as ``"key.path: message"``.

    Examples
    --------
    >>> str(ProblemsError(["dt: must be > 0 s, got -1"], "a.toml"))
    'a.toml: dt: must be > 0 s, got -1'
    """

    def __init__(self, problems: list[str], source: str = "") -> None:
        self.problems = list(problems)
        self.source = source
        head = f"{source}: " if source else ""
        if len(problems) == 1:
            super().__init__(head + problems[0])
        else:
            body = "\n".join(f"  - {p}" for p in problems)
            super().__init__(f"{head}{len(problems)} problems:\n{body}")


class CommandError(Exception):
    """A user error of a command: each of ``lines`` is printed as ``error: ...``, exit code 2.

    Raised by the command handlers of every ``cli*`` module; :func:`fuzzysmc.cli.main` reports it.
    """

    def __init__(self, *lines: str) -> None:
        super().__init__("\n".join(lines))
        self.lines = list(lines)


def did_you_mean(word: str, names: list[str]) -> str:
    """``"; did you mean 'k'?"`` for the name closest to a mistyped ``word`` (difflib's ratio
    >= 0.6), or ``""`` when none is close.

    Examples
    --------
    >>> did_you_mean("fsmcc", ["smc", "fsmc", "pid"])
    "; did you mean 'fsmc'?"
    >>> did_you_mean("xyz", ["smc", "fsmc"])
    ''
    """
    close = difflib.get_close_matches(word, names, n=1, cutoff=0.6)
    return f"; did you mean {close[0]!r}?" if close else ""
