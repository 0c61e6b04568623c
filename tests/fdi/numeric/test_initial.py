"""Initial states fitted to the start of a log: the DC motor's true states recovered from its
mid-envelope defaults, a direction the window cannot show left at its prior."""

from __future__ import annotations

import numpy as np
import pytest

from fdi.errors import SolverError
from fdi.model import native_model_from_text
from fdi.mso import mso_sets
from fdi.numeric import ResidualBank
from fdi.numeric.initial import fit_initial_states
from fdi.resgen import residual_generator, residual_generators

from .simulate import dc_motor as simulate_dc_motor


def test_dc_motor_states_are_recovered(dc_motor) -> None:
    bank = ResidualBank(
        dc_motor, [g for s in mso_sets(dc_motor) for g in residual_generators(dc_motor, s) if g.valid]
    )
    dynamic = {n for n, _ in bank.state_order}
    assert dynamic and all(v in (0.0, 500.0) for v in bank.initial_states.values())  # mid-envelope
    t, sig = simulate_dc_motor(dict(dc_motor.symbolic.parameters))  # starts at I = 1 A, w = 50 rad/s
    fit = fit_initial_states(bank, t, sig, until=2.0)
    truth = {"I": 1.0, "w": 50.0}
    for key, value in fit.initial.items():
        assert value == pytest.approx(truth[key.split(".")[1]], rel=1e-4), key
    before = bank.run(t, sig).residuals
    after = fit.bank(bank).run(t, sig).residuals
    for n in dynamic:
        assert fit.rms_after[n] < 1e-4 * fit.rms_before[n]
        # over the whole log (the fit saw 2 s of 20), the residual is the model's own: zero
        assert np.abs(after[n]).max() < 1e-4 * np.abs(before[n]).max()


INTEGRATOR = """
name: integrator
variables:
  unknown: [{name: x, range: [-10, 10]}]
  measured: [y]
  input: [v]
derivatives: {dx: x}
equations:
  - {id: e1, eq: "dx = v"}
  - {id: e2, eq: "y = x"}
"""


def test_a_constant_offset_is_no_initial_state_error() -> None:
    """x' = v, y = x: a wrong x(0) only offsets the residual by a constant, which a tare
    removes; the fit cannot tell it from one and leaves x(0) at its prior."""
    m = native_model_from_text(INTEGRATOR)
    bank = ResidualBank(m, [residual_generator(m, ["d_x", "e1", "e2"], "e2")], backend="python")
    t = np.arange(0, 5, 0.01)
    v = np.cos(t)
    fit = fit_initial_states(bank, t, {"v": v, "y": 3.0 + np.sin(t)}, until=2.0)
    (key,) = fit.initial
    assert fit.initial[key] == pytest.approx(0.0, abs=1e-3)  # of a prior spread of 5: it stays


def test_a_window_too_short_is_refused(dc_motor) -> None:
    bank = ResidualBank(
        dc_motor, [g for s in mso_sets(dc_motor) for g in residual_generators(dc_motor, s) if g.valid]
    )
    t, sig = simulate_dc_motor(dict(dc_motor.symbolic.parameters))
    with pytest.raises(SolverError, match="at least 10 samples"):
        fit_initial_states(bank, t, sig, until=0.05)
