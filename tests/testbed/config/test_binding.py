"""The shipped binding file (log channels -> model known variables, faults -> equations)."""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

import pytest

from fdi.model import StructuralModel, load_model
from testbed.config import ModelBinding, load_binding, parse_binding
from testbed.config.binding import Signal, binding_file
from testbed.errors import ScenarioError
from testbed.run.binding import bind
from testbed.truth import FAULT_KINDS, FaultSpec
from testbed.truth.channels import LOG_CHANNELS
from testbed.truth.parameters import load_parameters
from testbed.truth.sensors import SENSOR_TYPES

ROOT = Path(__file__).resolve().parents[3]
MODEL = ROOT / "fdi" / "models" / "fixed_wing_uav.yaml"


@pytest.fixture(scope="module")
def uav() -> StructuralModel:
    return load_model(MODEL)


@pytest.fixture(scope="module")
def declared(uav: StructuralModel) -> ModelBinding:
    return load_binding(uav, MODEL)


def test_every_known_variable_is_bound_to_an_existing_channel(
    uav: StructuralModel, declared: ModelBinding
) -> None:
    b = bind(uav, declared, parameters=load_parameters())
    assert set(b.mapping) == set(uav.knowns)
    assert all(ch in LOG_CHANNELS for ch in b.mapping.values())
    assert {LOG_CHANNELS[ch] for ch in b.mapping.values()} == {"sensors", "inputs"}


def test_an_unbound_known_variable_is_an_error_naming_it(
    uav: StructuralModel, declared: ModelBinding
) -> None:
    signals = {k: v for k, v in declared.signals.items() if k != "Pt_m"}
    with pytest.raises(
        ScenarioError, match="known variable 'Pt_m' of model 'fixed_wing_uav' is bound to no channel"
    ):
        replace(declared, signals=signals).check(uav)


def test_a_missing_channel_or_a_wrong_unit_is_an_error_naming_both_sides(
    uav: StructuralModel, declared: ModelBinding
) -> None:
    bad = replace(declared, signals={**declared.signals, "n_m": Signal("n_rpm", "rev/s")})
    with pytest.raises(ScenarioError, match=r"signals.n_m.channel: the flight log has no channel 'n_rpm'"):
        bad.check(uav)
    bad = replace(declared, signals={**declared.signals, "n_m": Signal("n_m", "rpm")})
    with pytest.raises(ScenarioError, match=r"signals.n_m.unit: 'rpm', but channel 'n_m' is in 'rev/s'"):
        bad.check(uav)
    with pytest.raises(ScenarioError, match=r"'n_mm' is not a known variable.*did you mean 'n_m'"):
        bind(uav, declared, [("n_mm", "n_p")])
    with pytest.raises(ScenarioError, match=r"log channel 'n_pp'.*did you mean 'n_p'"):
        bind(uav, declared, [("n_m", "n_pp")])


def test_an_override_can_feed_a_truth_channel(uav: StructuralModel, declared: ModelBinding) -> None:
    assert bind(uav, declared, [("n_m", "n_p")]).mapping["n_m"] == "n_p"


def test_sensor_equations_measure_their_channel(uav: StructuralModel, declared: ModelBinding) -> None:
    channels = {c for s in SENSOR_TYPES.values() for c in s.channels}
    assert set(declared.sensors) == channels
    for channel, entry in declared.sensors.items():
        e = uav.equation(entry.equation)
        assert e.knowns == declared.variables_of(channel) and e.faults == (entry.equation,)


def test_every_injectable_fault_maps_to_model_faults(uav: StructuralModel, declared: ModelBinding) -> None:
    for kind, cls in FAULT_KINDS.items():
        for target in cls.allowed_targets():
            mag = None if cls.magnitude_optional else 0.1
            spec = FaultSpec(kind=kind, target=target, start=20.0, magnitude=mag)
            assert set(declared.fault_equations(spec)) <= set(uav.faults), (kind, target)
    gps = FaultSpec(kind="sensor_bias", target="gps", start=20.0, magnitude=1.0)
    assert declared.fault_equations(gps) == tuple(
        declared.sensors[c].equation for c in SENSOR_TYPES["gps"].channels
    )
    assert declared.fault_component(gps) == "sensor:gps"
    prop = FaultSpec(kind="propeller_damage", target="propeller", start=20.0, magnitude=0.2)
    assert declared.fault_component(prop) == "propeller"
    assert declared.fault_equations(prop) == declared.components["propeller"].equations


def test_binding_file_errors_name_the_file_and_key(tmp_path: Path, uav: StructuralModel) -> None:
    text = binding_file(MODEL).read_text(encoding="utf-8")
    bad = tmp_path / "fixed_wing_uav.binding.yaml"
    bad.write_text(text.replace("  p_m: {equation:", "  p_m: {equaton:"), encoding="utf-8")
    with pytest.raises(
        ScenarioError,
        match=r"fixed_wing_uav.binding.yaml:\d+: sensors.p_m.equaton: unknown key 'equaton' \(did you mean 'equation'\?\)",
    ):
        parse_binding(bad)
    bad.write_text(text.replace("equations: [c99]", "equations: [c999]"), encoding="utf-8")
    with pytest.raises(
        ScenarioError,
        match=r"components.motor.equations: 'c999' is not a fault-susceptible equation.*did you mean 'c99'",
    ):
        load_binding(uav, MODEL, bad)
    bad.write_text(text.replace('{"C_T_*": 1.25', '{"CT_*": 1.25'), encoding="utf-8")
    with pytest.raises(ScenarioError, match=r"emulate.parameters: 'CT_\*' matches no parameter"):
        load_binding(uav, MODEL, bad)
    with pytest.raises(ScenarioError, match="has no binding file"):
        load_binding(uav, tmp_path / "nothing.yaml")


def test_estimate_errors_name_the_key(tmp_path: Path, uav: StructuralModel) -> None:
    text = binding_file(MODEL).read_text(encoding="utf-8")
    bad = tmp_path / "fixed_wing_uav.binding.yaml"
    bad.write_text(
        text.replace('parameters: ["C_T_*", "C_P_*"], effect', 'parameters: ["CT_*"], effect'),
        encoding="utf-8",
    )
    with pytest.raises(
        ScenarioError, match=r"components.propeller.estimate.parameters: 'CT_\*' matches no parameter"
    ):
        load_binding(uav, MODEL, bad)
    bad.write_text(text.replace("input: delta_e_inp", "input: delta_e_in"), encoding="utf-8")
    with pytest.raises(
        ScenarioError,
        match=r"estimate.input: 'delta_e_in' is not a known variable.*did you mean 'delta_e_inp'",
    ):
        load_binding(uav, MODEL, bad)
    bad.write_text(text.replace("estimate: [bias, gain]", "estimate: [bias, offset]", 1), encoding="utf-8")
    with pytest.raises(ScenarioError, match=r"sensors.Pt_m.estimate"):
        parse_binding(bad)
