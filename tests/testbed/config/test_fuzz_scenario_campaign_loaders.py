"""Fuzzing the scenario and campaign loaders (issue 17): a few thousand malformed documents,
each ends in a valid scenario/campaign or in the project's own error (a TestbedError), never
another exception, a hang past a bound or a written file; through the CLI (``testbed run``,
``testbed campaign``), exit 2 with one line and no traceback.

Deterministic: ``derandomize=True`` draws the same documents on every run. The strategies
and the hang guard are shared with the model loader's fuzz test (:mod:`tests.strategies`).
"""

from __future__ import annotations

import json
from pathlib import Path

import pytest
import yaml
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from fdi.errors import TestbedError
from testbed.cli import main
from testbed.config import Scenario, campaign_from_text, scenario_from_text
from testbed.config.campaign import Campaign
from tests.strategies import mutated_documents, watchdog, yaml_texts

#: A valid scenario using every section.
SCENARIO = {
    "name": "fuzz",
    "description": "every section",
    "seed": 7,
    "aircraft": "skywalker2013",
    "model": "fixed_wing_uav",
    "flight": {
        "duration": 40.0,
        "dt": 0.005,
        "log_rate": 100.0,
        "warmup": 20.0,
        "initial": {"altitude": 100.0, "airspeed": 15.0, "heading": 0.0},
        "wind": {"north": 1.0, "east": 0.5, "down": 0.0},
        "turbulence": "none",
        "mission": {"commands": [{"time": 12.0, "heading": 0.35}, {"time": 20.0, "altitude": 110.0}]},
    },
    "sensors": {"gps": {"rate": 10, "noise": {"north": 0.5, "east": 0.5}}, "accelerometer": {"noise": 0.05}},
    "faults": [
        {"kind": "propeller_damage", "target": "propeller", "start": 31.5, "magnitude": 0.5},
        {"kind": "sensor_bias", "target": "I_mot_m", "start": 25.0, "magnitude": 1.0},
    ],
    "fdi": {
        "parameter_error": 0.1,
        "bank": ["r_s22_18"],
        "integrator": "rk4",
        "binding": {"V_a": "V_a"},
        "thresholds": {
            "false_alarm_budget": 0.01,
            "calibration_flights": 4,
            "quantile": "empirical",
            "margin": 1.5,
            "settling": 5.0,
            "filter": {"kind": "cusum", "drift": 1.0, "h": 0.3},
        },
    },
}
#: A valid campaign using every section (its base is SCENARIO, written as base.yaml).
CAMPAIGN = {
    "name": "fuzz_mc",
    "description": "every section",
    "base": "base.yaml",
    "root_seed": 20240617,
    "runs": {"faulty": 10, "fault_free": 4},
    "calibration": {"fdi_units": 2, "flights": 4},
    "thresholds": {"margin": 2.0},
    "faults": [
        {
            "kind": "propeller_damage",
            "target": "propeller",
            "magnitude": [0.1, 0.3],
            "onset": {"uniform": [20.0, 32.0]},
            "profile": "step",
        }
    ],
    "dispersions": {
        "wind": {"speed": {"uniform": [0.0, 3.0]}, "direction": {"uniform": [0.0, 6.283185]}},
        "turbulence": {"level": "light", "wind_speed_20ft": {"uniform": [0.0, 2.0]}},
        "parameter_error": 0.1,
        "sensors": {"bias_scale": {"uniform": [0.5, 1.5]}, "noise_scale": 1.0},
    },
    "statistics": {"confidence": 0.95, "multipliers": {"from": 0.5, "to": 5.0, "count": 8}},
    "executor": {"kind": "process", "workers": 1},
}
FUZZ = settings(
    derandomize=True,
    database=None,
    deadline=None,
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture],
)


