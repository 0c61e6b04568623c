"""Evaluation on a folder of ALFA flights: every flight replayed against a calibration that never
saw it (leave one flight out).

The folder is shaped like the dataset's processed export: ``topics20hz/<flight>.csv`` (every
flight) and, for some, ``vfr_hud/<flight>.csv`` (the same flight's air data); the two files of
one flight are replayed together. The failure type comes from the file name (``no_failure``,
``engine_failure``, ``aileron``, ``elevator``, ``rudder``), the onset from the ground-truth
column (the first non-zero sample).

A failure is *detected* when, at or after its onset, a residual that is structurally sensitive
to the failure's equations (the binding's ``logs.failures``) alarms; alarms after the onset
by residuals that cannot see the failure (the aircraft leaving the envelope the models were
calibrated in) are listed, not counted.

For each flight ``F``: the calibration (identification, then thresholds) uses the chosen
fault-free time of every other flight (``calibrate_on``: ``no-failure`` flights and/or the
``pre-failure`` segments of the failure flights), never ``F``; ``F`` is then replayed. Each
row has ``flight, failure, onset_s, detected, detection_time_s, detection_delay_s,
false_alarms, flight_hours, isolation`` and what structural analysis says the flight's
channels can show about its failure.

The summary pools all fault-free time (no-failure flights and every pre-failure segment,
after the settling and tare windows): false alarm events (rising edges of the bank's alarm)
per flight hour with an exact Poisson 95 % interval (Garwood 1936), and per failure type the
detection rate (Wilson 95 % interval) and the median delay.

References
----------
F. Garwood, "Fiducial limits for the Poisson distribution", Biometrika 28, 1936.
E. B. Wilson, "Probable inference, the law of succession, and statistical inference", JASA 22, 1927.
"""

from __future__ import annotations

import time as _time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from testbed.errors import ScenarioError
from testbed.intervals import poisson_rate, wilson
from testbed.run.results import RunResult
from testbed.run.unit import FdiUnit
from testbed.stamp import stamp

from .calibrate import calibrate_replay, replay_policy
from .flight import LoggedFlight, load_flight
from .run import check_length, replay_flight
from .structure import what_logs_show

FAILURES = ("none", "engine", "aileron", "elevator", "rudder")
CALIBRATE_ON = ("no-failure", "pre-failure")

Progress = Callable[[str], None]


def failure_of(name: str) -> str:
    """The failure type of an ALFA flight from its file name.

    Examples
    --------
    >>> failure_of("carbonZ_2018-09-11-15-06-34_1_rudder_right_failure")
    'rudder'
    >>> failure_of("carbonZ_2018-10-05-15-52-12_2_no_failure")
    'none'
    """
    n = name.lower()
    if "no_failure" in n:
        return "none"
    for f in ("engine", "aileron", "elevator", "rudder"):
        if f in n:
            return f
    raise ScenarioError(
        f"{name}: cannot tell the failure type from the file name (expected one of {', '.join(FAILURES)})"
    )


@dataclass(frozen=True)
class DatasetFlight:
    """One flight of the folder: its files and failure type."""

    name: str
    files: tuple[Path, ...]
    failure: str


def discover(folder: Path) -> list[DatasetFlight]:
    """The flights of an ALFA-shaped folder (module docstring).

    Raises
    ------
    ScenarioError
        A folder without ``topics20hz/*.csv``.
    """
    root = Path(folder)
    main = sorted((root / "topics20hz").glob("*.csv"))
    if not root.is_dir():
        raise ScenarioError(f"{root}: no such folder")
    if not main:
        raise ScenarioError(f"{root}: no topics20hz/*.csv (not a folder shaped like the ALFA export)")
    out = []
    for p in main:
        extra = root / "vfr_hud" / p.name
        files = (p, extra) if extra.is_file() else (p,)
        out.append(DatasetFlight(p.stem, files, failure_of(p.stem)))
    return out


def fault_free_window(result: RunResult) -> tuple[float, float]:
    """(from, to) [s]: where an alarm is false (after settling and tare, before the onset)."""
    live = result.policy.live_from
    assert result.flight is not None  # a replay's result holds its recorded flight
    end = result.flight.onset if result.flight.onset is not None else float(result.flight.time[-1])
    return live, max(live, end)


