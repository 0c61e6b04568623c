"""The data the testbed ships: aircraft, scenarios and campaigns, found by the import system.

In the repository they are the top-level folders ``aircraft/`` and ``scenarios/``; the
installed package maps them to ``testbed.data.aircraft`` and ``testbed.data.scenarios``
(``pyproject.toml``), so a wheel, an editable install and a checkout all find them through
:mod:`importlib.resources`, never through a path computed from the source layout.

A shipped scenario or campaign can be named without a path::

    testbed run prop_blade               # scenarios/prop_blade.yaml
    testbed campaign prop_blade_mc       # scenarios/campaigns/prop_blade_mc.yaml

>>> scenario_path("prop_blade").name
'prop_blade.yaml'
>>> (aircraft_dir() / "skywalker2013" / "skywalker2013.xml").is_file()
True
"""

from __future__ import annotations

from pathlib import Path

from fdi.errors import did_you_mean
from fdi.resources import is_bare_name, package_dir

__all__ = [
    "aircraft_dir",
    "campaign_dir",
    "campaign_path",
    "scenario_dir",
    "scenario_path",
    "schema_path",
    "shipped_campaigns",
    "shipped_scenarios",
]


def aircraft_dir() -> Path:
    """The folder holding one sub-folder per JSBSim aircraft."""
    return package_dir("testbed.data.aircraft")


def scenario_dir() -> Path:
    """The folder of the shipped scenarios."""
    return package_dir("testbed.data.scenarios")


def campaign_dir() -> Path:
    """The folder of the shipped campaigns."""
    return scenario_dir() / "campaigns"


def shipped_scenarios() -> list[str]:
    """Names of the shipped scenarios."""
    return sorted(p.stem for p in scenario_dir().glob("*.yaml"))


def shipped_campaigns() -> list[str]:
    """Names of the shipped campaigns."""
    return sorted(p.stem for p in campaign_dir().glob("*.yaml"))


def _lookup(value: str | Path, folder: Path, names: list[str], what: str, error: type) -> Path:
    text = str(value)
    if not is_bare_name(text) or Path(text).is_file():
        return Path(value)
    path = folder / f"{text}.yaml"
    if path.is_file():
        return path
    raise error(
        f"{text}: no such file, and no shipped {what} of that name{did_you_mean(text, names)} "
        f"(`testbed scenarios` lists them)"
    )


def scenario_path(value: str | Path) -> Path:
    """``prop_blade`` -> the shipped scenario file; a path (with a suffix or a slash) as is."""
    from testbed.errors import ScenarioError

    return _lookup(value, scenario_dir(), shipped_scenarios(), "scenario", ScenarioError)


def campaign_path(value: str | Path) -> Path:
    """``prop_blade_mc`` -> the shipped campaign file; a path as is."""
    from testbed.errors import CampaignError

    return _lookup(value, campaign_dir(), shipped_campaigns(), "campaign", CampaignError)


def schema_path(name: str) -> Path:
    """The JSON Schema of an output file: ``run-summary`` or ``campaign-summary``."""
    return package_dir("testbed", "schemas") / f"{name}.schema.json"
