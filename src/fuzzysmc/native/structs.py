"""Filling the runtime's configuration structs from plain Python values.

* :func:`fis_struct`: a ``fsmc_fis_t`` from any object with the :class:`FisLike` attributes
  (``fuzzysmc.fuzzy.FuzzySystem.to_arrays()`` gives one), checked by ``fsmc_fis_check``;
* :class:`ControllerConfig`: a ``fsmc_sim_ctrl_cfg_t`` (controller and estimator of a batch) and
  the FIS structs it points to.

Enumerated settings are given by name (``"sat"``, ``"initial"``, ...) or by value; names and
values are those of the headers' enums (:attr:`fuzzysmc.native.CLib.enums`).
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any, Protocol

import numpy as np
import numpy.typing as npt

from .layout import leaf_fields
from .loader import CLib

__all__ = [
    "CONTROLLER_DEFAULTS",
    "CONTROLLER_ENUMS",
    "SHARED_FIELDS",
    "ControllerConfig",
    "FisLike",
    "code",
    "controller_members",
    "fill_estimator",
    "fis_struct",
    "number",
]


class FisLike(Protocol):
    """Attributes read from a FIS description (any object providing them works)."""

    @property
    def lo(self) -> npt.ArrayLike: ...  # (n_inputs,) universe lower bounds
    @property
    def hi(self) -> npt.ArrayLike: ...  # (n_inputs,) universe upper bounds
    @property
    def mf(self) -> npt.ArrayLike: ...  # (n_inputs, max_terms, 4): a, b, c, d
    @property
    def mf_open(self) -> npt.ArrayLike: ...  # (n_inputs, max_terms, 2): open_left/right
    @property
    def n_terms(self) -> npt.ArrayLike: ...  # (n_inputs,)
    @property
    def rules(self) -> npt.ArrayLike: ...  # (n_rules, n_inputs) term indices, -1 = any
    @property
    def rule_out(self) -> npt.ArrayLike: ...  # (n_rules,) output singleton index
    @property
    def singletons(self) -> npt.ArrayLike: ...  # (n_out,)
    @property
    def default(self) -> float: ...  # output when no rule fires
    @property
    def conjunction(self) -> int | str: ...  # "min", "product" (fsmc_conjunction_t)
    @property
    def defuzzifier(self) -> int | str: ...  # "weighted_average", "max_aggregation"


#: Values of the controller fields a mapping may omit, by C field name (any kind); every other
#: leaf field of the kind's configuration struct is required but ``dt`` (the configuration's
#: control period, :data:`SHARED_FIELDS`).
CONTROLLER_DEFAULTS: dict[str, object] = {
    "sigma": 1.0,
    "d_hat": 0.0,
    "d_l_hat": 0.0,
    "net_weight_hat": 0.0,
    "bias_rate": 0.0,
    "bias_min": 0.0,
    "bias_max": 0.0,
    "bias_init": 0.0,
    "ki": 0.0,
    "kd": 0.0,
    "ki_rate": 0.0,
    "u_limit": float("inf"),
    "switching": "sat",
    "gating": "current",
    "initial": "zero_surface",
    "feedforward": True,
    "slope": None,
    "intercept": None,
    "gain": None,
}
#: The enum of each enumerated controller field (given by name or by value).
CONTROLLER_ENUMS: dict[str, str] = {
    "switching": "fsmc_switch_t",
    "gating": "fsmc_gate_t",
    "initial": "fsmc_ismc_init_t",
}

#: The attributes read from a FIS description: those of :class:`FisLike`, in its order.
_FIS_FIELDS = tuple(name for name, v in vars(FisLike).items() if isinstance(v, property))


def code(value: object, table: Mapping[str, int], what: str) -> int:
    """The enum value of ``value`` (a name of ``table`` or one of its values)."""
    if isinstance(value, str):
        if value not in table:
            raise ValueError(f"{what}: unknown value {value!r} (expected one of {sorted(table)})")
        return table[value]
    if isinstance(value, (int, np.integer)) and not isinstance(value, bool):
        if int(value) not in table.values():
            raise ValueError(f"{what}: unknown code {value}")
        return int(value)
    raise TypeError(f"{what}: expected a string or an int, got {type(value).__name__}")


def number(
    cfg: Mapping[str, object], key: str, default: float | None = None, *, what: str = "controller"
) -> float:
    """``cfg[key]`` as a float (any real number, numpy scalars included); ``default`` when
    absent (``None``: required)."""
    value = cfg.get(key, default)
    if value is None:
        raise ValueError(f"{what}.{key} is required")
    if isinstance(value, bool) or not isinstance(value, (int, float, np.integer, np.floating)):
        raise TypeError(f"{what}.{key}: expected a number, got {type(value).__name__}")
    return float(value)


def fis_struct(clib: CLib, fis: object, what: str) -> Any:
    """A checked ``fsmc_fis_t *`` (cffi pointer owning its memory) filled from ``fis``."""
    missing = [name for name in _FIS_FIELDS if not hasattr(fis, name)]
    if missing:
        raise TypeError(f"{what}: not a FIS description (missing {', '.join(missing)})")
    f = {name: getattr(fis, name) for name in _FIS_FIELDS}
    lo = np.asarray(f["lo"], dtype=np.float64).reshape(-1)
    hi = np.asarray(f["hi"], dtype=np.float64).reshape(-1)
    mf = np.asarray(f["mf"], dtype=np.float64)
    mf_open = np.asarray(f["mf_open"])
    n_terms = np.asarray(f["n_terms"], dtype=np.int64).reshape(-1)
    rules = np.asarray(f["rules"], dtype=np.int64)
    rule_out = np.asarray(f["rule_out"], dtype=np.int64).reshape(-1)
    singletons = np.asarray(f["singletons"], dtype=np.float64).reshape(-1)
    enums = clib.enums
    conjunction = code(f["conjunction"], enums["fsmc_conjunction_t"], f"{what}.conjunction")
    defuzzifier = code(f["defuzzifier"], enums["fsmc_defuzz_t"], f"{what}.defuzzifier")
    n_in = lo.shape[0]
    if rules.ndim == 1:
        rules = rules.reshape(-1, 1)
    n_rules, n_out = rules.shape[0], singletons.shape[0]
    cap_in, cap_terms, cap_rules = clib.max_inputs, clib.max_terms, clib.max_rules
    if not 1 <= n_in <= cap_in:
        raise ValueError(f"{what}: {n_in} inputs, the C runtime supports 1..{cap_in}")
    if not 1 <= n_rules <= cap_rules:
        raise ValueError(f"{what}: {n_rules} rules, the C runtime supports 1..{cap_rules}")
    if not 1 <= n_out <= cap_terms:
        raise ValueError(f"{what}: {n_out} output terms, the C runtime supports 1..{cap_terms}")
    if hi.shape != (n_in,) or n_terms.shape != (n_in,) or rules.shape[1] != n_in:
        raise ValueError(f"{what}: lo, hi, n_terms and rules disagree on the number of inputs")
    if mf.ndim != 3 or mf.shape[0] != n_in or mf.shape[2] != 4:
        raise ValueError(f"{what}.mf: expected shape (n_inputs, max_terms, 4), got {mf.shape}")
    if mf_open.shape[:2] != mf.shape[:2] or mf_open.shape[2] != 2:
        raise ValueError(f"{what}.mf_open: expected shape {mf.shape[:2] + (2,)}")
    if rule_out.shape != (n_rules,):
        raise ValueError(f"{what}.rule_out: expected {n_rules} entries")
    s = np.zeros((), dtype=clib.fis_dtype)
    s["n_inputs"], s["n_rules"], s["n_out"] = n_in, n_rules, n_out
    s["conjunction"], s["defuzzifier"] = conjunction, defuzzifier
    s["default_value"] = float(f["default"])
    for i in range(n_in):
        nt = int(n_terms[i])
        if not 1 <= nt <= min(cap_terms, mf.shape[1]):
            raise ValueError(f"{what}.n_terms[{i}] = {nt} is out of range")
        s["n_terms"][i], s["lo"][i], s["hi"][i] = nt, lo[i], hi[i]
        terms = s["mf"][i]
        for j, name in enumerate("abcd"):
            terms[name][:nt] = mf[i, :nt, j]
        terms["open_left"][:nt] = mf_open[i, :nt, 0].astype(bool)
        terms["open_right"][:nt] = mf_open[i, :nt, 1].astype(bool)
    s["singletons"][:n_out] = singletons
    s["rules"][:n_rules, :n_in] = rules
    s["rule_out"][:n_rules] = rule_out
    ffi = clib.ffi
    p = ffi.new("fsmc_fis_t *")
    ffi.memmove(p, s.tobytes(), ffi.sizeof("fsmc_fis_t"))
    status = clib.lib.fsmc_fis_check(p)
    if status != 0:
        raise ValueError(
            f"{what}: rejected by fsmc_fis_check ({clib.status_text(status)}): check "
            "term order a <= b <= c <= d, lo < hi, finite values and term indices"
        )
    return p


def controller_members(clib: CLib) -> dict[str, tuple[str, tuple[str, ...]]]:
    """Controller kind -> (its member of ``fsmc_sim_ctrl_cfg_t``, that struct's leaf field names,
    :func:`~fuzzysmc.native.layout.leaf_fields`: the nominal model's ``m_hat``... in place of
    ``model``).

    The header's rule: the members following ``kind`` are one configuration per enumerator of
    ``fsmc_ctrl_kind_t``, in the enumerators' order (read here from the declarations)."""
    ffi = clib.ffi
    members = [(n, f.type) for n, f in ffi.typeof("fsmc_sim_ctrl_cfg_t").fields][1:]
    kinds = sorted(clib.enums["fsmc_ctrl_kind_t"].items(), key=lambda kv: kv[1])
    if len(members) < len(kinds) or any(t.kind != "struct" for _, t in members[: len(kinds)]):
        raise ValueError("fsmc_sim_ctrl_cfg_t: expected one struct member per controller kind")
    return {
        name: (member, tuple(leaf_fields(ffi, ctype)))
        for (name, _), (member, ctype) in zip(kinds, members, strict=False)
    }


