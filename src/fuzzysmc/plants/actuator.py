"""Thruster model: rate limit, saturation and first-order lag (``docs/architecture.md``)."""

from __future__ import annotations

import math
from dataclasses import dataclass

__all__ = ["Actuator"]


@dataclass(frozen=True, slots=True)
class Actuator:
    """Thrust limits of the vehicle.

    Parameters
    ----------
    thrust_max
        Saturation ``|u| <= thrust_max`` (N); ``inf`` for an ideal actuator (the paper's study).
    rate_max
        Slew-rate limit (N/s); ``inf`` for none.
    tau
        First-order lag time constant (s); ``0`` for none.
    """

    thrust_max: float = math.inf
    rate_max: float = math.inf
    tau: float = 0.0

    @property
    def is_ideal(self) -> bool:
        """True when the actuator passes the command through unchanged."""
        return math.isinf(self.thrust_max) and math.isinf(self.rate_max) and self.tau == 0.0
