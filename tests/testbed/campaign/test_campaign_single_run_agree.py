"""A campaign unit and the single-run pipeline agree on the same flights: the same thresholds,
the same fault sensitivity and estimation levels, the same detection, the same isolation by
fault estimation and the same estimates (one calibration and scoring path; the campaign only
decides where the flights fly)."""

from __future__ import annotations

import json
from dataclasses import replace
from pathlib import Path

import pytest

from testbed.campaign import ExecutorConfig, load_campaign, run_campaign
from testbed.run import RunResult
from testbed.run.calibrate.calibration import calibrate_from, calibration_flight, read_calibration
from testbed.run.calibrate.sensitivity import emulate
from testbed.run.flights import fly_flight
from testbed.run.isolate.estimation import estimation_for_unit
from testbed.run.isolate.isolation import hypotheses
from testbed.run.pipeline import score_flight
from testbed.run.unit import scenario_unit

ROOT = Path(__file__).resolve().parents[3]
SHIPPED = ROOT / "scenarios" / "campaigns" / "mixed_faults_mc.yaml"

pytestmark = pytest.mark.slow


def test_campaign_unit_equals_the_single_run_pipeline_on_the_same_flights(tmp_path: Path) -> None:
    campaign = replace(
        load_campaign(SHIPPED), faulty_runs=4, fault_free_runs=1, calibration_flights=3, fdi_units=1
    )
    result = run_campaign(
        campaign, out=tmp_path / "c", executor=ExecutorConfig(workers=1), progress=False, report=False
    )
    stored = json.loads((result.folder / "calibration.json").read_text())["units"][0]

    # the single-run pipeline, fed the unit's parameter draw and its calibration flights
    unit = campaign.unit(0)
    base = replace(campaign.base, fdi=replace(campaign.base.fdi, parameter_error=unit.parameter_error))
    fdi = scenario_unit(base, seed=unit.parameter_seed)
    flights, logs = [], []
    for j in range(campaign.calibration_flights):
        draw = campaign.calibration_draw(0, j)
        flight, log = calibration_flight(campaign.scenario(draw), fdi, draw.flight_seed, index=j)
        flights.append(flight)
        logs.append(log)
    cal = calibrate_from(flights, base.fdi.thresholds, key=stored["key"])
    sens = emulate(fdi, logs[0], cal, base.fdi.thresholds)
    est = estimation_for_unit(
        campaign.scenario(campaign.calibration_draw(0, 0)), fdi, logs[0], replace(cal, sensitivity=sens),
        flights[0].flight_seed,
    )  # fmt: skip
    assert est.reference_flights == ("motor", "propeller")  # flown in the truth model
    cal = replace(cal, sensitivity=sens, estimation=est)
    hyps = hypotheses(fdi.model, fdi.declared)

    from_campaign = read_calibration(stored)
    assert cal.seeds == from_campaign.seeds
    assert cal.table() == from_campaign.table()  # thresholds, bit for bit
    assert cal.in_sample_alarms == from_campaign.in_sample_alarms
    assert sens == from_campaign.sensitivity
    assert est == from_campaign.estimation  # noise levels and margin level

    scored = 0
    for row in result.rows:
        draw = campaign.draw(row.group, row.index)
        scenario = campaign.scenario(draw)
        single = RunResult(
            name=scenario.name, fdi=fdi, calibration=cal, policy=scenario.fdi.thresholds, scenario=scenario,
            hypotheses=hyps,
        )  # fmt: skip
        single.flight = fly_flight(scenario, fdi, draw.flight_seed)
        score_flight(single)
        assert single.detection is not None and single.isolation is not None
        assert single.detection.detection_time == row.detection_time_s, row.run_id
        assert single.detection.false_alarms == row.false_alarms, row.run_id
        assert single.isolation.candidates == row.candidates, row.run_id
        assert single.isolation.rule == row.isolation_rule, row.run_id
        best = single.estimation.to_json()["best"] if single.estimation is not None else None
        assert (best or {}).get("value") == row.estimate, row.run_id  # the same fault estimate
        assert (best or {}).get("hypothesis") == row.estimate_hypothesis, row.run_id
        scored += single.isolation.rule != ""
    assert scored >= 3  # most runs alarm, so the isolation comparison is not vacuous
