"""A replay's result folder, as ``testbed run`` writes one: ``<out>/<flight>/<run-id>/``.

* ``summary.json``: the logs and their formats, the channels (logged, not logged, failed,
  holds and gaps), the calibration (logs, identified parameters, policy), detection (onset from
  the log's ground truth, false alarms, detection time and delay), every alarm with the
  residual, equations and log columns that raised it, isolation, one entry per residual
  (threshold, band, alarms, why it was left out), and what structural analysis says these
  channels can show. The keys ``testbed plot`` reads are those of a run's summary.
* ``timeseries.parquet``: the known signals on the replay grid, each residual ``<id>`` and
  its alarm ``alarm_<id>``, ``hold_<var>`` and ``gap_<var>`` per channel, ``fault_active``
  (the ground truth, on from the onset), booleans as booleans; indexed by ``time_s``; every
  column carries its unit (:mod:`testbed.tables`), as a run's does.
* ``residuals.png``: :func:`testbed.run.plotting.plot_run`.

The folder is written under a temporary name and renamed when complete: a failed replay
leaves nothing behind.
"""

from __future__ import annotations

import json
import math
import os
import shutil
import tempfile
import time
from pathlib import Path
from typing import Any

import numpy as np

from testbed.run.cache import current_umask, point_latest
from testbed.tables import frame_table, write_parquet

from .run import ReplayResult

SUMMARY = "summary.json"
TIMESERIES = "timeseries.parquet"
PLOT = "residuals.png"


def _r(x: float | None, nd: int = 6) -> float | None:
    if x is None or (isinstance(x, float) and not math.isfinite(x)):
        return None
    return round(float(x), nd)


