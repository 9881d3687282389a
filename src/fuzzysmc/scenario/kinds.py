"""The controller kinds: one record per kind (:data:`KINDS`), and the controller spec they read.

A record (:class:`Kind`) says everything the rest of the package needs to know about a kind: its
name and label, its ``[controller.<section>]`` table (the spec type and the keys' schema), its C
enumerator, its properties (takes tuners, has a switching gain, checks damping, exportable), how
it is built (:attr:`Kind.build`), its C configuration (:attr:`Kind.c_config`, keyed by the C
field names of its configuration struct), its tunable space and its suite starting gains.
Adding a kind is a record here (docs/architecture.md, "Adding a controller kind").

Examples
--------
>>> KINDS["fsmc"].c_kind, KINDS["pid"].has_switching_gain, [k for k in KINDS][:3]
('smc', False, ['smc', 'fsmc', 'pid'])
>>> ControllerSpec(kind="integral_smc").label
'ISMC'
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from dataclasses import asdict, dataclass, field, replace
from typing import Any

from fuzzysmc.control.base import Controller, ErrorConvention
from fuzzysmc.control.baselines import CascadedDepthHold, IntegralSMC, SuperTwistingSMC
from fuzzysmc.control.fuzzy_smc import FuzzyTunedSMC, Gating
from fuzzysmc.control.pid import PID
from fuzzysmc.control.smc import SMC, NominalModel, OffsetRemoval
from fuzzysmc.control.surface import Switching
from fuzzysmc.scenario.schema import (
    CASCADED_FIELDS,
    INTEGRAL_SMC_FIELDS,
    PID_FIELDS,
    SUPER_TWISTING_FIELDS,
    Field,
)
from fuzzysmc.scenario.specs import (
    CONTROLLER_KINDS,
    CascadedSpec,
    ControllerKind,
    IntegralSMCSpec,
    PIDSpec,
    SuperTwistingSpec,
    TunerSpec,
)
from fuzzysmc.scenario.tuners import build_fis
from fuzzysmc.scenario.tunespace import (
    SURFACE,
    TUNERS_SPACE,
    Param,
    param,
    tuned_tuners,
    tuner_values,
)

__all__ = [
    "KINDS",
    "SPACES",
    "TUNERS",
    "TUNE_KINDS",
    "ControllerSpec",
    "Kind",
    "apply_values",
    "c_model",
    "current_values",
    "kind_of",
]

#: The fuzzy tuners, in the order of the paper (``[controller.slope]``, ...).
TUNERS = ("slope", "intercept", "gain")


@dataclass(frozen=True, slots=True)
class ControllerSpec:
    """Controller description.

    ``kind`` is a name of :data:`KINDS`: ``"smc"``, ``"fsmc"`` (at least one tuner), ``"pid"`` or
    one of the baselines of :mod:`fuzzysmc.control.baselines`, each with its optional parameter
    table (the field named like its kind); the baselines use ``lam``, ``nominal`` and ``error``
    too, and ``integral_smc`` also ``k``, ``phi`` and ``switching``.
    """

    kind: ControllerKind = "smc"
    lam: float = 0.2  # 1/s, paper Section 5
    k: float = 20.0  # N, paper Section 5
    phi: float = 0.01  # m/s, paper Section 5
    eta: float = 0.05  # m/s², sliding-condition margin of Eq. (3), for the Theorem 1 check
    switching: Switching = "sat"
    error: ErrorConvention = "z_minus_zd"
    gating: Gating = "current"
    nominal: NominalModel = field(default_factory=NominalModel)
    slope: TunerSpec | None = None
    intercept: TunerSpec | None = None
    gain: TunerSpec | None = None
    pid: PIDSpec | None = None
    super_twisting: SuperTwistingSpec | None = None
    integral_smc: IntegralSMCSpec | None = None
    cascaded: CascadedSpec | None = None
    offset: OffsetRemoval | None = None  # [controller.offset]: SMC and FSMC only

    @property
    def label(self) -> str:
        """Short human name: ``SMC``, ``FSMC(slope+gain)``, ``PID``, ``STA-SMC``, ``ISMC``..."""
        kind = KINDS.get(self.kind)
        if kind is None:  # a kind the registry does not know (refused by the backends)
            return str(self.kind)
        tuners = [n for n in TUNERS if getattr(self, n) is not None]
        return f"{kind.label}({'+'.join(tuners)})" if tuners and kind.takes_tuners else kind.label


Gains = Callable[[float, float, float, float], dict[str, float]]


@dataclass(frozen=True, slots=True)
class Kind:
    """One controller kind.

    ``section`` is both the ``[controller.<section>]`` table and the :class:`ControllerSpec` field
    holding ``spec_type`` (``None``: the kind has none). ``suite`` lists the suite controllers of
    the kind (name, description), ``suite[0]`` being its hand-picked start of the tuner;
    ``suite_gains(r_lam, r_k, r_m, r_z)`` its section at a design point given by its ratios to
    the paper's (``None``: the section's defaults, unscaled).
    """

    name: ControllerKind
    label: str
    doc: str  # what the section holds (the scenario reference)
    c_kind: str  # the enumerator of fsmc_ctrl_kind_t (its Python name)
    build: Callable[[ControllerSpec, float], Controller]
    c_config: Callable[[ControllerSpec], dict[str, object]]
    space: tuple[Param, ...]
    suite: tuple[tuple[str, str], ...]
    section: str | None = None
    spec_type: type[Any] | None = None
    fields: Mapping[str, Field] | None = None
    takes_tuners: bool = False  # needs at least one of slope, intercept, gain
    has_switching_gain: bool = True  # the Theorem 1 gain check applies (k or the gain tuner)
    checks_damping: bool = True  # its equivalent control uses c_hat (warn if overestimated)
    exportable: bool = False  # export-c writes its configuration
    takes_offset: bool = False  # [controller.offset] (offset removal) applies
    suite_gains: Gains | None = None
    suite_start: str = ""  # the suite controller the tuner starts from ("": the kind's name)

    def params(self, spec: ControllerSpec) -> Any:
        """The kind's section of ``spec`` (its defaults when absent); ``None`` without one."""
        if self.section is None or self.spec_type is None:
            return None
        value = getattr(spec, self.section)
        return value if value is not None else self.spec_type()

    def section_keys(self) -> dict[str, Any]:
        """The section's defaults as the ``[controller.<section>]`` keys."""
        return asdict(self.spec_type()) if self.spec_type is not None else {}


