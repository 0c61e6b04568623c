"""The result of a run or a replay: one object, one ``summary.json`` layout, one folder.

A :class:`RunResult` holds what scoring one flight produced, whether the truth model flew it
(``testbed run``, a campaign run) or it was recorded (``testbed replay``): the unit, its
calibration and policy, the flight, residuals, alarms, detection, isolation and estimates. It
knows its scenario (or its logs), seeds and timings, and gives its time series
(:meth:`RunResult.to_pandas`) and its plot (:meth:`RunResult.plot`), in the python-control
manner.

On disk, ``<out>/<name>/<run-id>/``, written atomically:

* ``summary.json``: what was flown (scenario and seeds, or the logs and their channels),
  faults, detection, false alarms, every alarm with the residual, equations and signals that
  raised it, isolation and its estimates, one entry per residual (threshold, band, alarms,
  structural sensitivity, unit, why it was left out), the calibration. Deterministic: the same
  seed gives the same file (wall-clock timings go to ``timings.json``). It carries
  ``schema_version``; its JSON Schema ships as ``testbed/schemas/run-summary.schema.json``.
* ``timeseries.parquet``: ``time_s``, the flight's own columns (a simulated flight's sensors,
  inputs and fault ground truth ``f<i>_active``/``f<i>_value``; a recorded flight's signals,
  ``hold_<var>``/``gap_<var>`` and ``fault_active``), each residual ``<id>`` and its alarm
  ``alarm_<id>`` (bool); every column carries its unit (:mod:`testbed.tables`).
* ``residuals.png``: the Fig. 3-style plot (:mod:`testbed.run.plotting`).
"""

from __future__ import annotations

import json
import math
import os
import shutil
import tempfile
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from testbed.config import Scenario, ThresholdPolicy
from testbed.signals.flight import Flight
from testbed.truth import FlightLog

from .cache import current_umask, point_latest, safe_name
from .calibrate.calibration import Calibration
from .detect.bands import RunDetection, rising_edges
from .detect.validity import FlightValidity
from .isolate.estimation import EstimatedIsolation
from .isolate.isolation import Hypothesis, Isolation, isolation_verdict
from .unit import FdiUnit

SUMMARY = "summary.json"
#: Version of the ``summary.json`` layout (``testbed/schemas/run-summary.schema.json``).
SUMMARY_SCHEMA_VERSION = 3
TIMESERIES = "timeseries.parquet"
PLOT = "residuals.png"


