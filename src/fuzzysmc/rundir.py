"""Output directories written atomically: a run, a comparison or a whole study.

Everything is written into a temporary directory beside the target (``.NAME.XXXX.tmp``) and moved into
place with :func:`os.replace` only when complete, so an error or Ctrl-C never leaves a half-written
directory behind. Every writer holds the target's lock (:func:`output_lock`, a ``.NAME.lock`` file
beside it) for as long as it writes; a second writer is refused with the holder's pid, command and
start time. An existing target is replaced only if it is a fuzzysmc output directory of the same kind
(its ``manifest.json``), every file in it is listed in that manifest, it is none of the command's
inputs and it does not hold the current directory; anything else is refused (``docs/cli.md``).

A **run directory** holds::

    scenario.toml    the resolved scenario (every key, after --set overrides)
    result.npz       the Result arrays (traces, controller signals, scalars, meta)
    metrics.json     the metrics (names: fuzzysmc.METRIC_NAMES; NaN -> null)
    manifest.json    kind, format, package version, seed, scenario hash, backend, files, ...
    figures/         PNG and SVG figures (optional)

Examples
--------
>>> import tempfile, pathlib
>>> root = pathlib.Path(tempfile.mkdtemp())
>>> with atomic_dir(root / "out") as tmp:
...     _ = (tmp / "a.txt").write_text("hello")
>>> (root / "out" / "a.txt").read_text()
'hello'
"""

from __future__ import annotations

import datetime as _dt
import json
import os
import platform
import re
import shutil
import tempfile
from collections.abc import Callable, Iterable, Iterator, Mapping, Sequence
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from fuzzysmc._version import __version__
from fuzzysmc.jsonio import json_text
from fuzzysmc.metrics import compute_metrics, has_sliding_surface
from fuzzysmc.outlock import OutputLocked, RunDirError, absolute, os_reason, output_lock
from fuzzysmc.result import Result

__all__ = [
    "MANIFEST_NAME",
    "RUN_KIND",
    "OutputLocked",
    "RunDir",
    "RunDirError",
    "atomic_dir",
    "base_manifest",
    "check_target",
    "default_run_dir",
    "output_lock",
    "read_manifest",
    "read_run_dir",
    "scenario_toml",
    "write_json",
    "write_run_dir",
]

MANIFEST_NAME = "manifest.json"
RUN_KIND = "fuzzysmc.run"
STUDY_KIND = "fuzzysmc.montecarlo"
FORMAT_VERSION = 1


def default_run_dir(scenario_name: str, overrides: Mapping[str, Any] | None = None) -> Path:
    """Where ``fuzzysmc run`` writes without ``--out``: ``runs/NAME``, and ``runs/NAME+KIND`` when
    ``--set controller.kind=KIND`` changes the control law (the name says what ran).

    Examples
    --------
    >>> default_run_dir("paper_case1_smc").as_posix()
    'runs/paper_case1_smc'
    >>> default_run_dir("paper_case1_smc", {"controller.kind": "pid", "controller.k": 30}).as_posix()
    'runs/paper_case1_smc+pid'
    """
    kind = (overrides or {}).get("controller.kind")
    return Path("runs") / (scenario_name if kind is None else f"{scenario_name}+{kind}")


def write_json(path: Path, data: Any) -> Path:
    """Write ``data`` as indented, strict JSON (NaN and inf become ``null``)."""
    path.write_text(json_text(data), encoding="utf-8")
    return path


