"""Physics checks: steady-cruise energy and force balance, blade damage, sensor bias."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
from truth_flights import DAMAGE, DAMAGE_ONSET, fly, segment_config

from testbed.truth import FaultSpec


def _window(log, a, b):
    return (log.time >= a) & (log.time < b)


def test_steady_cruise_power_and_force_balance(healthy_segment, params) -> None:
    log = healthy_segment
    w = _window(log, 5.0, 30.0)
    T = log.truth
    # motor efficiency from the 4-constant model at the measured operating point
    E, V, I = T["E_i"][w], T["V_mot"][w], T["I_mot"][w]
    eta = E * (I - params["I_0"] - E / params["R_1"]) / (V * I)
    p_elec = T["P_elec"][w]
    p_prop = T["P_prop"][w]  # absorbed by JSBSim's propeller (independent code path)
    err_p = np.abs(p_elec - p_prop / eta) / p_elec
    print(
        f"steady cruise: P_elec {p_elec.mean():.2f} W, P_prop/eta {np.mean(p_prop / eta):.2f} W, "
        f"eta_m {eta.mean():.3f}, max rel err {err_p.max():.2e}"
    )
    assert err_p.max() < 1e-4  # measured 2.6e-5 (README)
    # thrust balances drag along the flight path (level, unaccelerated)
    thrust_along = T["thrust"][w] * np.cos(T["alpha"][w]) * np.cos(T["beta"][w])
    drag, weight_along = T["F_D"][w], T["m"][w] * 9.80665 * np.sin(T["gamma"][w])
    err_f = np.abs(thrust_along - drag - weight_along) / drag
    print(
        f"steady cruise: thrust {T['thrust'][w].mean():.3f} N, drag {drag.mean():.3f} N, max rel err {err_f.max():.2e}"
    )
    assert err_f.max() < 2e-4  # measured 3.4e-5 (README)
    # and lift balances weight
    assert np.allclose(T["F_L"][w], T["m"][w] * 9.80665, rtol=0.01)


def test_blade_damage_scales_thrust_at_the_same_rpm(damaged_segment, healthy_segment, params) -> None:
    log, ref = damaged_segment, healthy_segment
    T = log.truth
    D = params["D_p"]
    k_thrust = T["thrust"] / (T["rho"] * T["n_p"] ** 2 * D**4)  # thrust at the same n, per unit n^2
    J = T["V_a"] / (T["n_p"] * D)
    ct = params["C_T_0"] + params["C_T_1"] * J + params["C_T_2"] * J**2 + params["C_T_3"] * J**3
    before = _window(log, 5.0, DAMAGE_ONSET)
    after = log.time >= DAMAGE_ONSET + 0.05
    ratio_before = np.median(k_thrust[before] / ct[before])
    ratio_after = np.median(k_thrust[after] / ct[after])
    print(
        f"thrust / (CT(J) rho n^2 D^4): before {ratio_before:.4f}, after {ratio_after:.4f} (expected {1 - DAMAGE})"
    )
    assert abs(ratio_before - 1.0) < 0.01
    assert abs(ratio_after - (1.0 - DAMAGE)) < 0.01
    # ground truth of the fault
    tr = log.faults[0]
    assert not tr.active[log.time < DAMAGE_ONSET].any()
    assert tr.active[log.time >= DAMAGE_ONSET].all()
    assert np.all(tr.value[log.time >= DAMAGE_ONSET] == DAMAGE)
    # the autopilot compensates: airspeed held, RPM and current rise
    late = log.time >= DAMAGE_ONSET + 5.0
    assert abs(np.mean(log["V_a"][late]) - 15.0) < 0.3
    n0, n1 = np.mean(ref["n_p"][late]), np.mean(log["n_p"][late])
    i0, i1 = np.mean(ref["I_mot"][late]), np.mean(log["I_mot"][late])
    print(f"after damage: n_p {n0:.1f} -> {n1:.1f} rev/s, I_mot {i0:.2f} -> {i1:.2f} A")
    # the same thrust needs a lower advance ratio: the propeller speeds up ...
    assert n1 > 1.04 * n0
    # ... and the current shifts: about the same shaft power at a higher speed, hence a
    # higher back-EMF and voltage, and a lower current (P_mot = E_i I_i)
    assert abs(i1 - i0) > 0.03 * i0
    assert np.mean(log["delta_t"][late]) != np.mean(ref["delta_t"][late])
    # before the onset the two flights are the same flight
    same = log.time < DAMAGE_ONSET
    assert np.array_equal(log["n_p"][same], ref["n_p"][same])


def test_sensor_bias_step_shows_only_in_the_sensor(healthy_segment) -> None:
    bias = FaultSpec(kind="sensor_bias", target="a_m_x", start=10.0, magnitude=0.5)
    log = fly(replace(segment_config(), faults=(bias,)), seed=5)
    ref = healthy_segment
    for name in ref.truth:
        assert np.array_equal(log.truth[name], ref.truth[name]), name
    for name in ref.inputs:
        assert np.array_equal(log.inputs[name], ref.inputs[name]), name
    d = log["a_m_x"] - ref["a_m_x"]
    assert np.all(d[log.time < 10.0] == 0.0)
    assert np.allclose(d[log.time >= 10.0], 0.5, atol=1e-12)
    for name in ref.sensors:
        if name != "a_m_x":
            assert np.array_equal(log.sensors[name], ref.sensors[name]), name
