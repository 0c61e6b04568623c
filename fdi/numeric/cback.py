"""C backend: the whole bank as one generated C translation unit, compiled once, cached on disk.

The source comes from :mod:`fdi.numeric.csource` and mirrors :mod:`fdi.numeric.pyback` step
for step. Batch mode is a C loop over the streaming step function, so batch and streaming are
bit-identical in C. Kernels are cached under
``kernels/`` of the cache folder (:func:`fdi.resources.cache_root`), keyed by a hash of the source.

The cache is checked, never trusted. Each ``bank_<key>.so`` has a record of its size and
SHA-256 (``bank_<key>.so.json``), and each bank's manifest (``bank_<bank key>.json``) names its
kernel by a file name relative to the cache directory, with the same size and hash and a
checksum of its own fields. Before ``dlopen`` the file is hashed and compared: a truncated,
altered or missing kernel, or a manifest that does not parse or check, is rebuilt with a note
on stderr (never loaded, which could end the process with SIGBUS). A valid cached kernel is
used even when no compiler is on PATH; ``FDI_NO_CC=1`` always selects the Python backend.
"""

from __future__ import annotations

import ctypes
import hashlib
import itertools
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile
from collections.abc import Callable, Mapping
from pathlib import Path
from typing import Any

import numpy as np

from ..errors import SolverError
from .csource import CSource
from .program import BankProgram
from .pyback import Integrator

# -ffp-contract=off: no fused multiply-add where the source has none (GCC fuses by default where
# the target has FMA), so a kernel gives the numbers its C says on every machine, and a masked
# or resumed run the whole run's
CFLAGS = ["-O2", "-fPIC", "-shared", "-fno-math-errno", "-fno-trapping-math", "-ffp-contract=off"]


def compiler() -> str | None:
    """The C compiler (``cc`` or ``gcc``) on PATH, if any."""
    return shutil.which("cc") or shutil.which("gcc")


def compiler_available() -> bool:
    """True when a C compiler (``cc`` or ``gcc``) is on PATH and not disabled by FDI_NO_CC."""
    return not os.environ.get("FDI_NO_CC") and compiler() is not None


def cache_dir() -> Path:
    """Where compiled kernels are kept (:func:`fdi.resources.kernel_cache_dir`)."""
    from ..resources import kernel_cache_dir

    return kernel_cache_dir()


_CODE_FILES = (
    "numeric/ir.py",
    "numeric/program.py",
    "numeric/cback.py",
    "numeric/csource.py",
    "numeric/ctext.py",
    "numeric/pyback.py",
    "model/solve.py",
    "resgen/generator.py",
)

MANIFEST_FORMAT = 2
_SO_NAME = re.compile(r"bank_[0-9a-f]{24}\.so")


def code_version() -> str:
    """Hash of the code that determines generated kernels (invalidates stale manifests)."""
    from fdi.resources import package_dir

    root = package_dir("fdi")
    h = hashlib.sha256()
    for rel in _CODE_FILES:
        h.update((root / rel).read_bytes())
    return h.hexdigest()[:16]


def note(message: str) -> None:
    """A one-line note on stderr about the cache (never an error: the kernel is rebuilt)."""
    print(f"fdi: {message}", file=sys.stderr)


def _digest(path: Path) -> tuple[int, str]:
    data = path.read_bytes()
    return len(data), hashlib.sha256(data).hexdigest()


def _checksum(fields: Mapping[str, Any]) -> str:
    body = {k: v for k, v in fields.items() if k != "check"}
    return hashlib.sha256(json.dumps(body, sort_keys=True).encode()).hexdigest()


def _write_json(path: Path, data: Mapping[str, Any]) -> None:
    tmp = path.with_name(f".{path.name}.tmp{os.getpid()}")
    tmp.write_text(json.dumps(data), encoding="utf-8")
    os.replace(tmp, path)


def verify_kernel(name: str, size: int, sha256: str) -> Path | str:
    """The cached kernel ``name`` if its size and SHA-256 match, else why not."""
    if not isinstance(name, str) or not _SO_NAME.fullmatch(name):
        return f"kernel name {name!r} is not a cache file name"
    path = cache_dir() / name
    try:
        got_size, got_sha = _digest(path)
    except FileNotFoundError:
        return f"{name} is missing"
    except OSError as exc:
        return f"{name} cannot be read ({exc.strerror or exc})"
    if got_size != size:
        return f"{name} has {got_size} bytes, {size} were recorded"
    if got_sha != sha256:
        return f"{name} does not match its recorded SHA-256"
    return path


def _manifest_problem(data: Any) -> str | None:
    if not isinstance(data, dict):
        return "not a JSON object"
    if data.get("format") != MANIFEST_FORMAT:
        return f"format {data.get('format')!r}, expected {MANIFEST_FORMAT}"
    if data.get("check") != _checksum(data):
        return "its checksum does not match its fields"
    names = (data.get("inputs"), data.get("parameters"))
    if not all(isinstance(v, list) and all(isinstance(x, str) for x in v) for v in names):
        return "malformed input or parameter names"
    if not isinstance(data.get("ngen"), int) or data["ngen"] < 0:
        return "malformed generator count"
    x0 = data.get("x0")
    if not isinstance(x0, list) or not all(isinstance(x, (int, float)) for x in x0):
        return "malformed initial state"
    if not isinstance(data.get("size"), int) or not isinstance(data.get("sha256"), str):
        return "no kernel size or hash"
    return None


