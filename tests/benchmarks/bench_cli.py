"""Benchmark: CLI start-up against importing the heavy modules, same run.

Run as ``python tests/benchmarks/bench_cli.py`` (not collected by pytest). Each command is
started five times in a fresh interpreter; the median wall time is printed next to the time of
``import sympy, scipy, matplotlib, pandas, jsbsim, dask`` (what the CLI used to pay before
every command). The target is 0.5 s for the help screens.
"""

from __future__ import annotations

import statistics
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
TESTBED = [sys.executable, "-m", "testbed.cli"]
COMMANDS = {
    "testbed --help": [*TESTBED, "--help"],
    "testbed analyze --help": [*TESTBED, "analyze", "--help"],
    "testbed scenarios --help": [*TESTBED, "scenarios", "--help"],
    "import of the heavy modules": [
        sys.executable,
        "-c",
        "import sympy, scipy.optimize, scipy.signal, matplotlib.pyplot, pandas, jsbsim, dask",
    ],
}


def wall(cmd: list[str], repeats: int = 5) -> float:
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        subprocess.run(cmd, capture_output=True, check=True, cwd=ROOT)
        times.append(time.perf_counter() - t0)
    return statistics.median(times)


def main() -> int:
    results = {name: wall(cmd) for name, cmd in COMMANDS.items()}
    heavy = results["import of the heavy modules"]
    print(f"{'command':<30} {'median s':>9} {'vs heavy imports':>17}")
    for name, s in results.items():
        print(f"{name:<30} {s:9.3f} {heavy / s:16.1f}x")
    slow = [n for n, s in results.items() if n.endswith("--help") and s > 0.5]
    if slow:
        print(f"FAIL: over 0.5 s: {slow}")
    return 1 if slow else 0


if __name__ == "__main__":
    sys.exit(main())
