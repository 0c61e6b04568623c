"""C backend: the whole bank as one generated C translation unit, compiled once, cached on disk.

The source comes from :mod:`fdi.numeric.csource` and mirrors :mod:`fdi.numeric.pyback` step
for step. Batch mode is a C loop over the streaming step function, so batch and streaming are
bit-identical in C. Kernels are cached under
``$FDI_CACHE_DIR`` (default ``~/.cache/fdi-testbed/kernels``), keyed by a hash of the source.
"""

from __future__ import annotations

import ctypes
import hashlib
import os
import shutil
import subprocess
import tempfile
from collections.abc import Mapping
from pathlib import Path

import numpy as np

from ..errors import SolverError
from .csource import CSource
from .program import BankProgram
from .pyback import Integrator

CFLAGS = ["-O2", "-fPIC", "-shared", "-fno-math-errno", "-fno-trapping-math"]


def compiler_available() -> bool:
    """True when a C compiler (``cc`` or ``gcc``) is on PATH and not disabled by FDI_NO_CC."""
    return not os.environ.get("FDI_NO_CC") and (shutil.which("cc") or shutil.which("gcc")) is not None


def cache_dir() -> Path:
    """Where compiled kernels are kept."""
    root = os.environ.get("FDI_CACHE_DIR")
    return Path(root) if root else Path.home() / ".cache" / "fdi-testbed" / "kernels"


_CODE_FILES = (
    "numeric/ir.py",
    "numeric/program.py",
    "numeric/cback.py",
    "numeric/csource.py",
    "numeric/pyback.py",
    "model/solve.py",
    "resgen/generator.py",
)


def code_version() -> str:
    """Hash of the code that determines generated kernels (invalidates stale manifests)."""
    root = Path(__file__).resolve().parents[1]
    h = hashlib.sha256()
    for rel in _CODE_FILES:
        h.update((root / rel).read_bytes())
    return h.hexdigest()[:16]


def load_manifest(key: str) -> dict | None:
    """A cached kernel's manifest (inputs, parameters, states...), if its .so still exists."""
    import json

    path = cache_dir() / f"bank_{key}.json"
    try:
        data = json.loads(path.read_text(encoding="utf-8"))
    except (FileNotFoundError, json.JSONDecodeError):
        return None
    return data if Path(data.get("so", "")).exists() else None


def save_manifest(key: str, bank: CBank) -> None:
    """Record what is needed to reuse ``bank``'s kernel without regenerating it."""
    import json

    d = cache_dir()
    d.mkdir(parents=True, exist_ok=True)
    data = {
        "so": bank.so_path,
        "inputs": list(bank.inputs),
        "parameters": list(bank.parameter_names),
        "ngen": bank.ngen,
        "x0": [float(x) for x in bank.x0],
    }
    tmp = d / f".bank_{key}.json.tmp{os.getpid()}"
    tmp.write_text(json.dumps(data), encoding="utf-8")
    os.replace(tmp, d / f"bank_{key}.json")


