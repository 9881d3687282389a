"""Struct layouts and enum tables, read from the cffi declarations of the headers.

:func:`check_layout` compares every field (name, offset, type, size) of every struct that crosses
the boundary with the library's own table (``fsmc_sim_abi_fields``, filled by the compiler that
built it); :func:`dtype_of` gives the numpy structured dtype of a struct, offsets included;
:func:`enum_table` the Python names of an enum's values; :func:`leaf_fields` the fields of a
struct with its nested structs opened (the one field list the binding fills configurations from).
"""

from __future__ import annotations

from typing import Any

import cffi
import numpy as np

from .names import ENUM_PREFIXES, python_name

__all__ = [
    "BOUNDARY_STRUCTS",
    "boundary_structs",
    "check_layout",
    "dtype_of",
    "enum_table",
    "leaf_fields",
]

BOUNDARY_STRUCTS: tuple[str, ...] = (
    "fsmc_fis_t",
    "fsmc_est_cfg_t",
    "fsmc_sim_ctrl_cfg_t",
    "fsmc_sim_cfg_t",
    "fsmc_plant_t",
    "fsmc_actuator_cfg_t",
    "fsmc_dist_t",
    "fsmc_ref_t",
    "fsmc_sim_run_t",
    "fsmc_sim_metrics_t",
    "fsmc_sim_out_t",
    "fsmc_sim_abi_t",
    "fsmc_abi_field_t",
    "fsmc_ctrl_in_t",
    "fsmc_ctrl_out_t",
    "fsmc_sim_ctrl_state_t",
    "fsmc_est_t",
    "fsmc_est_out_t",
)
"""Structs the binding reads or writes: each, and every struct it contains or points to
(:func:`boundary_structs`: a controller kind's configuration, the FIS terms...), must be fully
described by the library's table."""


def boundary_structs(ffi: Any) -> tuple[str, ...]:
    """:data:`BOUNDARY_STRUCTS` and the structs their fields hold or point to, found in the
    declarations (so a new controller kind's configuration struct is checked without a list)."""
    out: list[str] = []
    todo = [ffi.typeof(name) for name in BOUNDARY_STRUCTS]
    while todo:
        ct = todo.pop(0)
        while ct.kind in ("pointer", "array"):
            ct = ct.item
        if ct.kind != "struct" or ct.cname in out:
            continue
        out.append(ct.cname)
        if ct.cname not in _OPAQUE:
            todo.extend(f.type for _, f in ct.fields or [])
    return tuple(out)


#: Structs whose members are private states: their own rows (offset, size, type of each member)
#: are checked, not the members' insides.
_OPAQUE = ("fsmc_sim_ctrl_state_t",)

_PRIMITIVES = {
    "double": np.float64,
    "float": np.float32,
    "int8_t": np.int8,
    "int32_t": np.int32,
    "int64_t": np.int64,
}


def _field_dtype(ffi: Any, ctype: Any) -> np.dtype[Any]:
    kind = ctype.kind
    if kind == "struct":
        return dtype_of(ffi, ctype)
    if kind == "pointer":
        return np.dtype(np.uintp)
    if kind == "array":
        return np.dtype((_field_dtype(ffi, ctype.item), (ctype.length,)))
    if kind in ("primitive", "enum") and ctype.cname in _PRIMITIVES:
        return np.dtype(_PRIMITIVES[ctype.cname])
    raise TypeError(f"no numpy equivalent of the C type {ctype.cname}")


def dtype_of(ffi: Any, ctype: Any) -> np.dtype[np.void]:
    """numpy structured dtype of a cffi struct type (names, offsets and itemsize of the C
    layout; pointers as ``uintp`` addresses)."""
    ct = ffi.typeof(ctype) if isinstance(ctype, str) else ctype
    fields = ct.fields or []
    spec = {
        "names": [name for name, _ in fields],
        "formats": [_field_dtype(ffi, f.type) for _, f in fields],
        "offsets": [f.offset for _, f in fields],
        "itemsize": ffi.sizeof(ct),
    }
    dtype: np.dtype[np.void] = np.dtype(spec)  # type: ignore[call-overload]
    return dtype


