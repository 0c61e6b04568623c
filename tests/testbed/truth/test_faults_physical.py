"""Physical faults through the JSBSim fault hooks, one kind at a time."""

from __future__ import annotations

import numpy as np
import pytest
from truth_flights import fly, segment_config

from testbed.truth import FaultSpec, Profile, TruthModel


def faulty(*faults, duration=20.0):
    return fly(segment_config(duration=duration, faults=tuple(faults)), seed=5)


def test_propeller_damage_ramp(params) -> None:
    log = faulty(FaultSpec("propeller_damage", "propeller", 5.0, 0.4, Profile("ramp", duration=10.0)))
    T = log.truth
    J = T["J_a"]
    ct = params["C_T_0"] + params["C_T_1"] * J + params["C_T_2"] * J**2 + params["C_T_3"] * J**3
    ratio = T["C_t"] / ct
    for time, expected in ((4.0, 1.0), (10.0, 0.8), (17.0, 0.6)):
        k = np.searchsorted(log.time, time)
        assert ratio[k] == pytest.approx(expected, abs=0.01)
    assert log.faults[0].value[np.searchsorted(log.time, 10.0)] == pytest.approx(0.2)


def test_motor_resistance(params) -> None:
    log = faulty(FaultSpec("motor_resistance", "motor", 5.0, 1.5))
    T = log.truth
    r_eff = (T["V_mot"] - T["E_i"]) / T["I_mot"]
    assert np.allclose(r_eff[(log.time > 1) & (log.time < 5)], params["R_m"])
    assert np.allclose(r_eff[log.time > 5.01], 2.5 * params["R_m"])


def test_battery_voltage_drop_and_resistance(params) -> None:
    log = faulty(
        FaultSpec("battery_voltage_drop", "battery", 5.0, 1.0),
        FaultSpec("battery_resistance", "battery", 10.0, 2.0),
    )
    T = log.truth
    k4, k6 = np.searchsorted(log.time, [4.99, 5.02])
    assert T["V_bat_oc"][k4] - T["V_bat_oc"][k6] == pytest.approx(1.0, abs=0.01)
    # lossless ESC: (V_oc - I_bat R_b) I_bat = V_mot I_mot, with R_b = k R_bat + R_s
    later = log.time > 10.02
    r_b = 3.0 * params["R_bat"] + params["R_s"]
    lhs = (T["V_bat_oc"] - T["I_bat"] * r_b) * T["I_bat"]
    assert np.allclose(lhs[later], T["P_elec"][later], rtol=1e-6)
    # the autopilot still holds airspeed on the weaker battery
    assert abs(np.mean(log["V_a"][later]) - 15.0) < 0.3


def test_surface_stuck_at_position_and_where_it_is() -> None:
    log = faulty(FaultSpec("surface_stuck", "aileron", 5.0, 0.05), duration=8.0)
    after = log.time > 5.01
    assert np.all(log["delta_a"][after] == 0.05)
    assert not np.all(log["delta_a_inp"][after] == 0.05)  # the command still moves
    log = faulty(FaultSpec("surface_stuck", "rudder", 5.0), duration=8.0)
    k = np.searchsorted(log.time, 5.0)
    assert np.all(log["delta_r"][k + 1 :] == log["delta_r"][k + 1])
    assert log["delta_r"][k + 1] == pytest.approx(log["delta_r"][k], abs=1e-4)


def test_surface_loss_of_effectiveness() -> None:
    cfg = segment_config(duration=10.0, faults=(FaultSpec("surface_loss", "elevator", 3.0, 0.4),))
    with TruthModel(cfg) as m:
        m.reset(seed=5)
        m.run(until=5.0)
        pos = m.adapter.read("fcs/elevator-pos-rad")
        eff = m.adapter.read("fcs/elevator-eff-rad")
        log = m.run()
    assert eff == pytest.approx(0.6 * pos, rel=1e-9)
    # less elevator authority: the trim deflection grows
    before = (log.time > 1) & (log.time < 3)
    late = log.time > 7
    assert np.mean(log["delta_e"][late]) < 1.3 * np.mean(log["delta_e"][before])  # more negative


def test_fault_ground_truth_intermittent() -> None:
    p = Profile("intermittent", period=2.0, duty=0.5)
    log = faulty(FaultSpec("motor_resistance", "motor", 5.0, 1.0, p), duration=10.0)
    tr = log.faults[0]
    assert np.array_equal(tr.active, p.active(log.time, 5.0))
    assert set(np.unique(tr.value)) == {0.0, 1.0}
    cols = log.fault_columns()
    assert set(cols) == {"f0_active", "f0_value"} and cols["f0_active"].dtype == bool
    assert log.fields()["f0_value"][0] == "1"  # a relative increase