@dataclass
class RunResult:
    """Everything scoring one flight produced (module docstring)."""

    name: str  #: the scenario's name, or the recorded flight's
    fdi: FdiUnit
    calibration: Calibration | None
    policy: ThresholdPolicy
    flight: Flight | None = None
    scenario: Scenario | None = None  #: None for a recorded flight
    seeds: dict[str, Any] = field(default_factory=dict)
    hypotheses: tuple[Hypothesis, ...] = ()
    label: str | None = None  #: a recorded failure's type ("engine"), from the dataset's naming
    structure: dict[str, Any] | None = None  #: what structural analysis says the flight's signals show
    residuals: dict[str, np.ndarray] = field(default_factory=dict)
    flags: dict[str, np.ndarray] = field(default_factory=dict)
    ratios: dict[str, np.ndarray] = field(default_factory=dict)
    alarms: dict[str, np.ndarray] = field(default_factory=dict)
    detection: RunDetection | None = None
    isolation: Isolation | None = None
    estimation: EstimatedIsolation | None = None  #: the fault estimates behind the isolation
    validity: FlightValidity | None = None  #: the data-validity alarms
    excluded: dict[str, str] = field(default_factory=dict)  #: residual -> why it is left out
    failure: str | None = None  #: why the flight could not be scored (divergence)
    timings: dict[str, float] = field(default_factory=dict)
    warnings: list[str] = field(default_factory=list)  #: what the scoring could not vouch for

    # ----------------------------------------------------------------- what it is
    @property
    def kind(self) -> str:
        return "run" if self.scenario is not None else "replay"

    @property
    def log(self) -> FlightLog | None:
        """The truth model's log of a simulated flight (None for a recorded one)."""
        return getattr(self.flight, "log", None)

    @property
    def onset(self) -> float | None:
        return self.flight.onset if self.flight is not None else None

    @property
    def diverged(self) -> bool:
        return self.failure is not None

    @property
    def active(self) -> tuple[str, ...]:
        """The residuals that took part in detection."""
        return tuple(n for n in self.fdi.names if n not in self.excluded)

    def injected(self) -> list[dict[str, Any]]:
        """The faults of the flight: a scenario's injected faults, or a recorded flight's label."""
        if self.scenario is None:
            return self._labelled()
        out = []
        names = {h.name for h in self.hypotheses}
        declared = self.fdi.declared
        for i, f in enumerate(self.scenario.faults):
            comp = declared.fault_component(f)
            eqs = declared.fault_equations(f)
            hyp = comp if comp in names else (f"sensor:{f.target}" if f"sensor:{f.target}" in names else None)
            if hyp is None:  # a whole-sensor target: one hypothesis per channel
                hyp_list = [h.name for h in self.hypotheses if set(h.equations) & set(eqs)]
            else:
                hyp_list = [hyp]
            out.append(
                {
                    "id": f"f{i}",
                    "kind": f.kind,
                    "target": f.target,
                    "onset": f.start,
                    "magnitude": f.magnitude,
                    "profile": f.profile.shape,
                    "end": f.end,
                    "equations": list(eqs),
                    "component": comp,
                    "hypotheses": hyp_list,
                }
            )
        return out

    def _labelled(self) -> list[dict[str, Any]]:
        if self.onset is None:
            return []
        logs = self.fdi.declared.logs
        comps = tuple(logs.failures.get(self.label or "", ())) if logs is not None else ()
        eqs = [e for c in comps for e in self.fdi.declared.components[c].equations]
        return [
            {
                "id": "f0",
                "kind": self.label or "labelled failure",
                "target": "log ground truth",
                "onset": self.onset,
                "magnitude": getattr(self.flight, "fault_code", None),
                "profile": "label",
                "end": None,
                "equations": eqs,
                "component": comps[0] if len(comps) == 1 else None,
                "hypotheses": list(comps),
            }
        ]

    def verdict(self) -> dict[str, Any]:
        """Did the flight do what it expects: detect and isolate a fault, or stay silent?"""
        if self.failure is not None or self.detection is None:
            return {"expected": "a scored run", "pass": False, "reason": self.failure or "not scored"}
        det = self.detection
        if self.onset is None:
            what = "no alarm (fault-free)" if self.scenario is not None else "no alarm (no fault label)"
            n = det.false_alarms if self.scenario is not None else len(det.triggered())
            return {"expected": what, "pass": n == 0, "reason": "" if n == 0 else f"{n} false alarm(s)"}
        reasons = []
        if not det.detected:
            reasons.append("not detected")
        if det.false_alarms:
            reasons.append(f"{det.false_alarms} false alarm(s) before the onset")
        if self.scenario is None:  # a label names no component to isolate
            return {"expected": "detected, no false alarm", "pass": not reasons, "reason": "; ".join(reasons)}
        assert self.isolation is not None
        inj = [h for f in self.injected() for h in f["hypotheses"]]
        iso = isolation_verdict(self.isolation, inj, self.hypotheses, self.fdi.sensitivity)
        if not iso["correct"]:
            reasons.append(
                "isolation missed the injected fault"
                if not iso["injected_is_candidate"]
                else f"isolation also blames {iso['other_components']}"
            )
        return {
            "expected": "detected, no false alarm, isolated to the injected component",
            "pass": not reasons,
            "reason": "; ".join(reasons),
            "isolation": iso,
        }

    # ----------------------------------------------------------------- alarms
    def bank_alarm(self) -> np.ndarray:
        """The bank's alarm: any residual's filtered alarm on."""
        assert self.flight is not None
        n = len(self.flight.time)
        out = np.zeros(n, dtype=bool)
        for a in self.alarms.values():
            out |= np.asarray(a[:n], dtype=bool)
        return out

    def alarm_events(self) -> list[float]:
        """Rising edges of the bank's alarm [s]."""
        assert self.flight is not None
        return [float(self.flight.time[k]) for k in rising_edges(self.bank_alarm())]

    def named_alarms(self) -> list[dict[str, Any]]:
        """Every residual that alarmed: when, what it checks, which signals it reads."""
        assert self.detection is not None and self.flight is not None
        gens = dict(zip(self.fdi.names, self.fdi.generators, strict=True))
        reads = self.fdi.reads
        sources = self.flight.sources
        out = []
        for d in sorted(
            (d for d in self.detection.residuals if d.first_alarm is not None),
            key=lambda d: d.first_alarm or 0.0,
        ):
            g = gens[d.name]
            out.append(
                {
                    "residual": d.name,
                    "first_alarm_s": d.first_alarm,
                    "alarms_s": list(d.alarm_times[:20]),
                    "equations": list(g.mso),
                    "residual_equation": g.residual,
                    "sensitive_to": list(g.faults),
                    "channels": [
                        {"variable": v, "file": sources[v][0], "column": sources[v][1]}
                        for v in reads[d.name]
                        if v in sources
                    ],
                }
            )
        return out

    # ----------------------------------------------------------------- outputs
    def summary(self) -> dict[str, Any]:
        """The content of ``summary.json``."""
        return summary(self)

    def to_pandas(self) -> Any:
        """The time series as a DataFrame indexed by ``time_s`` (``timeseries.parquet``)."""
        return timeseries(self)

    def plot(self, path: Path | None = None) -> Any:
        """Draw the residual plot (``residuals.png``'s figure); saved to ``path`` when given."""
        from .plotting import draw

        return draw(summary(self), self.to_pandas(), path)


