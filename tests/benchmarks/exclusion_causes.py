"""What keeps each residual out of the sequential calibration, measured (issue 26, item 1):
printed as the Markdown of docs/experiments/exclusion-causes.md.

One FDI unit of a campaign (default unit 0 of ``sensor_suite_mc_seq``) is calibrated by the
pipeline's own :func:`testbed.run.pipeline.calibrate_unit` on its own dispersed fault-free
calibration flights (same seeds throughout), with the truth model's nuisances removed one
after the other, the sensor noise always kept:

1. as drawn (turbulence and wind, the unit's parameter error, sensor turn-on biases, the
   generators' default initial states);
2. + the unit's parameters exact (the nominal values, the truth's);
3. + calm air (no turbulence, no mean wind);
4. + no sensor turn-on biases (white noise only);
5. + every integrated state started at the truth's value at the first sample (a diagnosis:
   no FDI unit knows them on board);
6. + the GPS sampled at the log rate instead of 5 Hz.

open loop and with observers (``fdi.observer: {keep: 0.5, at: 1.0}``). The step at which a
residual comes back in names its cause. Then, from condition 5, each sensor's turn-on biases
are given back alone (open loop): the sensors whose biases the unit's bias filter cannot hold.
Last, on the flights of condition 5 (no bias anywhere), how far the bias filter's estimates
move: an estimate that leaves its prior while no sensor has a bias is the filter explaining
an FDI-model mismatch as a sensor bias.

    python tests/benchmarks/exclusion_causes.py [CAMPAIGN] [UNIT] [--workers N] > docs/experiments/exclusion-causes.md
"""

from __future__ import annotations

import math
import re
import sys
import time
from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np

from testbed.config import Observer, Scenario
from testbed.config.campaign import Campaign, load_campaign
from testbed.run.calibrate.calibration import Calibration
from testbed.run.flights import fly_flight
from testbed.run.pipeline import calibrate_unit
from testbed.run.unit import FdiUnit, scenario_unit
from testbed.signals.flight import Flight
from testbed.stamp import commit, stamp_line

ROOT = Path(__file__).resolve().parents[2]
POLICY = Observer(keep=0.5, at=1.0)
SENSORS = (
    "accelerometer",
    "gyroscope",
    "ahrs",
    "gps",
    "pitot",
    "barometer",
    "vanes",
    "thermometer",
    "rpm",
    "current",
    "voltage",
)


@dataclass(frozen=True)
class Condition:
    """Which nuisances of the truth model are removed from the calibration flights."""

    label: str
    exact: bool = False
    calm: bool = False
    nobias: bool = False
    truth_start: bool = False
    gps_at_log_rate: bool = False
    biased: str = ""  #: with ``nobias``: the one sensor that keeps its turn-on biases
    bias_scale: float = 1.0  #: that sensor's turn-on biases scaled (the filter's prior is not)
    initial_fit: float = 0.0  #: ``sequential.initial_fit`` [s]: initial states fitted, not the defaults


CUMULATIVE = (
    Condition("as drawn"),
    Condition("+ exact parameters", exact=True),
    Condition("+ calm air", exact=True, calm=True),
    Condition("+ no turn-on biases", exact=True, calm=True, nobias=True),
    Condition("+ states started at the truth", exact=True, calm=True, nobias=True, truth_start=True),
    Condition(
        "+ GPS at the log rate", exact=True, calm=True, nobias=True, truth_start=True, gps_at_log_rate=True
    ),
)


def _scenario(sc: Scenario, c: Condition) -> Scenario:
    tr = sc.truth
    if c.calm:
        tr = replace(
            tr,
            turbulence=replace(tr.turbulence, level="none", wind_speed_20ft=0.0),
            wind=replace(tr.wind, north=0.0, east=0.0, down=0.0),
        )
    sensors = []
    for s in tr.sensors:
        if c.nobias and s.name != c.biased:
            s = replace(s, errors=tuple((k, replace(e, bias=0.0)) for k, e in s.errors))
        elif c.nobias and c.bias_scale != 1.0:
            s = replace(s, errors=tuple((k, replace(e, bias=e.bias * c.bias_scale)) for k, e in s.errors))
        if c.gps_at_log_rate and s.name == "gps":
            s = replace(s, rate=tr.log_rate)
        sensors.append(s)
    return replace(sc, truth=replace(tr, sensors=tuple(sensors)))


