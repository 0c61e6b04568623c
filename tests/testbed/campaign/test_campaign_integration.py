"""The shipped campaign at a reduced count, end to end: statistics consistent with the rows,
the report rebuilt from stored rows, the same rows on a Dask LocalCluster, and after a
Ctrl-C and a SIGKILL of the main process followed by a resume (none lost, none doubled)."""

from __future__ import annotations

import html
import json
import os
import shutil
import signal
import subprocess
import sys
import time
from dataclasses import replace
from html.parser import HTMLParser
from pathlib import Path

import pytest

from testbed.campaign import CampaignResult, ExecutorConfig, load_campaign, run_campaign
from testbed.campaign.store import load_rows
from testbed.cli import main

ROOT = Path(__file__).resolve().parents[3]
SHIPPED = ROOT / "scenarios" / "campaigns" / "prop_blade_mc.yaml"
REDUCED = {"faulty_runs": 6, "fault_free_runs": 3, "calibration_flights": 4, "fdi_units": 2}
CLI_REDUCED = ["--runs", "6", "--fault-free", "3", "--calibration-flights", "4", "--fdi-units", "2"]
PLANNED = 9

pytestmark = pytest.mark.slow


@pytest.fixture(scope="module")
def reduced():
    return replace(load_campaign(SHIPPED), **REDUCED)


@pytest.fixture(scope="module")
def reference(reduced, tmp_path_factory) -> CampaignResult:
    out = tmp_path_factory.mktemp("reference") / "prop_blade_mc"
    return run_campaign(reduced, out=out, executor=ExecutorConfig(workers=2), progress=False)


class _Tags(HTMLParser):
    """Checks that every opened element is closed in order (void elements excepted)."""

    VOID = frozenset({"meta", "img", "br", "hr", "link", "input"})

    def __init__(self) -> None:
        super().__init__()
        self.stack: list[str] = []
        self.count: dict[str, int] = {}
        self.ids: list[str] = []
        self.hrefs: list[str] = []

    def handle_starttag(self, tag: str, attrs: list[tuple[str, str | None]]) -> None:
        self.count[tag] = self.count.get(tag, 0) + 1
        a = dict(attrs)
        if a.get("id"):
            self.ids.append(a["id"] or "")
        if (a.get("href") or "").startswith("#"):
            self.hrefs.append((a["href"] or "")[1:])
        if a.get("src") is not None:
            assert (a["src"] or "").startswith("data:image/png;base64,"), "plots are embedded"
        if tag not in self.VOID:
            self.stack.append(tag)

    def handle_endtag(self, tag: str) -> None:
        assert self.stack and self.stack[-1] == tag, (tag, self.stack[-5:])
        self.stack.pop()


def test_outputs_validate_and_carry_units(reference: CampaignResult, tmp_path: Path) -> None:
    import jsonschema
    import pyarrow.parquet as pq

    from testbed.campaign.report import PLOTS
    from testbed.data import schema_path

    folder = reference.folder
    schema = json.loads(schema_path("campaign-summary").read_text())
    jsonschema.Draft202012Validator.check_schema(schema)
    stored = json.loads((folder / "summary.json").read_text())
    jsonschema.validate(stored, schema)
    assert stored["schema_version"] == 1
    with pytest.raises(jsonschema.ValidationError):
        jsonschema.validate({**stored, "unknown_key": 1}, schema)

    table = pq.read_table(folder / "rows.parquet")
    units = {f.name: (f.metadata or {}).get(b"unit", b"").decode() for f in table.schema}
    assert all(units.values()), [c for c, u in units.items() if not u]
    times = [c for c in table.column_names if "time" in c or "delay" in c or c in ("onset_s", "flown_s")]
    assert times and all(c.endswith("_s") and units[c] == "s" for c in times), times
    types = {f.name: str(f.type) for f in table.schema}
    assert types["detected"] == types["isolation_correct"] == "bool"
    assert types["triggered"] == "list<element: string>"
    assert types["critical_pre_residuals"].startswith("map<string, double")
    rec = table.to_pylist()[0]
    assert rec["magnitude_unit"] == "1" and isinstance(rec["triggered"], list)  # propeller loss fraction

    page = (folder / "report.html").read_text()
    tags = _Tags()
    tags.feed(page)
    tags.close()
    assert tags.stack == [] and tags.count["img"] == len(PLOTS) and tags.count["table"] >= 5
    assert set(tags.hrefs) <= set(tags.ids) and len(tags.hrefs) >= 5  # contents -> anchored sections


