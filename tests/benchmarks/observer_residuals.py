"""Why residuals are left out of the sequential calibration, and what output injection changes
(issue 26, items 1 and 2): a measurement, printed as the Markdown of
docs/experiments/observer-residuals.md.

One FDI unit of a campaign (default unit 0 of ``sensor_suite_mc_seq``) is calibrated by the
pipeline's own :func:`testbed.run.pipeline.calibrate_unit` on its own 16 dispersed fault-free
calibration flights, open loop and with observers, under four conditions that each remove one
nuisance of the truth model from the same flights (same seeds):

1. as drawn (turbulence, wind, the unit's parameter error, sensor turn-on biases);
2. calm air (no turbulence, no mean wind);
3. calm air and the FDI unit's parameters exact (the nominal values);
4. calm air, exact parameters and no sensor turn-on biases (white sensor noise only).

What is left out in condition 4 is neither turbulence, nor parameter error, nor bias: it is
dynamics the truth model has and the FDI model lacks, or integrator drift. A second table sweeps
the observer policy (``keep`` at ``at``) in condition 1; a third gives every generator's design.

    python tests/benchmarks/observer_residuals.py [CAMPAIGN] [UNIT] > docs/experiments/observer-residuals.md
    python tests/benchmarks/observer_residuals.py --noise-free [CAMPAIGN] [UNIT]

``--noise-free`` calibrates only condition 6 with every sensor's noise off as well, and prints
the two counts: what is left out then is the deterministic FDI-model/truth difference,
measured against the rule's noise-relative limit.
"""

from __future__ import annotations

import math
import sys
import time
from dataclasses import replace
from pathlib import Path
from typing import Any

from testbed.config import Observer, Scenario
from testbed.config.campaign import Campaign, load_campaign
from testbed.run.calibrate.calibration import Calibration
from testbed.run.flights import fly_flight
from testbed.run.pipeline import calibrate_unit
from testbed.run.unit import scenario_unit
from testbed.stamp import stamp_line

sys.path.insert(0, str(Path(__file__).resolve().parent))
from exclusion_causes import _register_truth, _start_at_truth

ROOT = Path(__file__).resolve().parents[2]
CONDITIONS = (
    ("as drawn", False, False, False, False),
    ("calm air", True, False, False, False),
    ("calm air, exact parameters", True, True, False, False),
    ("calm air, exact parameters, no turn-on biases", True, True, True, False),
    ("as drawn, states started at the truth", False, False, False, True),
    ("calm air, exact parameters, no turn-on biases, states started at the truth", True, True, True, True),
)
POLICY = Observer(keep=0.5, at=1.0)
SWEEP = ((0.5, 5.0), (0.5, 1.0), (0.3, 1.0), (0.2, 1.0), (0.1, 1.0))


NOISE = [True]  # False: sensor noise off too (--noise-free)


def _variant(sc: Scenario, calm: bool, nobias: bool) -> Scenario:
    tr = sc.truth
    if not NOISE[0]:
        tr = replace(
            tr,
            sensors=tuple(
                replace(s, errors=tuple((k, replace(e, noise=0.0, bias=0.0)) for k, e in s.errors))
                for s in tr.sensors
            ),
        )
    if calm:
        tr = replace(
            tr,
            turbulence=replace(tr.turbulence, level="none", wind_speed_20ft=0.0),
            wind=replace(tr.wind, north=0.0, east=0.0, down=0.0),
        )
    if nobias:
        tr = replace(
            tr,
            sensors=tuple(
                replace(s, errors=tuple((k, replace(e, bias=0.0)) for k, e in s.errors)) for s in tr.sensors
            ),
        )
    return replace(sc, truth=tr)


def calibrate(
    camp: Campaign,
    u: int,
    policy: Observer | None,
    *,
    calm: bool,
    exact: bool,
    nobias: bool,
    truth_start: bool = False,
) -> Calibration:
    """Unit ``u`` of ``camp`` calibrated on its own calibration flights under one condition."""
    draw = camp.calibration_draw(u, 0)
    sc = camp.scenario(draw)
    sc = replace(sc, fdi=replace(sc.fdi, observer=policy))
    unit = scenario_unit(sc, seed=0)  # drawn within fdi.parameter_error with seed 0
    # exact: the nominal parameters (the truth's); otherwise the draw the campaign gives the unit
    unit = (
        unit.with_parameters(unit.nominal)
        if exact
        else unit.drawn(sc.fdi.parameter_error, draw.parameter_seed)
    )
    flights = []
    for j in range(camp.calibration_flights):
        d = camp.calibration_draw(u, j)
        fl = fly_flight(_variant(camp.scenario(d).fault_free(), calm, nobias), unit, d.flight_seed)
        if truth_start:  # the guarded mechanism of exclusion_causes (no reused array id)
            _start_at_truth()
            _register_truth(fl, unit)
        flights.append(fl)
    cal, _ = calibrate_unit(unit, flights, sc.fdi.thresholds, key="observer-benchmark", observer=policy)
    return cal


