"""Vehicle files (TOML) → :class:`~fuzzysmc.vehicles.vehicle.Vehicle`, and back.

A vehicle file gives every value as a small table with its unit and its source::

    name = "bluerov2_heavy"
    description = "BlueROV2 Heavy, heave"

    [m]
    value = 13.5
    unit = "kg"
    source = "von Benzon et al. 2022, J. Mar. Sci. Eng. 10(12) 1898, Table 2"

Keys: ``m``, ``m_a``, ``d_l``, ``d_q``, then either ``net_weight`` or the three
``buoyancy.displaced_volume``, ``buoyancy.water_density``, ``buoyancy.gravity`` (from which
``W - B = m g - ρ g V`` is derived; the density's value may be ``"fresh"`` or ``"sea"``,
:mod:`fuzzysmc.vehicles.water`), then ``thruster.count``, ``thruster.max_down``,
``thruster.max_up``, ``thruster.deadband``, ``thruster.voltage``, ``thruster.lag``,
``thruster.rate_limit``, ``thruster.curve`` (``"linear"``, the default: :class:`ThrustMap`; or a
measured curve, ``"t200"``, :mod:`fuzzysmc.vehicles.curve`), ``battery.cells`` and
``battery.voltage`` (the nominal supply voltage, V). Each table has ``value``, ``unit`` (checked
against the expected SI unit), ``source`` and an optional ``note``. Omitted values take the
defaults of the paper's ideal vehicle (0, one ideal thruster, no lag, no rate limit). Unknown
keys, wrong units and non-physical or non-finite values are errors naming the key and the value
(:class:`VehicleError`).

A shipped vehicle may be known under an older name too (:data:`ALIASES`): ``remus100`` loads
``remus100_fossen``.
"""

from __future__ import annotations

import importlib.resources
import math
import tomllib
from collections.abc import Mapping
from pathlib import Path
from typing import Any

from fuzzysmc import outfile
from fuzzysmc.vehicles.curve import CURVES
from fuzzysmc.vehicles.errors import VehicleError
from fuzzysmc.vehicles.vehicle import ThrustMap, Vehicle, net_weight_from_volume
from fuzzysmc.vehicles.water import water_density, water_text

__all__ = [
    "ALIASES",
    "UNITS",
    "list_vehicles",
    "load_vehicle",
    "resolve_vehicle_path",
    "vehicle_from_dict",
    "vehicle_to_dict",
    "write_vehicle",
]

#: Expected unit of every key (the first spelling is the one written); ``"1"`` is dimensionless.
UNITS: dict[str, tuple[str, ...]] = {
    "m": ("kg",),
    "m_a": ("kg",),
    "d_l": ("N s/m", "kg/s"),
    "d_q": ("N s^2/m^2", "kg/m"),
    "net_weight": ("N",),
    "buoyancy.displaced_volume": ("m^3",),
    "buoyancy.water_density": ("kg/m^3",),
    "buoyancy.gravity": ("m/s^2",),
    "thruster.count": ("1",),
    "thruster.max_down": ("N",),
    "thruster.max_up": ("N",),
    "thruster.deadband": ("1",),
    "thruster.voltage": ("V",),
    "thruster.lag": ("s",),
    "thruster.rate_limit": ("N/s",),
    "thruster.curve": ("1",),
    "battery.cells": ("1",),
    "battery.voltage": ("V",),
}
#: The values of ``thruster.curve``.
CURVE_NAMES = ("linear", *CURVES)
#: Older names of shipped vehicles → their file (the old name still loads, so that existing
#: scenarios and commands keep working; ``fuzzysmc list --vehicles`` shows the alias).
ALIASES: dict[str, str] = {"remus100": "remus100_fossen"}
_ENTRY_KEYS = ("value", "unit", "source", "note")
_TOP_KEYS = ("name", "description", "notes", "m", "m_a", "d_l", "d_q", "net_weight")
_GROUPS = ("buoyancy", "thruster", "battery")


def _norm_unit(u: str) -> str:
    return (
        u.replace("²", "^2")
        .replace("³", "^3")
        .replace("·", " ")
        .replace("*", " ")
        .replace(" ", "")
        .replace("-", "1")
    )


def _shipped_dir() -> Path:
    return Path(str(importlib.resources.files("fuzzysmc") / "vehicles"))


def list_vehicles() -> dict[str, str]:
    """Shipped vehicle names → one-line descriptions."""
    out: dict[str, str] = {}
    for p in sorted(_shipped_dir().glob("*.toml")):
        with p.open("rb") as fh:
            data = tomllib.load(fh)
        desc = str(data.get("description", "")).strip()
        out[p.stem] = desc.splitlines()[0] if desc else ""
    return out


