"""``testbed campaign --scheduler local``: the CLI's Dask path gives the process pool's rows."""

from __future__ import annotations

import json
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


def test_scheduler_local_matches_the_process_pool(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    pytest.importorskip("distributed")
    a, b = tmp_path / "dask", tmp_path / "pool"
    assert main(["campaign", str(SHIPPED), "--out", str(a), "--scheduler", "local", *SMALL]) == 0
    capsys.readouterr()
    loud = [x for x in SMALL if x != "--quiet"]
    assert main(["campaign", "prop_blade_mc", "--out", str(b), "--workers", "2", *loud]) == 0  # by name
    log = capsys.readouterr().err  # not a terminal: plain progress lines, no bar redraws
    assert "\r" not in log and "calibration: 2/2 (100%)" in log and "prop_blade_mc: 3/3 (100%)" in log
    assert main(["campaign", str(SHIPPED), "--out", str(b), "--json", *SMALL]) == 0  # resumes: all stored
    out = json.loads(capsys.readouterr().out)
    assert out["folder"] == str(b) and out["summary"]["runs"]["stored"] == 3
    assert main(["compare", str(a), str(b), "--json"]) == 0
    cmp = json.loads(capsys.readouterr().out)
    assert len(cmp["campaigns"]) == 2 and cmp["stamp"]["root_seeds"] == [out["summary"]["root_seed"]]
    assert all(len(r["values"]) == 2 and r["values"][0] == r["values"][1] for r in cmp["rows"])
    ra, rb = _rows(a), _rows(b)
    assert len(ra) == 3
    pd.testing.assert_frame_equal(ra, rb)
    # and `testbed compare` puts the two side by side: identical rows, identical columns
    md = tmp_path / "cmp.md"
    assert main(["compare", str(a), str(b), "--out", str(md)]) == 0
    table = md.read_text()
    lines = [ln for ln in table.splitlines() if ln.startswith("| ") and not ln.startswith("| **")]
    assert "prop_blade_mc (" in lines[0] and str(a) in lines[0] and str(b) in lines[0]
    body = [ln.split(" | ") for ln in lines[1:]]
    assert body and all(cols[1] == cols[2].rstrip(" |") for cols in body)
    summary = json.loads((a / "summary.json").read_text())
    fam = summary["detection"][0]
    want = f"{fam['k']}/{fam['n']}: {fam['p']:.2f}"
    assert any(ln.startswith("| P_D, all magnitudes | " + want) for ln in lines)


def test_compare_needs_campaign_folders(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["compare", str(tmp_path), str(tmp_path)]) == 2
    err = capsys.readouterr().err
    assert "no summary.json" in err and "testbed report" in err and "Traceback" not in err
