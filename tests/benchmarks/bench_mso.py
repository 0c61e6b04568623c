"""Benchmark: our MSO enumeration against the Fault Diagnosis Toolbox's ``MSO()``, same run.

Run as ``python tests/benchmarks/bench_mso.py [--quick]`` (not collected by pytest).

Models: FDT's bundled three_tank, electric_motor and induction_motor, the dense random plant
``fdi.testing.synthetic.sensor_model(seed=511)`` (40 unknowns, 8 sensors, 10 faults, 3 extra
equations: 739,194 MSOs), and the chain-like ``fdi.testing.synthetic.chain_model(130, r)`` for
redundancy r = 8, 10, ..., 20. FDT runs in a
subprocess with a timeout (the issue measured 85 s at r = 18 and 596 s at r = 20 on this
2-core box; our README run, under load, 183 s and 1,202 s);
``--quick`` skips FDT above r = 16 and shortens the UAV budgets. Each row checks that both
families are identical and prints both times and their ratio. Ours is the median of three
runs of ``list(mso_sets(model))`` (the default, decomposed search).

Then, on the fixed-wing UAV model (fdi/models/fixed_wing_uav.yaml): DM decomposition,
detectability, isolability, and the MTES and MSO counts by the one rule of
``fdi.mso.count_msos`` / ``count_mtes`` (exact within a node budget, else the estimate to
+-5 %, 95 % interval, within a node budget), with their wall time.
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
from fdi.mso import core_status, count_msos, count_mtes, mso_sets  # noqa: E402
from fdi.structure import dulmage_mendelsohn, redundancy  # noqa: E402
from fdi.testing.synthetic import chain_model, sensor_model  # noqa: E402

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
    if kind == "sensor":
        return sensor_model(seed=int(args[0]))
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
    specs = [f"fdt:{n}" for n in BUNDLED] + ["sensor:511"] + [f"chain:130:{r}" for r in CHAIN_REDUNDANCIES]
    rows = []
    print(f"search core: {core_status()}")
    header = f"{'model':<26} {'eqs':>4} {'red':>4} {'MSOs':>7} {'FDT s':>9} {'ours s':>9} {'ratio':>8}  same"
    print(header)
    print("-" * len(header))
    for spec in specs:
        model = build(spec)
        red = redundancy(model)
        ours_s, ours = time_ours(model, repeats=1 if spec.startswith("sensor") else 3)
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
            f"{spec:<26} {model.n_equations:>4} {red:>4} {len(ours):>7} {fdt_txt} {ours_s:9.4f} {ratio_txt}  "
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
    nodes = 1_000_000 if quick else 6_000_000
    for kind, fn in (("mtes", count_mtes), ("mso", count_msos)):
        c = fn(model, estimate_nodes=nodes, precision=0.05)
        out[f"{kind}_count"] = c.to_dict()
        lo, hi = c.interval
        label = f"{kind.upper()} count"
        print(f"  {label:<23} {c.seconds:8.3f} s   {c.describe()}")
        if not c.exact:
            print(
                f"                                       95% CI [{lo:.4g}, {hi:.4g}], {c.nodes:,} search nodes"
            )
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
    slow = [
        r["model"]
        for r in rows
        if r["ratio"] is not None
        and (
            (r["model"].startswith("chain") and r["redundancy"] >= 16 and r["ratio"] < 100)
            or (r["model"].startswith("sensor") and r["ratio"] < 2)
        )
    ]
    if args.json:
        args.json.write_text(json.dumps({"mso": rows, "uav": uav}, indent=2))
    if bad:
        print(f"\nFAIL: MSO families differ from FDT on {bad}")
    if slow:
        print(f"\nFAIL: below target (100x FDT on chains at r >= 16, 2x on the sensor model) on {slow}")
    return 1 if bad or slow else 0


if __name__ == "__main__":
    sys.exit(main())