def row(ds: DatasetFlight, result: RunResult, structure: dict[str, Any]) -> dict[str, Any]:
    """The evaluation row of one flight."""
    det = result.detection
    assert det is not None and result.isolation is not None and result.flight is not None
    a, b = fault_free_window(result)
    events = result.alarm_events()
    false = [t for t in events if a <= t < b]
    onset = result.flight.onset
    verdict = structure["failures"].get(ds.failure, {}) if ds.failure != "none" else {}
    # a detection is an alarm at or after the onset by a residual structurally sensitive to the
    # failure's equations; other alarms after the onset are reported, not counted
    eqs = set(verdict.get("equations", ()))
    sens = result.fdi.sensitivity
    after = [
        (d.first_alarm_after_onset, d.name)
        for d in det.residuals
        if d.first_alarm_after_onset is not None and onset is not None
    ]
    relevant = sorted((t, n) for t, n in after if eqs & set(sens[n]))
    first = relevant[0][0] if relevant and ds.failure != "none" else None
    detected = (first is not None) if ds.failure != "none" else None
    named = {n["residual"]: n for n in result.named_alarms()}
    raised = [named[n] for _, n in relevant]
    other = sorted((t, n) for t, n in after if not eqs & set(sens[n]))
    return {
        "flight": ds.name,
        "failure": ds.failure,
        "onset_s": None if onset is None else round(onset, 3),
        "detected": detected,
        "detection_time_s": None if first is None else round(first, 3),
        "detection_delay_s": None if first is None or onset is None else round(first - onset, 3),
        "false_alarms": len(false),
        "false_alarm_times_s": [round(t, 3) for t in false],
        "flight_hours": round((b - a) / 3600.0, 6),
        "duration_s": round(result.flight.duration, 3),
        "isolation": {
            "candidates": list(result.isolation.candidates),
            "components": list(result.isolation.components),
            "rule": result.isolation.rule,
        },
        "raised_by": [
            {
                "residual": n["residual"],
                "first_alarm_after_onset_s": next(t for t, m in relevant if m == n["residual"]),
                "equations": n["equations"],
                "channels": [f"{c['file']}:{c['column']}" for c in n["channels"]],
            }
            for n in raised[:6]
        ],
        "other_alarms_after_onset": [
            {"residual": n, "first_alarm_after_onset_s": t, "sensitive_to_failure": False}
            for t, n in other[:6]
        ],
        "false_alarms_by": sorted(
            {n["residual"] for n in result.named_alarms() for t in n["alarms_s"] if a <= t < b}
        ),
        "structural": verdict.get("verdict", "fault-free") if ds.failure != "none" else "fault-free",
        "channels": {"logged": len(result.flight.logged), "not_logged": list(result.flight.missing)},
        "failed_channels": {c: result.flight.validity[c].to_dict() for c in result.flight.failed},
        "residuals": {"active": len(result.active), "excluded": len(result.excluded)},
    }


def summarise(rows: list[dict[str, Any]]) -> dict[str, Any]:
    """Pooled false alarms per flight hour and detection per failure type (module docstring)."""
    hours = sum(r["flight_hours"] for r in rows)
    fa = sum(r["false_alarms"] for r in rows)
    lo, hi = poisson_rate(fa, hours)
    out: dict[str, Any] = {
        "fault_free_hours": round(hours, 4),
        "fault_free_minutes": round(60 * hours, 2),
        "false_alarms": fa,
        "false_alarms_per_hour": round(fa / hours, 3) if hours > 0 else None,
        "false_alarms_per_hour_95": [round(lo, 3), round(hi, 3)],
        "flights_with_false_alarms": sum(r["false_alarms"] > 0 for r in rows),
        "by_failure": {},
    }
    for f in FAILURES[1:]:
        sel = [r for r in rows if r["failure"] == f]
        if not sel:
            continue
        k = sum(bool(r["detected"]) for r in sel)
        delays = [r["detection_delay_s"] for r in sel if r["detection_delay_s"] is not None]
        w = wilson(k, len(sel)) or (0.0, 1.0)
        out["by_failure"][f] = {
            "flights": len(sel),
            "detected": k,
            "detection_rate": round(k / len(sel), 3),
            "detection_rate_95": [round(w[0], 3), round(w[1], 3)],
            "median_delay_s": round(float(np.median(delays)), 3) if delays else None,
            "delays_s": delays,
            "structural": sorted({r["structural"] for r in sel}),
        }
    return out


