"""The compiled MSO core against the Python reference search: same sets, same order."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from fdi.model.structural import StructuralModel
from fdi.mso import _python_count, count_msos, count_mtes, mso_sets, mtes_sets, native
from fdi.mso.engine import PSOEngine
from fdi.mso.mtes import CircuitSearch
from fdi.testing.synthetic import chain_model, random_dynamic_model

pytestmark = pytest.mark.skipif(not native.available(), reason="no C compiler: " + native.status())


@st.composite
def models(draw) -> StructuralModel:
    ne = draw(st.integers(6, 15))
    nv = draw(st.integers(3, ne - 2))
    states = draw(st.integers(0, 3))
    density = draw(st.floats(0.1, 0.35))
    n_faults = draw(st.integers(1, ne))
    seed = draw(st.integers(0, 10**6))
    return random_dynamic_model(ne, nv, min(states, nv), density=density, n_faults=n_faults, seed=seed)


@settings(max_examples=30, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(models())
def test_same_msos_and_mtes_in_the_same_order(m) -> None:
    assert list(mso_sets(m, core="native")) == list(mso_sets(m, core="python"))
    assert list(mtes_sets(m, core="native")) == list(mtes_sets(m, core="python"))


@pytest.mark.parametrize("seed", range(4))
def test_wide_structures_use_multiword_bitsets(seed) -> None:
    # 70 to 260 lumped rows: the 2-, 3-, 4-word and generic builds of the core
    n = (80, 140, 200, 300)[seed]
    m = random_dynamic_model(n, int(n * 0.8), 4, density=3.0 / n, n_faults=n // 3, seed=seed)
    plus, _ = PSOEngine(m).plus(range(m.n_equations))
    faults = frozenset(i for i, e in enumerate(m.equations) if e.faults)
    for rows in (frozenset(range(m.n_equations)), faults):
        search = CircuitSearch(m.eq_vars, plus, rows)
        assert native.NativeSearch(search).count(1500) == _python_count(search, 1500)
    first = list(zip(range(100), mtes_sets(m, core="native")))
    assert first == list(zip(range(100), mtes_sets(m, core="python")))


def test_chain_counts_and_mtes_count() -> None:
    for r in (6, 12, 20):
        assert count_msos(chain_model(130, r)).count == (r + 1) * r // 2
    m = random_dynamic_model(26, 19, 3, density=0.13, seed=3)
    assert count_mtes(m).count == 1613  # FDT's MTES() count (tests/fdi/test_mtes.py)


def test_without_a_compiler_the_python_search_is_used() -> None:
    code = (
        "from fdi.mso import native, mso_sets, core_status\n"
        "from fdi.testing.synthetic import chain_model\n"
        "print(native.available(), len(list(mso_sets(chain_model(40, 5)))), core_status())\n"
    )
    env = {**os.environ, "FDI_NO_CC": "1"}
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env, check=True)
    assert out.stdout.startswith("False 15 FDI_NO_CC is set: the Python reference search is used")


DC_MOTOR = Path(__file__).resolve().parents[2] / "fdi" / "models" / "examples" / "dc_motor.yaml"
ANALYZE = [sys.executable, "-m", "testbed.cli", "analyze", str(DC_MOTOR), "--json"]
TIMED = ("timings_s", "mso_count_seconds", "mtes_count_seconds")


def _answer(stdout: str) -> dict:
    return {k: v for k, v in json.loads(stdout).items() if k not in TIMED}


def _analyze(kernels: Path) -> subprocess.CompletedProcess[str]:
    """``testbed analyze`` in a fresh process whose cache folder holds ``kernels``."""
    env = {**os.environ, "FDI_CACHE_DIR": str(kernels.parent)}
    return subprocess.run(ANALYZE, env=env, capture_output=True, text=True, timeout=300)


@pytest.fixture(scope="module")
def compiled(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, dict]:
    """A kernel cache holding a freshly compiled MSO core, and the analysis it gave."""
    cache = tmp_path_factory.mktemp("cache") / "kernels"
    first = _analyze(cache)
    assert first.returncode == 0, first.stderr
    return cache, _answer(first.stdout)


@pytest.mark.parametrize("damage", ["truncated", "altered", "no record"])
def test_a_damaged_core_in_the_cache_is_rebuilt_not_loaded(compiled, tmp_path, damage: str) -> None:
    """Regression (issue 28): a truncated ``mso_core_*.so`` ended every later call with SIGBUS."""
    import shutil

    cache = tmp_path / "cache" / "kernels"
    shutil.copytree(compiled[0], cache)
    (so,) = cache.glob("mso_core_*.so")
    data = so.read_bytes()
    if damage == "truncated":
        so.write_bytes(data[:4096])
    elif damage == "altered":
        so.write_bytes(data[:-16] + bytes(16))
    else:
        so.with_name(so.name + ".json").unlink()
    again = _analyze(cache)
    assert again.returncode == 0, again.stderr  # not -7 (SIGBUS), not a traceback
    assert "MSO core cache" in again.stderr and "rebuilding" in again.stderr
    assert so.read_bytes() == data  # the same core, compiled again
    assert _answer(again.stdout) == compiled[1]  # and the same answer
