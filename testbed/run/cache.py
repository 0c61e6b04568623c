"""On-disk caches in the one cache folder (:func:`fdi.resources.cache_root`): calibrations in
``calibrations/``, the ``all`` bank in ``banks/`` (compiled kernels are in ``kernels/``).
Nothing is cached in the working directory or in a results folder.

A calibration is keyed by everything it depends on: the scenario minus its faults, name and
description (the root seed included), the model's structure hash, the bank, and the code
version (a digest of every Python source of both packages and the aircraft data: the cache
folder is shared by every checkout and installed copy). The entry's
file is named by that key alone (``calibration-<key>.json``), so renaming a scenario reuses
its calibration.

Entries are checked, never trusted. They are JSON written atomically (temporary file, then
rename), so a crashed run never leaves a half-written entry, and each holds the SHA-256 of
its own content (:func:`write_checked_json`). An entry that does not parse, is not what its
key says or fails its checksum is rebuilt, with a one-line note on stderr
(:func:`read_checked_json` says why it is unusable).
"""

from __future__ import annotations

import functools
import hashlib
import json
import os
import sys
import tempfile
from pathlib import Path
from typing import Any

from fdi.model import StructuralModel
from fdi.resgen import ResidualGenerator
from fdi.resgen.bankspec import load_bank_spec, structure_hash, write_bank_spec

#: Sources whose change invalidates every calibration: (installed package, glob inside it).
#: Every Python file of both packages (the cache folder is shared by every checkout and
#: installed copy of a user, so a whitelist that misses one file would serve one version's
#: thresholds to another), and the aircraft data.
CODE_GLOBS = (
    ("testbed", "**/*.py"),
    ("fdi", "**/*.py"),
    ("fdi", "mso/*.c"),
    ("testbed.data.aircraft", "**/*.xml"),
    ("testbed.data.aircraft", "**/*.yaml"),
)


@functools.cache
def code_version() -> str:
    """Digest of the source files a calibration depends on (read once per process: every
    calibration key and ``bank: all`` entry asks for it)."""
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


def cache_dir() -> Path:
    """The calibrations' folder: ``calibrations/`` under :func:`fdi.resources.cache_root`."""
    from fdi.resources import cache_root

    return cache_root() / "calibrations"


def banks_dir() -> Path:
    """The ``bank: all`` generator sets: ``banks/`` under :func:`fdi.resources.cache_root`."""
    from fdi.resources import cache_root

    return cache_root() / "banks"


def read_json(path: Path) -> Any | None:
    """The JSON content of ``path``; None when it is missing or does not parse (not UTF-8,
    truncated, not JSON)."""
    try:
        return json.loads(path.read_text(encoding="utf-8"))
    except (FileNotFoundError, IsADirectoryError, ValueError):  # JSONDecodeError, UnicodeDecodeError
        return None


class Unusable(Exception):
    """A cache entry or stored file that cannot be used (the message says why)."""


def json_digest(data: Any) -> str:
    """SHA-256 of the canonical JSON form of ``data`` (sorted keys, no spaces; infinities
    and NaN as Python's ``json`` writes and reads them)."""
    text = json.dumps(data, sort_keys=True, separators=(",", ":"))
    return hashlib.sha256(text.encode()).hexdigest()


def write_checked_json(path: Path, content: dict[str, Any]) -> None:
    """Write ``content`` plus a ``sha256`` of it, atomically (see :func:`read_checked_json`)."""
    write_json_atomic(path, {**content, "sha256": json_digest(content)})


def read_checked_json(path: Path, *, required: bool = True) -> dict[str, Any] | None:
    """The content written by :func:`write_checked_json` (without its ``sha256``).

    Returns None when ``path`` does not exist. A file without a checksum is accepted when
    ``required`` is false (written by an earlier version; the caller validates it).

    Raises
    ------
    Unusable
        The file cannot be read, is not UTF-8 JSON, is not an object, or fails its checksum.
    """
    try:
        raw = path.read_bytes()
    except FileNotFoundError:
        return None
    except OSError as exc:
        raise Unusable(f"cannot be read ({exc.strerror or exc})") from None
    try:
        data = json.loads(raw.decode("utf-8"))
    except UnicodeDecodeError:
        raise Unusable("is not UTF-8 text") from None
    except ValueError as exc:
        raise Unusable(f"is not valid JSON ({exc}; {len(raw)} bytes: truncated?)") from None
    if not isinstance(data, dict):
        raise Unusable(f"holds a JSON {type(data).__name__}, not an object")
    digest = data.pop("sha256", None)
    if digest is None:
        if required:
            raise Unusable("has no checksum")
        return data
    if not isinstance(digest, str) or json_digest(data) != digest:
        raise Unusable("fails its checksum (altered or damaged)")
    return data