def evaluate_dataset(
    unit: FdiUnit,
    folder: Path,
    *,
    calibrate_on: tuple[str, ...] = CALIBRATE_ON,
    progress: Progress | None = None,
    keep: Callable[[DatasetFlight, RunResult], None] | None = None,
) -> dict[str, Any]:
    """Leave-one-flight-out evaluation of every flight in ``folder`` (module docstring).

    ``keep(flight, result)`` is called with each replay (to write its result folder).
    """
    bad = [c for c in calibrate_on if c not in CALIBRATE_ON]
    if bad or not calibrate_on:
        raise ScenarioError(
            f"--calibrate-on: expected a subset of {','.join(CALIBRATE_ON)}, got {','.join(calibrate_on)}"
        )
    t0 = _time.perf_counter()
    ds = discover(folder)
    knowns = tuple(unit.model.knowns)
    flights: dict[str, LoggedFlight] = {}
    for d in ds:
        flights[d.name] = load_flight(list(d.files), unit.declared, unit.units, knowns, name=d.name)
        if progress:
            progress(f"read {d.name} ({len(d.files)} file(s), {flights[d.name].duration:.0f} s)")
    structures: dict[frozenset[str], dict[str, Any]] = {}
    rows = []
    skipped: list[dict[str, Any]] = []
    for i, d in enumerate(ds):
        cal_flights = [
            flights[o.name]
            for o in ds
            if o.name != d.name
            and (
                ("no-failure" in calibrate_on and o.failure == "none")
                or ("pre-failure" in calibrate_on and o.failure != "none")
            )
        ]
        try:
            check_length(flights[d.name], replay_policy(unit))
        except ScenarioError as exc:  # a flight on which nothing can be scored: said, not scored
            if progress:
                progress(f"[{i + 1}/{len(ds)}] {d.name}: not evaluated: {exc}")
            skipped.append({"flight": d.name, "failure": d.failure, "reason": str(exc)})
            continue
        runnable = [n for n, why in unit.evaluable(flights[d.name]).items() if not why]
        cal = calibrate_replay(unit, cal_flights, only=runnable)
        have = frozenset(flights[d.name].logged)
        if have not in structures:
            structures[have] = what_logs_show(unit.model, unit.declared, have)
        result = replay_flight(unit, flights[d.name], cal, label=d.failure, structure=structures[have])
        r = row(d, result, structures[have])
        r["calibration"] = {"key": cal.key, "logs": len(cal.flights), "seconds": cal.monitored_s}
        rows.append(r)
        if keep is not None:
            keep(d, result)
        if progress:
            what = (
                "fault-free"
                if d.failure == "none"
                else f"{d.failure} at {r['onset_s']} s: "
                + (
                    f"detected after {r['detection_delay_s']} s"
                    if r["detected"]
                    else f"not detected ({r['structural']})"
                )
            )
            progress(f"[{i + 1}/{len(ds)}] {d.name}: {what}, {r['false_alarms']} false alarm(s)")
    return {
        "dataset": str(folder),
        "split": "leave-one-flight-out: each flight is replayed against a calibration on the other flights' "
        + " and ".join(calibrate_on)
        + " time",
        "calibrate_on": list(calibrate_on),
        "model": unit.model.name,
        "bank": unit.source,
        "rows": rows,
        "not_evaluated": skipped,
        "summary": summarise(rows),
        "structure": [
            {
                "logged": s["logged"],
                "not_logged": s["not_logged"],
                "failures": s["failures"],
                "undetectable": s["undetectable"],
                "ambiguity_groups": s["ambiguity_groups"],
            }
            for s in structures.values()
        ],
        "seconds": round(_time.perf_counter() - t0, 1),
        "stamp": stamp(),
        "policy": "sequential" if replay_policy(unit).sequential is not None else "bands",
    }
