"""``vehicle = "NAME"`` at the top of a scenario: the vehicle's values as the scenario's defaults.

A shipped vehicle (``fuzzysmc list``) or a vehicle file fills, before the scenario is validated,

* ``[plant]``: ``mass = m + m_a``, ``damping = d_q``, ``linear_damping = d_l``,
  ``net_weight = W - B`` and ``surface = true`` (a real vehicle cannot rise above the surface);
* ``[actuator]``: the vertical thrusters as the existing thruster chain (``docs/architecture.md``,
  "Actuator"): ``thrust_max = n max(max_down, max_up)`` saturates the commanded total thrust, the
  ``thrust_map`` (N → N) is what ``n`` thrusters produce when the total thrust ``u`` is allocated
  linearly, ``c = u / (n max_down)`` down and ``u / (n max_up)`` up, through each thruster's
  normalised curve (dead-band ``δ``, asymmetric limits):
  ``(-U, -U), (-δ U, 0), (δ D, 0), (D, D)`` with ``U = n max_up``, ``D = n max_down``, clamped beyond
  the ends; ``tau`` is the thrust lag, ``rate_max`` the rate limit;
* ``[controller.nominal]``: the same ``mass``, ``damping``, ``linear_damping`` and ``net_weight``
  (the controller knows the vehicle's model).

With ``[actuator] curve = "vehicle"`` (or a curve's name, ``"t200"``) the thrusters are the
vehicle's measured curve instead: ``thrusters = n`` and ``supply_voltage`` = the battery's nominal
voltage, no ``thrust_map`` (``fuzzysmc.plants.actuator.Actuator``, ``docs/vehicles.md``).

Every key the scenario itself gives (or ``--set`` gives) overrides the vehicle's value. An ideal
thruster (the ``paper`` vehicle) leaves the actuator ideal.

``water_density = "fresh"`` (or ``"sea"``, or kg/m³) beside ``vehicle`` derives the net weight
``W - B = m g - ρ g V`` for that water (:mod:`fuzzysmc.vehicles.water`); without it the vehicle
file's density holds. It needs a vehicle with a displaced volume: a scenario without a vehicle, or
a vehicle whose net weight is given in newtons, gives ``plant.net_weight`` directly.
:func:`assumption_lines` says, for the outputs of ``fuzzysmc validate``, which water a scenario
assumes and which way its disturbance ``d`` points.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from pathlib import Path
from typing import Any

from fuzzysmc.vehicles import Vehicle, VehicleError, load_vehicle

__all__ = [
    "D_SIGN",
    "NO_VEHICLE",
    "WATER_KEY",
    "assumption_lines",
    "thruster_actuator",
    "vehicle_location",
    "vehicle_tables",
    "with_vehicle",
]

#: The top-level scenario key of the water density.
WATER_KEY = "water_density"
#: What a scenario without a vehicle assumes about the water.
NO_VEHICLE = "no vehicle: water none (plant.net_weight W - B is given directly, in N)"
#: The sign of the disturbance, stated where it is read (``fuzzysmc validate``, the reference).
D_SIGN = (
    "disturbance d is positive UP (towards the surface), unlike depth z, speed w and thrust u "
    "(positive down): the paper's Eq. (11), m w' = u - c w|w| - d; a positive disturbance.bias "
    "pushes the vehicle up"
)


def thruster_actuator(v: Vehicle) -> dict[str, Any]:
    """The ``[actuator]`` table of vehicle ``v``'s vertical thrusters (see the module docstring)."""
    out: dict[str, Any] = {}
    if v.lag > 0.0:
        out["tau"] = v.lag
    if math.isfinite(v.rate_limit):
        out["rate_max"] = v.rate_limit
    th = v.thruster
    if th.is_ideal:
        return out
    up, down = -v.thrust_limits[0], v.thrust_limits[1]
    out["thrust_max"] = max(up, down)
    d = th.deadband
    if d > 0.0:
        out["thrust_map"] = [[-up, -up], [-d * up, 0.0], [d * down, 0.0], [down, down]]
    else:
        out["thrust_map"] = [[-up, -up], [0.0, 0.0], [down, down]]
    return out


def vehicle_tables(v: Vehicle) -> dict[str, dict[str, Any]]:
    """The scenario tables vehicle ``v`` fills: ``plant``, ``actuator``, ``controller.nominal``."""
    model = {
        "mass": v.mass,
        "damping": v.d_q,
        "linear_damping": v.d_l,
        "net_weight": v.net_weight,
    }
    return {
        "plant": {**model, "surface": True},
        "actuator": thruster_actuator(v),
        "controller": {"nominal": dict(model)},
    }


def _merge(base: Mapping[str, Any], top: Mapping[str, Any]) -> dict[str, Any]:
    out = dict(base)
    for k, v in top.items():
        if isinstance(v, Mapping) and isinstance(out.get(k), Mapping):
            out[k] = _merge(out[k], v)
        else:
            out[k] = v
    return out


