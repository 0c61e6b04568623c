"""A second, user-written model (fdi/models/propulsion_airdata.yaml, its own names and binding
file) runs end to end through ``testbed run`` and a campaign: the proof that the testbed knows no
model by heart."""

from __future__ import annotations

import json
from dataclasses import replace
from pathlib import Path

import pytest

from fdi.model import load_model
from testbed.campaign import ExecutorConfig, load_campaign, run_campaign
from testbed.cli import main
from testbed.config import load_binding, load_scenario

ROOT = Path(__file__).resolve().parents[3]
MODEL = ROOT / "fdi" / "models" / "propulsion_airdata.yaml"

pytestmark = pytest.mark.slow


def test_the_second_model_has_its_own_names_and_binding() -> None:
    m = load_model(MODEL)
    uav = load_model(ROOT / "fdi" / "models" / "fixed_wing_uav.yaml")
    assert not set(m.equation_names) & set(uav.equation_names)
    b = load_binding(m, MODEL)
    assert set(b.signals) == set(m.knowns) and not set(b.signals) & set(b.channels.values())
    assert b.components["propeller"].equations == ("cp_polynomial",)


def test_its_scenario_runs_end_to_end(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    rc = main(["run", str(ROOT / "scenarios" / "propulsion_blade.yaml"), "--out", str(tmp_path), "--no-plot"])
    summary = tmp_path / "propulsion_blade" / "latest" / "summary.json"
    s = json.loads(summary.read_text())
    # the exit code is the verdict's; whether isolation names the propeller alone depends on
    # the unit's parameter draw (this unit also fits a current-sensor bias), which campaigns
    # measure over many draws
    assert rc == (0 if s["verdict"]["pass"] else 1)
    assert s["detected"] and s["false_alarms"] == 0 and 0 <= s["detection_delay_s"] < 5.0
    assert "propeller" in s["isolation"]["hypotheses"]
    assert s["highlight"] == {"residual": "r_y_rpm_16", "label": "propeller power balance"}
    assert all(set(r["sensitive_to"]) <= set(load_model(MODEL).faults) for r in s["residuals"])
    assert load_scenario(ROOT / "scenarios" / "propulsion_blade.yaml").model == MODEL


def test_its_campaign_runs_at_a_reduced_count(tmp_path: Path) -> None:
    c = replace(
        load_campaign(ROOT / "scenarios" / "campaigns" / "propulsion_mc.yaml"),
        faulty_runs=4,
        fault_free_runs=2,
        calibration_flights=3,
        fdi_units=1,
    )
    result = run_campaign(
        c, out=tmp_path / "c", executor=ExecutorConfig(workers=2), progress=False, report=False
    )
    assert [r.status for r in result.rows] == ["ok"] * 6, [r.reason for r in result.rows]
    faulty = [r for r in result.rows if r.faulty]
    assert {r.family for r in faulty} <= {
        "propeller_damage:propeller",
        "motor_resistance:motor",
        "sensor_bias:I_mot_m",
    }
    # every fault of these four (blade damage of 39-45 %, current-sensor biases of 2.6-2.9 A)
    # is detected within a second, without a false alarm, with the injected component among
    # the candidates; the two fault-free runs stay silent (issue 28: the old check was any())
    for r in faulty:
        assert r.detected is True and r.detection_delay_s < 1.0 and r.false_alarms == 0, r.run_id
        component = r.family.split(":")[1]
        want = "propeller" if component == "propeller" else f"sensor:{component}"
        assert want in r.candidates, (r.run_id, r.candidates)
    assert all(r.false_alarms == 0 for r in result.rows if not r.faulty)
    assert result.summary["detection"], result.summary
