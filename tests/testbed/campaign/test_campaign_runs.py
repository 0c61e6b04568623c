"""One run in-process: a diverging flight and a failing evaluation become rows with their
reason; a scored run agrees with the pipeline's own detection at multiplier 1."""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from testbed.campaign import campaign_from_text
from testbed.campaign.calibration import calibration_flight, pooled_calibration
from testbed.campaign.rows import run_one
from testbed.campaign.setup import worker_setup
from testbed.run import run_scenario
from testbed.run.calibrate.calibration import Calibration
from testbed.run.flights import simulated
from testbed.run.unit import scenario_unit

SCENARIOS = Path(__file__).resolve().parents[3] / "scenarios"
CAMPAIGN = """\
name: runs
base: prop_blade.yaml
root_seed: 9
runs: {faulty: 2, fault_free: 1}
calibration: {flights: 3}
faults:
  - kind: propeller_damage
    magnitude: 0.4
    onset: 25.0
  - kind: surface_stuck
    target: elevator
    magnitude: 0.3
    onset: 20.0
    weight: 0.000001
"""


@pytest.fixture(scope="module")
def campaign():
    return campaign_from_text(CAMPAIGN, source="runs.yaml", base_dir=SCENARIOS)


@pytest.fixture(scope="module")
def calibration(campaign) -> Calibration:
    flights = [calibration_flight(campaign, 0, j) for j in range(campaign.calibration_flights)]
    return pooled_calibration(campaign, flights, key="k")


def test_a_scored_run(campaign, calibration: Calibration) -> None:
    out = run_one(campaign, (calibration,), "faulty", 0)
    r = out.row
    assert r.status == "ok" and r.family == "propeller_damage:propeller" and r.magnitude == 0.4
    assert r.flown_s == pytest.approx(40.0)
    assert r.exposure_s == pytest.approx(25.0 - campaign.base.fdi.thresholds.live_from)
    # 40 % blade damage is detected (every such run of the shipped campaigns is) within 2 s,
    # and isolation names hypotheses of the unit; which ones depends on the unit's parameter
    # draw (this one, calibrated on 3 flights, prefers a pitot bias), which campaigns measure
    assert r.detected is True and 25.0 <= r.detection_time_s < 27.0
    declared = scenario_unit(campaign.base, seed=0).declared
    hypotheses = {f"sensor:{c}" for c in declared.sensors} | set(declared.components)
    assert r.candidates and set(r.candidates) <= hypotheses, r.candidates
    # multiplier 1 reproduces the pipeline's false-alarm and detection verdicts
    assert (r.critical_pre > 1.0) == (r.false_alarms > 0)
    assert r.critical_post > 1.0
    assert set(r.critical_pre_residuals) == set(r.critical_post_residuals) == set(calibration.residuals)
    assert r.critical_pre == max(r.critical_pre_residuals.values())
    assert {"flight", "scoring", "total"} <= set(out.timing)
    assert run_one(campaign, (calibration,), "faulty", 0).row == r  # deterministic


def test_a_diverging_run_is_a_row_with_its_reason(campaign, calibration: Calibration) -> None:
    stuck = replace(campaign, faults=campaign.faults[1:])
    r = run_one(stuck, (calibration,), "faulty", 0).row
    assert r.status == "diverged" and r.family == "surface_stuck:elevator"
    assert "loss of control" in r.reason and r.flown_s < 40.0
    assert r.detected is None and r.critical_pre is None


def test_a_failing_evaluation_is_a_row_with_its_reason(campaign, calibration: Calibration) -> None:
    broken = replace(calibration, residuals=dict(list(calibration.residuals.items())[:3]))
    r = run_one(campaign, (broken,), "fault_free", 0).row
    assert r.status == "error" and r.reason.startswith("KeyError: ")
    assert r.group == "fault_free" and r.flight_seed == campaign.draw("fault_free", 0).flight_seed


def test_the_worker_setup_scores_like_run_scenario(campaign, tmp_path: Path) -> None:
    """The campaign's bank (built once per worker, parameters per FDI unit) gives the same
    residuals and verdicts as the pipeline's own run of the base scenario."""
    sc = campaign.base.with_seed(3)
    ref = run_scenario(sc)
    fdi = worker_setup(campaign).fdi_for(sc, ref.seeds["parameters"])
    assert fdi.parameters == ref.fdi.parameters
    assert ref.log is not None
    got = fdi.evaluate(simulated(ref.log, fdi)).residuals
    want = ref.fdi.evaluate(simulated(ref.log, ref.fdi)).residuals
    assert all(np.array_equal(got[n], want[n], equal_nan=True) for n in fdi.names)
