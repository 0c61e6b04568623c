"""``testbed run`` shows an ETA during calibration: mean time per flight so far, times the
flights left (on a fake clock, so the test does not depend on the machine's speed)."""

from __future__ import annotations

import pytest

from testbed.run import pipeline


def test_each_calibration_flight_line_ends_with_the_time_left(monkeypatch: pytest.MonkeyPatch) -> None:
    clock = [100.0, 112.0, 120.0, 136.0, 148.0]  # created, then after flights 1-4
    monkeypatch.setattr(pipeline.time, "perf_counter", lambda: clock.pop(0) if len(clock) > 1 else clock[0])
    lines: list[str] = []
    report = pipeline.with_eta(lines.append, 4)
    assert report is not None
    report("calibration: 4 fault-free flights (key abc)")  # other lines pass unchanged
    for i in range(1, 5):
        report(f"calibration flight {i}/4 (seed {i}): 40 s flown and evaluated in 1.00 s")
    assert lines[0] == "calibration: 4 fault-free flights (key abc)"
    etas = [line.rsplit("; ", 1)[-1] for line in lines[1:4]]
    assert etas == ["ETA 36 s", "ETA 20 s", "ETA 12 s"]  # 12 s x 3, 10 s x 2, 12 s x 1
    assert "ETA" not in lines[4]  # the last flight: nothing left
    assert pipeline.with_eta(None, 4) is None
