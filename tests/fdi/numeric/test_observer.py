"""Observer-based residual generators against hand-derived observers and closed-form designs."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from fdi.errors import SolverError
from fdi.model import native_model_from_text
from fdi.mso import mso_sets
from fdi.numeric import ResidualBank
from fdi.numeric.ir import build_plan
from fdi.numeric.observer import (
    design_observer,
    fault_retention,
    gain_name,
    kalman_gain,
    linearize,
    observer_plan,
)
from fdi.resgen import residual_generator, residual_generators
from fdi.testing.cdriver import compiler

needs_cc = pytest.mark.skipif(compiler() is None, reason="no C compiler")

HEADING = """
variables: {unknown: [psi, r], measured: [ypsi, yr]}
derivatives: {dpsi: psi}
equations:
  - {id: e1, eq: "dpsi = r"}
  - {id: e2, eq: "yr = r", fault: true}
  - {id: e3, eq: "ypsi = psi", fault: true}
"""
"""A heading integrated from a rate gyro, checked by a compass: an open-loop drift."""

POSITION = """
variables: {unknown: [p, v, a], measured: [yp, ya]}
derivatives: {dp: p, dv: v}
equations:
  - {id: e1, eq: "dp = v"}
  - {id: e2, eq: "dv = a"}
  - {id: e3, eq: "ya = a", fault: true}
  - {id: e4, eq: "yp = p", fault: true}
