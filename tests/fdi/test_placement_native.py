"""The ``sensor_candidates`` section of the native format, in a model file or a candidates file."""

from __future__ import annotations

from pathlib import Path

import pytest

from fdi.errors import ModelError
from fdi.model import load_model, native_model_from_text
from fdi.model.native import load_sensor_candidates
from fdi.placement import SensorCandidate

MODEL = """
name: tank
variables:
  unknown: [h, q]
  measured: [y]
  input: [u]
derivatives: {dh: h}
equations:
  - {id: e1, eq: "dh = u - q", fault: true}
  - {id: e2, eq: "q = 2*h", fault: true}
  - {id: e3, eq: "y = h", fault: true}
"""


def write(tmp_path: Path, name: str, text: str) -> Path:
    p = tmp_path / name
    p.write_text(text, encoding="utf-8")
    return p


def test_candidates_in_the_model_file(tmp_path: Path) -> None:
    p = write(
        tmp_path, "tank.yaml", MODEL + "sensor_candidates:\n  q: {cost: 4, note: flow meter}\n  dh: 2\n  h:\n"
    )
    m = load_model(p)
    assert load_sensor_candidates(p, m) == (
        SensorCandidate("q", 4.0, "flow meter"),
        SensorCandidate("dh", 2.0),
        SensorCandidate("h", 1.0),
    )
    assert load_sensor_candidates(write(tmp_path, "plain.yaml", MODEL), m) == ()


def test_a_separate_candidates_file(tmp_path: Path) -> None:
    m = native_model_from_text(MODEL)
    c = write(tmp_path, "c.yaml", "description: spare ports\nsensor_candidates:\n  q: 0\n")
    assert load_sensor_candidates(c, m) == (SensorCandidate("q", 0.0),)


@pytest.mark.parametrize(
    ("section", "message"),
    [
        (
            "  y: 1",
            r"c\.yaml:2: sensor_candidates\.y: sensor candidate 'y' is a measured variable, not an unknown",
        ),
        ("  u: 1", r"'u' is an input variable, not an unknown"),
        (
            "  hh: 1",
            r"sensor_candidates\.hh: sensor candidate 'hh' is not an unknown of the model \(did you mean 'h'\?\)",
        ),
        ("  q: -2", r"c\.yaml:2: sensor_candidates\.q: sensor cost must be a finite number >= 0, got -2"),
        ("  q: {cost: -1}", r"sensor_candidates\.q\.cost: sensor cost must be a finite number >= 0"),
        ("  q: {cots: 2}", r"sensor_candidates\.q\.cots: unknown key 'cots' \(did you mean 'cost'\?\)"),
        ("  q: {cost: cheap}", r"sensor_candidates\.q\.cost: expected a number, got 'cheap'"),
        ("  q: .inf", r"finite number >= 0, got inf"),
        ("  - q", r"expected a mapping 'variable: cost'"),
    ],
)
def test_bad_candidates_name_file_line_and_key(tmp_path: Path, section: str, message: str) -> None:
    m = native_model_from_text(MODEL)
    with pytest.raises(ModelError, match=message):
        load_sensor_candidates(write(tmp_path, "c.yaml", "sensor_candidates:\n" + section + "\n"), m)


def test_bad_candidates_file_keys(tmp_path: Path) -> None:
    m = native_model_from_text(MODEL)
    with pytest.raises(
        ModelError, match=r"unknown key 'sensor_candidate' \(did you mean 'sensor_candidates'\?\)"
    ):
        load_sensor_candidates(write(tmp_path, "c.yaml", "sensor_candidate:\n  q: 1\n"), m)
    with pytest.raises(ModelError, match="file not found"):
        load_sensor_candidates(tmp_path / "missing.yaml", m)


def test_a_bad_section_fails_the_model_load(tmp_path: Path) -> None:
    p = write(tmp_path, "tank.yaml", MODEL + "sensor_candidates:\n  y: 1\n")
    with pytest.raises(
        ModelError, match=r"tank\.yaml:\d+: sensor_candidates\.y: .*'y' is a measured variable"
    ):
        load_model(p)
