"""From validated specs to live objects: fuzzy systems and controllers."""

from __future__ import annotations

import math

from fuzzysmc.control.base import Controller
from fuzzysmc.control.fuzzy_smc import FuzzyTunedSMC
from fuzzysmc.control.pid import PID
from fuzzysmc.control.smc import SMC
from fuzzysmc.fuzzy import FuzzySystem, InputVariable, OutputVariable, membership_from_spec
from fuzzysmc.scenario import ControllerSpec, TunerSpec

__all__ = ["build_controller", "build_fis"]


def build_fis(spec: TunerSpec, name: str = "fis") -> FuzzySystem:
    """The :class:`~fuzzysmc.fuzzy.FuzzySystem` of a tuner spec.

    Inputs without explicit terms get the ``N``/``Z``/``P`` partition of unity over
    ``[-half_range, half_range]``. The output default (no rule fires) is the spec's ``default`` or the
    singleton of the middle term.
    """
    inputs = []
    for inp in spec.inputs:
        if inp.terms is None:
            inputs.append(InputVariable.npz(inp.name, inp.half_range))
        else:
            terms = {t: membership_from_spec(p) for t, p in inp.terms}
            inputs.append(InputVariable(inp.name, (-inp.half_range, inp.half_range), terms))
    values = [v for _, v in spec.singletons]
    default = spec.default
    if default is None or math.isnan(default):
        default = sorted(values)[len(values) // 2]
    output = OutputVariable(spec.output, dict(spec.singletons), default=default)
    return FuzzySystem(
        inputs,
        output,
        list(spec.rules),
        conjunction=spec.conjunction,
        defuzzifier=spec.defuzzifier,
        name=name,
    )


def build_controller(spec: ControllerSpec, dt: float) -> Controller:
    """The controller described by ``spec`` (``dt`` is the control period in s, used by PID)."""
    if spec.kind == "pid":
        pid = spec.pid
        assert pid is not None  # guaranteed by scenario validation
        return PID(pid.kp, pid.ki, pid.kd, dt=dt, u_limit=pid.u_limit)
    common = dict(lam=spec.lam, k=spec.k, phi=spec.phi)
    if spec.kind == "smc":
        return SMC(spec.nominal, **common, switching=spec.switching, error=spec.error)
    return FuzzyTunedSMC(
        spec.nominal,
        **common,
        switching=spec.switching,
        error=spec.error,
        slope=build_fis(spec.slope, "slope") if spec.slope else None,
        intercept=build_fis(spec.intercept, "intercept") if spec.intercept else None,
        gain=build_fis(spec.gain, "gain") if spec.gain else None,
        gating=spec.gating,
    )