# ------------------------------------------------------------- states started at the truth
_TRUTH_X0: dict[int, tuple[np.ndarray, dict[str, float]]] = {}  # id(time) -> (time, states)


def _start_at_truth() -> None:
    """Make every bank run over a registered flight start its states at the truth."""
    from fdi.numeric import ResidualBank

    if getattr(ResidualBank.run, "_truth", False):
        return
    plain = ResidualBank.run

    def run(self, time, signals, **kw):  # type: ignore[no-untyped-def]
        entry = _TRUTH_X0.get(id(time))
        if entry is not None and entry[0] is time:  # the flight's own time array, not a reused id
            names = {s for _, s in self.state_order}
            self = self.with_initial({k: v for k, v in entry[1].items() if k in names})
        return plain(self, time, signals, **kw)

    run._truth = True  # type: ignore[attr-defined]
    ResidualBank.run = run  # type: ignore[method-assign]


def _register_truth(fl: Flight, unit: FdiUnit) -> None:
    log = fl.log  # type: ignore[attr-defined]
    x = {k: float(np.interp(fl.time[0], log.time, v)) for k, v in log.truth.items()}
    p = unit.parameters
    x["pn"] = (p["R_M"] + x["z"]) * math.sin(x["lat"] - p["lat0"])  # c104, c105, c106
    x["pe"] = (p["R_N"] + x["z"]) * math.cos(p["lat0"]) * math.sin(x["lon"] - p["lon0"])
    x["pd"] = -(x["z"] - p["z0"])
    _TRUTH_X0[id(fl.time)] = (fl.time, x)


# ------------------------------------------------------------------------- one calibration
def _unit(camp: Campaign, u: int, c: Condition, policy: Observer | None) -> FdiUnit:
    draw = camp.calibration_draw(u, 0)
    sc = camp.scenario(draw)
    sc = replace(sc, fdi=replace(sc.fdi, observer=policy))
    unit = scenario_unit(sc, seed=0)  # drawn with seed 0: exact takes the nominal values
    return (
        unit.with_parameters(unit.nominal)
        if c.exact
        else unit.drawn(sc.fdi.parameter_error, draw.parameter_seed)
    )


def _unit_and_flights(
    camp: Campaign, u: int, c: Condition, policy: Observer | None
) -> tuple[FdiUnit, list[Flight]]:
    unit = _unit(camp, u, c, policy)
    if c.truth_start:
        _start_at_truth()
    flights = []
    for j in range(camp.calibration_flights):
        d = camp.calibration_draw(u, j)
        fl = fly_flight(_scenario(camp.scenario(d).fault_free(), c), unit, d.flight_seed)
        if c.truth_start:
            _register_truth(fl, unit)
        flights.append(fl)
    return unit, flights


def calibrate(camp: Campaign, u: int, c: Condition, policy: Observer | None) -> Calibration:
    """Unit ``u`` of ``camp`` calibrated on its calibration flights under condition ``c``."""
    unit, flights = _unit_and_flights(camp, u, c, policy)
    policy_t = camp.scenario(camp.calibration_draw(u, 0)).fdi.thresholds
    if c.initial_fit and policy_t.sequential is not None:
        policy_t = replace(policy_t, sequential=replace(policy_t.sequential, initial_fit=c.initial_fit))
    cal, _ = calibrate_unit(unit, flights, policy_t, key="exclusion-causes", observer=policy)
    return cal


def _task(args: tuple[str, int, Condition, bool]) -> tuple[Condition, bool, dict[str, str], int]:
    path, u, c, observer = args
    camp = load_campaign(path)
    cal = calibrate(camp, u, c, POLICY if observer else None)
    return c, observer, dict(cal.excluded), len(cal.residuals)


