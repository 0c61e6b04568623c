"""Bad input to ``testbed replay``: one clear line on stderr, exit code 2, nothing written."""

from __future__ import annotations

import shutil
from pathlib import Path

import pandas as pd
import pytest

from testbed.cli import main

ROOT = Path(__file__).resolve().parents[3]
DATA = ROOT / "tests" / "data" / "alfa"
ENGINE = DATA / "topics20hz" / "carbonZ_2018-07-18-15-53-31_1_engine_failure.csv"
OTHER = DATA / "topics20hz" / "carbonZ_2018-09-11-14-22-07_1_engine_failure.csv"
BINDING = ROOT / "fdi" / "models" / "carbonz_t28.binding.yaml"


def _run(tmp_path: Path, capsys: pytest.CaptureFixture[str], *args: str) -> str:
    out = tmp_path / "results"
    code = main(["replay", *args, "--model", "carbonz_t28", "--out", str(out), "--quiet"])
    err = capsys.readouterr().err.strip()
    assert code == 2, err
    assert len(err.splitlines()) == 1 and "Traceback" not in err
    assert not out.exists(), "nothing may be written on bad input"
    return err


def test_a_log_missing_a_bound_channel(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    log = tmp_path / "no_alt_error.csv"
    pd.read_csv(ENGINE).drop(columns=["field.alt_error"]).to_csv(log, index=False)
    err = _run(tmp_path, capsys, str(log), "--calibrate", str(OTHER))
    assert "no column 'field.alt_error' for known variable 'eh_m'" in err and str(log) in err


def test_a_wrong_unit(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    binding = tmp_path / "carbonz_t28.binding.yaml"
    text = BINDING.read_text().replace(
        "{column: field.aspd_error, unit: cm/s}", "{column: field.aspd_error, unit: ft}"
    )
    assert "unit: ft" in text
    binding.write_text(text)
    err = _run(tmp_path, capsys, str(ENGINE), "--calibrate", str(OTHER), "--binding", str(binding))
    assert "logs.formats.alfa_topics20hz.signals.eV_m.unit: 'ft' cannot be converted to 'm/s'" in err


def test_non_monotonic_time(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    lines = ENGINE.read_text().splitlines()
    lines[40], lines[41] = lines[41], lines[40]
    log = tmp_path / "shuffled.csv"
    log.write_text("\n".join(lines) + "\n")
    err = _run(tmp_path, capsys, str(log), "--calibrate", str(OTHER))
    assert "time is not strictly increasing at row 41" in err


@pytest.mark.parametrize(
    "content", ["", "%time,field.orientation.x,field.orientation.y,field.orientation.z\n"]
)
def test_an_empty_file(tmp_path: Path, capsys: pytest.CaptureFixture[str], content: str) -> None:
    log = tmp_path / "empty.csv"
    log.write_text(content)
    err = _run(tmp_path, capsys, str(log), "--calibrate", str(OTHER))
    assert "empty" in err


def test_calibrating_on_the_replayed_log_is_refused(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    log = tmp_path / "a.csv"
    shutil.copy(ENGINE, log)
    err = _run(tmp_path, capsys, str(log), "--calibrate", str(log))
    assert "is the log being replayed" in err


def test_an_unknown_format_and_model(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    err = _run(tmp_path, capsys, str(ENGINE), "--calibrate", str(OTHER), "--format", "alfa_topics")
    assert "did you mean 'alfa_topics20hz'" in err
    code = main(
        [
            "replay",
            str(ENGINE),
            "--model",
            "carbonz_t2",
            "--calibrate",
            str(OTHER),
            "--out",
            str(tmp_path / "r"),
        ]
    )
    assert code == 2 and "model file not found" in capsys.readouterr().err


def test_a_binary_file(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """Regression (issue 28): random bytes read as ALFA gave a 39-line UnicodeDecodeError."""
    junk = tmp_path / "random.bin"
    junk.write_bytes(bytes(range(256)) * 8)
    err = _run(tmp_path, capsys, str(junk), "--format", "alfa_topics20hz", "--calibrate", str(OTHER))
    assert f"{junk}: not a readable CSV file" in err


def test_a_text_cell_in_a_numeric_column(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """Regression (issue 28): a text cell made the column 'missing'; the error says it holds text, with the row."""
    log = tmp_path / "text_cell.csv"
    df = pd.read_csv(ENGINE)
    df["field.alt_error"] = df["field.alt_error"].astype(object)
    df.loc[7, "field.alt_error"] = "n/a?"
    df.to_csv(log, index=False)
    err = _run(tmp_path, capsys, str(log), "--calibrate", str(OTHER))
    assert (
        "column 'field.alt_error' for known variable 'eh_m'" in err
        and "holds text, not numbers ('n/a?' at row 8)" in err
    )


def test_a_negative_prior_std_is_refused(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """Regression (issue 28): a negative prior standard deviation was accepted silently."""
    binding = tmp_path / "carbonz_t28.binding.yaml"
    text = BINDING.read_text().replace("      a_0: 0.003\n", "      a_0: -0.003\n", 1)
    assert "a_0: -0.003" in text
    binding.write_text(text)
    err = _run(tmp_path, capsys, str(ENGINE), "--calibrate", str(OTHER), "--binding", str(binding))
    assert "logs.identify.prior_std.a_0: must be >= 0 (a standard deviation), got -0.003" in err
    assert f"{binding}:" in err  # file:line
