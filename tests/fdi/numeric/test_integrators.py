"""The integrators against exact solutions: order of accuracy, stiffness, backends agree."""

from __future__ import annotations

import numpy as np
import pytest

from fdi.model import native_model_from_text
from fdi.mso import mso_sets
from fdi.numeric import FLAG_NONFINITE, FLAG_STEP, ResidualBank
from fdi.numeric.pyback import INTEGRATORS
from fdi.resgen import residual_generator, residual_generators

from . import simulate

LAG = """
name: lag
parameters: {values: {a: 1.0}}
variables:
  unknown: [{name: x, range: [-10, 10]}]
  measured: [y]
  input: [u]
  parameter: [a]
derivatives: {dx: x}
equations:
  - {id: e1, eq: "dx = -a*(x - u)", fault: true}
  - {id: e2, eq: "y = x", fault: true}
"""


@pytest.fixture(scope="module")
def lag():
    m = native_model_from_text(LAG)
    return m, residual_generator(m, ["e1", "e2", "d_x"], "e2")


@pytest.fixture(params=["python", "c"])
def backend(request):
    if request.param == "c":
        from fdi.numeric.cback import compiler_available

        if not compiler_available():
            pytest.skip("no C compiler")
    return request.param


def lag_exact(t: np.ndarray, a: float, x0: float) -> np.ndarray:
    """x' = -a (x - sin t), x(0) = x0, solved by hand."""
    c = a / (1.0 + a * a)
    return np.exp(-a * t) * x0 + c * (a * np.sin(t) - np.cos(t) + np.exp(-a * t))


def lag_error(lag, integrator: str, h: float, backend: str, a: float = 1.0) -> float:
    m, g = lag
    t = np.arange(0.0, 5.0 + 1e-9, h)
    x = lag_exact(t, a, 0.5)
    bank = ResidualBank(
        m, [g], parameters={"a": a}, integrator=integrator, initial={"x": 0.5}, backend=backend
    )
    res = bank.run(t, {"u": np.sin(t), "y": x})
    return float(np.max(np.abs(res[bank.names[0]])))


@pytest.mark.parametrize(
    ("integrator", "order"), [("euler", 1), ("backward-euler", 1), ("trapezoidal", 2), ("rk4", 4)]
)
def test_order_of_accuracy(lag, integrator, order, backend) -> None:
    """Halving the sample period divides the global error by 2^order."""
    e1 = lag_error(lag, integrator, 0.04, backend)
    e2 = lag_error(lag, integrator, 0.02, backend)
    assert e2 > 1e-13  # above round-off, so the ratio means something
    ratio = e1 / e2
    assert 0.8 * 2**order < ratio < 1.25 * 2**order, (integrator, e1, e2, ratio)


@pytest.mark.parametrize("implicit", ["trapezoidal", "backward-euler"])
def test_stiff_lag_needs_an_implicit_rule(lag, implicit, backend) -> None:
    """a h = 10: Euler (|1 - ah| = 9) and RK4 (R(-10) = 291) blow up; the implicit rules do not."""
    m, g = lag
    a, h = 1000.0, 0.01
    t = np.arange(0.0, 5.0 + 1e-9, h)
    x = lag_exact(t, a, 0.0)
    for integ in ("euler", "rk4"):
        res = ResidualBank(
            m, [g], parameters={"a": a}, integrator=integ, initial={"x": 0.0}, backend=backend
        ).run(t, {"u": np.sin(t), "y": x})
        r, fl = res[res.names[0]], res.flags[res.names[0]]
        assert (fl & FLAG_NONFINITE).any() or np.nanmax(np.abs(r)) > 1e6, integ
    res = ResidualBank(
        m, [g], parameters={"a": a}, integrator=implicit, initial={"x": 3.0}, backend=backend
    ).run(t, {"u": np.sin(t), "y": x})
    r, fl = res[res.names[0]], res.flags[res.names[0]]
    assert not fl.any()
    assert np.abs(r[t > 0.5]).max() < 1e-4  # the wrong initial value is forgotten, no blow-up
    assert res.stats["implicit_step_failures"] == 0


