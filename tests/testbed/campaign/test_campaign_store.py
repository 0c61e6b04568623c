"""The campaign folder: atomic run files, resume bookkeeping, lock, refusal, Parquet round trip."""

from __future__ import annotations

import json
from dataclasses import replace
from pathlib import Path

import pytest

from testbed.campaign import CampaignError, campaign_from_text
from testbed.campaign.rows import Row, RunOutcome, failed_row
from testbed.campaign.store import CampaignFolder, load_rows, planned_ids

SCENARIOS = Path(__file__).resolve().parents[3] / "scenarios"
CAMPAIGN = """\
name: st
base: prop_blade.yaml
root_seed: 3
runs: {faulty: 3, fault_free: 2}
calibration: {flights: 2}
faults:
  - kind: propeller_damage
    magnitude: {uniform: [0.1, 0.3]}
    onset: 25.0
dispersions: {turbulence: [none, light]}
"""


@pytest.fixture(scope="module")
def campaign():
    return campaign_from_text(CAMPAIGN, source="st.yaml", base_dir=SCENARIOS)


def outcome(campaign, group: str, i: int, **kw: object) -> RunOutcome:
    r = failed_row(campaign, group, i, "error", "placeholder")  # a row with the run's real draws
    r = replace(r, status="ok", reason="", **kw)
    return RunOutcome(row=r, timing={"total": 0.25 + i})


def test_run_files_are_atomic_and_resume_skips_them(tmp_path: Path, campaign) -> None:
    with CampaignFolder(tmp_path / "c") as f:
        assert f.bind(campaign, "fp", "code") is False
        f.write_run(outcome(campaign, "faulty", 0, detected=True, triggered=("r1", "r2")))
        f.write_run(outcome(campaign, "fault_free", 1, false_alarms=2, critical_pre_residuals={"r1": 1.5}))
        (f.runs / ".faulty-00002.123.tmp").write_text('{"row": {"run_id": "faulty-000')  # a killed writer
        assert f.done() == {"faulty-00000", "fault_free-00001"}
    with CampaignFolder(tmp_path / "c") as f:
        assert f.bind(campaign, "fp", "code") is True
        assert not list(f.runs.glob(".*.tmp"))  # stale temporary files are removed under the lock
        (o0, o1) = f.outcomes()
        assert o0.row.run_id == "fault_free-00001" and o0.row.critical_pre_residuals == {"r1": 1.5}
        assert o1.row.triggered == ("r1", "r2") and o1.timing == {"total": 0.25}


def test_merged_parquet_round_trips_rows(tmp_path: Path, campaign) -> None:
    with CampaignFolder(tmp_path / "c") as f:
        f.bind(campaign, "fp", "code")
        written = [
            outcome(campaign, "faulty", 0, detected=True, detection_delay_s=1.25, candidates=("propeller",)),
            outcome(campaign, "faulty", 1, detected=False, false_alarms=3),
            RunOutcome(failed_row(campaign, "faulty", 2, "diverged", "flight stall at 31 s"), {}),
            outcome(campaign, "fault_free", 0, false_alarms=0, critical_pre=0.75),
        ]
        for o in written:
            f.write_run(o)
        ids = planned_ids(f.record())
        assert ids == ["faulty-00000", "faulty-00001", "faulty-00002", "fault_free-00000", "fault_free-00001"]
        f.merge(ids)
        from_files = [o.row for o in f.outcomes(ids)]
    for p in (tmp_path / "c" / "runs").glob("*.json"):
        p.unlink()
    record, from_parquet = load_rows(tmp_path / "c")
    assert record["campaign"]["name"] == "st"
    assert from_parquet == from_files
    assert [type(r.false_alarms) for r in from_parquet if r.false_alarms is not None] == [int, int]
    assert from_parquet[2].status == "diverged" and from_parquet[2].reason == "flight stall at 31 s"
    timings = (tmp_path / "c" / "timings.csv").read_text().splitlines()
    assert timings[0] == "run_id,total_s" and len(timings) == 5


def test_row_json_round_trip(campaign) -> None:
    r = outcome(campaign, "faulty", 1, triggered=("a",), critical_post_residuals={"a": 2.0}).row
    assert Row.from_json(json.loads(json.dumps(r.to_json()))) == r
    assert Row.from_record(r.to_record()) == r


def test_another_campaign_in_the_folder_is_refused(tmp_path: Path, campaign) -> None:
    with CampaignFolder(tmp_path / "c") as f:
        f.bind(campaign, "fp-1", "code")
    with CampaignFolder(tmp_path / "c") as f, pytest.raises(CampaignError, match="holds campaign 'st'"):
        f.bind(replace(campaign, root_seed=4), "fp-2", "code")


def test_a_second_writer_is_refused(tmp_path: Path) -> None:
    with CampaignFolder(tmp_path / "c"), pytest.raises(CampaignError, match="another campaign process"):
        CampaignFolder(tmp_path / "c").__enter__()
    with CampaignFolder(tmp_path / "c"):  # released on exit
        pass


def test_not_a_campaign_folder(tmp_path: Path) -> None:
    with pytest.raises(CampaignError, match="not a campaign folder"):
        load_rows(tmp_path)
