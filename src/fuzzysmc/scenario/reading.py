"""Reading the controller and estimator sections, and the checks across keys."""

from __future__ import annotations

import math
from dataclasses import replace
from typing import Any, Literal

from fuzzysmc import limits
from fuzzysmc.control.smc import NominalModel, OffsetRemoval
from fuzzysmc.estimators import EstimatorKind
from fuzzysmc.fuzzy import FuzzyConfigError, membership_from_spec
from fuzzysmc.fuzzy.io.tuner import tuner_table
from fuzzysmc.plants.actuator import Actuator
from fuzzysmc.plants.depth import DepthPlant
from fuzzysmc.plants.disturbance import Disturbance
from fuzzysmc.plants.sensors import DepthSensor, decimation, delay_steps
from fuzzysmc.scenario.kinds import KINDS, TUNERS, ControllerSpec
from fuzzysmc.scenario.schema import (
    CONTROLLER_FIELDS,
    ESTIMATOR_FIELDS,
    ESTIMATOR_KIND,
    NOMINAL_FIELDS,
    OFFSET_FIELDS,
    TUNER_FIELDS,
    Reader,
    read_section,
    show,
)
from fuzzysmc.scenario.specs import (
    ESTIMATOR_KEYS,
    EstimatorSpec,
    InputSpec,
    SimulationSpec,
    TunerSpec,
)
from fuzzysmc.scenario.tuners import DEFAULT_TUNERS, build_fis

__all__ = ["check_realism", "read_controller", "read_estimator"]


def read_estimator(r: Reader | None) -> EstimatorSpec:
    default = EstimatorSpec()
    if r is None:
        return default
    r.expect("kind", *ESTIMATOR_FIELDS)
    kind: EstimatorKind = ESTIMATOR_KIND(r, "kind", default.kind)
    allowed = ESTIMATOR_KEYS[kind]
    kw: dict[str, Any] = {}
    for name, fn in ESTIMATOR_FIELDS.items():
        if not r.has(name):
            continue
        if name not in allowed:
            r.raw(name)
            known = ", ".join(allowed) if allowed else "none"
            r.fail(name, f"not a parameter of kind = {kind!r} (its parameters: {known})")
            continue
        kw[name] = fn(r, name, getattr(default, name))
    r.finish()
    spec = replace(default, kind=kind, **kw)
    if kind == "model" and spec.accel_psd == 0.0 and spec.bias_psd == 0.0:
        r.fail("bias_psd", "accel_psd and bias_psd cannot both be 0 (the filter would ignore y)")
    return spec


def check_realism(
    problems: list[str],
    *,
    plant: DepthPlant,
    actuator: Actuator,
    disturbance: Disturbance,
    sensor: DepthSensor | None,
    estimator: EstimatorSpec,
    simulation: SimulationSpec,
) -> None:
    """Cross-key checks of the realism extensions (after every key read cleanly)."""
    timing = simulation.timing
    if sensor is not None:
        try:
            decimation(sensor.rate, timing.dt)
        except ValueError as exc:
            problems.append(f"sensor.rate: {exc}")
        try:
            delay_steps(sensor.delay, timing.dt)
        except ValueError as exc:
            problems.append(f"sensor.delay: {exc}")
        if estimator.kind == "none":
            problems.append(
                "estimator.kind: a [sensor] needs an estimator of the heave velocity "
                "(kind = 'difference', 'levant', 'kalman' or 'model'); the velocity is never measured"
            )
    cur = disturbance.current
    if cur is not None:
        ratio = cur.hold / timing.h
        if abs(ratio - round(ratio)) > 1e-9 * max(1.0, ratio) or round(ratio) < 1:
            problems.append(
                f"disturbance.current.hold: {cur.hold!r} s must be a multiple of the integration "
                f"step simulation.dt / simulation.substeps = {timing.h!r} s"
            )
    wv = disturbance.waves
    if wv is not None and wv.band_high <= wv.band_low:
        problems.append(
            f"disturbance.waves.band_high: must exceed band_low = {wv.band_low:g}, "
            f"got {wv.band_high:g}"
        )
    drop = plant.payload_drop
    if drop is not None:
        a = abs(plant.mass_amplitude)
        m_after = plant.mass * (1.0 - a) + drop.delta_mass
        if m_after <= 0.0:
            problems.append(
                f"plant.payload_drop.delta_mass: the mass after the drop would reach {m_after:g} kg; "
                "it must stay > 0"
            )
    if actuator.deadband >= actuator.thrust_max:
        problems.append(
            f"actuator.deadband: {actuator.deadband:g} N must be below actuator.thrust_max = "
            f"{actuator.thrust_max:g} N, or the thruster never pushes"
        )


