"""Cross-validation on the other direction of motion: fit the ascents, predict the descents."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from fuzzysmc.cli import main
from fuzzysmc.identify import IdentifyError, excite, fit
from fuzzysmc.identify.coverage import synthetic_log
from fuzzysmc.identify.direction import split_by_direction
from fuzzysmc.identify.validate import validate
from fuzzysmc.vehicles import load_vehicle


def test_halves_move_their_way_and_keep_the_thrust_before() -> None:
    v = load_vehicle("bluerov2_heavy")
    man = excite(v)
    log = synthetic_log(v, man, "nominal", 0.01, 1)
    down, up = split_by_direction(log, "descents"), split_by_direction(log, "ascents")
    assert len(down.segments) >= 3 and len(up.segments) >= 3
    times: list[float] = []
    for half, sign in ((down, 1.0), (up, -1.0)):
        for seg in half.segments:
            # the true speed of the noise-free manoeuvre at those samples has the half's sign
            k = np.searchsorted(man.t, seg.t)
            assert np.mean(sign * man.w[k] > 0.0) > 0.97, seg.label
            assert seg.thrust_signal is not None
            ts, us = seg.thrust_signal
            assert ts[0] <= seg.t[0] - 1.9 or ts[0] == man.t[0]
            assert us == pytest.approx(man.thrust[np.searchsorted(man.t, ts)])
            times += list(seg.t)
    assert len(times) == len(set(times))  # disjoint
    assert "descents" in down.source and any("runs faster than" in n for n in down.notes)
    with pytest.raises(IdentifyError, match="direction 'sideways'"):
        split_by_direction(log, "sideways")
    with pytest.raises(IdentifyError, match="no descent of at least 20 samples"):
        split_by_direction(log, "descents", min_speed=10.0)


@pytest.mark.slow
def test_direction_dependent_thrust_predicts_the_other_half_worse() -> None:
    """A log whose thrust map has the reverse thrust as strong as the forward one (the T200's
    reverse is 22 % weaker) against a log of the model itself: the ascents fit both, the
    descents' prediction tells them apart."""
    v = load_vehicle("bluerov2_heavy")
    man = excite(v)
    out = {}
    for case in ("nominal", "symmetric"):
        log = synthetic_log(v, man, case, 0.01, 3)
        res = fit(split_by_direction(log, "ascents"), holdout=0.0)
        out[case] = (res, validate(res, split_by_direction(log, "descents")))
    (fit_n, val_n), (fit_s, val_s) = out["nominal"], out["symmetric"]
    # the ascents alone fit to the noise (1 cm) in both logs: a fit cannot tell them apart
    assert fit_n.sigma_depth < 0.012 and fit_s.sigma_depth < 0.012
    # predicting the descents: the model's own log within a few cm (the half-log's parameter
    # errors), the asymmetric one far off (measured: NRMSE 0.031 against 0.145, seed 3)
    assert val_n.nrmse_fit < 0.06 and val_n.sigma_depth < 0.04
    assert val_s.nrmse_fit > 3.0 * val_n.nrmse_fit and val_s.sigma_depth > 0.08
    assert val_s.whiteness is not None and not val_s.whiteness.white


@pytest.mark.slow
def test_cli_validate_descents(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    log = tmp_path / "log.csv"
    main(["excite", "bluerov2_heavy", "--out", str(log), "--noise", "0.01", "--seed", "1"])
    capsys.readouterr()
    args = ["identify", str(log), "--thrust", "command", "--vehicle", "bluerov2_heavy"]
    out = tmp_path / "v.toml"
    assert main([*args, "--validate", "descents", "--out", str(out), "--no-figures"]) == 0
    text = capsys.readouterr().out
    assert "identified 'v' from log.csv (ascents)" in text
    nrmse = float(text.split("validation on log.csv (descents): NRMSE ")[1].split(",")[0])
    assert nrmse < 0.05
    report = (tmp_path / "v_report" / "report.md").read_text()
    assert "## Validation: the model predicting log.csv (descents)" in report
    assert main([*args, "--validate", "descents", "--validate", "ascents", "--out", str(out)]) == 2
    assert "give one half" in capsys.readouterr().err