def _r(x: float | None, nd: int = 6) -> float | None:
    if x is None:
        return None
    if isinstance(x, float) and not math.isfinite(x):
        return None
    return round(float(x), nd)


def _fault_entry(f: dict[str, Any], result: RunResult) -> dict[str, Any]:
    """A fault of ``summary.json``: times with ``_s``, the magnitude's unit."""
    out = {k: v for k, v in f.items() if k not in ("onset", "end")}
    out["onset_s"] = f["onset"]
    out["end_s"] = f["end"]
    if result.scenario is not None:
        from testbed.truth.log import fault_unit

        out["magnitude_unit"] = fault_unit(result.scenario.faults[int(f["id"][1:])])
    else:
        out["magnitude_unit"] = "label"
    return out


def residual_units(result: RunResult) -> dict[str, str]:
    """Residual id -> the unit of its residual equation (``?`` when the model cannot tell)."""
    sym = result.fdi.model.symbolic
    out = {}
    for name, g in zip(result.fdi.names, result.fdi.generators, strict=True):
        unit = sym.equation_unit(g.residual) if sym is not None and g.residual in sym.equations else ""
        out[name] = unit or "?"
    return out


def _head(result: RunResult) -> dict[str, Any]:
    sc = result.scenario
    fl = result.flight
    files = getattr(fl, "files", ())
    head: dict[str, Any] = {
        "schema_version": SUMMARY_SCHEMA_VERSION,
        "kind": result.kind,
        "scenario": result.name,
        "model": result.fdi.model.name,
        "description": sc.description
        if sc is not None
        else f"replay of {', '.join(p.name for p, _ in files)}",
        "source": (str(sc.source) if sc.source else None) if sc is not None else [str(p) for p, _ in files],
        "seed": sc.seed if sc is not None else None,
        "seeds": (
            {
                "flight": result.seeds["flight"],
                "parameters": result.seeds["parameters"],
                "calibration": list(result.seeds["calibration"]),
            }
            if sc is not None
            else None
        ),
        "status": "diverged" if result.diverged else "ok",
        "duration_s": sc.truth.duration if sc is not None else _r(fl.duration if fl is not None else 0.0, 3),
        "onset_s": result.onset if sc is None else sc.onset,
        "faults": [_fault_entry(f, result) for f in result.injected()],
    }
    if sc is None and fl is not None:
        head["logs"] = [{"file": str(p), "format": f} for p, f in files]
    return head


