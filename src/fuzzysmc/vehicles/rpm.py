"""A thruster's thrust from its propeller speed: the rpm column of a measured table.

An ESC that reports its motor's speed (ArduSub logs it: DataFlash ``ESC.RPM``, telemetry
``ESC_TELEMETRY_5_TO_8.rpm``) gives a second route to the thrust, independent of the PWM → thrust
map: the bollard thrust at that speed. The T200's published table (``vehicles/data/t200.csv``, the
same file as :func:`fuzzysmc.vehicles.curve.t200`) has the rpm of every point. The speed an ESC
reports carries no sign, so the side comes from the command: forward (``c > 0``, the thrust the
table gives for ``PWM > 1500 µs``) or reverse; the two differ (at 2130 rpm and 16 V, 1.82 kgf
forward and 1.44 kgf reverse).

``T(rpm, side, V)``: on every voltage row of the table, the points of one side ordered outward
from neutral and made monotone (running maxima of rpm and of the thrust's magnitude: the
published points dip by a few per mille), the thrust's magnitude interpolated linearly in rpm
(clamped to the row's ends; 0 below the first non-zero rpm), then linearly between the two rows
around ``V`` (clamped to the table's voltages).
"""

from __future__ import annotations

import csv
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path

import numpy as np
from numpy.typing import ArrayLike, NDArray

from fuzzysmc.vehicles.curve import KGF, PWM_NEUTRAL

FloatArray = NDArray[np.float64]

__all__ = ["RpmTable", "rpm_table", "t200_rpm"]

_DATA = Path(__file__).with_name("data")


@dataclass(frozen=True)
class RpmTable:
    """Per voltage row and side, the monotone (rpm, |thrust| N) points of one thruster."""

    name: str
    voltages: FloatArray  # V, increasing
    forward: tuple[tuple[FloatArray, FloatArray], ...]  # per voltage: rpm, |thrust| (N)
    reverse: tuple[tuple[FloatArray, FloatArray], ...]

    def _row(self, side: tuple[FloatArray, FloatArray], rpm: FloatArray) -> FloatArray:
        r, f = side
        out: FloatArray = np.interp(rpm, r, f, left=0.0, right=float(f[-1]))
        return out

    def thrust(self, rpm: ArrayLike, command: ArrayLike, voltage: ArrayLike) -> FloatArray:
        """Thrust (N, the sign of ``command``) of one thruster turning at ``|rpm|`` on the side
        of ``command`` (``> 0`` forward, ``< 0`` reverse, ``0``: no thrust) at ``voltage`` (V)."""
        r = np.abs(np.asarray(rpm, dtype=np.float64))
        c = np.asarray(command, dtype=np.float64)
        v = np.clip(np.asarray(voltage, dtype=np.float64), self.voltages[0], self.voltages[-1])
        r, c, v = np.broadcast_arrays(r, c, v)
        i = np.clip(np.searchsorted(self.voltages, v, side="right") - 1, 0, self.voltages.size - 2)
        i = i if self.voltages.size > 1 else np.zeros_like(i)
        out = np.zeros(r.shape)
        for k in np.unique(i):
            sel = i == k
            k2 = min(int(k) + 1, self.voltages.size - 1)
            span = self.voltages[k2] - self.voltages[k]
            a = (v[sel] - self.voltages[k]) / span if span > 0 else np.zeros(int(np.sum(sel)))
            for rows, sign in ((self.forward, 1.0), (self.reverse, -1.0)):
                lo, hi = self._row(rows[k], r[sel]), self._row(rows[k2], r[sel])
                mag = lo + a * (hi - lo)
                out[sel] = np.where(sign * c[sel] > 0.0, sign * mag, out[sel])
        return out


def _side(pwm: FloatArray, rpm: FloatArray, force: FloatArray) -> tuple[FloatArray, FloatArray]:
    """Points ordered outward from neutral, made monotone, from the first non-zero rpm on."""
    order = np.argsort(np.abs(pwm - PWM_NEUTRAL), kind="stable")
    r = np.maximum.accumulate(rpm[order])
    f = np.maximum.accumulate(np.abs(force[order]))
    live = r > 0.0
    r, f = r[live], f[live]
    # equal rpm at growing thrust (a flat stretch of the running maximum): keep the last, the
    # largest thrust, so rpm strictly increases
    keep = np.concatenate([np.diff(r) > 0.0, [True]])
    return r[keep], f[keep]


def rpm_table(path: Path, name: str) -> RpmTable:
    """The table of a file ``voltage_V,pwm_us,rpm,...,force_kgf`` (comment lines ``#``)."""
    lines = [ln for ln in path.read_text(encoding="utf-8").splitlines() if not ln.startswith("#")]
    rows = list(csv.DictReader(lines))
    volts = sorted({float(r["voltage_V"]) for r in rows})
    fwd, rev = [], []
    for v in volts:
        pts = [r for r in rows if float(r["voltage_V"]) == v]
        pwm = np.array([float(r["pwm_us"]) for r in pts])
        rpm = np.array([float(r["rpm"]) for r in pts])
        force = np.array([float(r["force_kgf"]) for r in pts]) * KGF
        up, down = pwm > PWM_NEUTRAL, pwm < PWM_NEUTRAL
        fwd.append(_side(pwm[up], rpm[up], force[up]))
        rev.append(_side(pwm[down], rpm[down], force[down]))
    return RpmTable(name, np.array(volts), tuple(fwd), tuple(rev))


@lru_cache(maxsize=1)
def t200_rpm() -> RpmTable:
    """The T200's thrust from its rpm (``vehicles/data/t200.csv``, cited in its header).

    Examples
    --------
    >>> round(float(t200_rpm().thrust(3533.4, 1.0, 16.0)) / 9.80665, 3)  # the 1900 us point
    5.245
    >>> round(float(t200_rpm().thrust(3468.0, -1.0, 16.0)) / 9.80665, 3)  # 1100 us (rpm 1104 us')
    -4.069
    """
    return rpm_table(_DATA / "t200.csv", "t200")
