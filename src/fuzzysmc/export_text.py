"""C99 text of an exported controller's data: literals, FIS tables, ``<name>_config.h/.c``.

Part of :mod:`fuzzysmc.export` (which documents the exported files); every literal is the shortest
decimal that reads back to the same binary64, inside ``FSMC_R()``.
"""

from __future__ import annotations

import functools
import math
import re
from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np

from fuzzysmc._version import __version__
from fuzzysmc.control.smc import NominalModel
from fuzzysmc.native.names import c_constant
from fuzzysmc.native.structs import CONTROLLER_ENUMS
from fuzzysmc.runtime import find_source_dir
from fuzzysmc.scenario import Scenario
from fuzzysmc.scenario.kinds import c_model

__all__ = ["MODEL_FIELDS", "ExportError", "cfg_initializer", "field_notes"]

TUNERS = ("slope", "intercept", "gain")
_TUNER_DOC = {
    "slope": "slope tuner (paper Table 1): lam [1/s] from (e [m], e_dot [m/s])",
    "intercept": "intercept tuner (paper Table 2): gamma [m/s] from (e [m], e_dot [m/s])",
    "gain": "gain tuner (paper Section 4): k [N] from s [m/s]",
}
_CONJ_C = ("FSMC_CONJ_MIN", "FSMC_CONJ_PRODUCT")
_DEFUZZ_C = ("FSMC_DEFUZZ_WEIGHTED_AVERAGE", "FSMC_DEFUZZ_MAX_AGGREGATION")


#: The fields of the runtime's nominal model (``fsmc_model_t``), as the kinds' configurations
#: name them (:func:`fuzzysmc.scenario.kinds.c_model`).
MODEL_FIELDS = tuple(c_model(NominalModel()))


class ExportError(ValueError):
    """The scenario or the name cannot be exported (a user error: exit code 2 in the CLI)."""


def c_real(x: float) -> str:
    """A ``fsmc_real_t`` literal: the shortest round-trip decimal of ``x`` inside ``FSMC_R()``."""
    v = float(x)
    if math.isnan(v):
        return "((fsmc_real_t)NAN)"
    if math.isinf(v):
        return "((fsmc_real_t)INFINITY)" if v > 0 else "(-(fsmc_real_t)INFINITY)"
    text = repr(v)  # shortest string that reads back to the same double
    if "e" not in text and "." not in text:
        text += ".0"  # FSMC_R pastes an 'f' suffix in float builds: needs a floating literal
    return f"FSMC_R({text})"


def c_comment(text: str) -> str:
    """Text safe inside a C block comment (one line)."""
    return " ".join(text.replace("*/", "* /").replace("/*", "/ *").split())


def _join(items: Sequence[str]) -> str:
    return "{" + ", ".join(items) + "}"


def _fis_initializer(sym: str, fis: Any, which: str) -> str:
    """``const fsmc_fis_t <sym> = {...};`` from a :class:`~fuzzysmc.fuzzy.system.FISArrays`."""
    n_in = len(fis.lo)
    n_terms = [int(v) for v in fis.n_terms]
    rules = np.asarray(fis.rules, dtype=np.int64).reshape(-1, n_in)
    rule_out = [int(v) for v in fis.rule_out]
    singletons = [float(v) for v in fis.singletons]
    lines = [
        f"/* {_TUNER_DOC[which]}; inputs {', '.join(fis.input_names)} -> {fis.output_name} */",
        f"const fsmc_fis_t {sym} = {{",
        f"    .n_inputs = {n_in},",
        f"    .n_rules = {rules.shape[0]},",
        f"    .n_out = {len(singletons)},",
        f"    .conjunction = {_CONJ_C[int(fis.conjunction)]},",
        f"    .defuzzifier = {_DEFUZZ_C[int(fis.defuzzifier)]},",
        f"    .n_terms = {_join([str(n) for n in n_terms])},",
        f"    .lo = {_join([c_real(v) for v in fis.lo])},",
        f"    .hi = {_join([c_real(v) for v in fis.hi])},",
        "    .mf =",
        "        {",
    ]
    for i in range(n_in):
        lines.append(f"            {{/* {fis.input_names[i]} */")
        for t in range(n_terms[i]):
            a, b, c, d = (float(v) for v in fis.mf[i][t])
            ol, orr = (int(bool(v)) for v in fis.mf_open[i][t])
            lines.append(
                f"             {{{c_real(a)}, {c_real(b)}, {c_real(c)}, {c_real(d)}, {ol}, {orr}}},"
                f" /* {fis.term_names[i][t]} */"
            )
        lines.append("            },")
    lines.append("        },")
    lines.append(
        "    .singletons = "
        + _join([c_real(v) for v in singletons])
        + ", /* "
        + " ".join(fis.output_term_names)
        + " */"
    )
    lines.append(f"    .default_value = {c_real(fis.default)}, /* output when no rule fires */")
    lines.append("    .rules =")
    lines.append("        {")
    for r in range(rules.shape[0]):
        names = []
        for i in range(n_in):
            ti = int(rules[r, i])
            names.append(f"{fis.input_names[i]} {'any' if ti < 0 else fis.term_names[i][ti]}")
        names_txt = ", ".join(names)
        out_txt = fis.output_term_names[rule_out[r]]
        lines.append(
            "            "
            + _join([str(int(v)) for v in rules[r]])
            + f", /* {names_txt} -> {out_txt} */"
        )
    lines.append("        },")
    lines.append(f"    .rule_out = {_join([str(v) for v in rule_out])},")
    lines.append("};")
    return "\n".join(lines)