def summary(result: RunResult) -> dict[str, Any]:
    """The content of ``summary.json`` (module docstring)."""
    out = _head(result)
    cal = result.calibration
    if result.diverged:
        log = result.log
        out["divergence"] = {
            "reason": result.failure,
            "time_s": _r(log.divergence.time) if log is not None and log.divergence else None,
        }
        out["detected"] = None
        out["verdict"] = result.verdict()
        return out
    det, iso, fl = result.detection, result.isolation, result.flight
    assert det is not None and iso is not None and cal is not None and fl is not None
    onset = result.onset
    out["detected"] = (
        det.detected if onset is not None else (bool(det.triggered()) if result.scenario is None else False)
    )
    out["detection_time_s"] = _r(det.detection_time)
    out["detection_delay_s"] = _r(det.detection_delay)
    out["false_alarms"] = det.false_alarms
    out["false_alarm_events"] = len([t for t in result.alarm_events() if onset is None or t < onset])
    out["false_alarms_per_hour"] = _r(det.false_alarms_per_hour, 2)
    # data-validity alarms (testbed.run.detect.validity): one per check and sensor that fired
    out["validity"] = [a.to_json() for a in det.validity]
    out["alarms"] = result.named_alarms()
    out["isolation"] = _isolation(result, iso, onset)
    out["residuals"] = _residuals(result, cal, det, out["faults"])
    h = result.fdi.declared.highlight
    highlight = result.fdi.highlight_residual
    out["highlight"] = {
        "residual": highlight if highlight not in result.excluded or result.scenario is not None else None,
        "label": h.label if h else None,
    }
    out["calibration"] = _calibration(result, cal)
    out["bank"] = {
        "source": result.fdi.source,
        "size": len(result.fdi.names),
        "active": len(result.active),
        "integrator": result.fdi.bank.integrator,
        "backend": result.fdi.bank.backend,
    }
    out["fdi_parameters"] = {
        "margin": result.scenario.fdi.parameter_error if result.scenario is not None else 0.0,
        "factors": {k: _r(v, 6) for k, v in sorted(result.fdi.factors.items()) if v != 1.0},
    }
    if result.scenario is None:
        out["channels"] = _channels(fl)
        if result.structure is not None:
            out["structure"] = result.structure
    out["verdict"] = result.verdict()
    return out


def _isolation(result: RunResult, iso: Isolation, onset: float | None) -> dict[str, Any]:
    out: dict[str, Any] = {
        "candidates": list(iso.equations),
        "hypotheses": list(iso.candidates),
        "components": list(iso.components),
        "time_s": _r(iso.time),
        "delay_s": _r(iso.time - onset) if iso.time is not None and onset is not None else None,
        "rule": iso.rule,
        "history": [{"time_s": _r(t), "hypotheses": list(c)} for t, c in iso.history],
    }
    if result.estimation is not None:
        est = result.estimation.to_json()
        out["estimation"] = est
        best = est["best"]
        # the estimate an operator reads: magnitude, interval, when it settled
        out["estimate"] = (
            {
                "hypothesis": best["hypothesis"],
                "label": best["label"],
                "value": best["value"],
                "interval": best["interval"],
                "text": best["text"],
                "settled_s": best["settled_s"],
                "margin": est["margin"],
                "level": est["level"],
            }
            if best is not None and iso.candidates and best["hypothesis"] in iso.candidates
            else None
        )
    return out


