"""Run results on disk: ``results/<scenario>/<run-id>/``, written atomically.

Files:

* ``summary.json``: scenario, seeds, faults, detection, false alarms, isolation, one entry
  per residual (threshold, band, alarms, structural sensitivity, unit). Deterministic: the
  same seed gives the same file (wall-clock timings go to ``timings.json``). It carries
  ``schema_version``; its JSON Schema ships as ``testbed/schemas/run-summary.schema.json``.
* ``timeseries.parquet``: ``time_s``, sensors and inputs, each residual ``<id>`` and its
  alarm ``alarm_<id>`` (bool), the fault ground truth ``f<i>_active`` (bool) and
  ``f<i>_value``; every column carries its unit in the Arrow field metadata
  (:mod:`testbed.tables`).
* ``residuals.png``: the Fig. 3-style plot (:mod:`testbed.run.plotting`).

The folder is written under a temporary name in the same parent and renamed when complete.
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

from .cache import current_umask, point_latest
from .pipeline import RunResult

SUMMARY = "summary.json"
#: Version of the ``summary.json`` layout (``testbed/schemas/run-summary.schema.json``).
SUMMARY_SCHEMA_VERSION = 2
TIMESERIES = "timeseries.parquet"
PLOT = "residuals.png"


def _r(x: float | None, nd: int = 6) -> float | None:
    if x is None:
        return None
    if isinstance(x, float) and not math.isfinite(x):
        return None
    return round(float(x), nd)


def _fault_entry(f: dict[str, Any], result: RunResult) -> dict[str, Any]:
    """An injected fault of ``summary.json``: times with ``_s``, the magnitude's unit."""
    from testbed.truth.log import fault_unit

    spec = result.scenario.faults[int(f["id"][1:])]
    out = {k: v for k, v in f.items() if k not in ("onset", "end")}
    out["onset_s"] = f["onset"]
    out["end_s"] = f["end"]
    out["magnitude_unit"] = fault_unit(spec)
    return out


