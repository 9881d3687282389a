"""Scenario files: TOML text and files, the shipped scenarios, ``--set`` overrides."""

from __future__ import annotations

import importlib.resources
import tomllib
from collections.abc import Mapping
from pathlib import Path
from typing import Any

from fuzzysmc import paths, tomlinput
from fuzzysmc.scenario.document import Scenario, apply_overrides, scenario_from_dict
from fuzzysmc.scenario.kinds import KINDS
from fuzzysmc.scenario.specs import ScenarioError
from fuzzysmc.scenario.vehicle import assumption_lines

__all__ = [
    "blame_overrides",
    "ineffective_overrides",
    "list_scenarios",
    "load_scenario",
    "parse_override",
    "parse_scenario",
    "resolve_scenario_path",
    "scenario_assumptions",
    "shipped_dir",
]


def parse_scenario(text: str, source: str = "<string>") -> Scenario:
    """Parse and validate TOML text."""
    try:
        data = tomlinput.loads(text)
    except (tomllib.TOMLDecodeError, tomlinput.TomlInputError) as exc:
        raise ScenarioError([f"malformed TOML: {exc}"], source) from None
    return scenario_from_dict(data, source)


def shipped_dir() -> Path:
    """The folder of the shipped scenario files (inside the installed package)."""
    return Path(str(importlib.resources.files("fuzzysmc") / "scenarios"))


_shipped_dir = shipped_dir


def list_scenarios() -> dict[str, str]:
    """Shipped scenario names → one-line descriptions."""
    out: dict[str, str] = {}
    for p in sorted(_shipped_dir().glob("*.toml")):
        with p.open("rb") as fh:
            data = tomllib.load(fh)
        out[p.stem] = (
            str(data.get("description", "")).strip().splitlines()[0]
            if data.get("description")
            else ""
        )
    return out


def resolve_scenario_path(name_or_path: str | Path) -> Path:
    """A shipped scenario name or a file path → the file; raises ScenarioError when neither."""
    if "\0" in str(name_or_path):
        raise ScenarioError([f"no such scenario file: {str(name_or_path)!r} (holds a NUL)"])
    p = Path(name_or_path)
    if p.suffix == ".toml" or p.is_file():
        if not p.is_file():
            raise ScenarioError([f"no such scenario file: {str(p)!r}"])
        return p
    shipped = _shipped_dir() / f"{name_or_path}.toml"
    if paths.name_problem(str(name_or_path)) is None and shipped.is_file():
        return shipped  # a shipped name wins over a local directory of that name
    if p.is_dir():
        raise ScenarioError([f"{str(p)!r} is a directory, not a scenario (.toml) file"])
    names = ", ".join(list_scenarios())
    raise ScenarioError([f"unknown scenario {str(name_or_path)!r} (shipped: {names})"])


def ineffective_overrides(sc: Scenario, overrides: Mapping[str, Any]) -> list[str]:
    """Problems (``"key: message"``) for overrides that the scenario's controller never uses, each
    naming what to set instead; empty when every override acts.

    Examples
    --------
    >>> sc = load_scenario("paper_case1_fsmc_all")
    >>> ineffective_overrides(sc, {"controller.k": 30.0})[0].split(":")[0]
    'controller.k'
    """
    c = sc.controller
    out = []
    if "controller.k" in overrides:
        k = f"controller.k: {overrides['controller.k']!r} is not used"
        info = KINDS[c.kind]
        if info.takes_tuners and c.gain is not None:
            terms = ", ".join(f"{t} = {v:g}" for t, v in c.gain.singletons)
            first = c.gain.singletons[0][0]
            out.append(
                f"{k} while the gain tuner [controller.gain] is on: the hitting gain comes from "
                f"controller.gain.singletons ({terms} N); set those instead (e.g. --set "
                f"controller.gain.singletons.{first}=30), or switch the tuner off with "
                "controller.gain.enabled=false"
            )
        elif not info.has_switching_gain:
            out.append(f"{k} by kind = {c.kind!r}; its gains are controller.{info.section}.*")
    if "controller.gating" in overrides and c.intercept is None:
        out.append(
            f"controller.gating: {overrides['controller.gating']!r} is not used without the "
            "intercept tuner [controller.intercept]"
        )
    return out