"""
"""Position from a double-integrated accelerometer, checked by a position fix."""


@pytest.fixture(scope="module")
def heading():
    m = native_model_from_text(HEADING)
    g = residual_generator(m, m.equation_names, "e3")
    return m, g, build_plan(m, g, name="r_psi")


def test_linearisation_of_the_heading_generator(heading) -> None:
    m, _g, plan = heading
    lin = linearize(m, plan, {}, {"ypsi": 0.3, "yr": 0.01}, [0.2])
    # dpsi = yr, r = ypsi - psi: A = 0, H = -1; a gyro fault moves psi' by 1, a compass fault r by 1
    np.testing.assert_allclose(lin.A, [[0.0]], atol=1e-9)
    np.testing.assert_allclose(lin.H, [-1.0], atol=1e-9)
    assert lin.faults == ("e2", "e3")
    np.testing.assert_allclose(lin.E, [[1.0, 0.0]], atol=1e-9)
    np.testing.assert_allclose(lin.F, [0.0, 1.0], atol=1e-9)


def test_heading_design_is_the_hand_solved_one(heading) -> None:
    """Scalar Riccati: P = sqrt(q R), K = -sqrt(q / R), closed-loop pole a = sqrt(q / R).
    A compass step decays as exp(-a t), so keeping half of it at 5 s gives a = ln 2 / 5; a
    gyro step is kept by (1 - exp(-a t)) / (a t)."""
    m, _g, plan = heading
    lin = linearize(m, plan, {}, {"ypsi": 0.0, "yr": 0.0}, [0.0])
    q, R = 4e-3, 1e-2
    np.testing.assert_allclose(kalman_gain(lin.A, lin.H, np.array([[q]]), R), [-math.sqrt(q / R)], rtol=1e-9)
    d = design_observer(lin, noise=1e-4, keep=0.5, at=5.0)
    assert d.use
    # the bisection stops within 0.1 % of the strongest gain, on the side that keeps half
    np.testing.assert_allclose(d.gain, [-math.log(2.0) / 5.0], rtol=2e-3)
    a = -d.gain[0]
    assert a <= math.log(2.0) / 5.0
    np.testing.assert_allclose([p.real for p in d.closed_poles], [-a], rtol=1e-9)
    for t, kept in zip(d.times, zip(*d.retention.values(), strict=True), strict=True):
        gyro, compass = kept
        np.testing.assert_allclose(gyro, (1 - math.exp(-a * t)) / (a * t), rtol=1e-7)
        np.testing.assert_allclose(compass, math.exp(-a * t), rtol=1e-7)
    assert d.retention["e3"][1] >= 0.5
    assert d.drift_open == pytest.approx(60.0)  # a unit rate error, integrated for 60 s
    assert d.drift_closed == pytest.approx((1 - math.exp(-60 * a)) / a, rel=1e-7)


@pytest.mark.parametrize("backend", ["python", pytest.param("c", marks=needs_cc)])
def test_heading_observer_residual_is_the_analytic_innovation(heading, backend) -> None:
    """A gyro bias b from t = 0: open loop r = -b t, with the observer r = -b (1 - e^{-a t}) / a."""
    m, g, _plan = heading
    a, b = 0.2, 0.01
    t = np.arange(0.0, 30.0, 0.02)
    sig = {"ypsi": np.zeros_like(t), "yr": np.full_like(t, b)}
    bank = ResidualBank(
        m, [g], names=["r_psi"], initial={"psi": 0.0}, observers={"r_psi": [-a]}, backend=backend
    )
    np.testing.assert_allclose(bank.run(t, sig)["r_psi"], -b * (1 - np.exp(-a * t)) / a, rtol=0, atol=1e-12)
    open_loop = ResidualBank(m, [g], names=["r_psi"], initial={"psi": 0.0}, backend=backend)
    np.testing.assert_allclose(open_loop.run(t, sig)["r_psi"], -b * t, rtol=0, atol=1e-12)


def test_double_integrator_gain_is_the_textbook_one() -> None:
    """x'' = w, y = x + v, Q = diag(q, 0) on (v, p): K = (sqrt(q/R), sqrt(2) (q/R)^(1/4)) for the
    innovation y - p, closed-loop natural frequency (q/R)^(1/4) at damping 1/sqrt(2)."""
    m = native_model_from_text(POSITION)
    g = residual_generator(m, m.equation_names, "e4")
    plan = build_plan(m, g, name="r_p")
    lin = linearize(m, plan, {}, {"yp": 0.0, "ya": 0.0}, [0.0, 0.0])
    q, R = 0.3, 0.02
    states = list(lin.states)
    Q = np.zeros((2, 2))
    Q[states.index("v"), states.index("v")] = q
    K = kalman_gain(lin.A, lin.H, Q, R)
    w = (q / R) ** 0.25
    # r = yp - p: H = -1 on p, so the gains are negative
    assert K[states.index("v")] == pytest.approx(-math.sqrt(q / R), rel=1e-9)
    assert K[states.index("p")] == pytest.approx(-math.sqrt(2.0) * w, rel=1e-9)
    poles = np.linalg.eigvals(lin.A - K.reshape(-1, 1) @ lin.H.reshape(1, -1))
    np.testing.assert_allclose(np.abs(poles), [w, w], rtol=1e-9)
    np.testing.assert_allclose(-poles.real / np.abs(poles), [2**-0.5] * 2, rtol=1e-9)


def test_stable_open_loop_stays_open_loop(dc_motor) -> None:
    g = next(g for s in mso_sets(dc_motor) for g in residual_generators(dc_motor, s) if g.name == "r_e6_4")
    plan = build_plan(dc_motor, g, name="r_w")
    lin = linearize(dc_motor, plan, dc_motor.symbolic.parameters, {"yw": 50.0, "yT": 0.1, "V": 6.0}, [50.0])
    assert lin.A[0, 0] == pytest.approx(
        -dc_motor.symbolic.parameters["b"] / dc_motor.symbolic.parameters["J"]
    )
    d = design_observer(lin, noise=1e-4)
    assert not d.use and "stable" in d.reason
    assert d.gain == (0.0,)


def test_undetectable_drift_is_refused() -> None:
    """A mode the residual does not see cannot be stabilised by any injection."""
    with pytest.raises(SolverError, match="not detectable"):
        kalman_gain(np.zeros((2, 2)), np.array([1.0, 0.0]), np.eye(2), 1.0)


def _motor_generator(dc_motor):
    return next(g for s in mso_sets(dc_motor) for g in residual_generators(dc_motor, s) if g.name == "r_e5_6")


@pytest.mark.parametrize("backend", ["python", pytest.param("c", marks=needs_cc)])
def test_dc_motor_observer_matches_the_hand_written_one(dc_motor, backend) -> None:
    """FDT's electric motor, generator of e5 (current sensor) with states I and w: the bank's
    observer against ``I' = f_I - K_I r``, ``w' = f_w - K_w r`` written out by hand, both
    driven by the same (biased) sensor signals."""
    p = dc_motor.symbolic.parameters
    Ka, b, R, J, L = (p[k] for k in ("Ka", "b", "R", "J", "L"))
    g = _motor_generator(dc_motor)

    from . import simulate

    volt, load = simulate.motor_voltage, simulate.motor_load

    def truth(t, x):
        i, w = x
        return [(volt(t) - R * i - Ka * i * w) / L, (Ka * i * i - load(t) - b * w) / J]

    sol = solve_ivp(truth, (0, 10), [1.0, 50.0], rtol=1e-12, atol=1e-12, dense_output=True, method="DOP853")
    bias = 0.05

    def yi(t):
        return sol.sol(t)[0] + bias

    def yT(t):
        return Ka * sol.sol(t)[0] ** 2 - load(t)

    e5 = dc_motor.symbolic.residual("e5")
    sign = float(e5.subs({s: (1.0 if str(s) == "yi" else 0.0) for s in e5.free_symbols}))
    assert abs(sign) == 1.0
    k = {"I": -4.0, "w": 30.0}

    def observer(t, x):
        i, w = x
        r = sign * (yi(t) - i)
        return [(volt(t) - R * i - Ka * i * w) / L - k["I"] * r, (yT(t) - b * w) / J - k["w"] * r]

    x0 = {"I": 0.5, "w": 40.0}
    t = np.arange(0.0, 10.0 + 1e-9, 0.002)
    ref = solve_ivp(observer, (0, 10), [x0["I"], x0["w"]], t_eval=t, rtol=1e-12, atol=1e-12, method="DOP853")
    r_hand = sign * (yi(t) - ref.y[0])
    bank = ResidualBank(
        dc_motor,
        [g],
        names=["r_i"],
        initial=x0,
        observers={"r_i": [k[s] for s in g.dynamic]},
        backend=backend,
    )
    r = bank.run(t, {"V": volt(t), "yi": yi(t), "yT": yT(t), "yw": sol.sol(t)[1]})["r_i"]
    np.testing.assert_allclose(r, r_hand, rtol=0, atol=2e-7)
    # the injection pulls the states onto the measurements: the innovation settles at the bias's
    # steady-state share, where the open loop keeps its initial-state error for ever
    assert abs(r[-1]) < bias


@needs_cc
def test_backends_and_streaming_agree_and_gains_never_recompile(dc_motor) -> None:
    g = _motor_generator(dc_motor)
    from . import simulate

    t, sig = simulate.dc_motor(dc_motor.symbolic.parameters, fault_e1=0.5, t_end=8.0)
    obs = {"r_i": [-4.0 if s == "I" else 30.0 for s in g.dynamic]}
    c = ResidualBank(dc_motor, [g], names=["r_i"], observers=obs, backend="c")
    py = ResidualBank(dc_motor, [g], names=["r_i"], observers=obs, backend="python")
    rc, rp = c.run(t, sig)["r_i"], py.run(t, sig)["r_i"]
    np.testing.assert_allclose(rc, rp, rtol=0, atol=1e-9 * (1 + np.abs(rp).max()))
    for bank, ref in ((c, rc), (py, rp)):
        s = bank.stream()
        streamed = np.array(
            [s.step(float(tk), {k: float(v[i]) for k, v in sig.items()})[0][0] for i, tk in enumerate(t)]
        )
        np.testing.assert_allclose(streamed, ref, rtol=0, atol=1e-12 * (1 + np.abs(ref).max()))
    # zero gains: the states are the open loop's, so the residual is too, bit for bit
    zero = c.with_gains({"r_i": [0.0, 0.0]})
    assert zero._c.so_path == c._c.so_path
    open_loop = ResidualBank(dc_motor, [g], names=["r_i"], backend="c")
    assert zero.run(t, sig)["r_i"].tobytes() == open_loop.run(t, sig)["r_i"].tobytes()
    # a parameter change keeps the gains
    moved = c.with_parameters({"R": 1.1})
    assert moved.gains == c.gains
    py_moved = py.with_parameters({"R": 1.1})
    np.testing.assert_allclose(moved.run(t, sig)["r_i"], py_moved.run(t, sig)["r_i"], rtol=0, atol=1e-9 * 10)
    assert gain_name("r_i", "I") in c.gains and "K__r_i__I" not in c.used_parameters


def test_observer_errors(dc_motor, heading) -> None:
    g = _motor_generator(dc_motor)
    with pytest.raises(SolverError, match="2 finite gains"):
        ResidualBank(dc_motor, [g], names=["r_i"], observers={"r_i": [1.0]}, backend="python")
    with pytest.raises(SolverError, match=r"unknown residual 'r_j'.*r_i"):
        ResidualBank(dc_motor, [g], names=["r_i"], observers={"r_j": [1.0, 2.0]}, backend="python")
    bank = ResidualBank(dc_motor, [g], names=["r_i"], observers={"r_i": [1.0, 2.0]}, backend="python")
    with pytest.raises(SolverError, match="not which residuals"):
        bank.with_gains({})
    m = native_model_from_text(
        "variables: {unknown: [x], measured: [y1, y2]}\n"
        'equations: [{id: e1, eq: "y1 = 2*x"}, {id: e2, eq: "y2 = x + 1"}]\n'
    )
    static = build_plan(m, residual_generator(m, ["e1", "e2"], "e2"))
    with pytest.raises(SolverError, match="no dynamic states"):
        observer_plan(static)


def test_retention_is_nan_where_a_fault_does_not_reach_the_residual(heading) -> None:
    m, _g, plan = heading
    lin = linearize(m, plan, {}, {"ypsi": 0.0, "yr": 0.0}, [0.0])
    from dataclasses import replace

    cut = replace(lin, E=np.zeros_like(lin.E))  # the gyro fault no longer enters
    ret = fault_retention(cut, np.array([-0.1]))
    assert math.isnan(ret["e2"][0]) and ret["e3"][0] == pytest.approx(math.exp(-0.1), rel=1e-9)


@needs_cc
def test_exported_c_runs_the_observer(dc_motor, tmp_path) -> None:
    """The standalone export carries the gains in its parameter table and gives the bank's numbers."""
    import subprocess

    from fdi.testing.cdriver import write_log

    from . import simulate
    from .test_export import _build

    g = _motor_generator(dc_motor)
    t, sig = simulate.dc_motor(dc_motor.symbolic.parameters, fault_e1=0.5, t_end=5.0)
    bank = ResidualBank(
        dc_motor, [g], names=["r_i"], observers={"r_i": [-4.0 if s == "I" else 30.0 for s in g.dynamic]}
    )
    ref = bank.run(t, sig, backend="python")["r_i"]
    exe = _build(tmp_path, bank)
    write_log(tmp_path / "in.bin", t, np.array([sig[k] for k in bank.program.inputs]).T)
    proc = subprocess.run(
        [str(exe), str(tmp_path / "in.bin"), str(tmp_path / "out.bin")], capture_output=True
    )
    assert proc.returncode == 0
    raw = np.frombuffer((tmp_path / "out.bin").read_bytes(), dtype=np.uint8).reshape(len(t), 9)
    r = raw[:, :8].copy().view("<f8").ravel()
    np.testing.assert_allclose(r, ref, rtol=0, atol=1e-9 * (1 + np.abs(ref).max()))
    assert "K__r_i__I" in (tmp_path / "residual_bank.c").read_text()


