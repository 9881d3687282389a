"""A thruster's measured curve: thrust (N) from the command and the supply voltage, and its inverse.

The table is a grid: normalised commands ``c_j`` (``c = (PWM - 1500 µs) / 400 µs``, ``+1`` = full
forward = full thrust down), supply voltages ``V_i`` and the thrust ``T_ij`` (N) of one thruster.
The shipped table is Blue Robotics' T200 (:func:`t200`, ``vehicles/data/t200.csv``, its source in
the file's header and ``docs/vehicles.md``). The same arithmetic, operation for operation, is the C
runtime's ``fsmc_curve_thrust`` and ``fsmc_curve_command`` (``runtime/src/thruster.c``):

* **curve** ``T(c, V)``: ``c`` clamped to ``[c_0, c_last]`` and ``V`` to ``[V_0, V_last]``; with
  ``i`` the voltage interval (``V_i <= V``, ``i <= n_V - 2``), ``a = (V - V_i)/(V_{i+1} - V_i)``,
  and ``j``, ``b`` likewise for the command: ``t_lo = T_ij + b (T_i,j+1 - T_ij)``, ``t_hi`` the same
  on row ``i + 1``, ``T = t_lo + a (t_hi - t_lo)`` (bilinear; piecewise linear in ``c`` at fixed
  ``V``).
* **inverse** ``c(f, V)`` (the allocation): the row at ``V``, ``r_j = T_ij + a (T_i+1,j - T_ij)``;
  ``f`` clamped to ``[r_0, r_last]``; ``c*`` the exact inverse of the piecewise-linear row (the
  first segment that reaches ``f`` from the neutral side); then, within the blend ``|f| < f_s``,
  ``c = c* |f| / f_s`` (continuous and monotone through the dead-band, and never more thrust than
  requested: the band's edge is uncertain, see ``docs/assumptions.md``). ``f = 0`` gives ``0``.

Each row is made monotone when loaded (a running maximum outward from the dead-band, forward, and
a running minimum, reverse): the published points have a few 0.1 % dips that would make the
inverse ambiguous.
"""

from __future__ import annotations

import csv
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

FloatArray = NDArray[np.float64]

__all__ = [
    "CURVES",
    "KGF",
    "PWM_NEUTRAL",
    "PWM_SPAN",
    "ThrusterCurve",
    "curve_by_name",
    "pwm_to_command",
    "ardusub_sitl",
    "t200",
]

#: Standard gravity (m/s², N per kgf), the conversion of the published kgf.
KGF = 9.80665
#: Neutral pulse width (µs) and the pulse width of full command from neutral (µs).
PWM_NEUTRAL = 1500.0
PWM_SPAN = 400.0
#: The thruster curves fuzzysmc ships, by name.
CURVES = ("t200", "ardusub_sitl")
_DATA = Path(__file__).with_name("data")


def pwm_to_command(pwm_us: ArrayLike) -> FloatArray:
    """Normalised command ``(PWM - 1500)/400`` of pulse widths (µs)."""
    out: FloatArray = (np.asarray(pwm_us, dtype=np.float64) - PWM_NEUTRAL) / PWM_SPAN
    return out


def _clamp(x: Any, lo: Any, hi: Any) -> Any:
    """``min(max(x, lo), hi)`` elementwise (NaN kept), the C runtime's clamp; ``np.clip`` is the
    same but slow on small arrays."""
    return np.minimum(np.maximum(x, lo), hi)


def _monotone(commands: FloatArray, row: FloatArray) -> FloatArray:
    """``row`` non-decreasing in the command: running max forward of 0, running min reverse."""
    out = row.copy()
    fwd = commands >= 0.0
    out[fwd] = np.maximum.accumulate(row[fwd])
    rev = ~fwd
    out[rev] = np.minimum.accumulate(row[rev][::-1])[::-1]
    return out


