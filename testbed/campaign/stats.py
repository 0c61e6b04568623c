"""Campaign statistics from the stored rows (the metrics and intervals cited below).

* Detection probability per fault family and magnitude bin: detected faulty runs over
  scored faulty runs, with the Wilson score interval (:func:`testbed.intervals.wilson`). Its *chance* level is
  the probability that a false alarm alone falls after the onset: the mean over the faulty
  runs of ``1 - exp(-rate * (end - onset))``, with the fault-free false-alarm rate.
* False alarms per flight hour: alarms (rising edges of any residual's filtered alarm) over
  the monitored time in which an alarm is false (after the settling and tare windows, up to
  the onset or the end), with the exact Poisson interval (:func:`poisson_rate`); separately
  for the fault-free runs, for the pre-onset segments of the faulty runs, and pooled.
* Detection delay (first alarm after the onset minus the onset): median, 90th percentile,
  max and the empirical CDF over the detected runs.
* Isolation: a confusion matrix of the injected fault's component against the diagnosed
  candidates' components (a run counts once in each diagnosed column), and the share of
  detected runs isolated correctly (:meth:`testbed.run.RunResult.verdict`).
* ROC by sweeping the threshold multiplier, from each run's critical multipliers
  (:mod:`testbed.campaign.critical`): a fault-free run raises a false alarm at ``m`` when
  its critical multiplier exceeds ``m``; a faulty run indicates its fault when its
  post-onset critical multiplier exceeds ``m``. The area under the curve is exact (the
  Mann-Whitney statistic, ties counted half), not a quadrature of the sweep.

Runs that diverged, raised or crashed are not scored; they are counted and listed.

References
----------
E. B. Wilson, "Probable inference, the law of succession, and statistical inference",
JASA 22 (1927). F. Garwood, "Fiducial limits for the Poisson distribution", Biometrika 28
(1936). T. Fawcett, "An introduction to ROC analysis", Pattern Recognit. Lett. 27 (2006).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from typing import Any

import numpy as np

from testbed.config.campaign import FaultFamily, dispersion_bins, dispersion_from_dict, family_from_dict
from testbed.intervals import auc, ecdf, roc_curve, wilson
from testbed.intervals import poisson_rate as rate_interval

from .rows import Row

#: Version of the campaign ``summary.json`` layout (``testbed/schemas/campaign-summary.schema.json``).
SUMMARY_SCHEMA_VERSION = 1
NO_ALARM = "(no alarm)"
FAULT_FREE = "none (fault-free)"


def poisson_rate(k: int, hours: float, confidence: float = 0.95) -> dict[str, Any]:
    """Events per hour with its exact Poisson interval."""
    if hours <= 0:
        return {"alarms": k, "hours": 0.0, "rate_per_hour": None, "ci": None}
    lo, hi = rate_interval(k, hours, confidence)
    return {"alarms": k, "hours": hours, "rate_per_hour": k / hours, "ci": [lo, hi]}


def _scored(rows: Sequence[Row]) -> list[Row]:
    return [r for r in rows if r.ok]


def _in_bin(x: float, lo: float, hi: float, last: bool) -> bool:
    if lo == hi:
        return math.isclose(x, lo, rel_tol=1e-9, abs_tol=1e-12)
    return lo <= x < hi or (last and math.isclose(x, hi, rel_tol=1e-9, abs_tol=1e-12))


def bin_label(lo: float, hi: float) -> str:
    return f"{lo:g}" if lo == hi else f"[{lo:g}, {hi:g})"


def binned(family: FaultFamily, rows: Sequence[Row]) -> list[tuple[tuple[float, float], list[Row]]]:
    """The family's magnitude bins with the rows in each."""
    return _binned(family.magnitude_bins(), rows, lambda r: r.magnitude)