def resolve_vehicle_path(name_or_path: str | Path) -> Path:
    """A shipped vehicle name or a ``.toml`` path → the file; :class:`VehicleError` otherwise."""
    p = Path(name_or_path)
    if p.suffix == ".toml" or p.exists():
        if not p.is_file():
            raise VehicleError([f"no such vehicle file: {str(p)!r}"])
        return p
    shipped = _shipped_dir() / f"{ALIASES.get(str(name_or_path), str(name_or_path))}.toml"
    if shipped.is_file():
        return shipped
    names = ", ".join(list_vehicles())
    raise VehicleError([f"unknown vehicle {str(name_or_path)!r} (shipped: {names})"])


def load_vehicle(
    name_or_path: str | Path,
    overrides: Mapping[str, float] | None = None,
    water: str | float | None = None,
) -> Vehicle:
    """Read a shipped vehicle (by name, ``list_vehicles()``, or an alias) or a vehicle file.

    Parameters
    ----------
    name_or_path
        ``"paper"``, ``"bluerov2_heavy"``, ... (``fuzzysmc list --vehicles``) or a path to a
        ``.toml`` file.
    overrides
        Optional ``{"d_q": 200.0, "thruster.max_down": 40.0, ...}``: replace values (same units);
        their source becomes ``"override"``.
    water
        Optional water density, ``"fresh"``, ``"sea"`` or kg/m³ (:mod:`fuzzysmc.vehicles.water`):
        replaces the file's ``buoyancy.water_density``, so that ``W - B = m g - ρ g V`` is derived
        for that water. A vehicle whose net weight is given directly (in N, no displaced volume)
        refuses it.

    Raises
    ------
    VehicleError
        Unknown name, unreadable TOML, unknown key, wrong unit, non-physical value, a bad water
        density or one for a vehicle without a displaced volume.
    """
    path = resolve_vehicle_path(name_or_path)
    try:
        with path.open("rb") as fh:
            data = tomllib.load(fh)
    except tomllib.TOMLDecodeError as exc:
        raise VehicleError([f"not valid TOML: {exc}"], path.name) from None
    if overrides:
        data = _apply_overrides(data, overrides, path.name)
    if water is not None:
        data = _with_water(data, water, path.name)
    return vehicle_from_dict(data, source=path.name, default_name=path.stem)


def _with_water(data: dict[str, Any], water: str | float, source: str) -> dict[str, Any]:
    """``data`` with its water density replaced by ``water`` (its source saying so)."""
    rho = water_density(water)
    buoy = data.get("buoyancy")
    if not isinstance(buoy, dict) or "displaced_volume" not in buoy:
        raise VehicleError(
            [
                f"water_density: {water!r} does not apply to {source.removesuffix('.toml')}: its "
                "net weight W - B is given directly (in N), not through a displaced volume"
            ],
            source,
        )
    entry = {"value": rho, "unit": UNITS["buoyancy.water_density"][0]}
    entry["source"] = f"chosen: {water_text(rho)} (water_density = {water!r})"
    return {**data, "buoyancy": {**buoy, "water_density": entry}}


def _apply_overrides(
    data: dict[str, Any], overrides: Mapping[str, float], source: str
) -> dict[str, Any]:
    out = {k: (dict(v) if isinstance(v, dict) else v) for k, v in data.items()}
    for key, value in overrides.items():
        if key not in UNITS:
            known = ", ".join(UNITS)
            raise VehicleError([f"override {key!r}: unknown key (known: {known})"], source)
        parts = key.split(".")
        table = out
        for part in parts[:-1]:
            table = table.setdefault(part, {})
        entry = table.get(parts[-1])
        entry = dict(entry) if isinstance(entry, dict) else {"unit": UNITS[key][0]}
        entry.update(value=value, source="override")
        table[parts[-1]] = entry
        if key == "net_weight":
            out.pop("buoyancy", None)
        elif key.startswith("buoyancy."):
            out.pop("net_weight", None)
    return out