@pytest.fixture(scope="module")
def folder(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """A folder holding only the campaigns' base scenario."""
    d = tmp_path_factory.mktemp("fuzz")
    (d / "base.yaml").write_text(yaml.safe_dump(SCENARIO, sort_keys=False), encoding="utf-8")
    return d


def _scenario(text: str, folder: Path) -> None:
    try:
        s = scenario_from_text(text, source="fuzz.yaml", base=folder)
    except TestbedError as exc:
        assert str(exc) and "\n" not in str(exc).strip(), str(exc)
        return
    assert isinstance(s, Scenario)


def _campaign(text: str, folder: Path) -> None:
    try:
        c = campaign_from_text(text, source="fuzz_mc.yaml", base_dir=folder)
    except TestbedError as exc:
        assert str(exc) and "\n" not in str(exc).strip(), str(exc)
        return
    assert isinstance(c, Campaign)
    c.draw("fault_free", 0)  # a valid campaign draws its runs


def test_the_base_documents_are_valid(folder: Path) -> None:
    s = scenario_from_text(yaml.safe_dump(SCENARIO), source="fuzz.yaml", base=folder)
    assert s.name == "fuzz" and len(s.faults) == 2 and s.fdi.binding == (("V_a", "V_a"),)
    c = campaign_from_text(yaml.safe_dump(CAMPAIGN), source="fuzz_mc.yaml", base_dir=folder)
    assert c.fdi_units == 2 and c.base.name == "fuzz" and c.base.fdi.thresholds.margin == 2.0


@settings(FUZZ, max_examples=900)
@given(text=mutated_documents(SCENARIO))
def test_mutated_scenarios(folder: Path, text: str) -> None:
    with watchdog(60):
        _scenario(text, folder)
    assert [p.name for p in folder.iterdir()] == ["base.yaml"]


@settings(FUZZ, max_examples=600)
@given(text=yaml_texts())
def test_raw_scenario_text(folder: Path, text: str) -> None:
    with watchdog(60):
        _scenario(text, folder)


@settings(FUZZ, max_examples=400)
@given(text=mutated_documents(CAMPAIGN))
def test_mutated_campaigns(folder: Path, text: str) -> None:
    with watchdog(60):
        _campaign(text, folder)
    assert [p.name for p in folder.iterdir()] == ["base.yaml"]


@settings(FUZZ, max_examples=400)
@given(text=yaml_texts())
def test_raw_campaign_text(folder: Path, text: str) -> None:
    with watchdog(60):
        _campaign(text, folder)


class Started(Exception):
    """The input was valid: the command went on to its work (stopped here)."""


def _cli(argv: list[str], d: Path, capsys: pytest.CaptureFixture[str], command: str) -> None:
    before = sorted(p.name for p in d.iterdir())
    with watchdog(120):
        try:
            code = main(argv)
        except Started:
            code = None
    err = capsys.readouterr().err
    assert "Traceback" not in err
    if code is not None:
        assert code == 2, err
        assert err.startswith(f"testbed {command}: error: ") and err.count("\n") == 1, err
    assert sorted(p.name for p in d.iterdir()) == before  # nothing written


@pytest.fixture
def stop_at_work(monkeypatch: pytest.MonkeyPatch) -> None:
    """Valid input reaches the expensive part: stop there (the loaders are under test)."""
    import testbed.campaign
    import testbed.run

    def started(*args: object, **kwargs: object) -> None:
        raise Started

    monkeypatch.setattr(testbed.run, "run_scenario", started)
    monkeypatch.setattr(testbed.campaign, "run_campaign", started)


@settings(FUZZ, max_examples=40)
@given(text=st.one_of(mutated_documents(SCENARIO), yaml_texts()))
def test_cli_run_answers_exit_2_in_one_line(
    tmp_path_factory: pytest.TempPathFactory,
    capsys: pytest.CaptureFixture[str],
    stop_at_work: None,
    text: str,
) -> None:
    d = tmp_path_factory.mktemp("cli")
    path = d / "s.yaml"
    path.write_text(text, encoding="utf-8", errors="surrogatepass")
    _cli(["run", str(path), "--out", str(d / "results"), "--quiet"], d, capsys, "run")


@settings(FUZZ, max_examples=40)
@given(text=st.one_of(mutated_documents(CAMPAIGN), yaml_texts()))
def test_cli_campaign_answers_exit_2_in_one_line(
    tmp_path_factory: pytest.TempPathFactory,
    capsys: pytest.CaptureFixture[str],
    stop_at_work: None,
    text: str,
) -> None:
    d = tmp_path_factory.mktemp("cli")
    (d / "base.yaml").write_text(json.dumps(SCENARIO), encoding="utf-8")
    path = d / "c.yaml"
    path.write_text(text, encoding="utf-8", errors="surrogatepass")
    _cli(["campaign", str(path), "--out", str(d / "folder"), "--quiet"], d, capsys, "campaign")
