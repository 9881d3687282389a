"""Controllers: conventional SMC (Eq. 12), fuzzy-tuned SMC (Sections 3-4) and the baselines (PID,
super-twisting SMC, integral SMC, cascaded depth hold)."""

from fuzzysmc.control.base import SIGNAL_NAMES, Controller, ErrorConvention, error_sign
from fuzzysmc.control.baselines import CascadedDepthHold, IntegralSMC, SuperTwistingSMC
from fuzzysmc.control.fuzzy_smc import FuzzyTunedSMC, Gating
from fuzzysmc.control.pid import PID
from fuzzysmc.control.smc import SMC, NominalModel
from fuzzysmc.control.surface import SlidingSurface, Switching, switch

__all__ = [
    "PID",
    "SIGNAL_NAMES",
    "SMC",
    "CascadedDepthHold",
    "Controller",
    "ErrorConvention",
    "FuzzyTunedSMC",
    "Gating",
    "IntegralSMC",
    "NominalModel",
    "SlidingSurface",
    "SuperTwistingSMC",
    "Switching",
    "error_sign",
    "switch",
]
