"""Benchmark: the UAV model's selected residual bank on a 300 s, 100 Hz truth flight.

Reports batch time as a multiple of real time, streaming time per sample for the whole bank,
and the ratio of each against a naive baseline: per-sample ``sympy.lambdify`` calls of every
matched equation, with no shared subexpressions and no sharing between generators.

Run: ``python tests/benchmarks/bench_residuals.py [--quick]``
"""

from __future__ import annotations

import argparse
import math
import statistics
import sys
import time
from pathlib import Path

import numpy as np
import sympy as sp

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT))

from fdi.model import load_model  # noqa: E402
from fdi.numeric import ResidualBank  # noqa: E402
from fdi.numeric.ir import Assign, LoopSolve, build_plan  # noqa: E402
from fdi.numeric.pyback import INTEGRATORS  # noqa: E402
from fdi.numeric.solvers import newton_solve  # noqa: E402
from fdi.resgen.bankspec import load_bank_spec  # noqa: E402
from fdi.testing.cdriver import driver_source  # noqa: E402


def flight(duration: float, seed: int = 1) -> tuple[np.ndarray, dict[str, np.ndarray]]:
    from fdi.yamlio import load_yaml
    from testbed.config import truth_scenario
    from testbed.errors import ScenarioError
    from testbed.truth import TruthModel

    doc = load_yaml(ROOT / "scenarios" / "cruise_turns.yaml", error=ScenarioError)
    config = truth_scenario(doc).truth
    with TruthModel(config) as model:
        model.reset(seed=seed)
        log = model.run(until=duration)
    return np.asarray(log.time), {k: np.asarray(log[k]) for k in log.names()}


class NaiveGenerator:
    """Per-sample lambdified steps, no CSE, explicit Euler (the cheapest integrator)."""

    def __init__(self, model, gen) -> None:
        plan = build_plan(model, gen)
        self.plan = plan
        self.steps = []
        for st in (*plan.free, *plan.rhs, *plan.post):
            if isinstance(st, Assign):
                args = sorted(str(s) for s in st.expr.free_symbols)
                f = sp.lambdify([sp.Symbol(a, real=True) for a in args], st.expr, modules="math", cse=False)
                self.steps.append(("assign", st.var, args, f, None))
            else:
                xs = st.vars if isinstance(st, LoopSolve) else (st.var,)
                fs = list(st.f) if isinstance(st, LoopSolve) else [st.f]
                js = [list(r) for r in st.jac] if isinstance(st, LoopSolve) else [[st.df]]
                args = sorted({str(s) for e in fs for s in e.free_symbols} - set(xs))
                syms = [sp.Symbol(a, real=True) for a in (*xs, *args)]
                self.steps.append(
                    (
                        "solve",
                        xs,
                        args,
                        sp.lambdify(syms, fs, "math", cse=False),
                        sp.lambdify(syms, js, "math", cse=False),
                    )
                )
        args = sorted(str(s) for s in plan.residual.free_symbols)
        self.res_args = args
        self.res = sp.lambdify(
            [sp.Symbol(a, real=True) for a in args], plan.residual, modules="math", cse=False
        )
        self.x = dict(plan.initial)
        self.guess = dict(plan.guesses)

    def step(self, env: dict[str, float], h: float) -> float:
        env = dict(env)
        env.update(self.x)
        for kind, out, args, f, j in self.steps:
            if kind == "assign":
                try:
                    env[out] = f(*[env[a] for a in args])
                except (ValueError, ZeroDivisionError, OverflowError):
                    env[out] = math.nan
            else:
                vals = [env[a] for a in args]
                x, _ = newton_solve(
                    lambda x, vals=vals, f=f: np.asarray(f(*x, *vals), float),
                    lambda x, vals=vals, j=j: np.asarray(j(*x, *vals), float),
                    np.array([self.guess.get(o, 0.0) for o in out]),
                )
                for o, v in zip(out, x, strict=True):
                    env[o] = float(v)
                    self.guess[o] = float(v)
        for s, d in zip(self.plan.states, self.plan.derivatives, strict=True):
            self.x[s] = self.x[s] + h * env[d]
        return self.res(*[env[a] for a in self.res_args])


TIMING_DRIVER = driver_source(
    r"""
  Bank *b = malloc(bank_size());
  double r[RB_NRESIDUALS], acc = 0.0, us[5];
  unsigned char fl[RB_NRESIDUALS];
  for (int rep = 0; rep < 5; rep++) {  /* median of 5 passes over the log */
    bank_init(b, rb_initial_state);
    struct timespec a, z;
    clock_gettime(CLOCK_MONOTONIC, &a);
    for (int k = 0; k < n; k++) {
      bank_step(b, t[k], U + (size_t)k * RB_NINPUTS, rb_parameter_values, r, fl);
      acc += r[0];
    }
    clock_gettime(CLOCK_MONOTONIC, &z);
    us[rep] = ((z.tv_sec - a.tv_sec) * 1e9 + (z.tv_nsec - a.tv_nsec)) / n / 1e3;
  }
  for (int i = 0; i < 5; i++)
    for (int j = i + 1; j < 5; j++)
      if (us[j] < us[i]) { double x = us[i]; us[i] = us[j]; us[j] = x; }
  printf("%.6f %g\n", us[2], acc);
  return 0;""",
    prelude="#define _POSIX_C_SOURCE 199309L\n#include <time.h>\n",
)


