"""``testbed lint``: exit codes, JSON report, repair with cost."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

from fdi.lint import lint
from fdi.model import load_model

ROOT = Path(__file__).resolve().parents[2]
EX = ROOT / "fdi" / "models" / "examples"


def cli(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run(
        [sys.executable, "-m", "testbed.cli", *args], capture_output=True, text=True, cwd=ROOT
    )


def test_compliant_model_exits_0() -> None:
    out = cli("lint", str(EX / "pd_mass_fixed.yaml"), "--json")
    assert out.returncode == 0
    assert json.loads(out.stdout) == {"compliant": True, "proposition1": [], "proposition2": []}


def test_violation_exits_1_with_reason_and_equations() -> None:
    out = cli("lint", str(EX / "pd_mass.yaml"), "--json")
    assert out.returncode == 1
    data = json.loads(out.stdout)
    assert data["compliant"] is False and data["proposition1"] == []
    (p2,) = data["proposition2"]
    assert (
        p2["variable"] == "dv"
        and set(p2["equations"]) == {"e1", "e2", "d_v"}
        and "3 equations" in p2["reason"]
    )


def test_proposition_1_violation(tmp_path: Path) -> None:
    p = tmp_path / "p1.yaml"
    p.write_text(
        "variables: {unknown: [x, y], measured: [z]}\nderivatives: {dx: x, dy: y}\n"
        "equations:\n  - {id: e1, eq: 'dx = dy + x'}\n  - {id: e2, eq: 'z = x + y'}\n"
    )
    data = json.loads(cli("lint", str(p), "--json").stdout)
    assert (
        data["proposition1"][0]["equation"] == "e1" and "2 derivatives" in data["proposition1"][0]["reason"]
    )


def test_fix_writes_a_compliant_model_and_reports_cost(tmp_path: Path) -> None:
    out_file = tmp_path / "fixed.yaml"
    out = cli("lint", str(EX / "pd_mass.yaml"), "--fix", str(out_file), "--json")
    assert out.returncode == 0, out.stderr
    data = json.loads(out.stdout)
    assert data["fix"]["compliant_after"] and data["fix"]["cost"]["lost_detectability"] == []
    assert lint(load_model(out_file)).compliant
    removed = cli("lint", str(EX / "pd_mass.yaml"), "--fix", str(tmp_path / "rm.yaml"), "--remove", "--json")
    cost = json.loads(removed.stdout)["fix"]["cost"]
    assert cost["detectable_after"] < cost["detectable_before"]  # removal (eq. 8) costs detectability


def test_neutral_json_fix(tmp_path: Path) -> None:
    src = tmp_path / "m.json"
    from fdi.model import dump_neutral_model

    dump_neutral_model(load_model(EX / "pd_mass.yaml"), src)
    out = cli("lint", str(src), "--fix", str(tmp_path / "fixed.json"))
    assert out.returncode == 0 and lint(load_model(tmp_path / "fixed.json")).compliant


def test_bad_input_exit_2() -> None:
    out = cli("lint", str(ROOT / "nope.yaml"))
    assert out.returncode == 2 and "Traceback" not in out.stderr
