"""A log split by the direction of motion: its descents and its ascents, for cross-validation.

``fuzzysmc identify LOG --validate descents`` fits the ascents and predicts the descents (and
``--validate ascents`` the reverse): a model error that depends on the direction of motion or of
the thrust (a thruster whose reverse thrust is not what the thrust map says, a drag that differs
up and down) fits each half on its own but predicts the other half badly.

The direction is the sign of the heave speed estimated from the depth (a Savitzky-Golay
derivative over ``window`` s, :func:`speed_estimate`); samples slower than ``min_speed`` (the
turning points, where the sign is noise) belong to neither half. Every run of at least
``min_samples`` samples moving one way becomes a segment of its own (its own initial depth and
speed are fitted). The thrust before a run stays with it (``Segment.thrust_signal`` from
``history`` s before the run's start), so a delay or lag acting at its start sees what was
logged then, not the run's first thrust.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from fuzzysmc.identify.errors import IdentifyError
from fuzzysmc.identify.log import HeaveLog, Segment

FloatArray = NDArray[np.float64]

__all__ = ["DIRECTIONS", "other_direction", "speed_estimate", "split_by_direction"]

#: The halves of a log: name → sign of the heave speed (depth positive down).
DIRECTIONS: dict[str, float] = {"descents": 1.0, "ascents": -1.0}
_OTHER = {"descents": "ascents", "ascents": "descents"}


def speed_estimate(seg: Segment, window: float = 1.0) -> FloatArray:
    """Heave speed (m/s, positive down) from the depth: the derivative of a cubic
    Savitzky-Golay fit over ``window`` s (at least 5 samples; missing depths interpolated)."""
    from scipy.signal import savgol_filter

    ok = np.isfinite(seg.z)
    if int(np.sum(ok)) < 2:
        return np.zeros(seg.t.size)
    zf = np.interp(seg.t, seg.t[ok], seg.z[ok])
    dt = float(np.median(np.diff(seg.t)))
    n = seg.t.size
    win = min(max(5, int(round(window / dt)) | 1), n if n % 2 else n - 1)
    if win < 5:
        return np.gradient(zf, seg.t)
    out: FloatArray = savgol_filter(zf, win, 3, deriv=1, delta=dt)
    return out


def _runs(mask: NDArray[np.bool_]) -> list[tuple[int, int]]:
    """``[start, stop)`` of every run of true values."""
    edges = np.flatnonzero(np.diff(np.concatenate([[0], mask.astype(np.int8), [0]])))
    return [(int(a), int(b)) for a, b in zip(edges[::2], edges[1::2], strict=True)]


def _history(seg: Segment, a: int, b: int, history: float) -> tuple[FloatArray, FloatArray]:
    """The logged thrust from ``history`` s before sample ``a`` to sample ``b - 1``."""
    ts, us = seg.thrust_signal if seg.thrust_signal is not None else (seg.t, seg.u)
    t0, t1 = seg.t[a] - history, seg.t[b - 1]
    i = max(int(np.searchsorted(ts, t0, side="right")) - 1, 0)
    j = int(np.searchsorted(ts, t1, side="right"))
    return ts[i:j].copy(), us[i:j].copy()


def split_by_direction(
    log: HeaveLog | list[HeaveLog],
    direction: str,
    *,
    min_speed: float | None = None,
    min_samples: int = 20,
    window: float = 1.0,
    history: float = 2.0,
) -> HeaveLog:
    """The runs of ``log`` moving in ``direction`` (``"descents"`` or ``"ascents"``).

    Parameters
    ----------
    log
        One log or several (their segments are split alike).
    direction
        A key of :data:`DIRECTIONS`.
    min_speed
        Samples with ``|w| <= min_speed`` (m/s) belong to neither half; default 10 % of the
        largest estimated speed of the log(s).
    min_samples
        Shorter runs are dropped.
    window
        Savitzky-Golay window of the speed estimate (s).
    history
        Thrust kept before every run (s), for a delay or lag at its start.

    Raises
    ------
    IdentifyError
        An unknown direction, or no run long enough.
    """
    if direction not in DIRECTIONS:
        raise IdentifyError(
            [f"direction {direction!r}: expected {' or '.join(repr(d) for d in DIRECTIONS)}"]
        )
    logs = [log] if isinstance(log, HeaveLog) else list(log)
    segs = [s for lg in logs for s in lg.segments]
    speeds = [speed_estimate(s, window) for s in segs]
    if min_speed is None:
        min_speed = 0.1 * max(float(np.max(np.abs(w))) for w in speeds)
    if not min_speed >= 0.0:
        raise IdentifyError([f"min_speed: must be >= 0 m/s, got {min_speed!r}"])
    sign = DIRECTIONS[direction]
    out: list[Segment] = []
    dropped = 0
    for seg, w in zip(segs, speeds, strict=True):
        for a, b in _runs(sign * w > min_speed):
            if b - a < min_samples:
                dropped += 1
                continue
            out.append(
                Segment(
                    t=seg.t[a:b].copy(),
                    z=seg.z[a:b].copy(),
                    u=seg.u[a:b].copy(),
                    w=None if seg.w is None else seg.w[a:b].copy(),
                    label=f"{seg.label}, {direction[:-1]} {seg.t[a]:.1f}-{seg.t[b - 1]:.1f} s",
                    thrust_signal=_history(seg, a, b, history),
                )
            )
    src = ", ".join(lg.source for lg in logs)
    if not out:
        raise IdentifyError(
            [
                f"no {direction[:-1]} of at least {min_samples} samples faster than "
                f"{min_speed:.3g} m/s (a manoeuvre moving both ways is needed: fuzzysmc excite)"
            ],
            src,
        )
    notes = [n for lg in logs for n in lg.notes]
    notes.append(
        f"the {direction} of {src}: {len(out)} runs faster than {min_speed:.3g} m/s "
        f"(speed from the depth over {window:g} s)"
        + (f", {dropped} shorter than {min_samples} samples dropped" if dropped else "")
    )
    return HeaveLog(
        tuple(out),
        f"{src} ({direction})",
        tuple(notes),
        thrust_is_command=any(lg.thrust_is_command for lg in logs),
        autopilot=any(lg.autopilot for lg in logs),
    )


def other_direction(direction: str) -> str:
    """``"ascents"`` for ``"descents"`` and the reverse."""
    return _OTHER[direction]
