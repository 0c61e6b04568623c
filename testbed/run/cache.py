"""On-disk caches under ``<results>/.calibration/``: calibrations and the ``all`` bank.

A calibration is keyed by everything it depends on: the scenario minus its faults, name and
description (the root seed included), the model's structure hash, the bank, and the code
version (a digest of the sources that shape flights, residuals and thresholds). Entries are
JSON, written atomically (temporary file, then rename), so a crashed run never leaves a
half-written entry.
"""

from __future__ import annotations

import json
import os
import tempfile
from pathlib import Path
from typing import Any

from fdi.model import StructuralModel
from fdi.resgen import ResidualGenerator
from fdi.resgen.bankspec import load_bank_spec, structure_hash, write_bank_spec

#: Sources whose change invalidates every calibration: (installed package, glob inside it).
CODE_GLOBS = (
    ("testbed", "truth/**/*.py"),
    ("testbed", "run/calibration.py"),
    ("testbed", "run/detection.py"),
    ("testbed", "run/bank.py"),
    ("testbed", "run/sensitivity.py"),
    ("fdi", "numeric/**/*.py"),
    ("testbed.data.aircraft", "**/*.xml"),
    ("testbed.data.aircraft", "**/*.yaml"),
)


def code_version() -> str:
    """Digest of the source files a calibration depends on."""
    import hashlib

    from testbed import __version__

    h = hashlib.sha256(__version__.encode())
    from fdi.resources import package_dir

    for package, pattern in CODE_GLOBS:
        root = package_dir(package)
        for p in sorted(root.glob(pattern)):
            if "__pycache__" in p.parts:
                continue
            h.update(f"{package}/{p.relative_to(root).as_posix()}".encode())
            h.update(p.read_bytes())
    return h.hexdigest()[:16]


def current_umask() -> int:
    """The process's file-mode creation mask (``mkstemp``/``mkdtemp`` ignore it: 0600/0700)."""
    mask = os.umask(0o022)
    os.umask(mask)
    return mask


def cache_dir(results: Path) -> Path:
    return results / ".calibration"


def read_json(path: Path) -> Any | None:
    try:
        return json.loads(path.read_text(encoding="utf-8"))
    except (FileNotFoundError, json.JSONDecodeError):
        return None


def write_json_atomic(path: Path, data: Any) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    try:
        os.fchmod(fd, 0o666 & ~current_umask())
        with os.fdopen(fd, "w", encoding="utf-8") as f:
            json.dump(data, f, indent=1, sort_keys=True)
            f.write("\n")
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


def all_generators(
    model: StructuralModel, shipped: Path, results: Path | None = None
) -> tuple[list[str], list[ResidualGenerator]]:
    """Every valid generator the fault-driven search finds on the well-conditioned var_s
    (``bank: all``), cached by model hash."""
    from fdi.model.conditioning import singular_edges, well_conditioned
    from fdi.resgen.selection import select_residual_generators

    folder = cache_dir(results if results is not None else Path("results"))
    path = folder / f"bank-all-{model.name}-{structure_hash(model)}-wc.json"
    if path.is_file():
        return load_bank_spec(path, model)
    edges = singular_edges(model)
    sel = select_residual_generators(well_conditioned(model, edges))
    folder.mkdir(parents=True, exist_ok=True)
    tmp = path.with_suffix(".tmp")
    write_bank_spec(model, sel.candidates, tmp, selection={"method": "all candidates"}, excluded_edges=edges)
    os.replace(tmp, path)
    return load_bank_spec(path, model)