def _residuals(
    result: RunResult, cal: Calibration, det: RunDetection, faults: list[dict[str, Any]]
) -> list[dict[str, Any]]:
    injected_eqs = {e for f in faults for e in f["equations"]}
    sens = result.fdi.sensitivity
    units = residual_units(result)
    reads = result.fdi.reads
    by = det.by_name()
    out = []
    for n in result.fdi.names:
        c = cal.residuals[n]
        d = by.get(n)
        lo, hi = c.band
        out.append(
            {
                "id": n,
                "unit": units[n],
                "active": n not in result.excluded,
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
                "excluded": result.excluded.get(n) or None,
                "drift_ratio": _r(c.drift_ratio, 2),
                "sensitive_to": list(sens[n]),
                "sensitive_to_injected": bool(injected_eqs & set(sens[n])),
                "reads": list(reads[n]),
            }
        )
    return out


def _calibration(result: RunResult, cal: Calibration) -> dict[str, Any]:
    pol = result.policy
    flt = pol.filter
    out: dict[str, Any] = {
        "key": cal.key,
        "flights": len(cal.seeds),
        "false_alarm_budget": pol.false_alarm_budget,
        "level": _r(cal.level, 9),
        "quantile": pol.quantile,
        "margin": pol.margin,
        "settling_s": pol.settling,
        "baseline_s": pol.baseline,
        "live_from_s": pol.live_from,
        "lowpass_s": pol.lowpass,
        "drift_limit": pol.drift_limit,
        "excluded": sorted(cal.excluded),
        "filter": {k: getattr(flt, k) for k in flt.__dataclass_fields__},
        "in_sample_alarms": sum(cal.in_sample_alarms.values()),
        "fault_free_seconds": _r(cal.monitored_s, 3),
        "parameters": {k: _r(v, 9) for k, v in sorted(cal.parameters.items())},
        "identification": cal.identification.to_dict() if cal.identification is not None else None,
        "observers": _observers(result, cal),
    }
    if result.scenario is None:
        out["logs"] = list(cal.flights)
    if pol.sequential is not None and cal.sequential is not None:
        seq = cal.sequential
        lo, hi = seq.rate_interval
        out["sequential"] = {
            "false_alarms_per_hour": seq.rate_per_hour,
            "rate_interval_per_hour": [lo, hi if math.isfinite(hi) else None],
            "exposure_h": _r(seq.exposure_h, 4),
            "tested": len(seq.thresholds),
            "extrapolated": sum(1 for m in seq.methods.values() if m == "gev"),
            "warnings": list(seq.warnings),
        }
    return out


def _observers(result: RunResult, cal: Calibration) -> dict[str, Any] | None:
    if cal.observers is None:
        return None
    states = dict(zip(result.fdi.names, (g.dynamic for g in result.fdi.generators), strict=True))
    return {
        n: {
            "used": r.used,
            "gain": {s: _r(k, 9) for s, k in zip(states.get(n, ()), r.gain, strict=False)},
            "reason": r.reason,
            "kept_1s": _r(r.kept_1s, 4),
            "kept_5s": _r(r.kept_5s, 4),
            "drift_open": _r(r.drift_open, 4),
            "drift_closed": _r(r.drift_closed, 4),
        }
        for n, r in cal.observers.residuals.items()
    }


