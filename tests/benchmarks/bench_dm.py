"""Benchmark: the fine Dulmage-Mendelsohn step, our Tarjan against networkx, same run.

Run as ``python tests/benchmarks/bench_dm.py`` (not collected by pytest).

The fine decomposition orders the strongly connected components of the just-determined
part's dependency graph (Pothen and Fan 1990). ``fdi.structure.dm`` does it with an
iterative Tarjan over integer rows; the candidate builds a ``networkx.DiGraph`` and takes
``condensation`` + ``topological_sort``. Both are timed in CPU seconds (the machine is
shared), median of five, on the UAV model and on random square models, next to the time of
the whole ``dulmage_mendelsohn`` call, and both orders are checked to be valid topological
orders of the same components.
"""

from __future__ import annotations

import platform
import statistics
import subprocess
import sys
import time
from pathlib import Path

import networkx as nx

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT))

from fdi.model import load_model  # noqa: E402
from fdi.structure import dulmage_mendelsohn  # noqa: E402
from fdi.structure.core import (  # noqa: E402
    alternating_reach_cols,
    alternating_reach_rows,
    max_matching,
    strongly_connected_order,
)
from fdi.testing.synthetic import random_model  # noqa: E402


def _cpu(fn, repeat: int = 5) -> float:
    times = []
    for _ in range(repeat):
        t0 = time.process_time()
        fn()
        times.append(time.process_time() - t0)
    return statistics.median(times)


def _zero_part(model):
    rows = list(range(model.n_equations))
    eq_vars, var_eqs = model.eq_vars, model.var_eqs
    r2c, c2r = max_matching(rows, eq_vars)
    cols = sorted({c for r in rows for c in eq_vars[r]})
    free_rows = [r for r in rows if r not in r2c]
    free_cols = [c for c in cols if c not in c2r]
    plus_r, _ = alternating_reach_rows(free_rows, eq_vars, c2r) if free_rows else (set(), set())
    minus_r, _ = alternating_reach_cols(free_cols, var_eqs, r2c, set(rows).__contains__)
    zero = [r for r in rows if r not in plus_r and r not in minus_r]
    zs = set(zero)

    def before(r: int) -> list[int]:
        return [c2r[c] for c in eq_vars[r] if c != r2c[r] and c2r.get(c) in zs]

    return zero, before


def _networkx_order(zero, before) -> list[list[int]]:
    g = nx.DiGraph()
    g.add_nodes_from(zero)
    g.add_edges_from((d, r) for r in zero for d in before(r))
    c = nx.condensation(g)
    return [sorted(c.nodes[k]["members"]) for k in nx.topological_sort(c)]


def _valid(order, before) -> bool:
    pos = {r: i for i, comp in enumerate(order) for r in comp}
    return all(pos[d] <= pos[r] for comp in order for r in comp for d in before(r))


def main() -> int:
    commit = subprocess.run(
        ["git", "rev-parse", "--short", "HEAD"], cwd=ROOT, capture_output=True, text=True
    ).stdout.strip()
    print(
        f"commit {commit}, {platform.machine()} {platform.processor() or ''}, Python {platform.python_version()}, networkx {nx.__version__}"
    )
    print(
        "| model | G0 equations | blocks | DM total [ms] | SCC, Tarjan [ms] | SCC, networkx [ms] | networkx / Tarjan | networkx / DM total |"
    )
    print("|---|---|---|---|---|---|---|---|")
    models = [load_model(ROOT / "fdi" / "models" / "fixed_wing_uav.yaml")]
    models += [random_model(n, n, density=2.5 / n, seed=1) for n in (300, 3000, 20000)]
    for m in models:
        zero, before = _zero_part(m)
        ours = strongly_connected_order(zero, before)
        theirs = _networkx_order(zero, before)
        assert sorted(map(sorted, ours)) == sorted(theirs) and _valid(ours, before) and _valid(theirs, before)
        t_dm = _cpu(lambda m=m: dulmage_mendelsohn(m))
        t_ours = _cpu(lambda z=zero, b=before: strongly_connected_order(z, b))
        t_nx = _cpu(lambda z=zero, b=before: _networkx_order(z, b))
        print(
            f"| {m.name} | {len(zero)} | {len(ours)} | {1e3 * t_dm:.2f} | {1e3 * t_ours:.2f} | {1e3 * t_nx:.2f} "
            f"| {t_nx / max(t_ours, 1e-9):.1f}x | {t_nx / max(t_dm, 1e-9):.2f} |"
        )
    return 0


if __name__ == "__main__":
    sys.exit(main())
