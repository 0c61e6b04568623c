"""The per-fault table of docs/sensor_faults.md from a finished campaign (a measurement).

For each fault family of the campaign: the residuals of the FDI unit's bank whose fault set
holds the family's equation (structural sensitivity), P_D (Wilson 95 %), P_D within 5 s of the onset, the median delay, and, over the detected runs,
how often the isolation set holds the injected sensor or component and how often it names
only it (component level; a fault of every GPS output counts every GPS channel as it).

    python tests/benchmarks/sensor_suite_table.py RESULTS_FOLDER
"""

from __future__ import annotations

import json
import re
import sys
from pathlib import Path

import numpy as np
import pandas as pd

import fdi
from testbed.config.binding import parse_binding
from testbed.intervals import wilson

MODELS = Path(fdi.__file__).parent / "models"


def _fmt(k: int, n: int) -> str:
    if n == 0:
        return "-"
    lo, hi = wilson(k, n) or (float("nan"), float("nan"))
    return f"{k}/{n}: {k / n:.2f} [{lo:.2f}, {hi:.2f}]"


def main() -> None:
    folder = Path(sys.argv[1])
    rows = pd.read_parquet(folder / "rows.parquet")
    meta = json.loads((folder / "campaign.json").read_text())["campaign"]
    base = meta.get("base") or {}
    model = Path(str(base.get("model") or "fixed_wing_uav")).name.removesuffix(".yaml")
    binding = parse_binding(MODELS / f"{model}.binding.yaml")
    bank = json.loads((MODELS / f"{model}.bank.json").read_text())
    found = re.search(r"at commit `([0-9a-f]+)`", (folder / "report.md").read_text())
    print(f"# {folder.name}: commit {found.group(1) if found else '?'}, root seed {meta.get('root_seed')}")
    print()
    print(
        "| fault | magnitude | residuals that see it | P_D | P_D within 5 s | median delay [s] | isolated to a set holding it | named alone |"
    )
    print("|---|---|---|---|---|---|---|---|")
    for family, g in rows[(rows.group == "faulty") & (rows.status == "ok")].groupby("family", sort=False):
        kind, target = family.split(":", 1)
        channels = [ch for ch in binding.sensors if ch == target or ch.endswith(f"_{target}")]
        if channels:  # a channel, or a sensor by name (gps: every GPS channel)
            eqs = {binding.sensors[ch].equation for ch in channels}
            truths = {f"sensor:{ch}" for ch in channels}
        else:
            comp = next(
                (c for c in binding.components.values() if any(target in t for t in c.faults.values())), None
            )
            eqs = set(comp.equations) if comp is not None else set()
            truths = {next((n for n, c in binding.components.items() if c is comp), target)}
        seeing = [r["name"] for r in bank["generators"] if eqs & set(r["faults"])]
        mags = sorted({round(float(m), 4) for m in g.magnitude if m == m})
        mag = "held" if not mags else f"{mags[0]:g}" if len(mags) == 1 else f"{mags[0]:g} to {mags[-1]:g}"
        n = len(g)
        det = g[g.detected.astype(bool)]
        fast = int((det.detection_delay_s <= 5.0).sum())
        delay = float(np.median(det.detection_delay_s)) if len(det) else float("nan")
        holds = sum(bool(truths & set(c)) for c in det.candidates)
        alone = sum(len(c) > 0 and set(c) <= truths for c in det.candidates)
        print(
            f"| {kind} {target} | {mag} | {len(seeing)} | {_fmt(len(det), n)} | {_fmt(fast, n)} | "
            f"{delay:.2f} | {_fmt(holds, len(det))} | {_fmt(alone, len(det))} |"
        )
    ff = rows[(rows.group == "fault_free") & (rows.status == "ok")]
    hours = float(ff.exposure_s.sum()) / 3600.0
    print()
    print(
        f"Fault-free: {int(ff.false_alarms.sum())} false alarms in {hours:.3f} monitored hours ({len(ff)} runs)."
    )


if __name__ == "__main__":
    main()
