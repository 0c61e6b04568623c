"""Issue 17, finding 11c: ``testbed run`` checks its inputs before any expensive set-up.

A rejected input used to take 7-14 s to be refused, and an unwritable results folder was
found only when the finished run was written (or when its calibration was cached). Each bad
input below must end in exit 2, one line, no traceback, with no JSBSim model and no residual
bank built (the ``no_setup`` guard) and nothing written. (How fast: see docs/security.md;
no timed test.)
"""

from __future__ import annotations

import os
import shutil
from pathlib import Path

import pytest

from testbed.cli import main

MODELS = Path(__file__).resolve().parents[3] / "fdi" / "models"
PARAMETERS = Path(__file__).resolve().parents[3] / "aircraft" / "skywalker2013" / "parameters.yaml"
SCENARIO = """name: checks
seed: 3
model: {model}
flight: {{duration: 25.0}}
fdi:
  bank: {bank}
  thresholds: {{calibration_flights: 2}}
"""


def _model_copy(folder: Path, name: str = "m") -> Path:
    """The shipped model, its binding and bank files, copied under ``name``."""
    text = (MODELS / "fixed_wing_uav.yaml").read_text()
    text = text.replace("file: ../../aircraft/skywalker2013/parameters.yaml", f"file: {PARAMETERS}")
    (folder / f"{name}.yaml").write_text(text)
    shutil.copy(MODELS / "fixed_wing_uav.binding.yaml", folder / f"{name}.binding.yaml")
    shutil.copy(MODELS / "fixed_wing_uav.bank.json", folder / f"{name}.bank.json")
    return folder / f"{name}.yaml"


def _refused(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], *, out: Path | None = None, **fmt: str
) -> str:
    scenario = tmp_path / "s.yaml"
    scenario.write_text(SCENARIO.format(**{"model": "fixed_wing_uav", "bank": "selected", **fmt}))
    out = out if out is not None else tmp_path / "results"
    existed = out.exists()
    assert main(["run", str(scenario), "--out", str(out), "--quiet"]) == 2
    err = capsys.readouterr().err
    assert err.startswith("testbed run: error: ") and err.count("\n") == 1 and "Traceback" not in err, err
    assert out.exists() == existed  # nothing created
    return err


def test_a_results_root_that_is_a_file(
    tmp_path: Path, no_setup: None, capsys: pytest.CaptureFixture[str]
) -> None:
    (tmp_path / "afile").write_text("x")
    assert "afile is not a folder" in _refused(tmp_path, capsys, out=tmp_path / "afile")
    err = _refused(tmp_path, capsys, out=tmp_path / "afile" / "deeper" / "results")
    assert "afile is not a folder" in err and "cannot be created" in err