def test_every_axis_of_the_campaign_plots_names_its_unit(
    reference: CampaignResult, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    from testbed.campaign.report import PLOTS, write_report
    from tests.plots import saved_figures

    folder = tmp_path / "report"
    folder.mkdir()
    shutil.copy2(reference.folder / "campaign.json", folder / "campaign.json")
    with saved_figures(monkeypatch) as seen:
        write_report(folder, reference.summary, reference.rows)
    assert seen == {name: [] for name in PLOTS}


#: Run in the page once it has loaded: the page's scroll width, its viewport width, the
#: elements that reach past the viewport's right edge (a table inside its scroll box counts as
#: the box) and the tables that need their box's scroll bar, into a ``<pre id="fit">``.
FIT_SCRIPT = """
window.addEventListener("load", function () {
  var width = document.documentElement.clientWidth, over = [], scrolled = [];
  document.querySelectorAll("body *").forEach(function (e) {
    var box = e.closest("div.wide");
    if (box && box !== e) return;
    var right = e.getBoundingClientRect().right;
    if (right > width + 1) over.push(e.tagName + " to " + Math.round(right) + " px: " + e.textContent.slice(0, 50));
    if (box === e && e.scrollWidth > e.clientWidth + 1) scrolled.push(e.textContent.slice(0, 50));
  });
  var out = document.createElement("pre");
  out.id = "fit";
  out.textContent = JSON.stringify({scroll: document.documentElement.scrollWidth, width: width, over: over, scrolled: scrolled});
  document.body.appendChild(out);
});
"""


def _chromium(chromium: str, profile: Path, *args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [
            chromium,
            "--headless",
            "--no-sandbox",
            "--disable-gpu",
            "--disable-quic",
            "--no-first-run",
            "--disable-background-networking",
            "--disable-component-update",
            "--disable-sync",
            f"--user-data-dir={profile}",
            *args,
        ],
        capture_output=True,
        text=True,
        timeout=120,
        check=True,
    )


def test_report_html_renders_in_headless_chromium(reference: CampaignResult, tmp_path: Path) -> None:
    import json
    import re

    folder = reference.folder
    chromium = shutil.which("chromium") or shutil.which("chromium-browser")
    if chromium is None:
        pytest.skip("no Chromium: `apt-get install chromium` for the screenshot check (docs/outputs.md)")
    shot = tmp_path / "report.png"
    _chromium(
        chromium,
        tmp_path / "profile",
        "--window-size=1200,1600",
        f"--screenshot={shot}",
        (folder / "report.html").as_uri(),
    )
    import matplotlib.image

    pixels = matplotlib.image.imread(shot)[..., :3]
    inked = float((pixels.min(axis=2) < 0.9).mean())
    assert pixels.shape[:2] == (1600, 1200) and inked > 0.03, (
        inked
    )  # text, tables and plots, not a blank page
    # the page fits its width: at a laptop's width every table and plot fits as it is; in a
    # narrow window a wide table scrolls inside its own box, and the page still fits
    page = (folder / "report.html").read_text(encoding="utf-8")
    probe = tmp_path / "fit.html"
    probe.write_text(page.replace("</body>", f"<script>{FIT_SCRIPT}</script></body>"), encoding="utf-8")
    for width in (1200, 800):
        dom = _chromium(
            chromium, tmp_path / "profile", f"--window-size={width},1600", "--dump-dom", probe.as_uri()
        ).stdout
        found = re.search(r'<pre id="fit">(.*?)</pre>', dom, re.S)
        assert found is not None, dom[-500:]
        fit = json.loads(html.unescape(found.group(1)))
        assert fit["width"] > 0.9 * width - 40 and fit["scroll"] <= fit["width"], fit
        assert fit["over"] == [], fit["over"][:5]
        if width == 1200:
            assert fit["scrolled"] == [], fit["scrolled"]


def test_shipped_campaign_at_reduced_count(reference: CampaignResult) -> None:
    rows = reference.rows
    assert [r.run_id for r in rows] == [f"faulty-{i:05d}" for i in range(6)] + [
        f"fault_free-{i:05d}" for i in range(3)
    ]
    assert all(r.status == "ok" for r in rows), [r.reason for r in rows if not r.ok]
    assert {r.unit for r in rows} == {0, 1}
    s = reference.summary
    faulty = [r for r in rows if r.faulty]
    (det,) = s["detection"]
    assert det["n"] == 6 and det["k"] == sum(bool(r.detected) for r in faulty)
    assert sum(b["n"] for b in det["bins"]) == 6
    free = s["false_alarms"]["fault_free"]
    assert free["alarms"] == sum(r.false_alarms for r in rows if not r.faulty)
    assert free["hours"] == pytest.approx(sum(r.exposure_s for r in rows if not r.faulty) / 3600)
    for r in rows:  # the stored critical multipliers reproduce the verdicts at multiplier 1
        assert (r.critical_pre > 1.0) == (r.false_alarms > 0)
        if r.detected:
            assert r.critical_post > 1.0 and r.detection_delay_s >= 0
    (roc,) = s["roc"]
    assert roc["operating_point"]["fpr"] == pytest.approx(
        sum(r.critical_pre > 1 for r in rows if not r.faulty) / 3
    )
    assert 0.0 <= roc["auc"] <= 1.0
    folder = reference.folder
    for name in (
        "rows.parquet",
        "summary.json",
        "report.md",
        "roc.png",
        "delay_ecdf.png",
        "confusion.png",
        "detection_vs_magnitude.png",
        "estimates.png",
    ):
        assert (folder / name).is_file(), name
    cal = json.loads((folder / "calibration.json").read_text())
    assert [u["unit"]["index"] for u in cal["units"]] == [0, 1]
    assert all(u["campaign_flights"]["completed"] == 4 for u in cal["units"])
    assert "## Detection probability" in (folder / "report.md").read_text()
    assert "## Fault estimates" in (folder / "report.md").read_text()


def test_report_rebuilds_from_stored_rows(
    reference: CampaignResult, capsys: pytest.CaptureFixture[str]
) -> None:
    folder = reference.folder
    for name in ("summary.json", "report.md", "roc.png"):
        (folder / name).unlink()
    assert main(["report", str(folder)]) == 0
    assert "detection probability (Wilson 95%)" in capsys.readouterr().out
    assert json.loads((folder / "summary.json").read_text()) == json.loads(json.dumps(reference.summary))
    assert (folder / "roc.png").is_file() and (folder / "report.md").is_file()


def test_dask_local_cluster_gives_identical_rows(reduced, reference: CampaignResult, tmp_path: Path) -> None:
    from distributed import Client, LocalCluster

    with (
        LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=":0") as cluster,
        Client(cluster) as client,
    ):
        result = run_campaign(reduced, out=tmp_path / "dask", client=client, progress=False, report=False)
    assert result.engine.startswith("dask cluster")
    assert result.rows == reference.rows
    assert _calibration(tmp_path / "dask") == _calibration(reference.folder)