def _binned(
    bins: Sequence[tuple[float, float]], rows: Sequence[Row], key: Callable[[Row], float | None]
) -> list[tuple[tuple[float, float], list[Row]]]:
    out = []
    for j, (lo, hi) in enumerate(bins):
        sel = []
        for r in rows:
            x = key(r)
            if x is not None and _in_bin(x, lo, hi, j == len(bins) - 1):
                sel.append(r)
        out.append(((lo, hi), sel))
    return out


def turbulence_summary(
    record: dict[str, Any], rows: Sequence[Row], families: Sequence[FaultFamily], conf: float
) -> list[dict[str, Any]]:
    """Detection probability (per family) and false alarms per turbulence condition: bins of
    the dispersed Dryden intensity, or the dispersed levels. Empty when not dispersed."""
    d = record["campaign"]["dispersions"].get("turbulence")
    if not d:
        return []
    groups: list[tuple[str, list[Row]]]
    if d.get("wind_speed_20ft") is not None:
        bins = dispersion_bins(dispersion_from_dict(d["wind_speed_20ft"]))
        groups = [
            (f"wind at 20 ft {bin_label(lo, hi)} m/s", sel)
            for (lo, hi), sel in _binned(bins, rows, lambda r: r.turbulence_w20)
        ]
    else:
        levels = [str(v) for v in dispersion_from_dict(d["level"]).values()]
        groups = [(f"level {lv}", [r for r in rows if r.turbulence == lv]) for lv in dict.fromkeys(levels)]
    out = []
    for label, sel in groups:
        detection = []
        for f in families:
            fr = [r for r in sel if r.faulty and r.family == f.label]
            detection.append(
                {"family": f.label, **_proportion(sum(bool(r.detected) for r in fr), len(fr), conf)}
            )
        out.append({"condition": label, "detection": detection, "false_alarms": _false_alarms(sel, conf)})
    return out


def _proportion(k: int, n: int, conf: float) -> dict[str, Any]:
    ci = wilson(k, n, conf)
    return {"n": n, "k": k, "p": (k / n) if n else None, "ci": list(ci) if ci else None}


def _delays(rows: Sequence[Row]) -> dict[str, Any]:
    d = [r.detection_delay_s for r in rows if r.detected and r.detection_delay_s is not None]
    if not d:
        return {"n": 0, "median": None, "p90": None, "max": None, "mean": None}
    a = np.asarray(d, float)
    return {
        "n": len(d),
        "median": float(np.median(a)),
        "p90": float(np.quantile(a, 0.9)),
        "max": float(a.max()),
        "mean": float(a.mean()),
    }


def _false_alarms(rows: Sequence[Row], conf: float) -> dict[str, Any]:
    k = sum(r.false_alarms or 0 for r in rows)
    hours = sum(r.exposure_s or 0.0 for r in rows) / 3600.0
    out = poisson_rate(k, hours, conf)
    out["runs"] = len(rows)
    out["runs_with_false_alarm"] = _proportion(sum((r.false_alarms or 0) > 0 for r in rows), len(rows), conf)
    return out


def _roc(neg: Sequence[float], pos: Sequence[float], multipliers: Sequence[float]) -> dict[str, Any]:
    n = np.asarray(neg, float)
    p = np.asarray(pos, float)
    ms, fpr, tpr = roc_curve(neg, pos)
    return {
        "negatives": len(n),
        "positives": len(p),
        "auc": auc(neg, pos),
        "operating_point": {
            "multiplier": 1.0,
            "fpr": float((n > 1).mean()) if len(n) else None,
            "tpr": float((p > 1).mean()) if len(p) else None,
        },
        "sweep": {
            "multiplier": list(multipliers),
            "fpr": [float((n > m).mean()) if len(n) else None for m in multipliers],
            "tpr": [float((p > m).mean()) if len(p) else None for m in multipliers],
        },
        "curve": {"multiplier": ms, "fpr": fpr, "tpr": tpr},
    }


