"""``testbed analyze``: MSO listing method, node budgets, and causality of residual generators."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

from testbed.cli import main

ROOT = Path(__file__).resolve().parents[2]
EX = ROOT / "fdi" / "models" / "examples"


def _json(capsys, *args: str) -> dict:
    assert main(["analyze", *args, "--json"]) == 0
    return json.loads(capsys.readouterr().out)


def test_msos_default_method_equals_the_closure_listing(capsys) -> None:
    default = _json(capsys, str(EX / "three_tank.yaml"), "--msos")
    closure = _json(capsys, str(EX / "three_tank.yaml"), "--msos", "--mso-method", "closure")
    assert default["msos"] == closure["msos"] and len(default["msos"]) == 6
    assert default["mso_count"] == 6 and default["mso_count_nodes"] > 0
    assert default["mtes_count"] == 4 and default["mtes_count_exact"]


def test_a_node_budget_turns_the_count_into_a_labelled_estimate(capsys) -> None:
    d = _json(capsys, str(EX / "three_tank.yaml"), "--mso-nodes", "1", "--seed", "4")
    assert d["mso_count"] is None and not d["mso_count_exact"]
    assert "ESTIMATE" in d["mso_count_method"]
    lo, hi = d["mso_count_ci"]
    assert lo <= d["mso_count_estimate"] <= hi
    again = _json(capsys, str(EX / "three_tank.yaml"), "--mso-nodes", "1", "--seed", "4")
    assert again["mso_count_estimate"] == d["mso_count_estimate"]  # nodes, not seconds


@pytest.mark.parametrize("causality", ["der", "mixed"])
def test_residual_generators_reject_a_causality_they_cannot_honour(causality) -> None:
    out = subprocess.run(
        [
            sys.executable,
            "-m",
            "testbed.cli",
            "analyze",
            str(EX / "three_tank.yaml"),
            "--residual-generators",
            "all",
            "--causality",
            causality,
        ],
        capture_output=True,
        text=True,
        cwd=ROOT,
    )
    assert out.returncode == 2
    lines = out.stderr.strip().splitlines()
    assert len(lines) == 1 and f"--causality {causality} cannot be honoured" in lines[0]


def test_residual_generators_are_marked_integral(capsys) -> None:
    d = _json(capsys, str(EX / "three_tank.yaml"), "--residual-generators", "all", "--causality", "int")
    assert d["residual_generators_causality"] == "int" and d["residual_generators"]
    default = _json(capsys, str(EX / "three_tank.yaml"), "--residual-generators", "all")
    assert default["residual_generators"] == d["residual_generators"]
    assert default["causality"] == "mixed"  # detectability keeps the default


def test_bad_precision_is_one_line(capsys) -> None:
    assert main(["analyze", str(EX / "three_tank.yaml"), "--precision", "2"]) == 2
    assert "--precision must be between 0 and 1" in capsys.readouterr().err
