"""The SITL lane against ArduSub SITL (skipped without the binary): sanity, not the verdict.

It runs ``scripts/sitl_lane.py`` at a high ``--speedup`` with shorter flights and checks that the
user path holds together on the real autopilot with its default parameters: arming confirmed,
pressure depth read as depth (about 0 at the surface, where the EKF's ``relative_alt`` reads an
altitude), the excitation kept the vehicle in the water, identify and design ran, and the
designed controller reached the step. Whether it beats ALT_HOLD is the lane's report
(``docs/sitl/``), not a test.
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


def test_lane_flies_the_user_path_on_sitl(tmp_path: Path) -> None:
    pytest.importorskip("pymavlink")
    out = tmp_path / "lane"
    proc = subprocess.run(
        [sys.executable, str(SCRIPT), "--out", str(out), "--speedup", "10", "--duration", "60",
         "--excite-duration", "60", "--surface-time", "20"],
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
    ours = flights["fuzzysmc (identified, designed)"]
    assert ours["end"] == "duration"
    assert facts["step_reached"]["fuzzysmc (identified, designed)"]
    assert ours["max_depth"] < 10.0
    for name in ("lane.md", "lane.png", "fsmc.csv", "alt_hold.csv", "excite.tlog"):
        assert (out / name).is_file(), name
