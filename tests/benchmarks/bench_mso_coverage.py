"""Coverage of the 95% interval of the MSO count estimate on models with exact counts of 4e4
to 1.1e7 (counted exactly by the compiled core): 20 seeds each, the default precision and node
budget of ``count_msos``. ``python tests/benchmarks/bench_mso_coverage.py abcdef`` prints the
rows of docs/experiments/mso.md (each letter one model)."""

import statistics
import sys
import time

from fdi.mso import ESTIMATE_NODES, PRECISION
from fdi.mso.engine import PSOEngine
from fdi.mso.estimate import estimate_circuit_count
from fdi.mso.mtes import CircuitSearch
from fdi.testing.synthetic import sensor_model

CASES = {
    "a": (dict(density=0.04), 39_385),
    "b": (dict(density=0.045), 226_873),
    "c": (dict(density=0.0475), 739_194),
    "d": (dict(density=0.05), 1_965_305),
    "e": (dict(density=0.05, n_sensors=10), 8_702_320),
    "f": (dict(density=0.055), 11_384_747),
}


def main(keys: str) -> None:
    """Print the coverage row of each model in ``keys``."""
    for key in sys.argv[1]:
        kw, known = CASES[key]
        m = sensor_model(seed=511, **kw)
        plus, _ = PSOEngine(m).plus(range(m.n_equations))
        s = CircuitSearch(m.eq_vars, plus, frozenset(range(m.n_equations)))
        inside = tight = tight_in = 0
        hw: list[float] = []
        ts: list[float] = []
        rel_err: list[float] = []
        for seed in range(20):
            t = time.perf_counter()
            e = estimate_circuit_count(s, seed=seed, precision=PRECISION, max_nodes=ESTIMATE_NODES)
            ts.append(time.perf_counter() - t)
            ok = e.ci[0] <= known <= e.ci[1]
            inside += ok
            hw.append(e.relative_half_width)
            rel_err.append(e.estimate / known - 1)
            if e.relative_half_width <= 0.25:
                tight += 1
                tight_in += ok
        print(
            f"| sensor_model(seed=511, {', '.join(f'{k}={v}' for k, v in kw.items())}) | {known:,} | {inside}/20 | "
            f"{statistics.median(hw):.1%} | {max(hw):.1%} | {tight_in}/{tight} | {statistics.median(rel_err):+.1%} | {statistics.median(ts):.1f} |",
            flush=True,
        )


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "abcdef")
