"""Shared fixtures: the textbook models with hand-derived answers."""

from __future__ import annotations

from collections.abc import Iterator
from pathlib import Path

import pytest
from hypothesis import settings

from fdi.model import StructuralModel, load_model
from fdi.resources import kernel_cache_dir

# Hypothesis's default 200 ms deadline per example makes a test's answer depend on the
# machine's load; the examples' size is bounded by the strategies instead. Derandomized: each
# test draws the same examples on every run (its seed is the test's own name), so a failure
# reproduces and a run's length does not vary with the draw (a random draw once made one
# lattice test take 9 times as long). `--hypothesis-seed` still explores afresh.
settings.register_profile("testbed", deadline=None, derandomize=True, database=None)
settings.load_profile("testbed")

ROOT = Path(__file__).resolve().parents[1]
EXAMPLES = ROOT / "fdi" / "models" / "examples"


@pytest.fixture(scope="session")
def three_tank() -> StructuralModel:
    return load_model(EXAMPLES / "three_tank.yaml")


@pytest.fixture(scope="session")
def dc_motor() -> StructuralModel:
    return load_model(EXAMPLES / "dc_motor.yaml")


@pytest.fixture(scope="session")
def pd_mass() -> StructuralModel:
    return load_model(EXAMPLES / "pd_mass.yaml")


@pytest.fixture(scope="session")
def pd_mass_fixed() -> StructuralModel:
    return load_model(EXAMPLES / "pd_mass_fixed.yaml")


def _shared_base(factory: pytest.TempPathFactory) -> Path:
    """The session's temporary folder shared by every pytest-xdist worker."""
    import os

    base = factory.getbasetemp()
    return base.parent if os.environ.get("PYTEST_XDIST_WORKER") else base


def _cache_with_kernels(root: Path, kernels: Path) -> Path:
    """A cache folder at ``root`` whose ``kernels/`` is ``kernels`` (compiled once per machine,
    checked before every load, so sharing them cannot change a result)."""
    root.mkdir(parents=True, exist_ok=True)
    link = root / "kernels"
    try:
        kernels.mkdir(parents=True, exist_ok=True)
    except OSError:  # the user's cache cannot be written (a read-only home): the session's own
        link.mkdir(exist_ok=True)
        return root
    try:
        link.symlink_to(kernels.absolute(), target_is_directory=True)
    except FileExistsError:  # another worker made it
        pass
    return root


#: The user's kernel cache, read before the session points FDI_CACHE_DIR elsewhere.
_KERNELS = kernel_cache_dir()


@pytest.fixture(scope="session", autouse=True)
def session_cache(tmp_path_factory: pytest.TempPathFactory) -> Iterator[Path]:
    """The cache folder of the whole session (``FDI_CACHE_DIR``), shared by the pytest-xdist
    workers: calibrations are cached by their content, so the tests that calibrate the same
    unit on the same flights (the shipped prop_blade scenario, most of all) fly it once, and
    no test reads or writes the user's calibrations."""
    root = _cache_with_kernels(_shared_base(tmp_path_factory) / "cache", _KERNELS)
    with pytest.MonkeyPatch.context() as mp:
        mp.setenv("FDI_CACHE_DIR", str(root))
        yield root


@pytest.fixture
def private_cache(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Path:
    """A cache folder of this test alone (for tests that damage or count cache entries)."""
    root = _cache_with_kernels(tmp_path / "private-cache", _KERNELS)
    monkeypatch.setenv("FDI_CACHE_DIR", str(root))
    return root
