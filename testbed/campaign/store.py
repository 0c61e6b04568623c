"""A campaign folder on disk: one file per finished run, resumable, merged at the end.

Layout of ``results/<campaign>/``::

    campaign.json        the resolved campaign, its fingerprint and the code version
    calibration.json     every FDI unit's thresholds (written once, atomically)
    runs/<run-id>.json   one per finished run: its row and its wall-clock timings
    rows.parquet         every planned row, merged (deterministic: no timings)
    timings.csv          wall-clock timings per run
    summary.json, report.md, *.png     statistics and report (testbed.campaign.report)

Every file is written under a temporary name in its own folder and renamed when complete,
so an interrupted campaign (Ctrl-C, SIGKILL, a power cut of the process) leaves whole files
only. A run's file is named by its run id: re-running the same command skips the runs whose
file exists, so a run is never executed twice to completion nor counted twice. The folder
is locked (``flock``) while a campaign writes to it; the lock dies with its process.
"""

from __future__ import annotations

import fcntl
import json
import os
import tempfile
import time
from collections.abc import Iterable
from pathlib import Path
from typing import Any

from testbed.config.campaign import Campaign, run_id
from testbed.errors import CampaignError
from testbed.run.cache import current_umask, read_json, write_json_atomic
from testbed.run.calibration import Calibration

from .rows import Row, RunOutcome

CAMPAIGN_FILE = "campaign.json"
CALIBRATION_FILE = "calibration.json"
RUNS_DIR = "runs"
ROWS_FILE = "rows.parquet"
TIMINGS_FILE = "timings.csv"
LOCK_FILE = ".lock"


