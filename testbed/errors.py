"""The testbed's errors: the scenario, campaign and simulation branches of the one tree.

They subclass :class:`fdi.errors.TestbedError`, the root shared with the ``fdi`` library
(see :mod:`fdi.errors` for the whole tree), so the CLI catches every deliberate error in
one place and turns it into one line on stderr and exit code 2.
"""

from __future__ import annotations

from fdi.errors import TestbedError, did_you_mean


class ScenarioError(TestbedError, ValueError):
    """A scenario, binding file or flight log is invalid (bad input a user can fix)."""


class CampaignError(ScenarioError):
    """A campaign file, or a campaign folder, is invalid."""


class SimulationError(TestbedError, RuntimeError):
    """The truth simulation could not be set up or run."""


__all__ = ["CampaignError", "ScenarioError", "SimulationError", "TestbedError", "did_you_mean"]