@dataclass(frozen=True, eq=False)
class ThrusterCurve:
    """One thruster's measured thrust over commands and supply voltages (see the module docstring).

    Parameters
    ----------
    name
        Identifier (``"t200"``).
    commands
        Normalised commands ``c_j`` (strictly increasing, in ``[-1, 1]``, ``0`` inside).
    voltages
        Supply voltages ``V_i`` (V, strictly increasing, at least one).
    thrust
        ``T_ij`` (N, one thruster, positive = forward = down), shape ``(n_V, n_c)``, non-decreasing
        in ``c`` along each row, ``<= 0`` at ``c <= 0`` and ``>= 0`` at ``c >= 0``.
    source
        Where the numbers come from.
    """

    name: str
    commands: FloatArray
    voltages: FloatArray
    thrust: FloatArray
    source: str = ""

    def __post_init__(self) -> None:
        c, v, t = self.commands, self.voltages, self.thrust
        if c.ndim != 1 or c.size < 2 or not np.all(np.diff(c) > 0.0):
            raise ValueError(f"{self.name}: commands must be >= 2 strictly increasing values")
        if v.ndim != 1 or v.size < 1 or not np.all(np.diff(v) > 0.0):
            raise ValueError(f"{self.name}: voltages must be strictly increasing")
        if t.shape != (v.size, c.size) or not np.all(np.isfinite(t)):
            raise ValueError(f"{self.name}: thrust must be finite, shape {(v.size, c.size)}")
        if np.any(np.diff(t, axis=1) < 0.0):
            raise ValueError(f"{self.name}: thrust must not decrease as the command grows")
        if np.any(t[:, c < 0.0] > 0.0) or np.any(t[:, c > 0.0] < 0.0):
            raise ValueError(f"{self.name}: reverse commands must push up, forward ones down")
        for a in (c, v, t):
            a.setflags(write=False)

    # ----------------------------------------------------------------------------------------------
    @property
    def voltage_range(self) -> tuple[float, float]:
        """The measured supply voltages ``(V_0, V_last)`` (V)."""
        return float(self.voltages[0]), float(self.voltages[-1])

    def _volt(self, voltage: FloatArray) -> tuple[NDArray[np.int64], FloatArray]:
        v = self.voltages
        if v.size == 1:
            return np.zeros(voltage.shape, dtype=np.int64), np.zeros(voltage.shape)
        vv = _clamp(voltage, v[0], v[-1])
        i = _clamp(np.searchsorted(v, vv, side="right") - 1, 0, v.size - 2)
        a: FloatArray = (vv - v[i]) / (v[i + 1] - v[i])
        return i, a

    def thrust_at(self, command: ArrayLike, voltage: ArrayLike) -> FloatArray:
        """Thrust ``T(c, V)`` (N) of one thruster; ``command`` and ``voltage`` broadcast."""
        c_in, v_in = np.broadcast_arrays(
            np.asarray(command, dtype=np.float64), np.asarray(voltage, dtype=np.float64)
        )
        g = self.commands
        cc = _clamp(c_in, g[0], g[-1])
        j = _clamp(np.searchsorted(g, cc, side="right") - 1, 0, g.size - 2)
        b = (cc - g[j]) / (g[j + 1] - g[j])
        i, a = self._volt(v_in)
        t = self.thrust
        hi = np.minimum(i + 1, self.voltages.size - 1)
        t_lo = t[i, j] + b * (t[i, j + 1] - t[i, j])
        t_hi = t[hi, j] + b * (t[hi, j + 1] - t[hi, j])
        out: FloatArray = t_lo + a * (t_hi - t_lo)
        return out

    def thrust_pwm(self, pwm_us: ArrayLike, voltage: ArrayLike) -> FloatArray:
        """Thrust (N) of one thruster at pulse widths ``pwm_us`` (µs) and ``voltage`` (V)."""
        return self.thrust_at(pwm_to_command(pwm_us), voltage)

    def row(self, voltage: ArrayLike) -> FloatArray:
        """The thrust at every command of the grid at ``voltage`` (V): shape ``(..., n_c)``."""
        v = np.asarray(voltage, dtype=np.float64)
        i, a = self._volt(v)
        t = self.thrust
        hi = np.minimum(i + 1, self.voltages.size - 1)
        out: FloatArray = t[i] + a[..., None] * (t[hi] - t[i])
        return out

    def limits(self, voltage: ArrayLike) -> tuple[FloatArray, FloatArray]:
        """``(T(c_0, V), T(c_last, V))`` (N): full reverse (negative) and full forward."""
        r = self.row(voltage)
        return r[..., 0], r[..., -1]

    def dead_zone(self, voltage: float) -> tuple[float, float, float, float]:
        """``(c_lo, c_hi, t_lo, t_hi)`` at ``voltage`` (V): the outermost commands of the zero-thrust
        band around neutral (``c_lo <= 0 <= c_hi``) and the thrusts (N) of the grid's next commands
        beyond them (``t_lo < 0 < t_hi``: the smallest thrust each way)."""
        r = self.row(voltage)
        c = self.commands
        zero = r == 0.0
        j0 = int(np.argmin(np.abs(c)))
        hi = j0
        while hi + 1 < c.size and zero[hi + 1]:
            hi += 1
        lo = j0
        while lo > 0 and zero[lo - 1]:
            lo -= 1
        t_hi = float(r[min(hi + 1, c.size - 1)])
        t_lo = float(r[max(lo - 1, 0)])
        return float(c[lo]), float(c[hi]), t_lo, t_hi

    def command(self, thrust: ArrayLike, voltage: ArrayLike, blend: ArrayLike = 0.0) -> FloatArray:
        """The command giving ``thrust`` (N, one thruster) at ``voltage`` (V) (module docstring).

        ``blend`` is ``f_s`` (N, >= 0): below it the command ramps linearly to 0 through the
        dead-band instead of jumping to its edge; ``0`` for the exact inverse. All three
        broadcast.
        """
        f_in, v_in, b_in = np.broadcast_arrays(
            np.asarray(thrust, dtype=np.float64),
            np.asarray(voltage, dtype=np.float64),
            np.asarray(blend, dtype=np.float64),
        )
        if not np.all(np.isfinite(b_in) & (b_in >= 0.0)):
            raise ValueError(f"blend: must be finite and >= 0 N, got {blend!r}")
        shape = f_in.shape
        f_flat = f_in.reshape(-1)
        bl = b_in.reshape(-1)
        r = self.row(v_in.reshape(-1))  # (n, n_c)
        f = np.minimum(np.maximum(f_flat, r[:, 0]), r[:, -1])
        g = self.commands
        m = g.size
        rows = np.arange(f.size)
        # f > 0: first j with r_j >= f (j >= 1); f < 0: last j with r_j <= f (j <= m - 2)
        jp = _clamp(np.count_nonzero(r < f[:, None], axis=1), 1, m - 1)
        jn = _clamp(np.count_nonzero(r <= f[:, None], axis=1) - 1, 0, m - 2)
        lo = np.where(f > 0.0, jp - 1, jn)
        r0, r1 = r[rows, lo], r[rows, lo + 1]
        den = r1 - r0
        with np.errstate(divide="ignore", invalid="ignore"):
            frac = np.where(den > 0.0, (f - r0) / den, 0.0)
        c_star = g[lo] + frac * (g[lo + 1] - g[lo])
        mag = np.abs(f)
        ramp = (bl > 0.0) & (mag < bl)
        with np.errstate(divide="ignore", invalid="ignore"):
            c_star = np.where(ramp, c_star * (mag / np.where(ramp, bl, 1.0)), c_star)
        out: FloatArray = np.where(f == 0.0, 0.0, c_star).reshape(shape)
        return out


