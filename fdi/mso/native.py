"""The compiled core of the decomposed lattice search (``_core.c``), compiled once and cached.

The C file mirrors :class:`fdi.mso.mtes.CircuitSearch` step for step (same lumped structure,
same classes, parts, forced-set cuts and matchings), so it yields the same circuits in the
same order; only the data structures differ (bitsets of 64-bit words, an explicit stack that
can stop after any node and resume). It is compiled with the C compiler on PATH, like the
residual bank (:mod:`fdi.numeric.cback`), into ``kernels/`` of the cache
folder (:func:`fdi.resources.cache_root`), keyed by a hash of the source, the flags and the compiler,
with a record of its size and SHA-256 beside it: a truncated or altered file is rebuilt, never
loaded (``dlopen`` of a damaged file can end the process with SIGBUS).

Without a compiler (or with ``FDI_NO_CC`` set) :func:`available` is False and every caller
falls back to the Python reference search, which gives the same sets, only slower;
:func:`status` says why, and :mod:`fdi.analysis` prints it in its report.
"""

from __future__ import annotations

import ctypes
import hashlib
import os
import shutil
import subprocess
import sys
import tempfile
from collections.abc import Iterator, Sequence
from pathlib import Path

import numpy as np

from ..resources import check_recorded, kernel_cache_dir, record_file
from .mtes import CircuitSearch

CFLAGS = ("-O2", "-fPIC", "-shared", "-std=gnu11")


def source_file() -> Path:
    """The C source of the core, shipped in the package (``fdi/mso/_core.c``)."""
    from ..resources import package_dir

    return package_dir("fdi", "mso") / "_core.c"


VARIANTS = (1, 2, 3, 4)
"""Bitset widths (in 64-bit words) with a specialised build; wider structures use the generic one."""

_libs: dict[int, ctypes.CDLL | None] = {}
_status: dict[int, str] = {}

_u64p = ctypes.POINTER(ctypes.c_uint64)
_intp = ctypes.POINTER(ctypes.c_int)


def _cache_dir() -> Path:
    return kernel_cache_dir()


def _variant(words: int) -> int:
    return words if words in VARIANTS else 0


def _compile(variant: int) -> tuple[ctypes.CDLL | None, str]:
    if os.environ.get("FDI_NO_CC"):
        return None, "FDI_NO_CC is set: the Python reference search is used (same sets, slower)"
    cc = shutil.which("cc") or shutil.which("gcc")
    if cc is None:
        return None, "no C compiler on PATH: the Python reference search is used (same sets, slower)"
    flags = (*CFLAGS, f"-DFIXED_W={variant}")
    source_path = source_file()
    source = source_path.read_text(encoding="utf-8")
    key = hashlib.sha256((source + " ".join(flags) + cc).encode()).hexdigest()[:24]
    d = _cache_dir()
    so = d / f"mso_core_{key}.so"
    try:
        problem = check_recorded(so) if so.exists() else None
        if problem is not None:  # never dlopen a damaged file (SIGBUS): rebuild it
            print(f"fdi: MSO core cache {problem}; rebuilding", file=sys.stderr)
            so.unlink()
        if not so.exists():
            d.mkdir(parents=True, exist_ok=True)
            with tempfile.TemporaryDirectory(dir=d) as tmp:
                out = Path(tmp) / "core.so"
                proc = subprocess.run(
                    [cc, *flags, "-o", str(out), str(source_path)], capture_output=True, text=True
                )
                if proc.returncode != 0:
                    err = proc.stderr.strip()[-300:]
                    return None, f"the MSO core did not compile ({err}); the Python reference search is used"
                os.replace(out, so)
                record_file(so)
        lib = ctypes.CDLL(str(so))
    except OSError as exc:
        return None, f"the MSO core could not be built or loaded ({exc}); the Python reference search is used"
    _declare(lib)
    return lib, "compiled C core"


