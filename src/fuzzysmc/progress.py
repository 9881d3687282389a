"""A small progress bar on stderr: count, rate and ETA, no dependency.

On a terminal the bar redraws itself in place (at most every ``min_interval`` seconds); on a pipe or a
file it prints a plain line at most every ``log_interval`` seconds and at the end, so that logs stay
short. ``enabled=False`` silences it (the CLI's ``--quiet``).

Examples
--------
>>> import io
>>> buf = io.StringIO()
>>> with Progress(3, "runs", stream=buf, unit="run") as bar:
...     for _ in range(3):
...         bar.advance()
>>> "3/3" in buf.getvalue()
True
"""

from __future__ import annotations

import sys
import time
from types import TracebackType
from typing import TextIO

__all__ = ["Progress", "format_duration"]


def format_duration(seconds: float) -> str:
    """``75.2`` → ``"1:15"``, ``3725`` → ``"1:02:05"`` (``"?"`` when unknown)."""
    if not seconds >= 0.0 or seconds == float("inf"):
        return "?"
    total = int(round(seconds))
    h, rest = divmod(total, 3600)
    m, s = divmod(rest, 60)
    return f"{h}:{m:02d}:{s:02d}" if h else f"{m}:{s:02d}"


class Progress:
    """Progress of ``total`` units of work, drawn on ``stream`` (default: stderr).

    Parameters
    ----------
    total
        Number of units (runs, control steps, figures...).
    label
        What is being done, printed before the bar.
    stream
        Where to draw; default ``sys.stderr``.
    enabled
        ``False`` draws nothing.
    unit
        Name of one unit, for the rate (``"12.3 step/s"``).
    min_interval
        Seconds between redraws on a terminal.
    log_interval
        Seconds between lines when the stream is not a terminal.
    """

    def __init__(
        self,
        total: int,
        label: str,
        *,
        stream: TextIO | None = None,
        enabled: bool = True,
        unit: str = "it",
        min_interval: float = 0.1,
        log_interval: float = 10.0,
    ) -> None:
        self.total = max(0, int(total))
        self.label = label
        self.stream = stream if stream is not None else sys.stderr
        self.enabled = enabled
        self.unit = unit
        self.min_interval = min_interval
        self.log_interval = log_interval
        self.count = 0
        self.start = time.perf_counter()
        self._last_draw = -float("inf")
        self._closed = False
        isatty = getattr(self.stream, "isatty", None)
        self._tty = bool(isatty()) if callable(isatty) else False
        if not self._tty:  # a log gets its first line after log_interval, not at once
            self._last_draw = self.start

    # ------------------------------------------------------------------------------------------
    def __enter__(self) -> Progress:
        return self

    def __exit__(
        self,
        exc_type: type[BaseException] | None,
        exc: BaseException | None,
        tb: TracebackType | None,
    ) -> None:
        self.close(ok=exc_type is None)

    @property
    def elapsed(self) -> float:
        """Seconds since the bar was created."""
        return time.perf_counter() - self.start

    def line(self) -> str:
        """The current bar as text (without carriage return)."""
        elapsed = self.elapsed
        rate = self.count / elapsed if elapsed > 0.0 else 0.0
        remaining = (self.total - self.count) / rate if rate > 0.0 else float("inf")
        frac = self.count / self.total if self.total else 1.0
        width = 24
        filled = int(round(width * min(1.0, frac)))
        bar = "#" * filled + "-" * (width - filled)
        eta = "done" if self.count >= self.total else f"ETA {format_duration(remaining)}"
        return (
            f"{self.label} [{bar}] {self.count}/{self.total} {100.0 * frac:3.0f}% "
            f"{rate:,.1f} {self.unit}/s {format_duration(elapsed)} {eta}"
        )

    def advance(self, n: int = 1) -> None:
        """Record ``n`` more units done and redraw if due."""
        self.count = min(self.total, self.count + n) if self.total else self.count + n
        if not self.enabled:
            return
        now = time.perf_counter()
        interval = self.min_interval if self._tty else self.log_interval
        if now - self._last_draw >= interval or self.count >= self.total:
            self._draw(final=False)
            self._last_draw = now

    def _draw(self, final: bool) -> None:
        text = self.line()
        if self._tty:
            self.stream.write("\r\x1b[2K" + text + ("\n" if final else ""))
        elif final or self.count < self.total:
            self.stream.write(text + "\n")
        self.stream.flush()

    def close(self, ok: bool = True) -> None:
        """Draw the final state once (a newline on a terminal)."""
        if self._closed:
            return
        self._closed = True
        if not self.enabled:
            return
        if not ok and self._tty:
            self.stream.write("\n")
            self.stream.flush()
            return
        if ok:
            self._draw(final=True)