def summary(
    result: ReplayResult, *, structure: dict[str, Any] | None = None, failure: str | None = None
) -> dict[str, Any]:
    """The content of ``summary.json``."""
    fl, cal, det, iso = result.flight, result.calibration, result.detection, result.isolation
    assert det is not None and iso is not None
    pol = result.unit.policy
    onset = fl.onset
    faults = []
    if onset is not None:
        faults.append(
            {
                "id": "f0",
                "kind": failure or "labelled failure",
                "target": "log ground truth",
                "onset": onset,
                "code": fl.fault_code,
                "equations": [],
                "hypotheses": [],
            }
        )
    sens = result.unit.sensitivity
    residuals = []
    table = cal.calibration.residuals
    by = det.by_name()
    for n in result.unit.names:
        c = table[n]
        lo, hi = c.band
        d = by.get(n)
        residuals.append(
            {
                "id": n,
                "active": n in result.active,
                "excluded": result.excluded.get(n) or None,
                "threshold": _r(c.threshold * c.std if math.isfinite(c.threshold) else None, 9),
                "threshold_normalised": _r(c.threshold, 4),
                "band": [_r(lo, 9), _r(hi, 9)],
                "mean": _r(c.mean, 9),
                "std": _r(c.std, 9),
                "first_alarm_s": _r(d.first_alarm) if d else None,
                "first_alarm_after_onset_s": _r(d.first_alarm_after_onset) if d else None,
                "alarms_s": [_r(t) for t in d.alarm_times[:50]] if d else [],
                "false_alarms": d.false_alarms if d else 0,
                "peak_ratio": _r(d.peak_ratio, 3) if d else 0.0,
                "peak_ratio_before_onset": _r(d.peak_ratio_before_onset, 3) if d else 0.0,
                "flagged_samples": d.flagged if d else 0,
                "sensitive_to": list(sens[n]),
                "reads": list(result.unit.reads[n]),
            }
        )
    h = result.unit.declared.highlight
    highlight = result.unit.highlight_residual
    out: dict[str, Any] = {
        "scenario": fl.name,
        "kind": "replay",
        "description": f"replay of {', '.join(p.name for p, _ in fl.files)}",
        "source": [str(p) for p, _ in fl.files],
        "logs": [{"file": str(p), "format": f} for p, f in fl.files],
        "seed": None,
        "status": "ok",
        "model": result.unit.model.name,
        "duration_s": _r(fl.duration, 3),
        "onset_s": _r(onset),
        "faults": faults,
        "detected": det.detected if onset is not None else bool(det.triggered()),
        "detection_time_s": _r(det.detection_time),
        "detection_delay_s": _r(det.detection_delay),
        "false_alarms": det.false_alarms,
        "false_alarm_events": len(
            [t for t in result.alarm_events() if t < (onset if onset is not None else math.inf)]
        ),
        "false_alarms_per_hour": _r(det.false_alarms_per_hour, 2),
        "alarms": result.named_alarms(),
        "isolation": {
            "candidates": list(iso.equations),
            "hypotheses": list(iso.candidates),
            "components": list(iso.components),
            "time_s": _r(iso.time),
            "delay_s": _r(iso.time - onset) if iso.time is not None and onset is not None else None,
            "rule": iso.rule,
            "history": [{"time_s": _r(t), "hypotheses": list(c)} for t, c in iso.history],
        },
        "channels": {
            "logged": {v: {"file": f, "column": c} for v, (f, c) in fl.sources.items()},
            "not_logged": list(fl.missing),
            "validity": {v: c.to_dict() for v, c in fl.validity.items() if c.reasons},
            "failed": list(fl.failed),
            "holds": {v: _r(float(ch.hold.mean()), 4) for v, ch in fl.channels.items()},
            "gaps": {v: _r(float(ch.gap.mean()), 4) for v, ch in fl.channels.items()},
            "notes": list(fl.notes),
        },
        "residuals": residuals,
        "highlight": {
            "residual": highlight if highlight in result.active else None,
            "label": h.label if h else None,
        },
        "calibration": {
            "key": cal.key,
            "flights": len(cal.flights),
            "logs": list(cal.flights),
            "fault_free_seconds": cal.seconds,
            "parameters": {k: _r(v, 9) for k, v in sorted(cal.parameters.items())},
            "identification": cal.identification,
            "false_alarm_budget": pol.false_alarm_budget,
            "level": _r(cal.calibration.level, 9),
            "quantile": pol.quantile,
            "margin": pol.margin,
            "settling_s": pol.settling,
            "baseline_s": pol.baseline,
            "live_from_s": pol.live_from,
            "lowpass_s": pol.lowpass,
            "filter": {k: getattr(pol.filter, k) for k in pol.filter.__dataclass_fields__},
            "excluded": sorted(n for n, c in table.items() if c.excluded),
            "cached": cal.cached,
        },
        "bank": {"source": result.unit.source, "size": len(result.unit.names), "active": len(result.active)},
    }
    if structure is not None:
        out["structure"] = structure
    if onset is None:
        ok = not det.triggered()
        out["verdict"] = {
            "expected": "no alarm (no fault label)",
            "pass": ok,
            "reason": "" if ok else f"{det.false_alarms} alarm(s)",
        }
    else:
        reasons = [
            r
            for r, bad in (
                ("not detected", not det.detected),
                (f"{det.false_alarms} false alarm(s) before the onset", det.false_alarms > 0),
            )
            if bad
        ]
        out["verdict"] = {
            "expected": "detected, no false alarm",
            "pass": not reasons,
            "reason": "; ".join(reasons),
        }
    return out


def timeseries_fields(result: ReplayResult) -> dict[str, tuple[str, str]]:
    """Column -> (unit, description) of ``timeseries.parquet`` (units from the model)."""
    from fdi.numeric import ResidualBank
    from testbed.tables import NO_UNIT

    units = result.unit.units
    bank = result.unit.bank
    res_units = bank.units if isinstance(bank, ResidualBank) else {}
    out = {"time_s": ("s", "replay grid time")}
    for v in result.flight.signals:
        out[v] = (units.get(v) or "?", f"logged {v}, resampled onto the replay grid")
    for name in result.residuals:
        out[name] = (res_units.get(name) or "?", "residual")
        out[f"alarm_{name}"] = (NO_UNIT, f"alarm of {name} after the temporal filter")
    for v in result.flight.channels:
        out[f"hold_{v}"] = (NO_UNIT, f"{v} held from an older sample")
        out[f"gap_{v}"] = (NO_UNIT, f"{v} missing (a gap in the log)")
    out["fault_active"] = (NO_UNIT, "the log's ground truth: on from the fault onset")
    return out