def summary(result: RunResult) -> dict[str, Any]:
    """The content of ``summary.json``."""
    sc = result.scenario
    cal = result.calibration
    out: dict[str, Any] = {
        "schema_version": SUMMARY_SCHEMA_VERSION,
        "scenario": sc.name,
        "description": sc.description,
        "source": str(sc.source) if sc.source else None,
        "seed": sc.seed,
        "seeds": {
            "flight": result.seeds["flight"],
            "parameters": result.seeds["parameters"],
            "calibration": list(result.seeds["calibration"]),
        },
        "status": "diverged" if result.diverged else "ok",
        "duration_s": sc.truth.duration,
        "onset_s": sc.onset,
        "faults": [_fault_entry(f, result) for f in result.injected()],
    }
    if result.diverged:
        log = result.log
        out["divergence"] = {
            "reason": result.failure,
            "time_s": _r(log.divergence.time) if log is not None and log.divergence else None,
        }
        out["detected"] = None
        out["verdict"] = result.verdict()
        return out
    det = result.detection
    iso = result.isolation
    assert det is not None and iso is not None and cal is not None
    out["detected"] = det.detected
    out["detection_time_s"] = _r(det.detection_time)
    out["detection_delay_s"] = _r(det.detection_delay)
    out["false_alarms"] = det.false_alarms
    out["false_alarms_per_hour"] = _r(det.false_alarms_per_hour, 2)
    # data-validity alarms (testbed.run.detect.validity): one per check and sensor that fired
    out["validity"] = [a.to_json() for a in det.validity]
    onset = sc.onset
    out["isolation"] = {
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
        out["isolation"]["estimation"] = est
        best = est["best"]
        # the estimate an operator reads: magnitude, interval, when it settled
        out["isolation"]["estimate"] = (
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
    injected_eqs = {e for f in out["faults"] for e in f["equations"]}
    sens = result.fdi.sensitivity
    units = residual_units(result)
    residuals = []
    for d in det.residuals:
        c = cal.residuals[d.name]
        lo, hi = c.band
        residuals.append(
            {
                "id": d.name,
                "unit": units[d.name],
                "threshold": _r(c.threshold * c.std if math.isfinite(c.threshold) else None, 9),
                "threshold_normalised": _r(c.threshold, 4),
                "band": [_r(lo, 9), _r(hi, 9)],
                "mean": _r(c.mean, 9),
                "std": _r(c.std, 9),
                "first_alarm_s": _r(d.first_alarm),
                "first_alarm_after_onset_s": _r(d.first_alarm_after_onset),
                "alarms_s": [_r(t) for t in d.alarm_times[:50]],
                "false_alarms": d.false_alarms,
                "peak_ratio": _r(d.peak_ratio, 3),
                "peak_ratio_before_onset": _r(d.peak_ratio_before_onset, 3),
                "flagged_samples": d.flagged,
                "excluded": c.excluded or None,
                "drift_ratio": _r(c.drift_ratio, 2),
                "sensitive_to": list(sens[d.name]),
                "sensitive_to_injected": bool(injected_eqs & set(sens[d.name])),
            }
        )
    out["residuals"] = residuals
    h = result.fdi.declared.highlight
    out["highlight"] = {"residual": result.fdi.highlight_residual, "label": h.label if h else None}
    pol = sc.fdi.thresholds
    flt = pol.filter
    out["calibration"] = {
        "key": cal.key,
        "flights": len(cal.seeds),
        "false_alarm_budget": pol.false_alarm_budget,
        "level": _r(cal.level, 9),
        "quantile": pol.quantile,
        "margin": pol.margin,
        "settling_s": pol.settling,
        "baseline_s": pol.baseline,
        "live_from_s": pol.live_from,
        "drift_limit": pol.drift_limit,
        "excluded": sorted(n for n, c in cal.residuals.items() if c.excluded),
        "filter": {k: getattr(flt, k) for k in flt.__dataclass_fields__},
        "in_sample_alarms": sum(cal.in_sample_alarms.values()),
    }
    if pol.sequential is not None and cal.sequential is not None:
        seq = cal.sequential
        lo, hi = seq.rate_interval
        out["calibration"]["sequential"] = {
            "false_alarms_per_hour": seq.rate_per_hour,
            "rate_interval_per_hour": [lo, hi if math.isfinite(hi) else None],
            "exposure_h": _r(seq.exposure_h, 4),
            "tested": len(seq.thresholds),
            "extrapolated": sum(1 for m in seq.methods.values() if m == "gev"),
            "warnings": list(seq.warnings),
        }
    out["bank"] = {
        "source": result.fdi.source,
        "size": len(result.fdi.names),
        "integrator": sc.fdi.integrator,
        "backend": result.fdi.bank.backend,
    }
    out["fdi_parameters"] = {
        "margin": sc.fdi.parameter_error,
        "factors": {k: _r(v, 6) for k, v in sorted(result.fdi.factors.items()) if v != 1.0},
    }
    out["verdict"] = result.verdict()
    return out


def residual_units(result: RunResult) -> dict[str, str]:
    """Residual id -> the unit of its residual equation (``?`` when the model cannot tell)."""
    sym = result.fdi.model.symbolic
    out = {}
    for name, g in zip(result.fdi.names, result.fdi.generators, strict=True):
        unit = sym.equation_unit(g.residual) if sym is not None and g.residual in sym.equations else ""
        out[name] = unit or "?"
    return out


def timeseries(result: RunResult) -> Any:
    """The run's time series as a DataFrame indexed by ``time_s`` (see :func:`timeseries_fields`)."""
    import pandas as pd

    log = result.log
    assert log is not None
    cols: dict[str, np.ndarray] = {}
    for group in (log.sensors, log.inputs):
        for name, arr in group.items():
            cols[name] = np.asarray(arr)
    n = len(log.time)
    for name, r in result.residuals.items():
        if name in cols:
            from testbed.errors import ScenarioError

            raise ScenarioError(f"residual '{name}' has the name of a logged signal: name it otherwise")
        cols[name] = r[:n]
    for name, a in result.alarms.items():
        cols[f"alarm_{name}"] = np.asarray(a[:n], dtype=bool)
    cols.update(log.fault_columns())
    return pd.DataFrame(cols, index=pd.Index(log.time, name="time_s"))


def timeseries_fields(result: RunResult) -> dict[str, tuple[str, str]]:
    """Column -> (unit, description) of ``timeseries.parquet``."""
    assert result.log is not None
    out = result.log.fields()
    units = residual_units(result)
    gens = dict(zip(result.fdi.names, result.fdi.generators, strict=True))
    for name in result.residuals:
        g = gens.get(name)
        what = f"residual of equation {g.residual} over {{{', '.join(g.mso)}}}" if g else "residual"
        out[name] = (units.get(name, "?"), what)
        out[f"alarm_{name}"] = ("-", f"alarm of {name} after the temporal filter")
    return out


def human_summary(s: dict[str, Any]) -> str:
    """A few lines for the terminal."""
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
    if seq:
        hi = seq["rate_interval_per_hour"][1]
        lines.append(
            f"  bank: {s['bank']['size']} residuals, {seq['tested']} tested by CUSUM on whitened innovations; "
            f"thresholds for {seq['false_alarms_per_hour']:g} false alarms per hour from {cal['flights']} "
            f"fault-free flights ({seq['exposure_h']:.2f} h; {seq['extrapolated']} extrapolated by GEV; "
            f"95 % interval of the rate up to {'inf' if hi is None else f'{hi:.2g}'} per hour)"
        )
    else:
        lines.append(
            f"  bank: {s['bank']['size']} residuals; thresholds from {cal['flights']} fault-free flights, "
            f"level {cal['level']:.6f}, x{cal['margin']:g}, filter {cal['filter']['kind']}"
        )
    if s["detected"]:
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
        for r in sorted(trig, key=lambda r: r["first_alarm_s"])[:12]:
            lines.append(
                f"    {r['id']:<14} first alarm {r['first_alarm_s']:7.2f} s, peak {r['peak_ratio']:.1f}x threshold"
            )
        if len(trig) > 12:
            lines.append(f"    ... and {len(trig) - 12} more")
    iso = s["isolation"]
    if iso["hypotheses"]:
        lines.append(
            f"  isolation ({iso['rule']}, settled at {iso['time_s']:.2f} s): {', '.join(iso['hypotheses'])}"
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
    v = s["verdict"]
    lines.append(
        f"  verdict: {'PASS' if v['pass'] else 'FAIL'} ({v['expected']}){': ' + v['reason'] if v['reason'] else ''}"
    )
    return "\n".join(lines)


def run_id(result: RunResult) -> str:
    """``<date>-<time>-seed<seed>``: the folder name of a run (made unique by :func:`claim`)."""
    return f"{time.strftime('%Y%m%d-%H%M%S')}-seed{result.scenario.seed}"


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
    """Write ``results/<scenario>/<run-id>/`` atomically and return its path.

    The files are written in a temporary folder, then the run id is claimed (:func:`claim`)
    and the temporary folder renamed onto the claimed, empty one: a reader never sees a
    half-written run, and concurrent runs (same scenario, seed and second) each keep their
    own folder.
    """
    parent = results / result.scenario.name
    parent.mkdir(parents=True, exist_ok=True)
    rid = run or run_id(result)
    tmp = Path(tempfile.mkdtemp(dir=parent, prefix=f".{rid}.", suffix=".tmp"))
    os.chmod(tmp, 0o777 & ~current_umask())  # mkdtemp makes it private (0700): use the user's umask
    try:
        s = summary(result)
        (tmp / SUMMARY).write_text(json.dumps(s, indent=1) + "\n", encoding="utf-8")
        (tmp / "timings.json").write_text(
            json.dumps({f"{k}_s": round(v, 3) for k, v in result.timings.items()}, indent=1) + "\n",
            encoding="utf-8",
        )
        if result.log is not None and not result.diverged:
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
