"""ArduSub logs (.tlog, .bin) written by the tests from the project's simulation, read and fitted."""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
import pytest

pytest.importorskip("pymavlink")

from fuzzysmc.cli import main  # noqa: E402
from fuzzysmc.identify import IdentifyError, fit  # noqa: E402
from fuzzysmc.identify.autopilot_log import (  # noqa: E402
    default_servos,
    read_autopilot_log,
    read_autopilot_series,
)
from fuzzysmc.vehicles import load_vehicle  # noqa: E402

sys.path.insert(0, str(Path(__file__).parent))
import mavlog  # noqa: E402

DELAY = 0.2  # the "Done when" of the ArduSub reader: a typical EKF + link latency


@pytest.fixture(scope="module")
def logs(tmp_path_factory: pytest.TempPathFactory) -> dict[str, Path]:
    v = load_vehicle("bluerov2_heavy")
    f = mavlog.fly(v, DELAY, seed=2)
    d = tmp_path_factory.mktemp("ardusub")
    return {
        "tlog": mavlog.write_tlog(d / "dive.tlog", f),
        "bin": mavlog.write_bin(d / "dive.bin", f),
    }


@pytest.mark.slow
@pytest.mark.parametrize("kind", ["tlog", "bin"])
def test_identify_recovers_the_generating_parameters(kind: str, logs: dict[str, Path]) -> None:
    v = load_vehicle("bluerov2_heavy")
    log = read_autopilot_log(logs[kind], v)
    assert log.autopilot and len(log.segments) == 1
    res = fit(log)  # delay and lag fitted by default for an autopilot log
    truth = {"mass": v.mass, "d_l": v.d_l, "d_q": v.d_q, "net_weight": v.net_weight}
    truth |= {"delay": DELAY, "lag": 0.0}
    for name, tv in truth.items():
        assert res[name].low <= tv <= res[name].high, (name, res[name])
    assert res["mass"].value == pytest.approx(v.mass, rel=0.05)
    assert res["delay"].value == pytest.approx(DELAY, abs=0.05)


@pytest.mark.parametrize("kind", ["tlog", "bin"])
def test_series_and_selection(kind: str, logs: dict[str, Path]) -> None:
    v = load_vehicle("bluerov2_heavy")
    s = read_autopilot_series(logs[kind])
    assert s.pressure is not None and s.servos is not None and s.voltage is not None
    assert s.armed is not None and s.mode is not None and s.ekf_depth is not None
    assert s.servos[1][:, 4:8].min() < 1400 < 1600 < s.servos[1][:, 4:8].max()
    armed = read_autopilot_log(logs[kind], v).segments[0]
    assert 5.0 <= armed.t[0] < 5.1  # armed at 5 s
    every = read_autopilot_log(logs[kind], v, armed_only=False).segments[0]
    assert every.t[0] < 0.1 and every.t.size > armed.t.size
    part = read_autopilot_log(logs[kind], v, t_from=10.0, t_to=20.0).segments[0]
    assert part.t[0] >= 10.0 and part.t[-1] <= 20.0 and part.t.size == 100
    assert read_autopilot_log(logs[kind], v, modes=["manual"]).segments[0].t.size == armed.t.size
    with pytest.raises(IdentifyError, match="fewer than 20"):
        read_autopilot_log(logs[kind], v, modes=["ALT_HOLD"])
    with pytest.raises(IdentifyError, match="'DIVE': not an ArduSub mode"):
        read_autopilot_log(logs[kind], v, modes=["DIVE"])
    ekf = read_autopilot_log(logs[kind], v, depth_source="ekf").segments[0]
    # the pressure depth and the EKF's agree (to the noise), both relative to the start
    assert np.std((armed.z - armed.z[0]) - (ekf.z - ekf.z[0])) < 0.02
    if kind == "bin":  # a DataFlash log has no pilot input
        with pytest.raises(IdentifyError, match="no manual in the log"):
            read_autopilot_log(logs[kind], v, thrust_source="manual")


def test_thrust_is_the_thrust_map_at_the_logged_voltage(logs: dict[str, Path]) -> None:
    """Independent of the reader's code: full down command on 4 thrusters at 16 V is the limit."""
    v = load_vehicle("bluerov2_heavy")
    seg = read_autopilot_log(logs["bin"], v).segments[0]
    assert seg.thrust_signal is not None
    u = seg.thrust_signal[1]
    assert 0.0 < u.max() < v.thrust_limits[1] and v.thrust_limits[0] < u.min() < 0.0
    with pytest.raises(IdentifyError, match="no default motor outputs"):
        default_servos(3)


def test_cli_reads_an_autopilot_log(
    logs: dict[str, Path], tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "v.toml"
    assert main(["identify", str(logs["bin"]), "--out", str(out)]) == 2
    assert "needs --vehicle" in capsys.readouterr().err
    assert main(["identify", str(logs["bin"]), "--vehicle", "paper", "--out", str(out)]) == 2
    assert "ideal thruster" in capsys.readouterr().err
    args = ["identify", str(logs["bin"]), "--vehicle", "bluerov2_heavy", "--servos", "5,x"]
    assert main([*args, "--out", str(out)]) == 2
    assert "--servos: expected numbers" in capsys.readouterr().err
    assert not out.exists()


def test_missing_pymavlink_names_the_extra(
    logs: dict[str, Path],
    tmp_path: Path,
    monkeypatch: pytest.MonkeyPatch,
    capsys: pytest.CaptureFixture[str],
) -> None:
    monkeypatch.setitem(sys.modules, "pymavlink", None)
    args = ["identify", str(logs["tlog"]), "--vehicle", "bluerov2_heavy"]
    assert main([*args, "--out", str(tmp_path / "v.toml"), "--no-figures"]) == 2
    assert "pip install 'fuzzysmc[mavlink]'" in capsys.readouterr().err


def test_pilot_input_gives_the_motor_outputs_thrust(logs: dict[str, Path]) -> None:
    """The tlog's MANUAL_CONTROL commands what the motor outputs show: the same thrust."""
    v = load_vehicle("bluerov2_heavy")
    servo = read_autopilot_log(logs["tlog"], v).segments[0]
    with pytest.raises(IdentifyError, match="needs the pilot gain"):
        read_autopilot_log(logs["tlog"], v, thrust_source="manual")
    manual = read_autopilot_log(
        logs["tlog"], v, thrust_source="manual", pilot_gain=mavlog.PILOT_GAIN
    ).segments[0]
    assert manual.t == pytest.approx(servo.t)
    # µs and pilot-input quantisation: 1/400 and 1/1000 of full command on a 51 N thruster
    assert np.max(np.abs(manual.u - servo.u)) < 4 * 51.5 * (1 / 400 + 1 / 1000)
    assert np.max(np.abs(servo.u)) > 100.0


def test_special_files_and_oversized_logs_are_refused_before_reading(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    import os

    from fuzzysmc.identify import autopilot_log

    fifo = tmp_path / "pipe.tlog"
    os.mkfifo(fifo)  # reading it would block: it must be refused from its mode
    with pytest.raises(IdentifyError, match="FIFO"):
        read_autopilot_series(fifo)
    with pytest.raises(IdentifyError, match="directory"):
        read_autopilot_series(tmp_path)
    big = tmp_path / "big.bin"
    big.write_bytes(b"\0" * 2048)
    monkeypatch.setattr(autopilot_log, "AUTOPILOT_LOG_BYTES_MAX", 1024)
    with pytest.raises(IdentifyError, match="more than the"):
        read_autopilot_series(big)