def campaign_summary(
    record: dict[str, Any], rows: Sequence[Row], calibration: dict[str, Any] | None = None
) -> dict[str, Any]:
    """Every statistic of ``summary.json`` from a campaign record and its rows."""
    camp = record["campaign"]
    conf = float(camp["statistics"]["confidence"])
    multipliers = [float(m) for m in camp["statistics"]["multipliers"]]
    families = [family_from_dict(f) for f in camp["faults"]]
    scored = _scored(rows)
    faulty = [r for r in scored if r.faulty]
    free = [r for r in scored if not r.faulty]
    failures = [{"run_id": r.run_id, "status": r.status, "reason": r.reason} for r in rows if not r.ok]
    by_status = {s: sum(r.status == s for r in rows) for s in ("ok", "diverged", "error", "crashed")}

    detection, delays, roc = [], [], []
    neg_free = [r.critical_pre or 0.0 for r in free]
    neg_pre = [r.critical_pre or 0.0 for r in faulty]
    negatives, neg_kind = (neg_free, "fault-free runs") if neg_free else (neg_pre, "pre-onset segments")
    fa_free = _false_alarms(free, conf)
    rate = fa_free["rate_per_hour"]
    for fam in families:
        fr = [r for r in faulty if r.family == fam.label]
        chance = None
        if rate is not None and fr:
            windows = [max(0.0, (r.flown_s or 0.0) - (r.onset_s or 0.0)) for r in fr]
            chance = float(np.mean([1.0 - math.exp(-rate * w / 3600.0) for w in windows]))
        entry = {
            "family": fam.label,
            "kind": fam.kind,
            "target": fam.target,
            **_proportion(sum(bool(r.detected) for r in fr), len(fr), conf),
            "chance": chance,
            "bins": [],
        }
        d_entry = {"family": fam.label, **_delays(fr), "bins": []}
        found = [r.detection_delay_s for r in fr if r.detected and r.detection_delay_s is not None]
        x, y = ecdf(found)
        d_entry["ecdf"] = {
            "delay": x,
            "fraction_of_detected": y,
            "fraction_of_faulty": [q * len(found) / len(fr) for q in y] if fr else [],
        }
        pos = [r.critical_post or 0.0 for r in fr]
        r_entry = {
            "family": fam.label,
            "negatives_from": neg_kind,
            **_roc(negatives, pos, multipliers),
            "bins": [],
        }
        for (lo, hi), sel in binned(fam, fr):
            label = bin_label(lo, hi)
            entry["bins"].append(
                {
                    "bin": [lo, hi],
                    "label": label,
                    **_proportion(sum(bool(r.detected) for r in sel), len(sel), conf),
                }
            )
            d_entry["bins"].append({"bin": [lo, hi], "label": label, **_delays(sel)})
            br = _roc(negatives, [r.critical_post or 0.0 for r in sel], multipliers)
            r_entry["bins"].append({"bin": [lo, hi], "label": label, **br})
        detection.append(entry)
        delays.append(d_entry)
        roc.append(r_entry)

    out: dict[str, Any] = {
        "schema_version": SUMMARY_SCHEMA_VERSION,
        "campaign": camp["name"],
        "fingerprint": record.get("fingerprint"),
        "root_seed": camp["root_seed"],
        "confidence": conf,
        "runs": {
            "planned": {"faulty": camp["runs"]["faulty"], "fault_free": camp["runs"]["fault_free"]},
            "stored": len(rows),
            "scored": {"faulty": len(faulty), "fault_free": len(free)},
            **by_status,
            "failures": failures,
        },
        "detection": detection,
        "false_alarms": {
            "fault_free": fa_free,
            "pre_onset": _false_alarms(faulty, conf),
            "combined": _false_alarms(scored, conf),
        },
        "delay": {"all": _delays(faulty), "families": delays},
        "isolation": isolation_summary(scored, conf),
        "roc": roc,
    }
    if calibration is not None:
        units = calibration["units"]
        out["calibration"] = {
            "fdi_units": len(units),
            "flights_per_unit": units[0]["campaign_flights"]["planned"] if units else 0,
            "completed": sum(u["campaign_flights"]["completed"] for u in units),
            "failed": [
                dict(f, unit=u["unit"]["index"]) for u in units for f in u["campaign_flights"]["failed"]
            ],
            "units": [
                {
                    "unit": u["unit"]["index"],
                    "parameter_error": u["unit"]["parameter_error"],
                    "level": u["level"],
                    "excluded": sorted(n for n, c in u["residuals"].items() if c.get("excluded")),
                    "in_sample_alarms": sum(u["in_sample_alarms"].values()),
                }
                for u in units
            ],
        }
    out["units"] = unit_summary(scored, conf)
    out["turbulence"] = turbulence_summary(record, scored, families, conf)
    return out