def _read_table(path: Path) -> tuple[FloatArray, FloatArray, FloatArray]:
    """``(commands, voltages, thrust N)`` of a table file ``voltage_V,pwm_us,...,force_kgf``."""
    lines = [ln for ln in path.read_text(encoding="utf-8").splitlines() if not ln.startswith("#")]
    rows = list(csv.DictReader(lines))
    volts = sorted({float(r["voltage_V"]) for r in rows})
    pwms = sorted({float(r["pwm_us"]) for r in rows})
    grid = np.full((len(volts), len(pwms)), np.nan)
    vi = {v: i for i, v in enumerate(volts)}
    pj = {p: j for j, p in enumerate(pwms)}
    for r in rows:
        grid[vi[float(r["voltage_V"])], pj[float(r["pwm_us"])]] = float(r["force_kgf"]) * KGF
    if np.isnan(grid).any():
        raise ValueError(f"{path.name}: every voltage needs every pulse width")
    commands = pwm_to_command(np.array(pwms))
    thrust = np.array([_monotone(commands, row) for row in grid])
    return commands, np.array(volts), thrust


@lru_cache(maxsize=1)
def t200() -> ThrusterCurve:
    """Blue Robotics' T200 at 10-20 V (``vehicles/data/t200.csv``, cited in its header).

    Examples
    --------
    >>> round(float(t200().thrust_pwm(1900.0, 16.0)), 3)  # 5.245 kgf
    51.436
    >>> float(t200().thrust_pwm(1500.0, 14.8))
    0.0
    """
    commands, volts, thrust = _read_table(_DATA / "t200.csv")
    return ThrusterCurve(
        "t200",
        commands,
        volts,
        thrust,
        source="Blue Robotics, T200 Public Performance Data 10-20 V (September 2019)",
    )


