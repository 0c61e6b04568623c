"""One run of a campaign -> one :class:`Row` of metrics (no results folder).

:func:`run_one` is the worker task. It draws the run (:meth:`Campaign.draw`), flies it,
evaluates the worker's bank with the parameter errors of the run's FDI unit, and scores it
with the pipeline's own scoring path (:func:`testbed.run.pipeline.score_flight`: detection,
isolation with the direction check, :meth:`testbed.run.RunResult.verdict`) against that
unit's calibration, so a campaign run and a single run of the same flight agree. Besides the scores at the calibrated thresholds, the row keeps each
residual's critical threshold multipliers (:mod:`testbed.campaign.critical`) so that the
ROC can be recomputed at any multiplier from the rows alone.

A run that diverges is a row with ``status="diverged"`` and the divergence as its reason; a
run whose evaluation raises is a row with ``status="error"`` and the exception, so one bad
run never stops a campaign. A row holds nothing that depends on the machine or the clock
(wall times travel separately), so the same root seed gives the same rows.
"""

from __future__ import annotations

import time
import traceback
from collections.abc import Sequence
from dataclasses import asdict, dataclass, field, fields
from typing import Any, Literal, get_args

from testbed.config import Scenario
from testbed.config.campaign import Campaign, Group, RunDraw
from testbed.run import RunResult
from testbed.run.calibrate.calibration import Calibration
from testbed.run.flights import fly_flight
from testbed.run.isolate.isolation import isolation_verdict
from testbed.run.pipeline import score_flight, unit_of

from .critical import critical_multipliers, sequential_multipliers
from .setup import worker_setup

Status = Literal["ok", "diverged", "error", "crashed"]
STATUSES: tuple[str, ...] = get_args(Status)


@dataclass(frozen=True)
class Row:
    """The metrics of one run. Times in s on the log clock; magnitudes in the fault kind's unit."""

    run_id: str
    group: str  #: "faulty" or "fault_free"
    index: int
    unit: int  #: the FDI unit that scored the run
    status: str  #: one of :data:`STATUSES`
    reason: str  #: why the run is not "ok"
    flight_seed: int
    parameter_seed: int
    family: str | None  #: "kind:target" of the injected fault
    fault_kind: str | None
    fault_target: str | None
    magnitude: float | None
    onset_s: float | None
    wind_north: float
    wind_east: float
    turbulence: str  #: level
    turbulence_w20: float  #: Dryden intensity: wind speed at 20 ft [m/s], 0 when off
    parameter_error: float
    bias_scale: float
    noise_scale: float
    flown_s: float | None = None  #: logged flight time
    exposure_s: float | None = None  #: monitored time in which an alarm is false
    detected: bool | None = None
    detection_time_s: float | None = None
    detection_delay_s: float | None = None
    false_alarms: int | None = None  #: alarms (rising edges, residuals and validity checks) before onset
    first_false_alarm_s: float | None = None
    triggered: tuple[str, ...] = ()  #: residuals that alarmed, in order of first alarm
    validity: tuple[str, ...] = ()  #: data-validity alarms, "validity:<check>:<sensor>", by first alarm
    injected: tuple[str, ...] = ()  #: hypotheses of the injected fault
    injected_components: tuple[str, ...] = ()
    candidates: tuple[str, ...] = ()  #: diagnosed hypotheses
    components: tuple[str, ...] = ()  #: their components
    isolation_rule: str = ""
    isolation_time_s: float | None = None
    isolation_correct: bool | None = None
    structural_candidates: tuple[str, ...] = ()  #: the structural rules' candidates, before estimation
    structural_correct: bool | None = None  #: ... and whether they alone isolated correctly
    estimate_hypothesis: str | None = None  #: the best-fitting hypothesis of fault estimation
    estimate_label: str | None = None
    estimate: float | None = None  #: its fault parameter, in the fault kind's unit
    estimate_std: float | None = None  #: interval: estimate +- 1.96 std
    estimate_settled: float | None = None  #: when the estimate settled [s]
    estimate_margin: float | None = None  #: its cost margin over the next hypothesis
    critical_pre: float | None = None  #: largest multiplier with an alarm before the onset
    critical_post: float | None = None  #: largest multiplier with an alarm from the onset on
    critical_pre_residuals: dict[str, float] = field(default_factory=dict)
    critical_post_residuals: dict[str, float] = field(default_factory=dict)

    @property
    def ok(self) -> bool:
        return self.status == "ok"

    @property
    def faulty(self) -> bool:
        return self.group == "faulty"

    def to_json(self) -> dict[str, Any]:
        d = asdict(self)
        for k, v in d.items():
            if isinstance(v, tuple):
                d[k] = list(v)
        return d

    @classmethod
    def from_json(cls, d: dict[str, Any]) -> Row:
        missing = [f.name for f in fields(cls) if f.name not in d]
        if missing:
            from testbed.errors import CampaignError

            raise CampaignError(
                f"stored run '{d.get('run_id', '?')}' lacks {', '.join(missing)}: it was written by another "
                "version of the testbed; run the campaign again into a new folder"
            )
        kw: dict[str, Any] = {}
        for f in fields(cls):
            v = d[f.name]
            kw[f.name] = tuple(v) if isinstance(v, list) else v
        return cls(**kw)

    def to_record(self) -> dict[str, Any]:
        """One record of ``rows.parquet``: lists and mappings kept native (:func:`rows_table`)."""
        rec = self.to_json()
        rec["magnitude_unit"] = magnitude_unit(self.fault_kind, self.fault_target)
        return rec

    @classmethod
    def from_record(cls, rec: dict[str, Any]) -> Row:
        """The row of a ``rows.parquet`` record (Arrow maps arrive as lists of pairs)."""
        d = {f.name: rec[f.name] for f in fields(cls)}
        for name in MAP_COLUMNS:
            if isinstance(d[name], list):
                d[name] = dict(d[name])
        return cls.from_json(d)


