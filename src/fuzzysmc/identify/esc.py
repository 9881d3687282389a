"""The thrust from the ESCs' rpm, where an autopilot log has it: a check on the PWM → thrust map.

The thrust of every vertical thruster is read from its reported propeller speed through a
measured rpm table (:mod:`fuzzysmc.vehicles.rpm`; the T200's ships), on the side of its command
(an ESC reports no sign), at the logged battery voltage. :func:`rpm_check` compares that total
with the total from the motor outputs: ``ratio`` is the least-squares factor ``Σ u_rpm u_pwm /
Σ u_pwm²`` over the samples where the output thrust exceeds 10 % of its largest magnitude (near
neutral the dead-band and the rpm cut-off dominate). A ratio far from 1 means the PWM map is not
what the propellers give (a worn or fouled propeller, another ESC, a wrong voltage): the thrust
scale every identified parameter carries (``docs/vehicles.md``). ``--thrust-source rpm`` fits the
rpm thrust instead; it includes the propeller's spin-up, which the fitted lag then does not.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from fuzzysmc.vehicles.rpm import RpmTable

FloatArray = NDArray[np.float64]

__all__ = ["RpmCheck", "esc_thrust", "rpm_check"]


def _hold(t: FloatArray, v: FloatArray, at: FloatArray) -> FloatArray:
    i = np.clip(np.searchsorted(t, at, side="right") - 1, 0, t.size - 1)
    out: FloatArray = v[i]
    return out


@dataclass(frozen=True, slots=True)
class RpmCheck:
    """The rpm thrust against the output thrust: ``ratio`` (1), ``rms`` (N) over ``n`` samples."""

    ratio: float
    rms: float
    n: int

    def note(self, motors: Sequence[int], table: str) -> str:
        """The report's line (a warning when the ratio is off by more than 10 %)."""
        text = (
            f"ESC rpm of motors {list(motors)} logged: the thrust from the rpm ({table} table) is "
            f"{self.ratio:.3f} times the thrust from the motor outputs (RMS difference "
            f"{self.rms:.3g} N over {self.n} samples)"
        )
        if abs(self.ratio - 1.0) > 0.1:
            return (
                f"warning: {text}; the PWM -> thrust map does not match the propellers, and every "
                "identified parameter scales with the thrust (--thrust-source rpm fits the rpm's)"
            )
        return text


def esc_thrust(
    esc_rpm: dict[int, tuple[FloatArray, FloatArray]],
    motors: Sequence[int],
    cmd_t: FloatArray,
    cmd: FloatArray,
    voltage: tuple[FloatArray, FloatArray] | None,
    nominal_voltage: float,
    table: RpmTable,
) -> tuple[FloatArray, FloatArray] | None:
    """``(times, total thrust N)`` from the rpm of ``motors`` (1-based), at the first motor's
    rpm times; the side of every thruster from its command ``cmd[:, i]`` (signed, held from
    ``cmd_t``), the voltage the logged one (else ``nominal_voltage``). ``None`` when a motor's
    rpm is not logged."""
    if not motors or any(m not in esc_rpm for m in motors):
        return None
    t = esc_rpm[motors[0]][0]
    t = t[t >= cmd_t[0]]
    if t.size < 2:
        return None
    volts = (
        _hold(voltage[0], voltage[1], t)
        if voltage is not None
        else np.full(t.size, nominal_voltage)
    )
    total = np.zeros(t.size)
    for i, m in enumerate(motors):
        rpm = _hold(esc_rpm[m][0], esc_rpm[m][1], t)
        total += table.thrust(rpm, _hold(cmd_t, cmd[:, i], t), volts)
    return t, total


def rpm_check(
    pwm: tuple[FloatArray, FloatArray], rpm: tuple[FloatArray, FloatArray]
) -> RpmCheck | None:
    """The rpm thrust ``rpm`` against the output thrust ``pwm`` (held at the rpm's times)."""
    u_pwm = _hold(pwm[0], pwm[1], rpm[0])
    big = np.abs(u_pwm) > 0.1 * float(np.max(np.abs(u_pwm)))
    if int(np.sum(big)) < 2:
        return None
    a, b = u_pwm[big], rpm[1][big]
    ratio = float(a @ b / (a @ a))
    return RpmCheck(ratio, float(np.sqrt(np.mean((b - a) ** 2))), int(np.sum(big)))