@pytest.mark.parametrize("backend", ["python", pytest.param("c", marks=needs_cc)])
def test_bank_states_are_the_integrated_ones(heading, backend) -> None:
    """psi(t) of the observer driven by a gyro bias b: psi = b (1 - e^{-a t}) / a from psi(0) = 0."""
    m, g, _plan = heading
    a, b = 0.2, 0.01
    t = np.arange(0.0, 10.0, 0.02)
    sig = {"ypsi": np.zeros_like(t), "yr": np.full_like(t, b)}
    bank = ResidualBank(
        m, [g], names=["r_psi"], initial={"r_psi.psi": 0.0}, observers={"r_psi": [-a]}, backend=backend
    )
    psi = bank.states(t, sig)["r_psi"]["psi"]
    np.testing.assert_allclose(psi, b * (1 - np.exp(-a * t)) / a, rtol=0, atol=1e-12)
    np.testing.assert_allclose(bank.run(t, sig)["r_psi"], -psi, rtol=0, atol=1e-15)


@pytest.mark.parametrize("backend", ["python", pytest.param("c", marks=needs_cc)])
def test_with_initial_restarts_the_states_without_compiling(heading, backend) -> None:
    m, g, _plan = heading
    t = np.arange(0.0, 5.0, 0.02)
    sig = {"ypsi": np.full_like(t, 0.3), "yr": np.zeros_like(t)}
    bank = ResidualBank(m, [g], names=["r_psi"], initial={"psi": 0.0}, backend=backend)
    moved = bank.with_initial({"r_psi.psi": 0.3})
    np.testing.assert_allclose(bank.run(t, sig)["r_psi"], 0.3, atol=1e-12)  # open loop keeps the error
    np.testing.assert_allclose(moved.run(t, sig)["r_psi"], 0.0, atol=1e-12)
    np.testing.assert_allclose(moved.states(t, sig)["r_psi"]["psi"], 0.3, atol=1e-12)
    np.testing.assert_allclose(bank.states(t, sig)["r_psi"]["psi"], 0.0, atol=1e-12)
    if backend == "c":
        assert moved._c.so_path == bank._c.so_path
    with pytest.raises(SolverError, match="no state 'phi'"):
        bank.with_initial({"phi": 1.0})


