"""``testbed campaign --scheduler local``: the CLI's Dask path gives the process pool's rows."""

from __future__ import annotations

from pathlib import Path

import pandas as pd
import pytest

from testbed.cli import main

ROOT = Path(__file__).resolve().parents[3]
SHIPPED = ROOT / "scenarios" / "campaigns" / "prop_blade_mc.yaml"
SMALL = ["--runs", "2", "--fault-free", "1", "--calibration-flights", "2", "--fdi-units", "1", "--quiet"]
VOLATILE = {"seconds", "wall_s", "timing", "worker"}


def _rows(folder: Path) -> pd.DataFrame:
    df = pd.read_parquet(folder / "rows.parquet")
    keep = [c for c in df.columns if not any(v in c for v in VOLATILE)]
    return df[keep].sort_values("run_id").reset_index(drop=True)


def test_scheduler_local_matches_the_process_pool(tmp_path: Path) -> None:
    pytest.importorskip("distributed")
    a, b = tmp_path / "dask", tmp_path / "pool"
    assert main(["campaign", str(SHIPPED), "--out", str(a), "--scheduler", "local", *SMALL]) == 0
    assert main(["campaign", str(SHIPPED), "--out", str(b), "--workers", "2", *SMALL]) == 0
    ra, rb = _rows(a), _rows(b)
    assert len(ra) == 3
    pd.testing.assert_frame_equal(ra, rb)
