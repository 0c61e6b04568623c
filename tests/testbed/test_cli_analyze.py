"""``testbed analyze``: report contents, JSON keys, plots and exit code 2 on bad input."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

from testbed.cli import main

ROOT = Path(__file__).resolve().parents[2]
EX = ROOT / "fdi" / "models" / "examples"


def run_cli(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run(
        [sys.executable, "-m", "testbed.cli", *args], capture_output=True, text=True, cwd=ROOT
    )


def test_json_report_keys(capsys) -> None:
    assert main(["analyze", str(EX / "dc_motor.yaml"), "--json", "--msos"]) == 0
    data = json.loads(capsys.readouterr().out)
    for key in (
        "equations",
        "unknowns",
        "redundancy",
        "mso_count",
        "detectable",
        "undetectable",
        "isolability",
    ):
        assert key in data
    assert data["mso_count"] == 3 and data["redundancy"] == 2
    assert data["isolability"]["faults"] == ["e1", "e5", "e6", "e7"]
    assert len(data["isolability"]["isolable"]) == 4
    assert sorted(map(len, data["msos"])) == [4, 4, 6]


def test_causality_option_changes_the_answer(capsys) -> None:
    """The three-tank system isolates fewer fault pairs when its derivatives must be integrated
    (int) or differentiated (der) than in mixed causality; the CLI passes the option through to
    the analysis (issue 28: the old test only checked that "int" was echoed)."""
    from fdi import isolability, load_model

    model = load_model(EX / "three_tank.yaml")
    pairs = {}
    for c in ("mixed", "int", "der"):
        assert main(["analyze", str(EX / "three_tank.yaml"), "--json", "--causality", c]) == 0
        data = json.loads(capsys.readouterr().out)
        assert data["causality"] == c
        assert data["isolable_pairs"] == isolability(model, causality=c).n_isolable_pairs
        pairs[c] = data["isolable_pairs"]
    assert pairs["mixed"] > pairs["int"] > pairs["der"]  # 24, 19, 14 (the Toolbox's too)


def test_readable_report_and_plots(tmp_path: Path) -> None:
    out = run_cli("analyze", str(EX / "three_tank.yaml"), "--plot", str(tmp_path / "tt"), "--solvable")
    assert out.returncode == 0, out.stderr
    assert "redundancy 2" in out.stdout and "MSO sets: 6 (exact" in out.stdout
    assert (tmp_path / "tt-dm.png").stat().st_size > 1000
    assert (tmp_path / "tt-isolability.png").stat().st_size > 1000


def test_neutral_json_model(tmp_path: Path) -> None:
    p = tmp_path / "m.json"
    p.write_text(
        json.dumps(
            {
                "name": "n",
                "equations": [
                    {"name": "a", "unknowns": ["x"]},
                    {"name": "b", "unknowns": ["x"], "faults": ["f"]},
                ],
            }
        )
    )
    out = run_cli("analyze", str(p), "--json")
    assert out.returncode == 0 and json.loads(out.stdout)["detectable"] == ["f"]


@pytest.mark.parametrize(
    ("content", "suffix", "needle"),
    [
        ("name: x\nequations: [\n", ".yaml", "malformed YAML"),
        ('{"name": "x", "equations": [', ".json", "malformed JSON"),
        (
            "variables: {unknown: [x]}\nequations:\n  - {id: e1, eq: 'x = y'}\n",
            ".yaml",
            "undeclared variable 'y'",
        ),
    ],
)
def test_bad_input_exit_2_without_traceback(tmp_path: Path, content: str, suffix: str, needle: str) -> None:
    p = tmp_path / f"bad{suffix}"
    p.write_text(content)
    out = run_cli("analyze", str(p))
    assert out.returncode == 2
    assert needle in out.stderr and "Traceback" not in out.stderr


def test_missing_model_file_exit_2(tmp_path: Path) -> None:
    out = run_cli("analyze", str(tmp_path / "nope.yaml"))
    assert out.returncode == 2 and "file not found" in out.stderr and "Traceback" not in out.stderr