def test_stiff_dc_motor(dc_motor, backend) -> None:
    """The FDT electric motor with L = 1e-4 H: an electrical time constant of 29 us at 100 Hz."""
    p = dict(dc_motor.symbolic.parameters, L=1e-4)
    t, sig = simulate.dc_motor(p, t_end=10.0, method="Radau")
    gens = [g for s in mso_sets(dc_motor) for g in residual_generators(dc_motor, s) if g.valid]
    stiff = [g for g in gens if "I" in g.dynamic]
    assert stiff
    x0 = {"I": 1.0, "w": 50.0}
    # electrical mode -(R + Ka w)/L = -3.5e4 1/s, h l = -350: backward Euler damps it at once
    # (R = 1/351); the trapezoidal rule keeps it ringing at -174/176 = -0.989 per sample
    for integ, settle in (("backward-euler", 0.1), ("trapezoidal", 6.0)):
        res = ResidualBank(dc_motor, stiff, parameters=p, integrator=integ, initial=x0, backend=backend).run(
            t, sig
        )
        for n in res.names:
            assert not res.flags[n].any(), (integ, n)
            assert np.abs(res[n][t > settle]).max() < 1e-3 * np.abs(sig["V"]).max(), (integ, n)
    euler = ResidualBank(dc_motor, stiff, parameters=p, integrator="euler", initial=x0, backend=backend)
    bad = euler.run(t, sig)
    assert any((bad.flags[n] & FLAG_NONFINITE).any() or np.nanmax(np.abs(bad[n])) > 1e3 for n in bad.names)


@pytest.mark.parametrize("integrator", INTEGRATORS)
def test_c_and_python_backends_agree(three_tank, pd_mass_fixed, integrator) -> None:
    from fdi.numeric.cback import compiler_available

    if not compiler_available():
        pytest.skip("no C compiler")
    for model in (three_tank, pd_mass_fixed):
        gens = [g for s in mso_sets(model) for g in residual_generators(model, s) if g.valid]
        t, sig = simulate.three_tank(model.symbolic.parameters) if model is three_tank else _pd(model)
        rng = np.random.default_rng(3)
        noisy = {k: v + 0.01 * rng.standard_normal(len(v)) for k, v in sig.items()}
        a = ResidualBank(model, gens, integrator=integrator, backend="c").run(t, noisy)
        b = ResidualBank(model, gens, integrator=integrator, backend="python").run(t, noisy)
        for n in a.names:
            scale = 1.0 + np.abs(b[n]).max()
            np.testing.assert_allclose(a[n], b[n], rtol=0, atol=1e-9 * scale, err_msg=n)
            np.testing.assert_array_equal(a.flags[n], b.flags[n])


def _pd(model):
    return simulate.pd_mass(model.symbolic.parameters)


@pytest.mark.parametrize("integrator", INTEGRATORS)
def test_batch_and_streaming_agree(three_tank, integrator, backend) -> None:
    gens = [g for s in mso_sets(three_tank) for g in residual_generators(three_tank, s) if g.valid]
    t, sig = simulate.three_tank(three_tank.symbolic.parameters)
    t, sig = t[:400], {k: v[:400] for k, v in sig.items()}
    bank = ResidualBank(three_tank, gens, integrator=integrator, backend=backend)
    batch = bank.run(t, sig)
    stream = bank.stream()
    rows = np.array([stream.step(tk, {k: sig[k][i] for k in sig})[0] for i, tk in enumerate(t)]).T
    for i, n in enumerate(bank.names):
        np.testing.assert_allclose(rows[i], batch[n], rtol=0, atol=1e-9)


def test_failed_implicit_step_is_flagged(backend) -> None:
    """x' = -sqrt(x) from x = 1 with h = 10: x1 = 1 - 5 - 5 sqrt(x1) has no real root."""
    m = native_model_from_text(
        """
name: no_root
variables:
  unknown: [{name: x, range: [0, 100]}]
  measured: [y]
derivatives: {dx: x}
equations:
  - {id: e1, eq: "dx = -sqrt(x)"}
  - {id: e2, eq: "y = x"}
"""
    )
    g = residual_generator(m, ["e1", "e2", "d_x"], "e2")
    t = 10.0 * np.arange(6.0)
    y = np.full(6, 0.25)
    res = ResidualBank(m, [g], integrator="trapezoidal", initial={"x": 1.0}, backend=backend).run(t, {"y": y})
    r, fl = res[res.names[0]], res.flags[res.names[0]]
    assert fl[0] == 0 and all(f & FLAG_STEP for f in fl[1:])  # every step fails, and says so
    np.testing.assert_allclose(r, y - 1.0)  # the state kept its previous value
    assert res.stats["implicit_step_failures"] == 5


def test_scenario_integrators_match_the_bank() -> None:
    from testbed.config import INTEGRATORS as SCENARIO_INTEGRATORS

    assert SCENARIO_INTEGRATORS == INTEGRATORS
