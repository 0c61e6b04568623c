"""Configuration: every input file parsed once, at the boundary, into frozen dataclasses.

One package, one path for every file:

* :mod:`~testbed.config.loader`: a YAML node -> a frozen dataclass through pydantic; every
  error one line ``file:line: key.path: message`` with a did-you-mean hint;
* :mod:`~testbed.config.scenario`: scenario files -> :class:`Scenario` (the truth
  sections through :mod:`~testbed.config.truth`, the FDI section as :class:`FdiConfig`);
* :mod:`~testbed.config.campaign`: campaign files -> :class:`Campaign` and its per-run draws;
* :mod:`~testbed.config.binding`: a model's binding file -> :class:`ModelBinding`;
* :mod:`~testbed.config.schema`: the JSON Schemas of all three, generated from the same
  dataclasses.

The rules live in the dataclasses themselves (field bounds and units in
:class:`~testbed.fields.Spec` annotations, cross-field rules in ``__post_init__``), so an
object built in Python is checked exactly like one read from a file. The truth model's own
configuration (:class:`~testbed.truth.TruthConfig`) knows no file format.
"""

from .binding import ModelBinding, binding_file, load_binding, parse_binding
from .campaign import (
    Campaign,
    Choice,
    Dispersions,
    ExecutorConfig,
    FaultFamily,
    Fixed,
    RunDraw,
    StatisticsConfig,
    Uniform,
    campaign_from_text,
    load_campaign,
    parse_campaign,
)
from .loader import build, json_schema
from .scenario import (
    BANK_KINDS,
    FILTER_KINDS,
    INTEGRATORS,
    QUANTILE_METHODS,
    BankChoice,
    Cusum,
    FdiConfig,
    Identify,
    InlineGenerator,
    Observer,
    Persistence,
    Scenario,
    Sequential,
    TemporalFilter,
    ThresholdPolicy,
    TruthScenario,
    bank_file,
    load_scenario,
    load_truth_scenario,
    parse_scenario,
    scenario_from_text,
    truth_scenario,
)
from .schema import binding_schema, campaign_schema, scenario_schema

__all__ = [
    "BANK_KINDS",
    "FILTER_KINDS",
    "INTEGRATORS",
    "QUANTILE_METHODS",
    "BankChoice",
    "Campaign",
    "Choice",
    "Cusum",
    "Dispersions",
    "ExecutorConfig",
    "FaultFamily",
    "FdiConfig",
    "Fixed",
    "Identify",
    "InlineGenerator",
    "ModelBinding",
    "Observer",
    "Persistence",
    "RunDraw",
    "Scenario",
    "Sequential",
    "StatisticsConfig",
    "TemporalFilter",
    "ThresholdPolicy",
    "TruthScenario",
    "Uniform",
    "bank_file",
    "binding_file",
    "binding_schema",
    "build",
    "campaign_from_text",
    "campaign_schema",
    "json_schema",
    "load_binding",
    "load_campaign",
    "load_scenario",
    "load_truth_scenario",
    "parse_binding",
    "parse_campaign",
    "parse_scenario",
    "scenario_from_text",
    "scenario_schema",
    "truth_scenario",
]
