"""The JSON Schemas generated from the configuration dataclasses, checked with a real
validator (``jsonschema``, draft 2020-12) against the shipped files and against the loader."""

from __future__ import annotations

from pathlib import Path

import jsonschema
import pytest
import yaml

from testbed.config import campaign_schema, load_binding, load_campaign, scenario_schema
from testbed.config.binding import binding_file
from testbed.config.schema import SCHEMAS, schema
from testbed.errors import ScenarioError

ROOT = Path(__file__).resolve().parents[3]
SCENARIOS = sorted((ROOT / "scenarios").glob("*.yaml"))
CAMPAIGNS = sorted((ROOT / "scenarios" / "campaigns").glob("*.yaml"))
BINDINGS = sorted((ROOT / "fdi" / "models").glob("*.binding.yaml"))


def errors(doc: object, s: dict) -> list[str]:
    v = jsonschema.Draft202012Validator(s)
    return [f"{list(e.absolute_path)}: {e.message}" for e in v.iter_errors(doc)]


@pytest.mark.parametrize("kind", SCHEMAS)
def test_every_schema_is_a_valid_draft_2020_12_schema(kind: str) -> None:
    s = schema(kind)
    assert s["$schema"] == "https://json-schema.org/draft/2020-12/schema"
    jsonschema.Draft202012Validator.check_schema(s)


@pytest.mark.parametrize(
    ("files", "kind"), [(SCENARIOS, "scenario"), (CAMPAIGNS, "campaign"), (BINDINGS, "binding")]
)
def test_shipped_files_validate_against_their_schema(files: list[Path], kind: str) -> None:
    assert files
    s = schema(kind)
    for p in files:
        assert errors(yaml.safe_load(p.read_text(encoding="utf-8")), s) == [], p


def test_units_and_bounds_reach_the_schema() -> None:
    defs = scenario_schema()["$defs"]
    duration = defs["Flight"]["properties"]["duration"]
    assert duration["x-unit"] == "s" and duration["exclusiveMinimum"] == 0 and duration["maximum"] == 7200
    assert defs["InitialState"]["properties"]["airspeed"]["minimum"] == 8.0
    assert defs["ThresholdPolicy"]["properties"]["lowpass"]["maximum"] == 60


@pytest.mark.parametrize(
    ("edit", "path"),
    [
        (lambda d: d["flight"].__setitem__("duraton", 3), "duraton"),
        (lambda d: d["flight"].__setitem__("duration", -1), "duration"),
        (lambda d: d["fdi"]["thresholds"].__setitem__("filter", {"kind": "cusun"}), "filter"),
        (lambda d: d["faults"][0].__setitem__("kind", 7), "kind"),
        (lambda d: d.__setitem__("seed", "seven"), "seed"),
    ],
)
def test_schema_and_loader_reject_the_same_edits(tmp_path: Path, edit, path: str) -> None:
    from testbed.config import load_scenario

    doc = yaml.safe_load((ROOT / "scenarios" / "prop_blade.yaml").read_text(encoding="utf-8"))
    assert errors(doc, scenario_schema()) == []
    edit(doc)
    assert errors(doc, scenario_schema()), path
    p = tmp_path / "edited.yaml"
    p.write_text(yaml.safe_dump(doc), encoding="utf-8")
    # the scenario refers to its model by name, so the copy elsewhere still loads it
    with pytest.raises(ScenarioError, match=path):
        load_scenario(p)


def test_campaign_schema_accepts_the_short_forms() -> None:
    s = campaign_schema()
    doc = yaml.safe_load(
        (ROOT / "scenarios" / "campaigns" / "prop_blade_mc.yaml").read_text(encoding="utf-8")
    )
    doc["dispersions"]["turbulence"] = ["none", "light"]
    doc["statistics"]["multipliers"] = [0.5, 1.0, 2.0]
    assert errors(doc, s) == []
    doc["dispersions"]["turbulence"] = {
        "level": "light",
        "wind_speed_20ft": {"uniform": [0, 2]},
        "severity": 3,
    }
    assert errors(doc, s) == []
    doc["runs"]["faulty"] = -1
    assert errors(doc, s)
    load_campaign(
        ROOT / "scenarios" / "campaigns" / "prop_blade_mc.yaml"
    )  # and the loader agrees on the file


def test_binding_schema_matches_the_shipped_bindings() -> None:
    from fdi.model import load_model

    for p in BINDINGS:
        model_file = p.with_name(p.name.replace(".binding.yaml", ".yaml"))
        assert binding_file(model_file) == p
        load_binding(load_model(model_file), model_file)
