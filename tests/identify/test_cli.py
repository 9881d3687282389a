"""``fuzzysmc excite``, ``fuzzysmc identify`` and the vehicles of ``fuzzysmc list``."""

from __future__ import annotations

from pathlib import Path

import pytest

from fuzzysmc.cli import main
from fuzzysmc.vehicles import load_vehicle


def test_excite_then_identify_recovers_the_vehicle(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    log = tmp_path / "log.csv"
    assert (
        main(["excite", "bluerov2_heavy", "--out", str(log), "--noise", "0.01", "--seed", "4"]) == 0
    )
    out = tmp_path / "fitted.toml"
    code = main(
        [
            "identify",
            str(log),
            "--time",
            "time",
            "--depth",
            "depth",
            "--thrust",
            "command",
            "--vehicle",
            "bluerov2_heavy",
            "--out",
            str(out),
        ]
    )
    assert code == 0, capsys.readouterr().err
    fitted, true = load_vehicle(out), load_vehicle("bluerov2_heavy")
    assert fitted.mass == pytest.approx(true.mass, rel=0.05)
    assert fitted.d_q == pytest.approx(true.d_q, rel=0.05)
    assert (tmp_path / "fitted_report" / "report.md").is_file()
    assert (tmp_path / "fitted_report" / "figures" / "measured_vs_predicted.png").is_file()
    assert (tmp_path / "fitted_report" / "manifest.json").is_file()
    assert "wrote" in capsys.readouterr().out


def test_identify_user_errors_exit_2(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    log = tmp_path / "m.csv"
    assert main(["excite", "paper", "--out", str(log)]) == 0
    capsys.readouterr()
    assert main(["identify", str(log), "--depth", "zz", "--out", str(tmp_path / "v.toml")]) == 2
    err = capsys.readouterr().err
    assert "error: m.csv: --depth: no column 'zz'" in err and "Traceback" not in err
    assert main(["identify", str(log), "--fix", "d_l", "--out", str(tmp_path / "v.toml")]) == 2
    assert "--fix 'd_l'" in capsys.readouterr().err
    foreign = tmp_path / "mine"
    foreign.mkdir()
    (foreign / "notes.txt").write_text("keep me")
    args = ["identify", str(log), "--thrust", "command", "--report", str(foreign)]
    assert main([*args, "--out", str(tmp_path / "v.toml")]) == 2
    assert "not a fuzzysmc output directory" in capsys.readouterr().err
    assert main(["excite", "nautilus", "--out", str(log)]) == 2
    assert "unknown vehicle 'nautilus'" in capsys.readouterr().err
    assert not (tmp_path / "v.toml").exists()


def test_identify_refusal_exit_2(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    p = tmp_path / "rest.csv"
    p.write_text(
        "time,depth,thrust [N]\n"
        + "".join(f"{k / 10},{5 + 0.001 * (k % 3)},0\n" for k in range(300))
    )
    assert main(["identify", str(p), "--out", str(tmp_path / "v.toml")]) == 2
    err = capsys.readouterr().err
    assert "not excited" in err and not (tmp_path / "v.toml").exists()


def test_list_shows_vehicles(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["list"]) == 0
    out = capsys.readouterr().out
    assert "vehicles:" in out and "bluerov2_heavy" in out and "remus100" in out


def test_unitless_command_column_exits_2(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    p = tmp_path / "cmd.csv"
    rows = "".join(f"{k / 10},{5 + 0.01 * k},{0.5 if k % 50 < 25 else -0.5}\n" for k in range(300))
    p.write_text("time,depth,thrust\n" + rows)
    assert main(["identify", str(p), "--out", str(tmp_path / "v.toml")]) == 2
    err = capsys.readouterr().err
    assert "'thrust' has no unit" in err and "--thrust-unit N" in err and "Traceback" not in err
    assert not (tmp_path / "v.toml").exists()


def test_validate_predicts_another_manoeuvre(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """Fit on one log, predict a second one flown at other levels: the NRMSE of the noise."""
    fit_log, other = tmp_path / "fit.csv", tmp_path / "other.csv"
    main(["excite", "bluerov2_heavy", "--out", str(fit_log), "--noise", "0.01", "--seed", "1"])
    main(["excite", "bluerov2_heavy", "--out", str(other), "--noise", "0.01", "--seed", "2",
          "--levels", "0.45,0.75"])  # fmt: skip
    capsys.readouterr()
    args = ["identify", str(fit_log), "--thrust", "command", "--vehicle", "bluerov2_heavy"]
    out = tmp_path / "v.toml"
    assert main([*args, "--validate", str(other), "--out", str(out)]) == 0
    text = capsys.readouterr().out
    assert "validation on other.csv: NRMSE" in text
    nrmse = float(text.split("validation on other.csv: NRMSE ")[1].split(",")[0])
    assert nrmse < 0.03
    report = (tmp_path / "v_report" / "report.md").read_text()
    assert "## Validation: the model predicting other.csv" in report
    assert (tmp_path / "v_report" / "figures" / "validation_residuals.png").is_file()


def test_water_is_one_option_for_design_and_identify(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """``design --water`` and ``identify --water``/``--water-density`` take the same values, read
    by ``vehicles.water.water_density``, and refuse the same way (exit 2 naming the value)."""
    from fuzzysmc.cli.options import water_spec
    from fuzzysmc.vehicles.water import water_density

    assert water_spec("Sea") == "sea" and water_spec("1012") == 1012.0
    assert water_density(water_spec("fresh")) == 1000.0
    out = str(tmp_path / "v.toml")
    log = str(tmp_path / "dive.bin")
    for bad, says in (("brine", "got 'brine'"), ("5000", "[900, 1100] kg/m^3, got 5000.0")):
        for argv in (
            ["design", "bluerov2_heavy", "--water", bad],
            ["identify", log, "--vehicle", "bluerov2_heavy", "--water", bad, "--out", out],
            ["identify", log, "--vehicle", "bluerov2_heavy", "--water-density", bad, "--out", out],
        ):
            assert main(argv) == 2
            err = capsys.readouterr().err
            assert "water" in err and says in err and "Traceback" not in err, argv