def unit_summary(rows: Sequence[Row], conf: float = 0.95) -> list[dict[str, Any]]:
    """Detection probability and false-alarm rate of each FDI unit (its parameter errors)."""
    out = []
    for u in sorted({r.unit for r in rows}):
        sel = [r for r in rows if r.unit == u]
        faulty = [r for r in sel if r.faulty]
        out.append(
            {
                "unit": u,
                "detection": _proportion(sum(bool(r.detected) for r in faulty), len(faulty), conf),
                "false_alarms": _false_alarms(sel, conf),
            }
        )
    return out


def isolation_summary(rows: Sequence[Row], conf: float = 0.95) -> dict[str, Any]:
    """Confusion matrix injected component x diagnosed components, and isolation accuracy."""
    truth_labels: list[str] = []
    diag_labels: list[str] = []
    cells: dict[tuple[str, str], int] = {}
    totals: dict[str, int] = {}
    for r in rows:
        t = "+".join(r.injected_components) if r.faulty else FAULT_FREE
        if r.faulty and not t:
            t = r.family or "?"
        cols = list(r.components) or [NO_ALARM]
        totals[t] = totals.get(t, 0) + 1
        if t not in truth_labels:
            truth_labels.append(t)
        for c in cols:
            cells[(t, c)] = cells.get((t, c), 0) + 1
            if c not in diag_labels:
                diag_labels.append(c)
    truth_labels.sort(key=lambda s: (s == FAULT_FREE, s))
    diag_labels.sort(key=lambda s: (s == NO_ALARM, s))
    detected = [r for r in rows if r.faulty and r.detected]
    correct = sum(bool(r.isolation_correct) for r in detected)
    hit = sum(bool(set(r.injected) & set(r.candidates)) for r in detected)
    return {
        "injected": truth_labels,
        "diagnosed": diag_labels,
        "matrix": [[cells.get((t, c), 0) for c in diag_labels] for t in truth_labels],
        "runs": [totals[t] for t in truth_labels],
        "accuracy": _proportion(correct, len(detected), conf),
        "injected_among_candidates": _proportion(hit, len(detected), conf),
        "mean_candidates": (float(np.mean([len(r.candidates) for r in detected])) if detected else None),
    }


# --------------------------------------------------------------------------- text


def _pct(p: dict[str, Any]) -> str:
    if not p["n"]:
        return "  -  (no runs)"
    lo, hi = p["ci"]
    return f"{p['k']:>4}/{p['n']:<4} {p['p']:.3f} [{lo:.3f}, {hi:.3f}]"


def _rate(f: dict[str, Any]) -> str:
    if f["rate_per_hour"] is None:
        return "no monitored time"
    lo, hi = f["ci"]
    return f"{f['alarms']} alarm(s) in {f['hours']:.3f} h: {f['rate_per_hour']:.2f} /h [{lo:.2f}, {hi:.2f}]"


def _num(x: float | None, fmt: str = ".2f") -> str:
    return "-" if x is None else format(x, fmt)