def _limits(fis_list: Sequence[Any]) -> tuple[int, int, int]:
    n_in = max((len(f.lo) for f in fis_list), default=1)
    n_terms = max(
        (max([int(v) for v in f.n_terms] + [len(f.singletons)]) for f in fis_list), default=1
    )
    n_rules = max(
        (int(np.asarray(f.rules).reshape(len(f.rule_out), -1).shape[0]) for f in fis_list),
        default=1,
    )
    return n_in, n_terms, n_rules


def provenance(sc: Scenario) -> str:
    return (
        f"Generated by fuzzysmc {__version__} (export-c) from scenario "
        f"'{c_comment(sc.name)}', sha256 {sc.digest()[:16]}."
    )


def config_h(sc: Scenario, name: str, tuners: Sequence[str], is_pid: bool) -> str:
    guard = f"FSMC_EXPORT_{name}_CONFIG_H"
    decl = []
    for which in tuners:
        decl.append(f"extern const fsmc_fis_t {name}_{which}; /* {_TUNER_DOC[which]} */")
    if is_pid:
        decl.append(
            f"extern const fsmc_pid_cfg_t {name}_pid_cfg; /* PID baseline: fsmc_pid_init(&pid, "
            f"&{name}_pid_cfg) */"
        )
    else:
        decl.append(
            f"extern const fsmc_smc_cfg_t {name}_smc_cfg; /* fsmc_smc_init(&ctrl, &{name}_smc_cfg) */"
        )
    decl.append(f"extern const fsmc_real_t {name}_dt; /* s, control period it was designed for */")
    body = "\n".join(decl)
    return f"""/*
 * {name}_config.h - exported controller configuration (data only).
 * {provenance(sc)}
 *
 * Every symbol is prefixed with "{name}_", so several exported controllers link into one binary.
 * Compile {name}_config.c with the same FSMC_USE_FLOAT and FSMC_FIS_MAX_* settings as the
 * runtime (the CMake target fsmc::fsmc propagates them).
 */
#ifndef {guard}
#define {guard}

#include "fsmc/fsmc.h"

#ifdef __cplusplus
extern "C" {{
#endif

{body}

#ifdef __cplusplus
}}
#endif

#endif /* {guard} */
"""


@functools.cache
def field_notes() -> dict[tuple[str, str], str]:
    """(struct, field) -> the comment of the field's declaration in the runtime's headers
    (``include/fsmc/*.h`` of :func:`fuzzysmc.runtime.find_source_dir`; empty without one): the
    units and bounds the exported initializers repeat, stated in the headers only."""
    folder = find_source_dir()
    notes: dict[tuple[str, str], str] = {}
    if folder is None:
        return notes
    for header in sorted((folder / "include" / "fsmc").glob("*.h")):
        for body, struct in _STRUCT.findall(header.read_text(encoding="utf-8")):
            for line in body.splitlines():
                m = _FIELD.match(line)
                if m:
                    notes[(struct, m.group(1))] = c_comment(m.group(2))
    return notes


_STRUCT = re.compile(r"typedef struct \{(.*?)\}\s*(\w+);", re.S)
_FIELD = re.compile(r"\s*[\w\s*]*?\b(\w+)(?:\[[^\]]*\])*;\s*/\*\s*(.*?)\s*\*/")


