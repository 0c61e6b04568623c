"""Benchmark: our MSO enumeration against the Fault Diagnosis Toolbox's ``MSO()``, same run.

Run as ``python tests/benchmarks/bench_mso.py [--quick]`` (not collected by pytest).

Models: FDT's bundled three_tank, electric_motor and induction_motor, and the chain-like
``fdi.testing.synthetic.chain_model(130, r)`` for redundancy r = 8, 10, ..., 20. FDT runs in a
subprocess with a timeout (the issue measured 85 s at r = 18 and 596 s at r = 20 on this
2-core box; our README run, under load, 183 s and 1,202 s);
``--quick`` skips FDT above r = 16 and shortens the UAV budgets. Each row checks that both
families are identical and prints both times and their ratio. Ours is the median of three
runs of ``list(mso_sets(model))`` (the default, decomposed search).

Then, on the fixed-wing UAV model (fdi/models/fixed_wing_uav.yaml): DM decomposition,
detectability, isolability, the MTES stream within a time budget (count, rate, peak RSS), and
the MSO count (exact within a budget, else the labelled estimate and its interval).
"""

from __future__ import annotations

import argparse
import json
import resource
import statistics
import subprocess
import sys
import time
import warnings
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT))

from fdi.diagnosability import detectability, isolability  # noqa: E402
from fdi.model import load_model  # noqa: E402
from fdi.model.fdt import fdt_rows_to_names, from_fdt, to_fdt  # noqa: E402
from fdi.model.structural import StructuralModel  # noqa: E402
from fdi.mso import count_msos, mso_sets, mtes_sets  # noqa: E402
from fdi.mso.engine import PSOEngine  # noqa: E402
from fdi.mso.estimate import estimate_circuit_count  # noqa: E402
from fdi.mso.mtes import CircuitSearch  # noqa: E402
from fdi.structure import dulmage_mendelsohn, redundancy  # noqa: E402
from fdi.testing.synthetic import chain_model  # noqa: E402

BUNDLED = ("three_tank", "electric_motor", "induction_motor")
CHAIN_REDUNDANCIES = (8, 10, 12, 14, 16, 18, 20)
UAV = ROOT / "fdi" / "models" / "fixed_wing_uav.yaml"


def build(spec: str) -> StructuralModel:
    """``fdt:NAME`` (a bundled FDT model) or ``chain:N:R``."""
    kind, *args = spec.split(":")
    if kind == "fdt":
        return from_fdt(getattr(_fdt().models, args[0]))
    if kind == "chain":
        return chain_model(int(args[0]), int(args[1]))
    raise ValueError(f"unknown model spec '{spec}'")


def _fdt():
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        import faultdiagnosistoolbox as fdt
    return fdt


def fdt_worker(spec: str) -> None:
    """Subprocess entry: time FDT's MSO() on the model and print JSON (seconds, row sets)."""
    fm = to_fdt(build(spec))
    t0 = time.perf_counter()
    msos = fm.MSO()
    seconds = time.perf_counter() - t0
    print(json.dumps({"seconds": seconds, "msos": [sorted(int(i) for i in s) for s in msos]}))


def run_fdt(spec: str, timeout: float) -> tuple[float | None, list[list[int]] | None, str]:
    """FDT's time and MSO rows in a subprocess, or (None, None, reason)."""
    try:
        out = subprocess.run(
            [sys.executable, __file__, "--fdt-worker", spec],
            capture_output=True,
            text=True,
            timeout=timeout,
            check=True,
        )
    except subprocess.TimeoutExpired:
        return None, None, f"timeout {timeout:.0f} s"
    except subprocess.CalledProcessError as exc:
        return None, None, f"failed: {exc.stderr.strip().splitlines()[-1:]}"
    doc = json.loads(out.stdout.strip().splitlines()[-1])
    return doc["seconds"], doc["msos"], ""


def time_ours(model: StructuralModel, repeats: int = 3) -> tuple[float, set[frozenset[str]]]:
    times = []
    result: set[frozenset[str]] = set()
    for _ in range(repeats):
        t0 = time.perf_counter()
        found = list(mso_sets(model))
        times.append(time.perf_counter() - t0)
        result = set(found)
        assert len(found) == len(result), "an MSO was produced twice"
    return statistics.median(times), result


def peak_rss_mb() -> float:
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0


def bench_mso(quick: bool, timeout: float) -> list[dict]:
    specs = [f"fdt:{n}" for n in BUNDLED] + [f"chain:130:{r}" for r in CHAIN_REDUNDANCIES]
    rows = []
    header = f"{'model':<26} {'eqs':>4} {'red':>4} {'MSOs':>6} {'FDT s':>9} {'ours s':>9} {'ratio':>8}  same"
    print(header)
    print("-" * len(header))
    for spec in specs:
        model = build(spec)
        red = redundancy(model)
        ours_s, ours = time_ours(model)
        skip = quick and spec.startswith("chain") and red > 16
        if skip:
            fdt_s, fdt_rows, note = None, None, "skipped (--quick)"
        else:
            fdt_s, fdt_rows, note = run_fdt(spec, timeout)
        same: bool | None = None
        if fdt_rows is not None:
            same = ours == {fdt_rows_to_names(model, s) for s in fdt_rows}
        ratio = fdt_s / ours_s if fdt_s is not None and ours_s > 0 else None
        row = {
            "model": spec,
            "equations": model.n_equations,
            "redundancy": red,
            "msos": len(ours),
            "fdt_seconds": fdt_s,
            "ours_seconds": ours_s,
            "ratio": ratio,
            "identical": same,
            "note": note,
        }
        rows.append(row)
        fdt_txt = f"{fdt_s:9.3f}" if fdt_s is not None else f"{'-':>9}"
        ratio_txt = f"{ratio:7.0f}x" if ratio is not None else f"{'-':>8}"
        same_txt = {True: "yes", False: "NO", None: "-"}[same]
        print(
            f"{spec:<26} {model.n_equations:>4} {red:>4} {len(ours):>6} {fdt_txt} {ours_s:9.4f} {ratio_txt}  "
            f"{same_txt} {note}",
            flush=True,
        )
    return rows


