"""A hypothesis whose declared fault parameter the bank cannot express: one line, exit 2."""

from __future__ import annotations

import shutil
from pathlib import Path

import pytest

from testbed.cli import main

ROOT = Path(__file__).resolve().parents[3]
MODELS = ROOT / "fdi" / "models"


def test_a_fault_parameter_the_bank_cannot_express_exits_2_before_flying(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    for name in ("fixed_wing_uav.yaml", "fixed_wing_uav.bank.json", "fixed_wing_uav.binding.yaml"):
        shutil.copy(MODELS / name, tmp_path / name)
    model = tmp_path / "fixed_wing_uav.yaml"
    rel = "../../aircraft/skywalker2013/parameters.yaml"
    model.write_text(
        model.read_text(encoding="utf-8").replace(rel, str((MODELS / rel).resolve())), encoding="utf-8"
    )
    binding = tmp_path / "fixed_wing_uav.binding.yaml"
    text = binding.read_text(encoding="utf-8")
    # R_bat is a model parameter (so the binding check passes) but no generator of the bank
    # uses it: c103 is structurally undetectable
    text = text.replace(
        "    faults: {battery_resistance: [battery], battery_voltage_drop: [battery]}\n",
        "    faults: {battery_resistance: [battery], battery_voltage_drop: [battery]}\n"
        "    estimate: {label: battery resistance, parameters: [R_bat], effect: increase, size: 0.5}\n",
    )
    binding.write_text(text, encoding="utf-8")
    scenario = (ROOT / "scenarios" / "prop_blade.yaml").read_text(encoding="utf-8")
    path = tmp_path / "s.yaml"
    path.write_text(scenario.replace("model: fixed_wing_uav", f"model: {tmp_path / 'fixed_wing_uav.yaml'}"))
    code = main(["run", str(path), "--out", str(tmp_path / "r"), "--quiet"])
    err = capsys.readouterr().err.strip().splitlines()
    assert code == 2
    assert len(err) == 1 and "Traceback" not in err[0]
    assert "components.battery/ESC.estimate" in err[0] and "no parameter 'R_bat'" in err[0]
    assert not (tmp_path / "r").exists() or not any((tmp_path / "r").rglob("summary.json"))