def _read_manifest(key: str) -> tuple[dict | None, str | None]:
    """(manifest, None) when it and its kernel check; (None, why not) otherwise."""
    path = cache_dir() / f"bank_{key}.json"
    try:
        text = path.read_text(encoding="utf-8")
    except FileNotFoundError:
        return None, None
    except (OSError, UnicodeDecodeError) as exc:
        return None, f"kernel cache entry {path} is unreadable ({exc})"
    try:
        data = json.loads(text)
    except json.JSONDecodeError as exc:
        return None, f"kernel cache entry {path} is not valid JSON ({exc.msg})"
    problem = _manifest_problem(data)
    if problem is None:
        found = verify_kernel(data.get("so"), data["size"], data["sha256"])
        if isinstance(found, Path):
            return data, None
        problem = found
    return None, f"kernel cache entry {path} is unusable: {problem}"


def load_manifest(key: str) -> dict | None:
    """A cached kernel's manifest (inputs, parameters, states...), if it and its kernel check.

    A missing manifest is a plain miss (None). A manifest that does not parse or check, or
    whose kernel is missing or altered, gives a note on stderr and None (the caller rebuilds).
    """
    data, problem = _read_manifest(key)
    if problem:
        note(f"{problem}; rebuilding")
    return data


def save_manifest(key: str, bank: CBank) -> None:
    """Record what is needed to reuse ``bank``'s kernel without regenerating it."""
    d = cache_dir()
    d.mkdir(parents=True, exist_ok=True)
    size, sha = bank.so_digest
    data: dict[str, Any] = {
        "format": MANIFEST_FORMAT,
        "so": Path(bank.so_path).name,
        "size": size,
        "sha256": sha,
        "inputs": list(bank.inputs),
        "parameters": list(bank.parameter_names),
        "ngen": bank.ngen,
        "x0": [float(x) for x in bank.x0],
    }
    data["check"] = _checksum(data)
    _write_json(d / f"bank_{key}.json", data)


def kernel(
    key: str,
    program: Callable[[], BankProgram],
    parameters: Mapping[str, float],
    integrator: Integrator,
) -> CBank | None:
    """The compiled bank for cache ``key``: a verified cached kernel, else compiled now.

    ``program`` builds the bank program (only called when compiling). None when the C
    backend is disabled (``FDI_NO_CC``), or when nothing valid is cached and no compiler is
    on PATH.
    """
    if os.environ.get("FDI_NO_CC"):
        return None
    manifest, problem = _read_manifest(key)
    if manifest is not None:
        try:
            return CBank.from_manifest(manifest, parameters)
        except OSError as exc:  # a verified file dlopen still refuses (another architecture)
            problem = f"cached kernel {manifest['so']} cannot be loaded ({exc})"
    if compiler() is None:
        if problem:
            note(f"{problem}; no C compiler on PATH to rebuild it, using the Python backend")
        return None
    if problem:
        note(f"{problem}; rebuilding")
    bank = CBank(program(), parameters, integrator, note_stale=problem is None)
    try:
        save_manifest(key, bank)
    except OSError as exc:
        note(f"cannot write the kernel cache ({exc}); the kernel will be compiled again next time")
    return bank