def _read_terms(r: Reader, name: str) -> tuple[tuple[str, Any], ...] | None:
    if not r.has(name):
        return None
    v = r.raw(name)
    if not isinstance(v, dict) or not v:
        r.fail(name, f"expected a non-empty table of term = parameters, got {show(v)}")
        return None
    out = []
    for term, params in v.items():
        try:
            membership_from_spec(params)
        except (ValueError, TypeError) as exc:
            r.fail(f"{name}.{term}", str(exc))
            continue
        out.append((term, params))
    return tuple(out)


def _read_tuner(r: Reader | None, which: str) -> TunerSpec | None:
    if r is None:
        return None
    base = DEFAULT_TUNERS[which]
    if r.has("file"):  # a FLL / .fis file: the table it stands for (fuzzysmc.fuzzy.io.tuner)
        try:
            table = tuner_table(r.data, tuple(base["inputs"]), str(base["output"]))
        except ValueError as exc:
            r.fail("file", str(exc))
            return None
        r = Reader(table, r.path, r.problems)
    r.expect(*(k for k in TUNER_FIELDS if k != "file"))
    if r.has("enabled"):
        en = r.raw("enabled")
        if not isinstance(en, bool):
            r.fail("enabled", f"expected true or false, got {show(en)}")
        elif not en:
            r.seen.update(r.data)
            return None
    inputs: list[InputSpec] = []
    in_tab = r.table("inputs")
    names = tuple(base["inputs"])
    if in_tab is not None:
        in_tab.expect(*names)
    for nm in names:
        sub = in_tab.table(nm) if in_tab is not None else None
        half = float(base["inputs"][nm])
        terms = None
        if sub is not None:
            sub.expect("range", "terms")
            half = sub.number("range", half, lo=0.0, lo_open=True)
            terms = _read_terms(sub, "terms")
            sub.finish()
        inputs.append(InputSpec(nm, half, terms))
    if in_tab is not None:
        in_tab.finish()
    singletons = dict(base["singletons"])
    if r.has("singletons"):
        sv = r.raw("singletons")
        if not isinstance(sv, dict) or not sv:
            r.fail("singletons", f"expected a non-empty table term = value, got {show(sv)}")
        else:
            user: dict[str, float] = {}
            for term, val in sv.items():
                if isinstance(val, bool) or not isinstance(val, int | float):
                    r.fail(f"singletons.{term}", f"expected a finite number, got {show(val)}")
                elif (bad := limits.number_problem(float(val))) is not None:
                    r.fail(f"singletons.{term}", bad)
                else:
                    user[term] = float(val)
            if set(user) == set(singletons) or "rules" in r.data:
                singletons = user if "rules" in r.data else {**singletons, **user}
            else:
                unknown = sorted(set(user) - set(singletons))
                if unknown:
                    r.fail(
                        "singletons",
                        f"unknown term(s) {', '.join(unknown)} for the default rules "
                        f"(known: {', '.join(singletons)}); give 'rules' to define new terms",
                    )
                singletons.update({k: v for k, v in user.items() if k in singletons})
    rules: tuple[str, ...] = tuple(base["rules"])
    if r.has("rules"):
        rv = r.raw("rules")
        if not isinstance(rv, list) or not rv:
            r.fail("rules", f"expected a non-empty array of rule strings, got {show(rv)}")
        elif len(rv) > limits.RULES_MAX:
            r.fail(
                "rules", f"{len(rv)} rules, more than the {limits.RULES_MAX} a rule base may have"
            )
        else:
            good = []
            for i, rule in enumerate(rv):
                if not isinstance(rule, str):
                    r.fail(f"rules[{i}]", f"expected a rule string, got {show(rule)}")
                else:
                    good.append(rule)
            rules = tuple(good)
    conj: Literal["min", "product"] = TUNER_FIELDS["conjunction"](r, "conjunction", "min")
    defz: Literal["weighted_average", "max_aggregation"] = TUNER_FIELDS["defuzzifier"](
        r, "defuzzifier", "weighted_average"
    )
    default = r.number("default", math.nan) if r.has("default") else None
    r.finish()
    spec = TunerSpec(
        inputs=tuple(inputs),
        output=str(base["output"]),
        singletons=tuple(singletons.items()),
        rules=rules,
        conjunction=conj,
        defuzzifier=defz,
        default=default,
    )
    _check_tuner(spec, r)
    return spec


