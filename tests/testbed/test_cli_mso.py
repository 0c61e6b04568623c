"""``testbed mso``: streamed, smallest-first MSO enumeration that resumes after interruption."""

from __future__ import annotations

import json
import signal
import subprocess
import sys
import time
from pathlib import Path

from fdi.model import dump_neutral_model
from fdi.mso import mso_sets
from fdi.testing.synthetic import chain_model

ROOT = Path(__file__).resolve().parents[2]


def cli(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run(
        [sys.executable, "-m", "testbed.cli", *args], capture_output=True, text=True, cwd=ROOT
    )


def read(path: Path) -> list[frozenset[str]]:
    return [frozenset(json.loads(line)["mso"]) for line in path.read_text().splitlines()]


def test_resume_after_sigkill_equals_uninterrupted(tmp_path: Path) -> None:
    model = chain_model(24, 6)  # 21 MSOs
    src = tmp_path / "chain.json"
    dump_neutral_model(model, src)
    out = tmp_path / "msos.jsonl"
    proc = subprocess.Popen(
        [sys.executable, "-m", "testbed.cli", "mso", str(src), "--out", str(out)], cwd=ROOT
    )
    # Where the kill lands depends on the machine's speed (a fast one may finish first); the
    # resumed file must not, so any count of written sets is accepted here.
    while proc.poll() is None and (not out.exists() or len(out.read_text().splitlines()) < 5):
        time.sleep(0.05)
    proc.send_signal(signal.SIGKILL)
    proc.wait()
    with out.open("a") as f:
        f.write('{"mso": ["c1", "c')  # a torn line, as a kill mid-write leaves it
    partial = len(read_lines := out.read_text().splitlines()) - 1
    assert 5 <= partial <= 21, read_lines[-1]
    assert cli("mso", str(src), "--out", str(out)).returncode == 0
    got = read(out)
    assert len(got) == len(set(got)) == 21  # none lost, none twice
    assert set(got) == set(mso_sets(model))
    sizes = [len(s) for s in got]
    assert sizes == sorted(sizes)  # smallest first, across the interruption


def test_limit_and_max_size(tmp_path: Path) -> None:
    out = tmp_path / "tt.jsonl"
    ex = ROOT / "fdi" / "models" / "examples" / "three_tank.yaml"
    assert cli("mso", str(ex), "--out", str(out), "--max-size", "10").returncode == 0
    assert all(len(s) <= 10 for s in read(out)) and len(read(out)) == 3
