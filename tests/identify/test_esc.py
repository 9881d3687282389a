"""ESC rpm in ArduSub logs: the T200's thrust from its rpm, a check on the PWM -> thrust map."""

from __future__ import annotations

import dataclasses
import sys
from pathlib import Path

import numpy as np
import pytest

import fuzzysmc.vehicles
from fuzzysmc.identify import IdentifyError
from fuzzysmc.vehicles import load_vehicle
from fuzzysmc.vehicles.rpm import t200_rpm

sys.path.insert(0, str(Path(__file__).parent))


def _table() -> np.ndarray:
    path = Path(fuzzysmc.vehicles.__file__).with_name("data") / "t200.csv"
    rows = [ln for ln in path.read_text().splitlines() if not ln.startswith("#")]
    return np.array([[float(x) for x in ln.split(",")] for ln in rows[1:]])


def test_rpm_table_gives_the_published_points() -> None:
    """Oracle: the published (rpm, force) of every point at its voltage, away from the dips."""
    data = _table()
    tab = t200_rpm()
    for v in (10.0, 16.0, 20.0):
        row = data[(data[:, 0] == v) & (data[:, 2] > 500.0)]
        side = np.sign(row[:, 1] - 1500.0)
        got = tab.thrust(row[:, 2], side, v) / 9.80665
        assert np.all(np.sign(got) == side)
        # the rows are made monotone: a point in a dip gets its neighbour's thrust (< 2 % here)
        assert np.median(np.abs(got - row[:, 4])) < 0.005, v
        assert np.max(np.abs(got - row[:, 4]) / np.abs(row[:, 4])) < 0.05, v
    # same rpm, the two sides: forward pushes more than reverse (1.82 against 1.44 kgf, 16 V)
    fwd, rev = tab.thrust(2130.0, 1.0, 16.0), tab.thrust(2130.0, -1.0, 16.0)
    assert fwd / 9.80665 == pytest.approx(1.82, abs=0.02)
    assert rev / 9.80665 == pytest.approx(-1.44, abs=0.02)
    assert tab.thrust(2000.0, 0.0, 16.0) == 0.0 and tab.thrust(100.0, 1.0, 16.0) == 0.0
    # between two voltages: between their thrusts
    mid = tab.thrust(3000.0, 1.0, 15.0)
    assert tab.thrust(3000.0, 1.0, 14.0) <= mid <= tab.thrust(3000.0, 1.0, 16.0) or (
        tab.thrust(3000.0, 1.0, 16.0) <= mid <= tab.thrust(3000.0, 1.0, 14.0)
    )


pytest.importorskip("pymavlink")
import mavlog  # noqa: E402

from fuzzysmc.identify.autopilot_log import read_autopilot_log, read_autopilot_series  # noqa: E402


@pytest.fixture(scope="module")
def flight() -> mavlog.Flight:
    return mavlog.fly(load_vehicle("bluerov2_heavy"), 0.15, seed=2)


@pytest.mark.parametrize("kind", ["tlog", "bin"])
def test_esc_rpm_is_read_and_checks_the_thrust_map(
    kind: str, flight: mavlog.Flight, tmp_path: Path
) -> None:
    v = load_vehicle("bluerov2_heavy")
    write = mavlog.write_tlog if kind == "tlog" else mavlog.write_bin

    def ratio_note(scale: float) -> tuple[str, float]:
        path = write(
            tmp_path / f"dive_{scale}.{kind}", flight, rpm=mavlog.esc_rpm(flight, v, scale)
        )
        s = read_autopilot_series(path)
        assert sorted(s.esc_rpm) == [5, 6, 7, 8]
        assert s.esc_rpm[5][1].max() > 2500.0
        notes = read_autopilot_log(path, v).notes
        (note,) = [n for n in notes if "ESC rpm" in n]
        return note, float(note.split(" is ")[1].split(" times")[0])

    note, ratio = ratio_note(1.0)
    assert ratio == pytest.approx(1.0, abs=0.03) and not note.startswith("warning")
    # propellers turning sqrt(0.85) as fast: thrust ~ rpm^2 gives about 0.85 of the map's
    note, ratio = ratio_note(0.85**0.5)
    assert ratio == pytest.approx(0.85, abs=0.03) and note.startswith("warning")
    assert "--thrust-source rpm" in note


def test_thrust_from_rpm_follows_the_motor_outputs(flight: mavlog.Flight, tmp_path: Path) -> None:
    v = load_vehicle("bluerov2_heavy")
    path = mavlog.write_bin(tmp_path / "dive.bin", flight, rpm=mavlog.esc_rpm(flight, v))
    servo = read_autopilot_log(path, v).segments[0]
    rpm = read_autopilot_log(path, v, thrust_source="rpm")
    assert any("thrust from the ESC rpm" in n for n in rpm.notes)
    seg = rpm.segments[0]
    assert seg.t == pytest.approx(servo.t)
    # the rpm is logged 20 ms after the outputs: compare away from the steps
    steady = np.abs(np.diff(servo.u, prepend=servo.u[0])) < 1e-6
    rel = np.abs(seg.u - servo.u)[steady] / 4 / 51.5
    assert np.median(rel) < 0.01 and np.max(rel) < 0.05
    plain = mavlog.write_bin(tmp_path / "plain.bin", flight)
    assert not any("ESC" in n for n in read_autopilot_log(plain, v).notes)
    with pytest.raises(IdentifyError, match="--thrust-source rpm: no ESC rpm in the log"):
        read_autopilot_log(plain, v, thrust_source="rpm")
    linear = dataclasses.replace(v, curve="linear")
    assert any("no T200 thrusters" in n for n in read_autopilot_log(path, linear).notes)
