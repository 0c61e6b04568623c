"""Fixtures of the testbed tests: a guard against set-up work before the input checks."""

from __future__ import annotations

import pytest


class SetupStarted(AssertionError):
    """Raised by :func:`no_setup` when a JSBSim model or a residual bank is built."""


@pytest.fixture
def no_setup(monkeypatch: pytest.MonkeyPatch) -> None:
    """Fail the test if a JSBSim truth model or a residual bank (C kernel) is built.

    The expensive set-up of a run starts with one of these; a bad input must be refused
    before either exists.
    """
    from fdi.numeric import ResidualBank
    from testbed.truth.model import TruthModel

    def refuse(what: str):
        def init(self, *args, **kwargs):
            raise SetupStarted(f"{what} built before the input was refused")

        return init

    monkeypatch.setattr(TruthModel, "__init__", refuse("a JSBSim truth model"))
    monkeypatch.setattr(ResidualBank, "__init__", refuse("a residual bank"))
