"""Test support for exported C (:func:`fdi.numeric.export_c`): a plain C driver around it.

A driver reads a flight log written by :func:`write_log` (``int32 n``, ``t[n]``, then the
inputs row-major ``n x RB_NINPUTS``, little-endian doubles) into ``t`` and ``U``, and runs a
loop body given by the caller. Used by the tests and the benchmarks, never by the library.
"""

from __future__ import annotations

import shutil
import subprocess
from collections.abc import Sequence
from pathlib import Path

import numpy as np

#: C statements that load the log of ``argv[1]`` into ``int n``, ``double *t``, ``double *U``.
READ_LOG = r"""
  if (argc < 2) return 2;
  FILE *f = fopen(argv[1], "rb");
  int n;
  if (!f || fread(&n, sizeof n, 1, f) != 1) return 1;
  double *t = malloc(sizeof(double) * n), *U = malloc(sizeof(double) * (size_t)n * RB_NINPUTS);
  if (fread(t, sizeof(double), n, f) != (size_t)n) return 1;
  if (fread(U, sizeof(double), (size_t)n * RB_NINPUTS, f) != (size_t)n * RB_NINPUTS) return 1;
  fclose(f);
"""


def driver_source(body: str, *, headers: Sequence[str] = ("residual_bank.h",), prelude: str = "") -> str:
    """A ``main`` that loads the log (:data:`READ_LOG`) and then runs ``body``."""
    inc = "\n".join(f'#include "{h}"' for h in headers)
    return (
        f"{prelude}#include <stdio.h>\n#include <stdlib.h>\n{inc}\n"
        f"int main(int argc, char **argv) {{\n{READ_LOG}{body}\n}}\n"
    )


def write_log(path: str | Path, t: np.ndarray, u: np.ndarray) -> None:
    """Write ``t`` (n,) and the inputs ``u`` (n, RB_NINPUTS) for a driver."""
    t = np.ascontiguousarray(t, dtype="<f8")
    u = np.ascontiguousarray(u, dtype="<f8")
    Path(path).write_bytes(np.int32(len(t)).tobytes() + t.tobytes() + u.tobytes())


def compiler() -> str | None:
    """``cc`` or ``gcc`` on PATH."""
    return shutil.which("cc") or shutil.which("gcc")


def build(exe: Path, sources: Sequence[Path], *, flags: Sequence[str] = ()) -> subprocess.CompletedProcess:
    """Compile and link ``sources`` into ``exe`` (ISO C99, every warning an error)."""
    cc = compiler()
    if cc is None:
        raise RuntimeError("no C compiler")
    cmd = [cc, "-std=c99", "-O2", "-Wall", "-Wextra", "-pedantic", "-Werror", *flags, "-o", str(exe)]
    return subprocess.run([*cmd, *map(str, sources), "-lm"], capture_output=True, text=True)


def compile_object(obj: Path, source: Path) -> subprocess.CompletedProcess:
    """Compile ``source`` alone into ``obj`` (ISO C99, every warning an error)."""
    cc = compiler()
    if cc is None:
        raise RuntimeError("no C compiler")
    cmd = [cc, "-std=c99", "-Wall", "-Wextra", "-pedantic", "-Werror", "-c", "-o", str(obj), str(source)]
    return subprocess.run(cmd, capture_output=True, text=True)
