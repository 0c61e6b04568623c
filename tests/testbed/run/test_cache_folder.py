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