def with_vehicle(
    data: Mapping[str, Any], problems: list[str], base_dir: Path | None = None
) -> Mapping[str, Any]:
    """``data`` with its ``vehicle`` key replaced by the vehicle's tables (the file's keys win).

    A relative vehicle file path is read from ``base_dir``, the folder of the scenario file that
    names it (``None``: the current directory). A bad vehicle name or file is reported in
    ``problems`` as ``vehicle: ...`` and ``data`` is returned without the key.
    """
    if "vehicle" not in data:
        act = data.get("actuator")
        if isinstance(act, Mapping) and act.get("curve") == "vehicle":
            problems.append(
                "actuator.curve: 'vehicle' needs `vehicle = ...` (a vehicle file that names its "
                "thruster curve); without one, name the curve ('t200') and give supply_voltage"
            )
            rest = {k: v for k, v in act.items() if k != "curve"}
            return {**data, "actuator": rest}
        if WATER_KEY in data:
            problems.append(
                f"{WATER_KEY}: {data[WATER_KEY]!r} needs `vehicle = ...` (a vehicle with a displaced "
                "volume); without one, give plant.net_weight (N) directly"
            )
            return {k: v for k, v in data.items() if k != WATER_KEY}
        return data
    rest = {k: v for k, v in data.items() if k not in ("vehicle", WATER_KEY)}
    v = _vehicle(data, problems, base_dir)
    if v is None:
        return rest
    tables = vehicle_tables(v)
    act = rest.get("actuator")
    curve = act.get("curve") if isinstance(act, Mapping) else None
    if curve not in (None, "none"):
        tables["actuator"] = _curve_actuator(v, curve, problems)
        if curve == "vehicle" and v.curve != "linear":
            rest = _merge(rest, {"actuator": {"curve": v.curve}})
    return _merge(tables, rest)


def _curve_actuator(v: Vehicle, curve: Any, problems: list[str]) -> dict[str, Any]:
    """The ``[actuator]`` table of vehicle ``v`` flying a measured curve: its thruster count and
    battery voltage, no linear map (the curve has its own dead-band and limits)."""
    out = {k: x for k, x in thruster_actuator(v).items() if k not in ("thrust_map",)}
    if curve == "vehicle" and v.curve == "linear":
        problems.append(
            f"actuator.curve: 'vehicle' asks for the vehicle's measured thruster curve, but "
            f"{v.name} has none (thruster.curve = 'linear')"
        )
        return thruster_actuator(v)
    out["thrusters"] = v.n_thrusters
    if not math.isnan(v.battery_voltage):
        out["supply_voltage"] = v.battery_voltage
    return out


def vehicle_location(name: str, base_dir: Path | None) -> str | Path:
    """Where the scenario's ``vehicle = name`` is read from: a shipped name as it is, a relative
    file path (a ``.toml`` name, or a file that exists there) inside ``base_dir``, the scenario
    file's folder (``None``: the current directory).

    Examples
    --------
    >>> vehicle_location("bluerov2_heavy", Path("runs"))
    'bluerov2_heavy'
    >>> vehicle_location("../v/fitted.toml", Path("runs")).as_posix()
    'runs/../v/fitted.toml'
    """
    p = Path(name)
    if base_dir is None or p.is_absolute():
        return name
    inside = base_dir / p
    return inside if p.suffix == ".toml" or inside.is_file() else name


def _vehicle(
    data: Mapping[str, Any], problems: list[str], base_dir: Path | None = None
) -> Vehicle | None:
    """The scenario's vehicle (its ``vehicle`` and ``water_density`` keys), or ``None`` with the
    problem reported."""
    name = data["vehicle"]
    if not isinstance(name, str) or not name:
        problems.append(f"vehicle: expected a vehicle name or file, got {name!r}")
        return None
    where = vehicle_location(name, base_dir)
    water = data.get(WATER_KEY)
    if water is not None and (isinstance(water, bool) or not isinstance(water, str | int | float)):
        problems.append(
            f"{WATER_KEY}: expected 'fresh', 'sea' or a number in kg/m^3, got {water!r}"
        )
        return None
    try:
        return load_vehicle(where, water=water)
    except VehicleError as exc:
        mine = f"{WATER_KEY}:"
        looked = ""
        if isinstance(where, Path) and not where.is_file():
            looked = (
                f" (looked for {str(where.resolve())!r}: a relative path is read from the "
                "folder of the scenario file that names it)"
            )
        problems.extend(p if p.startswith(mine) else f"vehicle: {p}{looked}" for p in exc.problems)
        return None


def assumption_lines(data: Mapping[str, Any], base_dir: Path | None = None) -> list[str]:
    """What a scenario (its parsed TOML, before validation) assumes, one line each: its vehicle's
    water and net weight (or that it has no vehicle, :data:`NO_VEHICLE`) and the sign of the
    disturbance (:data:`D_SIGN`).

    Examples
    --------
    >>> assumption_lines({"vehicle": "bluerov2_heavy", "water_density": "sea"})[0]
    'vehicle bluerov2_heavy: sea water (1025 kg/m^3), net weight W - B = -2.31 N (positive sinks)'
    """
    if "vehicle" not in data:
        return [NO_VEHICLE, D_SIGN]
    v = _vehicle(data, [], base_dir)
    if v is None:  # an invalid vehicle: validation reports it
        return [D_SIGN]
    line = f"vehicle {v.name}: {v.water}, net weight W - B = {v.net_weight:+.3g} N (positive sinks)"
    plant = data.get("plant")
    if isinstance(plant, Mapping) and "net_weight" in plant:
        line += f"; the scenario's plant.net_weight = {plant['net_weight']!r} N replaces it"
    out = [line]
    return [*out, D_SIGN]
