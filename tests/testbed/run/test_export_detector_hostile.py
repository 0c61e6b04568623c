"""The exported detector (``testbed codegen --scenario``) under hostile input (issue 17, finding 1).

No residual name enters its C text; numbers that are not finite (a degenerate residual's
calibration) are written as C99 ``NAN``/``INFINITY``; the base name is a whitelisted C
identifier. Whatever is passed, the C compiles under ``-Werror`` and defines exactly the
documented symbols, or the export refuses with a ScenarioError.
"""

from __future__ import annotations

import math
import shutil
import subprocess
from pathlib import Path

import pytest
from hypothesis import HealthCheck, example, given, settings

from fdi.testing.cdriver import compiler
from testbed.config import Cusum, Persistence, ThresholdPolicy
from testbed.errors import ScenarioError
from testbed.run.calibrate.bands import ResidualCalibration
from testbed.run.calibrate.calibration import Calibration
from testbed.run.export import API_SYMBOLS, export_detector
from tests.strategies import hostile_names

pytestmark = pytest.mark.skipif(compiler() is None or shutil.which("nm") is None, reason="no cc/nm")
FLAGS = ["-std=c99", "-Wall", "-Wextra", "-pedantic", "-Werror"]


def _calibration(names: tuple[str, ...], mean: float = 0.1) -> Calibration:
    res = {
        n: ResidualCalibration(n, mean, 0.5, 3.0, 4.5 if k else math.inf, 5.0, 100)
        for k, n in enumerate(names)
    }
    return Calibration("k", 0.99, (1,), res, {}, 0.0)


def _compile(tmp: Path, source: Path) -> set[str]:
    obj = tmp / "det.o"
    proc = subprocess.run(
        [compiler(), *FLAGS, "-c", "-o", str(obj), str(source)], capture_output=True, text=True
    )
    assert proc.returncode == 0, proc.stderr[-3000:]
    nm = subprocess.run(["nm", "-g", "--defined-only", str(obj)], capture_output=True, text=True, check=True)
    return {ln.split()[-1] for ln in nm.stdout.splitlines() if ln.strip()}


@settings(
    max_examples=15,
    deadline=None,
    derandomize=True,
    suppress_health_check=[HealthCheck.function_scoped_fixture],
)
@given(hostile=hostile_names(max_long=1200))
@example(hostile="dc */ int evil; /* motor")
@example(hostile="x\n#error injected")
def test_hostile_residual_names_never_reach_the_detector_c(tmp_path_factory, hostile: str) -> None:
    tmp = tmp_path_factory.mktemp("det")
    names = (f"{hostile}0", f"1{hostile}")
    policy = ThresholdPolicy(filter=Cusum(drift=1.0, h=0.25), lowpass=1.0)
    out = export_detector(names, frozenset(names[:1]), _calibration(names), policy, 50.0, tmp)
    plain = export_detector(
        ("a", "b"), frozenset({"a"}), _calibration(("a", "b")), policy, 50.0, tmp / "plain"
    )
    for got, want in ((out.source, plain.source), (out.header, plain.header)):
        assert got.read_text(encoding="utf-8") == want.read_text(encoding="utf-8")  # names never enter
    assert _compile(tmp, out.source) == API_SYMBOLS


@settings(
    max_examples=40,
    deadline=None,
    derandomize=True,
    suppress_health_check=[HealthCheck.function_scoped_fixture],
)
@given(name=hostile_names(max_long=300))
@example(name="residual_detector\n")
@example(name="_math")
def test_export_name_is_a_plain_identifier_or_refused(tmp_path_factory, name: str) -> None:
    tmp = tmp_path_factory.mktemp("name")
    cal = _calibration(("r1",))
    try:
        out = export_detector(("r1",), frozenset(), cal, ThresholdPolicy(), 50.0, tmp, name=name)
    except ScenarioError as exc:
        assert "not a C identifier" in str(exc)
        assert list(tmp.iterdir()) == []  # nothing written
        return
    assert name.isascii() and name.isidentifier() and not name.startswith("_") and len(name) <= 64
    assert _compile(tmp, out.source) == API_SYMBOLS


def test_degenerate_calibration_compiles(tmp_path) -> None:
    """A NaN mean (a residual without spread) was written as ``nan``, which is not C."""
    out = export_detector(
        ("r1", "r2"),
        frozenset(),
        _calibration(("r1", "r2"), mean=math.nan),
        ThresholdPolicy(),
        50.0,
        tmp_path,
    )
    assert "NAN" in out.source.read_text(encoding="utf-8")
    assert _compile(tmp_path, out.source) == API_SYMBOLS


def test_non_finite_policy_numbers_are_refused(tmp_path) -> None:
    with pytest.raises(ScenarioError, match="log rate"):
        export_detector(("r1",), frozenset(), _calibration(("r1",)), ThresholdPolicy(), math.inf, tmp_path)
    with pytest.raises(ScenarioError, match="log rate"):
        export_detector(("r1",), frozenset(), _calibration(("r1",)), ThresholdPolicy(), 0.0, tmp_path)


def test_persistence_filter_exports(tmp_path) -> None:
    policy = ThresholdPolicy(filter=Persistence(k=3, n=5))
    out = export_detector(("r1",), frozenset(), _calibration(("r1",)), policy, 50.0, tmp_path)
    text = out.source.read_text(encoding="utf-8")
    assert "#define K 3" in text and "#define N 5" in text
    assert _compile(tmp_path, out.source) == API_SYMBOLS