def _channels(fl: Flight) -> dict[str, Any]:
    """A recorded flight's channels: logged, not logged, checked, holds and gaps."""
    resampled = getattr(fl, "resampled", {})
    return {
        "logged": {v: {"file": f, "column": c} for v, (f, c) in fl.sources.items()},
        "not_logged": list(fl.missing),
        "validity": {c: v.to_dict() for c, v in fl.validity.items() if v.reasons},
        "failed": list(fl.failed),
        "holds": {v: _r(float(ch.hold.mean()), 4) for v, ch in resampled.items()},
        "gaps": {v: _r(float(ch.gap.mean()), 4) for v, ch in resampled.items()},
        "notes": list(fl.notes),
    }


def timeseries(result: RunResult) -> Any:
    """The time series as a DataFrame indexed by ``time_s`` (see :func:`timeseries_fields`)."""
    import pandas as pd

    fl = result.flight
    assert fl is not None
    cols, _ = fl.table(result.fdi.units)
    n = len(fl.time)
    for name, r in result.residuals.items():
        if name in cols:
            from testbed.errors import ScenarioError

            raise ScenarioError(f"residual '{name}' has the name of a logged signal: name it otherwise")
        cols[name] = np.asarray(r)[:n]
    for name, a in result.alarms.items():
        cols[f"alarm_{name}"] = np.asarray(a[:n], dtype=bool)
    return pd.DataFrame(cols, index=pd.Index(fl.time, name="time_s"))


def timeseries_fields(result: RunResult) -> dict[str, tuple[str, str]]:
    """Column -> (unit, description) of ``timeseries.parquet``."""
    fl = result.flight
    assert fl is not None
    _, fields = fl.table(result.fdi.units)
    out = {"time_s": ("s", "flight time"), **fields}
    units = residual_units(result)
    gens = dict(zip(result.fdi.names, result.fdi.generators, strict=True))
    for name in result.residuals:
        g = gens.get(name)
        what = f"residual of equation {g.residual} over {{{', '.join(g.mso)}}}" if g else "residual"
        out[name] = (units.get(name, "?"), what)
        out[f"alarm_{name}"] = ("-", f"alarm of {name} after the temporal filter")
    return out