#: Fields of ``fsmc_sim_ctrl_cfg_t`` that replace the kinds' own (``pid.dt``, ``smc.phi``...):
#: the control period [s] and the boundary layer [m/s], stated once per configuration.
SHARED_FIELDS = ("dt", "phi")


def _field(root: Any, path: tuple[str, ...]) -> tuple[Any, str]:
    """The struct holding the leaf at ``path`` below ``root``, and the leaf's name."""
    for name in path[:-1]:
        root = getattr(root, name)
    return root, path[-1]


def _leaf_type(struct: Any, path: tuple[str, ...]) -> Any:
    ct = struct
    for name in path:
        ct = dict(ct.fields)[name].type
    return ct


def _fill(
    clib: CLib, target: Any, ctype: Any, cfg: Mapping[str, object], what: str
) -> dict[str, Any]:
    """Write the leaf fields of ``target`` (a cffi struct of type ``ctype``) from ``cfg`` by their
    C names; :data:`SHARED_FIELDS` are skipped. Returns the FIS structs written (by field)."""
    ffi, enums = clib.ffi, clib.enums
    fis: dict[str, Any] = {}
    for leaf, path in leaf_fields(ffi, ctype).items():
        if leaf in SHARED_FIELDS:
            continue
        holder, name = _field(target, path)
        lt = _leaf_type(ctype, path)
        if lt.kind == "pointer" and lt.item.cname == "fsmc_fis_t":
            value = cfg.get(leaf)
            if value is not None:
                fis[leaf] = fis_struct(clib, value, f"{what}.{leaf}")
                setattr(holder, name, fis[leaf])
        elif leaf in CONTROLLER_ENUMS:
            value = cfg.get(leaf, CONTROLLER_DEFAULTS[leaf])
            setattr(holder, name, code(value, enums[CONTROLLER_ENUMS[leaf]], f"{what}.{leaf}"))
        elif lt.kind == "primitive" and lt.cname == "int32_t":  # a flag (feedforward)
            setattr(holder, name, int(bool(cfg.get(leaf, CONTROLLER_DEFAULTS.get(leaf)))))
        else:
            default = CONTROLLER_DEFAULTS.get(leaf)
            if leaf == "k" and cfg.get("gain") is not None:
                default = 0.0  # the gain tuner gives k
            assert default is None or isinstance(default, float)
            setattr(holder, name, number(cfg, leaf, default, what=what))
    return fis


