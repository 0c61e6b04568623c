"""``testbed identify``: a scenario's FDI unit identified on flight logs written by ``testbed fly``."""

from __future__ import annotations

import json
from pathlib import Path

import pandas as pd
import pytest
import yaml

from testbed.cli import main

ROOT = Path(__file__).resolve().parents[2]


@pytest.fixture(scope="module")
def flown(tmp_path_factory):
    """A fault-free 40 s prop_blade flight and its scenario (one fit flight, two iterations)."""
    d = tmp_path_factory.mktemp("identify")
    doc = yaml.safe_load((ROOT / "scenarios" / "prop_blade.yaml").read_text())
    doc["faults"] = []
    doc["fdi"]["identify"] = {"fit_flights": 1, "iterations": 2, "decimate": 20}
    scen = d / "cruise.yaml"
    scen.write_text(yaml.safe_dump(doc))
    assert main(["fly", str(scen), "--out", str(d / "f1"), "--seed", "1"]) == 0
    return scen, d / "f1" / "flight.parquet"


def test_identify_reports_informed_parameters_and_keeps_the_rest_at_their_prior(
    flown, tmp_path, capsys
) -> None:
    scen, log = flown
    out = tmp_path / "id.json"
    assert main(["identify", str(scen), str(log), "--out", str(out), "--json"]) == 0
    printed = json.loads(capsys.readouterr().out)
    stored = json.loads(out.read_text())
    assert printed == stored and stored["cost_after"] <= stored["cost_before"]
    params = stored["parameters"]
    assert len(params) > 30
    informed = {n: p for n, p in params.items() if p["informed"]}
    kept = {n: p for n, p in params.items() if not p["informed"]}
    assert informed and kept
    for p in kept.values():  # not fitted to noise: exactly the prior, with the prior's spread
        assert p["estimate"] == p["prior"] and p["std"] == pytest.approx(p["prior_std"])
    for p in informed.values():  # informed: the data shrink the uncertainty below half the prior's
        assert p["std"] < 0.5 * p["prior_std"]


def test_a_log_without_a_bound_channel_is_exit_2(flown, tmp_path, capsys) -> None:
    scen, log = flown
    df = pd.read_parquet(log).drop(columns=["I_mot_m"])
    bad = tmp_path / "no_current.parquet"
    df.to_parquet(bad)
    assert main(["identify", str(scen), str(bad)]) == 2
    err = capsys.readouterr().err
    assert "no_current.parquet: no column 'I_mot_m'" in err and "Traceback" not in err
    assert len(err.strip().splitlines()) == 1


@pytest.mark.parametrize(
    ("text", "message"),
    [("a,b\n1,2\n", "no time column"), ("t,I_mot_m\n1,2\n0,3\n", "increasing times"), ("\x00\x01", "")],
)
def test_unreadable_logs_are_exit_2(flown, tmp_path, capsys, text, message) -> None:
    scen, _ = flown
    bad = tmp_path / "bad.csv"
    bad.write_text(text)
    assert main(["identify", str(scen), str(bad)]) == 2
    err = capsys.readouterr().err
    assert message in err and "bad.csv" in err and "Traceback" not in err


def test_a_scenario_without_a_prior_is_exit_2(flown, tmp_path, capsys) -> None:
    scen, log = flown
    doc = yaml.safe_load(scen.read_text())
    doc["fdi"]["parameter_error"] = 0.0
    exact = tmp_path / "exact.yaml"
    exact.write_text(yaml.safe_dump(doc))
    assert main(["identify", str(exact), str(log)]) == 2
    assert "no prior uncertainty" in capsys.readouterr().err