def _check_tuner(spec: TunerSpec, r: Reader) -> None:
    """Build the FIS once so that rule and term errors surface with their key path."""
    try:
        build_fis(spec)
    except FuzzyConfigError as exc:
        msg = str(exc)
        if msg.startswith("rules["):
            idx, _, rest = msg.partition(":")
            r.problems.append(f"{r.path}.{idx}:{rest}")
        else:
            r.problems.append(f"{r.path}: {msg}")
    except ValueError as exc:
        r.problems.append(f"{r.path}: {exc}")


def _read_offset(r: Reader) -> OffsetRemoval | None:
    """``[controller.offset]``; its range must hold its start."""
    dflt = OffsetRemoval()
    before = len(r.problems)
    r.expect(*OFFSET_FIELDS)
    values = {key: fld(r, key, getattr(dflt, key)) for key, fld in OFFSET_FIELDS.items()}
    r.finish()
    if len(r.problems) > before:
        return None
    lo, hi, b0 = values["bias_min"], values["bias_max"], values["initial"]
    if not lo <= b0 <= hi:
        r.fail("initial", f"must lie in [bias_min, bias_max] = [{lo!r}, {hi!r}] N, got {b0!r}")
        return None
    return OffsetRemoval(**values)


def read_controller(r: Reader | None) -> ControllerSpec:
    default = ControllerSpec()
    if r is None:
        return default
    sections = [k for k in KINDS.values() if k.section is not None and k.fields is not None]
    r.expect(
        *CONTROLLER_FIELDS,
        "nominal",
        "offset",
        *TUNERS,
        *(k.section for k in sections if k.section),
    )
    f = CONTROLLER_FIELDS
    kind = f["kind"](r, "kind", default.kind)
    kind_ok = (
        r.data.get("kind", default.kind) == kind
    )  # an unknown kind: no advice about the default
    lam = f["lam"](r, "lam", default.lam)
    k = f["k"](r, "k", default.k)
    phi = f["phi"](r, "phi", default.phi)
    eta = f["eta"](r, "eta", default.eta)
    switching = f["switching"](r, "switching", default.switching)
    error = f["error"](r, "error", default.error)
    gating = f["gating"](r, "gating", default.gating)
    nominal = read_section(r.table("nominal"), NominalModel, NOMINAL_FIELDS)
    offset_tab = r.table("offset")
    offset = None
    if offset_tab is not None:
        if not KINDS[kind].takes_offset:
            takers = " or ".join(repr(k.name) for k in KINDS.values() if k.takes_offset)
            if kind_ok:
                r.fail("offset", f"offset removal needs kind = {takers} (kind is {kind!r})")
        else:
            offset = _read_offset(offset_tab)
    tuners = {w: _read_tuner(r.table(w), w) for w in TUNERS}
    section_specs: dict[str, Any] = {}
    for info in sections:
        which = info.section
        assert which is not None and info.fields is not None and info.spec_type is not None
        tab = r.table(which)
        if tab is not None and kind != info.name and kind_ok:
            r.fail(which, f"only used with kind = {info.name!r} (kind is {kind!r})")
        section_specs[which] = (
            read_section(tab, info.spec_type, info.fields)
            if tab is not None or kind == info.name
            else None
        )
    r.finish()
    active = [w for w, t in tuners.items() if t is not None]
    tuned = [k.name for k in KINDS.values() if k.takes_tuners]
    if not KINDS[kind].takes_tuners and active and kind_ok:
        r.fail(
            "kind",
            f"{kind!r} takes no tuners, but {', '.join(active)} given; use kind = "
            + " or ".join(repr(k) for k in tuned),
        )
    if KINDS[kind].takes_tuners and not active:
        r.fail("kind", f"{kind!r} needs at least one of [controller.slope], .intercept or .gain")
    if tuners["slope"] is not None and any(v <= 0.0 for v in tuners["slope"].singleton_values):
        r.fail("slope.singletons", "every slope singleton must be > 0 1/s (stable sliding line)")
    if tuners["gain"] is not None and any(v <= 0.0 for v in tuners["gain"].singleton_values):
        r.fail("gain.singletons", "every hitting-gain singleton must be > 0 N")
    return ControllerSpec(
        kind=kind,
        lam=lam,
        k=k,
        phi=phi,
        eta=eta,
        switching=switching,
        error=error,
        gating=gating,
        nominal=nominal,
        offset=offset,
        slope=tuners["slope"],
        intercept=tuners["intercept"],
        gain=tuners["gain"],
        **section_specs,
    )