def _calibration(folder: Path) -> dict:
    """calibration.json without its wall-clock field."""
    d = json.loads((folder / "calibration.json").read_text())
    for u in d["units"]:
        u.pop("seconds")
    return d


def _default_sigint() -> None:
    # a test suite started in the background (`cmd &`, nohup) ignores SIGINT, and an ignored
    # signal stays ignored across exec: Python would then never raise KeyboardInterrupt
    signal.signal(signal.SIGINT, signal.SIG_DFL)


def _start(out: Path) -> subprocess.Popen[bytes]:
    cmd = [sys.executable, "-m", "testbed.cli", "campaign", str(SHIPPED), *CLI_REDUCED]
    cmd += ["--workers", "1", "--out", str(out), "--quiet", "--no-report"]
    return subprocess.Popen(
        cmd,
        cwd=ROOT,
        start_new_session=True,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        preexec_fn=_default_sigint,
    )


def _wait_for_runs(out: Path, n: int, proc: subprocess.Popen[bytes]) -> None:
    """Until ``n`` runs are stored, with no clock: a loaded machine only makes it slower."""
    while len(list((out / "runs").glob("*.json"))) < n:
        assert proc.poll() is None, proc.communicate()
        time.sleep(0.02)


def _group_gone(pgid: int, timeout: float = 10.0) -> bool:
    t0 = time.monotonic()
    while time.monotonic() - t0 < timeout:
        try:
            os.killpg(pgid, 0)
        except ProcessLookupError:
            return True
        time.sleep(0.1)
    return False


def _stored(out: Path) -> int:
    return len(list((out / "runs").glob("*.json")))


def _frozen_mid_campaign(out: Path, n: int) -> subprocess.Popen[bytes]:
    """A campaign process group stopped (SIGSTOP) with at least ``n`` and fewer than all runs
    stored. On a loaded machine the test may look too late, when every run is stored: then it
    starts again in a fresh folder, so the answer never depends on the machine's speed."""
    for _ in range(20):
        if out.exists():
            shutil.rmtree(out)
        proc = _start(out)
        _wait_for_runs(out, n, proc)
        os.killpg(proc.pid, signal.SIGSTOP)
        if _stored(out) < PLANNED:
            return proc
        os.killpg(proc.pid, signal.SIGCONT)
        proc.communicate(timeout=120)
    raise AssertionError("the campaign finished before it could be stopped, 20 times")


