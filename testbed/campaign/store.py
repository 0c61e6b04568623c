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

Stored files are checked, never trusted. A run file holds the SHA-256 of its content and
the fingerprint of its campaign; on a resume, a run file that cannot be read, does not
parse, fails its checksum, holds another run or another campaign's run, or whose row does
not validate, is set aside (renamed ``<run-id>.json.corrupt``, with a note on stderr) and
the run is done again. A damaged ``calibration.json`` is set aside and recalibrated, a
damaged ``campaign.json`` set aside and written anew. Without the lock (``testbed report``)
a damaged run file is an error naming it.
"""

from __future__ import annotations

import fcntl
import json
import os
import re
import tempfile
import time
from collections.abc import Iterable
from dataclasses import fields
from pathlib import Path
from typing import Any

from testbed.config.campaign import Campaign, run_id
from testbed.errors import CampaignError
from testbed.run.cache import (
    Unusable,
    current_umask,
    json_digest,
    note,
    read_checked_json,
    read_json,
    set_aside,
    write_json_atomic,
)
from testbed.run.calibrate.calibration import Calibration, read_calibration

from .rows import Row, RunOutcome

CAMPAIGN_FILE = "campaign.json"
CALIBRATION_FILE = "calibration.json"
RUNS_DIR = "runs"
ROWS_FILE = "rows.parquet"
TIMINGS_FILE = "timings.csv"
LOCK_FILE = ".lock"
#: Suffix of a set-aside (unusable) file.
CORRUPT = ".corrupt"
_RUN_ID = re.compile(r"(faulty|fault_free)-(\d{5})")
_ROW_ADAPTER: Any = None


def _validated_row(d: Any) -> Row:
    """The :class:`Row` of a run file's ``row``, which must be exactly a row's JSON form
    (every field, of its type, nothing else).

    Raises
    ------
    Unusable
        What is wrong, in one line.
    """
    global _ROW_ADAPTER
    from pydantic import TypeAdapter, ValidationError

    if _ROW_ADAPTER is None:
        _ROW_ADAPTER = TypeAdapter(Row)
    if not isinstance(d, dict):
        raise Unusable(f"has no row object (got {type(d).__name__})")
    missing = [f.name for f in fields(Row) if f.name not in d]
    extra = sorted(set(d) - {f.name for f in fields(Row)})
    if missing or extra:
        raise Unusable(
            f"holds a row with {'missing fields ' + str(missing) if missing else ''}"
            f"{' and ' if missing and extra else ''}{'unknown fields ' + str(extra) if extra else ''}"
        )
    try:
        row = _ROW_ADAPTER.validate_python(d)
    except ValidationError as exc:
        first = exc.errors()[0]
        where = ".".join(str(x) for x in first["loc"])
        raise Unusable(f"holds an invalid row ({where}: {first['msg']})") from None
    if not _same(row.to_json(), d):  # nothing was coerced ("1" for 1, 1 for True, ...)
        raise Unusable("holds a row whose values are not of their fields' types")
    return Row.from_json(d)


def _same(a: Any, b: Any) -> bool:
    """``a == b`` for JSON values, with ``1 == 1.0`` but ``1 != True`` and ``nan == nan``."""
    if isinstance(a, bool) or isinstance(b, bool):
        return type(a) is type(b) and a == b
    if isinstance(a, (int, float)) and isinstance(b, (int, float)):
        return a == b or (a != a and b != b)
    if isinstance(a, dict) and isinstance(b, dict):
        return a.keys() == b.keys() and all(_same(a[k], b[k]) for k in a)
    if isinstance(a, (list, tuple)) and isinstance(b, (list, tuple)):
        return len(a) == len(b) and all(_same(x, y) for x, y in zip(a, b, strict=True))
    return type(a) is type(b) and a == b


class CampaignFolder:
    """``results/<campaign>/`` for one campaign; use as a context manager (takes the lock)."""

    def __init__(self, path: Path) -> None:
        self.path = Path(path)
        self.runs = self.path / RUNS_DIR
        self._lock: Any = None
        self._fingerprint: str | None = None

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

    def bind(self, campaign: Campaign, fingerprint: str, code: str, *, force: bool = False) -> bool:
        """Record the campaign in the folder, or check it is the one already there.

        Returns True when the folder already held this campaign (a resume). More runs than
        the folder's plan extend it; fewer would rewrite its summary over fewer rows, so that
        is refused unless ``force``.

        Raises
        ------
        CampaignError
            The folder holds another campaign (other base, seeds, dispersions or code), or a
            larger plan of the same campaign whose summary would shrink (without ``force``).
        """
        path = self.path / CAMPAIGN_FILE
        old = read_json(path)
        if path.exists() and not isinstance(old, dict):
            self._set_aside(path, "does not parse as a campaign record", "written anew")
            old = None
        if old is not None and old.get("fingerprint") != fingerprint:
            what = (
                "the code changed"
                if old.get("campaign_fingerprint") == campaign.fingerprint()
                else (
                    "the campaign differs (base scenario, root seed, calibration flights, faults or dispersions)"
                )
            )
            held = old.get("campaign")
            raise CampaignError(
                f"{self.path} holds campaign '{held.get('name') if isinstance(held, dict) else None}' with fingerprint "
                f"{old.get('fingerprint')}, not {fingerprint}: {what}. Use another --out, or delete the folder."
            )
        if old is not None and not force:
            self._check_plan(old, campaign)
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
        self._fingerprint = fingerprint
        return old is not None

    def _check_plan(self, old: dict[str, Any], campaign: Campaign) -> None:
        """Refuse a plan with fewer runs than the stored one (its summary would shrink)."""
        runs = (old.get("campaign") or {}).get("runs") or {}
        before = (int(runs.get("faulty", 0)), int(runs.get("fault_free", 0)))
        now = (campaign.faulty_runs, campaign.fault_free_runs)
        if now[0] >= before[0] and now[1] >= before[1]:
            return
        has = " and its summary.json" if (self.path / "summary.json").is_file() else ""
        raise CampaignError(
            f"{self.path} holds this campaign planned with {before[0]} faulty and {before[1]} fault-free runs"
            f"{has}; this plan has {now[0]} and {now[1]}, and would rewrite the summary over fewer rows. "
            "Run the same counts (or more) to resume, use another --out, or pass --force"
        )

    def _set_aside(self, path: Path, why: str, then: str) -> None:
        """Rename an unusable file out of the way (we hold the lock), with a note."""
        aside = set_aside(path, CORRUPT)
        note(f"{path} {why}; set aside as {aside.name}; {then}")

    def record(self) -> dict[str, Any]:
        """``campaign.json``, its structure checked."""
        path = self.path / CAMPAIGN_FILE
        if not path.is_file():
            raise CampaignError(f"{self.path}: no {CAMPAIGN_FILE} (not a campaign folder)")
        data: Any = read_json(path)  # None (unreadable) fails the structure check below: TypeError
        try:
            runs = data["campaign"]["runs"]
            ok = isinstance(data["campaign"]["name"], str) and all(
                type(runs[g]) is int and 0 <= runs[g] <= 99_999 for g in ("faulty", "fault_free")
            )
        except (KeyError, TypeError):
            ok = False
        if not ok:
            raise CampaignError(
                f"{path} is damaged (not a campaign record); run the campaign again on this folder to rewrite it"
            )
        return data

    # ----------------------------------------------------------------- calibration
    def calibrations(self, key: str) -> list[Calibration] | None:
        """The stored calibration of every FDI unit (None if missing, of another campaign or
        damaged: a damaged file is set aside, so the campaign calibrates again)."""
        path = self.path / CALIBRATION_FILE
        try:
            data = read_checked_json(path, required=False)
            if data is None or data.get("key") != key:
                return None
            cals = [read_calibration(u) for u in data["units"]]
            if not cals:
                raise ValueError("no FDI unit")
            return cals
        except Unusable as why:
            problem = str(why)
        except (KeyError, TypeError, ValueError, AttributeError) as exc:
            problem = f"is not a calibration record ({type(exc).__name__}: {exc})"
        if self._lock is None:
            raise CampaignError(f"{path} {problem}")
        self._set_aside(path, problem, "calibrating again")
        return None

    def calibration_record(self) -> dict[str, Any] | None:
        """``calibration.json`` as written (for the statistics), or None if it is unusable."""
        try:
            data = read_checked_json(self.path / CALIBRATION_FILE, required=False)
        except Unusable:
            return None
        return data if data is not None and isinstance(data.get("units"), list) else None

    def write_calibration(self, record: dict[str, Any]) -> None:
        write_json_atomic(self.path / CALIBRATION_FILE, record)

    # ----------------------------------------------------------------- runs
    def _files(self) -> list[Path]:
        return sorted(p for p in self.runs.glob("*.json") if not p.name.startswith("."))

    def read_run(self, path: Path) -> RunOutcome:
        """The outcome stored in run file ``path``, checked.

        Raises
        ------
        Unusable
            The file cannot be read or parsed, fails its checksum, holds another run (or a
            run of another campaign, once :meth:`bind` has run), or its row is invalid.
        """
        d = read_checked_json(path, required=False)  # files of earlier versions have no checksum
        if d is None:
            raise Unusable("has disappeared")
        row = _validated_row(d.get("row"))
        if row.run_id != path.stem:
            raise Unusable(f"holds run '{row.run_id}'")
        m = _RUN_ID.fullmatch(row.run_id)
        if m is None or (row.group, row.index) != (m.group(1), int(m.group(2))):
            raise Unusable(
                f"holds a row of group {row.group!r} and index {row.index!r} under id '{row.run_id}'"
            )
        fp = d.get("fingerprint")
        if fp is not None and self._fingerprint is not None and fp != self._fingerprint:
            raise Unusable(f"holds a run of another campaign (fingerprint {fp!r})")
        timing = d.get("timing", {})
        if not isinstance(timing, dict) or not all(
            isinstance(v, (int, float)) and not isinstance(v, bool) for v in timing.values()
        ):
            raise Unusable("holds invalid timings")
        return RunOutcome(row=row, timing=timing)

    def _checked(self, path: Path) -> RunOutcome | None:
        """:meth:`read_run`, with a damaged file set aside (None) under the lock, or an error
        naming it without the lock."""
        try:
            return self.read_run(path)
        except Unusable as why:
            if self._lock is None:
                raise CampaignError(
                    f"{path} {why}: run the campaign again on this folder to redo that run"
                ) from None
            self._set_aside(path, str(why), "the run will be done again")
            return None

    def done(self) -> set[str]:
        """Run ids with a finished, valid file (a damaged one is set aside: see :meth:`read_run`)."""
        return {p.stem for p in self._files() if self._checked(p) is not None}

    def write_run(self, outcome: RunOutcome) -> None:
        """Write one run's file atomically (temporary name, then rename), with a checksum and
        the campaign's fingerprint."""
        rid = outcome.row.run_id
        content: dict[str, Any] = {"row": outcome.row.to_json(), "timing": outcome.timing}
        if self._fingerprint is not None:
            content["fingerprint"] = self._fingerprint
        content["sha256"] = json_digest(content)
        fd, tmp = tempfile.mkstemp(dir=self.runs, prefix=f".{rid}.", suffix=".tmp")
        os.fchmod(fd, 0o666 & ~current_umask())  # mkstemp makes it private: use the user's umask
        try:
            with os.fdopen(fd, "w", encoding="utf-8") as f:
                json.dump(content, f, sort_keys=True)
                f.write("\n")
            os.replace(tmp, self.runs / f"{rid}.json")
        except BaseException:
            Path(tmp).unlink(missing_ok=True)
            raise

    def outcomes(self, ids: Iterable[str] | None = None) -> list[RunOutcome]:
        """Stored runs: those of ``ids`` in that order (missing ones skipped), or every stored
        run in file-name order. Each file is checked (:meth:`read_run`)."""
        paths = self._files() if ids is None else [self.runs / f"{i}.json" for i in ids]
        out = []
        for p in paths:
            if not p.is_file():
                continue
            o = self._checked(p)
            if o is not None:
                out.append(o)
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
    if cf.runs.is_dir() and any(cf._files()):
        return record, [o.row for o in cf.outcomes(ids)]
    rows_path = Path(folder) / ROWS_FILE
    if not rows_path.is_file():
        raise CampaignError(f"{folder}: no stored rows (runs/ and {ROWS_FILE} are missing)")
    import pyarrow.parquet as pq

    wanted = set(ids)
    recs = pq.read_table(rows_path).to_pylist()
    return record, [Row.from_record(r) for r in recs if r["run_id"] in wanted]