class CBank:
    """Evaluate a :class:`BankProgram` with generated, compiled C."""

    def __init__(
        self,
        program: BankProgram,
        parameters: Mapping[str, float],
        integrator: Integrator = "rk4",
        *,
        note_stale: bool = True,
    ) -> None:
        gen = CSource(program, integrator, masked=True)
        self.source = gen.source()
        lib, so, self.so_digest = _load(self.source, note_stale=note_stale)
        x0 = [float(x) for g in program.generators for x in g.initial]
        self._setup(lib, so, program.inputs, program.parameters, len(program.generators), x0, parameters)

    @classmethod
    def from_manifest(cls, manifest: dict, parameters: Mapping[str, float]) -> CBank:
        """Reuse a cached kernel (no sympy work, no compilation); verified before loading."""
        found = verify_kernel(manifest["so"], manifest["size"], manifest["sha256"])
        if not isinstance(found, Path):
            raise OSError(found)
        self = cls.__new__(cls)
        self.source = ""
        self.so_digest = (manifest["size"], manifest["sha256"])
        lib = ctypes.CDLL(str(found))
        self._setup(
            lib,
            str(found),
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
        self.lib.bank_run_masked.argtypes = [
            ctypes.c_void_p,
            ctypes.c_int,
            dptr,
            dptr,
            dptr,
            dptr,
            bptr,
            bptr,
        ]

    def new_state(self) -> ctypes.Array:
        buf = ctypes.create_string_buffer(self._size)
        self.lib.bank_init(buf, self.x0.ctypes.data_as(ctypes.POINTER(ctypes.c_double)))
        return buf

    def run(
        self,
        t: np.ndarray,
        arrays: Mapping[str, np.ndarray],
        switch: tuple[int, np.ndarray] | None = None,
        active: np.ndarray | None = None,
        *,
        start: tuple[int, bytes] | None = None,
        snapshot: int | None = None,
    ) -> tuple[np.ndarray, np.ndarray, bytes | None]:
        """Residuals, flags and a state snapshot.

        With ``switch = (k, params)`` the samples from ``k`` on are evaluated with ``params``,
        the state carried over. With ``active`` (one flag per generator) only those generators
        are evaluated (the others' rows are NaN). With ``start = (k, state)`` the run begins
        at sample ``k`` from a state taken by an earlier run's ``snapshot`` at ``k`` (rows
        before ``k`` are zero: the caller has them). ``snapshot = k`` returns the state as it
        is before sample ``k`` (else None).
        """
        n = len(t)
        u = np.zeros((n, self.nin))
        for k, name in enumerate(self.inputs):
            u[:, k] = arrays[name]
        u = np.ascontiguousarray(u)
        t = np.ascontiguousarray(t, dtype=float)
        r = np.zeros((max(1, self.ngen), n))
        f = np.zeros((max(1, self.ngen), n), dtype=np.uint8)
        k0 = 0 if start is None else int(start[0])
        st = self.new_state() if start is None else ctypes.create_string_buffer(start[1], self._size)
        dp = ctypes.POINTER(ctypes.c_double)
        ks, later = (n, self.params) if switch is None else (max(0, min(n, int(switch[0]))), switch[1])
        later = np.ascontiguousarray(later, dtype=float)
        mask = None
        if active is not None:
            mask = np.zeros(max(1, self.ngen), dtype=np.uint8)
            mask[: self.ngen] = np.asarray(active, dtype=bool)
        cuts = sorted({k0, n, *(c for c in (ks, snapshot) if c is not None and k0 < c < n)})
        state: bytes | None = bytes(st.raw) if snapshot == k0 else None
        for lo, hi in itertools.pairwise(cuts):
            params = self.params if lo < ks else later
            rs = np.zeros((max(1, self.ngen), hi - lo))
            fs = np.zeros((max(1, self.ngen), hi - lo), dtype=np.uint8)
            args = (
                st,
                hi - lo,
                np.ascontiguousarray(t[lo:hi]).ctypes.data_as(dp),
                np.ascontiguousarray(u[lo:hi]).ctypes.data_as(dp),
                params.ctypes.data_as(dp),
                rs.ctypes.data_as(dp),
                fs.ctypes.data_as(ctypes.POINTER(ctypes.c_ubyte)),
            )
            if mask is None:
                self.lib.bank_run(*args)
            else:
                self.lib.bank_run_masked(*args, mask.ctypes.data_as(ctypes.POINTER(ctypes.c_ubyte)))
            r[:, lo:hi], f[:, lo:hi] = rs, fs
            if hi == snapshot:
                state = bytes(st.raw)
        return r[: self.ngen], f[: self.ngen], state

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


def _load(source: str, *, note_stale: bool = True) -> tuple[ctypes.CDLL, str, tuple[int, str]]:
    """Compile ``source`` (or reuse its verified cached kernel) and load it.

    A cached kernel that fails its check is recompiled, with a note unless ``note_stale`` is
    False (the caller has reported it already).
    """
    cc = compiler()
    if cc is None:
        raise SolverError("no C compiler found")
    key = hashlib.sha256((source + " ".join(CFLAGS) + cc).encode()).hexdigest()[:24]
    d = cache_dir()
    try:
        d.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise SolverError(f"cannot create the kernel cache {d} ({exc}); set FDI_CACHE_DIR") from None
    so = d / f"bank_{key}.so"
    record = d / f"bank_{key}.so.json"
    if so.exists():
        try:
            rec = json.loads(record.read_text(encoding="utf-8"))
            found = verify_kernel(so.name, int(rec["size"]), str(rec["sha256"]))
        except (OSError, ValueError, KeyError, TypeError) as exc:
            found = f"its record {record.name} is unusable ({type(exc).__name__})"
        if isinstance(found, Path):
            return ctypes.CDLL(str(so)), str(so), (int(rec["size"]), str(rec["sha256"]))
        if note_stale:
            note(f"cached kernel {so} is unusable: {found}; recompiling")
    with tempfile.TemporaryDirectory(dir=d) as tmp:
        Path(tmp, "bank.c").write_text(source, encoding="utf-8")
        # relative names, so the object does not embed the temporary directory: two processes
        # compiling the same source write the same bytes
        proc = subprocess.run(
            [cc, *CFLAGS, "-o", "bank.so", "bank.c", "-lm"], capture_output=True, text=True, cwd=tmp
        )
        if proc.returncode != 0:
            raise SolverError(f"C compilation of the residual bank failed: {proc.stderr[-2000:]}")
        out = Path(tmp) / "bank.so"
        digest = _digest(out)
        os.replace(out, so)
    _write_json(record, {"size": digest[0], "sha256": digest[1]})
    return ctypes.CDLL(str(so)), str(so), digest
