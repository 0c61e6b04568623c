"""Scenarios: one YAML file, parsed once into frozen, validated objects.

Pipeline step 1 of the testbed (scenario -> truth flight -> sensor log -> residual bank ->
detection and isolation -> scores -> report)::

    name, description, seed, aircraft, model     top level
    flight, sensors, faults                      -> TruthConfig (testbed.truth.config_yaml)
    fdi                                          -> FdiConfig: parameter error, bank,
                                                    threshold policy, integrator, binding

:func:`load_scenario` raises :class:`~fdi.errors.ScenarioError` ``file:line: key.path:
message`` with a did-you-mean hint; :func:`scenario_schema` is the JSON Schema;
:mod:`testbed.scenario.binding` binds the model's known variables to flight-log channels
(the model's binding file, :mod:`testbed.config.binding`, plus the scenario's overrides).
"""

from .binding import Binding, bind
from .config import (
    BankChoice,
    Cusum,
    FdiConfig,
    InlineGenerator,
    Persistence,
    Scenario,
    TemporalFilter,
    ThresholdPolicy,
)
from .parse import SCENARIO_KEYS, bank_file, load_scenario, parse_scenario, scenario_from_text
from .schema import scenario_schema, validate

__all__ = [
    "SCENARIO_KEYS",
    "BankChoice",
    "Binding",
    "Cusum",
    "FdiConfig",
    "InlineGenerator",
    "Persistence",
    "Scenario",
    "TemporalFilter",
    "ThresholdPolicy",
    "bank_file",
    "bind",
    "load_scenario",
    "parse_scenario",
    "scenario_from_text",
    "scenario_schema",
    "validate",
]