class ControllerConfig:
    """A ``fsmc_sim_ctrl_cfg_t`` (``.cfg``, a cffi pointer) and the FIS structs it points to,
    kept alive together. ``dt`` [s] is its one control period (``cfg.dt``, which replaces the
    ``dt`` of PID, the baselines and the estimator).

    ``cfg`` holds ``kind`` (a name or value of ``fsmc_ctrl_kind_t``, default ``"smc"``), the
    leaf fields of that kind's configuration struct by their C names (numbers; the nominal
    model's ``m_hat``, ``c_hat``, ... by theirs; the enumerated ones of :data:`CONTROLLER_ENUMS`
    by name or value; FIS pointers as :class:`FisLike` or ``None``; absent ones take
    :data:`CONTROLLER_DEFAULTS`) and ``phi`` [m/s], the one boundary layer (``cfg.phi``: the
    SMC's and the integral SMC's, required for them, and the reaching metrics'; NaN when
    absent)."""

    def __init__(self, clib: CLib, cfg: Mapping[str, object], dt: float) -> None:
        self.clib = clib
        kinds = clib.enums["fsmc_ctrl_kind_t"]
        c = clib.ffi.new("fsmc_sim_ctrl_cfg_t *")
        c.kind = kind = code(cfg.get("kind", "smc"), kinds, "controller.kind")
        name = next(n for n, v in kinds.items() if v == kind)
        member, fields = controller_members(clib)[name]
        allowed = {"kind", "phi", *fields} - {"dt"}
        unknown = set(cfg) - allowed
        if unknown:
            raise ValueError(f"controller: unknown keys {sorted(unknown)} for kind {name!r}")
        ctype = dict(clib.ffi.typeof("fsmc_sim_ctrl_cfg_t").fields)[member].type
        self.fis: dict[str, Any] = _fill(clib, getattr(c, member), ctype, cfg, "controller")
        c.dt = float(dt)
        if "phi" in fields or cfg.get("phi") is not None:
            c.phi = number(cfg, "phi")
        else:
            c.phi = float("nan")
        self.cfg: Any = c

    def set_estimator(self, est: Mapping[str, object] | None) -> None:
        """Fill the batch's ``fsmc_est_cfg_t`` (:func:`fill_estimator`; its period is
        ``cfg.dt``)."""
        fill_estimator(self.clib, self.cfg.est, est)


def fill_estimator(clib: CLib, e: Any, est: Mapping[str, object] | None) -> None:
    """Fill the ``fsmc_est_cfg_t`` ``e``: ``kind`` and the parameters :attr:`CLib.est_params`
    (its leaf fields but ``kind`` and ``dt``; absent ones are 0). ``None`` or kind ``"none"``: no
    estimator. Its control period is the ``dt`` of the ``fsmc_sim_ctrl_cfg_t`` holding it."""
    if est is None:
        e.kind = clib.enums["fsmc_est_kind_t"]["none"]
        return
    unknown = set(est) - {"kind", *clib.est_params}
    if unknown:
        raise ValueError(f"estimator: unknown keys {sorted(unknown)}")
    e.kind = code(est.get("kind", "none"), clib.enums["fsmc_est_kind_t"], "estimator.kind")
    paths = leaf_fields(clib.ffi, "fsmc_est_cfg_t")
    for name in clib.est_params:
        holder, leaf = _field(e, paths[name])
        setattr(holder, leaf, number(est, name, 0.0, what="estimator"))
