"""The paper's propeller and motor equations (c91-c103) evaluated on truth data.

Plain numpy on the truth signals of a fault-free flight (60 s, light turbulence, altitude,
course and airspeed changes, logged at the frame rate so that the derivative in c96 is
the simulator's own forward difference). Relative RMS errors are printed and asserted
small; under blade damage the C_t and C_p equations (c93, c95) are violated by the
damage fraction.
"""

from __future__ import annotations

import numpy as np
from truth_flights import DAMAGE, DAMAGE_ONSET


def rel_rms(model: np.ndarray, truth: np.ndarray) -> float:
    """RMS of the equation error over the RMS of the truth side."""
    return float(np.sqrt(np.mean((model - truth) ** 2)) / np.sqrt(np.mean(truth**2)))


def fdi_equations(T, p) -> dict[str, tuple[np.ndarray, np.ndarray]]:
    """(model side, truth side) of each equation, in the FDI model's form."""
    D = p["D_p"]
    n_p = T["omega_p"] / (2 * np.pi)  # c91
    J_a = T["V_a"] / (n_p * D)  # c92 (total airspeed)
    C_t = p["C_T_0"] + p["C_T_1"] * J_a + p["C_T_2"] * J_a**2 + p["C_T_3"] * J_a**3  # c93
    C_p = p["C_P_0"] + p["C_P_1"] * J_a + p["C_P_2"] * J_a**2 + p["C_P_3"] * J_a**3  # c95
    thrust = T["C_t"] * T["rho"] * n_p**2 * D**4  # c79
    P_p = T["C_p"] * T["rho"] * n_p**3 * D**5  # c94
    E_i = T["V_mot"] - T["I_mot"] * p["R_m"]  # c99
    I_i = T["I_mot"] - p["I_0"] - E_i / p["R_1"]  # c101
    P_mot = E_i * I_i  # c100
    n_mot = p["K_v"] * E_i  # c98 (n in rev/s)
    return {
        "c91 n_p = omega_p/2pi": (n_p, T["n_p"]),
        "c92 J_a = V_a/(n_p D)": (J_a, T["J_a"]),
        "c93 C_t = CT(J_a)": (C_t, T["C_t"]),
        "c95 C_p = CP(J_a)": (C_p, T["C_p"]),
        "c79 thrust = C_t rho n^2 D^4": (thrust, T["thrust"]),
        "c94 P_p = C_p rho n^3 D^5": (P_p, T["P_prop"]),
        "c99 E_i = V_mot - I_mot R_m": (E_i, T["E_i"]),
        "c100/c101 P_mot = E_i I_i": (P_mot, T["P_shaft"]),
        "c97/c98 n_p = K_v E_i": (n_mot, T["n_p"]),
    }


def test_propeller_and_motor_equations_hold(equation_log, params) -> None:
    T = equation_log.truth
    errors = {name: rel_rms(m, t) for name, (m, t) in fdi_equations(T, params).items()}
    # c96, (J_p + J_mot) omega domega/dt = P_mot - P_p, with the forward difference
    t = equation_log.time
    w = T["omega_p"]
    lhs = (params["J_p"] + params["J_mot"]) * w[:-1] * np.diff(w) / np.diff(t)
    rhs = T["P_shaft"][:-1] - T["P_prop"][:-1]
    errors["c96 J w dw/dt = P_mot - P_p"] = float(
        np.sqrt(np.mean((lhs - rhs) ** 2)) / np.sqrt(np.mean(T["P_shaft"] ** 2))
    )
    # c103, V_mot = (V_bat - I_mot (R_bat + R_s)) delta_t: only where the ESC conducts
    on = T["I_mot"] > 0.05
    r = params["R_bat"] + params["R_s"]
    v_nom = (params["V_bat"] - T["I_mot"] * r) * T["delta_t"]
    v_soc = (T["V_bat_oc"] - T["I_mot"] * r) * T["delta_t"]
    errors["c103 with nominal V_bat (conducting)"] = rel_rms(v_nom[on], T["V_mot"][on])
    errors["c103 with true V_oc(SOC) (conducting)"] = rel_rms(v_soc[on], T["V_mot"][on])
    print(f"\nequation errors (relative RMS), fault-free; ESC conducting {on.mean():.0%} of the time")
    for name, e in errors.items():
        print(f"  {name:40s} {e:.2e}")
    exact = [k for k in errors if k.startswith(("c91", "c94", "c99", "c100", "c97"))]
    for name in exact:
        assert errors[name] < 1e-13, name  # the truth motor is the paper's 4-constant model
    assert errors["c79 thrust = C_t rho n^2 D^4"] < 1e-8  # JSBSim's thrust path (6e-9)
    assert errors["c92 J_a = V_a/(n_p D)"] < 5e-3  # JSBSim uses the axial airspeed
    assert errors["c93 C_t = CT(J_a)"] < 0.02  # + table interpolation
    assert errors["c95 C_p = CP(J_a)"] < 0.02
    assert errors["c96 J w dw/dt = P_mot - P_p"] < 1e-4
    assert errors["c103 with true V_oc(SOC) (conducting)"] < 0.03  # battery current d I, not I
    assert errors["c103 with nominal V_bat (conducting)"] < 0.15  # SOC-dependent voltage


def test_damage_violates_the_propeller_curves(damaged_segment, params) -> None:
    T = damaged_segment.truth
    eq = fdi_equations(T, params)
    after = damaged_segment.time >= DAMAGE_ONSET + 0.05
    before = (damaged_segment.time > 5.0) & (damaged_segment.time < DAMAGE_ONSET)
    for name in ("c93 C_t = CT(J_a)", "c95 C_p = CP(J_a)"):
        model, truth = eq[name]
        ratio = truth / model
        print(
            f"{name}: truth/model before {np.median(ratio[before]):.4f}, after {np.median(ratio[after]):.4f}"
        )
        assert abs(np.median(ratio[before]) - 1.0) < 0.01
        assert abs(np.median(ratio[after]) - (1.0 - DAMAGE)) < 0.01
    # the other propulsion equations still hold
    for name in ("c79 thrust = C_t rho n^2 D^4", "c94 P_p = C_p rho n^3 D^5", "c99 E_i = V_mot - I_mot R_m"):
        model, truth = eq[name]
        assert rel_rms(model[after], truth[after]) < 1e-8