def bias_filter_excursions(camp: Campaign, u: int, c: Condition) -> dict[str, tuple[float, float]]:
    """On flights with no turn-on bias: each bias estimate's median and largest |final value|
    over the flights, in units of its prior std."""
    from testbed.run.detect.compensation import calibrate_tracker, track
    from testbed.run.detect.sequential import flight_frames

    unit, flights = _unit_and_flights(camp, u, c, None)
    policy = camp.scenario(camp.calibration_draw(u, 0)).fdi.thresholds
    assert policy.sequential is not None
    frs = [flight_frames(unit, f, policy.sequential) for f in flights]
    cal = calibrate_tracker(frs, unit.biases, settling=policy.settling, live_from=policy.live_from)
    ends: dict[str, list[float]] = {b.variable: [] for b in unit.biases}
    std = {b.variable: b.std for b in unit.biases}
    for fr in frs:
        run = track(
            fr,
            cal,
            unit.biases,
            settling=policy.settling,
            live_from=policy.live_from,
            drift=policy.sequential.drift,
        )
        for v, est in run.biases.items():
            ends[v].append(abs(float(est[-1])) / std[v])
    return {v: (float(np.median(x)), float(np.max(x))) for v, x in ends.items() if x}


NONLINEAR = ("accelerometer", "gyroscope")  # biases also flown at a quarter of their size
FITTED = (
    Condition("as drawn, initial states fitted (5 s)", initial_fit=5.0),
    Condition(
        "exact, calm, no turn-on biases, initial states fitted (5 s)",
        exact=True,
        calm=True,
        nobias=True,
        initial_fit=5.0,
    ),
)
NOISE_FREE = Condition("noise-free", exact=True, calm=True, nobias=True, truth_start=True)


def state_errors(camp: Campaign, u: int) -> dict[str, dict[str, tuple[str, float, float, float]]]:
    """Integrated states against the truth on a noise-free calm flight started at the truth, for
    the FDI model as it is and with the paper's linear drag and standard gravity (c70 without
    its alpha^2 term, c129 = g0; parameters only, the same kernel): per state, the generator
    with the largest error at the end of the flight, that error, its mean, and the median over
    the generators of the error at the end."""
    unit = _unit(camp, u, NOISE_FREE, None)
    _start_at_truth()
    sc = camp.scenario(camp.calibration_draw(u, 0)).fault_free()
    tr = sc.truth
    quiet = tuple(
        replace(s, errors=tuple((k, replace(e, noise=0.0, bias=0.0)) for k, e in s.errors))
        for s in tr.sensors
    )
    fl = fly_flight(
        _scenario(replace(sc, truth=replace(tr, sensors=quiet)), NOISE_FREE),
        unit,
        camp.calibration_draw(u, 0).flight_seed,
    )
    _register_truth(fl, unit)
    x0 = _TRUTH_X0[id(fl.time)][1]
    log = fl.log  # type: ignore[attr-defined]
    truth = {k: np.interp(fl.time, log.time, v) for k, v in log.truth.items()}
    p = unit.parameters
    truth["pn"] = (p["R_M"] + truth["z"]) * np.sin(truth["lat"] - p["lat0"])
    truth["pe"] = (p["R_N"] + truth["z"]) * math.cos(p["lat0"]) * np.sin(truth["lon"] - p["lon0"])
    truth["pd"] = -(truth["z"] - p["z0"])
    s2 = math.sin(p["lat0"]) ** 2
    paper = {"C_D_alpha2": 0.0, "g_e": p["g0"] / ((1 + p["k_g"] * s2) / math.sqrt(1 - p["e2"] * s2))}
    out: dict[str, dict[str, tuple[str, float, float, float]]] = {}
    for label, bank in (("paper", unit.bank_with(paper)), ("model", unit.bank)):
        names = {st for _, st in bank.state_order}
        states = bank.with_initial({k: v for k, v in x0.items() if k in names}).states(
            fl.time, fl.inputs(bank.inputs)
        )
        worst: dict[str, tuple[str, float, float]] = {}
        ends: dict[str, list[float]] = {}
        for gen, xs in states.items():
            for st, x in xs.items():
                if st not in truth:
                    continue
                e = np.asarray(x) - truth[st]
                if st == "psi":
                    e = np.angle(np.exp(1j * e))
                end, mean = float(e[-1]), float(np.mean(e))
                ends.setdefault(st, []).append(abs(end))
                if st not in worst or abs(end) > abs(worst[st][1]):
                    worst[st] = (gen, end, mean)
        out[label] = {st: (*w, float(np.median(ends[st]))) for st, w in worst.items()}
    return out


