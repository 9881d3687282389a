"""The study directory: atomic chunks, resume, and refusal of foreign or corrupted directories."""

from __future__ import annotations

import json
from pathlib import Path

import pyarrow as pa
import pyarrow.parquet as pq
import pytest

import fuzzysmc
from fuzzysmc.montecarlo import StudyDirError, make_study, read_results, run_study
from fuzzysmc.montecarlo.store import StudyStore

from .conftest import assert_tables_identical


@pytest.fixture
def study(small_scenario: fuzzysmc.Scenario) -> object:
    return make_study(small_scenario, runs=8, chunk_size=4, controllers=["smc", "pid"])


def test_complete_study_layout(study: object, tmp_path: Path) -> None:
    out = run_study(study, tmp_path / "s", workers=0)  # type: ignore[arg-type]
    assert out.computed == 2 and out.reused == 0
    names = sorted(p.name for p in (tmp_path / "s").iterdir())
    assert names == ["chunks", "manifest.json", "results.parquet"]
    manifest = json.loads((tmp_path / "s" / "manifest.json").read_text())
    assert manifest["fingerprint"] == study.fingerprint()  # type: ignore[attr-defined]
    table, info = read_results(tmp_path / "s")
    assert table.num_rows == 16 and info["fingerprint"] == manifest["fingerprint"]
    assert table.column("run").to_pylist() == [r for r in range(8) for _ in range(2)]


def test_resume_reuses_finished_chunks(study: object, tmp_path: Path) -> None:
    ref = run_study(study, tmp_path / "ref", workers=0)  # type: ignore[arg-type]
    part = tmp_path / "part"
    stop = {"n": 0}

    def interrupt(chunk: int, done: int, total: int) -> None:
        raise KeyboardInterrupt

    from fuzzysmc.montecarlo import StudyInterrupted

    with pytest.raises(StudyInterrupted) as info:
        run_study(study, part, workers=0, on_chunk=interrupt)  # type: ignore[arg-type]
    assert info.value.done == 1 and info.value.total == 2
    before = (part / "chunks" / "chunk-000000.parquet").stat().st_mtime_ns
    # a leftover temporary file of an interrupted write is ignored (and removed)
    (part / "chunks" / ".chunk-000001.parquet.abc.tmp").write_bytes(b"partial")
    with pytest.raises(StudyDirError, match="pass --resume"):
        run_study(study, part, workers=0)  # type: ignore[arg-type]

    def count(chunk: int, done: int, total: int) -> None:
        stop["n"] += 1

    out = run_study(study, part, workers=0, resume=True, on_chunk=count)  # type: ignore[arg-type]
    assert out.computed == 1 and out.reused == 1 and stop["n"] == 1
    assert (part / "chunks" / "chunk-000000.parquet").stat().st_mtime_ns == before
    assert not list((part / "chunks").glob(".*.tmp"))
    assert (part / "results.parquet").read_bytes() == ref.table.read_bytes()
    assert_tables_identical(read_results(part)[0], read_results(ref.out_dir)[0])


def test_foreign_directory_is_refused(study: object, tmp_path: Path) -> None:
    d = tmp_path / "notes"
    d.mkdir()
    (d / "thesis.tex").write_text("hello")
    with pytest.raises(StudyDirError, match="not a fuzzysmc Monte Carlo directory"):
        run_study(study, d, workers=0)  # type: ignore[arg-type]
    f = tmp_path / "file"
    f.write_text("x")
    with pytest.raises(StudyDirError, match="not a directory"):
        run_study(study, f, workers=0)  # type: ignore[arg-type]


def test_another_study_is_refused_with_the_differences(
    small_scenario: fuzzysmc.Scenario, tmp_path: Path
) -> None:
    a = make_study(small_scenario, runs=8, chunk_size=4)
    run_study(a, tmp_path / "s", workers=0)
    b = make_study(small_scenario, runs=12, chunk_size=4)
    with pytest.raises(StudyDirError) as info:
        run_study(b, tmp_path / "s", workers=0, resume=True)
    msg = str(info.value)
    assert "holds a different study" in msg and "runs: 8 in the directory, 12 requested" in msg


@pytest.mark.parametrize("damage", ["garbage", "truncate", "not_ours"])
def test_corrupted_manifest_is_refused(study: object, tmp_path: Path, damage: str) -> None:
    d = tmp_path / "s"
    run_study(study, d, workers=0)  # type: ignore[arg-type]
    m = d / "manifest.json"
    if damage == "garbage":
        m.write_bytes(b"\x00\xff not json")
    elif damage == "truncate":
        m.write_bytes(m.read_bytes()[:40])
    else:
        m.write_text(json.dumps({"format": "something-else"}))
    with pytest.raises(StudyDirError, match="manifest"):
        run_study(study, d, workers=0, resume=True)  # type: ignore[arg-type]


@pytest.mark.parametrize("damage", ["flip", "truncate", "swap", "stranger"])
def test_corrupted_chunk_is_refused(study: object, tmp_path: Path, damage: str) -> None:
    d = tmp_path / "s"
    run_study(study, d, workers=0)  # type: ignore[arg-type]
    c0 = d / "chunks" / "chunk-000000.parquet"
    c1 = d / "chunks" / "chunk-000001.parquet"
    data = bytearray(c0.read_bytes())
    if damage == "flip":
        for i in range(200, 260):  # inside the first data pages, after the magic bytes
            data[i] ^= 0x5A
        c0.write_bytes(bytes(data))
    elif damage == "truncate":
        c0.write_bytes(bytes(data[: len(data) // 2]))
    elif damage == "swap":
        c0.write_bytes(c1.read_bytes())
    else:
        (d / "chunks" / "notes.txt").write_text("hi")
    with pytest.raises(StudyDirError) as info:
        run_study(study, d, workers=0, resume=True)  # type: ignore[arg-type]
    msg = str(info.value)
    assert "corrupted or foreign chunk" in msg and "--resume" in msg
    assert ("notes.txt" if damage == "stranger" else "chunk-000000.parquet") in msg


def test_chunk_of_another_study_is_refused(
    small_scenario: fuzzysmc.Scenario, tmp_path: Path
) -> None:
    a = make_study(small_scenario, runs=8, chunk_size=4, controllers=["smc"])
    b = make_study(small_scenario, runs=8, chunk_size=4, controllers=["smc"], seed=99)
    run_study(a, tmp_path / "a", workers=0)
    run_study(b, tmp_path / "b", workers=0)
    src = tmp_path / "b" / "chunks" / "chunk-000001.parquet"
    (tmp_path / "a" / "chunks" / "chunk-000001.parquet").write_bytes(src.read_bytes())
    with pytest.raises(StudyDirError, match="written by another study"):
        run_study(a, tmp_path / "a", workers=0, resume=True)


def test_read_results_refuses_other_tables(tmp_path: Path) -> None:
    pq.write_table(pa.table({"x": [1, 2]}), tmp_path / "results.parquet")
    with pytest.raises(StudyDirError, match="not a fuzzysmc Monte Carlo results table"):
        read_results(tmp_path)
    with pytest.raises(StudyDirError, match="no results table"):
        read_results(tmp_path / "missing")


def test_open_creates_nothing_on_refusal(study: object, tmp_path: Path) -> None:
    d = tmp_path / "x"
    d.mkdir()
    (d / "a").write_text("")
    with pytest.raises(StudyDirError):
        StudyStore.open(d, study, resume=False)  # type: ignore[arg-type]
    assert sorted(p.name for p in d.iterdir()) == ["a"]
