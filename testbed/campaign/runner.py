"""Run a campaign end to end: folder, calibration, runs, merge, statistics, report.

    campaign --CampaignFolder.bind--> campaign.json (resume check)
             --calibration_flight x units x N (engine)--> pooled thresholds per FDI unit
             --sensitivity_task per unit--> calibration.json (once)
             --run_one x runs not yet stored (engine)--> runs/<run-id>.json as each finishes
             --merge--> rows.parquet --campaign_summary--> summary.json --report--> report.md, PNGs

Interrupting (Ctrl-C) stops the engine, merges the rows finished so far and re-raises
:class:`KeyboardInterrupt`; running the same campaign on the same folder again resumes.
"""

from __future__ import annotations

import hashlib
import sys
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from testbed.config.binding import binding_digest
from testbed.config.campaign import Campaign, ExecutorConfig, run_id
from testbed.errors import SimulationError
from testbed.run.cache import code_version, write_json_atomic
from testbed.run.calibrate.calibration import Calibration
from testbed.run.calibrate.observers import ObserverCalibration

from .calibration import (
    CalibrationFlight,
    calibration_flight,
    calibration_record,
    identification_failure,
    identify_task,
    observer_task,
    pooled_calibration,
    sensitivity_task,
    threshold_flights,
    with_sensitivity,
)
from .execute import Crashed, Engine, make_engine
from .rows import Row, RunOutcome, failed_row, run_one
from .stats import campaign_summary, format_summary
from .store import CampaignFolder

SUMMARY_FILE = "summary.json"
#: Campaign modules whose code shapes a row (a change invalidates stored rows).
ROW_MODULES = (
    "campaign/setup.py",
    "campaign/calibration.py",
    "campaign/critical.py",
    "campaign/rows.py",
    "config/campaign.py",
    "config/dispersion.py",
)

Log = Callable[[str], None]


def campaign_code_version() -> str:
    """The pipeline's code version plus the campaign modules that shape a row."""
    h = hashlib.sha256(code_version().encode())
    from fdi.resources import package_dir

    here = package_dir("testbed")
    for name in ROW_MODULES:
        h.update((here / name).read_bytes())
    return h.hexdigest()[:16]


@dataclass
class CampaignResult:
    """What :func:`run_campaign` did."""

    campaign: Campaign
    folder: Path
    rows: list[Row]
    summary: dict[str, Any]
    resumed: bool
    executed: int  #: runs executed by this call (the others were already stored)
    engine: str
    timings: dict[str, float] = field(default_factory=dict)  #: wall-clock seconds per phase

    def rows_frame(self) -> Any:
        """The rows as a pandas DataFrame (the columns of ``rows.parquet``)."""
        from .rows import rows_table

        return rows_table(self.rows).to_pandas()


def _bar(total: int, initial: int, desc: str, enabled: bool) -> Any:
    from fdi.progress import progress_bar

    return progress_bar(
        total=total,
        initial=initial,
        desc=desc,
        unit="run",
        disable=not enabled,
        dynamic_ncols=True,
        file=sys.stderr,
        smoothing=0.1,
    )


def _calibrate(
    campaign: Campaign, engine: Engine, folder: CampaignFolder, key: str, progress: bool, log: Log
) -> list[Calibration]:
    cals = folder.calibrations(key)
    if cals is not None:
        log(f"calibration: stored ({len(cals)} FDI unit(s))")
        return cals
    k = campaign.fdi_units
    ident: dict[int, dict[str, Any]] = {}
    if campaign.base.fdi.identify is not None:
        fit = campaign.base.fdi.identify.fit_flights
        log(f"identification: {k} FDI unit(s), each on its first {fit} calibration flights")
        with _bar(k, 0, "identification", progress) as bar:
            for u, res in engine.imap(identify_task, (campaign,), [(u,) for u in range(k)]):
                if isinstance(res, Crashed):
                    raise SimulationError(f"an identification task crashed its worker: {res.reason}")
                if "failure" in res:
                    raise identification_failure(u, res)
                ident[u] = res
                bar.update(1)
        for u in range(k):
            report = ident[u].get("report")
            for remark in report.notes if report is not None else ():
                log(f"identification: FDI unit {u}: warning: {remark}")
    observers: dict[int, ObserverCalibration] = {}
    if campaign.base.fdi.observer is not None:
        log(f"observers: {k} FDI unit(s), each designed on its calibration flight 0")
        with _bar(k, 0, "observers", progress) as bar:
            jobs = [(u, ident.get(u, {}).get("parameters")) for u in range(k)]
            for u, res in engine.imap(observer_task, (campaign,), jobs):
                if isinstance(res, Crashed):
                    raise SimulationError(f"an observer-design task crashed its worker: {res.reason}")
                if isinstance(res, dict):
                    raise identification_failure(u, res)
                observers[u] = res
                bar.update(1)
        for u in range(k):
            log(
                f"observers: FDI unit {u}: {len(observers[u].used)} of {len(observers[u].residuals)} "
                "dynamic generators closed by output injection"
            )
    span = threshold_flights(campaign)
    log(f"calibration: {k} FDI unit(s) x {len(span)} dispersed fault-free flights")
    flights: dict[int, list[CalibrationFlight]] = {u: [] for u in range(k)}
    tasks = [(u, j, ident.get(u, {}).get("parameters"), observers.get(u)) for u in range(k) for j in span]
    with _bar(len(tasks), 0, "calibration", progress) as bar:
        for _, flight in engine.imap(calibration_flight, (campaign,), tasks):
            if isinstance(flight, Crashed):
                raise SimulationError(f"a calibration flight crashed its worker: {flight.reason}")
            flights[flight.unit].append(flight)
            bar.update(1)
    pooled = []
    for u in range(k):
        flights[u].sort(key=lambda f: f.index)
        pooled.append(
            pooled_calibration(
                campaign,
                flights[u],
                key=f"{key}-unit{u}",
                unit=u,
                identification=ident.get(u),
                observers=observers.get(u),
            )
        )
        for w in pooled[-1].sequential.warnings if pooled[-1].sequential is not None else ():
            log(f"calibration: FDI unit {u}: warning: {w}")
    firsts = [next(f.index for f in flights[u] if f.failure is None) for u in range(k)]
    log(f"fault sensitivity: emulated faults on one calibration flight per unit ({k})")
    sens: dict[int, dict[str, dict[str, float]]] = {}
    for u, res in engine.imap(sensitivity_task, (campaign,), [(u, firsts[u], pooled[u]) for u in range(k)]):
        if isinstance(res, Crashed):
            raise SimulationError(f"the fault-sensitivity task crashed its worker: {res.reason}")
        sens[u] = res
    cals = [with_sensitivity(pooled[u], sens[u]) for u in range(k)]
    records = [calibration_record(cals[u], flights[u], campaign.unit(u)) for u in range(k)]
    folder.write_calibration({"key": key, "units": records})
    return cals