def _entry(
    table: Mapping[str, Any], key: str, problems: list[str], sources: dict[str, str]
) -> float | None:
    """Check one ``{value, unit, source}`` table; returns its value (``None`` if absent or bad)."""
    short = key.split(".")[-1]
    if short not in table:
        return None
    entry = table[short]
    if not isinstance(entry, dict):
        problems.append(f"{key}: must be a table {{value, unit, source}}, got {entry!r}")
        return None
    bad = False
    for k in entry:
        if k not in _ENTRY_KEYS:
            problems.append(f"{key}.{k}: unknown key (known: {', '.join(_ENTRY_KEYS)})")
            bad = True
    for k in ("value", "unit", "source"):
        if k not in entry:
            problems.append(f"{key}.{k}: missing")
            bad = True
    if bad:
        return None
    value, unit, src = entry["value"], entry["unit"], entry["source"]
    if key == "thruster.curve":  # a name, not a number (returned through sources)
        if value not in CURVE_NAMES:
            problems.append(f"{key}.value: expected one of {', '.join(CURVE_NAMES)}, got {value!r}")
            return None
        value = float(CURVE_NAMES.index(value))
    if key == "buoyancy.water_density":  # "fresh", "sea" or a number in the range of waters
        try:
            value = water_density(value, f"{key}.value")
        except VehicleError as exc:
            problems.extend(exc.problems)
            return None
    if isinstance(value, bool) or not isinstance(value, int | float):
        problems.append(f"{key}.value: must be a number, got {value!r}")
        return None
    expected = UNITS[key]
    if not isinstance(unit, str) or _norm_unit(unit) not in {_norm_unit(u) for u in expected}:
        problems.append(
            f"{key}.unit: expected {' or '.join(repr(u) for u in expected)}, got {unit!r}"
        )
        return None
    if not isinstance(src, str) or not src.strip():
        problems.append(f"{key}.source: must be a non-empty string, got {src!r}")
        return None
    note = entry.get("note")
    if note is not None and not isinstance(note, str):
        problems.append(f"{key}.note: must be a string, got {note!r}")
    sources[key] = src.strip() + (f" ({note.strip()})" if isinstance(note, str) else "")
    return float(value)


def vehicle_from_dict(
    data: Mapping[str, Any], source: str = "", default_name: str = "vehicle"
) -> Vehicle:
    """A parsed vehicle file (nested dicts) → a validated :class:`Vehicle`.

    Every problem is reported at once (:class:`VehicleError` with one line per problem).
    """
    problems: list[str] = []
    sources: dict[str, str] = {}
    for k in data:
        if k not in _TOP_KEYS and k not in _GROUPS:
            known = ", ".join((*_TOP_KEYS, *_GROUPS))
            problems.append(f"{k}: unknown key (known: {known})")
    name = data.get("name", default_name)
    if not isinstance(name, str) or not name:
        problems.append(f"name: must be a non-empty string, got {name!r}")
        name = default_name
    desc = data.get("description", "")
    if not isinstance(desc, str):
        problems.append(f"description: must be a string, got {desc!r}")
        desc = ""
    notes = data.get("notes")
    if notes is not None and not isinstance(notes, str):
        problems.append(f"notes: must be a string, got {notes!r}")
    groups: dict[str, Mapping[str, Any]] = {}
    for g in _GROUPS:
        tab = data.get(g, {})
        if not isinstance(tab, dict):
            problems.append(f"{g}: must be a table, got {tab!r}")
            tab = {}
        for k in tab:
            if f"{g}.{k}" not in UNITS:
                known = ", ".join(u.split(".")[1] for u in UNITS if u.startswith(g + "."))
                problems.append(f"{g}.{k}: unknown key (known: {known})")
        groups[g] = tab
    vals: dict[str, float | None] = {}
    for key in UNITS:
        table = groups[key.split(".")[0]] if "." in key else data
        vals[key] = _entry(table, key, problems, sources)
    if vals["m"] is None and "m" not in data:
        problems.append("m: missing (the rigid-body mass, kg)")
    buoy = [vals[f"buoyancy.{k}"] for k in ("displaced_volume", "water_density", "gravity")]
    if "net_weight" in data and groups["buoyancy"]:
        problems.append(
            "net_weight, buoyancy: give the net weight or the buoyancy inputs, not both"
        )
    count = vals["thruster.count"]
    if count is not None and not float(count).is_integer():
        problems.append(f"thruster.count.value: must be an integer >= 1, got {count!r}")
    cells = vals["battery.cells"]
    if cells is not None and not (float(cells).is_integer() and cells >= 1):
        problems.append(f"battery.cells.value: must be an integer >= 1, got {cells!r}")
    if problems:
        raise VehicleError(problems, source)

    def get(key: str, default: float) -> float:
        v = vals[key]
        return default if v is None else v

    m = get("m", math.nan)
    net = get("net_weight", 0.0)
    vol, rho, grav = (math.nan if b is None else b for b in buoy)
    if groups["buoyancy"]:
        if any(math.isnan(x) for x in (vol, rho, grav)):
            raise VehicleError(
                ["buoyancy: displaced_volume, water_density and gravity go together"], source
            )
        net = net_weight_from_volume(m, vol, rho, grav)
        sources["net_weight"] = "derived: W - B = m g - rho g V"
    try:
        thruster = ThrustMap(
            max_down=get("thruster.max_down", math.inf),
            max_up=get("thruster.max_up", math.inf),
            deadband=get("thruster.deadband", 0.0),
            voltage=get("thruster.voltage", math.nan),
        )
        return Vehicle(
            name=name,
            m=m,
            m_a=get("m_a", 0.0),
            d_l=get("d_l", 0.0),
            d_q=get("d_q", 0.0),
            net_weight=net,
            n_thrusters=int(get("thruster.count", 1.0)),
            thruster=thruster,
            lag=get("thruster.lag", 0.0),
            rate_limit=get("thruster.rate_limit", math.inf),
            curve=CURVE_NAMES[int(get("thruster.curve", 0.0))],
            battery_cells=int(get("battery.cells", 0.0)),
            battery_voltage=get("battery.voltage", math.nan),
            displaced_volume=vol,
            water_density=rho,
            gravity=grav,
            description=desc,
            sources=tuple(sources.items()),
        )
    except VehicleError as exc:
        raise VehicleError([_value_key(p) for p in exc.problems], source or exc.source) from None


