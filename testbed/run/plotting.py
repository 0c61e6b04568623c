"""``residuals.png`` in the style of the paper's Fig. 3, drawn from a result folder.

The Sec. V-C propeller residual is drawn first and largest; below it the triggered
residuals in order of their first alarm (or, in a silent run, those that came closest to
their thresholds). Each panel shows the residual, its threshold band (calibrated mean +-
J std), the settling window, the fault onset and the residual's first alarm; each y axis
carries the residual's unit (its residual equation's, from ``summary.json``).
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

from fdi.errors import TestbedError

MAX_PANELS = 7


def _load(result_dir: Path) -> tuple[dict[str, Any], Any]:
    import pandas as pd

    s_path = result_dir / "summary.json"
    t_path = result_dir / "timeseries.parquet"
    if not s_path.is_file():
        raise TestbedError(f"{result_dir}: no summary.json (not a result folder)")
    summary = json.loads(s_path.read_text(encoding="utf-8"))
    if summary.get("status") != "ok":
        raise TestbedError(f"{result_dir}: the run {summary.get('status')}; nothing to plot")
    if not t_path.is_file():
        raise TestbedError(f"{result_dir}: no timeseries.parquet")
    return summary, pd.read_parquet(t_path)


def chosen_residuals(summary: dict[str, Any]) -> list[str]:
    """Which residuals to draw, the binding's highlighted residual first."""
    res = summary["residuals"]
    prop = (summary.get("highlight") or {}).get("residual")
    trig = sorted((r for r in res if r["first_alarm_s"] is not None), key=lambda r: r["first_alarm_s"])
    if not trig:
        trig = sorted(res, key=lambda r: -(r["peak_ratio"] or 0.0))
    names = [prop] if prop else []
    names += [r["id"] for r in trig if r["id"] != prop]
    return names[:MAX_PANELS]


def plot_run(result_dir: Path, path: Path | None = None) -> Path:
    """Draw ``residuals.png`` for a result folder; returns the image path."""
    summary, df = _load(result_dir)
    out = path or (result_dir / "residuals.png")
    draw(summary, df, out)
    return out


def draw(summary: dict[str, Any], df: Any, path: Path | None = None) -> Any:
    """The figure of a result (its ``summary.json`` content and time series); saved to
    ``path`` and closed when given, returned open otherwise."""
    import matplotlib

    if path is not None:
        matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    names = chosen_residuals(summary)
    by_id = {r["id"]: r for r in summary["residuals"]}
    t = df.index.to_numpy()
    onset = summary.get("onset_s")
    settle = summary["calibration"]["settling_s"]
    live = summary["calibration"]["live_from_s"]
    n = len(names)
    ratios = [2.2] + [1.0] * (n - 1)
    fig, axes = plt.subplots(
        n, 1, figsize=(9.0, 2.6 + 1.45 * n), sharex=True, squeeze=False, gridspec_kw={"height_ratios": ratios}
    )
    for k, (ax, name) in enumerate(zip(axes[:, 0], names, strict=True)):
        info = by_id[name]
        r = df[name].to_numpy()
        lo, hi = info["band"]
        ax.plot(t, r, lw=0.9 if k else 1.1, color="tab:blue", label="residual")
        if lo is not None and hi is not None:
            ax.axhspan(lo, hi, color="tab:green", alpha=0.13, label="threshold band")
            ax.axhline(lo, color="tab:green", lw=0.8, ls="--")
            ax.axhline(hi, color="tab:green", lw=0.8, ls="--")
            pad = 0.6 * (hi - lo)
            vals = r[t >= live]
            ymin = min(lo - pad, float(vals.min())) if len(vals) else lo - pad
            ymax = max(hi + pad, float(vals.max())) if len(vals) else hi + pad
            ax.set_ylim(ymin - 0.05 * (ymax - ymin), ymax + 0.05 * (ymax - ymin))
        ax.axvspan(t[0], settle, color="0.8", alpha=0.6, label="settling")
        ax.axvspan(settle, live, color="0.9", alpha=0.6, label="tare window")
        if onset is not None:
            ax.axvline(onset, color="tab:red", lw=1.2, ls="--", label=f"fault onset {onset:g} s")
        fa = info["first_alarm_s"]
        if fa is not None:
            ax.axvline(fa, color="tab:orange", lw=1.4, label=f"first alarm {fa:.2f} s")
        sens = ", ".join(info["sensitive_to"][:8]) + (" ..." if len(info["sensitive_to"]) > 8 else "")
        highlight = summary.get("highlight") or {}
        title = f"{name}" + (f" ({highlight['label']})" if name == highlight.get("residual") else "")
        ax.set_title(f"{title}  -  sensitive to {sens or 'no fault'}", fontsize=8, loc="left")
        ax.set_ylabel(f"[{info.get('unit', '?')}]", fontsize=7)
        ax.grid(True, lw=0.3)
        ax.tick_params(labelsize=7)
        if k == 0:
            ax.legend(fontsize=7, loc="upper left", ncol=3)
    axes[-1, 0].set_xlabel("time [s]")
    faults = (
        "; ".join(f"{f['kind']} on {f['target']} at {f['onset_s']:g} s" for f in summary["faults"])
        or "fault-free"
    )
    det = summary.get("detection_time_s")
    seed = f"seed {summary['seed']}" if summary.get("seed") is not None else summary.get("kind", "replay")
    head = f"{summary['scenario']} ({seed}): {faults}"
    if det is not None:
        head += f"\ndetected at {det:.2f} s (delay {summary['detection_delay_s']:.2f} s)"
        iso = summary["isolation"]
        if iso["hypotheses"]:
            head += f"; isolated to {', '.join(iso['hypotheses'][:6])}"
    fig.suptitle(head, fontsize=9)
    fig.tight_layout()
    if path is None:
        return fig
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return fig