def timeseries(result: ReplayResult) -> Any:
    """The replay's time series (module docstring) as a DataFrame indexed by ``time_s``."""
    import pandas as pd

    fl = result.flight
    n = len(fl.time)
    cols: dict[str, np.ndarray] = {}
    for v, x in fl.signals.items():
        cols[v] = np.asarray(x)
    for name, r in result.residuals.items():
        cols[name] = np.asarray(r)[:n]
    for name, a in result.alarms.items():
        cols[f"alarm_{name}"] = np.asarray(a)[:n].astype(bool)
    for v, ch in fl.channels.items():
        cols[f"hold_{v}"] = np.asarray(ch.hold).astype(bool)
        cols[f"gap_{v}"] = np.asarray(ch.gap).astype(bool)
    if fl.onset is not None:
        cols["fault_active"] = fl.time >= fl.onset
    return pd.DataFrame(cols, index=pd.Index(fl.time, name="time_s"))


def write_results(
    result: ReplayResult,
    out: Path,
    *,
    plot: bool = True,
    structure: dict[str, Any] | None = None,
    failure: str | None = None,
    run: str | None = None,
) -> Path:
    """Write ``<out>/<flight>/<run-id>/`` atomically and return its path."""
    parent = Path(out) / result.flight.name
    parent.mkdir(parents=True, exist_ok=True)
    rid = run or f"{time.strftime('%Y%m%d-%H%M%S')}-replay"
    final = parent / rid
    k = 1
    while final.exists():
        k += 1
        final = parent / f"{rid}-{k}"
    tmp = Path(tempfile.mkdtemp(dir=parent, prefix=f".{final.name}.", suffix=".tmp"))
    os.chmod(tmp, 0o777 & ~current_umask())  # mkdtemp makes it private (0700): use the user's umask
    try:
        s = summary(result, structure=structure, failure=failure)
        (tmp / SUMMARY).write_text(json.dumps(s, indent=1, default=_json) + "\n", encoding="utf-8")
        (tmp / "timings.json").write_text(
            json.dumps({k: round(v, 3) for k, v in result.timings.items()}, indent=1) + "\n", encoding="utf-8"
        )
        write_parquet(frame_table(timeseries(result), timeseries_fields(result)), tmp / TIMESERIES)
        if plot:
            from testbed.run.plotting import plot_run

            plot_run(tmp)
        os.replace(tmp, final)
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)
        raise
    point_latest(parent, final)
    return final


def _json(x: Any) -> Any:
    if isinstance(x, (np.floating, np.integer)):
        return x.item()
    if isinstance(x, np.ndarray):
        return x.tolist()
    return str(x)


def human_summary(s: dict[str, Any]) -> str:
    """A few lines for the terminal."""
    lines = [f"replay {s['scenario']} ({s['model']}, {s['duration_s']:.1f} s): {len(s['logs'])} log(s)"]
    ch = s["channels"]
    lines.append(
        f"  channels: {len(ch['logged'])} logged, not logged: {', '.join(ch['not_logged']) or '-'}; "
        f"failed: {', '.join(ch['failed']) or '-'}"
    )
    cal = s["calibration"]
    lines.append(
        f"  bank: {s['bank']['active']} of {s['bank']['size']} residuals active; thresholds from {cal['flights']} "
        f"fault-free log(s) ({cal['fault_free_seconds']:.0f} s), margin x{cal['margin']:g}"
    )
    if s["onset_s"] is not None:
        if s["detection_time_s"] is not None:
            lines.append(
                f"  failure labelled at {s['onset_s']:.2f} s: detected at {s['detection_time_s']:.2f} s "
                f"(delay {s['detection_delay_s']:.2f} s)"
            )
        else:
            lines.append(f"  failure labelled at {s['onset_s']:.2f} s: NOT detected")
    lines.append(
        f"  false alarms: {s['false_alarms']} ({s['false_alarm_events']} alarm event(s) before any onset)"
    )
    for a in s["alarms"][:8]:
        cols = ", ".join(c["column"] for c in a["channels"][:6])
        lines.append(
            f"    {a['residual']:<22} first alarm {a['first_alarm_s']:8.2f} s, checks {a['residual_equation']}, reads {cols}"
        )
    iso = s["isolation"]
    if iso["hypotheses"]:
        lines.append(f"  isolation ({iso['rule']}): {', '.join(iso['hypotheses'][:8])}")
    v = s["verdict"]
    lines.append(
        f"  verdict: {'PASS' if v['pass'] else 'FAIL'} ({v['expected']}){': ' + v['reason'] if v['reason'] else ''}"
    )
    return "\n".join(lines)