def human_summary(s: dict[str, Any]) -> str:
    """A few lines for the terminal, for a run or a replay."""
    replay = s.get("kind") == "replay"
    if replay:
        lines = [
            f"replay {s['scenario']} ({s['model']}, {s['duration_s']:.1f} s): {len(s.get('logs', []))} log(s)"
        ]
        ch = s.get("channels") or {}
        if ch:
            lines.append(
                f"  channels: {len(ch['logged'])} logged, not logged: {', '.join(ch['not_logged']) or '-'}; "
                f"failed: {', '.join(ch['failed']) or '-'}"
            )
    else:
        lines = [f"scenario {s['scenario']} (seed {s['seed']}): {s['status']}"]
        for f in s["faults"]:
            lines.append(
                f"  fault {f['id']}: {f['kind']} on {f['target']} at {f['onset_s']:g} s "
                f"(magnitude {f['magnitude']}), violates {', '.join(f['equations'])}"
            )
        if not s["faults"]:
            lines.append("  fault-free")
    if s["status"] == "diverged":
        lines.append(f"  {s['divergence']['reason']}")
        return "\n".join(lines)
    cal = s["calibration"]
    seq = cal.get("sequential")
    where = (
        f"{cal['flights']} fault-free log(s) ({cal['fault_free_seconds']:.0f} s)"
        if replay
        else f"{cal['flights']} fault-free flights"
    )
    bank = (
        f"{s['bank']['size']} residuals"
        if not replay
        else f"{s['bank']['active']} of {s['bank']['size']} residuals active"
    )
    if seq:
        hi = seq["rate_interval_per_hour"][1]
        lines.append(
            f"  bank: {bank}, {seq['tested']} tested by CUSUM on whitened innovations; "
            f"thresholds for {seq['false_alarms_per_hour']:g} false alarms per hour from {where} "
            f"({seq['exposure_h']:.2f} h; {seq['extrapolated']} extrapolated by GEV; "
            f"95 % interval of the rate up to {'inf' if hi is None else f'{hi:.2g}'} per hour)"
        )
    else:
        lines.append(
            f"  bank: {bank}; thresholds from {where}, level {cal['level']:.6f}, x{cal['margin']:g}, "
            f"filter {cal['filter']['kind']}"
        )
    if replay and s["onset_s"] is not None:
        kind = s["faults"][0]["kind"]
        what = "failure" if kind == "labelled failure" else f"{kind} failure"
        if s["detection_time_s"] is not None:
            lines.append(
                f"  {what} labelled at {s['onset_s']:.2f} s: detected at {s['detection_time_s']:.2f} s "
                f"(delay {s['detection_delay_s']:.2f} s)"
            )
        else:
            lines.append(f"  {what} labelled at {s['onset_s']:.2f} s: NOT detected")
    elif s["detected"] and s["detection_time_s"] is not None:
        lines.append(f"  detected at {s['detection_time_s']:.2f} s (delay {s['detection_delay_s']:.2f} s)")
    elif s["faults"]:
        lines.append("  NOT detected")
    lines.append(f"  false alarms: {s['false_alarms']} ({s['false_alarms_per_hour']:.1f} per hour)")
    for a in s.get("validity", []):
        false = f", {a['false_alarms']} before the onset" if a["false_alarms"] else ""
        lines.append(
            f"  data validity: {a['kind']} on sensor {a['sensor']} at {a['first_alarm_s']:.2f} s{false}"
        )
    trig = [r for r in s["residuals"] if r["first_alarm_s"] is not None]
    if trig:
        lines.append("  triggered residuals:")
        alarms = {a["residual"]: a for a in s.get("alarms", [])}
        for r in sorted(trig, key=lambda r: r["first_alarm_s"])[:12]:
            line = f"    {r['id']:<14} first alarm {r['first_alarm_s']:7.2f} s, peak {r['peak_ratio']:.1f}x threshold"
            if replay and r["id"] in alarms:
                a = alarms[r["id"]]
                cols = ", ".join(c["column"] for c in a["channels"][:6])
                line += f", checks {a['residual_equation']}, reads {cols}"
            lines.append(line)
        if len(trig) > 12:
            lines.append(f"    ... and {len(trig) - 12} more")
    iso = s["isolation"]
    if iso["hypotheses"]:
        lines.append(
            f"  isolation ({iso['rule']}, settled at {iso['time_s']:.2f} s): {', '.join(iso['hypotheses'][:8])}"
        )
        lines.append(f"    candidate equations: {', '.join(iso['candidates'])}")
        est = iso.get("estimation") or {}
        if iso["rule"] == "estimated-structural":
            lines.append(
                f"    estimation alone: {', '.join(est['ambiguity'])}; the structural rules "
                f"({est['structural_rule']}) keep {', '.join(iso['hypotheses'])}"
            )
        for e in est.get("estimates", [])[:4]:
            mark = "*" if e["hypothesis"] in iso["hypotheses"] else " "
            margin = e["margin"]
            settled = f", settled at {e['settled_s']:.2f} s" if e["settled_s"] is not None else ""
            lines.append(f"   {mark}{e['hypothesis']:<16} {e['text']}{settled} (margin {margin:.1f})")
        if est.get("level") is not None and est.get("estimates"):
            lines.append(
                f"    margin level {est['level']:.1f} (scaled), model-error floor {est['floor']:.1f} (raw); "
                f"not estimated: {', '.join(est['unestimated']) or '-'}"
            )
    obs = s["calibration"].get("observers") if isinstance(s.get("calibration"), dict) else None
    if obs:
        used = [n for n, o in obs.items() if o["used"]]
        kept = [obs[n]["kept_1s"] for n in used if obs[n]["kept_1s"] is not None]
        share = f" (keep >= {min(kept):.2f} of a fault at 1 s)" if kept else ""
        lines.append(
            f"  observers: {len(used)} of {len(obs)} dynamic generators closed by output injection{share}"
        )
    left = [r for r in s["residuals"] if r.get("excluded")]
    if left:
        reasons: dict[str, int] = {}
        for r in left:
            why = r["excluded"].split(" (")[0]
            reasons[why] = reasons.get(why, 0) + 1
        lines.append(
            f"  left out of detection: {len(left)} of {len(s['residuals'])} residuals ("
            + "; ".join(f"{k}: {v}" for k, v in sorted(reasons.items(), key=lambda kv: -kv[1]))
            + ")"
        )
    v = s["verdict"]
    lines.append(
        f"  verdict: {'PASS' if v['pass'] else 'FAIL'} ({v['expected']}){': ' + v['reason'] if v['reason'] else ''}"
    )
    return "\n".join(lines)