@needs_cc
def test_a_dropped_out_measurement_injects_nothing(heading) -> None:
    """NaN compass samples: zero gains give the open loop's numbers bit for bit, and a designed
    observer carries on open loop through the gap and tracks again after it."""
    m, g, _plan = heading
    t = np.arange(0.0, 20.0, 0.02)
    ypsi = np.full_like(t, 0.2)
    ypsi[(t > 5.0) & (t < 6.0)] = np.nan
    sig = {"ypsi": ypsi, "yr": np.zeros_like(t)}
    open_loop = ResidualBank(m, [g], names=["r_psi"], initial={"psi": 0.0}, backend="c")
    zero = ResidualBank(
        m, [g], names=["r_psi"], initial={"psi": 0.0}, observers={"r_psi": [0.0]}, backend="c"
    )
    assert zero.run(t, sig)["r_psi"].tobytes() == open_loop.run(t, sig)["r_psi"].tobytes()
    for backend in ("c", "python"):
        obs = ResidualBank(
            m, [g], names=["r_psi"], initial={"psi": 0.0}, observers={"r_psi": [-0.5]}, backend=backend
        )
        r = obs.run(t, sig)["r_psi"]
        gap = (t > 5.0) & (t < 6.0)
        assert np.all(np.isnan(r[gap])) and np.all(np.isfinite(r[~gap]))
        assert abs(r[-1]) < 1e-3  # tracking again