def _ar(why: str) -> str:
    m = re.search(r"sum to ([0-9.]+): a correlation time of ([0-9inf]+) s", why)
    return f"{m.group(2)} s" if m else why.split(" (")[0]


def main(argv: list[str]) -> int:
    workers = 1
    if "--workers" in argv:
        i = argv.index("--workers")
        workers = int(argv[i + 1])
        argv = argv[:i] + argv[i + 2 :]
    path = Path(argv[1]) if len(argv) > 1 else ROOT / "scenarios" / "campaigns" / "sensor_suite_mc_seq.yaml"
    u = int(argv[2]) if len(argv) > 2 else 0
    camp = load_campaign(path)
    t0 = time.perf_counter()
    base = CUMULATIVE[4]
    tasks = [(str(path), u, c, obs) for c in CUMULATIVE for obs in (False, True)]
    tasks += [
        (str(path), u, replace(base, label=f"{s} biased", biased=s), obs)
        for s in SENSORS
        for obs in (False, True)
    ]
    tasks += [(str(path), u, c, False) for c in FITTED]
    quarter = [replace(base, label=f"{s} biased x0.25", biased=s, bias_scale=0.25) for s in NONLINEAR]
    tasks += [(str(path), u, c, False) for c in quarter]
    results: dict[tuple[str, bool], dict[str, str]] = {}
    n_res = 0
    with ProcessPoolExecutor(max_workers=workers) as pool:
        for c, obs, excluded, n in pool.map(_task, tasks):
            results[(c.label, obs)] = excluded
            n_res = n
            print(
                f"{c.label} ({'observers' if obs else 'open loop'}): {len(excluded)}",
                file=sys.stderr,
                flush=True,
            )
    excursions = bias_filter_excursions(camp, u, base)
    drift = state_errors(camp, u)
    wall = time.perf_counter() - t0

    out: list[str] = []
    say = out.append
    say("# What keeps residuals out of the sequential calibration: the causes, measured\n")
    say(
        f"Unit {u} of `{camp.name}`: {camp.calibration_flights} dispersed fault-free calibration flights of "
        f"{camp.base.truth.duration:.0f} s (the campaign's own seeds), calibrated by the pipeline's "
        "`calibrate_unit` (sequential policy: a residual whose bias-filter innovations have a correlation "
        "time over a tenth of the monitored flight is left out). The truth model's nuisances are removed "
        "one after the other from the same flights, the sensor noise always kept. Produced by "
        f"`python tests/benchmarks/exclusion_causes.py --workers {workers}` in {wall:.0f} s, at commit "
        f"`{commit()}` (every table below).\n"
    )
    say("## Left out, nuisances removed one after the other\n")
    say(f"| condition | open loop (of {n_res}) | observers (of {n_res}) |")
    say("|---|---:|---:|")
    for c in CUMULATIVE:
        say(f"| {c.label} | {len(results[(c.label, False)])} | {len(results[(c.label, True)])} |")
    say("")
    say("## Per residual: the step that brings it back in (open loop / observers)\n")
    say("A residual's cause is the first removal after which it stays in; '-' : still out after all six.\n")
    say("| residual | open loop | observers | correlation time as drawn, open loop |")
    say("|---|---|---|---|")
    first = results[(CUMULATIVE[0].label, False)]
    names = sorted(
        set().union(*[set(v) for k, v in results.items() if k[0] in {c.label for c in CUMULATIVE}])
    )
    for n in names:

        def back(obs: bool, n: str = n) -> str:
            for i, c in enumerate(CUMULATIVE):
                if all(n not in results[(d.label, obs)] for d in CUMULATIVE[i:]):
                    return "in as drawn" if i == 0 else c.label.lstrip("+ ")
            return "-"

        why = _ar(first[n]) if n in first else "in"
        say(f"| `{n}` | {back(False)} | {back(True)} | {why} |")
    say("")
    say("## Initial states fitted to the first seconds instead of started at the truth (open loop)\n")
    say(
        "`thresholds.sequential.initial_fit: 5` (fdi.numeric.initial): one initial value per state for the "
        "whole bank, fitted to every residual over the first 5 s of each flight.\n"
    )
    say("| condition | default initial states | fitted | started at the truth |")
    say("|---|---:|---:|---:|")
    say(
        f"| as drawn | {len(results[(CUMULATIVE[0].label, False)])} | {len(results[(FITTED[0].label, False)])} | - |"
    )
    say(
        f"| exact, calm, no turn-on biases | {len(results[(CUMULATIVE[3].label, False)])} | "
        f"{len(results[(FITTED[1].label, False)])} | {len(results[(CUMULATIVE[4].label, False)])} |"
    )
    say("")
    say("## One sensor's turn-on biases given back (from condition 5)\n")
    left = set(results[(base.label, False)])
    left_obs = set(results[(base.label, True)])
    say(
        f"Condition 5 leaves {len(left)} out open loop, {len(left_obs)} with observers. With one sensor's biases back:\n"
    )
    say("| sensor with its biases | left out, open loop | residuals it adds | left out, observers |")
    say("|---|---:|---|---:|")
    for s in SENSORS:
        ex = results[(f"{s} biased", False)]
        added = sorted(set(ex) - left)
        obs_n = len(results[(f"{s} biased", True)])
        say(f"| {s} | {len(ex)} | {', '.join(f'`{a}`' for a in added) if added else '-'} | {obs_n} |")
    say("")
    say(
        "The same with the turn-on biases drawn at a quarter of their datasheet size (the filter's "
        "prior unchanged): a filter whose linear model were right would hold them whatever their size.\n"
    )
    say("| sensor with its biases x0.25 | left out | residuals it adds |")
    say("|---|---:|---|")
    for s in NONLINEAR:
        ex = results[(f"{s} biased x0.25", False)]
        added = sorted(set(ex) - left)
        say(f"| {s} | {len(ex)} | {', '.join(f'`{a}`' for a in added) if added else '-'} |")
    say("")
    say("## The bias filter on flights with no turn-on bias (condition 5)\n")
    say(
        "|final estimate| / prior std over the flights: what the filter attributes to a bias no sensor has.\n"
    )
    say("| bias | median | largest |")
    say("|---|---:|---:|")
    for v, (med, mx) in sorted(excursions.items(), key=lambda kv: -kv[1][1]):
        say(f"| `{v}` | {med:.2f} | {mx:.2f} |")
    say("")
    say("## Integrated states against the truth: FDI-model mismatch (noise-free flight)\n")
    dur = camp.base.truth.duration
    say(
        f"Calibration flight 0 with every sensor error off, calm air, exact parameters, states started at "
        f"the truth: each integrated state's error after {dur:.0f} s, its median over the generators that "
        "integrate it and the generator where it is largest, "
        "with the paper's linear drag and standard gravity, and with this FDI model (c70 with the drag "
        "polar's alpha^2 term, c129 the WGS84 normal gravity at the home latitude).\n"
    )
    say(
        "| state | paper: median over generators | largest, in | error at the end | mean "
        "| this model: median | largest, in | error at the end | mean |"
    )
    say("|---|---:|---|---:|---:|---:|---|---:|---:|")
    for st in sorted(drift["model"]):
        a, b = drift["paper"].get(st), drift["model"][st]
        pa = f"{a[3]:.3g} | `{a[0]}` | {a[1]:+.4g} | {a[2]:+.4g}" if a else "- | | |"
        say(f"| {st} | {pa} | {b[3]:.3g} | `{b[0]}` | {b[1]:+.4g} | {b[2]:+.4g} |")
    say("")
    say(stamp_line([camp.root_seed]))
    print("\n".join(out))
    return 0


if __name__ == "__main__":
    raise SystemExit(main(sys.argv))