def run_campaign(
    campaign: Campaign,
    *,
    out: Path | None = None,
    executor: ExecutorConfig | None = None,
    client: Any = None,
    progress: bool = True,
    report: bool = True,
    log: Log | None = None,
    force: bool = False,
) -> CampaignResult:
    """Run (or resume) ``campaign`` into ``out`` (default ``results/<name>/``).

    ``executor`` overrides the campaign's executor setting; ``client`` runs on an existing
    Dask client instead. ``force`` accepts fewer runs than the folder's stored plan (the
    summary is then rewritten over the rows of the new plan).

    Raises
    ------
    CampaignError
        The folder holds another campaign, a larger plan of this one (without ``force``), or
        another process is writing to it.
    SimulationError
        Fewer than half of the calibration flights could be flown.
    KeyboardInterrupt
        After Ctrl-C, once the finished rows are merged (re-run to resume).
    """
    say = log or (lambda msg: None)
    folder_path = Path(out) if out is not None else Path("results") / campaign.name
    code = campaign_code_version()
    key = campaign.fingerprint(code, binding_digest(campaign.base.model))
    t0 = time.perf_counter()
    timings: dict[str, float] = {}
    with CampaignFolder(folder_path) as folder:
        resumed = folder.bind(campaign, key, code, force=force)
        planned = [run_id(g, i) for g, i in campaign.run_keys()]
        done = folder.done()
        todo = [(g, i) for g, i in campaign.run_keys() if run_id(g, i) not in done]
        n_done = len(planned) - len(todo)
        say(
            f"campaign {campaign.name}: {len(planned)} runs ({campaign.faulty_runs} faulty, "
            f"{campaign.fault_free_runs} fault-free), root seed {campaign.root_seed}; "
            + (f"resuming: {n_done} stored, {len(todo)} to run" if resumed else "new folder")
            + f"; {folder_path}"
        )
        executed = 0
        failures = sum(not o.row.ok for o in folder.outcomes(i for i in planned if i in done))
        interrupted = False
        engine = make_engine(executor or campaign.executor, client=client) if todo else None
        description = engine.description if engine is not None else "none (every run is stored)"
        say(f"executor: {description}")
        try:
            t1 = time.perf_counter()
            timings["engine"] = t1 - t0
            if engine is not None:
                cals = _calibrate(campaign, engine, folder, key, progress, say)
            t2 = time.perf_counter()
            timings["calibration"] = t2 - t1
            if engine is not None:
                with _bar(len(planned), n_done, campaign.name, progress) as bar:
                    bar.set_postfix(failures=failures)
                    for j, res in engine.imap(run_one, (campaign, tuple(cals)), todo):
                        if isinstance(res, Crashed):
                            g, i = todo[j]
                            res = RunOutcome(failed_row(campaign, g, i, "crashed", res.reason), {})
                        folder.write_run(res)
                        executed += 1
                        failures += not res.row.ok
                        bar.update(1)
                        bar.set_postfix(failures=failures)
            timings["runs"] = time.perf_counter() - t2
        except KeyboardInterrupt:
            interrupted = True
        finally:
            if engine is not None:
                engine.close()
        t3 = time.perf_counter()
        folder.merge(planned)
        record = folder.record()
        rows = [o.row for o in folder.outcomes(planned)]
        if interrupted:
            say(
                f"interrupted: {len(rows)} of {len(planned)} runs stored; run the same command again to resume"
            )
            raise KeyboardInterrupt
        summary = campaign_summary(record, rows, folder.calibration_record())
        write_json_atomic(folder.path / SUMMARY_FILE, summary)
        if report:
            from .report import write_report

            write_report(folder.path, summary, rows)
        timings["merge_and_report"] = time.perf_counter() - t3
        timings["total"] = time.perf_counter() - t0
    return CampaignResult(
        campaign=campaign,
        folder=folder_path,
        rows=rows,
        summary=summary,
        resumed=resumed,
        executed=executed,
        engine=description,
        timings=timings,
    )


def rebuild(folder: Path, *, report: bool = True) -> dict[str, Any]:
    """Recompute ``summary.json`` (and the report) of a campaign folder from its stored rows."""
    from .store import load_rows

    record, rows = load_rows(folder)
    summary = campaign_summary(record, rows, CampaignFolder(folder).calibration_record())
    write_json_atomic(Path(folder) / SUMMARY_FILE, summary)
    if report:
        from .report import write_report

        write_report(Path(folder), summary, rows)
    return summary


__all__ = ["CampaignResult", "campaign_code_version", "format_summary", "rebuild", "run_campaign"]