def _line(struct: str, key: str, text: str, indent: str = "    ") -> str:
    note = field_notes().get((struct, key))
    return f"{indent}.{key} = {text}," + (f" /* {note} */" if note else "")


def cfg_initializer(
    ctype: str, sym: str, cfg: Mapping[str, object], prefix: str, doc: str, storage: str = ""
) -> str:
    """``const <ctype> <sym> = {...};``: a designated initializer of every field of ``cfg`` (the
    kind's C configuration, :func:`fuzzysmc.cstructs.controller_config`, keyed by the C field
    names the binding fills too), the nominal model's fields nested in ``.model``, each with the
    comment of its header declaration. A tuner is ``&<prefix>_<tuner>`` (or 0: off), an
    enumerated field its enumerator."""
    model = {k: cfg[k] for k in MODEL_FIELDS if k in cfg}
    lines = [f"/* {c_comment(doc)} */", f"{storage}const {ctype} {sym} = {{"]
    for key, value in cfg.items():
        if key == "kind" or (key in model and key != next(iter(model))):
            continue
        if key in model:
            note = field_notes().get((ctype, "model"))
            lines.append("    .model = {" + (f" /* {note} */" if note else ""))
            for k, v in model.items():
                lines.append(_line("fsmc_model_t", k, c_real(_real(v)), "        "))
            lines.append("    },")
        elif key in TUNERS:
            lines.append(_line(ctype, key, f"&{prefix}_{key}" if value is not None else "0"))
        elif key in CONTROLLER_ENUMS:
            lines.append(_line(ctype, key, c_constant(CONTROLLER_ENUMS[key], str(value))))
        elif isinstance(value, bool):
            lines.append(_line(ctype, key, str(int(value))))
        else:
            lines.append(_line(ctype, key, c_real(_real(value))))
    lines.append("};")
    return "\n".join(lines)


def _real(value: object) -> float:
    if not isinstance(value, (int, float)):
        raise TypeError(f"expected a number, got {type(value).__name__}")
    return float(value)


def _cfg_c(name: str, cfg: dict[str, Any], sc: Scenario) -> str:
    if cfg["kind"] == "pid":
        fields = {k: v for k, v in cfg.items() if k != "kind"}
        fields["dt"] = sc.simulation.dt  # s, the period its integrator assumes
        doc = "PID baseline: e = z_d - z, conditional-integration anti-windup (fsmc/pid.h)"
        return cfg_initializer("fsmc_pid_cfg_t", f"{name}_pid_cfg", fields, name, doc)
    doc = f"{sc.controller.label}: sliding mode controller of Eq. (12) (fsmc/smc.h)"
    fields = dict(cfg)
    if float(cfg.get("bias_rate", 0.0)) != 0.0:  # offset removal integrates over the period
        fields["dt"] = sc.simulation.dt
    return cfg_initializer("fsmc_smc_cfg_t", f"{name}_smc_cfg", fields, name, doc)


def config_c(sc: Scenario, name: str, cfg: dict[str, Any], tuners: Sequence[str]) -> str:
    fis_list = [cfg[w] for w in tuners]
    parts = [
        f"""/*
 * {name}_config.c - exported controller configuration: const data only, no code.
 * {provenance(sc)}
 */
#include "{name}_config.h"
"""
    ]
    if fis_list:
        n_in, n_terms, n_rules = _limits(fis_list)
        parts.append(
            f"#if FSMC_FIS_MAX_INPUTS < {n_in} || FSMC_FIS_MAX_TERMS < {n_terms} || "
            f"FSMC_FIS_MAX_RULES < {n_rules}\n"
            f'#error "{name}_config.c needs FSMC_FIS_MAX_INPUTS >= {n_in}, '
            f'FSMC_FIS_MAX_TERMS >= {n_terms} and FSMC_FIS_MAX_RULES >= {n_rules}"\n'
            "#endif\n"
        )
    for which in tuners:
        parts.append(_fis_initializer(f"{name}_{which}", cfg[which], which) + "\n")
    parts.append(_cfg_c(name, cfg, sc) + "\n")
    parts.append(
        f"const fsmc_real_t {name}_dt = {c_real(sc.simulation.dt)}; /* s, control period */\n"
    )
    return "\n".join(parts)
