"""``testbed bank``: selection on the well-conditioned var_s, extending a bank with --keep, bad input."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

from fdi.model import load_model
from fdi.mso import mso_sets
from fdi.resgen import residual_generators
from fdi.resgen.bankspec import load_bank_spec, write_bank_spec

ROOT = Path(__file__).resolve().parents[2]
MODEL = ROOT / "fdi" / "models" / "examples" / "three_tank.yaml"


def cli(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run(
        [sys.executable, "-m", "testbed.cli", *args], capture_output=True, text=True, cwd=ROOT
    )


def test_keep_extends_an_existing_bank(tmp_path: Path) -> None:
    model = load_model(MODEL)
    fresh = tmp_path / "fresh.json"
    assert cli("bank", str(MODEL), "--out", str(fresh), "--no-screen").returncode == 0
    chosen = {tuple(g["mso"]) for g in json.loads(fresh.read_text())["generators"]}
    # an old bank holding one generator the fresh selection did not choose
    extra = next(
        g
        for s in mso_sets(model)
        for g in residual_generators(model, s)
        if g.valid and tuple(g.mso) not in chosen
    )
    old = tmp_path / "old.json"
    write_bank_spec(model, [extra], old)
    out = tmp_path / "kept.json"
    run = cli("bank", str(MODEL), "--out", str(out), "--no-screen", "--keep", str(old))
    assert run.returncode == 0, run.stderr
    assert "keep: 1 generator(s)" in run.stdout
    data = json.loads(out.read_text())
    assert data["var_s"] == "well-conditioned" and data["selection"]["kept"] == 1
    _, gens = load_bank_spec(out, model)
    assert gens[0].mso == extra.mso and gens[0].residual == extra.residual


def test_bad_keep_file_exits_2_without_traceback(tmp_path: Path) -> None:
    bad = tmp_path / "bad.json"
    for text, message in (
        ('{"generators": 3}', "expected an object with a 'generators' list"),
        ('{"generators": [{"mso": "e1", "residual": "e1"}]}', "generators[0]: needs 'mso'"),
        ("{not json", "malformed JSON"),
    ):
        bad.write_text(text)
        run = cli("bank", str(MODEL), "--out", str(tmp_path / "x.json"), "--no-screen", "--keep", str(bad))
        assert run.returncode == 2 and message in run.stderr and "Traceback" not in run.stderr
