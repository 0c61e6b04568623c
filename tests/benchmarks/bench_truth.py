"""Benchmark: closed-loop truth flight against a bare ``fdm.run()`` loop.

Run as ``python tests/benchmarks/bench_truth.py [--repeats N]`` (not collected by pytest).

Flight: scenarios/cruise_turns.yaml (300 s, turns, altitude steps, moderate turbulence)
plus two faults (propeller damage, a sensor bias), so autopilot, sensors, fault injection
and logging are all exercised. Baselines, same aircraft, same time step, same number of
frames (warm-up included), same process:

* bare, autopilot off: ``fdm.run()`` only, the autopilot channel disabled (open loop);
* bare, autopilot on:  ``fdm.run()`` only, the same XML autopilot flying.

The testbed time is a complete ``reset(seed) + run()``: model load, warm-up, the logged
flight, derived truth, sensors and the fault ground truth. Medians of interleaved repeats.
Memory: tracemalloc peak of one complete run and the size of the resulting log.
"""

from __future__ import annotations

import argparse
import gc
import resource
import statistics
import sys
import time
import tracemalloc
from dataclasses import replace
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT))

from fdi.yamlio import load_yaml  # noqa: E402
from testbed.config import truth_scenario  # noqa: E402
from testbed.errors import ScenarioError  # noqa: E402
from testbed.truth import FaultSpec, TruthConfig, TruthModel  # noqa: E402
from testbed.truth.adapter import TURB_MILSPEC, JSBSimAdapter  # noqa: E402


def benchmark_config() -> TruthConfig:
    """The cruise_turns scenario with a propeller fault and a sensor bias added."""
    doc = load_yaml(ROOT / "scenarios" / "cruise_turns.yaml", error=ScenarioError)
    cfg = truth_scenario(doc).truth
    faults = (
        FaultSpec(kind="propeller_damage", target="propeller", start=150.0, magnitude=0.2),
        FaultSpec(kind="sensor_bias", target="a_m_x", start=100.0, magnitude=0.5),
    )
    return replace(cfg, faults=faults)


def bare_loop(cfg: TruthConfig, *, autopilot: bool) -> float:
    """Seconds for load + initial conditions + every frame of the flight, fdm.run() only."""
    t0 = time.perf_counter()
    ad = JSBSimAdapter(cfg.aircraft, cfg.dt)
    ini = cfg.initial
    ad.set_initial(altitude=ini.altitude, airspeed=ini.airspeed, heading=ini.heading, lat=0.6628, lon=0.4142)
    w20, sev = cfg.turbulence.resolved
    ad.write("turb_type", TURB_MILSPEC)
    ad.write("turb_w20", w20)
    ad.write("turb_severity", sev)
    ad.write("random_seed", 1)
    ad.write("ap_enabled", 1.0 if autopilot else 0.0)
    ad.fdm["fcs/throttle-cmd-norm"] = 0.48
    ad.fdm["fcs/elevator-cmd-rad"] = -0.069
    ad.run_ic()
    run = ad.fdm.run
    for _ in range(round((cfg.warmup + cfg.duration) / cfg.dt)):
        run()
    return time.perf_counter() - t0


def testbed_run(cfg: TruthConfig, seed: int = 1) -> tuple[float, float]:
    """(seconds of a complete reset + run, seconds of its logged-flight loop)."""
    t0 = time.perf_counter()
    model = TruthModel(cfg)
    model.reset(seed=seed)
    log = model.run()
    total = time.perf_counter() - t0
    model.close()
    if log.diverged:
        raise RuntimeError(f"benchmark flight diverged: {log.divergence}")
    return total, log.timings.warmup + log.timings.flight


def _rss_mib() -> float:
    """Current resident set size [MiB] (Linux /proc; max RSS elsewhere)."""
    try:
        with open("/proc/self/statm") as f:
            pages = int(f.read().split()[1])
        return pages * resource.getpagesize() / 2**20
    except OSError:
        return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024


def memory(cfg: TruthConfig) -> tuple[float, float, float]:
    """(tracemalloc peak MiB, log arrays MiB, RSS growth MiB with model and log alive) of one run."""
    gc.collect()
    rss0 = _rss_mib()
    tracemalloc.start()
    model = TruthModel(cfg)
    model.reset(seed=2)
    log = model.run()
    _, peak = tracemalloc.get_traced_memory()
    tracemalloc.stop()
    rss1 = _rss_mib()
    nbytes = sum(a.nbytes for g in log.groups.values() for a in g.values())
    nbytes += sum(f.active.nbytes + f.value.nbytes for f in log.faults)
    model.close()
    return peak / 2**20, nbytes / 2**20, rss1 - rss0


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=7)
    args = parser.parse_args(argv)
    cfg = benchmark_config()
    sim = cfg.warmup + cfg.duration
    testbed_run(cfg)  # warm caches, import everything
    bare_off, bare_on, full, loop = [], [], [], []
    for _ in range(args.repeats):
        bare_off.append(bare_loop(cfg, autopilot=False))
        bare_on.append(bare_loop(cfg, autopilot=True))
        t, lp = testbed_run(cfg)
        full.append(t)
        loop.append(lp)
    m_off, m_on, m_full, m_loop = (statistics.median(x) for x in (bare_off, bare_on, full, loop))
    peak, log_mb, rss = memory(cfg)
    frames = round(sim / cfg.dt)
    print(
        f"truth-model benchmark: {cfg.duration:g} s flight + {cfg.warmup:g} s warm-up, dt = {cfg.dt:g} s "
        f"({frames} frames), log {cfg.log_rate:g} Hz, median of {args.repeats}"
    )
    print(f"  bare fdm.run(), autopilot off : {m_off:6.3f} s  {sim / m_off:7.0f}x real time")
    print(f"  bare fdm.run(), autopilot on  : {m_on:6.3f} s  {sim / m_on:7.0f}x real time")
    print(f"  testbed reset+run (complete)  : {m_full:6.3f} s  {sim / m_full:7.0f}x real time")
    print(f"    of which frame loops        : {m_loop:6.3f} s")
    print(f"  ratio testbed/bare (ap off)   : {m_full / m_off:5.2f}")
    print(f"  ratio testbed/bare (ap on)    : {m_full / m_on:5.2f}   (loop only: {m_loop / m_on:4.2f})")
    print(
        f"  memory per run: tracemalloc peak {peak:.1f} MiB, log arrays {log_mb:.1f} MiB, RSS growth {rss:.1f} MiB"
    )
    return 0


if __name__ == "__main__":
    sys.exit(main())