@needs_cc
def test_observer_kernels_are_keyed_by_position(heading) -> None:
    """Two copies of one generator under swapped names, an observer on one name: each bank's
    kernel is its own (C agrees with the reference backend)."""
    m, g, _plan = heading
    g2 = g
    t = np.arange(0.0, 10.0, 0.02)
    sig = {"ypsi": np.full_like(t, 0.1), "yr": np.full_like(t, 0.01)}
    for names in (["a", "b"], ["b", "a"]):
        kw = {"names": names, "initial": {"psi": 0.0}, "observers": {"a": [-0.3]}}
        c = ResidualBank(m, [g, g2], backend="c", **kw).run(t, sig)
        py = ResidualBank(m, [g, g2], backend="python", **kw).run(t, sig)
        for n in names:
            np.testing.assert_allclose(c[n], py[n], rtol=0, atol=1e-12)


@pytest.mark.parametrize("backend", ["python", pytest.param("c", marks=needs_cc)])
def test_with_initial_precedence_is_the_same_on_both_backends(heading, backend) -> None:
    m, g, _plan = heading
    t = np.arange(0.0, 1.0, 0.02)
    sig = {"ypsi": np.zeros_like(t), "yr": np.zeros_like(t)}
    bank = ResidualBank(m, [g], names=["r_psi"], initial={"r_psi.psi": 5.0}, backend=backend)
    later = bank.with_initial({"psi": 3.0})  # a plain name given later wins
    np.testing.assert_allclose(later.states(t, sig)["r_psi"]["psi"], 3.0)
    np.testing.assert_allclose(later.run(t, sig)["r_psi"], -3.0)
    again = later.with_initial({"psi": 1.0, "r_psi.psi": 2.0})  # the residual's own entry wins
    np.testing.assert_allclose(again.run(t, sig)["r_psi"], -2.0)


def test_linearising_outside_the_domain_is_a_solver_error() -> None:
    m = native_model_from_text(
        """
variables: {unknown: [x], measured: [y, u]}
derivatives: {dx: x}
equations:
  - {id: e1, eq: "dx = u"}
  - {id: e2, eq: "y = sqrt(x)", fault: true}
"""
    )
    g = residual_generator(m, m.equation_names, "e2")
    plan = build_plan(m, g)
    with pytest.raises(SolverError, match="not defined at this operating point"):
        linearize(m, plan, {}, {"y": 1.0, "u": 0.0}, [-1.0])


def test_observable_kalman_gain_designs_the_seen_part_only() -> None:
    """A double integrator seen through its position, plus an integrator the residual never
    sees: the full Riccati design has no stabilising solution, the observable one gives the
    textbook gains on (v, p) and zero on the unseen state."""
    from fdi.numeric.observer import observable_kalman_gain, observable_subspace

    A = np.zeros((3, 3))
    A[1, 0] = 1.0  # p' = v; v' = w; z' = 0 unseen
    H = np.array([0.0, -1.0, 0.0])
    q, R = 0.3, 0.02
    Q = np.diag([q, 0.0, 1.0])
    with pytest.raises(SolverError, match="not detectable"):
        kalman_gain(A, H, Q, R)
    V = observable_subspace(A, H)
    assert V.shape == (3, 2) and np.allclose(V[2], 0.0)
    K = observable_kalman_gain(A, H, Q, R)
    w = (q / R) ** 0.25
    np.testing.assert_allclose(K, [-math.sqrt(q / R), -math.sqrt(2.0) * w, 0.0], rtol=1e-9, atol=1e-12)