def _f(x: float, nd: int = 2) -> str:
    return "-" if x is None or (isinstance(x, float) and not math.isfinite(x)) else f"{x:.{nd}f}"


def main(argv: list[str]) -> int:
    if "--noise-free" in argv:
        argv = [a for a in argv if a != "--noise-free"]
        NOISE[0] = False
        camp = load_campaign(
            Path(argv[1]) if len(argv) > 1 else ROOT / "scenarios" / "campaigns" / "sensor_suite_mc_seq.yaml"
        )
        u = int(argv[2]) if len(argv) > 2 else 0
        for pol in (None, POLICY):
            cal = calibrate(camp, u, pol, calm=True, exact=True, nobias=True, truth_start=True)
            print(
                f"noise-free, {'observers' if pol else 'open loop'}: {len(cal.excluded)} of {len(cal.residuals)} left out"
            )
        print(stamp_line([camp.root_seed]))
        return 0
    path = Path(argv[1]) if len(argv) > 1 else ROOT / "scenarios" / "campaigns" / "sensor_suite_mc_seq.yaml"
    u = int(argv[2]) if len(argv) > 2 else 0
    camp = load_campaign(path)
    t0 = time.perf_counter()
    rows: list[tuple[str, Calibration, Calibration]] = []
    for label, calm, exact, nobias, truth in CONDITIONS:
        kw = {"calm": calm, "exact": exact, "nobias": nobias, "truth_start": truth}
        open_cal = calibrate(camp, u, None, **kw)
        obs_cal = calibrate(camp, u, POLICY, **kw)
        rows.append((label, open_cal, obs_cal))
        print(f"{label}: {len(open_cal.excluded)} -> {len(obs_cal.excluded)}", file=sys.stderr, flush=True)
    names = sorted(set(rows[0][1].residuals))
    out: list[str] = []
    say = out.append
    say("# Observer-based residuals: what the stationarity rule leaves out, and why\n")
    say(
        f"Unit {u} of `{camp.name}` ({camp.calibration_flights} dispersed fault-free calibration flights of "
        f"{camp.base.truth.duration:.0f} s, sequential policy), calibrated by the pipeline's `calibrate_unit` "
        f"open loop and with observers (`fdi.observer: {{keep: {POLICY.keep}, at: {POLICY.at}}}`). Produced by "
        "`python tests/benchmarks/observer_residuals.py` in "
        f"{time.perf_counter() - t0:.0f} s.\n"
    )
    say("## Residuals left out of detection, per condition (same flights, same seeds)\n")
    say("| condition | left out, open loop | left out, observers | observers in use |")
    say("|---|---:|---:|---:|")
    for label, o, c in rows:
        used = len(c.observers.used) if c.observers else 0
        say(f"| {label} | {len(o.excluded)} of {len(names)} | {len(c.excluded)} of {len(names)} | {used} |")
    say("")
    say("## Per residual: left out (x) under each condition, open loop / observer\n")
    head = " | ".join(f"{i + 1}" for i in range(len(rows)))
    say(f"| residual | {head} | design (condition 1) | kept 1 s | kept 5 s | drift 60 s open / closed |")
    say("|---|" + "---|" * len(rows) + "---|---:|---:|---:|")
    design = rows[0][2].observers
    for n in names:
        if not any(n in o.excluded or n in c.excluded for _, o, c in rows):
            continue
        cells = " | ".join(
            ("x" if n in o.excluded else ".") + "/" + ("x" if n in c.excluded else ".") for _, o, c in rows
        )
        rep: Any = design.residuals.get(n) if design else None
        if rep is None:
            say(f"| `{n}` | {cells} | no dynamic states | | | |")
            continue
        form = rep.reason.split(";")[0] if not rep.used else rep.reason.split("); ")[-1]
        say(
            f"| `{n}` | {cells} | {form} | {_f(rep.kept_1s)} | {_f(rep.kept_5s)} | "
            f"{_f(rep.drift_open, 1)} / {_f(rep.drift_closed, 1)} |"
        )
    say("\nConditions: " + "; ".join(f"{i + 1} {c[0]}" for i, c in enumerate(CONDITIONS)) + ".\n")
    say("## Observer policy sweep (condition 1)\n")
    say("| keep | at [s] | left out | observers in use |")
    say("|---:|---:|---:|---:|")
    for keep, at in SWEEP:
        cal = calibrate(camp, u, Observer(keep=keep, at=at), calm=False, exact=False, nobias=False)
        say(f"| {keep} | {at:g} | {len(cal.excluded)} | {len(cal.observers.used) if cal.observers else 0} |")
        print(f"sweep {keep}@{at}: {len(cal.excluded)}", file=sys.stderr, flush=True)
    say("")
    say(stamp_line([camp.root_seed]))
    print("\n".join(out))
    return 0


if __name__ == "__main__":
    raise SystemExit(main(sys.argv))