def kind_of(spec: ControllerSpec) -> Kind:
    """The record of ``spec.kind``."""
    return KINDS[spec.kind]


# --------------------------------------------------------------------------------------------------
# How each kind is built (python backend) and configured (C runtime)
# --------------------------------------------------------------------------------------------------


def _sigma(spec: ControllerSpec) -> float:
    return 1.0 if spec.error == "z_minus_zd" else -1.0


def c_model(nm: NominalModel) -> dict[str, float]:
    """``nm`` as the fields of the runtime's ``fsmc_model_t`` (the one translation of
    ``[controller.nominal]`` to C, used by every controller kind and the model EKF)."""
    return {
        "m_hat": nm.mass,
        "c_hat": nm.damping,
        "d_hat": nm.disturbance,
        "d_l_hat": nm.linear_damping,
        "net_weight_hat": nm.net_weight,
    }


def _offset(spec: ControllerSpec) -> dict[str, object]:
    """The offset removal's C fields (``bias_rate = 0``: off; the dispatcher sets ``dt``)."""
    off = spec.offset
    if off is None:
        return {"bias_rate": 0.0, "bias_min": 0.0, "bias_max": 0.0, "bias_init": 0.0}
    return {
        "bias_rate": off.rate,
        "bias_min": off.bias_min,
        "bias_max": off.bias_max,
        "bias_init": off.initial,
    }


def _build_smc(spec: ControllerSpec, dt: float) -> Controller:
    return SMC(
        spec.nominal,
        lam=spec.lam,
        k=spec.k,
        phi=spec.phi,
        switching=spec.switching,
        error=spec.error,
        offset=spec.offset,
        dt=dt,
    )


def _build_fsmc(spec: ControllerSpec, dt: float) -> Controller:
    return FuzzyTunedSMC(
        spec.nominal,
        lam=spec.lam,
        k=spec.k,
        phi=spec.phi,
        switching=spec.switching,
        error=spec.error,
        slope=build_fis(spec.slope, "slope") if spec.slope else None,
        intercept=build_fis(spec.intercept, "intercept") if spec.intercept else None,
        gain=build_fis(spec.gain, "gain") if spec.gain else None,
        gating=spec.gating,
        offset=spec.offset,
        dt=dt,
    )


def _c_smc(spec: ControllerSpec) -> dict[str, object]:
    cfg: dict[str, object] = {
        "sigma": _sigma(spec),
        "lam": spec.lam,
        "phi": spec.phi,
        "k": spec.k,
        **c_model(spec.nominal),
        "switching": spec.switching,
        "gating": spec.gating,
        **_offset(spec),
    }
    for which in TUNERS:
        tuner = getattr(spec, which)
        cfg[which] = build_fis(tuner, which).to_arrays() if tuner is not None else None
    return cfg


def _build_pid(spec: ControllerSpec, dt: float) -> Controller:
    p = KINDS["pid"].params(spec)
    return PID(p.kp, p.ki, p.kd, dt=dt, u_limit=p.u_limit)