#: Row fields that are mappings (Arrow ``map<string, double>`` in ``rows.parquet``).
MAP_COLUMNS = frozenset(f.name for f in fields(Row) if str(f.type).startswith("dict"))

_ARROW_TYPES = {
    "str": "string",
    "str | None": "string",
    "int": "int64",
    "int | None": "int64",
    "float": "float64",
    "float | None": "float64",
    "bool | None": "bool",
    "tuple[str, ...]": "list<string>",
    "dict[str, float]": "map<string, double>",
}
_THRESHOLD_MULTIPLIER = "1"  # in units of the calibrated threshold
#: ``rows.parquet`` column -> (unit, description); "1" a ratio or count, "-" a label or flag.
ROW_FIELDS: dict[str, tuple[str, str]] = {
    "run_id": ("-", "run id: group and index"),
    "group": ("-", "faulty or fault_free"),
    "index": ("1", "index of the run in its group"),
    "unit": ("1", "the FDI unit that scored the run"),
    "status": ("-", "ok, diverged, error or crashed"),
    "reason": ("-", "why the run is not ok"),
    "flight_seed": ("1", "seed of the flight"),
    "parameter_seed": ("1", "seed of the FDI unit's parameter errors"),
    "family": ("-", "kind:target of the injected fault"),
    "fault_kind": ("-", "fault kind"),
    "fault_target": ("-", "fault target"),
    "magnitude": ("see magnitude_unit", "fault magnitude, in the fault kind's unit"),
    "magnitude_unit": ("-", "unit of magnitude for this row's fault kind"),
    "onset_s": ("s", "fault onset on the log clock"),
    "wind_north": ("m/s", "mean wind, north component"),
    "wind_east": ("m/s", "mean wind, east component"),
    "turbulence": ("-", "Dryden turbulence level"),
    "turbulence_w20": ("m/s", "Dryden intensity: wind speed at 20 ft, 0 when off"),
    "parameter_error": ("1", "relative FDI parameter error bound"),
    "bias_scale": ("1", "scale of every sensor turn-on bias"),
    "noise_scale": ("1", "scale of every sensor noise"),
    "flown_s": ("s", "logged flight time"),
    "exposure_s": ("s", "monitored time in which an alarm is false"),
    "detected": ("-", "an alarm from the onset on (faulty runs)"),
    "detection_time_s": ("s", "first alarm from the onset on"),
    "detection_delay_s": ("s", "detection time minus onset"),
    "false_alarms": ("1", "alarms (rising edges, all residuals and validity checks) before the onset"),
    "first_false_alarm_s": ("s", "first false alarm"),
    "triggered": ("-", "residuals that alarmed, in order of first alarm"),
    "validity": ("-", "data-validity alarms validity:<check>:<sensor>, in order of first alarm"),
    "injected": ("-", "isolation hypotheses of the injected fault"),
    "injected_components": ("-", "components of the injected fault"),
    "candidates": ("-", "diagnosed hypotheses"),
    "components": ("-", "components of the diagnosed hypotheses"),
    "isolation_rule": ("-", "how the diagnosis was reached"),
    "isolation_time_s": ("s", "time the diagnosis settled"),
    "isolation_correct": ("-", "the diagnosis names the injected component only"),
    "structural_candidates": ("-", "hypotheses of the structural rules alone, before fault estimation"),
    "structural_correct": ("-", "the structural rules alone name the injected component only"),
    "estimate_hypothesis": ("-", "hypothesis of the reported fault estimate"),
    "estimate_label": ("-", "what the estimate measures (e.g. blade damage)"),
    "estimate": ("fault parameter", "estimated fault magnitude, in the unit of the injected magnitude"),
    "estimate_std": ("fault parameter", "standard deviation of the estimate (interval: +- 1.96 std)"),
    "estimate_settled": ("s", "time from which the estimate stays in its interval"),
    "estimate_margin": ("-", "correlation-scaled margin of the best hypothesis over the next"),
    "critical_pre": (_THRESHOLD_MULTIPLIER, "largest threshold multiplier with an alarm before the onset"),
    "critical_post": (_THRESHOLD_MULTIPLIER, "largest threshold multiplier with an alarm from the onset on"),
    "critical_pre_residuals": (_THRESHOLD_MULTIPLIER, "residual -> its critical multiplier before the onset"),
    "critical_post_residuals": (_THRESHOLD_MULTIPLIER, "residual -> its critical multiplier after the onset"),
}


