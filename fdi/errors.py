"""The project's single exception tree, rooted here and shared by ``testbed``.

Every error raised on purpose by ``fdi`` or ``testbed`` derives from :class:`TestbedError`
and also from the matching builtin, so callers may catch either.

    TestbedError                           (fdi.errors)
    ├── ModelError (ValueError)            bad model file or model content
    │   └── ExpressionError                an equation that does not parse or is not allowed
    ├── AnalysisError (ValueError)         an algorithm asked to do something it cannot
    ├── SolverError (RuntimeError)         numerical evaluation refused or failed
    ├── ScenarioError (ValueError)         (testbed.errors) bad scenario, binding or log input
    │   └── CampaignError                  (testbed.errors) bad campaign file or folder
    └── SimulationError (RuntimeError)     (testbed.errors) the truth model could not be run

``fdi`` defines the root and the library's own errors; the testbed's errors live in
:mod:`testbed.errors` and subclass the same root, so ``except TestbedError`` catches both.
"""

from __future__ import annotations

import difflib
from collections.abc import Iterable


class TestbedError(Exception):
    """Root of every deliberate error in fdi-testbed."""

    __test__ = False  # keep pytest from collecting this class


class ModelError(TestbedError, ValueError):
    """A model file or model object is malformed or inconsistent."""

    def __init__(self, message: str, *, source: str | None = None, key: str | None = None) -> None:
        self.source = source
        self.key = key
        where = ", ".join(p for p in (source, f"key '{key}'" if key else None) if p)
        super().__init__(f"{where}: {message}" if where else message)


class ExpressionError(ModelError):
    """An equation's text cannot be parsed, or uses a construct outside the whitelist."""


class AnalysisError(TestbedError, ValueError):
    """A structural algorithm was given input it cannot handle."""


class BudgetError(AnalysisError):
    """A search reached its stated budget (steps or seconds) before it finished; what it found
    so far is reported with it."""


class SolverError(TestbedError, RuntimeError):
    """A numerical residual generator cannot be built or evaluated."""


def did_you_mean(word: str, candidates: Iterable[str]) -> str:
    """Return a " (did you mean 'x'?)" suffix for the closest candidate, or ''.

    Examples
    --------
    >>> did_you_mean("nroth", ["north", "east"])
    " (did you mean 'north'?)"
    """
    close = difflib.get_close_matches(word, list(candidates), n=1, cutoff=0.6)
    return f" (did you mean '{close[0]}'?)" if close else ""