def _c_pid(spec: ControllerSpec) -> dict[str, object]:
    return dict(asdict(KINDS["pid"].params(spec)))


def _build_sta(spec: ControllerSpec, dt: float) -> Controller:
    p = KINDS["super_twisting"].params(spec)
    return SuperTwistingSMC(spec.nominal, lam=spec.lam, k1=p.k1, k2=p.k2, dt=dt, error=spec.error)


def _c_sta(spec: ControllerSpec) -> dict[str, object]:
    p = KINDS["super_twisting"].params(spec)
    return {
        "sigma": _sigma(spec),
        "lam": spec.lam,
        "k1": p.k1,
        "k2": p.k2,
        **c_model(spec.nominal),
        "phi": spec.phi,  # the reaching metrics' boundary layer
    }


def _build_ismc(spec: ControllerSpec, dt: float) -> Controller:
    p = KINDS["integral_smc"].params(spec)
    return IntegralSMC(
        spec.nominal,
        lam=spec.lam,
        k=spec.k,
        phi=spec.phi,
        dt=dt,
        switching=spec.switching,
        error=spec.error,
        initial=p.initial,
    )


def _c_ismc(spec: ControllerSpec) -> dict[str, object]:
    p = KINDS["integral_smc"].params(spec)
    return {
        "sigma": _sigma(spec),
        "lam": spec.lam,
        "k": spec.k,
        "phi": spec.phi,
        **c_model(spec.nominal),
        "switching": spec.switching,
        "initial": p.initial,
    }


def _build_cascaded(spec: ControllerSpec, dt: float) -> Controller:
    p = KINDS["cascaded"].params(spec)
    return CascadedDepthHold(spec.nominal, **asdict(p), dt=dt, lam_nominal=spec.lam)


def _c_cascaded(spec: ControllerSpec) -> dict[str, object]:
    return {
        **asdict(KINDS["cascaded"].params(spec)),
        "lam": spec.lam,
        **c_model(spec.nominal),
        "phi": spec.phi,  # the reaching metrics' boundary layer
    }


# Suite starting gains: each hand-picked default keeps its design rule (suite.definition).
def _pid_gains(rl: float, rk: float, rm: float, rz: float) -> dict[str, float]:
    pid = PIDSpec()
    return {"kp": pid.kp * rm * rl * rl, "ki": pid.ki * rm * rl * rl * rl, "kd": pid.kd * rm * rl}


def _sta_gains(rl: float, rk: float, rm: float, rz: float) -> dict[str, float]:
    st = SuperTwistingSpec()
    return {"k1": st.k1 * math.sqrt(rl * rk * rm), "k2": st.k2 * rl * rk}


def _cascaded_gains(rl: float, rk: float, rm: float, rz: float) -> dict[str, float]:
    cas = CascadedSpec()
    return {
        "kp_depth": cas.kp_depth * rl,
        "kp_rate": cas.kp_rate * rm * rl,
        "ki_rate": cas.ki_rate * rm * rl * rl,
        "rate_max": cas.rate_max * rl * rz,
    }


