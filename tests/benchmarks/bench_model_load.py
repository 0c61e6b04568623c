"""Benchmark: loading large native models, and the YAML stage against plain PyYAML.

Run as ``python tests/benchmarks/bench_model_load.py [--sizes 500 2000 7500]`` (not collected
by pytest).

Models: a chain of ``n/2`` first-order states, ``x_k = a*x_{k-1} + b*sin(x_k)`` with a speed
sensor ``y_k = x_k`` each (``n`` equations plus ``n/2`` differentiation-free unknowns), written
as one native YAML file. Per size:

* the YAML stage, :func:`fdi.yamlio.load_yaml` (libyaml events pass for the bounds, compose,
  duplicate-key walk, construct) against the previous implementation's baseline, pure-Python
  ``yaml.compose`` plus ``yaml.safe_load`` of the same text;
* the whole :func:`fdi.model.load_model` (parsing, sympy solvability of every unknown), from
  a cleared sympy cache: milliseconds per equation, and its ratio to the smallest size
  (1.0 = linear).

Then an alias "bomb" (``&a [*b x9]``, 5 levels, 59,049 leaves). Baseline: the previous
loader's steps, ``yaml.compose`` + ``yaml.safe_load`` + recording the line of every key path
(:func:`naive_lines`), which expands each alias; :mod:`fdi.yamlio` refuses the document from
its event stream. Medians of ``--repeats`` runs, in CPU seconds of the process.
"""

from __future__ import annotations

import argparse
import platform
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT))

import yaml  # noqa: E402
from sympy.core.cache import clear_cache  # noqa: E402

from fdi.errors import ModelError  # noqa: E402
from fdi.model import load_model  # noqa: E402
from fdi.yamlio import load_yaml, parse_yaml  # noqa: E402


def chain_model(n: int) -> str:
    """A native model of ``n`` equations (``n`` even)."""
    k = n // 2
    lines = [
        "name: chain",
        "variables:",
        "  unknown: [" + ", ".join(f"x{i}" for i in range(k)) + "]",
        "  measured: [" + ", ".join(f"y{i}" for i in range(k)) + "]",
        "  parameter: [a, b]",
        "parameters: {values: {a: 0.5, b: 2.0}}",
        "equations:",
    ]
    for i in range(k):
        prev = f"x{i - 1}" if i else "0"
        lines.append(f'  - {{id: e{i}, eq: "x{i} = a*{prev} + b*sin(x{i})", fault: true}}')
        lines.append(f'  - {{id: s{i}, eq: "y{i} = x{i}"}}')
    return "\n".join(lines) + "\n"


def bomb(levels: int) -> str:
    rows = ["a0: &a0 [" + ", ".join(["x"] * 9) + "]"]
    rows += [f"a{i}: &a{i} [" + ", ".join([f"*a{i - 1}"] * 9) + "]" for i in range(1, levels + 1)]
    return "\n".join(rows) + "\n"


def naive_lines(node: yaml.Node, path: tuple = (), lines: dict | None = None) -> dict:
    """The previous loader's line map: every key path, aliases expanded."""
    lines = {} if lines is None else lines
    lines.setdefault(path, node.start_mark.line + 1)
    if isinstance(node, yaml.MappingNode):
        for k, v in node.value:
            naive_lines(v, (*path, k.value), lines)
    elif isinstance(node, yaml.SequenceNode):
        for i, v in enumerate(node.value):
            naive_lines(v, (*path, i), lines)
    return lines


def median_seconds(fn, repeats: int) -> float:
    """CPU seconds of this process (single-threaded work; robust to other load on the machine)."""
    times = []
    for _ in range(repeats):
        t0 = time.process_time()
        fn()
        times.append(time.process_time() - t0)
    return statistics.median(times)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sizes", type=int, nargs="+", default=[500, 2000, 7500])
    ap.add_argument("--repeats", type=int, default=3)
    args = ap.parse_args()
    commit = subprocess.run(
        ["git", "-C", str(ROOT), "rev-parse", "--short", "HEAD"], capture_output=True, text=True
    )
    print(f"commit {commit.stdout.strip() or '?'}, {platform.node()}, {platform.processor() or platform.machine()}, "
          f"Python {platform.python_version()}, PyYAML {yaml.__version__} (libyaml: {yaml.__with_libyaml__}), "
          f"no random draws (seed not applicable), CPU seconds, medians of {args.repeats}")  # fmt: skip
    print()
    print(
        "| equations | file [kB] | YAML: fdi.yamlio [s] | YAML: PyYAML baseline [s] | ratio | load_model [s] | ms / equation | vs smallest |"
    )
    print("|---:|---:|---:|---:|---:|---:|---:|---:|")  # fmt: skip
    first = None
    with tempfile.TemporaryDirectory() as tmp:
        for n in args.sizes:
            path = Path(tmp) / f"chain{n}.yaml"
            text = chain_model(n)
            path.write_text(text, encoding="utf-8")

            def baseline(text: str = text) -> None:
                yaml.compose(text, Loader=yaml.SafeLoader)
                yaml.safe_load(text)

            ours = median_seconds(lambda path=path: load_yaml(path, error=ModelError), args.repeats)
            base = median_seconds(baseline, args.repeats)
            full = median_seconds(lambda path=path: (clear_cache(), load_model(path)), args.repeats)
            per = 1e3 * full / n
            first = first or per
            print(f"| {n:,} | {len(text.encode()) / 1e3:.0f} | {ours:.3f} | {base:.3f} | {base / ours:.1f}x | "
                  f"{full:.2f} | {per:.2f} | {per / first:.2f} |")  # fmt: skip
    print()
    text = bomb(5)

    def previous() -> None:
        naive_lines(yaml.compose(text, Loader=yaml.SafeLoader))
        yaml.safe_load(text)

    base = median_seconds(previous, args.repeats)

    def refuse() -> None:
        try:
            parse_yaml(text, "bomb.yaml", error=ModelError)
        except ModelError:
            return
        raise AssertionError("the bomb was not refused")

    ours = median_seconds(refuse, args.repeats)
    print(f"alias bomb ({len(text)} bytes, 5 levels of 9): previous loader {base:.3f} s; "
          f"fdi.yamlio refuses in {ours * 1e3:.2f} ms ({base / ours:.0f}x)")  # fmt: skip


if __name__ == "__main__":
    main()
