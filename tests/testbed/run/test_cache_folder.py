"""Issue 28 item 11: calibrations and the ``all`` bank are cached in the one cache folder."""

from __future__ import annotations

from pathlib import Path

import pytest


def test_the_testbed_caches_are_under_it(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    from testbed.run.cache import banks_dir, cache_dir
    from testbed.run.pipeline import calibration_file

    monkeypatch.setenv("FDI_CACHE_DIR", str(tmp_path))
    assert cache_dir() == tmp_path / "calibrations" and banks_dir() == tmp_path / "banks"
    assert calibration_file("k1") == tmp_path / "calibrations" / "calibration-k1.json"


def test_the_all_bank_is_cached_in_banks_and_rebuilt_when_damaged(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str], three_tank
) -> None:
    """``bank: all``'s generator set is cached in the cache folder's ``banks/`` (not in the
    working directory), reused, and rebuilt with a note when the entry is damaged."""
    from testbed.run.cache import all_generators

    monkeypatch.setenv("FDI_CACHE_DIR", str(tmp_path / "cache"))
    monkeypatch.chdir(tmp_path)
    names, gens = all_generators(three_tank)
    (entry,) = (tmp_path / "cache" / "banks").glob("bank-all-*.json")
    assert names and len(names) == len(gens)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["cache"]  # nothing in the working directory
    assert all_generators(three_tank)[0] == names and capsys.readouterr().err == ""
    entry.write_bytes(entry.read_bytes()[:100])  # truncated
    again, _ = all_generators(three_tank)
    err = capsys.readouterr().err
    assert again == names and "bank cache entry" in err and "rebuilding" in err
    assert all_generators(three_tank)[0] == names and capsys.readouterr().err == ""


def test_a_calibration_cache_that_cannot_be_written_costs_only_a_note(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """The cache is an optimisation, like the kernel cache: a calibration that cannot be
    stored (here its folder is a file) is returned with a note, not lost in a traceback."""
    from testbed.run.pipeline import cached

    class Made:
        def to_json(self) -> dict:
            return {"made": True}

    (tmp_path / "afile").write_text("x")
    made = Made()
    got = cached(tmp_path / "afile" / "calibration-k.json", "k", ("r1",), lambda: made, None)  # type: ignore[arg-type,return-value]
    assert got is made
    err = capsys.readouterr().err
    assert "cannot write the calibration cache" in err and "flown again next time" in err