def bench_uav(quick: bool) -> dict:
    model = load_model(UAV)
    out: dict = {"model": str(UAV.relative_to(ROOT)), "equations": model.n_equations}
    print(
        f"\nfixed-wing UAV model: {model.n_equations} equations, {model.n_unknowns} unknowns, "
        f"{len(model.faults)} faults"
    )
    t0 = time.perf_counter()
    dm = dulmage_mendelsohn(model)
    out["dm_seconds"] = time.perf_counter() - t0
    out["redundancy"] = redundancy(model)
    print(
        f"  DM decomposition        {out['dm_seconds']:8.3f} s   redundancy {out['redundancy']}, "
        f"{len(dm.blocks)} blocks in M0"
    )
    t0 = time.perf_counter()
    det = detectability(model)
    out["detectability_seconds"] = time.perf_counter() - t0
    print(
        f"  detectability           {out['detectability_seconds']:8.3f} s   "
        f"{len(det.detectable)} detectable, {len(det.undetectable)} undetectable"
    )
    t0 = time.perf_counter()
    iso = isolability(model)
    out["isolability_seconds"] = time.perf_counter() - t0
    print(
        f"  isolability             {out['isolability_seconds']:8.3f} s   "
        f"{iso.n_isolable_pairs} ordered pairs isolable"
    )
    budget = 20.0 if quick else 120.0
    t0 = time.perf_counter()
    n = 0
    finished = True
    for _ in mtes_sets(model):
        n += 1
        if time.perf_counter() - t0 > budget:
            finished = False
            break
    seconds = time.perf_counter() - t0
    out.update(mtes_count=n, mtes_finished=finished, mtes_seconds=seconds, mtes_peak_rss_mb=peak_rss_mb())
    status = "all" if finished else f"first {n} (budget {budget:.0f} s, not finished)"
    print(
        f"  MTES stream             {seconds:8.3f} s   {status}; {n / seconds:,.0f} MTES/s; "
        f"peak RSS {out['mtes_peak_rss_mb']:.0f} MB"
    )
    est_budget = 15.0 if quick else 50.0
    if not finished:
        plus, _ = PSOEngine(model).plus(range(model.n_equations))
        faults = frozenset(i for i, e in enumerate(model.equations) if e.faults)
        e = estimate_circuit_count(
            CircuitSearch(model.eq_vars, plus, faults), probes=10**9, time_budget=est_budget
        )
        out["mtes_estimate"] = {
            "estimate": e.estimate,
            "ci": list(e.ci),
            "walks": e.probes,
            "seconds": e.seconds,
        }
        print(
            f"  MTES count estimate     {e.seconds:8.3f} s   {e.estimate:.3g}, 95% CI [{e.ci[0]:.3g}, {e.ci[1]:.3g}] "
            f"({e.probes} lattice walks)"
        )
    count = count_msos(
        model, time_budget=5.0 if quick else 10.0, estimate_probes=10**9, estimate_budget=est_budget
    )
    out["mso_count"] = count.to_dict()
    d = out["mso_count"]
    if d["mso_count_exact"]:
        print(f"  MSO count               {count.seconds:8.3f} s   exact: {d['mso_count']}")
    else:
        est = d.get("mso_count_estimate")
        ci = d.get("mso_count_ci")
        txt = f"estimate {est:.3g}, 95% CI [{ci[0]:.3g}, {ci[1]:.3g}]" if est is not None else "no estimate"
        print(
            f"  MSO count               {count.seconds:8.3f} s   {txt}; "
            f"lower bound {d['mso_count_lower_bound']} enumerated"
        )
        print(f"                                       ({d['mso_count_method']})")
    return out


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="skip FDT above redundancy 16, short UAV budgets")
    ap.add_argument("--fdt-timeout", type=float, default=1800.0, help="seconds per FDT run")
    ap.add_argument("--json", type=Path, help="also write the results to this file")
    ap.add_argument("--fdt-worker", help=argparse.SUPPRESS)
    args = ap.parse_args(argv)
    if args.fdt_worker:
        fdt_worker(args.fdt_worker)
        return 0
    rows = bench_mso(args.quick, args.fdt_timeout)
    uav = bench_uav(args.quick)
    bad = [r["model"] for r in rows if r["identical"] is False]
    slow = [r["model"] for r in rows if r["redundancy"] >= 18 and r["ratio"] is not None and r["ratio"] < 100]
    if args.json:
        args.json.write_text(json.dumps({"mso": rows, "uav": uav}, indent=2))
    if bad:
        print(f"\nFAIL: MSO families differ from FDT on {bad}")
    if slow:
        print(f"\nFAIL: less than 100x faster than FDT at redundancy >= 18 on {slow}")
    return 1 if bad or slow else 0


if __name__ == "__main__":
    sys.exit(main())
