"""Optional dependencies, grouped as the package's extras, and the message when one is missing.

The core install (``pip install fuzzysmc``) simulates, analyses and exports; Monte Carlo studies,
the scenario suite and tuning need the ``mc`` extra (Dask, distributed, pyarrow), imported lazily.

Examples
--------
>>> exc = ModuleNotFoundError("No module named 'pyarrow'", name="pyarrow")
>>> "pip install 'fuzzysmc[mc]'" in missing_extra(exc)
True
>>> install_hint("tune")
"pip install 'fuzzysmc[tune]' (from a clone of the sources: pip install '.[tune]')"
"""

from __future__ import annotations

__all__ = ["EXTRAS", "install_hint", "missing_extra"]

EXTRAS: dict[str, tuple[tuple[str, ...], str]] = {
    "mc": (("dask", "distributed", "pyarrow"), "Monte Carlo studies, the scenario suite, tuning"),
    "mavlink": (
        ("pymavlink", "serial"),
        "fuzzysmc mavlink and mavlink-sim (MAVLink vehicles), identify from .bin/.tlog logs",
    ),
    "tune": (("cma", "pymoo"), "fuzzysmc tune and tune-suite (with the mc extra)"),
}
"""Extra name -> (top-level modules it provides, what needs them)."""


def install_hint(extra: str) -> str:
    """How to install the extra ``extra``: from the package index, and from a clone of the sources
    (the one place that says it; every missing-extra message uses it)."""
    return (
        f"pip install 'fuzzysmc[{extra}]' (from a clone of the sources: pip install '.[{extra}]')"
    )


def missing_extra(exc: BaseException) -> str | None:
    """The install hint for an :class:`ImportError` of an optional module, else ``None``.

    Parameters
    ----------
    exc
        The exception raised by an import (its ``name`` is the module that was not found), or
        an exception caused by one.
    """
    seen: set[int] = set()
    cur: BaseException | None = exc
    while cur is not None and id(cur) not in seen:  # the import error may be a cause
        seen.add(id(cur))
        if isinstance(cur, ImportError) and cur.name:
            root = cur.name.split(".")[0]
            for extra, (modules, purpose) in EXTRAS.items():
                if root in modules:
                    return (
                        f"this needs the optional dependency {root!r}: "
                        f"{install_hint(extra)}; needed by {purpose}"
                    )
        cur = cur.__cause__ or cur.__context__
    return None
