"""A single run with sequential, rate-set detection (``fdi.thresholds.sequential``) on real
JSBSim flights: the paper's 50 % blade damage, its calibration on fault-free flights."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
import yaml

from testbed.config import scenario_from_text
from testbed.errors import TestbedError
from testbed.run.detect.sequential import SequentialCalibration
from testbed.run.pipeline import run_scenario

ROOT = Path(__file__).resolve().parents[3]


def _scenario(**sequential):
    doc = yaml.safe_load((ROOT / "scenarios" / "prop_blade.yaml").read_text())
    th = doc["fdi"]["thresholds"]
    for k in ("false_alarm_budget", "quantile", "margin", "filter"):
        th.pop(k, None)
    th.update(calibration_flights=4, sequential={"false_alarms_per_hour": 1.0, "block": 10.0, **sequential})
    return scenario_from_text(yaml.safe_dump(doc), source="prop_blade_seq.yaml", base=ROOT / "scenarios")


@pytest.fixture(scope="module")
def run(tmp_path_factory):
    return run_scenario(_scenario())


def test_the_calibration_sets_rate_thresholds_with_an_interval(run) -> None:
    sc = run.calibration.sequential
    assert isinstance(sc, SequentialCalibration)
    assert len(sc.thresholds) >= 10 and all(h > 0 and math.isfinite(h) for h in sc.thresholds.values())
    assert set(sc.thresholds) | set(sc.excluded) == set(run.fdi.names)
    lo, hi = sc.rate_interval
    assert 0.0 <= lo <= hi < math.inf
    assert sc.exposure_h == pytest.approx(4 * (40.0 - run.scenario.fdi.thresholds.live_from) / 3600, rel=0.05)
    assert sc.flight_s == pytest.approx(40.0, abs=0.5)
    # four 40 s flights cannot show one false alarm per hour: said, with the figures
    assert any("extrapolated" in w for w in sc.warnings)
    assert sc.length_warning(40.0) is None and "longer than the calibration" in sc.length_warning(120.0)


def test_the_damage_is_detected_by_the_propeller_residuals_at_once(run) -> None:
    det = run.detection
    onset = run.scenario.onset
    assert det.detected and 0.0 <= det.detection_delay < 2.0
    by_name = {d.name: d for d in det.residuals}
    # the force balance over c93/c95 (r_s22_18 and r_c97_18: the same MSO seen from both
    # ends) fires within a second of the 50 % damage, and not before it
    for n in ("r_s22_18", "r_c97_18"):
        d = by_name[n]
        assert d.false_alarms == 0 and d.first_alarm_after_onset is not None
        assert onset <= d.first_alarm_after_onset < onset + 1.0
    # four 40 s calibration flights are a thin calibration: what fires before the onset is
    # counted as a false alarm, never hidden
    assert det.false_alarms == sum(d.false_alarms for d in det.residuals)
    # the outputs are on the log's time base, held between frames
    t = run.log.time
    assert all(len(v) == len(t) and np.isfinite(v).all() for v in run.ratios.values())


def test_a_rate_that_is_not_a_positive_number_is_refused() -> None:
    for bad in (0, -1.0, float("nan"), float("inf"), "often"):
        with pytest.raises(TestbedError, match="false_alarms_per_hour"):
            _scenario(false_alarms_per_hour=bad)


def test_the_sequential_summary_validates_against_the_shipped_schema(run) -> None:
    import json

    import jsonschema

    from testbed.data import schema_path
    from testbed.run import summary

    schema = json.loads(schema_path("run-summary").read_text())
    jsonschema.validate(summary(run), schema)
