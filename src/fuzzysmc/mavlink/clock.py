"""Where the bridge's and the simulator's time comes from, and how they wait.

Both loops read time only through a clock's ``now()`` and never wait themselves: each wait is a
:class:`Wait` they *yield* (input on a link or a time, whichever comes first; or a time alone),
so a loop is a generator, and what runs it decides how waiting happens:

* in real time, :func:`drive` with a :class:`WallClock` (the monotonic clock, optionally
  ``speed`` times faster): each :class:`Wait` is a ``select`` on the link's socket or a sleep
  (``fuzzysmc mavlink``, ``fuzzysmc mavlink-sim``);
* in lock-step, :meth:`LockStep.run`: simulated time that only the scheduler advances. The
  participants (the bridge, the simulator, a test's own client), one thread, run one at a time:
  a participant runs until it yields, then the one whose wake-up comes first runs (input waiting
  on its link wakes it at the present time; ties go to the order the participants were given),
  the time set to that instant. Nothing waits on the wall clock and no computation takes
  simulated time, so a run is bit-reproducible whatever the machine's load. The links of a
  lock-step run are in-memory (:mod:`fuzzysmc.mavlink.pipe`).

The loop's code is the same either way: it reads and parses the same bytes, takes the same
decisions at the same clock readings; only where ``now()`` comes from and who waits differ.
``docs/mavlink.md`` ("Clocks and lock-step") states what the loopback tests build on this.
"""

from __future__ import annotations

import math
import select
import time
from collections.abc import Generator, Sequence
from typing import Any, NamedTuple, Protocol, TypeVar, runtime_checkable

__all__ = [
    "AutopilotClock",
    "Clock",
    "LockStep",
    "LockStepError",
    "Loop",
    "TimeSource",
    "Wait",
    "WallClock",
    "drive",
]

T = TypeVar("T")


class Wait(NamedTuple):
    """What a loop waits for: input on ``conn`` or the time ``until`` (s), whichever comes first;
    ``conn = None``: the time alone."""

    conn: Any
    until: float


Loop = Generator[Wait, None, T]
"""A loop that yields its waits and returns its outcome."""


@runtime_checkable
class TimeSource(Protocol):
    """Where a loop's time (s) comes from."""

    def now(self) -> float:
        """The present time (s); it never decreases."""
        ...


@runtime_checkable
class Clock(TimeSource, Protocol):
    """A time source that can also wait, in real time (what :func:`drive` needs)."""

    def sleep_until(self, t: float) -> None:
        """Return at time ``t`` (s), or at once when it has passed."""
        ...

    def wait(self, conn: Any, until: float) -> None:
        """Return when input is waiting on the link ``conn`` or at time ``until`` (s), whichever
        comes first (at once when either holds already)."""
        ...


def drive(loop: Loop[T], clock: Clock) -> T:
    """Run ``loop`` in real time: each :class:`Wait` it yields is waited for on ``clock``."""
    try:
        w = next(loop)
        while True:
            if w.conn is None:
                clock.sleep_until(w.until)
            else:
                clock.wait(w.conn, w.until)
            w = loop.send(None)
    except StopIteration as stop:
        result: T = stop.value
        return result


class WallClock:
    """Monotonic wall time since construction (s), optionally running ``speed`` times faster.

    ``speed > 1`` is for the simulator only: both ends of a loopback run must use the same value.
    """

    def __init__(self, speed: float = 1.0) -> None:
        if not (math.isfinite(speed) and speed > 0.0):
            raise ValueError(f"speed: must be finite and > 0, got {speed!r}")
        self.speed = float(speed)
        self._t0 = time.monotonic()

    def now(self) -> float:
        """Scaled time since construction (s)."""
        return (time.monotonic() - self._t0) * self.speed

    def _wall(self, until: float) -> float:
        return max(until - self.now(), 0.0) / self.speed

    def sleep_until(self, t: float) -> None:
        """Sleep (wall time) until the scaled time ``t``."""
        time.sleep(self._wall(t))

    def wait(self, conn: Any, until: float) -> None:
        """``select`` on the link's socket until the scaled time ``until`` (a short sleep when
        the link has no descriptor)."""
        _select_wait(conn, self._wall(until))