def read_manifest(directory: Path) -> dict[str, Any] | None:
    """The manifest of a fuzzysmc output directory, or ``None`` if it is not one."""
    p = Path(directory) / MANIFEST_NAME
    if not p.is_file():
        return None
    try:
        data = json.loads(p.read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return None
    if isinstance(data, dict) and data.get("format") == "fuzzysmc-montecarlo":
        return {**data, "kind": STUDY_KIND}  # the Monte Carlo store's own manifest
    if not isinstance(data, dict) or not str(data.get("kind", "")).startswith("fuzzysmc."):
        return None
    return data


# ----------------------------------------------------------------------------- what is replaced
def _within(path: Path, root: Path) -> bool:
    return path == root or root in path.parents


def _unlisted(dest: Path, listed: Iterable[str]) -> list[str]:
    """Entries of ``dest`` that its manifest does not list (directories count when they hold none)."""
    files = {MANIFEST_NAME, *(str(f) for f in listed)}
    dirs = {str(Path(f).parent.as_posix()) for f in files}
    dirs |= {str(p.as_posix()) for f in files for p in Path(f).parents}
    out = []
    for p in sorted(dest.rglob("*")):
        rel = p.relative_to(dest).as_posix()
        if p.is_dir() and not p.is_symlink():
            if rel not in dirs:
                out.append(rel + "/")
        elif rel not in files:
            out.append(rel)
    top = [o for o in out if not any(o.startswith(d) and d != o for d in out if d.endswith("/"))]
    return top


def check_target(
    target: str | os.PathLike[str],
    *,
    kind: str | None = None,
    inputs: Iterable[str | os.PathLike[str]] = (),
    overwrite: bool = True,
) -> None:
    """Refuse (``RunDirError``) a target the command must not replace; nothing is written.

    ``target`` may be written when it does not exist or is empty, or when it is a fuzzysmc output
    directory of the same ``kind`` (when given) whose manifest lists every file in it. It is never one
    of ``inputs``, inside one, or holding one, and never the current directory or one holding it.
    """
    dest = absolute(target)
    cwd = absolute(os.getcwd())
    for item in inputs:
        src = absolute(item)
        if _within(src, dest):
            raise RunDirError(
                f"{dest}: is (or holds) the input {src}; a command never replaces its inputs: "
                "choose another --out"
            )
        if src.is_dir() and _within(dest, src):
            raise RunDirError(
                f"{dest}: lies inside the input directory {src}; a command never writes into "
                "its inputs: choose another --out"
            )
    if _within(cwd, dest):
        raise RunDirError(
            f"{dest}: is the current directory or holds it; choose another --out (e.g. a new "
            "sub-directory)"
        )
    if not dest.exists() and not dest.is_symlink():
        return
    if dest.is_symlink() or not dest.is_dir():
        raise RunDirError(f"{dest}: exists and is not a directory")
    try:
        empty = not any(dest.iterdir())
    except OSError as exc:
        raise RunDirError(f"{dest}: cannot be read ({os_reason(exc)})") from None
    if not os.access(dest, os.W_OK | os.X_OK):
        raise RunDirError(f"{dest}: not writable (permission denied)")
    if empty:
        return
    manifest = read_manifest(dest)
    if manifest is None:
        raise RunDirError(
            f"{dest}: exists and is not a fuzzysmc output directory (no {MANIFEST_NAME}); "
            "refusing to overwrite it, choose another --out"
        )
    if kind is not None and manifest.get("kind") != kind:
        raise RunDirError(
            f"{dest}: holds a {manifest.get('kind')!r} output, not a {kind!r} one; a command "
            "replaces only its own kind of output: choose another --out"
        )
    listed = manifest.get("files")
    if not isinstance(listed, list):
        raise RunDirError(
            f"{dest}: its {MANIFEST_NAME} lists no files (written by an older fuzzysmc?), so what "
            "fuzzysmc wrote there cannot be told from what you added: remove it yourself or choose "
            "another --out"
        )
    extra = _unlisted(dest, listed)
    if extra:
        shown = ", ".join(extra[:5]) + (", ..." if len(extra) > 5 else "")
        raise RunDirError(
            f"{dest}: holds files fuzzysmc did not write ({shown}); refusing to replace it: move "
            "them away or choose another --out"
        )
    if not overwrite:
        raise RunDirError(f"{dest}: exists; remove it or choose another --out")


_STALE = re.compile(r"^\.(?P<name>.+)\.[A-Za-z0-9_]{8}\.(tmp|old)$")


def _clean_stale(dest: Path) -> None:
    """Remove the temporaries of ``dest`` left by a killed writer (we hold its lock)."""
    try:
        entries = list(dest.parent.iterdir())
    except OSError:
        return
    for p in entries:
        m = _STALE.match(p.name)
        if m is not None and m.group("name") == dest.name and p.is_dir() and not p.is_symlink():
            shutil.rmtree(p, ignore_errors=True)


def _stamp_files(tmp: Path) -> str | None:
    """List every file of ``tmp`` in its manifest (``files``); returns the manifest's kind."""
    mpath = tmp / MANIFEST_NAME
    if not mpath.is_file():
        return None
    data = json.loads(mpath.read_text(encoding="utf-8"))
    if isinstance(data, dict):
        if not isinstance(data.get("files"), list):
            data["files"] = sorted({*_list_files(tmp), MANIFEST_NAME})
            write_json(mpath, data)
        return str(data.get("kind")) if data.get("kind") is not None else None
    return None


@contextmanager
def atomic_dir(
    target: str | os.PathLike[str],
    *,
    overwrite: bool = True,
    inputs: Iterable[str | os.PathLike[str]] = (),
    command: Sequence[str] | None = None,
) -> Iterator[Path]:
    """Yield a temporary directory that becomes ``target`` when the block completes.

    The target's lock (:func:`output_lock`) is held throughout. When the block wrote a
    ``manifest.json`` without a ``files`` list, the list of every file written is added to it.

    Parameters
    ----------
    target
        The final directory. Its parent is created if needed.
    overwrite
        Replace an existing fuzzysmc output directory of the same kind at ``target`` whose manifest
        lists every file in it (never anything else, see :func:`check_target`).
    inputs
        Paths the command reads: ``target`` is never one of them, inside one or holding one.
    command
        Recorded in the lock file (default: this process's command line).

    Raises
    ------
    RunDirError
        ``target`` cannot be written or must not be replaced (see :func:`check_target`); raised
        before anything is written. ``OutputLocked`` when another process writes it.
    """
    inputs = list(inputs)
    with output_lock(target, command=command) as dest:
        check_target(dest, inputs=inputs, overwrite=overwrite)
        _clean_stale(dest)
        try:
            tmp = Path(tempfile.mkdtemp(dir=dest.parent, prefix=f".{dest.name}.", suffix=".tmp"))
        except OSError as exc:
            raise RunDirError(f"{dest.parent}: cannot write there ({os_reason(exc)})") from None
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(tmp, 0o777 & ~umask)  # mkdtemp makes 0700; the result gets the usual permissions
        old: Path | None = None
        try:
            yield tmp
            kind = _stamp_files(tmp)
            check_target(dest, kind=kind, inputs=inputs, overwrite=overwrite)
            if dest.exists():
                old = Path(
                    tempfile.mkdtemp(dir=dest.parent, prefix=f".{dest.name}.", suffix=".old")
                )
                os.replace(dest, old / dest.name)
                try:
                    os.replace(tmp, dest)
                except BaseException:
                    os.replace(old / dest.name, dest)
                    raise
            else:
                os.replace(tmp, dest)
        except OSError as exc:
            raise RunDirError(
                f"{exc.filename or dest}: cannot write {dest} ({os_reason(exc)}); nothing was "
                "replaced"
            ) from None
        finally:
            if tmp.exists():
                shutil.rmtree(tmp, ignore_errors=True)
            if old is not None:
                shutil.rmtree(old, ignore_errors=True)


def base_manifest(
    kind: str, *, backend: str, extra: Mapping[str, Any] | None = None
) -> dict[str, Any]:
    """The common manifest fields: kind, format, versions, platform, creation time (UTC)."""
    out: dict[str, Any] = {
        "kind": kind,
        "format": FORMAT_VERSION,
        "fuzzysmc_version": __version__,
        "backend": backend,
        "created_utc": _dt.datetime.now(_dt.UTC).strftime("%Y-%m-%dT%H:%M:%SZ"),
        "python": platform.python_version(),
        "numpy": np.__version__,
        "platform": platform.platform(),
    }
    if extra:
        out.update(extra)
    return out


def scenario_toml(scenario: Any) -> str:
    """The resolved scenario as TOML text (``fuzzysmc.load_scenario`` reads it back)."""
    import tomli_w

    data = _drop_none(scenario.to_dict())
    header = (
        "# Resolved scenario written by fuzzysmc: every key, after --set overrides.\n"
        f"# scenario_sha256 = {scenario.digest()}\n"
    )
    return header + tomli_w.dumps(data)


def _drop_none(obj: Any) -> Any:
    """Remove ``None`` values (an absent optional section), which TOML cannot represent."""
    if isinstance(obj, Mapping):
        return {k: _drop_none(v) for k, v in obj.items() if v is not None}
    if isinstance(obj, list | tuple):
        return [_drop_none(v) for v in obj if v is not None]
    return obj


def _list_files(root: Path) -> list[str]:
    return sorted(str(p.relative_to(root)) for p in root.rglob("*") if p.is_file())


def write_run_dir(
    target: str | os.PathLike[str],
    scenario: Any,
    result: Any,
    *,
    figures: Callable[[Path], Sequence[Path]] | None = None,
    command: Sequence[str] | None = None,
    overrides: Mapping[str, Any] | None = None,
    inputs: Sequence[str | os.PathLike[str]] = (),
) -> Path:
    """Write one run (scenario, result, metrics, manifest and optionally figures) atomically.

    Parameters
    ----------
    target
        The run directory.
    scenario
        The :class:`~fuzzysmc.Scenario` that was simulated.
    result
        Its :class:`~fuzzysmc.Result`.
    figures
        Draws the run's figures into the directory it is given (``figures/``) and returns their
        paths, e.g. ``lambda d: fuzzysmc.plots.run_figures(result, d, scenario)``; ``None``: no
        figures. (A function, so that this module does not depend on the plotting layer.)
    command
        The command line, recorded in the manifest.
    overrides
        The ``--set`` overrides, recorded in the manifest.
    inputs
        Files the run was made from (its scenario file): never replaced.

    Returns
    -------
    pathlib.Path
        The run directory.
    """
    metrics = compute_metrics(result)
    dest = Path(target)
    with atomic_dir(dest, inputs=inputs, command=command) as tmp:
        (tmp / "scenario.toml").write_text(scenario_toml(scenario), encoding="utf-8")
        # written like every other file (usual mode); the directory itself is moved atomically
        (tmp / "result.npz").write_bytes(result.to_npz_bytes())
        write_json(tmp / "metrics.json", metrics.to_dict())
        fig_files: list[str] = []
        if figures is not None:
            fig_dir = tmp / "figures"
            fig_dir.mkdir()
            fig_files = [str(Path(p).relative_to(tmp)) for p in figures(fig_dir)]
        manifest = base_manifest(
            RUN_KIND,
            backend=str(result.meta.get("backend", "python")),
            extra={
                "scenario": scenario.name,
                "scenario_sha256": scenario.digest(),
                "seed": int(scenario.seed),
                "controller": scenario.controller.label,
                "status": metrics.status,
                "sliding_surface": has_sliding_surface(result),
                "overrides": dict(overrides or {}),
                "command": list(command) if command is not None else None,
                "figures": fig_files,
            },
        )
        manifest["files"] = sorted([*_list_files(tmp), MANIFEST_NAME])
        write_json(tmp / MANIFEST_NAME, manifest)
    return dest


@dataclass(frozen=True)
class RunDir:
    """A run directory read back: its manifest, metrics, result and resolved scenario text."""

    path: Path
    manifest: dict[str, Any]
    metrics: dict[str, Any]
    result: Any
    scenario_text: str

    @property
    def label(self) -> str:
        """``scenario`` name from the manifest (the directory name if missing)."""
        return str(self.manifest.get("scenario") or self.path.name)


def read_run_dir(path: str | os.PathLike[str]) -> RunDir:
    """Read a run directory written by :func:`write_run_dir`.

    Raises
    ------
    RunDirError
        Not a directory, not a fuzzysmc run directory (a study or comparison directory, or a foreign
        one), or a missing or unreadable file.
    """
    p = Path(path)
    if not p.is_dir():
        raise RunDirError(f"{p}: no such run directory")
    manifest = read_manifest(p)
    if manifest is None:
        raise RunDirError(f"{p}: not a fuzzysmc run directory (no valid {MANIFEST_NAME})")
    if manifest.get("kind") != RUN_KIND:
        raise RunDirError(
            f"{p}: is a {manifest.get('kind')!r} directory, not a run directory ({RUN_KIND!r}); "
            "compare takes directories written by 'fuzzysmc run'"
        )
    for name in ("metrics.json", "result.npz", "scenario.toml"):
        if not (p / name).is_file():
            raise RunDirError(f"{p}: incomplete run directory, {name} is missing")
    try:
        metrics = json.loads((p / "metrics.json").read_text(encoding="utf-8"))
        result = Result.load(p / "result.npz")
        text = (p / "scenario.toml").read_text(encoding="utf-8")
    except (OSError, ValueError, KeyError) as exc:
        raise RunDirError(f"{p}: unreadable run directory: {exc}") from None
    return RunDir(path=p, manifest=manifest, metrics=metrics, result=result, scenario_text=text)
