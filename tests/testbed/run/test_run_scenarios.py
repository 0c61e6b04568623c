"""Integration: the shipped scenarios flown closed loop, calibrated, detected, isolated, scored.

Short but real flights (40-60 s, 16 calibration flights each). Every scenario is run once
per session into a shared results root, so the determinism test reuses the cached
calibration (and shows that a second run does not recompute it).
"""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from testbed.cli import main
from testbed.config import load_scenario
from testbed.run import run_scenario, summary, write_results

ROOT = Path(__file__).resolve().parents[3]
SCENARIOS = ROOT / "scenarios"
FAULTY = {
    "prop_blade": "propeller",
    "motor_winding": "motor",
    "current_bias": "sensor:I_mot_m",
    "pitot_bias": "sensor:Pt_m",
    "elevator_stuck": "elevator",
}

pytestmark = pytest.mark.slow


@pytest.fixture(scope="session")
def results_root(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """This module's results root (the calibrations are in the session's cache folder)."""
    return tmp_path_factory.mktemp("results")


@pytest.fixture(scope="session")
def runs(results_root: Path) -> dict[str, tuple[Path, dict]]:
    out = {}
    for name in [*FAULTY, "cruise_nominal"]:
        result = run_scenario(load_scenario(SCENARIOS / f"{name}.yaml"))
        folder = write_results(result, results_root, plot=name == "prop_blade")
        out[name] = (folder, json.loads((folder / "summary.json").read_text()))
    return out


def test_the_papers_experiment(runs: dict[str, tuple[Path, dict]]) -> None:
    folder, s = runs["prop_blade"]
    assert s["onset_s"] == 31.5 and s["duration_s"] == 40.0
    prop = s["highlight"]["residual"]
    assert s["highlight"]["label"] == "Sec. V-C propeller residual"
    r = next(x for x in s["residuals"] if x["id"] == prop)
    assert {"c95", "c96", "s22"} <= set(r["sensitive_to"])
    # inside its band before the onset, out of it within 5 s after
    assert r["false_alarms"] == 0 and r["peak_ratio_before_onset"] < 1.0
    assert r["first_alarm_after_onset_s"] is not None and r["first_alarm_after_onset_s"] - 31.5 < 5.0
    assert s["false_alarms"] == 0
    assert s["detected"] and 0 <= s["detection_delay_s"] < 5.0
    cands = set(s["isolation"]["candidates"])
    assert cands & {"c93", "c95"}
    assert not any(c.startswith("s") for c in cands), cands
    # the README's figures for seed 7: r_s22_18 fires at 32.04 s
    assert prop == "r_s22_18"
    assert r["peak_ratio_before_onset"] < 0.75
    assert 32.0 <= s["detection_time_s"] <= 32.5
    # the estimation names the propeller; c94 (no fault parameter) is left to the structural rules
    assert s["isolation"]["rule"] in ("estimated", "estimated-structural")
    assert s["isolation"]["components"] == ["propeller"]
    # the estimate: blade damage near the injected 0.5 (the FDI's C_T and C_P are off by up to
    # 10 %, so is the estimate), with an interval and a settling time after the alarm
    est = s["isolation"]["estimate"]
    assert est["hypothesis"] == "propeller" and est["label"] == "blade damage"
    assert abs(est["value"] - 0.5) < 0.1 and est["interval"][0] < est["value"] < est["interval"][1]
    assert s["detection_time_s"] < est["settled_s"] <= 40.0
    assert est["margin"] >= est["level"] > 0
    for f in ("summary.json", "timeseries.parquet", "residuals.png", "timings.json"):
        assert (folder / f).is_file()
    for key in (
        "scenario",
        "seed",
        "faults",
        "detected",
        "detection_time_s",
        "detection_delay_s",
        "false_alarms",
    ):
        assert key in s
    assert {"candidates", "time_s"} <= set(s["isolation"])
    assert {"id", "threshold", "first_alarm_s", "sensitive_to"} <= set(s["residuals"][0])
    assert {"id", "kind", "target", "onset_s", "magnitude_unit"} <= set(s["faults"][0])


@pytest.mark.parametrize("name", sorted(FAULTY))
def test_every_fault_scenario_is_detected_and_isolated(name: str, runs: dict[str, tuple[Path, dict]]) -> None:
    _, s = runs[name]
    assert s["status"] == "ok"
    assert s["detected"], name
    assert s["false_alarms"] == 0
    assert s["detection_delay_s"] < 5.0
    assert FAULTY[name] in s["isolation"]["hypotheses"]
    assert s["verdict"]["pass"], s["verdict"]
    injected = set(s["faults"][0]["equations"])
    assert injected <= set(s["isolation"]["candidates"])
    # the alarm came from residuals structurally sensitive to the injected fault
    first = min(
        (r for r in s["residuals"] if r["first_alarm_s"] is not None), key=lambda r: r["first_alarm_s"]
    )
    assert first["sensitive_to_injected"]


def test_fault_free_cruise_raises_no_alarm(runs: dict[str, tuple[Path, dict]]) -> None:
    _, s = runs["cruise_nominal"]
    assert s["faults"] == [] and s["false_alarms"] == 0 and s["detected"] is False
    assert all(r["first_alarm_s"] is None for r in s["residuals"])
    assert s["isolation"]["candidates"] == []
    assert s["verdict"]["pass"]


def test_same_seed_same_summary_and_cached_calibration(
    runs: dict[str, tuple[Path, dict]], results_root: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    folder, _ = runs["prop_blade"]
    rc = main(["run", str(SCENARIOS / "prop_blade.yaml"), "--out", str(results_root), "--no-plot"])
    err = capsys.readouterr().err
    assert rc == 0
    assert "calibration: cached" in err
    latest = (results_root / "prop_blade" / "latest").resolve()
    assert latest != folder.resolve()
    assert (latest / "summary.json").read_bytes() == (folder / "summary.json").read_bytes()
    assert not (latest / "residuals.png").exists()
    other = run_scenario(load_scenario(SCENARIOS / "prop_blade.yaml"), seed=8)
    assert summary(other)["seeds"] != json.loads((folder / "summary.json").read_text())["seeds"]


def test_outputs_carry_units_and_validate_against_the_shipped_schema(
    runs: dict[str, tuple[Path, dict]], tmp_path: Path
) -> None:
    import jsonschema
    import pyarrow.parquet as pq

    from testbed.data import schema_path

    schema = json.loads(schema_path("run-summary").read_text())
    jsonschema.Draft202012Validator.check_schema(schema)
    for name, (folder, s) in runs.items():
        jsonschema.validate(s, schema)
        table = pq.read_table(folder / "timeseries.parquet")
        units = {f.name: (f.metadata or {}).get(b"unit", b"").decode() for f in table.schema}
        assert all(units.values()), [c for c, u in units.items() if not u]
        assert not [c for c in table.column_names if ":" in c], name
        assert units["time_s"] == "s" and units["n_m"] == "rev/s" and units["Pt_m"] == "Pa"
        for r in s["residuals"]:  # every shipped residual has its equation's unit
            assert units[r["id"]] == r["unit"] != "?", r["id"]
            assert str(table.schema.field(f"alarm_{r['id']}").type) == "bool"
        for f in s["faults"]:
            assert str(table.schema.field(f"{f['id']}_active").type) == "bool"
            assert units[f"{f['id']}_value"] == f["magnitude_unit"]
    units = {r["id"]: r["unit"] for r in runs["prop_blade"][1]["residuals"]}
    assert units["r_s22_18"] == "rev/s"  # the propeller speed residual (s22: n_m = n_p)
    bad = dict(runs["prop_blade"][1], schema_version=1)
    with pytest.raises(jsonschema.ValidationError):
        jsonschema.validate(bad, schema)
    mode = (runs["prop_blade"][0]).stat().st_mode & 0o777
    assert mode == 0o777 & ~_umask(), oct(mode)  # the user's umask, not mkdtemp's 0700


def test_run_json_by_name(
    runs: dict[str, tuple[Path, dict]], results_root: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """`testbed run prop_blade --json`: the shipped scenario by name, summary.json on stdout
    (the calibration is the session's cached one)."""
    capsys.readouterr()
    assert main(["run", "prop_blade", "--out", str(results_root), "--json", "--no-plot", "--quiet"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["summary"] == runs["prop_blade"][1]
    assert json.loads((Path(out["folder"]) / "summary.json").read_text()) == out["summary"]


def test_the_readme_shows_what_run_prints(runs: dict[str, tuple[Path, dict]]) -> None:
    """The README's sample of `testbed run prop_blade` is this code's output, not a memory."""
    from testbed.run import human_summary

    readme = (ROOT / "README.md").read_text(encoding="utf-8")
    block = (
        readme.split("What `testbed run scenarios/prop_blade.yaml` prints", 1)[1]
        .split("```\n", 1)[1]
        .split("```", 1)[0]
    )
    assert block == human_summary(runs["prop_blade"][1]) + "\nresults: results/prop_blade/<run-id>\n"


def _umask() -> int:
    from testbed.run.cache import current_umask

    return current_umask()


def test_plot_command_redraws(runs: dict[str, tuple[Path, dict]], tmp_path: Path) -> None:
    folder, _ = runs["prop_blade"]
    out = tmp_path / "again.png"
    assert main(["plot", str(folder), "--out", str(out)]) == 0
    assert out.stat().st_size > 10_000


def test_every_axis_of_residuals_png_names_its_unit(
    runs: dict[str, tuple[Path, dict]], tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    from testbed.run.plotting import plot_run
    from tests.plots import saved_figures

    with saved_figures(monkeypatch) as seen:
        plot_run(runs["prop_blade"][0], tmp_path / "residuals.png")
    assert seen == {"residuals.png": []}


DIVERGING = """
name: dive
seed: 2
flight: {duration: 40.0, initial: {altitude: 60.0}}
faults: [{kind: surface_stuck, target: elevator, start: 16.0, magnitude: 0.5}]
fdi: {thresholds: {calibration_flights: 1}}
"""


def test_a_diverging_run_writes_its_reason_and_exits_non_zero(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    p = tmp_path / "dive.yaml"
    p.write_text(DIVERGING)
    rc = main(["run", str(p), "--out", str(tmp_path / "results"), "--quiet"])
    assert rc == 1
    s = json.loads((tmp_path / "results" / "dive" / "latest" / "summary.json").read_text())
    assert s["status"] == "diverged"
    assert s["divergence"]["reason"].startswith("flight diverged")
    assert s["divergence"]["time_s"] > 16.0
    assert not s["verdict"]["pass"]
    import jsonschema

    from testbed.data import schema_path

    jsonschema.validate(s, json.loads(schema_path("run-summary").read_text()))  # the diverged layout too
    assert "diverged" in capsys.readouterr().out


def test_scenarios_command_lists_what_each_tests(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["scenarios"]) == 0
    out = capsys.readouterr().out
    lines = [line for line in out.splitlines() if line.strip()]
    assert lines[0].split() == ["name", "kind", "flight", "runs", "what", "it", "tests"]
    rows = {line.split()[0]: line for line in lines[1:] if line.strip() and not line.startswith("run one")}
    for name in [*FAULTY, "cruise_nominal"]:
        assert sum(line.split()[0] == name for line in lines) == 1  # one row each, the name once
    assert rows["prop_blade"].split()[1:5] == ["scenario", "40s", "1", "propeller_damage"]
    assert rows["cruise_nominal"].split()[1:] == ["scenario", "60s", "1", "fault-free"]
    assert rows["prop_blade_mc"].split()[1:4] == ["campaign", "40s", "200"]  # 150 faulty + 50 fault-free
    assert len(lines) < 40 and max(map(len, lines)) <= 120  # a table, not prose
    assert main(["scenarios", "--schema"]) == 0
    assert json.loads(capsys.readouterr().out)["title"] == "fdi-testbed scenario"


def test_cusum_filter_on_the_papers_experiment(results_root: Path, tmp_path: Path) -> None:
    text = (SCENARIOS / "prop_blade.yaml").read_text()
    text = text.replace("name: prop_blade", "name: prop_blade_cusum")
    text = text.replace(
        "filter: {kind: persistence, k: 25, n: 50}", "filter: {kind: cusum, drift: 1.0, h: 0.25}"
    )
    p = tmp_path / "prop_blade_cusum.yaml"
    p.write_text(text)
    s = summary(run_scenario(load_scenario(p)))
    assert s["calibration"]["filter"]["kind"] == "cusum"
    assert s["false_alarms"] == 0 and s["detected"] and s["detection_delay_s"] < 5.0
    # the weak airframe residual r_s5_88 stays below the CUSUM level, so the bank cannot
    # tell the damage from a (negative) current-sensor bias here: both are candidates
    assert "propeller" in s["isolation"]["hypotheses"]