def _value_key(problem: str) -> str:
    """``"thruster.max_down: ..."`` → ``"thruster.max_down.value: ..."`` (the file's key)."""
    key, _, rest = problem.partition(": ")
    if key in UNITS:
        return f"{key}.value: {rest}"
    if f"thruster.{key}" in UNITS:
        return f"thruster.{key}.value: {rest}"
    return problem


def vehicle_to_dict(vehicle: Vehicle, notes: str | None = None) -> dict[str, Any]:
    """A :class:`Vehicle` → the nested dict of a vehicle file (:func:`vehicle_from_dict` inverse)."""
    src = dict(vehicle.sources)
    out: dict[str, Any] = {"name": vehicle.name, "description": vehicle.description}
    if notes:
        out["notes"] = notes

    def entry(key: str, value: float) -> dict[str, Any]:
        return {"value": value, "unit": UNITS[key][0], "source": src.get(key, "not recorded")}

    for key in ("m", "m_a", "d_l", "d_q"):
        out[key] = entry(key, getattr(vehicle, key))
    if math.isnan(vehicle.displaced_volume):
        out["net_weight"] = entry("net_weight", vehicle.net_weight)
    else:
        out["buoyancy"] = {
            "displaced_volume": entry("buoyancy.displaced_volume", vehicle.displaced_volume),
            "water_density": entry("buoyancy.water_density", vehicle.water_density),
            "gravity": entry("buoyancy.gravity", vehicle.gravity),
        }
    t = vehicle.thruster
    thr: dict[str, Any] = {
        "count": entry("thruster.count", vehicle.n_thrusters),
        "max_down": entry("thruster.max_down", t.max_down),
        "max_up": entry("thruster.max_up", t.max_up),
        "deadband": entry("thruster.deadband", t.deadband),
        "lag": entry("thruster.lag", vehicle.lag),
        "rate_limit": entry("thruster.rate_limit", vehicle.rate_limit),
    }
    if not math.isnan(t.voltage):
        thr["voltage"] = entry("thruster.voltage", t.voltage)
    if vehicle.curve != "linear":
        thr["curve"] = entry("thruster.curve", vehicle.curve)  # type: ignore[arg-type]
    out["thruster"] = thr
    battery: dict[str, Any] = {}
    if vehicle.battery_cells:
        battery["cells"] = entry("battery.cells", vehicle.battery_cells)
    if not math.isnan(vehicle.battery_voltage):
        battery["voltage"] = entry("battery.voltage", vehicle.battery_voltage)
    if battery:
        out["battery"] = battery
    return out


def write_vehicle(
    path: str | Path, vehicle: Vehicle, notes: str | None = None, *, force: bool = False
) -> Path:
    """Write a vehicle file atomically, under the single-file output rule (:mod:`fuzzysmc.outfile`:
    an existing file is replaced only with ``force``)."""
    import tomli_w

    target = Path(path)
    text = tomli_w.dumps(vehicle_to_dict(vehicle, notes), multiline_strings=True)
    outfile.write_text(target, text, force=force)
    return target