def test_a_file_where_the_run_writes_a_folder(
    tmp_path: Path, no_setup: None, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "results"
    out.mkdir()
    (out / "checks").write_text("not a folder")
    assert "checks is not a folder" in _refused(tmp_path, capsys, out=out)
    assert sorted(p.name for p in out.iterdir()) == ["checks"]


def test_a_cache_folder_that_cannot_hold_calibrations(
    tmp_path: Path, no_setup: None, capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch
) -> None:
    """The calibration is cached in the cache folder (FDI_CACHE_DIR), not under --out: a cache
    folder that cannot hold it is refused before any flight, and the message names it."""
    cache = tmp_path / "cache"
    cache.mkdir()
    (cache / "calibrations").write_text("not a folder")
    monkeypatch.setenv("FDI_CACHE_DIR", str(cache))
    err = _refused(tmp_path, capsys)
    assert "cache folder (FDI_CACHE_DIR)" in err and "calibrations is not a folder" in err, err
    assert sorted(p.name for p in cache.iterdir()) == ["calibrations"]


def test_a_broken_link_as_results_root(
    tmp_path: Path, no_setup: None, capsys: pytest.CaptureFixture[str]
) -> None:
    (tmp_path / "link").symlink_to(tmp_path / "nowhere" / "x")
    assert "is a broken link" in _refused(tmp_path, capsys, out=tmp_path / "link")


def test_a_read_only_results_root(
    tmp_path: Path, no_setup: None, capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch
) -> None:
    out = tmp_path / "ro"
    out.mkdir(mode=0o500)
    if os.geteuid() == 0:
        # root may write into a 0500 folder, so the kernel's answer for a user who may not is
        # given here (CI runs as root: issue 28, the test used to be skipped there)
        real = os.access

        def access(path, mode, *args, **kwargs):
            if Path(path) == out and mode & os.W_OK:
                return False
            return real(path, mode, *args, **kwargs)

        monkeypatch.setattr(os, "access", access)
    assert f"{out} is not writable" in _refused(tmp_path, capsys, out=out / "results")


def test_a_bad_model_file(tmp_path: Path, no_setup: None, capsys: pytest.CaptureFixture[str]) -> None:
    m = _model_copy(tmp_path)
    m.write_text(m.read_text().replace('eq: "g = g_e*', 'eq: "g = = g_e*'))
    err = _refused(tmp_path, capsys, model="m.yaml")
    assert "m.yaml:" in err and "exactly one '='" in err


def test_a_bad_binding_file(tmp_path: Path, no_setup: None, capsys: pytest.CaptureFixture[str]) -> None:
    m = _model_copy(tmp_path)
    b = m.with_name("m.binding.yaml")
    b.write_text(b.read_text() + "\nsignalz: {}\n")
    err = _refused(tmp_path, capsys, model="m.yaml")
    assert "m.binding.yaml" in err and "unknown key 'signalz'" in err and "did you mean 'signals'" in err


def test_a_binding_that_does_not_fit_the_model(
    tmp_path: Path, no_setup: None, capsys: pytest.CaptureFixture[str]
) -> None:
    m = _model_copy(tmp_path)
    b = m.with_name("m.binding.yaml")
    b.write_text(b.read_text().replace("model: fixed_wing_uav", "model: another_model", 1))
    assert "m.binding.yaml" in _refused(tmp_path, capsys, model="m.yaml")


def test_a_missing_binding_file(tmp_path: Path, no_setup: None, capsys: pytest.CaptureFixture[str]) -> None:
    m = _model_copy(tmp_path)
    m.with_name("m.binding.yaml").unlink()
    assert "has no binding file" in _refused(tmp_path, capsys, model="m.yaml")


@pytest.mark.parametrize(
    ("damage", "said"),
    [
        (lambda p: p.write_bytes(p.read_bytes()[:300]), "malformed JSON"),
        (lambda p: p.write_bytes(b"\xff\xfe\x00\x01"), "not UTF-8"),
        (lambda p: p.write_text('{"generator": []}'), "'generators' list"),
    ],
    ids=["truncated", "binary", "no_generators"],
)
def test_a_bad_bank_file(
    damage, said: str, tmp_path: Path, no_setup: None, capsys: pytest.CaptureFixture[str]
) -> None:
    m = _model_copy(tmp_path)
    damage(m.with_name("m.bank.json"))
    err = _refused(tmp_path, capsys, model="m.yaml")
    assert "m.bank.json" in err and said in err


def test_an_unknown_generator_and_a_bad_binding_override(
    tmp_path: Path, no_setup: None, capsys: pytest.CaptureFixture[str]
) -> None:
    """Checked while the FDI side is set up, still before any bank or flight."""
    assert "no generator 'r_nope'" in _refused(tmp_path, capsys, bank="[r_nope]")
    scenario = SCENARIO.format(model="fixed_wing_uav", bank="selected") + "  binding: {V_nope: V_a}\n"
    (tmp_path / "s.yaml").write_text(scenario)
    assert main(["run", str(tmp_path / "s.yaml"), "--out", str(tmp_path / "r"), "--quiet"]) == 2
    err = capsys.readouterr().err
    assert "'V_nope' is not a known variable" in err and err.count("\n") == 1
