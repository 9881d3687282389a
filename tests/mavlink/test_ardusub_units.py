"""The pieces of the ArduSub-correct bridge, against closed forms: the throttle gain in the thrust
map, the pressure depth, the vehicle state's gain and rates."""

from __future__ import annotations

import math
from types import SimpleNamespace

import pytest

from fuzzysmc.mavlink import DepthReader, VehicleState, thrust_to_z, z_to_thrust
from fuzzysmc.mavlink.mapping import allocate
from fuzzysmc.vehicles import load_vehicle
from fuzzysmc.vehicles.water import STANDARD_GRAVITY

VEHICLE = load_vehicle("bluerov2_heavy")


@pytest.mark.parametrize("gain", [0.25, 0.5, 1.0])
def test_the_gain_scales_the_command_as_ardusub_does(gain: float) -> None:
    """ArduSub gives the thrusters ``c = g (500 - z)/500``: every z the bridge sends for a request
    within the reduced authority produces the command ``c = allocate(u)`` to half a z step."""
    lo, hi = VEHICLE.thrust_limits
    for u in [gain * lo * 0.99, -20.0, -1.0, 0.0, 3.0, 30.0, gain * hi * 0.99]:
        cmd = thrust_to_z(VEHICLE, u, gain)
        c_vehicle = gain * (500 - cmd.z) / 500
        assert abs(c_vehicle - allocate(VEHICLE, u)) <= gain / 1000 + 1e-12
        assert cmd.thrust == z_to_thrust(VEHICLE, cmd.z, gain) and not cmd.saturated
    assert thrust_to_z(VEHICLE, hi, gain).saturated == (gain < 1.0)
    assert thrust_to_z(VEHICLE, 1e6, gain).z == 0 and thrust_to_z(VEHICLE, -1e6, gain).z == 1000
    assert z_to_thrust(VEHICLE, 0, gain) == pytest.approx(float(VEHICLE.thrust(gain)))


def test_gain_one_is_the_unscaled_map() -> None:
    for u in (-100.0, -5.0, 0.0, 7.0, 150.0):
        assert thrust_to_z(VEHICLE, u) == thrust_to_z(VEHICLE, u, 1.0)
    with pytest.raises(ValueError, match=r"pilot gain: must be in \(0, 1\]"):
        thrust_to_z(VEHICLE, 1.0, 0.0)
    with pytest.raises(ValueError, match="pilot gain"):
        z_to_thrust(VEHICLE, 500, 1.5)


def test_the_pressure_depth_is_zeroed_at_the_start_depth() -> None:
    r = DepthReader(1024.0, STANDARD_GRAVITY, start_depth=1.5)
    p0 = -5_760_000.0  # Pa: ArduSub SITL's reading at its default home (negative)
    assert math.isnan(r.depth("scaled_pressure2", p0))  # no zero yet
    r.zero("scaled_pressure2", [p0 - 10.0, p0 + 10.0])
    assert r.depth("scaled_pressure2", p0) == pytest.approx(1.5)
    assert r.depth("scaled_pressure2", p0 + 1024.0 * STANDARD_GRAVITY * 3.5) == pytest.approx(5.0)
    r.zero("vfr_hud", [583.8])
    assert r.depth("vfr_hud", 578.8) == pytest.approx(6.5)  # 5 m below the start
    assert r.depth("global_position_int", 2.0) == 2.0  # relative_alt is not zeroed
    msg = SimpleNamespace(get_type=lambda: "SCALED_PRESSURE2", press_abs=1013.25)
    assert DepthReader.raw(msg)[:2] == ("scaled_pressure2", pytest.approx(101325.0))


def _msg(kind: str, **fields: object) -> SimpleNamespace:
    return SimpleNamespace(get_type=lambda: kind, **fields)


def test_the_vehicle_state_gain_and_rates() -> None:
    st = VehicleState()
    assert st.gain() == (None, "no PilotGain (NAMED_VALUE_FLOAT) nor JS_GAIN_DEFAULT received")
    st.update(_msg("PARAM_VALUE", param_id="JS_GAIN_DEFAULT", param_value=0.5), 0.0)
    assert st.gain() == (None, "no JS_THR_GAIN received")
    st.update(_msg("PARAM_VALUE", param_id="JS_THR_GAIN", param_value=0.8), 0.0)
    assert st.gain() == (pytest.approx(0.4), "")
    st.update(_msg("NAMED_VALUE_FLOAT", name="PilotGain", value=1.0), 0.1)  # the live gain wins
    assert st.gain()[0] == pytest.approx(0.8)
    st.update(_msg("HEARTBEAT", base_mode=128 | 1, custom_mode=2), 0.2)
    assert st.armed and not st.in_control  # ALT_HOLD
    st.update(_msg("HEARTBEAT", base_mode=1, custom_mode=19), 0.3)
    assert not st.armed and not st.in_control
    st.update(_msg("HEARTBEAT", base_mode=129, custom_mode=0), 0.4)
    assert st.in_control  # STABILIZE
    for k in range(30):
        st.update(_msg("SCALED_PRESSURE2"), 1.0 + k / 10)
    assert st.rate("SCALED_PRESSURE2", 1.0, 3.95) == pytest.approx(30 / 2.95)
