"""The tables of docs/experiments/alfa.md from ``testbed replay --dataset alfa ... --json``
outputs (a measurement): the per-flight table of the first evaluation, and the pooled figures of
each, side by side, with the stamp (commit, machine) each evaluation recorded.

    python tests/benchmarks/alfa_table.py results/alfa/alfa_evaluation.json [OTHER.json ...]
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

from testbed.intervals import poisson_rate, wilson


def _flight_table(ev: dict) -> list[str]:
    out = [
        "| flight | failure | onset [s] | detected | delay [s] | false alarms (at [s]) | fault-free [min] "
        "| first alarm after the onset by | isolation |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    for r in ev["rows"]:
        name = r["flight"].removeprefix("carbonZ_")
        det = "-" if r["detected"] is None else ("yes" if r["detected"] else "no")
        fa = str(r["false_alarms"]) + (
            f" ({', '.join(f'{t:g}' for t in r['false_alarm_times_s'])})" if r["false_alarm_times_s"] else ""
        )
        if r["raised_by"]:
            by = f"`{r['raised_by'][0]['residual']}` (+{r['raised_by'][0]['first_alarm_after_onset_s'] - r['onset_s']:.2f} s)"
        elif r["failure"] != "none":
            by = r["structural"]
        else:
            by = "-"
        iso = r["isolation"]
        hyps = iso["candidates"]
        shown = ", ".join(hyps[:4]) + (f" (+{len(hyps) - 4})" if len(hyps) > 4 else "")
        iso_text = f"{shown} ({iso['rule']})" if hyps and r["failure"] != "none" else "-"
        out.append(
            f"| {name} | {r['failure']} | {r['onset_s'] if r['onset_s'] is not None else '-'} | {det} "
            f"| {r['detection_delay_s'] if r['detection_delay_s'] is not None else '-'} | {fa} "
            f"| {60 * r['flight_hours']:.2f} | {by} | {iso_text} |"
        )
    return out


def _pooled(evs: list[tuple[str, dict]]) -> list[str]:
    head = "| pooled | " + " | ".join(label for label, _ in evs) + " |"
    out = [head, "|---|" + "---|" * len(evs)]

    def row(name: str, cells: list[str]) -> None:
        out.append(f"| {name} | " + " | ".join(cells) + " |")

    sums = [ev["summary"] for _, ev in evs]
    row("fault-free time (after settling and tare)", [f"{s['fault_free_minutes']:.1f} min" for s in sums])
    cells = []
    for s in sums:
        lo, hi = poisson_rate(s["false_alarms"], s["fault_free_hours"])
        rate = s["false_alarms"] / s["fault_free_hours"] if s["fault_free_hours"] else 0.0
        cells.append(
            f"{s['false_alarms']} on {s['flights_with_false_alarms']} flights: {rate:.1f} /h [{lo:.1f}, {hi:.1f}]"
        )
    row("false alarms (exact Poisson 95 %)", cells)
    failures = sorted(
        {f for s in sums for f in s["by_failure"]}, key=["engine", "aileron", "elevator", "rudder"].index
    )
    for f in failures:
        cells = []
        for s in sums:
            b = s["by_failure"].get(f)
            if b is None:
                cells.append("-")
                continue
            lo, hi = wilson(b["detected"], b["flights"]) or (0.0, 1.0)
            delay = f"{b['median_delay_s']} s" if b["median_delay_s"] is not None else "-"
            cells.append(f"{b['detected']}/{b['flights']} [{lo:.2f}, {hi:.2f}], median delay {delay}")
        row(f"{f}: detected (Wilson 95 %)", cells)
    row(
        "produced at",
        [f"`{ev.get('stamp', {}).get('commit', '?')}`, {ev.get('policy', '?')}" for _, ev in evs],
    )
    return out


def main() -> None:
    evs = []
    for arg in sys.argv[1:]:
        ev = json.loads(Path(arg).read_text(encoding="utf-8"))
        evs.append((ev.get("policy", Path(arg).parent.name), ev))
    print("\n".join(_flight_table(evs[0][1])))
    print()
    print("\n".join(_pooled(evs)))


if __name__ == "__main__":
    main()