def magnitude_unit(kind: str | None, target: str | None) -> str | None:
    """The unit of a fault kind's magnitude on a target (None for a fault-free run)."""
    if kind is None:
        return None
    from types import SimpleNamespace

    from testbed.truth.log import fault_unit

    try:
        return fault_unit(SimpleNamespace(kind=kind, target=target or ""))  # type: ignore[arg-type]
    except KeyError:
        return None


def arrow_schema() -> Any:
    """The Arrow schema of ``rows.parquet``: native lists, maps and booleans, a unit on every column."""
    import pyarrow as pa

    kinds = {
        "string": pa.string(),
        "int64": pa.int64(),
        "float64": pa.float64(),
        "bool": pa.bool_(),
        "list<string>": pa.list_(pa.string()),
        "map<string, double>": pa.map_(pa.string(), pa.float64()),
    }
    types = {f.name: kinds[_ARROW_TYPES[str(f.type)]] for f in fields(Row)}
    types["magnitude_unit"] = pa.string()
    order = [f.name for f in fields(Row)]
    order.insert(order.index("magnitude") + 1, "magnitude_unit")
    return pa.schema(
        [
            pa.field(n, types[n], metadata={"unit": ROW_FIELDS[n][0], "description": ROW_FIELDS[n][1]})
            for n in order
        ]
    )


def rows_table(rows: Sequence[Row]) -> Any:
    """The rows as an Arrow table with :func:`arrow_schema`."""
    import pyarrow as pa

    schema = arrow_schema()
    records = [r.to_record() for r in rows]
    for rec in records:
        for name in MAP_COLUMNS:
            rec[name] = sorted(rec[name].items())
    return pa.Table.from_pylist(records, schema=schema)


@dataclass(frozen=True)
class RunOutcome:
    """What a run task returns: the row and its wall-clock timings (kept apart)."""

    row: Row
    timing: dict[str, float]


def _draw_fields(draw: RunDraw, scenario: Scenario) -> dict[str, Any]:
    fam = draw.family
    w = scenario.truth.wind
    return {
        "run_id": draw.run_id,
        "group": draw.group,
        "index": draw.index,
        "unit": draw.unit,
        "flight_seed": draw.flight_seed,
        "parameter_seed": draw.parameter_seed,
        "family": fam.label if fam else None,
        "fault_kind": fam.kind if fam else None,
        "fault_target": fam.target if fam else None,
        "magnitude": draw.magnitude,
        "onset_s": draw.onset,
        "wind_north": w.north,
        "wind_east": w.east,
        "turbulence": scenario.truth.turbulence.level,
        "turbulence_w20": scenario.truth.turbulence.resolved[0] if scenario.truth.turbulence.enabled else 0.0,
        "parameter_error": draw.parameter_error,
        "bias_scale": draw.bias_scale,
        "noise_scale": draw.noise_scale,
    }


def failed_row(campaign: Campaign, group: Group, index: int, status: Status, reason: str) -> Row:
    """A row for a run that produced no scores."""
    draw = campaign.draw(group, index)
    return Row(status=status, reason=reason, **_draw_fields(draw, campaign.scenario(draw)))