def note(message: str) -> None:
    """A one-line note on stderr (a cache entry or stored file set aside, rebuilt or redone)."""
    print(f"testbed: {message}", file=sys.stderr, flush=True)


def set_aside(path: Path, suffix: str = ".corrupt") -> Path:
    """Rename ``path`` to ``<path><suffix>`` (or ``<path><suffix>-2``, ...) and return the new
    name: the file is kept for inspection but no longer read."""
    for k in range(1, 10_000):
        target = path.with_name(path.name + suffix + ("" if k == 1 else f"-{k}"))
        if not target.exists():
            os.replace(path, target)
            return target
    raise OSError(f"{path}: too many set-aside copies")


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


def all_generators(model: StructuralModel) -> tuple[list[str], list[ResidualGenerator]]:
    """Every valid generator the fault-driven search finds on the well-conditioned var_s
    (``bank: all``), cached by model hash; a damaged cache entry is rebuilt."""
    from fdi.errors import ModelError
    from fdi.model.conditioning import singular_edges, well_conditioned
    from fdi.resgen.selection import select_residual_generators

    folder = banks_dir()
    path = folder / f"bank-all-{model.name}-{structure_hash(model)}-{code_version()}-wc.json"
    if path.is_file():
        try:
            return load_bank_spec(path, model)
        except (ModelError, ValueError) as exc:  # ValueError: not UTF-8
            note(f"bank cache entry {path} is unusable ({exc}); rebuilding")
    edges = singular_edges(model)
    sel = select_residual_generators(well_conditioned(model, edges))
    try:
        folder.mkdir(parents=True, exist_ok=True)
        fd, tmp = tempfile.mkstemp(dir=folder, prefix=f".{path.name}.", suffix=".tmp")
    except OSError as exc:  # the cache is an optimisation: say so and carry on
        note(
            f"cannot write the bank cache in {folder} ({exc.strerror or exc}); it is searched again next time"
        )
        tmp_dir = Path(tempfile.mkdtemp())
        try:
            spec = tmp_dir / path.name
            write_bank_spec(
                model, sel.candidates, spec, selection={"method": "all candidates"}, excluded_edges=edges
            )
            return load_bank_spec(spec, model)
        finally:
            import shutil

            shutil.rmtree(tmp_dir, ignore_errors=True)
    os.close(fd)
    try:
        write_bank_spec(
            model, sel.candidates, Path(tmp), selection={"method": "all candidates"}, excluded_edges=edges
        )
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise
    return load_bank_spec(path, model)


#: Characters a name keeps when it becomes a file or folder name (everything else: ``_``).
_SAFE = frozenset("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789._-+")


def safe_name(name: str, *, limit: int = 120) -> str:
    """``name`` as one safe path component: no separator, no ``..``, no leading dot, no
    control or shell characters, at most ``limit`` characters (a log's stem, a scenario's or
    flight's name that becomes a folder under ``--out``).

    Examples
    --------
    >>> safe_name("../../etc/passwd"), safe_name("flight 1: ok"), safe_name(".hidden")
    ('etc_passwd', 'flight_1__ok', 'hidden')
    """
    out = "".join(c if c in _SAFE else "_" for c in str(name))
    while ".." in out:
        out = out.replace("..", "_")
    return out.strip("._-")[:limit] or "unnamed"


def point_latest(parent: Path, final: Path) -> None:
    """Point ``parent/latest`` at the result folder ``final`` (a sibling), atomically; a
    filesystem without symbolic links keeps no ``latest``. A ``latest`` that is not our own
    link (a user's file or folder) is left alone."""
    latest = parent / "latest"
    if (latest.exists() and not latest.is_symlink()) or (latest.is_symlink() and "/" in os.readlink(latest)):
        return
    try:
        link = parent / f".latest.{os.getpid()}"
        link.unlink(missing_ok=True)
        link.symlink_to(final.name)
        os.replace(link, latest)
    except OSError:
        pass