def format_summary(s: dict[str, Any]) -> str:
    """The summary as a few lines of text (printed by ``testbed campaign``/``report``)."""
    c = round(100 * s["confidence"])
    runs = s["runs"]
    lines = [
        f"campaign {s['campaign']} (root seed {s['root_seed']}): {runs['stored']} runs stored of "
        f"{runs['planned']['faulty'] + runs['planned']['fault_free']} planned; scored "
        f"{runs['scored']['faulty']} faulty + {runs['scored']['fault_free']} fault-free; "
        f"diverged {runs['diverged']}, errors {runs['error']}, crashed {runs['crashed']}"
    ]
    if "calibration" in s:
        cal = s["calibration"]
        margins = ", ".join(f"{u['parameter_error']:g}" for u in cal["units"])
        lines.append(
            f"calibration: {cal['fdi_units']} FDI unit(s) (parameter error margins {margins}), "
            f"{cal['completed']}/{cal['fdi_units'] * cal['flights_per_unit']} fault-free flights completed, "
            f"{sum(u['in_sample_alarms'] for u in cal['units'])} in-sample alarm(s)"
        )
    lines.append(f"detection probability (Wilson {c}%):")
    for d in s["detection"]:
        chance = f"  (chance level {d['chance']:.3f})" if d.get("chance") is not None else ""
        lines.append(f"  {d['family']:<34} all        {_pct(d)}{chance}")
        for b in d["bins"]:
            lines.append(f"    magnitude {b['label']:<24}      {_pct(b)}")
    fa = s["false_alarms"]
    lines.append(f"false alarms per flight hour (exact Poisson {c}%):")
    for key, name in (
        ("fault_free", "fault-free runs"),
        ("pre_onset", "pre-onset segments"),
        ("combined", "pooled"),
    ):
        f = fa[key]
        lines.append(
            f"  {name:<19} {_rate(f)}; runs with a false alarm {_pct(f['runs_with_false_alarm']).strip()}"
        )
    if len(s["units"]) > 1:
        lines.append(
            "per FDI unit: "
            + "; ".join(
                f"{u['unit']}: P_D {_num(u['detection']['p'], '.2f')}, "
                f"{u['false_alarms']['alarms']} false alarm(s)"
                for u in s["units"]
            )
        )
    if s.get("turbulence"):
        lines.append("by turbulence:")
        for t in s["turbulence"]:
            det = "; ".join(f"P_D {_pct(x).strip()}" for x in t["detection"])
            lines.append(f"  {t['condition']:<30} {det}; false alarms {_rate(t['false_alarms'])}")
    d = s["delay"]["all"]
    lines.append(
        f"detection delay [s]: n={d['n']} median {_num(d['median'])} p90 {_num(d['p90'])} max {_num(d['max'])}"
    )
    iso = s["isolation"]
    lines.append(
        f"isolation of detected faults: correct {_pct(iso['accuracy']).strip()}; injected fault among the "
        f"candidates {_pct(iso['injected_among_candidates']).strip()}"
    )
    for t, n, row in zip(iso["injected"], iso["runs"], iso["matrix"]):
        top = sorted(((v, k) for k, v in zip(iso["diagnosed"], row) if v), reverse=True)[:4]
        lines.append(f"  {t} ({n} runs) -> " + ", ".join(f"{k} {v}" for v, k in top))
    for r in s["roc"]:
        auc_s = _num(r["auc"], ".3f")
        bins = ", ".join(f"{b['label']}: {_num(b['auc'], '.3f')}" for b in r["bins"])
        op = r["operating_point"]
        lines.append(
            f"ROC {r['family']} (negatives: {r['negatives_from']}): AUC {auc_s}; at x1: FPR {_num(op['fpr'], '.3f')}, "
            f"TPR {_num(op['tpr'], '.3f')}"
        )
        if bins:
            lines.append(f"  AUC per magnitude: {bins}")
    if runs["failures"]:
        lines.append("runs without scores:")
        for f in runs["failures"][:10]:
            lines.append(f"  {f['run_id']}: {f['status']}: {f['reason']}")
        if len(runs["failures"]) > 10:
            lines.append(f"  ... and {len(runs['failures']) - 10} more")
    return "\n".join(lines)
