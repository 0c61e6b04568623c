"""``testbed analyze MODEL --sensor-placement [--candidates FILE] [--json]``."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

from testbed.cli import main

ROOT = Path(__file__).resolve().parents[2]

#: The electromagnet of tests/fdi/test_placement.py: structurally a load cell (F) suffices to
#: detect every fault, but only a current shunt and the load cell give valid generators.
MAGNET = """
name: electromagnet
parameters:
  values: {R: 2.0, k: 0.8}
variables:
  unknown:
    - {name: I, unit: A, range: [-5, 5]}
    - {name: P, unit: W, range: [0, 60]}
    - {name: F, unit: N, range: [0, 25]}
  measured: [P_m]
  parameter: [R, k]
equations:
  - {id: e1, eq: "P_m = P", fault: true}
  - {id: e2, eq: "P = R*I**2", fault: true}
  - {id: e3, eq: "F = k*I**2", fault: true}
sensor_candidates:
  I: {cost: 2, note: current shunt}
  F: {cost: 1, note: load cell}
  P: 3
"""


@pytest.fixture
def magnet(tmp_path: Path) -> Path:
    p = tmp_path / "electromagnet.yaml"
    p.write_text(MAGNET, encoding="utf-8")
    return p


def run_cli(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run(
        [sys.executable, "-m", "testbed.cli", *args], capture_output=True, text=True, cwd=ROOT
    )


def test_text_report_lists_sets_cost_and_gain(magnet: Path) -> None:
    out = run_cli("analyze", str(magnet), "--sensor-placement")
    assert out.returncode == 0, out.stderr
    text = out.stdout
    assert "3 candidate locations" in text and "sensor_candidates" in text
    assert "{F} cost 1: detectable mixed 3/3, int 3/3" in text
    assert "valid residual generators for 0 of 3 requirements; none for e1, e2, e3" in text
    assert "{F, I} cost 3" in text and "I (current shunt), cost 2, alone: pairs mixed +2, int +2" in text
    assert "realizable placement differs from mixed placement" in text
    assert "{F, I, P} cost 6" in text


def test_json_carries_the_same(magnet: Path, capsys) -> None:
    assert main(["analyze", str(magnet), "--sensor-placement", "--json", "--causality", "int"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert [c["variable"] for c in data["candidates"]] == ["I", "F", "P"]
    det = data["detectability"]
    assert [s["sensors"] for s in det["int"]["sets"]] == [["F"]]
    assert det["int"]["sets"][0]["cost"] == 1.0 and det["int"]["sets"][0]["realizable"] is False
    assert [s["sensors"] for s in det["realizable"]["sets"]] == [["F", "I"]]
    real = det["realizable"]["sets"][0]
    assert real["isolable_pairs_gained"] == {"mixed": 4, "int": 4}
    assert {g["sensor"]: g["isolable_pairs_gained"]["int"] for g in real["per_sensor"]} == {"F": 0, "I": 2}
    assert det["comparison"]["differs"] is True
    assert det["comparison"]["structural_sets_without_valid_generator"] == [["F"]]
    iso = data["isolability"]
    assert [s["sensors"] for s in iso["realizable"]["sets"]] == [["F", "I", "P"]]
    assert iso["comparison"]["differs"] is False and iso["int"]["complete"] is True


def test_candidates_file_overrides_the_model_section(magnet: Path, tmp_path: Path, capsys) -> None:
    c = tmp_path / "spare.yaml"
    c.write_text("sensor_candidates:\n  I: 1\n", encoding="utf-8")
    assert main(["analyze", str(magnet), "--sensor-placement", "--candidates", str(c), "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    det = data["detectability"]
    assert data["candidates_source"] == str(c)
    assert [s["sensors"] for s in det["mixed"]["sets"]] == [["I"]]
    assert [r["fault"] for r in det["mixed"]["unreachable"]] == ["e3"]


@pytest.mark.parametrize(
    ("candidates", "message"),
    [
        ("  P_m: 1", "sensor_candidates.P_m: sensor candidate 'P_m' is a measured variable, not an unknown"),
        ("  Ii: 1", "sensor candidate 'Ii' is not an unknown of the model (did you mean 'I'?)"),
        ("  I: -1", "sensor_candidates.I: sensor cost must be a finite number >= 0, got -1"),
        ("  I: {cots: 1}", "unknown key 'cots' (did you mean 'cost'?)"),
    ],
)
def test_bad_candidates_one_line_exit_2(
    magnet: Path, tmp_path: Path, candidates: str, message: str, capsys
) -> None:
    c = tmp_path / "c.yaml"
    c.write_text("sensor_candidates:\n" + candidates + "\n", encoding="utf-8")
    assert main(["analyze", str(magnet), "--sensor-placement", "--candidates", str(c)]) == 2
    out = capsys.readouterr()
    lines = out.err.strip().splitlines()
    assert out.out == "" and len(lines) == 1
    assert lines[0].startswith(f"testbed analyze: error: {c}:2: ") and message in lines[0]


def test_bad_section_in_the_model_file_exit_2(tmp_path: Path) -> None:
    p = tmp_path / "m.yaml"
    p.write_text(MAGNET.replace("  P: 3", "  P: -3"), encoding="utf-8")
    out = run_cli("analyze", str(p), "--sensor-placement")
    assert out.returncode == 2 and len(out.stderr.strip().splitlines()) == 1
    assert (
        f"{p}:" in out.stderr
        and "sensor_candidates.P: sensor cost must be a finite number >= 0" in out.stderr
    )


def test_option_misuse_exit_2(magnet: Path, capsys) -> None:
    assert main(["analyze", str(magnet), "--candidates", str(magnet)]) == 2
    assert "--candidates needs --sensor-placement" in capsys.readouterr().err
    assert main(["analyze", str(magnet), "--sensor-placement", "--causality", "der"]) == 2
    assert "mixed or int causality" in capsys.readouterr().err
    assert main(["analyze", str(magnet), "--placement-budget", "5"]) == 2
    assert "--placement-budget needs --sensor-placement" in capsys.readouterr().err
    assert main(["analyze", str(magnet), "--sensor-placement", "--placement-budget", "0"]) == 2
    assert "--placement-budget must be a positive number of seconds, got 0" in capsys.readouterr().err


def test_a_spent_budget_prints_what_was_found_and_exits_2(magnet: Path, capsys) -> None:
    """The refusal path of the seconds budget (a budget spent before the first step): the report
    is printed, marked as stopped, and one error line says so; never silence."""
    assert main(["analyze", str(magnet), "--sensor-placement", "--placement-budget", "1e-9", "--json"]) == 2
    out = capsys.readouterr()
    data = json.loads(out.out)
    assert data["complete"] is False and data["budget_seconds"] == 1e-9
    for goal in ("detectability", "isolability"):
        for basis in ("mixed", "realizable"):
            assert data[goal][basis]["stopped"].startswith("the search reached its budget of ")
            assert data[goal][basis]["complete"] is False
    lines = out.err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith(
        "testbed analyze: error: sensor placement stopped at its budget of 1e-09 s (--placement-budget) in "
        "detectability (mixed), detectability (realizable), isolability (mixed), isolability (realizable)"
    )
    assert main(["analyze", str(magnet), "--sensor-placement", "--placement-budget", "1e-9"]) == 2
    assert "STOPPED: the search reached its budget" in capsys.readouterr().out


def test_within_its_budget_the_answer_is_complete(magnet: Path, capsys) -> None:
    assert main(["analyze", str(magnet), "--sensor-placement", "--json", "--placement-budget", "600"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["complete"] is True and data["detectability"]["mixed"]["stopped"] is None
    assert [s["sensors"] for s in data["detectability"]["realizable"]["sets"]] == [["F", "I"]]