class CampaignFolder:
    """``results/<campaign>/`` for one campaign; use as a context manager (takes the lock)."""

    def __init__(self, path: Path) -> None:
        self.path = Path(path)
        self.runs = self.path / RUNS_DIR
        self._lock: Any = None

    # ----------------------------------------------------------------- lifecycle
    def __enter__(self) -> CampaignFolder:
        self.runs.mkdir(parents=True, exist_ok=True)
        f = open(self.path / LOCK_FILE, "a+")  # held until __exit__
        try:
            fcntl.flock(f, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            f.close()
            raise CampaignError(f"{self.path}: another campaign process is writing to this folder") from None
        self._lock = f
        for stale in self.runs.glob(".*.tmp"):  # left by a killed writer; we hold the lock
            stale.unlink(missing_ok=True)
        return self

    def __exit__(self, *exc: object) -> None:
        if self._lock is not None:
            fcntl.flock(self._lock, fcntl.LOCK_UN)
            self._lock.close()
            self._lock = None

    def bind(self, campaign: Campaign, fingerprint: str, code: str) -> bool:
        """Record the campaign in the folder, or check it is the one already there.

        Returns True when the folder already held this campaign (a resume).

        Raises
        ------
        CampaignError
            The folder holds another campaign (other base, seeds, dispersions or code).
        """
        path = self.path / CAMPAIGN_FILE
        old = read_json(path)
        if old is not None and old.get("fingerprint") != fingerprint:
            what = (
                "the code changed"
                if old.get("campaign_fingerprint") == campaign.fingerprint()
                else (
                    "the campaign differs (base scenario, root seed, calibration flights, faults or dispersions)"
                )
            )
            raise CampaignError(
                f"{self.path} holds campaign '{old.get('campaign', {}).get('name')}' with fingerprint "
                f"{old.get('fingerprint')}, not {fingerprint}: {what}. Use another --out, or delete the folder."
            )
        write_json_atomic(
            path,
            {
                "fingerprint": fingerprint,
                "campaign_fingerprint": campaign.fingerprint(),
                "code_version": code,
                "created": old.get("created") if old else time.strftime("%Y-%m-%dT%H:%M:%S"),
                "campaign": campaign.to_dict(),
            },
        )
        return old is not None

    def record(self) -> dict[str, Any]:
        data = read_json(self.path / CAMPAIGN_FILE)
        if data is None:
            raise CampaignError(f"{self.path}: no {CAMPAIGN_FILE} (not a campaign folder)")
        return data

    # ----------------------------------------------------------------- calibration
    def calibrations(self, key: str) -> list[Calibration] | None:
        """The stored calibration of every FDI unit (None if missing or of another campaign)."""
        data = read_json(self.path / CALIBRATION_FILE)
        if data is None or data.get("key") != key:
            return None
        return [Calibration.from_json(u) for u in data["units"]]

    def write_calibration(self, record: dict[str, Any]) -> None:
        write_json_atomic(self.path / CALIBRATION_FILE, record)

    # ----------------------------------------------------------------- runs
    def done(self) -> set[str]:
        """Run ids with a finished file."""
        return {p.stem for p in self.runs.glob("*.json") if not p.name.startswith(".")}

    def write_run(self, outcome: RunOutcome) -> None:
        """Write one run's file atomically (temporary name, then rename)."""
        rid = outcome.row.run_id
        fd, tmp = tempfile.mkstemp(dir=self.runs, prefix=f".{rid}.", suffix=".tmp")
        os.fchmod(fd, 0o666 & ~current_umask())  # mkstemp makes it private: use the user's umask
        try:
            with os.fdopen(fd, "w", encoding="utf-8") as f:
                json.dump({"row": outcome.row.to_json(), "timing": outcome.timing}, f, sort_keys=True)
                f.write("\n")
            os.replace(tmp, self.runs / f"{rid}.json")
        except BaseException:
            Path(tmp).unlink(missing_ok=True)
            raise

    def outcomes(self, ids: Iterable[str] | None = None) -> list[RunOutcome]:
        """Stored runs: those of ``ids`` in that order (missing ones skipped), or every stored
        run in file-name order."""
        if ids is None:
            paths = sorted(p for p in self.runs.glob("*.json") if not p.name.startswith("."))
        else:
            paths = [self.runs / f"{i}.json" for i in ids]
        out = []
        for p in paths:
            try:
                d = json.loads(p.read_text(encoding="utf-8"))
            except FileNotFoundError:
                continue
            row = Row.from_json(d["row"])
            if row.run_id != p.stem:
                raise CampaignError(f"{p}: holds run '{row.run_id}'")
            out.append(RunOutcome(row=row, timing=d.get("timing", {})))
        return out

    def merge(self, ids: Iterable[str]) -> Path:
        """Write ``rows.parquet`` and ``timings.csv`` from the stored runs of ``ids``."""
        import pandas as pd

        from testbed.tables import write_parquet

        from .rows import rows_table

        outcomes = self.outcomes(ids)
        target = self.path / ROWS_FILE
        write_parquet(rows_table([o.row for o in outcomes]), target)
        keys = sorted({k for o in outcomes for k in o.timing})
        tdf = pd.DataFrame(  # wall-clock seconds: every time column ends in _s
            [{"run_id": o.row.run_id, **{f"{k}_s": v for k, v in o.timing.items()}} for o in outcomes],
            columns=["run_id", *(f"{k}_s" for k in keys)],
        )
        ttmp = self.path / f".{TIMINGS_FILE}.{os.getpid()}.tmp"
        tdf.to_csv(ttmp, index=False)
        os.replace(ttmp, self.path / TIMINGS_FILE)
        return target


def planned_ids(record: dict[str, Any]) -> list[str]:
    """Run ids planned by a stored ``campaign.json``."""
    runs = record["campaign"]["runs"]
    return [run_id("faulty", i) for i in range(runs["faulty"])] + [
        run_id("fault_free", i) for i in range(runs["fault_free"])
    ]


def load_rows(folder: Path) -> tuple[dict[str, Any], list[Row]]:
    """(campaign record, planned rows) of a campaign folder: from the run files when present,
    else from ``rows.parquet``."""
    cf = CampaignFolder(folder)
    record = cf.record()
    ids = planned_ids(record)
    if cf.runs.is_dir() and any(cf.runs.glob("*.json")):
        return record, [o.row for o in cf.outcomes(ids)]
    rows_path = Path(folder) / ROWS_FILE
    if not rows_path.is_file():
        raise CampaignError(f"{folder}: no stored rows (runs/ and {ROWS_FILE} are missing)")
    import pyarrow.parquet as pq

    wanted = set(ids)
    recs = pq.read_table(rows_path).to_pylist()
    return record, [Row.from_record(r) for r in recs if r["run_id"] in wanted]
