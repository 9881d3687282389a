"""Closed-loop-safe excitation (fuzzysmc.identify.closed_loop) and ``excite --closed-loop``."""

from __future__ import annotations

import csv
import math

import numpy as np
import pytest

from fuzzysmc.cli import main
from fuzzysmc.identify import IdentifyError, fit, read_log, synthetic_depth, write_manoeuvre
from fuzzysmc.identify.closed_loop import ClosedLoopExcitation, closed_loop_manoeuvre
from fuzzysmc.vehicles import load_vehicle


@pytest.fixture(scope="module")
def rov():  # type: ignore[no-untyped-def]
    return load_vehicle("bluerov2_heavy")


def test_gains_are_a_critically_damped_loop_on_the_prior(rov) -> None:  # type: ignore[no-untyped-def]
    plan = ClosedLoopExcitation(rov, omega=0.5)
    kp, kd = plan.gains
    assert kp == pytest.approx(rov.mass * 0.25)
    assert kd == pytest.approx(max(0.0, 2.0 * rov.mass * 0.5 - rov.d_l))


def test_prbs_is_seeded_multilevel_and_silent_during_the_ramp(rov) -> None:  # type: ignore[no-untyped-def]
    a = ClosedLoopExcitation(rov, seed=3)
    b = ClosedLoopExcitation(rov, seed=3)
    c = ClosedLoopExcitation(rov, seed=4)
    ts = np.arange(a.ramp, a.duration, a.bit / 2)
    sa = [a.prbs(t) for t in ts]
    assert sa == [b.prbs(t) for t in ts]
    assert sa != [c.prbs(t) for t in ts]
    assert set(sa) <= {-1.0, -0.5, 0.5, 1.0} and len(set(sa)) == 4
    assert a.prbs(a.ramp - 1e-6) == 0.0
    # held for a bit: two samples inside one bit agree
    assert a.prbs(a.ramp + 0.1) == a.prbs(a.ramp + a.bit - 0.1)


def test_thrust_is_the_loop_plus_prbs_clamped(rov) -> None:  # type: ignore[no-untyped-def]
    plan = ClosedLoopExcitation(rov)
    kp, kd = plan.gains
    t = plan.ramp + 0.5
    expected = (
        -rov.net_weight + kp * (plan.depth - 3.0) - kd * 0.1 + plan.prbs_thrust * plan.prbs(t)
    )
    assert plan.thrust(t, 3.0, 0.1) == pytest.approx(expected)
    lo, hi = rov.thrust_limits
    assert plan.thrust(t, -1e6, 0.0) == hi and plan.thrust(t, 1e6, 0.0) == lo


def test_reference_ramps_smoothly_to_the_hold_depth(rov) -> None:  # type: ignore[no-untyped-def]
    plan = ClosedLoopExcitation(rov, depth=4.0, ramp=10.0)
    assert plan.reference(0.0) == 0.0
    assert plan.reference(5.0) == pytest.approx(2.0)
    assert plan.reference(10.0) == plan.reference(50.0) == 4.0


@pytest.mark.parametrize(
    ("key", "value", "words"),
    [
        ("depth", -1.0, "depth: must be > 0"),
        ("amplitude", 1.5, "amplitude: must be in (0, 1]"),
        ("omega", math.nan, "omega: must be finite"),
        ("ramp", 100.0, "ramp: must be in [0, duration)"),
        ("seed", -1, "seed: must be >= 0"),
    ],
)
def test_bad_parameters_are_named(rov, key, value, words) -> None:  # type: ignore[no-untyped-def]
    with pytest.raises(IdentifyError) as err:
        ClosedLoopExcitation(rov, **{key: value})
    assert words in str(err.value)


def test_the_model_stays_in_the_water_and_near_the_hold_depth(rov) -> None:  # type: ignore[no-untyped-def]
    man = closed_loop_manoeuvre(ClosedLoopExcitation(rov, seed=1), dt=0.05)
    after = man.t > 20.0
    assert man.z[after].min() > 0.5
    assert abs(float(np.mean(man.z[after])) - 3.5) < 1.0
    # the PRBS, not the loop, makes most of the thrust's variation
    assert np.std(man.thrust[after]) > 10.0


@pytest.mark.slow
def test_identify_recovers_the_generating_vehicle_from_a_closed_loop_log(rov, tmp_path) -> None:  # type: ignore[no-untyped-def]
    """The oracle: a log generated in closed loop by the model is fitted back to the model."""
    man = closed_loop_manoeuvre(ClosedLoopExcitation(rov, duration=70.0, seed=2), dt=0.1)
    z, _ = synthetic_depth(rov, man, noise_std=0.005, seed=5)
    path = write_manoeuvre(tmp_path / "cl.csv", man, z)
    res = fit(read_log(path, thrust="thrust"))
    params = {p.name: p for p in res.parameters}
    est = params["mass"]
    assert est.low <= rov.mass <= est.high
    assert abs(est.value - rov.mass) / rov.mass < 0.05
    nw = params["net_weight"]
    assert abs(nw.value - rov.net_weight) < 1.0


def test_cli_writes_the_closed_loop_manoeuvre(tmp_path, capsys) -> None:  # type: ignore[no-untyped-def]
    out = tmp_path / "cl.csv"
    assert main(["excite", "bluerov2_heavy", "--closed-loop", "--out", str(out),
                 "--duration", "40", "--seed", "7"]) == 0  # fmt: skip
    rows = list(csv.reader(out.open()))
    assert rows[0][0] == "time [s]" and rows[0][3] == "depth [m]"
    assert float(rows[-1][0]) == pytest.approx(40.0 - 0.1)
    assert main(["excite", "bluerov2_heavy", "--closed-loop", "--out", str(tmp_path / "x.csv"),
                 "--amplitude", "2"]) == 2  # fmt: skip
    assert "amplitude: must be in (0, 1]" in capsys.readouterr().err
