"""Shared fixtures: the textbook models with hand-derived answers."""

from __future__ import annotations

from pathlib import Path

import pytest
from hypothesis import settings

from fdi.model import StructuralModel, load_model

# Hypothesis's default 200 ms deadline per example makes a test's answer depend on the
# machine's load; the examples' size is bounded by the strategies instead.
settings.register_profile("testbed", deadline=None)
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
