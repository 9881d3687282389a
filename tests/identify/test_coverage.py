"""Small CI version of scripts/validate_identify.py (the 50-log check is run by hand)."""

from __future__ import annotations

import pytest

from fuzzysmc.identify.coverage import coverage_check
from fuzzysmc.vehicles import load_vehicle


@pytest.mark.slow
def test_intervals_cover_the_truth_on_seeded_logs() -> None:
    cov = coverage_check(load_vehicle("bluerov2_heavy"), n_logs=8, seed0=101)
    for name in cov.true:
        # binomial(8, 0.95): P(fewer than 6 covered) = 0.6 %; the seeds are fixed
        assert cov.covered[name] >= 6, (name, cov.covered)
    assert cov.max_rel_error["mass"] < 0.05 and cov.max_rel_error["d_q"] < 0.05


def test_mismatched_cases_depart_as_stated() -> None:
    """The synthetic cases change what they say and nothing else (no fit: cheap)."""
    import numpy as np

    from fuzzysmc.identify import excite
    from fuzzysmc.identify.coverage import CASES, synthetic_log
    from fuzzysmc.identify.diagnostics import _acf

    v = load_vehicle("bluerov2_heavy")
    man = excite(v)
    logs = {c: synthetic_log(v, man, c, 0.01, 5).segments[0] for c in CASES}
    nominal = logs["nominal"]
    for c, seg in logs.items():
        if c != "symmetric":  # the log states the linear map
            assert seg.u == pytest.approx(man.thrust), c
    # symmetric: the reverse thrust stated max_down/max_up (51.5/39.9 N) times too large
    sym, up = logs["symmetric"].u, man.thrust < 0.0
    assert sym[~up] == pytest.approx(man.thrust[~up])
    assert sym[up] == pytest.approx(man.thrust[up] * 5.25 / 4.07, rel=2e-3)
    # t200: the T200's published thrust at 16 V acts, 1.82 kgf per thruster at command 0.5
    from fuzzysmc.vehicles.curve import t200

    assert float(t200().thrust_at(0.5, 16.0)) / 9.80665 == pytest.approx(1.82, abs=0.02)
    t2 = logs["t200"].z - man.z
    assert float(np.std(t2 - (nominal.z - man.z))) > 0.05  # departs from the linear map's depth
    noise = nominal.z - man.z
    assert abs(float(np.std(noise)) - 0.01) < 0.002 and abs(_acf(noise, 1)[0]) < 0.15
    coloured = logs["coloured"].z - man.z
    assert abs(float(np.std(coloured)) - 0.01) < 0.004 and _acf(coloured, 1)[0] > 0.6
    # the delayed log departs from the noise-free nominal response by far more than the noise
    shifted = logs["delay"].z - (nominal.z - noise)
    assert float(np.std(shifted)) > 0.05  # 0.2 s late: far more than the noise
    with pytest.raises(ValueError, match="case 'waves'"):
        synthetic_log(v, man, "waves", 0.01, 0)
