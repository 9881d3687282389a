"""Every example runs (short horizons) and produces sane numbers."""

from __future__ import annotations

import importlib.util
import math
from pathlib import Path
from types import ModuleType

import pytest

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"


def _load(name: str) -> ModuleType:
    spec = importlib.util.spec_from_file_location(name, EXAMPLES / f"{name}.py")
    assert spec is not None and spec.loader is not None
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def test_compare_example() -> None:
    out = _load("compare_smc_fsmc").main(8.0)
    assert set(out) == {"SMC", "FSMC(slope+intercept+gain)"}
    assert all(m.iae > 0 for m in out.values())


def test_custom_controller_example() -> None:
    m = _load("custom_controller").main(20.0)
    # a PD law has no sliding surface: no reaching time, and the 2 % band gives the status
    assert (
        m.iae > 0
        and math.isnan(m.t_reach)
        and m.status == ("ok" if m.t_band >= 0 else "never_in_band")
    )


def test_user_plant_example() -> None:
    out = _load("user_plant").main()
    rigid, user, soft = out.values()
    # the user plant with kappa = 0 is the built-in model (to rounding: another float order)
    assert rigid == pytest.approx(user, rel=1e-9, abs=1e-9)
    assert abs(rigid[0] - 10.0) < 0.2 and abs(soft[0] - 10.0) < 0.2  # both hold the step
    assert soft[1] < rigid[1]  # the compressed hull is heavier: it needs less thrust down


def test_every_example_is_tested() -> None:
    names = {p.stem for p in EXAMPLES.glob("*.py")}
    tested = {"compare_smc_fsmc", "custom_controller", "user_plant"}
    assert names == tested, names - tested