#: ArduSub SITL's simulated thruster (ArduPilot ``libraries/SITL/SIM_Submarine.cpp``, master
#: 2025-07, the shared binary's 90700977c553): full thrust (N) of one thruster and the ESC dead
#: zone (µs either side of 1500 µs, exclusive: 1475 and 1525 µs give no thrust).
SITL_THRUST = 51.48
SITL_DEADZONE_US = 25.0


@lru_cache(maxsize=1)
def ardusub_sitl() -> ThrusterCurve:
    """ArduSub SITL's submarine thruster: ``T = 51.48 N c |c|`` outside ``1475-1525 µs`` (0 inside
    and at the edges), ``c = (PWM - 1500)/400``, the same at every voltage (SITL's model has none:
    one row, at 16 V), tabulated every microsecond from 1100 to 1900 µs.

    Examples
    --------
    >>> c = ardusub_sitl()
    >>> float(c.thrust_pwm(1525.0, 16.0)), round(float(c.thrust_pwm(1700.0, 16.0)), 3)
    (0.0, 12.87)
    >>> round(float(c.thrust_pwm(1100.0, 12.0)), 2)
    -51.48
    >>> [round(x, 4) for x in c.dead_zone(16.0)]  # 1475 and 1525 us; 51.48 N (26/400)^2 each way
    [-0.0625, 0.0625, -0.2175, 0.2175]
    """
    pwm = np.arange(1100.0, 1900.0 + 0.5, 1.0)
    commands = pwm_to_command(pwm)
    live = np.abs(pwm - PWM_NEUTRAL) > SITL_DEADZONE_US
    thrust = np.where(live, SITL_THRUST * commands * np.abs(commands), 0.0)
    return ThrusterCurve(
        "ardusub_sitl",
        commands,
        np.array([16.0]),
        thrust[None, :],
        source="ArduPilot libraries/SITL/SIM_Submarine.cpp (Submarine::calculate_forces): "
        "thrust = output |output| frame thrust 51.48 N, output = (pwm - 1500)/400 outside the "
        "1475-1525 us dead zone",
    )


def curve_by_name(name: str) -> ThrusterCurve:
    """The shipped curve ``name`` (one of :data:`CURVES`)."""
    if name == "t200":
        return t200()
    if name == "ardusub_sitl":
        return ardusub_sitl()
    raise ValueError(f"unknown thruster curve {name!r} (known: {', '.join(CURVES)})")
