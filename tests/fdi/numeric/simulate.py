"""Consistent test data: the textbook models simulated from their own equations with scipy.

The right-hand sides are written out by hand from the model files (independently of
fdi.numeric), integrated with solve_ivp at tight tolerances, sampled at 100 Hz.
"""

from __future__ import annotations

import numpy as np
from scipy.integrate import solve_ivp

T_END, RATE = 20.0, 100.0


def motor_voltage(t):
    """The DC motor's input voltage [V]."""
    return 6.0 + np.sin(0.7 * t) + 0.5 * np.sin(2.3 * t)


def motor_load(t):
    """The DC motor's load torque [N m]."""
    return 0.02 + 0.01 * np.sin(0.3 * t)


def dc_motor(
    params: dict[str, float],
    *,
    fault_e1: float = 0.0,
    t_fault: float = 10.0,
    t_end: float = T_END,
    method: str = "DOP853",
    r_after: float | None = None,
) -> tuple[np.ndarray, dict]:
    """V = I R + L dI + Ka I w (+ fault), Tm = Ka I^2, J dw = T - b w, T = Tm - Tl.

    ``method="Radau"`` for a stiff motor (small L); ``r_after``: the winding resistance from
    ``t_fault`` on (a parameter fault).
    """
    Ka, b, R, J, L = (params[k] for k in ("Ka", "b", "R", "J", "L"))
    volt, load = motor_voltage, motor_load

    def f(t, x):
        i, w = x
        fault = fault_e1 if t >= t_fault else 0.0
        r = r_after if (r_after is not None and t >= t_fault) else R
        di = (volt(t) - r * i - Ka * i * w - fault) / L
        dw = (Ka * i * i - load(t) - b * w) / J
        return [di, dw]

    t = np.arange(0.0, t_end + 1e-9, 1.0 / RATE)
    sol = solve_ivp(
        f, (0.0, t_end), [1.0, 50.0], t_eval=t, rtol=1e-11, atol=1e-12, method=method, max_step=0.01
    )
    i, w = sol.y
    T = Ka * i**2 - load(t)
    return t, {"V": volt(t), "yi": i, "yw": w, "yT": T}


def pd_mass(params: dict[str, float]) -> tuple[np.ndarray, dict]:
    """dv = F/m, F = -kP v - kD dv  =>  dv = -kP v/(m + kD); sensors on v and F."""
    m, kP, kD = (params[k] for k in ("m", "kP", "kD"))
    t = np.arange(0.0, T_END + 1e-9, 1.0 / RATE)
    lam = kP / (m + kD)
    v = 3.0 * np.exp(-lam * t)
    F = -kP * v + kD * lam * v
    return t, {"y_v": v, "y_F": F}


def three_tank(
    params: dict[str, float], *, fault_e5: float = 0.0, t_fault: float = 10.0
) -> tuple[np.ndarray, dict]:
    Rv1, Rv2, Rv3, C1, C2, C3 = (params[k] for k in ("Rv1", "Rv2", "Rv3", "CT1", "CT2", "CT3"))

    def q0(t):
        return 1.0 + 0.3 * np.sin(0.5 * t)

    def f(t, p):
        p1, p2, p3 = p
        q1, q2, q3 = (p1 - p2) / Rv1, (p2 - p3) / Rv2, p3 / Rv3
        fault = fault_e5 if t >= t_fault else 0.0
        return [(q0(t) - q1) / C1, (q1 - q2) / C2 + fault, (q2 - q3) / C3]

    t = np.arange(0.0, T_END + 1e-9, 1.0 / RATE)
    sol = solve_ivp(
        f, (0.0, T_END), [3.0, 2.0, 1.0], t_eval=t, rtol=1e-11, atol=1e-12, method="DOP853", max_step=0.01
    )
    p1, p2, p3 = sol.y
    return t, {"y1": p1, "y2": (p2 - p3) / Rv2, "y3": q0(t)}
