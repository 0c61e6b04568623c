"""Online FDI in the flight loop equals the batch pipeline, sample for sample."""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from testbed.config import Cusum, load_scenario
from testbed.run.online import fly_online
from testbed.run.pipeline import run_scenario

ROOT = Path(__file__).resolve().parents[3]

pytestmark = pytest.mark.slow


def _scenario(lowpass: float, cusum: bool):
    s = load_scenario(ROOT / "scenarios" / "prop_blade.yaml")
    pol = replace(s.fdi.thresholds, calibration_flights=3, lowpass=lowpass)
    if cusum:
        pol = replace(pol, filter=Cusum(drift=1.0, h=0.3))
    return replace(s, fdi=replace(s.fdi, thresholds=pol))


@pytest.mark.parametrize(("lowpass", "cusum"), [(0.0, False), (1.0, True)], ids=["shipped", "lowpass+cusum"])
def test_online_fdi_in_the_loop_equals_batch(tmp_path: Path, lowpass: float, cusum: bool) -> None:
    scenario = _scenario(lowpass, cusum)
    batch = run_scenario(scenario)
    assert batch.calibration is not None and batch.detection is not None
    online = fly_online(scenario, batch.fdi, batch.calibration, seed=batch.seeds["flight"])
    assert np.array_equal(online.time, batch.log.time)
    live = batch.log.time >= scenario.fdi.thresholds.live_from
    alarms, residuals = online.alarms, online.residuals
    for name in batch.fdi.names:
        assert np.array_equal(alarms[name], batch.alarms[name]), name
        assert np.array_equal(residuals[name][live], batch.residuals[name][live], equal_nan=True), name
    assert online.first_alarm == min(t for d in batch.detection.residuals for t in d.alarm_times[:1])
    assert batch.detection.detected  # the comparison covers alarms, not only silence


def test_a_controller_in_the_loop_reacts_to_the_alarm(tmp_path: Path) -> None:
    scenario = _scenario(0.0, False)
    batch = run_scenario(scenario)
    assert batch.calibration is not None
    seen: list[float] = []

    def climb_on_alarm(sample):
        if sample.new_alarms and not seen:
            seen.append(sample.time)
            return {"altitude": 130.0}
        return None

    run = fly_online(
        scenario, batch.fdi, batch.calibration, seed=batch.seeds["flight"], controller=climb_on_alarm
    )
    assert seen and seen[0] == run.first_alarm
    k = int(np.searchsorted(run.log.time, seen[0]))
    assert run.log["z_cmd"][k] == 100.0 and run.log["z_cmd"][k + 1] == 130.0
