"""The compiled-kernel cache is checked, never trusted (issue 17, findings 3 and 11b).

Each case runs a small bank in a fresh process against a copy of a warm cache, so a kernel
that would crash the process (SIGBUS on a truncated ``.so``) fails the test instead of the run.
"""

from __future__ import annotations

import hashlib
import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from fdi.model import native_model_from_text
from fdi.numeric import ResidualBank
from fdi.numeric.cback import compiler
from fdi.resgen import residual_generator

pytestmark = pytest.mark.skipif(compiler() is None, reason="no C compiler")

MODEL = """
variables: {unknown: [x], measured: [y1, y2], parameter: [k]}
parameters: {values: {k: 2.0}}
derivatives: {dx: x}
equations: [{id: e1, eq: "dx = -k*x + y1"}, {id: e2, eq: "y2 = x"}]
"""
SCRIPT = """
import json, sys
from tests.fdi.numeric.test_kernel_cache import evaluate
print(json.dumps(evaluate(sys.argv[1])))
"""
ROOT = Path(__file__).resolve().parents[3]


def evaluate(backend: str) -> dict:
    """Build the small bank and run it: its backend and residual (also run in subprocesses)."""
    m = native_model_from_text(MODEL)
    bank = ResidualBank(m, [residual_generator(m, ["e1", "e2", "d_x"], "e2")], backend=backend)
    t = np.linspace(0.0, 1.0, 20)
    res = bank.run(t, {k: np.sin((i + 1) * t) for i, k in enumerate(bank.inputs)})
    return {"backend": bank.backend, "r": res.residuals[bank.names[0]].tolist()}


def _run(cache: Path, *, backend: str = "auto"):
    """In a fresh process: a kernel that crashes it fails the test, not the test run."""
    env = {k: v for k, v in os.environ.items() if k != "FDI_NO_CC"}
    env["FDI_CACHE_DIR"] = str(cache.parent)  # cache is its kernels/ folder
    proc = subprocess.run(
        [sys.executable, "-c", SCRIPT, backend],
        capture_output=True,
        text=True,
        env=env,
        timeout=300,
        cwd=ROOT,
    )
    out = json.loads(proc.stdout) if proc.returncode == 0 else None
    return proc, out


def _here(cache: Path, monkeypatch, capsys, *, backend: str = "auto", no_compiler: bool = False):
    """In this process (for caches whose kernel file is intact or absent)."""
    monkeypatch.setenv("FDI_CACHE_DIR", str(cache.parent))
    monkeypatch.delenv("FDI_NO_CC", raising=False)
    if no_compiler:
        monkeypatch.setenv("PATH", str(cache / "no-such-bin"))
    out = evaluate(backend)
    return out, capsys.readouterr().err


@pytest.fixture(scope="module")
def warm(tmp_path_factory) -> tuple[Path, list[float]]:
    cache = tmp_path_factory.mktemp("warm") / "kernels"
    proc, out = _run(cache)
    assert proc.returncode == 0 and out["backend"] == "c", proc.stderr
    assert proc.stderr == ""
    return cache, out["r"]


@pytest.fixture
def cache(warm, tmp_path) -> Path:
    d = tmp_path / "cache" / "kernels"
    shutil.copytree(warm[0], d)
    return d


def _manifest(cache: Path) -> tuple[Path, dict]:
    (path,) = [p for p in cache.glob("bank_*.json") if not p.name.endswith(".so.json")]
    return path, json.loads(path.read_text())


def _kernel(cache: Path) -> Path:
    (so,) = cache.glob("bank_*.so")
    return so


def _checks_again(cache: Path) -> None:
    _, manifest = _manifest(cache)
    data = (cache / manifest["so"]).read_bytes()
    assert len(data) == manifest["size"] and hashlib.sha256(data).hexdigest() == manifest["sha256"]