class AutopilotClock:
    """The autopilot's clock: ``time_boot_ms`` of the last message seen (s since its boot).

    For a SITL that runs free at ``--speedup N`` (``speed`` N): a wall clock would drift from it
    when the machine is loaded (SITL then runs slower than N), this one cannot. Between messages
    it runs on at ``speed`` times the wall clock for at most ``hold`` s, then stands still until
    the next message: a loop waiting on it never runs ahead of the autopilot. Before the first
    message with a boot time it is the scaled wall time since construction. It never decreases.
    The loop that reads the link feeds it every message (:meth:`observe`).
    """

    def __init__(self, speed: float = 1.0, hold: float = 0.1) -> None:
        if not (math.isfinite(speed) and speed > 0.0):
            raise ValueError(f"speed: must be finite and > 0, got {speed!r}")
        if not (math.isfinite(hold) and hold >= 0.0):
            raise ValueError(f"hold: must be finite and >= 0 s, got {hold!r}")
        self.speed, self.hold = float(speed), float(hold)
        self._start = time.monotonic()
        self._boot = math.nan  # s, the last boot time seen
        self._wall = 0.0  # monotonic time it was seen
        self._now = 0.0

    def observe(self, msg: Any) -> None:
        """Take a message's ``time_boot_ms`` (messages without one are ignored)."""
        boot = getattr(msg, "time_boot_ms", None)
        if isinstance(boot, int) and not (boot / 1000.0 < self._boot):
            self._boot, self._wall = boot / 1000.0, time.monotonic()

    def now(self) -> float:
        """The autopilot's time (s), extrapolated by at most ``hold`` since the last message."""
        wall = time.monotonic()
        if math.isnan(self._boot):
            t = (wall - self._start) * self.speed
        else:
            t = self._boot + min((wall - self._wall) * self.speed, self.hold)
        self._now = max(self._now, t)
        return self._now

    def _wall_wait(self, until: float) -> float:
        return min(max(until - self.now(), 0.0), max(self.hold, 0.01)) / self.speed

    def sleep_until(self, t: float) -> None:
        """Sleep towards ``t``: at most ``hold`` of autopilot time (its time may stand still)."""
        time.sleep(self._wall_wait(t))

    def wait(self, conn: Any, until: float) -> None:
        """``select`` on the link's socket for at most ``hold`` of autopilot time."""
        _select_wait(conn, self._wall_wait(until))


class LockStepError(RuntimeError):
    """A lock-step run that cannot go on: every participant waits forever, one wakes again and
    again without time advancing, or the time passes the run's limit."""


class LockStep:
    """Simulated time (s) and the scheduler of the loops that share it (the module docstring).

    Parameters
    ----------
    start
        The time at which every participant starts (s).
    limit
        Simulated time (s) beyond which the run is stopped with :class:`LockStepError`: a bound on
        a run whose participants never finish.
    max_spins
        Wake-ups in a row without time advancing after which the run is stopped (a participant
        waiting on input it never reads).

    Examples
    --------
    >>> clock, seen = LockStep(), []
    >>> def a():
    ...     yield Wait(None, 2.0)
    ...     seen.append(("a", clock.now()))
    >>> def b():
    ...     yield Wait(None, 1.0)
    ...     seen.append(("b", clock.now()))
    ...     return "b done"
    >>> clock.run([a(), b()]), seen
    ([None, 'b done'], [('b', 1.0), ('a', 2.0)])
    """

    def __init__(self, start: float = 0.0, limit: float = 1.0e6, max_spins: int = 100_000) -> None:
        self._t = float(start)
        self.limit = float(limit)
        self.max_spins = int(max_spins)

    def now(self) -> float:
        """The simulated time (s)."""
        return self._t

    def _wake(self, w: Wait) -> float:
        if w.conn is not None and w.conn.pending():
            return self._t
        return w.until

    def run(self, loops: Sequence[Loop[Any]], names: Sequence[str] = ()) -> list[Any]:
        """Run the loops to their end, from :meth:`now`; their outcomes, in order.

        Raises
        ------
        LockStepError
            When every unfinished loop waits forever, one keeps waking without time advancing, or
            the time passes :attr:`limit` (the loops are closed first).
        BaseException
            What a loop raised (the others are closed first).
        """
        n = len(loops)
        waits: list[Wait | None] = [Wait(None, self._t)] * n  # None: finished
        results: list[Any] = [None] * n
        spins = 0
        try:
            while True:
                live = [i for i in range(n) if waits[i] is not None]
                if not live:
                    return results
                when, i = min((self._wake(w), i) for i in live if (w := waits[i]) is not None)
                name = names[i] if i < len(names) else f"participant {i}"
                if math.isinf(when):
                    raise LockStepError(f"LockStep: every loop waits forever at t = {self._t:g} s")
                if when > self.limit:
                    raise LockStepError(f"LockStep: time passed its limit {self.limit:g} s")
                spins = spins + 1 if when <= self._t else 0
                if spins > self.max_spins:
                    raise LockStepError(
                        f"LockStep: {name} woke {spins} times at t = {self._t:g} s "
                        "without time advancing"
                    )
                self._t = max(self._t, when)
                try:
                    waits[i] = loops[i].send(None)
                except StopIteration as stop:
                    waits[i], results[i] = None, stop.value
        finally:
            for i in range(n):
                if waits[i] is not None:
                    loops[i].close()


def _select_wait(conn: Any, timeout: float) -> None:
    """``select`` on ``conn``'s socket for at most ``timeout`` s of wall time (a short sleep when
    the link has no descriptor, or a closed one: the caller's next read reports it)."""
    fd = getattr(conn, "fd", None)
    if fd is None:
        time.sleep(min(timeout, 0.005))
        return
    try:
        select.select([fd], [], [], timeout)
    except (OSError, ValueError):
        time.sleep(min(timeout, 0.005))
