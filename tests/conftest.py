"""Shared fixtures: the textbook models with hand-derived answers."""

from __future__ import annotations

from pathlib import Path

import pytest
from hypothesis import settings

from fdi.model import StructuralModel, load_model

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


@pytest.fixture(scope="session")
def shared_results(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """A results root shared by the whole session, across pytest-xdist workers: calibrations
    are cached by their content, so the tests that calibrate the same unit on the same flights
    (the shipped prop_blade scenario, most of all) fly its calibration once, not once each."""
    import os

    base = tmp_path_factory.getbasetemp()
    root = (base.parent if os.environ.get("PYTEST_XDIST_WORKER") else base) / "shared-results"
    root.mkdir(parents=True, exist_ok=True)
    return root