def test_interrupt_kill_and_resume(reduced, reference: CampaignResult, tmp_path: Path) -> None:
    out = tmp_path / "resumed"
    by_id = {r.run_id: r for r in reference.rows}

    # Ctrl-C (SIGINT to the process group, as a terminal sends it): clean stop, exit 130
    proc = _frozen_mid_campaign(out, 2)
    try:
        os.killpg(proc.pid, signal.SIGINT)
        os.killpg(proc.pid, signal.SIGCONT)
        _, err = proc.communicate(timeout=60)
    finally:
        if proc.poll() is None:
            os.killpg(proc.pid, signal.SIGKILL)
    assert proc.returncode == 130, err.decode()
    assert b"run the same command again to resume" in err
    assert not list((out / "runs").glob(".*.tmp"))
    _, merged = load_rows(out)
    files = [json.loads(p.read_text())["row"]["run_id"] for p in (out / "runs").glob("*.json")]
    assert 2 <= len(files) < PLANNED and sorted(r.run_id for r in merged) == sorted(files)
    assert all(r == by_id[r.run_id] for r in merged)  # 1 worker, same rows as 2 workers

    # SIGKILL of the main process mid-campaign: its workers exit too, no file is half-written
    before = len(files)
    proc = _start(out)
    try:
        _wait_for_runs(out, before + 2, proc)
        os.killpg(proc.pid, signal.SIGSTOP)  # nothing more is stored between the look and the kill
        if _stored(out) >= PLANNED:
            pytest.skip("the campaign finished before the kill could land (a loaded machine)")
        os.kill(proc.pid, signal.SIGKILL)
        os.killpg(proc.pid, signal.SIGCONT)  # the stopped workers see their parent gone
        proc.communicate(timeout=30)
    finally:
        gone = _group_gone(proc.pid)
        if not gone:
            os.killpg(proc.pid, signal.SIGKILL)
    assert gone, "worker processes outlived the killed main process"
    stored = [json.loads(p.read_text())["row"] for p in (out / "runs").glob("*.json")]
    assert before + 2 <= len(stored) < PLANNED, "the kill did not land mid-campaign"

    # resume with another worker count: only the missing runs run; the rows equal the reference
    result = run_campaign(reduced, out=out, executor=ExecutorConfig(workers=2), progress=False, report=False)
    assert result.resumed and result.executed == PLANNED - len(stored)
    assert result.rows == reference.rows
    assert sorted(p.stem for p in (out / "runs").glob("*.json")) == sorted(by_id)
    _, merged = load_rows(out)
    assert merged == reference.rows


def test_fewer_runs_on_a_finished_folder_are_refused_unless_forced(
    reference: CampaignResult, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """Regression (issue 28): `--runs 2 --fault-free 0` on a finished folder rewrote its
    summary.json and rows.parquet for 2 runs; the earlier summary was gone."""
    import shutil

    folder = tmp_path / "copy"
    shutil.copytree(reference.folder, folder)
    before = {n: (folder / n).read_bytes() for n in ("summary.json", "rows.parquet", "campaign.json")}
    fewer = ["campaign", str(SHIPPED), "--out", str(folder), "--quiet", "--no-report", *CLI_REDUCED[4:]]
    assert main([*fewer, "--runs", "2", "--fault-free", "0"]) == 2
    err = capsys.readouterr().err.strip()
    assert (
        len(err.splitlines()) == 1
        and "planned with 6 faulty and 3 fault-free runs" in err
        and "--force" in err
    )
    assert {n: (folder / n).read_bytes() for n in before} == before  # nothing rewritten
    # the same plan again resumes (nothing to fly: every run is stored)
    assert main([*fewer, "--runs", "6", "--fault-free", "3", "--json"]) == 0
    again = json.loads(capsys.readouterr().out)["summary"]
    assert again["runs"] == json.loads(before["summary.json"])["runs"]
    assert again["runs"]["planned"] == {"faulty": 6, "fault_free": 3}
    # forced: the summary is rewritten over the two rows of the smaller plan
    assert main([*fewer, "--runs", "2", "--fault-free", "0", "--force", "--json"]) == 0
    forced = json.loads(capsys.readouterr().out)["summary"]
    assert forced["runs"]["planned"] == {"faulty": 2, "fault_free": 0}
