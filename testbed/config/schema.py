"""JSON Schemas (draft 2020-12) of the input files, generated from their dataclasses.

The loader (:mod:`testbed.config.loader`) validates files against the same dataclasses, so
the schemas cannot drift from what is accepted: field types, bounds, units and
descriptions come from the annotations, short forms (``turbulence: light``,
``filter: cusum``, ``{uniform: [0, 3]}``) from the annotations' input types. Cross-field
rules (an onset inside the flight, ``k <= n``, files that exist) are the dataclasses'
``__post_init__`` and are not stated in the schemas. ``testbed scenarios --schema
{scenario,campaign,binding}`` prints them.
"""

from __future__ import annotations

from typing import Any

from .loader import json_schema

SCHEMAS = ("scenario", "campaign", "binding")


def scenario_schema() -> dict[str, Any]:
    """The JSON Schema of a scenario file."""
    from .scenario import ScenarioFile

    return json_schema(ScenarioFile, title="fdi-testbed scenario")


def campaign_schema() -> dict[str, Any]:
    """The JSON Schema of a campaign file."""
    from .campaign import CampaignFile

    return json_schema(CampaignFile, title="fdi-testbed campaign")


def binding_schema() -> dict[str, Any]:
    """The JSON Schema of a model's binding file."""
    from .binding import ModelBinding

    return json_schema(ModelBinding, title="fdi-testbed model binding")


def schema(kind: str) -> dict[str, Any]:
    """The schema of ``kind``: ``scenario``, ``campaign`` or ``binding``."""
    return {"scenario": scenario_schema, "campaign": campaign_schema, "binding": binding_schema}[kind]()
