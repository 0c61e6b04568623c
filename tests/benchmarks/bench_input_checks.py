"""Benchmark: how fast ``testbed run`` refuses a bad input, against the set-up it skips.

Run as ``python tests/benchmarks/bench_input_checks.py [--repeats R]`` (not collected by
pytest).

Each bad input (a bad scenario value, an unwritable results folder, a bad binding file, a
truncated bank file, a bad equation in the model) is given to a fresh ``testbed run``
process; the time to its exit-2 answer (wall clock and CPU of the child) is compared with the
baseline of the same run: a fresh process that imports the numerical stack and sets up the
FDI side of the same scenario (:func:`testbed.run.unit.scenario_unit`: model, binding, bank,
compiled kernel), the work a bad input paid for before the input checks came first. Medians
over ``--repeats``; the machine's load average is printed (other processes skew wall times;
CPU times much less).
"""

from __future__ import annotations

import argparse
import os
import resource
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
MODELS = ROOT / "fdi" / "models"
SCENARIO = """name: bench
seed: {seed}
model: {model}
flight: {{duration: 25.0}}
fdi:
  thresholds: {{calibration_flights: 2}}
"""
SETUP = """
import sys
from testbed.config import load_scenario
from testbed.run.unit import scenario_unit
scenario_unit(load_scenario(sys.argv[1]), seed=1)
"""


def timed(cmd: list[str], cwd: Path) -> tuple[float, float, int]:
    """(wall s, child CPU s, exit code) of one command."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.perf_counter()
    code = subprocess.run(cmd, cwd=cwd, capture_output=True).returncode
    wall = time.perf_counter() - t0
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    return wall, cpu, code


def model_copy(d: Path, name: str) -> None:
    text = (MODELS / "fixed_wing_uav.yaml").read_text()
    params = ROOT / "aircraft" / "skywalker2013" / "parameters.yaml"
    (d / f"{name}.yaml").write_text(
        text.replace("file: ../../aircraft/skywalker2013/parameters.yaml", f"file: {params}")
    )
    shutil.copy(MODELS / "fixed_wing_uav.binding.yaml", d / f"{name}.binding.yaml")
    shutil.copy(MODELS / "fixed_wing_uav.bank.json", d / f"{name}.bank.json")


def cases(d: Path) -> dict[str, list[str]]:
    """Bad input -> ``testbed run`` arguments."""
    (d / "ok.yaml").write_text(SCENARIO.format(seed=3, model="fixed_wing_uav"))
    (d / "seed.yaml").write_text(SCENARIO.format(seed=-3, model="fixed_wing_uav"))
    (d / "afile").write_text("x")
    for name in ("binding", "bank", "equation"):
        model_copy(d, name)
        (d / f"{name}_s.yaml").write_text(SCENARIO.format(seed=3, model=f"{name}.yaml"))
    (d / "binding.binding.yaml").write_text((d / "binding.binding.yaml").read_text() + "\nsignalz: {}\n")
    (d / "bank.bank.json").write_text((d / "bank.bank.json").read_text()[:500])
    eq = d / "equation.yaml"
    eq.write_text(eq.read_text().replace('eq: "g = g0"', 'eq: "g = = g0"'))  # the last equation
    return {
        "scenario value (seed: -3)": ["seed.yaml"],
        "results folder under a file": ["ok.yaml", "--out", "afile/results"],
        "binding file (unknown key)": ["binding_s.yaml"],
        "bank file (truncated)": ["bank_s.yaml"],
        "model file (last equation)": ["equation_s.yaml"],
    }


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeats", type=int, default=5)
    args = ap.parse_args()
    testbed = [sys.executable, "-m", "testbed.cli", "run"]
    with tempfile.TemporaryDirectory() as tmp:
        d = Path(tmp)
        runs = cases(d)
        base = [timed([sys.executable, "-c", SETUP, "ok.yaml"], d) for _ in range(args.repeats)]
        assert all(c == 0 for _, _, c in base), "the baseline set-up failed"
        bw, bc = statistics.median(w for w, _, _ in base), statistics.median(c for _, c, _ in base)
        load = os.getloadavg()[0]
        print(f"load average {load:.2f} on {os.cpu_count()} cores; medians of {args.repeats} runs")
        print(f"baseline: import + FDI set-up of the same scenario: {bw:.2f} s wall, {bc:.2f} s CPU\n")
        print("| bad input | exit | wall [s] | CPU [s] | CPU / set-up |\n|---|---:|---:|---:|---:|")
        for what, argv in runs.items():
            got = [timed([*testbed, *argv, "--quiet", "--no-plot"], d) for _ in range(args.repeats)]
            w = statistics.median(x for x, _, _ in got)
            c = statistics.median(x for _, x, _ in got)
            codes = ",".join(sorted({str(x) for _, _, x in got}))  # 2 expected (older code: 1 after a run)
            print(f"| {what} | {codes} | {w:.2f} | {c:.2f} | {c / bc:.2f} |")


if __name__ == "__main__":
    main()
