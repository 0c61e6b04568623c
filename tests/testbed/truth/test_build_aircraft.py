"""The JSBSim XML is generated from parameters.yaml and must not drift from it."""

from __future__ import annotations

import xml.etree.ElementTree as ET

import numpy as np

from testbed.data import aircraft_dir
from testbed.truth.build_aircraft import J_GRID, build, cp, ct, render_all
from testbed.truth.parameters import DEFAULT_AIRCRAFT


def test_generated_files_are_up_to_date() -> None:
    stale = build(DEFAULT_AIRCRAFT, check=True)
    assert stale == [], f"regenerate with `python -m testbed.truth.build_aircraft`: {stale}"


def test_regeneration_is_byte_identical(params) -> None:
    files = render_all(params)
    for rel, text in files.items():
        assert (aircraft_dir() / DEFAULT_AIRCRAFT / rel).read_bytes() == text.encode("utf-8"), rel
    assert render_all(params) == files  # deterministic


def test_all_generated_files_are_well_formed_xml(params) -> None:
    for rel, text in render_all(params).items():
        ET.fromstring(text.split("\n", 1)[1] if text.startswith("<?xml") else text)
        assert rel.endswith(".xml")


def _table(root: ET.Element, name: str) -> np.ndarray:
    data = root.find(f"table[@name='{name}']/tableData").text.split("\n")
    rows = [r.split() for r in data if r.strip()]
    assert rows[0] == ["0", "1"]  # damage axis
    return np.array([[float(x) for x in r] for r in rows[1:]])


def test_propeller_tables_sample_the_cubics_and_scale_with_damage(params) -> None:
    text = render_all(params)["engine/prop_damageable.xml"]
    root = ET.fromstring(text.split("\n", 1)[1])
    for name, f in (("C_THRUST", ct), ("C_POWER", cp)):
        tab = _table(root, name)
        assert np.allclose(tab[:, 0], J_GRID)
        assert np.allclose(tab[:, 1], [f(params, J) for J in J_GRID], rtol=1e-11, atol=1e-14)
        # column d = 1 is zero, so linear interpolation in d gives exactly (1 - d) C(J)
        assert np.all(tab[:, 2] == 0.0)
    ixx = float(root.find("ixx").text)
    assert np.isclose(ixx, params["J_p"] + params["J_mot"])


def test_engine_is_the_1W_electric_engine(params) -> None:
    text = render_all(params)["engine/electric_1W.xml"]
    root = ET.fromstring(text.split("\n", 1)[1])
    assert root.tag == "electric_engine"
    assert float(root.find("power").text) == 1.0