_SMC_SUITE = "the scenario's K (20 N on the paper vehicle)"
_RECORDS = (
    Kind(
        "smc",
        "SMC",
        "conventional sliding mode control, Eq. (12)",
        "smc",
        _build_smc,
        _c_smc,
        SURFACE,
        (
            ("smc", f"conventional SMC, Eq. (12), {_SMC_SUITE}"),
            (
                "smc_k30",
                "conventional SMC, K = the gain tuner's largest singleton (30 N on the paper "
                "vehicle)",
            ),
        ),
        exportable=True,
        takes_offset=True,
    ),
    Kind(
        "fsmc",
        "FSMC",
        "SMC with fuzzy tuners of the slope, intercept and hitting gain",
        "smc",
        _build_fsmc,
        _c_smc,
        TUNERS_SPACE,
        (
            ("fsmc_slope", "SMC with the slope tuner (Table 1, or the designed one)"),
            ("fsmc_intercept", "SMC with the intercept tuner (Table 2, or the designed one)"),
            ("fsmc_gain", "SMC with the hitting-gain tuner (Section 4, or the designed one)"),
            ("fsmc_all", "SMC with all three tuners"),
        ),
        takes_tuners=True,
        suite_start="fsmc_all",
        exportable=True,
        takes_offset=True,
    ),
    Kind(
        "pid",
        "PID",
        "PID gains",
        "pid",
        _build_pid,
        _c_pid,
        (
            param("kp", 1.0, 1e4, "N/m", "proportional gain"),
            param("ki", 0.01, 1e3, "N/(m s)", "integral gain"),
            param("kd", 1.0, 1e4, "N s/m", "derivative gain"),
        ),
        (("pid", "PID (kp 100, ki 10, kd 200 on the paper vehicle; scaled to m_hat, lam)"),),
        "pid",
        PIDSpec,
        PID_FIELDS,
        has_switching_gain=False,
        checks_damping=False,
        exportable=True,
        suite_gains=_pid_gains,
    ),
    Kind(
        "super_twisting",
        "STA-SMC",
        "super-twisting gains",
        "super_twisting",
        _build_sta,
        _c_sta,
        (
            SURFACE[0],
            param("k1", 1.0, 2000.0, "N (m/s)^-1/2", "super-twisting proportional gain"),
            param("k2", 0.1, 2000.0, "N/s", "super-twisting integral gain"),
        ),
        (
            (
                "super_twisting",
                "super-twisting SMC (k1 47.4, k2 22 on the paper vehicle; Levant's rule, scaled)",
            ),
        ),
        "super_twisting",
        SuperTwistingSpec,
        SUPER_TWISTING_FIELDS,
        has_switching_gain=False,
        suite_gains=_sta_gains,
    ),
    Kind(
        "integral_smc",
        "ISMC",
        "integral SMC",
        "integral_smc",
        _build_ismc,
        _c_ismc,
        SURFACE,
        (("integral_smc", f"integral SMC (Utkin-Shi), {_SMC_SUITE}"),),
        "integral_smc",
        IntegralSMCSpec,
        INTEGRAL_SMC_FIELDS,
    ),
    Kind(
        "cascaded",
        "Cascaded-PI",
        "cascaded depth and heave-rate loops",
        "cascaded",
        _build_cascaded,
        _c_cascaded,
        (
            param("kp_depth", 0.02, 5.0, "1/s", "depth loop gain"),
            param("kp_rate", 5.0, 1e4, "N s/m", "rate loop proportional gain"),
            param("ki_rate", 0.5, 1e4, "N/m", "rate loop integral gain"),
            param("rate_max", 0.05, 3.0, "m/s", "heave-rate command limit", "linear"),
        ),
        (
            (
                "cascaded",
                "cascaded depth hold: P on depth, PI on heave rate (scaled to m_hat, lam, dz)",
            ),
        ),
        "cascaded",
        CascadedSpec,
        CASCADED_FIELDS,
        has_switching_gain=False,
        checks_damping=False,
        suite_gains=_cascaded_gains,
    ),
)
#: Every controller kind, by name, in the order of :data:`~fuzzysmc.scenario.CONTROLLER_KINDS`.
KINDS: Mapping[str, Kind] = {k.name: k for k in _RECORDS}
if tuple(KINDS) != CONTROLLER_KINDS:  # pragma: no cover - a kind added to one place only
    raise ImportError(f"KINDS {tuple(KINDS)} != ControllerKind {CONTROLLER_KINDS}")

# --------------------------------------------------------------------------------------------------
# Tuning: a point of a kind's space onto a controller, and back
# --------------------------------------------------------------------------------------------------

#: Tunable controller kinds (``--controller``); ``fsmc`` is SMC with all three fuzzy tuners.
TUNE_KINDS: tuple[str, ...] = tuple(k.name for k in _RECORDS if k.space)
#: The parameter space of each tunable kind (bounds wide enough for the shipped vehicles).
SPACES: Mapping[str, tuple[Param, ...]] = {k.name: k.space for k in _RECORDS if k.space}
_TOP = ("lam", "k", "phi")  # tuned keys of [controller] itself; the others are the section's


def _known(kind: str) -> Kind:
    if kind not in SPACES:
        raise ValueError(f"unknown tunable kind {kind!r} (known: {', '.join(TUNE_KINDS)})")
    return KINDS[kind]


def apply_values(spec: ControllerSpec, kind: str, values: Mapping[str, float]) -> ControllerSpec:
    """``spec`` (a controller of ``kind``) with the tuned ``values`` (every parameter of the
    kind's space, in its unit) written in; its other settings are kept."""
    info = _known(kind)
    v = dict(values)
    top: dict[str, Any] = {n: v.pop(n) for n in _TOP if n in v}
    if info.takes_tuners:
        slope, intercept, gain = tuned_tuners((spec.slope, spec.intercept, spec.gain), v)
        return replace(spec, **top, slope=slope, intercept=intercept, gain=gain)
    if info.section is None:
        return replace(spec, **top)
    section = replace(info.params(spec), **v)
    return replace(spec, **top, **{info.section: section})


def current_values(spec: ControllerSpec, kind: str) -> dict[str, float]:
    """The parameters of ``spec`` in the kind's space (the hand-picked starting point)."""
    info = _known(kind)
    own = asdict(info.params(spec)) if info.section is not None else {}
    if info.takes_tuners:
        own = tuner_values((spec.slope, spec.intercept, spec.gain))
    return {
        p.name: float(getattr(spec, p.name) if p.name in _TOP else own[p.name]) for p in info.space
    }
