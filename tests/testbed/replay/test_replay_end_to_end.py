"""Whole real flights through ``testbed replay``, as a user runs it: one ALFA flight with plots,
calibration and ``--json``, and ``--dataset alfa`` over a small folder.

The data are long excerpts of three ALFA sequences (``tests/data/alfa_flights``, see its
README): two no-failure flights whole, and an engine failure with its ``vfr_hud`` air data from
50 s before the labelled onset to 15 s after it. Regression: a replay's folder used to crash
the shared plotting (``KeyError: 'onset_s'``), with plots on, the default.
"""

from __future__ import annotations

import json
from pathlib import Path

import jsonschema
import pytest

from testbed.cli import main
from testbed.data import schema_path

DATA = Path(__file__).resolve().parents[2] / "data" / "alfa_flights"
ENGINE = "carbonZ_2018-07-30-16-39-00_2_engine_failure"
NO_FAILURE = ("carbonZ_2018-09-11-14-16-55_no_failure", "carbonZ_2018-10-05-15-52-12_2_no_failure")
SCHEMA = json.loads(schema_path("run-summary").read_text())


@pytest.fixture(scope="module")
def replayed(tmp_path_factory: pytest.TempPathFactory) -> tuple[int, dict, Path, str]:
    out = tmp_path_factory.mktemp("replay")
    import contextlib
    import io

    buf, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(buf), contextlib.redirect_stderr(err):
        code = main(
            [
                "replay",
                str(DATA / "topics20hz" / f"{ENGINE}.csv"),
                str(DATA / "vfr_hud" / f"{ENGINE}.csv"),
                "--model",
                "carbonz_t28",
                "--calibrate",
                *(str(DATA / "topics20hz" / f"{n}.csv") for n in NO_FAILURE),
                "--out",
                str(out),
                "--json",
            ]
        )
    return code, json.loads(buf.getvalue()), out, err.getvalue()


def test_one_flight_with_plots_calibration_and_json(replayed) -> None:
    code, s, out, err = replayed
    folder = out / ENGINE / "latest"
    assert "the parameters keep their prior values" in err  # said, not silent
    assert (folder / "summary.json").is_file() and (folder / "timeseries.parquet").is_file()
    png = (folder / "residuals.png").read_bytes()
    assert png[:8] == b"\x89PNG\r\n\x1a\n" and len(png) > 20_000  # drawn, with its panels
    on_disk = json.loads((folder / "summary.json").read_text())
    assert on_disk == s  # --json prints what summary.json holds
    jsonschema.validate(s, SCHEMA)  # the run's schema: one layout for runs and replays
    assert s["kind"] == "replay" and s["model"] == "carbonz_t28" and s["seed"] is None
    # the label: the first non-zero failure_status sample, 50 s into the excerpt
    assert s["onset_s"] == pytest.approx(50.0, abs=0.06)
    (fault,) = s["faults"]
    assert fault["kind"] == "engine" and fault["onset_s"] == s["onset_s"]
    assert fault["hypotheses"] == ["throttle_command", "propulsion"]  # the binding's logs.failures: engine
    # calibrated on the two no-failure flights, each a calibration log of its own
    cal = s["calibration"]
    assert cal["flights"] == 2 and sorted(cal["logs"]) == sorted(NO_FAILURE)
    assert 40.0 < cal["fault_free_seconds"] < 60.0  # 33 + 48 s flown, less 15 s of settling and tare each
    # the throttle that informs the thrust parameters is not in these two logs: nothing identified
    assert cal["identification"] is None and cal["parameters"] == {}
    # every residual has its verdict: active, or left out with the reason
    assert s["bank"]["active"] == sum(r["active"] for r in s["residuals"]) > 0
    assert all(r["active"] == (r["excluded"] is None) for r in s["residuals"])
    # detection is scored against the label; every alarm names what raised it
    assert s["detected"] is True and s["detection_delay_s"] is not None and 0 <= s["detection_delay_s"] < 5
    assert s["alarms"] and all(a["channels"] and a["equations"] for a in s["alarms"])
    assert code == (0 if s["verdict"]["pass"] else 1)


def test_the_replay_folder_plots_again(replayed, tmp_path: Path) -> None:
    """`testbed plot` on a replay's folder (it used to end in KeyError: 'onset_s')."""
    _, _, out, _ = replayed
    png = tmp_path / "again.png"
    assert main(["plot", str(out / ENGINE / "latest"), "--out", str(png)]) == 0
    assert png.read_bytes()[:4] == b"\x89PNG"


def test_dataset_leave_one_flight_out(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "ds"
    assert (
        main(
            ["replay", "--dataset", "alfa", str(DATA), "--model", "carbonz_t28", "--out", str(out), "--json"]
        )
        == 0
    )
    res = json.loads(capsys.readouterr().out)
    assert res == json.loads((out / "alfa_evaluation.json").read_text())
    rows = {r["flight"]: r for r in res["rows"]}
    assert set(rows) == {ENGINE, *NO_FAILURE}
    keys = {
        "flight",
        "failure",
        "onset_s",
        "detected",
        "detection_time_s",
        "detection_delay_s",
        "false_alarms",
    }
    assert all(keys <= set(r) for r in rows.values())
    engine = rows[ENGINE]
    assert engine["failure"] == "engine" and engine["onset_s"] == pytest.approx(50.0, abs=0.06)
    # each fold calibrates on the other two flights only (leave one flight out)
    assert all(r["calibration"]["logs"] == 2 for r in rows.values())
    assert all(rows[n]["detected"] is None and rows[n]["onset_s"] is None for n in NO_FAILURE)
    s = res["summary"]
    assert s["by_failure"]["engine"]["flights"] == 1
    assert s["false_alarms"] == sum(r["false_alarms"] for r in rows.values())
    assert s["fault_free_minutes"] > 1.0
    # one result folder per flight, with its plot, each valid against the run schema
    for name in rows:
        folder = out / "flights" / name / "replay"
        summary = json.loads((folder / "summary.json").read_text())
        jsonschema.validate(summary, SCHEMA)
        assert (folder / "residuals.png").is_file()
