"""The campaign report: PNG plots and ``report.md``, drawn from the summary and the rows.

* ``roc.png``: ROC per fault family and magnitude bin (threshold-multiplier sweep), with
  the calibrated operating point (multiplier 1) and the AUC in the legend;
* ``delay_ecdf.png``: share of the faulty runs detected within a delay, per magnitude bin;
* ``detection_vs_magnitude.png``: detection probability per magnitude bin, Wilson bars;
* ``confusion.png``: injected component against diagnosed components (runs per cell on one
  colour scale, with a colour bar);
* ``estimates.png``: the estimated fault magnitude (isolation by fault estimation,
  :mod:`testbed.run.isolate.estimation`) against the injected one, with its interval;
* ``report.md``: the tables behind the plots;
* ``report.html``: the same report as one self-contained page (plots embedded, a contents
  list of anchored sections, tables sortable by a click on a column header).

``testbed report CAMPAIGN_DIR`` rebuilds all of it from the stored rows.
"""

from __future__ import annotations

import os
from collections.abc import Sequence
from pathlib import Path
from typing import Any, cast

from testbed.config.campaign import FaultFamily, family_from_dict
from testbed.stamp import stamp_line

from .rows import Row

PLOTS = ("roc.png", "delay_ecdf.png", "detection_vs_magnitude.png", "confusion.png", "estimates.png")
REPORT = "report.md"
HTML_REPORT = "report.html"


def _save(fig: Any, path: Path) -> Path:
    """Lay out, write atomically (temporary name, then rename) and close a figure."""
    import matplotlib.pyplot as plt

    fig.tight_layout()
    tmp = path.with_name(f".{path.name}.{os.getpid()}.tmp.png")
    fig.savefig(tmp, dpi=110)
    os.replace(tmp, path)
    plt.close(fig)
    return path


#: Panels per row of a per-family figure: a report page shows four legibly.
PANELS_PER_ROW = 4