def load_scenario(
    name_or_path: str | Path,
    overrides: Mapping[str, Any] | None = None,
    *,
    allow_unused: bool = False,
) -> Scenario:
    """Load a shipped scenario by name (``"paper_case1_smc"``) or a TOML file by path; a
    relative ``vehicle = "file.toml"`` in it is read from the scenario file's folder.

    Parameters
    ----------
    name_or_path
        Shipped name (see :func:`list_scenarios`) or path to a ``.toml`` file.
    overrides
        Dotted keys → values applied before validation, e.g. ``{"disturbance.sigma": 0.0}``.
    allow_unused
        Accept overrides the controller does not use (:func:`ineffective_overrides`), e.g. when
        the same overrides go to scenarios of several controllers; by default they are errors.

    Raises
    ------
    ScenarioError
        Malformed TOML, unknown keys, wrong types, non-finite or non-physical values, bad rules,
        or an override that has no effect (unless ``allow_unused``).
    """
    path = resolve_scenario_path(name_or_path)
    try:
        text = path.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as exc:
        raise ScenarioError([f"cannot read: {exc}"], str(path)) from None
    try:
        data = tomlinput.loads(text)
    except (tomllib.TOMLDecodeError, tomlinput.TomlInputError) as exc:
        raise ScenarioError([f"malformed TOML: {exc}"], str(path)) from None
    base = path.parent  # a relative vehicle path is read from the scenario file's folder
    if not overrides:
        return scenario_from_dict(data, str(path), base)
    try:
        sc = scenario_from_dict(apply_overrides(data, overrides, source=str(path)), str(path), base)
    except ScenarioError as exc:
        raise blame_overrides(exc, overrides, str(name_or_path)) from None
    if not allow_unused:
        problems = ineffective_overrides(sc, overrides)
        if problems:
            raise ScenarioError(problems, f"--set on {name_or_path}")
    return sc


def blame_overrides(
    exc: ScenarioError, overrides: Mapping[str, Any], scenario: str
) -> ScenarioError:
    """``exc`` blamed on the ``--set`` option where its problems are about an override (the key,
    a table above it or a key below it): when every problem is, the error's source is
    ``--set on SCENARIO`` instead of the scenario file; otherwise each such problem ends with
    ``(from --set)``. The problems keep their ``"dotted.key: message"`` form.

    Examples
    --------
    >>> e = ScenarioError(["controller.kk: unknown key", "plant.mass: must be > 0"], "a.toml")
    >>> blame_overrides(e, {"controller.kk": 3}, "a.toml").problems[0]
    'controller.kk: unknown key (from --set)'
    >>> str(blame_overrides(ScenarioError(["controller.kk: unknown key"]), {"controller.kk": 3}, "a"))
    '--set on a: controller.kk: unknown key'
    """
    keys = [str(k) for k in overrides]

    def ours(problem: str) -> bool:
        key = problem.split(":", 1)[0].strip()
        return any(key == k or key.startswith(k + ".") or k.startswith(key + ".") for k in keys)

    if all(ours(p) for p in exc.problems):
        return ScenarioError(exc.problems, f"--set on {scenario}")
    marked = [f"{p} (from --set)" if ours(p) else p for p in exc.problems]
    return ScenarioError(marked, exc.source)


def scenario_assumptions(
    name_or_path: str | Path, overrides: Mapping[str, Any] | None = None
) -> list[str]:
    """What a (valid) scenario assumes, one line each, for ``fuzzysmc validate``: its vehicle's
    water and net weight, and the sign of the disturbance
    (:func:`fuzzysmc.scenario.vehicle.assumption_lines`).

    Examples
    --------
    >>> scenario_assumptions("paper_case1_smc")[1].startswith("disturbance d is positive UP")
    True
    """
    path = resolve_scenario_path(name_or_path)
    data = tomlinput.loads(path.read_text(encoding="utf-8"))
    if overrides:
        data = apply_overrides(data, overrides, source=str(path))
    return assumption_lines(data, path.parent)


def parse_override(text: str) -> tuple[str, Any]:
    """``"key.path=value"`` → ``("key.path", value)``; the value is read as TOML (``30``, ``"tanh"``,
    ``inf``, ``[1, 2]``), and a bare word that is not TOML is taken as a string."""
    key, sep, raw = text.partition("=")
    key = key.strip()
    if not sep or not key:
        raise ScenarioError([f"--set {text!r}: expected key=value"])
    raw = raw.strip()
    try:
        value = tomlinput.loads(f"v = {raw}")["v"]
    except tomllib.TOMLDecodeError:
        value = raw
    except tomlinput.TomlInputError as exc:
        raise ScenarioError([f"--set {key}: {exc}"]) from None
    return key, value