def _declare(lib: ctypes.CDLL) -> None:
    vp = ctypes.c_void_p
    ll = ctypes.c_longlong
    lib.cs_new.restype = vp
    lib.cs_new.argtypes = [ctypes.c_int, ctypes.c_int, _intp, _intp, ctypes.c_char_p, _intp, _intp]
    lib.cs_free.argtypes = [vp]
    lib.cs_words.restype = ctypes.c_int
    lib.cs_words.argtypes = [vp]
    lib.en_new.restype = vp
    lib.en_new.argtypes = [vp, _u64p, _intp, _intp]
    lib.en_free.argtypes = [vp]
    lib.en_done.restype = ctypes.c_int
    lib.en_done.argtypes = [vp]
    lib.en_nodes.restype = ll
    lib.en_nodes.argtypes = [vp]
    lib.en_next.restype = ll
    lib.en_next.argtypes = [vp, _u64p, ll, ll]
    lib.st_build.restype = ctypes.c_int
    lib.st_build.argtypes = [vp, ctypes.c_int, ctypes.c_int, ll]
    lib.st_fixed.restype = ctypes.c_double
    lib.st_fixed.argtypes = [vp]
    lib.st_build_nodes.restype = ll
    lib.st_build_nodes.argtypes = [vp]
    lib.st_walks.restype = ll
    lib.st_walks.argtypes = [
        vp,
        ctypes.c_int,
        ctypes.c_int,
        ctypes.c_int,
        ctypes.c_double,
        _u64p,
        ctypes.POINTER(ctypes.c_double),
    ]
    lib.dm_new.restype = vp
    lib.dm_new.argtypes = [ctypes.c_int, ctypes.c_int, _intp, _intp, _intp, _intp]
    lib.dm_free.argtypes = [vp]
    lib.dm_plus.restype = ctypes.c_int
    lib.dm_plus.argtypes = [vp, ctypes.c_char_p, ctypes.c_int, ctypes.c_char_p]


def library(words: int = 1) -> ctypes.CDLL | None:
    """The core for bitsets of ``words`` 64-bit words, compiled on first use; None if unavailable."""
    v = _variant(words)
    if v not in _status:
        _libs[v], _status[v] = _compile(v)
    return _libs[v]


def available() -> bool:
    """True when the compiled core can be used."""
    return library() is not None


def status() -> str:
    """One line: which core is used and, for the fallback, why."""
    library()
    return _status[_variant(1)]


def _ints(values: Sequence[int]) -> ctypes.Array:
    return (ctypes.c_int * max(1, len(values)))(*values)


def _csr(rows: Sequence[Sequence[int]]) -> tuple[ctypes.Array, ctypes.Array]:
    ptr = [0]
    idx: list[int] = []
    for cols in rows:
        idx.extend(cols)
        ptr.append(len(idx))
    return _ints(ptr), _ints(idx)


class NativePlus:
    """The compiled over-determined part M+ of row subsets of one model (``dm_plus``).

    Parameters
    ----------
    n_cols : int
        Number of unknowns.
    full, reduced : sequence of sequence of int
        Columns of every row: the model's incidence, and the one of integral causality in
        which a differentiation equation reaches only its integrated variable.
    """

    def __init__(self, n_cols: int, full: Sequence[Sequence[int]], reduced: Sequence[Sequence[int]]) -> None:
        lib = library(1)
        if lib is None:
            raise RuntimeError(status())
        self.lib = lib
        self.n = len(full)
        self._handle = lib.dm_new(self.n, max(1, n_cols), *_csr(full), *_csr(reduced))
        self._out = ctypes.create_string_buffer(max(1, self.n))

    def __del__(self) -> None:
        h = getattr(self, "_handle", None)
        if h:
            self.lib.dm_free(h)
            self._handle = None

    def plus(self, rows: bytes, mode: int) -> bytes:
        """M+ of the rows marked 1 in ``rows`` (one byte per row), as the same kind of mask.

        ``mode`` 0 is mixed causality, 1 integral (the reduced incidence's under-determined
        unknowns are dropped), 2 as 1 and an unknown no reduced edge reaches is dropped too."""
        self.lib.dm_plus(self._handle, rows, int(mode), self._out)
        return self._out.raw[: self.n]


