"""Acceptance: the BlueROV2 Heavy designed for 20 Hz control, the 10 Hz sensor and a 0.15 s delay
holds depth (scripts/hold_acceptance.py: 10 m and 1 m steps, W - B off by 0 and ±3 N, settled
into ±5 cm, mean error <= 2 cm, <= 30 thrust reversals per minute while holding), flown at those
rates with the delay simulated, on its T200 curve and on the linear map, and the 100 Hz design
flown there does not. C backend, short runs."""

from __future__ import annotations

import importlib.util
import sys
from pathlib import Path
from types import ModuleType

import pytest

from fuzzysmc.design import design

ROOT = Path(__file__).resolve().parents[2]


def _script() -> ModuleType:
    spec = importlib.util.spec_from_file_location(
        "hold_acceptance", ROOT / "scripts" / "hold_acceptance.py"
    )
    assert spec is not None and spec.loader is not None
    mod = importlib.util.module_from_spec(spec)
    sys.modules["hold_acceptance"] = mod
    spec.loader.exec_module(mod)
    return mod


H = _script()


@pytest.mark.parametrize("curve", [True, False], ids=["t200_curve", "linear_map"])
@pytest.mark.parametrize("controller", ["fsmc_all", "smc"])
def test_the_rate_aware_design_holds(controller: str, curve: bool) -> None:
    d = design("bluerov2_heavy", controller=controller, loop=H.GOAL, linear_map=not curve)
    assert d.warnings == ()
    _, sc = H.designs(controller, curve=curve)
    assert sc == d.scenario and sc.sensor is not None and sc.sensor.delay == 0.15
    assert (sc.actuator.curve == "t200") is curve
    cases = H.measure_all(sc)
    assert len(cases) == 6
    failed = [c for c in cases if not c.ok]
    assert not failed, H.table([(controller, failed)])


def test_the_delay_is_in_the_loop() -> None:
    """The same case with and without the simulated delay differs (the delay reaches the loop)."""
    delayed = H.measure(H.designs("smc", curve=True)[1], 1.0, 0.0)
    prompt = H.measure(H.designs("smc", curve=True, delay=False)[1], 1.0, 0.0)
    assert delayed.ok and prompt.ok and delayed.t_settle != prompt.t_settle


def test_the_100_hz_design_at_20_hz_does_not_hold() -> None:
    """The criteria can fail: the design this replaces fails them at the same rates."""
    before = H.at_rate(design("bluerov2_heavy").text)
    assert before.sensor is not None and before.sensor.delay == 0.15
    case = H.measure(before, 10.0, 0.0)
    assert not case.ok and abs(case.mean_error) > 0.5


def test_a_rate_that_cannot_hold_the_band_is_warned() -> None:
    d = design("bluerov2_heavy", loop=H.Loop(rate=5.0, sensor_rate=5.0, delay=0.15))
    assert any("cannot hold" in w for w in d.warnings)
    assert not H.measure(d.scenario, 10.0, 0.0).ok