def leaf_fields(ffi: Any, ctype: Any) -> dict[str, tuple[str, ...]]:
    """Leaf field name -> its path in the struct ``ctype`` (a name or a cffi type), in declaration
    order: a field of a nested struct (``fsmc_smc_cfg_t.model``, a ``fsmc_model_t``) is named by
    its own C name (``m_hat`` -> ``("model", "m_hat")``); arrays and pointers are leaves. The
    leaf names of a struct must be unique (``ValueError`` otherwise: they are the keys a
    configuration is given by)."""
    ct = ffi.typeof(ctype) if isinstance(ctype, str) else ctype
    out: dict[str, tuple[str, ...]] = {}
    for name, f in ct.fields or []:
        if f.type.kind == "struct":
            inner = {leaf: (name, *path) for leaf, path in leaf_fields(ffi, f.type).items()}
        else:
            inner = {name: (name,)}
        for leaf, path in inner.items():
            if leaf in out:
                raise ValueError(f"{ct.cname}: two fields named {leaf!r} once nesting is opened")
            out[leaf] = path
    return out


def enum_table(ffi: Any, enum: str) -> dict[str, int]:
    """Python name -> value of the enumerators of ``enum`` (see :mod:`fuzzysmc.native.names`),
    in value order."""
    elements: dict[int, str] = ffi.typeof(enum).elements
    table: dict[str, int] = {}
    for value in sorted(elements):
        name = python_name(enum, elements[value])
        if name is not None:
            table[name] = int(value)
    return table


def enum_tables(ffi: Any) -> dict[str, dict[str, int]]:
    """:func:`enum_table` of every enum of :data:`~fuzzysmc.native.names.ENUM_PREFIXES`."""
    return {enum: enum_table(ffi, enum) for enum in ENUM_PREFIXES}


def _text(ffi: Any, p: Any) -> str:
    return str(ffi.string(p).decode()) if p != ffi.NULL else ""


def check_layout(ffi: Any, lib: Any) -> list[str]:
    """Differences between the layout cffi derives from the headers and the library's own table;
    empty when every field of :func:`boundary_structs` has the same name, order, offset, type
    and size on both sides."""
    rows_p = ffi.new("fsmc_abi_field_t **")
    n = int(lib.fsmc_sim_abi_fields(rows_p))
    rows = rows_p[0]
    table: dict[tuple[str, str], tuple[str, int, int]] = {}
    order: dict[str, list[str]] = {}
    for i in range(n):
        r = rows[i]
        struct, field = _text(ffi, r.struct_name), _text(ffi, r.field_name)
        table[(struct, field)] = (_text(ffi, r.field_type), int(r.offset), int(r.size))
        if field:
            order.setdefault(struct, []).append(field)
    problems: list[str] = []
    try:
        structs = boundary_structs(ffi)
    except cffi.CDefError:  # declarations older than this binding
        structs = BOUNDARY_STRUCTS
    for struct in structs:
        try:
            ct = ffi.typeof(struct)
        except cffi.CDefError:  # declarations older than this binding
            problems.append(f"{struct}: not declared by the headers (rebuild the library)")
            continue
        size_row = table.get((struct, ""))
        if size_row is None:
            problems.append(f"{struct}: not described by the library")
            continue
        if size_row[2] != ffi.sizeof(ct):
            problems.append(
                f"sizeof({struct}) is {size_row[2]} in the library, {ffi.sizeof(ct)} in the headers"
            )
        names = [name for name, _ in ct.fields]
        if names != order.get(struct, []):
            problems.append(
                f"{struct}: fields {order.get(struct, [])} in the library, {names} in the headers"
            )
        for name, f in ct.fields:
            row = table.get((struct, name))
            if row is None:
                continue  # reported with the field list above
            ty, offset, size = row
            if offset != f.offset:
                problems.append(
                    f"{struct}.{name}: offset {offset} in the library, {f.offset} in the headers"
                )
            if size != ffi.sizeof(f.type):
                problems.append(
                    f"{struct}.{name}: size {size} in the library, "
                    f"{ffi.sizeof(f.type)} in the headers"
                )
            try:
                same = ffi.typeof(ty) is f.type
            except Exception:  # noqa: BLE001 - cffi raises several types on a bad type string
                same = False
            if not same:
                problems.append(
                    f"{struct}.{name}: type {ty!r} in the library, {f.type.cname!r} in the headers"
                )
    return problems
