"""Helpers of the loopback tests: the simulator and the bridge as separate processes on 127.0.0.1."""

from __future__ import annotations

import csv
import json
import os
import signal
import socket
import subprocess
import sys
import time
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

SPEED = 10.0  # both processes' clocks run 10x faster than the wall clock
WALL_MARGIN = 40.0  # s of wall time beyond the simulator's duration: no process lives longer


def free_udp_port() -> int:
    """A UDP port on 127.0.0.1 that was free a moment ago."""
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as s:
        s.bind(("127.0.0.1", 0))
        port: int = s.getsockname()[1]
        return port


def fuzzysmc_command(*args: str) -> list[str]:
    return [sys.executable, "-m", "fuzzysmc", *args]


def _env() -> dict[str, str]:
    env = dict(os.environ)
    env["PYTHONUNBUFFERED"] = "1"
    return env


@dataclass
class Run:
    """What a loopback run left: exit codes, outputs, the bridge's JSON and both logs."""

    bridge_code: int
    sim_code: int
    bridge_out: str
    bridge_err: str
    summary: dict[str, Any]
    log: list[dict[str, str]]
    sim_log: list[dict[str, str]]

    def sim_rows(self, event: str) -> list[dict[str, str]]:
        return [r for r in self.sim_log if r["event"] == event]


def read_csv(path: Path) -> list[dict[str, str]]:
    if not path.exists():
        return []
    with path.open(newline="") as fh:
        return list(csv.DictReader(fh))


def loopback(
    tmp: Path,
    scenario: Path,
    bridge_args: list[str],
    sim_args: Sequence[str] = (),
    sim_duration: float = 30.0,
    send_signal: int | None = None,
) -> Run:
    """Start the simulator, then the bridge; optionally signal the bridge once it controls.

    Both stop by themselves (``--duration``); any process still alive ``WALL_MARGIN`` s after the
    simulator's duration (in wall time) is killed and the run fails.
    """
    port = free_udp_port()
    sim_log, log, summary = tmp / "sim.csv", tmp / "bridge.csv", tmp / "bridge.json"
    sim = subprocess.Popen(
        fuzzysmc_command(
            "mavlink-sim", "bluerov2_heavy", "--listen", f"udpin:127.0.0.1:{port}",
            "--speed", str(SPEED), "--noise", "0", "--duration", str(sim_duration),
            "--log", str(sim_log), *sim_args,
        ),
        stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=_env(),
    )  # fmt: skip
    bridge = subprocess.Popen(
        fuzzysmc_command(
            "mavlink", str(scenario), "--connect", f"udpout:127.0.0.1:{port}",
            "--speed", str(SPEED), "--wait", "20", "--log", str(log), "--json", str(summary),
            *bridge_args,
        ),
        stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=_env(),
    )  # fmt: skip
    deadline = time.monotonic() + sim_duration / SPEED + WALL_MARGIN
    try:
        err_lines: list[str] = []
        if send_signal is not None:
            assert bridge.stderr is not None
            for line in bridge.stderr:  # wait until control has run for a while
                err_lines.append(line)
                if "control starts" in line or time.monotonic() > deadline:
                    break
            time.sleep(0.3)  # 3 s of control at 10x
            bridge.send_signal(send_signal)
        out, err = bridge.communicate(timeout=max(deadline - time.monotonic(), 1.0))
        err = "".join(err_lines) + err
        sim.send_signal(signal.SIGTERM)  # the bridge is done: the simulator may stop too
        sim.communicate(timeout=max(deadline - time.monotonic(), 1.0))
    finally:
        for p in (bridge, sim):
            if p.poll() is None:
                p.kill()
                p.wait()
    doc = json.loads(summary.read_text()) if summary.exists() else {}
    return Run(bridge.returncode, sim.returncode, out, err, doc, read_csv(log), read_csv(sim_log))
