"""The signal binding of one run: a model's binding file plus the scenario's overrides.

The model's binding file (:mod:`testbed.config.binding`) declares which flight-log channel
feeds each known variable; a scenario may override entries (``fdi.binding``), e.g. to feed
a model variable from a noise-free truth channel. :func:`bind` checks the result against
the model and the log at load time: an override of a variable the model does not know, or
of a channel the log does not have, is an error naming both sides; with the aircraft's
parameter file, every model parameter must have a value there.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from fdi.errors import did_you_mean
from testbed.errors import ScenarioError
from testbed.truth.channels import LOG_CHANNELS

if TYPE_CHECKING:  # pragma: no cover
    from fdi.model import StructuralModel
    from testbed.config import ModelBinding
    from testbed.truth import FlightLog


@dataclass(frozen=True)
class Binding:
    """The checked binding of one model: (known variable, log channel) pairs."""

    model: str
    signals: tuple[tuple[str, str], ...]

    @property
    def mapping(self) -> dict[str, str]:
        return dict(self.signals)

    def signals_from(self, log: FlightLog, names: Iterable[str] | None = None) -> dict[str, np.ndarray]:
        """The model's known signals (or only ``names``) read from a flight log."""
        m = self.mapping
        wanted = m if names is None else names
        out = {}
        for var in wanted:
            if var not in m:
                raise ScenarioError(f"model '{self.model}': '{var}' is not a bound known variable")
            out[var] = np.asarray(log[m[var]], dtype=float)
        return out


def bind(
    model: StructuralModel,
    declared: ModelBinding,
    overrides: Iterable[tuple[str, str]] = (),
    *,
    parameters: Mapping[str, float] | None = None,
) -> Binding:
    """Check and build the binding of ``model``'s known variables to flight-log channels.

    ``declared`` is the model's binding file (already checked against the model).

    Raises
    ------
    ScenarioError
        An override names a variable the model does not know or a channel the log does not
        have, or (with ``parameters``, the truth aircraft's parameter file) a model
        parameter has no value in the aircraft's parameters.
    """
    knowns = tuple(model.knowns)
    mapping = {k: v for k, v in declared.channels.items() if k in knowns}
    for var, channel in overrides:
        if var not in knowns:
            raise ScenarioError(
                f"fdi.binding: '{var}' is not a known variable of model '{model.name}'"
                f"{did_you_mean(var, knowns)} (it was bound to log channel '{channel}')"
            )
        if channel not in LOG_CHANNELS:
            raise ScenarioError(
                f"fdi.binding: known variable '{var}' is bound to log channel '{channel}', which the "
                f"flight log does not have{did_you_mean(channel, LOG_CHANNELS)}"
            )
        mapping[var] = channel
    for var in knowns:
        if var not in mapping:
            raise ScenarioError(
                f"model '{model.name}': known variable '{var}' is bound to no flight-log channel "
                f"(add it to {declared.source or 'the binding file'} or under fdi.binding)"
            )
    if parameters is not None and model.symbolic is not None:
        missing = [p for p in model.symbolic.parameters if p not in parameters]
        if missing:
            raise ScenarioError(
                f"model '{model.name}': parameters {missing} have no value in the truth aircraft's "
                f"parameters{did_you_mean(missing[0], parameters)}"
            )
    return Binding(model=model.name, signals=tuple((v, mapping[v]) for v in knowns))