def run_id(result: RunResult) -> str:
    """``<date>-<time>-seed<seed>`` (a replay: ``<date>-<time>-replay``): the folder name of a
    result (made unique by :func:`claim`)."""
    tail = f"seed{result.scenario.seed}" if result.scenario is not None else "replay"
    return f"{time.strftime('%Y%m%d-%H%M%S')}-{tail}"


def claim(parent: Path, rid: str) -> Path:
    """Create and return ``parent/rid``, or ``parent/rid-2``, ``rid-3``, ... if taken.

    ``mkdir`` is atomic: of several processes claiming the same id, exactly one gets it and
    the others move on to the next suffix, so two runs into one results folder never share
    (or fight over) a run folder.
    """
    for k in range(1, 100_000):
        path = parent / (rid if k == 1 else f"{rid}-{k}")
        try:
            path.mkdir()
        except FileExistsError:
            continue
        return path
    raise OSError(f"{parent}: no free run folder for '{rid}'")


def write_results(result: RunResult, results: Path, *, plot: bool = True, run: str | None = None) -> Path:
    """Write ``results/<name>/<run-id>/`` atomically and return its path.

    The files are written in a temporary folder, then the run id is claimed (:func:`claim`)
    and the temporary folder renamed onto the claimed, empty one: a reader never sees a
    half-written run, and concurrent runs (same scenario, seed and second) each keep their
    own folder. The flight's name becomes a folder name only once made safe
    (:func:`testbed.run.cache.safe_name`): a recorded log's stem is the user's.
    """
    parent = Path(results) / safe_name(result.name)
    parent.mkdir(parents=True, exist_ok=True)
    rid = safe_name(run) if run is not None else run_id(result)
    tmp = Path(tempfile.mkdtemp(dir=parent, prefix=f".{rid}.", suffix=".tmp"))
    os.chmod(tmp, 0o777 & ~current_umask())  # mkdtemp makes it private (0700): use the user's umask
    try:
        s = summary(result)
        (tmp / SUMMARY).write_text(json.dumps(s, indent=1, default=_json) + "\n", encoding="utf-8")
        (tmp / "timings.json").write_text(
            json.dumps({f"{k}_s": round(v, 3) for k, v in result.timings.items()}, indent=1) + "\n",
            encoding="utf-8",
        )
        if result.flight is not None and not result.diverged:
            from testbed.tables import frame_table, write_parquet

            write_parquet(frame_table(timeseries(result), timeseries_fields(result)), tmp / TIMESERIES)
            if plot:
                from .plotting import plot_run

                plot_run(tmp)
        final = claim(parent, rid)
        try:
            os.replace(tmp, final)  # onto our own empty folder: allowed, atomic
        except BaseException:
            final.rmdir()
            raise
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)
        raise
    point_latest(parent, final)
    return final


def _json(x: Any) -> Any:
    if isinstance(x, (np.floating, np.integer, np.bool_)):
        return x.item()
    if isinstance(x, np.ndarray):
        return x.tolist()
    return str(x)


__all__ = ["RunResult", "human_summary", "summary", "timeseries", "write_results"]
