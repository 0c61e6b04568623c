"""The FDI side of a worker process, built once and reused by every run it executes.

A :class:`~fdi.numeric.ResidualBank` holds ctypes handles (it cannot be pickled) and a
JSBSim ``FGFDMExec`` cannot be pickled either, so nothing of the kind travels to a worker:
each worker process (of the local pool or of a Dask cluster) builds the base scenario's FDI
setup on its first task (:func:`worker_setup`) and keeps it for the campaign. Each FDI unit
is the base unit with its drawn parameters (:meth:`testbed.run.unit.FdiUnit.drawn`: the
compiled kernel takes parameters at run time, so nothing is rebuilt), and a worker keeps the
units it has met.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from testbed.config import Scenario
from testbed.config.campaign import Campaign
from testbed.run.isolate.isolation import Hypothesis, hypotheses
from testbed.run.unit import FdiUnit, scenario_unit


@dataclass
class WorkerSetup:
    """One campaign's FDI side in one process."""

    key: str
    fdi: FdiUnit
    hypotheses: tuple[Hypothesis, ...]
    units: dict[tuple[int, float], FdiUnit] = field(default_factory=dict)

    def fdi_for(self, scenario: Scenario, parameter_seed: int) -> FdiUnit:
        """An FDI unit: the base bank's generators with the unit's perturbed parameters
        (drawn from ``parameter_seed`` within ``scenario.fdi.parameter_error``)."""
        k = (parameter_seed, scenario.fdi.parameter_error)
        if k not in self.units:
            self.units[k] = self.fdi.drawn(scenario.fdi.parameter_error, parameter_seed)
        return self.units[k]


_SETUP: list[WorkerSetup] = []  # this process's setup (at most one campaign at a time)


def worker_setup(campaign: Campaign) -> WorkerSetup:
    """This process's :class:`WorkerSetup` for ``campaign``, built on first use."""
    key = campaign.fingerprint()
    if _SETUP and _SETUP[0].key == key:
        return _SETUP[0]
    fdi = scenario_unit(campaign.base, seed=0)
    setup = WorkerSetup(key=key, fdi=fdi, hypotheses=hypotheses(fdi.model, fdi.declared))
    _SETUP[:] = [setup]
    return setup
