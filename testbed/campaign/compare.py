"""Side-by-side comparison of campaigns from their ``summary.json`` (``testbed compare``).

Campaigns that share runs and dispersions but differ in one setting (a threshold policy, a
bank, an integrator) are compared metric by metric: detection probability per fault family
and magnitude bin, detection delay, ROC AUC, false alarms per flight hour, isolation. Fault
families and bins are matched by label; a cell a campaign does not have is ``-``.
"""

from __future__ import annotations

import json
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from testbed.errors import CampaignError

SUMMARY = "summary.json"


def load_summary(folder: str | Path) -> dict[str, Any]:
    """A campaign folder's ``summary.json``.

    Raises
    ------
    CampaignError
        If the folder has none (not a campaign folder, or its report was never built).
    """
    path = Path(folder) / SUMMARY
    try:
        data = json.loads(path.read_text(encoding="utf-8"))
    except FileNotFoundError:
        raise CampaignError(
            f"{folder}: no {SUMMARY}; is it a campaign folder? (`testbed report {folder}` rebuilds it)"
        ) from None
    except json.JSONDecodeError as exc:
        raise CampaignError(f"{path}:{exc.lineno}: malformed JSON: {exc.msg}") from None
    if not isinstance(data, dict) or "detection" not in data or "false_alarms" not in data:
        raise CampaignError(f"{path}: not a campaign summary (no 'detection' or 'false_alarms')")
    return data


def _prop(p: dict[str, Any] | None) -> str:
    if not p or not p.get("n"):
        return "-"
    lo, hi = p["ci"]
    return f"{p['k']}/{p['n']}: {p['p']:.2f} [{lo:.2f}, {hi:.2f}]"


def _rate(f: dict[str, Any] | None) -> str:
    if not f or f.get("rate_per_hour") is None:
        return "-"
    lo, hi = f["ci"]
    runs = f.get("runs_with_false_alarm", {})
    return f"{f['rate_per_hour']:.1f} /h [{lo:.1f}, {hi:.1f}], {runs.get('k', '?')}/{runs.get('n', '?')} runs"


def _delay(d: dict[str, Any] | None) -> str:
    if not d or not d.get("n") or d.get("median") is None:
        return "-"
    return f"{d['median']:.2f} s (p90 {d['p90']:.2f})"


def _by_label(items: Sequence[dict[str, Any]], key: str) -> dict[str, dict[str, Any]]:
    return {str(x[key]): x for x in items}


def _rows(s: dict[str, Any]) -> dict[tuple[str, str], str]:
    """(section, metric) -> cell text of one campaign."""
    out: dict[tuple[str, str], str] = {}
    delays = _by_label(s.get("delay", {}).get("families", []), "family")
    rocs = _by_label(s.get("roc", []), "family")
    for fam in s["detection"]:
        name = fam["family"]
        out[(name, "P_D, all magnitudes")] = _prop(fam)
        d_fam = delays.get(name, {})
        d_bins = _by_label(d_fam.get("bins", []), "label")
        r_fam = rocs.get(name, {})
        r_bins = _by_label(r_fam.get("bins", []), "label")
        out[(name, "delay, all")] = _delay(d_fam)
        if r_fam.get("auc") is not None:
            out[(name, "ROC AUC, all")] = f"{r_fam['auc']:.3f}"
        for b in fam.get("bins", []):
            lab = b["label"]
            out[(name, f"P_D {lab}")] = _prop(b)
            out[(name, f"delay {lab}")] = _delay(d_bins.get(lab))
            auc = r_bins.get(lab, {}).get("auc")
            out[(name, f"ROC AUC {lab}")] = "-" if auc is None else f"{auc:.3f}"
    fa = s["false_alarms"]
    out[("false alarms", "fault-free runs")] = _rate(fa.get("fault_free"))
    out[("false alarms", "pre-onset segments")] = _rate(fa.get("pre_onset"))
    iso = s.get("isolation", {})
    out[("isolation", "isolated correctly")] = _prop(iso.get("accuracy"))
    out[("isolation", "injected equation among the candidates")] = _prop(iso.get("injected_among_candidates"))
    return out


def compare_rows(summaries: Sequence[dict[str, Any]]) -> list[dict[str, Any]]:
    """The comparison as data: one ``{section, metric, values}`` per row of the table,
    ``values`` holding each campaign's cell (None where it has none)."""
    cells = [_rows(s) for s in summaries]
    order: list[tuple[str, str]] = []
    for c in cells:
        order += [key for key in c if key not in order]
    return [{"section": sec, "metric": m, "values": [c.get((sec, m)) for c in cells]} for sec, m in order]


def compare_summaries(summaries: Sequence[dict[str, Any]], names: Sequence[str]) -> str:
    """A Markdown table, one column per campaign, one row per metric.

    Examples
    --------
    >>> s = {"detection": [{"family": "f", "k": 1, "n": 2, "p": 0.5, "ci": [0.1, 0.9], "bins": []}],
    ...      "false_alarms": {"fault_free": None, "pre_onset": None}}
    >>> print(compare_summaries([s], ["a"]))
    | | a |
    |---|---|
    | **f** | |
    | P_D, all magnitudes | 1/2: 0.50 [0.10, 0.90] |
    | delay, all | - |
    | **false alarms** | |
    | fault-free runs | - |
    | pre-onset segments | - |
    | **isolation** | |
    | isolated correctly | - |
    | injected equation among the candidates | - |
    """
    if len(summaries) != len(names):
        raise ValueError("one name per summary")
    cells = [_rows(s) for s in summaries]
    order: list[tuple[str, str]] = []
    for c in cells:
        for key in c:
            if key not in order:
                order.append(key)
    sections: list[str] = []
    for sec, _ in order:
        if sec not in sections:
            sections.append(sec)
    lines = ["| | " + " | ".join(names) + " |", "|---|" + "---|" * len(names)]
    for sec in sections:
        lines.append(f"| **{sec}** |" + " |" * len(names))
        for s_, metric in order:
            if s_ == sec:
                lines.append(f"| {metric} | " + " | ".join(c.get((sec, metric), "-") for c in cells) + " |")
    return "\n".join(lines)