def native_stream_us(model, gens, names, t, sig, integrator: str) -> float | None:
    """Per-sample cost of the exported C (``testbed codegen``) in a plain C loop, no Python."""
    import subprocess
    import tempfile

    from fdi.numeric.export import export_c
    from fdi.testing.cdriver import build, compiler, write_log

    if compiler() is None:
        return None
    bank = ResidualBank(model, gens, names=names, integrator=integrator, backend="python")
    with tempfile.TemporaryDirectory() as tmp:
        d = Path(tmp)
        export_c(bank, d)
        (d / "drv.c").write_text(TIMING_DRIVER, encoding="utf-8")
        exe = d / "drv"
        proc = build(
            exe, [d / "drv.c", d / "residual_bank.c"], flags=["-fno-math-errno", "-fno-trapping-math"]
        )
        if proc.returncode != 0:
            raise RuntimeError(proc.stderr)
        write_log(d / "in.bin", t, np.array([sig[k] for k in bank.program.inputs]).T)
        out = subprocess.run([str(exe), str(d / "in.bin")], check=True, capture_output=True, text=True)
        return float(out.stdout.split()[0])


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--quick", action="store_true", help="60 s log instead of 300 s")
    args = ap.parse_args()
    duration = 60.0 if args.quick else 300.0
    model = load_model(ROOT / "fdi" / "models" / "fixed_wing_uav.yaml")
    names, gens = load_bank_spec(ROOT / "fdi" / "models" / "fixed_wing_uav.bank.json", model)
    t, sig = flight(duration)
    n = len(t)
    print(f"bank: {len(gens)} generators of the UAV model; log {t[-1]:.0f} s at 100 Hz ({n} samples)")
    rows = []
    for integ in INTEGRATORS:
        t0 = time.perf_counter()
        bank = ResidualBank(model, gens, names=names, integrator=integ, backend="c")
        build = time.perf_counter() - t0
        runs = []
        for _ in range(5):
            res = bank.run(t, sig)
            runs.append(res.stats["seconds"])
        batch = statistics.median(runs)
        stream = bank.stream()
        u = np.ascontiguousarray(np.array([sig[k] for k in bank.inputs]).T)
        m = min(n, 10000)
        t0 = time.perf_counter()
        for i in range(m):
            stream.step_array(t[i], u[i])
        per_sample = (time.perf_counter() - t0) / m
        rows.append((integ, build, batch, duration / batch, per_sample))
    # naive baseline: per-sample lambdify of every step, no CSE, no sharing, explicit Euler
    naive = [NaiveGenerator(model, g) for g in gens]
    m = min(n, 300)
    cols = {k: sig[k] for k in set().union(*(set(g.plan.inputs) for g in naive))}
    params = model.symbolic.parameters
    t0 = time.perf_counter()
    for i in range(m):
        env = {**params, **{k: float(v[i]) for k, v in cols.items()}}
        for g in naive:
            g.step(env, 0.01)
    naive_sample = (time.perf_counter() - t0) / m
    naive_batch_xrt = 0.01 / naive_sample
    print(f"{'integrator':>14} {'build s':>8} {'batch s':>8} {'x real time':>12} {'stream us/sample':>17}")
    for integ, build, batch, xrt, ps in rows:
        print(f"{integ:>14} {build:8.2f} {batch:8.3f} {xrt:12.0f} {ps * 1e6:17.1f}")
    print(
        f"naive per-sample lambdify, explicit Euler: {naive_sample * 1e6:.0f} us/sample ({naive_batch_xrt:.1f}x real time)"
    )
    for integ, _, _, xrt, ps in rows:
        print(
            f"ratio vs naive ({integ}): batch {xrt / naive_batch_xrt:.0f}x faster, streaming {naive_sample / ps:.0f}x faster"
        )
    for integ in ("rk4", "euler"):
        us = native_stream_us(model, gens, names, t, sig, integ)
        if us is not None:
            ctypes_us = next(ps for i, _, _, _, ps in rows if i == integ) * 1e6
            print(
                f"exported C ({integ}, testbed codegen) in a plain C loop: {us:.2f} us/sample "
                f"({0.01 / (us * 1e-6):.0f}x real time at 100 Hz); through ctypes {ctypes_us:.2f} us/sample"
            )
    print("targets: batch >= 10000x real time; streaming < 1000 us per sample for the whole bank")


if __name__ == "__main__":
    main()
