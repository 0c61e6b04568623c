"""Data shipped inside the installed packages, found with :mod:`importlib.resources`.

The packaged models live in ``fdi/models/`` (each with its ``.bank.json`` and
``.binding.yaml``, and ``examples/``). They are located through the import system, never
through a path computed from the source layout, so an installed wheel, an editable install
and a source checkout all find the same files.

>>> (models_dir() / "fixed_wing_uav.yaml").is_file()
True
>>> "fixed_wing_uav" in packaged_models()
True
"""

from __future__ import annotations

import re
from importlib import resources
from pathlib import Path

from .errors import ModelError, TestbedError, did_you_mean

#: Top-level packages whose data a model file may name (``parameters: {resource: ...}``):
#: naming any other package would import it, and a data file runs no code.
TRUSTED_PACKAGES: tuple[str, ...] = ("fdi", "testbed")
_DOTTED = re.compile(r"[A-Za-z_][A-Za-z0-9_]*(\.[A-Za-z_][A-Za-z0-9_]*)*")


def package_dir(package: str, *parts: str) -> Path:
    """The folder ``parts`` inside an installed ``package``, as a file-system path.

    Raises
    ------
    TestbedError
        If the package is installed as a zip archive (its data has no folder).
    """
    root = resources.files(package)
    for part in parts:
        root = root / part
    if not isinstance(root, Path):  # a zipped install: the data cannot be handed to JSBSim or a C compiler
        raise TestbedError(f"{package} is installed as an archive; install it into a folder (pip install)")
    return root


def models_dir() -> Path:
    """The folder of the packaged FDI models (``fdi/models``)."""
    return package_dir("fdi", "models")


def packaged_models() -> list[str]:
    """Names of the packaged FDI models (``fixed_wing_uav``, ...)."""
    return sorted(p.stem for p in models_dir().glob("*.yaml") if not p.name.endswith(".binding.yaml"))


def is_bare_name(value: str) -> bool:
    """``True`` for ``fixed_wing_uav``, ``False`` for ``models/x.yaml`` or ``x.yaml``."""
    return "/" not in value and "\\" not in value and "." not in value


def model_path(value: str | Path) -> Path:
    """``fixed_wing_uav`` -> the packaged model file; anything else is a path, returned as is.

    A bare name that is also an existing file in the working directory is that file.

    Raises
    ------
    ModelError
        For a bare name that names no packaged model (with a did-you-mean hint).
    """
    return packaged_file(value, ".yaml", "model")


def packaged_file(value: str | Path, suffix: str, what: str) -> Path:
    """``<name>`` -> ``<name><suffix>`` among the packaged models' files when ``value`` is a
    bare name that is not a file here; anything else is a path, returned as is.

    Raises
    ------
    ModelError
        For a bare name that names no packaged ``what`` (with a did-you-mean hint).
    """
    text = str(value)
    if not is_bare_name(text) or Path(text).is_file():
        return Path(value)
    path = models_dir() / f"{text}{suffix}"
    if not path.is_file():
        known = packaged_models()
        raise ModelError(
            f"no packaged {what} '{text}'{did_you_mean(text, known)} (packaged models: {', '.join(known)}; "
            "or give a file path)"
        )
    return path


def resource_path(reference: str) -> Path:
    """The file a ``package/relative/path`` reference names inside an installed package.

    Only the :data:`TRUSTED_PACKAGES` (and their sub-packages) can be named.

    >>> resource_path("testbed.data.aircraft/skywalker2013/parameters.yaml").name
    'parameters.yaml'

    Raises
    ------
    ModelError
        If the reference is malformed, names another package, or the file does not exist.
    """
    package, _, rel = reference.partition("/")
    if not _DOTTED.fullmatch(package) or not rel or ".." in Path(rel).parts:
        raise ModelError(f"expected 'package/relative/path', got {reference!r}")
    if package.split(".")[0] not in TRUSTED_PACKAGES:
        raise ModelError(
            f"{reference!r}: only data of the packages {', '.join(TRUSTED_PACKAGES)} can be named"
        )
    try:
        path = package_dir(package) / rel
    except ModuleNotFoundError:
        raise ModelError(f"{reference!r}: package '{package}' is not installed") from None
    if not path.is_file():
        raise ModelError(f"{reference!r}: no such file ({path})")
    return path


# --------------------------------------------------------------------------- checked caches


def cache_root() -> Path:
    """The one folder of the project's caches: ``$FDI_CACHE_DIR``, else
    ``$XDG_CACHE_HOME/fdi-testbed``, else ``~/.cache/fdi-testbed``.

    It holds ``kernels/`` (compiled C kernels and the MSO core), ``calibrations/`` (the
    calibrations of runs and replays) and ``banks/`` (the ``bank: all`` generator sets). Every
    entry is checked before it is used, so the folder can be deleted at any time.
    """
    import os

    root = os.environ.get("FDI_CACHE_DIR")
    if root:
        return Path(root).absolute()  # a relative one is taken from where the process started
    xdg = os.environ.get("XDG_CACHE_HOME")
    base = Path(xdg) if xdg and Path(xdg).is_absolute() else Path.home() / ".cache"
    return base / "fdi-testbed"


def kernel_cache_dir() -> Path:
    """Where compiled kernels are cached: ``kernels/`` under :func:`cache_root`."""
    return cache_root() / "kernels"


def file_digest(path: Path) -> tuple[int, str]:
    """(size in bytes, SHA-256) of a file."""
    import hashlib

    data = Path(path).read_bytes()
    return len(data), hashlib.sha256(data).hexdigest()


def record_file(path: Path) -> None:
    """Write ``<path>.json``: the size and SHA-256 a cached binary must still have to be loaded."""
    import json
    import os

    size, sha = file_digest(path)
    rec = Path(f"{path}.json")
    tmp = rec.with_name(f".{rec.name}.tmp{os.getpid()}")
    tmp.write_text(json.dumps({"size": size, "sha256": sha}), encoding="utf-8")
    os.replace(tmp, rec)


def check_recorded(path: Path) -> str | None:
    """Why the cached binary ``path`` must not be loaded (missing, no record, truncated or
    altered since :func:`record_file`), or None when it matches its record. Loading a damaged
    shared object can end the process with SIGBUS, so it is checked before ``dlopen``."""
    import json

    p = Path(path)
    if not p.is_file():
        return f"{p.name} is missing"
    try:
        rec = json.loads(Path(f"{p}.json").read_text(encoding="utf-8"))
        size, sha = int(rec["size"]), str(rec["sha256"])
    except (OSError, ValueError, KeyError, TypeError):
        return f"{p.name} has no readable record of its size and SHA-256"
    got = file_digest(p)
    if got[0] != size:
        return f"{p.name} has {got[0]} bytes, {size} were recorded"
    if got[1] != sha:
        return f"{p.name} does not match its recorded SHA-256"
    return None