class CBank:
    """Evaluate a :class:`BankProgram` with generated, compiled C."""

    def __init__(
        self, program: BankProgram, parameters: Mapping[str, float], integrator: Integrator = "rk4"
    ) -> None:
        gen = CSource(program, integrator)
        self.source = gen.source()
        lib, so = _load(self.source)
        x0 = [float(x) for g in program.generators for x in g.initial]
        self._setup(lib, so, program.inputs, program.parameters, len(program.generators), x0, parameters)

    @classmethod
    def from_manifest(cls, manifest: dict, parameters: Mapping[str, float]) -> CBank:
        """Reuse a cached kernel (no sympy work, no compilation)."""
        self = cls.__new__(cls)
        self.source = ""
        lib = ctypes.CDLL(manifest["so"])
        self._setup(
            lib,
            manifest["so"],
            tuple(manifest["inputs"]),
            tuple(manifest["parameters"]),
            int(manifest["ngen"]),
            manifest["x0"],
            parameters,
        )
        return self

    def _setup(
        self,
        lib: ctypes.CDLL,
        so: str,
        inputs: tuple[str, ...],
        parameter_names: tuple[str, ...],
        ngen: int,
        x0: list[float],
        parameters: Mapping[str, float],
    ) -> None:
        self.lib = lib
        self.so_path = so
        self.inputs = tuple(inputs)
        self.parameter_names = tuple(parameter_names)
        self.params = np.array([float(parameters[k]) for k in parameter_names] or [0.0], dtype=float)
        self.ngen = ngen
        self.nin = max(1, len(inputs))
        self.lib.bank_size.restype = ctypes.c_int
        self._size = self.lib.bank_size()
        dptr = ctypes.POINTER(ctypes.c_double)
        bptr = ctypes.POINTER(ctypes.c_ubyte)
        self.lib.bank_init.argtypes = [ctypes.c_void_p, dptr]
        self.lib.bank_nstates.restype = ctypes.c_int
        # initial states are data, not code: a new initial value never recompiles the kernel
        self.x0 = np.zeros(self.lib.bank_nstates())
        self.x0[: len(x0)] = x0
        self.lib.bank_step.argtypes = [ctypes.c_void_p, ctypes.c_double, dptr, dptr, dptr, bptr]
        self.lib.bank_run.argtypes = [ctypes.c_void_p, ctypes.c_int, dptr, dptr, dptr, dptr, bptr]

    def new_state(self) -> ctypes.Array:
        buf = ctypes.create_string_buffer(self._size)
        self.lib.bank_init(buf, self.x0.ctypes.data_as(ctypes.POINTER(ctypes.c_double)))
        return buf

    def run(self, t: np.ndarray, arrays: Mapping[str, np.ndarray]) -> tuple[np.ndarray, np.ndarray]:
        n = len(t)
        u = np.zeros((n, self.nin))
        for k, name in enumerate(self.inputs):
            u[:, k] = arrays[name]
        u = np.ascontiguousarray(u)
        t = np.ascontiguousarray(t, dtype=float)
        r = np.zeros((max(1, self.ngen), n))
        f = np.zeros((max(1, self.ngen), n), dtype=np.uint8)
        st = self.new_state()
        dp = ctypes.POINTER(ctypes.c_double)
        self.lib.bank_run(
            st,
            n,
            t.ctypes.data_as(dp),
            u.ctypes.data_as(dp),
            self.params.ctypes.data_as(dp),
            r.ctypes.data_as(dp),
            f.ctypes.data_as(ctypes.POINTER(ctypes.c_ubyte)),
        )
        return r[: self.ngen], f[: self.ngen]

    def stream(self) -> CStream:
        return CStream(self)


class CStream:
    """Streaming evaluation through the compiled step function."""

    def __init__(self, bank: CBank) -> None:
        self.bank = bank
        self.state = bank.new_state()
        self._u = np.zeros(bank.nin)
        self._r = np.zeros(max(1, bank.ngen))
        self._f = np.zeros(max(1, bank.ngen), dtype=np.uint8)
        self._names = bank.inputs
        dp = ctypes.POINTER(ctypes.c_double)
        self._up = self._u.ctypes.data_as(dp)
        self._rp = self._r.ctypes.data_as(dp)
        self._fp = self._f.ctypes.data_as(ctypes.POINTER(ctypes.c_ubyte))
        self._pp = bank.params.ctypes.data_as(dp)

    def step(self, t: float, sample: Mapping[str, float]) -> tuple[np.ndarray, np.ndarray]:
        u = self._u
        for k, name in enumerate(self._names):
            u[k] = sample[name]
        self.bank.lib.bank_step(self.state, float(t), self._up, self._pp, self._rp, self._fp)
        n = self.bank.ngen
        return self._r[:n].copy(), self._f[:n].copy()

    def step_array(self, t: float, u: np.ndarray) -> None:
        """Fast path: inputs already in bank order; results in ``self._r``/``self._f``."""
        self._u[:] = u
        self.bank.lib.bank_step(self.state, float(t), self._up, self._pp, self._rp, self._fp)


def _load(source: str) -> tuple[ctypes.CDLL, str]:
    cc = shutil.which("cc") or shutil.which("gcc")
    if cc is None:
        raise SolverError("no C compiler found")
    key = hashlib.sha256((source + " ".join(CFLAGS) + cc).encode()).hexdigest()[:24]
    d = cache_dir()
    d.mkdir(parents=True, exist_ok=True)
    so = d / f"bank_{key}.so"
    if not so.exists():
        with tempfile.TemporaryDirectory(dir=d) as tmp:
            c_path = Path(tmp) / "bank.c"
            c_path.write_text(source, encoding="utf-8")
            out = Path(tmp) / "bank.so"
            proc = subprocess.run(
                [cc, *CFLAGS, "-o", str(out), str(c_path), "-lm"], capture_output=True, text=True
            )
            if proc.returncode != 0:
                raise SolverError(f"C compilation of the residual bank failed: {proc.stderr[-2000:]}")
            os.replace(out, so)
    return ctypes.CDLL(str(so)), str(so)