def _score(result: RunResult, draw: RunDraw, scenario: Scenario, calibration: Calibration) -> Row:
    log = result.log
    assert log is not None
    policy = scenario.fdi.thresholds
    score_flight(result)
    det, ratios, iso = result.detection, result.ratios, result.isolation
    assert det is not None and iso is not None
    est = result.estimation.to_json() if result.estimation is not None else {}
    best = est.get("best") or {}
    structural = result.estimation.structural if result.estimation is not None else None
    if policy.sequential is not None:
        pre, post = sequential_multipliers(log.time, ratios, live_from=policy.live_from, onset=scenario.onset)
    else:
        pre, post = critical_multipliers(
            log.time, ratios, policy.filter, live_from=policy.live_from, onset=scenario.onset
        )
    injected = [h for f in result.injected() for h in f["hypotheses"]]
    by_name = {h.name: h for h in result.hypotheses}
    verdict = result.verdict()
    false_times = [
        t
        for d in (*det.residuals, *det.validity)
        for t in d.alarm_times
        if det.onset is None or t < det.onset - 1e-9
    ]
    trig = sorted(
        (d for d in det.residuals if d.first_alarm is not None), key=lambda d: (d.first_alarm, d.name)
    )
    return Row(
        status="ok",
        reason="",
        **_draw_fields(draw, scenario),
        flown_s=float(log.time[-1]),
        exposure_s=round(det.false_alarm_window, 9),
        detected=det.detected if scenario.faults else None,
        detection_time_s=det.detection_time,
        detection_delay_s=det.detection_delay,
        false_alarms=det.false_alarms,
        first_false_alarm_s=min(false_times) if false_times else None,
        triggered=tuple(d.name for d in trig),
        validity=tuple(f"{a.kind}:{a.channel}" for a in det.validity),
        injected=tuple(injected),
        injected_components=tuple(sorted({by_name[h].component for h in injected if h in by_name})),
        candidates=iso.candidates,
        components=iso.components,
        isolation_rule=iso.rule,
        isolation_time_s=iso.time,
        isolation_correct=(
            bool(verdict["isolation"]["correct"]) if scenario.faults and det.detected else None
        ),
        structural_candidates=structural.candidates if structural is not None else (),
        structural_correct=(
            bool(
                isolation_verdict(structural, injected, result.hypotheses, result.fdi.sensitivity)["correct"]
            )
            if structural is not None and scenario.faults and det.detected
            else None
        ),
        estimate_hypothesis=best.get("hypothesis"),
        estimate_label=best.get("label"),
        estimate=best.get("value"),
        estimate_std=best.get("std"),
        estimate_settled=best.get("settled_s"),
        estimate_margin=est.get("margin"),
        critical_pre=max(pre.values(), default=0.0),
        critical_post=max(post.values(), default=0.0) if post is not None else None,
        critical_pre_residuals=pre,
        critical_post_residuals=post or {},
    )


def run_one(campaign: Campaign, calibrations: Sequence[Calibration], group: Group, index: int) -> RunOutcome:
    """Fly and score one run with its unit's calibration (a worker task). Never raises for a
    problem of the run itself."""
    t0 = time.perf_counter()
    timing: dict[str, float] = {}
    try:
        draw = campaign.draw(group, index)
        calibration = calibrations[draw.unit]
        scenario = campaign.scenario(draw)
        setup = worker_setup(campaign)
        t1 = time.perf_counter()
        fdi = unit_of(setup.fdi_for(scenario, draw.parameter_seed), calibration)
        seeds = {
            "flight": draw.flight_seed,
            "parameters": draw.parameter_seed,
            "calibration": calibration.seeds,
        }
        result = RunResult(
            name=scenario.name,
            fdi=fdi,
            calibration=calibration,
            policy=scenario.fdi.thresholds,
            scenario=scenario,
            seeds=seeds,
            hypotheses=setup.hypotheses,
        )
        result.flight = fly_flight(scenario, fdi, draw.flight_seed)
        t2 = time.perf_counter()
        timing = {"setup": t1 - t0, "flight": t2 - t1}
        log = result.log
        assert log is not None  # a simulated flight has its truth log
        if log.diverged:
            flown = float(log.time[-1]) if len(log.time) else 0.0
            row = Row(
                status="diverged",
                reason=f"flight {log.divergence}",
                **_draw_fields(draw, scenario),
                flown_s=flown,
            )
        else:
            row = _score(result, draw, scenario, calibration)
            timing["scoring"] = time.perf_counter() - t2
    except Exception as exc:  # a run's own failure is data, not a reason to stop the campaign
        tb = traceback.format_exception(type(exc), exc, exc.__traceback__)
        where = tb[-2].strip().splitlines()[0] if len(tb) > 1 else ""
        row = failed_row(campaign, group, index, "error", f"{type(exc).__name__}: {exc} ({where})")
    timing["total"] = time.perf_counter() - t0
    return RunOutcome(row=row, timing={k: round(v, 4) for k, v in timing.items()})
