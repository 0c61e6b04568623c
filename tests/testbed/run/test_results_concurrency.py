"""Issue 17, finding 4: two runs into one results folder both keep their results.

Two ``testbed run ... --seed 11 --out X`` finishing in the same second used to share a run
id: the second died with ``OSError: Directory not empty`` in ``os.replace`` and its finished
run was deleted. Here two real ``testbed run`` processes race on purpose: their clocks are
pinned to the same second (the run id's timestamp) and they meet at a barrier just before
renaming their finished folder into place, the worst case of two runs finishing together.
"""

from __future__ import annotations

import json
import subprocess
import sys
import threading
from pathlib import Path

import pytest

from testbed.run.results import claim

pytestmark = pytest.mark.slow

SCENARIO = """name: race
seed: 3
flight: {duration: 25.0}
faults:
  - {kind: propeller_damage, target: propeller, start: 20.0, magnitude: 0.5}
fdi:
  thresholds: {calibration_flights: 2}
"""

#: ``testbed run`` with the run-id clock pinned and a two-process barrier before the first
#: directory rename (the run folder moving into place).
RACER = """
import os, sys, time
from pathlib import Path

barrier, argv = Path(sys.argv[1]), sys.argv[2:]
strftime = time.strftime
time.strftime = lambda fmt, *a: "20250101-000000" if fmt == "%Y%m%d-%H%M%S" else strftime(fmt, *a)
replace, waited = os.replace, []

def racing_replace(src, dst, *a, **k):
    if not waited and os.path.isdir(src) and str(src).endswith(".tmp"):
        waited.append(1)
        (barrier / str(os.getpid())).touch()
        t0 = time.monotonic()
        while len(list(barrier.iterdir())) < 2 and time.monotonic() - t0 < 120:
            time.sleep(0.005)
    return replace(src, dst, *a, **k)

os.replace = racing_replace
from testbed.cli import main
sys.exit(main(argv))
"""


def test_two_concurrent_runs_into_one_folder_keep_both_results(tmp_path: Path) -> None:
    scenario = tmp_path / "race.yaml"
    scenario.write_text(SCENARIO, encoding="utf-8")
    racer = tmp_path / "racer.py"
    racer.write_text(RACER, encoding="utf-8")
    barrier = tmp_path / "barrier"
    barrier.mkdir()
    out = tmp_path / "X"
    cmd = [sys.executable, str(racer), str(barrier), "run", str(scenario), "--seed", "11", "--out", str(out)]
    procs = [
        subprocess.Popen([*cmd, "--quiet", "--no-plot"], stdout=subprocess.PIPE, stderr=subprocess.PIPE)
        for _ in range(2)
    ]
    outputs = [p.communicate(timeout=300) for p in procs]
    for p, (_, e) in zip(procs, outputs, strict=True):
        assert p.returncode in (0, 1), e.decode()  # 1: the verdict, not a crash
        assert b"Traceback" not in e, e.decode()
    assert len(list(barrier.iterdir())) == 2  # both reached the rename: the race happened
    folders = sorted(p.name for p in (out / "race").iterdir() if p.name != "latest")
    assert folders == ["20250101-000000-seed11", "20250101-000000-seed11-2"]
    said = sorted(
        Path(line.split(": ", 1)[1]).name
        for o, _ in outputs
        for line in o.decode().splitlines()
        if line.startswith("results: ")
    )
    assert said == folders
    summaries = [json.loads((out / "race" / f / "summary.json").read_text()) for f in folders]
    assert summaries[0] == summaries[1] and summaries[0]["seed"] == 11  # same seed, same run
    for f in folders:
        assert (out / "race" / f / "timeseries.parquet").is_file()
    assert (out / "race" / "latest").resolve().name in folders


def test_claim_gives_each_of_many_claimants_its_own_folder(tmp_path: Path) -> None:
    got: list[Path] = []
    start = threading.Barrier(16)

    def worker() -> None:
        start.wait()
        got.append(claim(tmp_path, "20250101-000000-seed11"))

    threads = [threading.Thread(target=worker) for _ in range(16)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    names = sorted(p.name for p in got)
    assert len(set(names)) == 16
    assert set(names) == {"20250101-000000-seed11"} | {f"20250101-000000-seed11-{k}" for k in range(2, 17)}
