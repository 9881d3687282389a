"""The SITL lane against ArduSub SITL (skipped without the binary): sanity, not the verdict.

It runs ``scripts/sitl_lane.py --faults --no-alt-hold`` at ``--speedup 5`` with shorter flights
and checks that the user path holds together on the real autopilot with its default parameters:
arming confirmed, pressure depth read as depth (about 0 at the surface, where the EKF's
``relative_alt`` reads an altitude), the excitation kept the vehicle in the water, identify and
design ran, the design flown by ``fuzzysmc mavlink`` reached the step on SITL's true depth
(``SIM_STATE``), and the failure modes: a disarm mid-flight leaves the motors neutral, ALT_HOLD
takes the vehicle into ArduSub's hands, a killed bridge is followed by ArduSub's own 3 s hold
and then neutral, and neither resume (re-armed, back in MANUAL) kicks the thrusters or moves the vehicle
far. Whether it beats ALT_HOLD is the lane's report (``docs/sitl/``), not a test.
"""

from __future__ import annotations

import importlib.util
import json
import math
import subprocess
import sys
from pathlib import Path

import pytest

SCRIPT = Path(__file__).resolve().parents[2] / "scripts" / "sitl_lane.py"
_spec = importlib.util.spec_from_file_location("sitl_lane", SCRIPT)
assert _spec is not None and _spec.loader is not None
lane = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(lane)
SITL = lane.default_sitl()

pytestmark = [
    pytest.mark.slow,
    pytest.mark.skipif(
        not SITL.is_file(),
        reason=f"no ArduSub SITL binary at {SITL} (../shared/ardusub-sitl/bin/ardusub, or set "
        "FUZZYSMC_ARDUSUB_SITL)",
    ),
]


RESUME_PWM_US = 120.0
"""µs from 1500 in the first 0.3 s after a resume: the resumed controller starts from rest on a step
re-based at the present depth (about 70 µs for the shaped step's first acceleration on SITL's
quadratic thrusters); a stale reference or integrator would saturate (±200 µs at gain 0.5)."""
RESUME_EXCURSION_M = 2.5
"""m the true depth may move in the 10 s after a resume: back from where the vehicle drifted while
neutral (up, 0.3-0.8 m) or where ALT_HOLD took it (down, 1.7-1.9 m with the default home)."""


def test_lane_flies_the_user_path_on_sitl(tmp_path: Path) -> None:
    pytest.importorskip("pymavlink")
    out = tmp_path / "lane"
    proc = subprocess.run(
        [sys.executable, str(SCRIPT), "--out", str(out), "--speedup", "5", "--duration", "60",
         "--excite-duration", "60", "--surface-time", "20", "--faults", "--no-alt-hold"],
        capture_output=True, text=True, timeout=1500,
    )  # fmt: skip
    assert proc.returncode == 0, proc.stderr[-3000:]
    summary = json.loads((out / "lane.json").read_text())
    facts, flights = summary["facts"], summary["flights"]
    assert math.isfinite(facts["armed_confirmed_at_boot_s"])
    assert abs(facts["surface_pressure_depth_m"]) < 0.3  # depth, not the -583.8 m altitude
    lo, hi = facts["excite_depth_range_m"]
    assert lo > -0.8 and hi < 10.0 and hi - lo > 1.0  # moved, and stayed in the water
    assert (out / "identified.toml").is_file() and (out / "design.toml").is_file()
    ours = flights["fuzzysmc (identified, designed)"]["true"]
    assert ours["end"] == "duration reached"
    assert facts["step_reached"]["fuzzysmc (identified, designed)"]
    assert ours["max_depth"] < 10.0
    for name in ("lane.md", "lane.png", "fsmc.csv", "fsmc_bridge.csv", "excite.tlog"):
        assert (out / name).is_file(), name
    ev = {f["event"]: f for f in facts["faults"]}
    assert set(ev) == {"disarm", "arm", "ALT_HOLD", "MANUAL", "kill"}
    lo, hi = ev["disarm"]["pwm_after_us"]  # disarmed: the motors at neutral
    assert not ev["disarm"]["armed_after"] and 1495.0 <= lo <= hi <= 1505.0
    assert ev["ALT_HOLD"]["armed_after"]  # in ArduSub's hands, armed
    lo, hi = ev["kill"]["pwm_after_us"]  # ArduSub's 3 s hold of the last input, then neutral
    assert 1495.0 <= lo <= hi <= 1505.0
    for resume in ("arm", "MANUAL"):  # no kick on resume, no big excursion
        assert ev[resume]["max_pwm_step_first_0.3s_us"] <= RESUME_PWM_US, ev[resume]
        assert ev[resume]["true_depth_excursion_10s_m"] <= RESUME_EXCURSION_M, ev[resume]