def _panels(n: int, width: float, height: float) -> tuple[Any, list[Any]]:
    """A figure of ``n`` panels (``width`` x ``height`` inches each), at most
    :data:`PANELS_PER_ROW` to a row; the unused cells of the last row are hidden."""
    import matplotlib.pyplot as plt

    n = max(1, n)
    cols = min(n, PANELS_PER_ROW)
    rows = -(-n // cols)
    fig, grid = plt.subplots(rows, cols, figsize=(width * cols, height * rows), squeeze=False)
    axes = list(grid.ravel())
    for ax in axes[n:]:
        ax.set_visible(False)
    return fig, axes[:n]


def _bin_center(b: dict[str, Any]) -> float:
    lo, hi = b["bin"]
    return 0.5 * (lo + hi)


def plot_roc(summary: dict[str, Any], path: Path) -> Path:

    fams = summary["roc"]
    fig, axes = _panels(len(fams), 5.4, 5.0)
    for ax, r in zip(axes, fams):
        c = r["curve"]
        ax.plot(c["fpr"], c["tpr"], color="k", lw=1.8, label=f"all magnitudes (AUC {_f(r['auc'])})")
        for b in r["bins"]:
            cb = b["curve"]
            ax.plot(cb["fpr"], cb["tpr"], lw=1.0, label=f"{b['label']} (AUC {_f(b['auc'])})")
        op = r["operating_point"]
        if op["fpr"] is not None and op["tpr"] is not None:
            ax.plot([op["fpr"]], [op["tpr"]], "o", color="tab:red", label="calibrated thresholds (x1)")
        ax.plot([0, 1], [0, 1], ls=":", color="0.6", lw=0.8)
        ax.set_xlim(-0.02, 1.02)
        ax.set_ylim(-0.02, 1.02)
        ax.set_xlabel(f"false-alarm probability per run ({r['negatives_from']}) [-]")
        ax.set_ylabel("detection probability [-]")
        ax.set_title(f"{r['family']}: threshold multiplier sweep", fontsize=9)
        ax.grid(True, lw=0.3)
        ax.legend(fontsize=7, loc="lower right")
    return _save(fig, path)


def plot_delay_ecdf(
    summary: dict[str, Any], rows: Sequence[Row], families: Sequence[FaultFamily], path: Path
) -> Path:

    from .stats import bin_label, binned, ecdf

    fams = summary["delay"]["families"]
    fig, axes = _panels(len(fams), 5.4, 4.4)
    by_label = {f.label: f for f in families}
    for ax, d in zip(axes, fams):
        fam = by_label.get(d["family"])
        fr = [r for r in rows if r.ok and r.family == d["family"]]
        groups = [("all magnitudes", fr)]
        if fam is not None:
            groups += [(bin_label(lo, hi), sel) for (lo, hi), sel in binned(fam, fr)]
        for k, (label, sel) in enumerate(groups):
            delays = [r.detection_delay_s for r in sel if r.detected and r.detection_delay_s is not None]
            if not sel:
                continue
            x, p = ecdf(delays)
            y = [q * len(delays) / len(sel) for q in p]  # the share of all runs of the bin
            ax.step(
                [0.0, *x],
                [0.0, *y],
                where="post",
                lw=1.8 if k == 0 else 1.0,
                color="k" if k == 0 else None,
                label=f"{label} ({len(delays)}/{len(sel)} detected)",
            )
        ax.set_xlabel("detection delay [s]")
        ax.set_ylabel("share of faulty runs detected within the delay [-]")
        ax.set_ylim(-0.02, 1.02)
        ax.set_title(
            f"{d['family']}: median {_f(d['median'], '.2f')} s, p90 {_f(d['p90'], '.2f')} s, max {_f(d['max'], '.2f')} s",
            fontsize=9,
        )
        ax.grid(True, lw=0.3)
        ax.legend(fontsize=7, loc="upper left")
    return _save(fig, path)


def plot_detection(summary: dict[str, Any], path: Path) -> Path:

    dets = summary["detection"]
    fig, axes = _panels(len(dets), 5.4, 4.2)
    for ax, d in zip(axes, dets):
        bins = [b for b in d["bins"] if b["n"]]
        x = [_bin_center(b) for b in bins]
        p = [b["p"] for b in bins]
        lo = [max(0.0, b["p"] - b["ci"][0]) for b in bins]
        hi = [max(0.0, b["ci"][1] - b["p"]) for b in bins]
        ax.errorbar(
            x,
            p,
            yerr=[lo, hi],
            fmt="o-",
            capsize=4,
            color="tab:blue",
            label=f"Wilson {round(100 * summary['confidence'])}% interval",
        )
        for xi, b in zip(x, bins):
            ax.annotate(
                f"{b['k']}/{b['n']}", (xi, b["p"]), textcoords="offset points", xytext=(6, -12), fontsize=7
            )
        if d.get("chance") is not None:
            ax.axhline(
                d["chance"], ls="--", color="tab:gray", lw=1.0, label="chance: a false alarm after the onset"
            )
        ax.set_ylim(-0.03, 1.05)
        ax.set_xlabel(_magnitude_label(d["kind"], d["target"]), fontsize=8)
        ax.set_ylabel("detection probability [-]")
        ax.set_title(f"{d['family']}: {d['k']}/{d['n']} detected", fontsize=9)
        ax.grid(True, lw=0.3)
        ax.legend(fontsize=7, loc="lower right")
    return _save(fig, path)


def _magnitude_label(kind: str, target: str) -> str:
    """``propeller_damage magnitude [1]`` and, below, what the magnitude does."""
    from testbed.truth.faults import FAULT_KINDS

    from .rows import magnitude_unit

    cls = FAULT_KINDS.get(kind)
    # every fault class has a description ("" when it has none)
    what = f"\n({cls.description})" if cls is not None and cls.description else ""
    return f"{kind} magnitude [{magnitude_unit(kind, target) or '?'}]{what}"


def plot_confusion(summary: dict[str, Any], path: Path) -> Path:
    """Runs per (injected, diagnosed) cell on one colour scale for the whole matrix, with a
    colour bar; square cells, so the figure grows with the matrix in both directions."""
    import matplotlib.pyplot as plt
    import numpy as np

    iso = summary["isolation"]
    m = np.asarray(iso["matrix"], float) if iso["matrix"] else np.zeros((1, 1))
    runs = np.asarray(iso["runs"] or [1], float)
    rows, cols = m.shape
    cell = 0.42  # inches
    fig, ax = plt.subplots(figsize=(min(16.0, 3.8 + cell * cols), min(12.0, 2.6 + cell * rows)))
    vmax = max(1.0, float(m.max()))
    image = ax.imshow(m, cmap="Blues", vmin=0, vmax=vmax, aspect="equal")
    from matplotlib.ticker import MaxNLocator
    from mpl_toolkits.axes_grid1 import make_axes_locatable

    cax = make_axes_locatable(ax).append_axes("right", size=0.15, pad=0.1)
    bar = fig.colorbar(image, cax=cax, ticks=MaxNLocator(integer=True))
    bar.set_label("runs [-]", fontsize=8)
    bar.ax.tick_params(labelsize=7)
    for i in range(rows):
        for j in range(cols):
            if m[i, j]:
                ax.text(
                    j,
                    i,
                    f"{int(m[i, j])}",
                    ha="center",
                    va="center",
                    fontsize=7,
                    color="white" if m[i, j] > 0.6 * vmax else "black",
                )
    ax.set_xticks(range(len(iso["diagnosed"])), iso["diagnosed"], rotation=40, ha="right", fontsize=7)
    ax.set_yticks(
        range(len(iso["injected"])), [f"{t} ({int(n)})" for t, n in zip(iso["injected"], runs)], fontsize=7
    )
    ax.set_xlabel("diagnosed candidate component (a run counts in each of its candidates)", fontsize=8)
    ax.set_ylabel("injected component (runs)", fontsize=8)
    acc = iso["accuracy"]
    ax.set_title(
        f"isolation: {acc['k']}/{acc['n']} detected faults isolated correctly" if acc["n"] else "isolation",
        fontsize=9,
    )
    return _save(fig, path)


def estimated_runs(rows: Sequence[Row]) -> dict[str, list[Row]]:
    """Family -> its detected runs whose best-fitting hypothesis is the injected one (their
    estimate is in the fault kind's unit, comparable with the injected magnitude)."""
    out: dict[str, list[Row]] = {}
    for r in rows:
        if not (r.ok and r.faulty and r.detected and r.family and r.magnitude is not None):
            continue
        out.setdefault(r.family, [])
        if r.estimate is not None and r.estimate_hypothesis in r.injected:
            out[r.family].append(r)
    return out


def plot_estimates(rows: Sequence[Row], path: Path) -> Path:
    """Estimated against injected magnitude per family, with the 95 % intervals."""

    fams = estimated_runs(rows)
    fig, axes = _panels(len(fams), 4.6, 4.2)
    for ax, (fam, sel) in zip(axes, sorted(fams.items())):
        detected = sum(1 for r in rows if r.ok and r.family == fam and r.detected)
        if sel:
            # estimated_runs keeps the runs with both a magnitude and an estimate
            x = cast("list[float]", [r.magnitude for r in sel])
            y = cast("list[float]", [r.estimate for r in sel])
            e = [1.96 * (r.estimate_std or 0.0) for r in sel]
            ax.errorbar(x, y, yerr=e, fmt="o", ms=3, lw=0.8, capsize=2)
            lo, hi = min(x + y), max(x + y)
            ax.plot([lo, hi], [lo, hi], "k--", lw=0.8, label="estimate = injected")
            ax.legend(fontsize=7, loc="upper left")
        from .rows import magnitude_unit

        kind, _, target = fam.partition(":")
        unit = magnitude_unit(kind, target) or "?"
        ax.set_xlabel(f"injected magnitude [{unit}]")
        ax.set_ylabel(f"estimated magnitude [{unit}]")
        ax.set_title(
            f"{fam}\n{len(sel)} of {detected} detected runs estimated as the injected fault", fontsize=9
        )
        ax.grid(True, lw=0.3)
    return _save(fig, path)


def estimate_table(rows: Sequence[Row]) -> list[str]:
    """Markdown lines: per family, how close the estimates come to the injected magnitude."""
    out = [
        "## Fault estimates",
        "",
        "Detected runs whose best-fitting hypothesis is the injected one; error = estimate - injected.",
        "",
        "| family | runs estimated / detected | median abs error | p90 abs error | injected inside the 95 % interval |",
        "|---|---|---|---|---|",
    ]
    for fam, sel in sorted(estimated_runs(rows).items()):
        detected = sum(1 for r in rows if r.ok and r.family == fam and r.detected)
        err = sorted(
            abs(r.estimate - r.magnitude) for r in sel if r.estimate is not None and r.magnitude is not None
        )
        inside = sum(
            1
            for r in sel
            if r.estimate is not None and r.magnitude is not None
            and abs(r.estimate - r.magnitude) <= 1.96 * (r.estimate_std or 0.0)
        )  # fmt: skip
        med = err[len(err) // 2] if err else None
        p90 = err[min(len(err) - 1, int(0.9 * len(err)))] if err else None
        out.append(
            f"| {fam} | {len(sel)}/{detected} | {_f(med, '.3g')} | {_f(p90, '.3g')} | {inside}/{len(sel)} |"
        )
    return out


def _f(x: float | None, fmt: str = ".3f") -> str:
    return "-" if x is None else format(x, fmt)


def _ci(p: dict[str, Any], digits: int = 3) -> str:
    if not p["n"]:
        return "-"
    lo, hi = p["ci"]
    return f"{p['p']:.{digits}f} [{lo:.{digits}f}, {hi:.{digits}f}]"


def markdown(summary: dict[str, Any], rows: Sequence[Row] = ()) -> str:
    """``report.md``."""
    c = round(100 * summary["confidence"])
    runs = summary["runs"]
    out = [
        f"# Campaign `{summary['campaign']}`",
        "",
        f"Root seed {summary['root_seed']}, fingerprint `{summary['fingerprint']}`.",
        "",
        stamp_line([summary["root_seed"]]),
        "",
        f"Runs: {runs['stored']} stored of {runs['planned']['faulty'] + runs['planned']['fault_free']} planned; "
        f"scored {runs['scored']['faulty']} faulty and {runs['scored']['fault_free']} fault-free; "
        f"{runs['diverged']} diverged, {runs['error']} raised, {runs['crashed']} crashed.",
    ]
    if "calibration" in summary:
        cal = summary["calibration"]
        out += [
            "",
            f"Thresholds calibrated once per FDI unit: {cal['fdi_units']} unit(s), each with its own parameter "
            f"errors and {cal['flights_per_unit']} dispersed fault-free flights ({cal['completed']} completed).",
            "",
            "| FDI unit | parameter error margin | level | excluded residuals | P_D | false alarms |",
            "|---|---|---|---|---|---|",
        ]
        by_unit = {u["unit"]: u for u in summary.get("units", [])}
        for u in cal["units"]:
            st = by_unit.get(u["unit"])
            pd_s = _ci(st["detection"]) if st else "-"
            fa_s = f"{st['false_alarms']['alarms']} in {st['false_alarms']['hours']:.3f} h" if st else "-"
            out.append(
                f"| {u['unit']} | {u['parameter_error']:g} | {_f(u['level'], '.6f')} | {len(u['excluded'])} | {pd_s} | {fa_s} |"
            )
    out += [
        "",
        f"## Detection probability (Wilson {c}%)",
        "",
        "| family | magnitude | detected | P_D |",
        "|---|---|---|---|",
    ]
    for d in summary["detection"]:
        out.append(f"| {d['family']} | all | {d['k']}/{d['n']} | {_ci(d)} |")
        if d.get("chance") is not None:
            out.append(f"| | chance level (a false alarm after the onset) | | {d['chance']:.3f} |")
        for b in d["bins"]:
            out.append(f"| | {b['label']} | {b['k']}/{b['n']} | {_ci(b)} |")
    fa = summary["false_alarms"]
    out += [
        "",
        f"## False alarms per flight hour (exact Poisson {c}%)",
        "",
        "Monitored time only: after the settling and tare windows, up to the onset (faulty runs) or the end.",
        "",
        "| segments | runs | alarms | hours | rate [1/h] | runs with a false alarm |",
        "|---|---|---|---|---|---|",
    ]
    for key, name in (
        ("fault_free", "fault-free runs"),
        ("pre_onset", "pre-onset segments"),
        ("combined", "pooled"),
    ):
        f = fa[key]
        rate = (
            "-"
            if f["rate_per_hour"] is None
            else f"{f['rate_per_hour']:.2f} [{f['ci'][0]:.2f}, {f['ci'][1]:.2f}]"
        )
        out.append(
            f"| {name} | {f['runs']} | {f['alarms']} | {f['hours']:.3f} | {rate} | {_ci(f['runs_with_false_alarm'])} |"
        )
    if summary.get("turbulence"):
        # one row per family, one column per condition: the families outnumber the conditions
        conds = summary["turbulence"]
        out += [
            "",
            "## By turbulence (all magnitudes)",
            "",
            "P_D per fault family (detected/runs: rate [95 % Wilson interval]) and the false-alarm rate, per condition.",
            "",
            "| family | " + " | ".join(t["condition"] for t in conds) + " |",
            "|---|" + "---|" * len(conds),
        ]
        for k, d in enumerate(summary["detection"]):
            cells = " | ".join(
                f"{t['detection'][k]['k']}/{t['detection'][k]['n']}: {_ci(t['detection'][k])}" for t in conds
            )
            out.append(f"| P_D {d['family']} | {cells} |")
        rates = []
        for t in conds:
            f = t["false_alarms"]
            rates.append(
                "-"
                if f["rate_per_hour"] is None
                else f"{f['rate_per_hour']:.2f} [{f['ci'][0]:.2f}, {f['ci'][1]:.2f}]"
            )
        out.append("| false alarms [1/h] | " + " | ".join(rates) + " |")
    out += [
        "",
        "## Detection delay [s]",
        "",
        "| family | magnitude | n | median | p90 | max |",
        "|---|---|---|---|---|---|",
    ]
    for d in summary["delay"]["families"]:
        out.append(
            f"| {d['family']} | all | {d['n']} | {_f(d['median'], '.2f')} | {_f(d['p90'], '.2f')} | {_f(d['max'], '.2f')} |"
        )
        for b in d["bins"]:
            out.append(
                f"| | {b['label']} | {b['n']} | {_f(b['median'], '.2f')} | {_f(b['p90'], '.2f')} | {_f(b['max'], '.2f')} |"
            )
    iso = summary["isolation"]
    out += [
        "",
        "## Isolation",
        "",
        f"Detected faults isolated correctly: {_ci(iso['accuracy'])} ({iso['accuracy']['k']}/{iso['accuracy']['n']}); "
        f"injected fault among the candidates: {_ci(iso['injected_among_candidates'])}; "
        f"mean candidates per detected run: {_f(iso['mean_candidates'], '.1f')}.",
        "",
        "| injected (runs) | " + " | ".join(iso["diagnosed"]) + " |",
        "|---|" + "---|" * len(iso["diagnosed"]),
    ]
    for t, n, row in zip(iso["injected"], iso["runs"], iso["matrix"]):
        out.append(f"| {t} ({n}) | " + " | ".join(str(v) if v else "" for v in row) + " |")
    out += [
        "",
        "## ROC (threshold multiplier sweep)",
        "",
        "| family | magnitude | AUC | FPR at x1 | TPR at x1 |",
        "|---|---|---|---|---|",
    ]
    for r in summary["roc"]:
        op = r["operating_point"]
        out.append(f"| {r['family']} | all | {_f(r['auc'])} | {_f(op['fpr'])} | {_f(op['tpr'])} |")
        for b in r["bins"]:
            ob = b["operating_point"]
            out.append(f"| | {b['label']} | {_f(b['auc'])} | {_f(ob['fpr'])} | {_f(ob['tpr'])} |")
    if rows:
        out += ["", *estimate_table(rows)]
    out += ["", "## Plots", ""] + [f"![{p[:-4]}]({p})" for p in PLOTS]
    if runs["failures"]:
        out += ["", "## Runs without scores", ""] + [
            f"- `{f['run_id']}` {f['status']}: {f['reason']}" for f in runs["failures"]
        ]
    return "\n".join(out) + "\n"


def write_report(folder: Path, summary: dict[str, Any], rows: Sequence[Row]) -> Path:
    """Draw the plots and write ``report.md`` into ``folder``; returns the Markdown path."""
    import json

    import matplotlib

    matplotlib.use("Agg")
    folder = Path(folder)
    record = json.loads((folder / "campaign.json").read_text(encoding="utf-8"))
    families = [family_from_dict(d) for d in record["campaign"]["faults"]]
    plot_roc(summary, folder / PLOTS[0])
    plot_delay_ecdf(summary, rows, families, folder / PLOTS[1])
    plot_detection(summary, folder / PLOTS[2])
    plot_confusion(summary, folder / PLOTS[3])
    plot_estimates(rows, folder / PLOTS[4])
    text = markdown(summary, rows)
    for name, content in ((REPORT, text), (HTML_REPORT, html_report(text, folder))):
        tmp = folder / f".{name}.{os.getpid()}.tmp"
        tmp.write_text(content, encoding="utf-8")
        os.replace(tmp, folder / name)
    return folder / REPORT


_SORT_SCRIPT = """
document.querySelectorAll("table.sortable th").forEach(function (th, col) {
  th.title = "sort";
  th.addEventListener("click", function () {
    var table = th.closest("table"), body = table.tBodies[0];
    var index = Array.prototype.indexOf.call(th.parentNode.children, th);
    var up = th.dataset.order !== "up";
    th.parentNode.querySelectorAll("th").forEach(function (h) { delete h.dataset.order; });
    th.dataset.order = up ? "up" : "down";
    var key = function (row) {
      var text = row.children[index] ? row.children[index].textContent.trim() : "";
      var x = parseFloat(text);
      return isNaN(x) ? text : x;
    };
    Array.from(body.rows).sort(function (a, b) {
      var x = key(a), y = key(b);
      var c = (typeof x === typeof y) ? (x < y ? -1 : x > y ? 1 : 0) : (typeof x === "number" ? -1 : 1);
      return up ? c : -c;
    }).forEach(function (row) { body.appendChild(row); });
  });
});
"""
_STYLE = """
body { font-family: sans-serif; max-width: 72em; margin: 2em auto; padding: 0 1em; color: #222; }
table { border-collapse: collapse; margin: 0.8em 0; font-size: 0.9em; }
th, td { border: 1px solid #ccc; padding: 0.25em 0.6em; text-align: left; }
td:first-child { overflow-wrap: anywhere; }
table.matrix th + th { writing-mode: vertical-rl; transform: rotate(180deg); white-space: nowrap; }
div.wide { max-width: 100%; overflow-x: auto; }
th { background: #eef; cursor: pointer; }
th[data-order="up"]::after { content: " \\25B2"; } th[data-order="down"]::after { content: " \\25BC"; }
img { max-width: 100%; border: 1px solid #ddd; margin: 0.5em 0; }
code { background: #f4f4f4; padding: 0 0.2em; }
"""


def _inline(text: str) -> str:
    """Escape a line of the report's Markdown and render its ``code`` spans."""
    import html
    import re

    return re.sub(r"`([^`]*)`", r"<code>\1</code>", html.escape(text))


def _anchor(title: str, used: set[str]) -> str:
    import re

    base = re.sub(r"[^a-z0-9]+", "-", title.lower()).strip("-") or "section"
    slug, k = base, 1
    while slug in used:
        k += 1
        slug = f"{base}-{k}"
    used.add(slug)
    return slug


def html_report(text: str, folder: Path) -> str:
    """``report.html`` from the report's Markdown (headings, paragraphs, pipe tables, images
    and list items: the constructs :func:`markdown` writes), with the plots of ``folder``
    embedded as base64 PNG."""
    import base64
    import html

    lines = text.splitlines()
    body: list[str] = []
    toc: list[tuple[str, str]] = []
    used: set[str] = set()
    title = "campaign report"
    i = 0
    while i < len(lines):
        line = lines[i]
        if line.startswith("## "):
            name = line[3:].strip()
            slug = _anchor(name, used)
            toc.append((slug, name))
            body.append(f'<h2 id="{slug}"><a href="#{slug}">{_inline(name)}</a></h2>')
        elif line.startswith("# "):
            title = line[2:].strip().replace("`", "")
            body.append(f"<h1>{_inline(line[2:].strip())}</h1>")
        elif line.startswith("|"):
            block = []
            while i < len(lines) and lines[i].startswith("|"):
                block.append([c.strip() for c in lines[i].strip().strip("|").split("|")])
                i += 1
            head, rows = block[0], [r for r in block[1:] if not all(set(c) <= {"-"} for c in r)]
            kind = "sortable matrix" if len(head) > 10 else "sortable"  # many columns: vertical headers
            body.append(f'<div class="wide"><table class="{kind}"><thead><tr>')
            body.append("".join(f"<th>{_inline(c)}</th>" for c in head) + "</tr></thead><tbody>")
            body += ["<tr>" + "".join(f"<td>{_inline(c)}</td>" for c in r) + "</tr>" for r in rows]
            body.append("</tbody></table></div>")
            continue
        elif line.startswith("!["):
            alt, src = line[2:].split("](", 1)
            png = folder / src.rstrip(")")
            if png.is_file():
                data = base64.b64encode(png.read_bytes()).decode("ascii")
                body.append(f'<p><img alt="{html.escape(alt)}" src="data:image/png;base64,{data}"></p>')
        elif line.startswith("- "):
            body.append(f"<ul><li>{_inline(line[2:])}</li></ul>")
        elif line.strip():
            body.append(f"<p>{_inline(line)}</p>")
        i += 1
    contents = "".join(f'<li><a href="#{s}">{_inline(n)}</a></li>' for s, n in toc)
    return (
        '<!DOCTYPE html>\n<html lang="en">\n<head>\n<meta charset="utf-8">\n'
        f"<title>{html.escape(title)}</title>\n<style>{_STYLE}</style>\n</head>\n<body>\n"
        + body[0]
        + f"\n<nav><ul>{contents}</ul></nav>\n"
        + "\n".join(body[1:])
        + f"\n<script>{_SORT_SCRIPT}</script>\n</body>\n</html>\n"
    )