def _rebuilt_in_a_fresh_process(cache: Path, warm) -> str:
    proc, out = _run(cache)
    assert proc.returncode == 0, f"exit {proc.returncode}: {proc.stderr[-2000:]}"
    assert out == {"backend": "c", "r": warm[1]}
    _checks_again(cache)
    return proc.stderr


def test_truncated_kernel_is_rebuilt_not_loaded(cache, warm) -> None:
    so = _kernel(cache)
    so.write_bytes(so.read_bytes()[: so.stat().st_size // 2])
    note = _rebuilt_in_a_fresh_process(cache, warm)
    assert "were recorded; rebuilding" in note and note.count("\n") == 1


def test_altered_kernel_of_the_same_size_is_rebuilt(cache, warm) -> None:
    so = _kernel(cache)
    data = bytearray(so.read_bytes())
    for i in range(len(data) // 2, len(data) // 2 + 64):
        data[i] ^= 0xFF
    so.write_bytes(bytes(data))
    assert "does not match its recorded SHA-256" in _rebuilt_in_a_fresh_process(cache, warm)


def test_missing_kernel_is_rebuilt_with_a_note(cache, warm, monkeypatch, capsys) -> None:
    _kernel(cache).unlink()
    out, note = _here(cache, monkeypatch, capsys)
    assert out == {"backend": "c", "r": warm[1]} and "is missing; rebuilding" in note
    _checks_again(cache)


@pytest.mark.parametrize(
    "corrupt",
    [
        lambda text: text[: len(text) // 2],
        lambda text: "{}",
        lambda text: "[]",
        lambda text: "\x00\xff garbage",
        lambda text: text.replace('"ngen": 1', '"ngen": 7'),
        lambda text: text.replace('"so": "bank_', '"so": "../bank_'),
    ],
    ids=["truncated", "empty-object", "list", "garbage", "edited-field", "path-escape"],
)
def test_corrupt_manifest_is_rebuilt_with_a_note(cache, warm, monkeypatch, capsys, corrupt) -> None:
    path, _ = _manifest(cache)
    path.write_text(corrupt(path.read_text()), encoding="utf-8")
    out, note = _here(cache, monkeypatch, capsys)
    assert out == {"backend": "c", "r": warm[1]}
    assert (
        note.startswith("fdi: kernel cache entry")
        and note.endswith("; rebuilding\n")
        and note.count("\n") == 1
    )
    _checks_again(cache)
    assert _here(cache, monkeypatch, capsys)[1] == ""  # and is trusted again


def test_manifest_names_its_kernel_relative_to_the_cache(warm, tmp_path, monkeypatch, capsys) -> None:
    _, manifest = _manifest(warm[0])
    assert "/" not in manifest["so"] and len(manifest["sha256"]) == 64
    moved = tmp_path / "elsewhere" / "kernels"
    shutil.copytree(warm[0], moved)
    assert _here(moved, monkeypatch, capsys, no_compiler=True) == ({"backend": "c", "r": warm[1]}, "")


@pytest.mark.parametrize("backend", ["auto", "c"])
def test_cached_kernel_is_used_without_a_compiler(cache, warm, monkeypatch, capsys, backend) -> None:
    assert _here(cache, monkeypatch, capsys, backend=backend, no_compiler=True) == (
        {"backend": "c", "r": warm[1]},
        "",
    )


def test_bad_cache_without_a_compiler_falls_back_to_python(cache, warm, monkeypatch, capsys) -> None:
    _kernel(cache).unlink()
    out, note = _here(cache, monkeypatch, capsys, no_compiler=True)
    assert out["backend"] == "python"
    assert max(abs(a - b) for a, b in zip(out["r"], warm[1], strict=True)) < 1e-9
    assert note.endswith("is missing; no C compiler on PATH to rebuild it, using the Python backend\n")


def test_fdi_no_cc_still_forces_python(cache, monkeypatch, capsys) -> None:
    monkeypatch.setenv("FDI_NO_CC", "1")
    monkeypatch.setenv("FDI_CACHE_DIR", str(cache.parent))
    assert evaluate("auto")["backend"] == "python"