class NativeSearch:
    """The compiled search over the lumped structure of a :class:`CircuitSearch`.

    Parameters
    ----------
    search : CircuitSearch
        The Python search whose lumped root (super rows, fault rows, root matching) the core
        takes over; its :meth:`~CircuitSearch.rows_of` maps results back to model rows.
    """

    def __init__(self, search: CircuitSearch) -> None:
        st = search.structure
        lib = library(max(1, (st.n + 63) // 64))
        if lib is None:
            raise RuntimeError(status())
        self.lib = lib
        self.search = search
        self.n = st.n
        rptr = [0]
        ridx: list[int] = []
        for cols in st.rcols:
            ridx.extend(cols)
            rptr.append(len(ridx))
        fault = bytes(1 if (st.fault >> r) & 1 else 0 for r in range(st.n))
        _, r2c, c2r, _ = search.root()
        self._handle = lib.cs_new(
            st.n, st.n_cols, _ints(rptr), _ints(ridx), fault, _ints(r2c), _ints(c2r or [0])
        )
        self.words = lib.cs_words(self._handle)

    def __del__(self) -> None:
        h = getattr(self, "_handle", None)
        if h:
            self.lib.cs_free(h)
            self._handle = None

    # -- enumeration -------------------------------------------------------------------
    def batches(self, batch: int = 4096, max_nodes: int | None = None) -> Iterator[np.ndarray]:
        """Circuits as ``(k, words)`` uint64 arrays of super-row bitsets, in the search order.

        ``max_nodes`` bounds the nodes expanded in all (deterministic budget); :attr:`nodes`
        and :attr:`finished` tell how far it went.
        """
        lib = self.lib
        en = lib.en_new(self._handle, None, None, None)
        self.nodes = 0
        self.finished = False
        buf = np.zeros((batch, self.words), dtype=np.uint64)
        ptr = buf.ctypes.data_as(_u64p)
        bound = -1 if max_nodes is None else int(max_nodes)
        try:
            while True:
                k = lib.en_next(en, ptr, batch, bound)
                self.nodes = lib.en_nodes(en)
                if k:
                    yield buf[:k].copy()
                if lib.en_done(en):
                    self.finished = True
                    return
                if k < batch:  # node budget reached
                    return
        finally:
            lib.en_free(en)

    def count(self, max_nodes: int | None = None) -> tuple[int, bool, int]:
        """``(circuits found, finished, nodes expanded)`` within ``max_nodes`` nodes."""
        lib = self.lib
        en = lib.en_new(self._handle, None, None, None)
        try:
            k = lib.en_next(en, None, 1 << 62, -1 if max_nodes is None else int(max_nodes))
            return int(k), bool(lib.en_done(en)), int(lib.en_nodes(en))
        finally:
            lib.en_free(en)

    def row_sets(self, batch: int = 4096) -> Iterator[list[list[int]]]:
        """Circuits as ascending lists of super rows, batch by batch."""
        for b in self.batches(batch):
            bits = np.unpackbits(b.view(np.uint8), axis=1, bitorder="little")[:, : self.n]
            ii, jj = np.nonzero(bits)
            flat = jj.tolist()
            ends = np.cumsum(np.bincount(ii, minlength=len(b))).tolist()
            out = []
            start = 0
            for e in ends:
                out.append(flat[start:e])
                start = e
            yield out

    # -- estimator ---------------------------------------------------------------------
    def build_strata(self, depth: int, exact_below: int, max_strata: int) -> tuple[int, float, int]:
        """``(strata, exact part, nodes)``: the lattice expanded exactly ``depth`` levels."""
        k = self.lib.st_build(self._handle, depth, exact_below, max_strata)
        return int(k), float(self.lib.st_fixed(self._handle)), int(self.lib.st_build_nodes(self._handle))

    def walks(
        self, stratum: int, count: int, exact_below: int, beta: float, rng: ctypes.c_uint64
    ) -> tuple[np.ndarray, int]:
        """``count`` walk values below ``stratum`` (rng state updated in place) and the nodes used."""
        out = np.zeros(max(1, count), dtype=np.float64)
        nodes = self.lib.st_walks(
            self._handle,
            stratum,
            count,
            exact_below,
            float(beta),
            ctypes.byref(rng),
            out.ctypes.data_as(ctypes.POINTER(ctypes.c_double)),
        )
        return out[:count], int(nodes)
