"""Observer-based residuals in the testbed (scenario ``fdi.observer``), on real JSBSim flights
of the Sec. V-C scenario (shortened to 25 s).

The heading generator ``r_s9_7`` integrates psi' = (q sin(phi) + r cos(phi)) / cos(theta) from
the gyros and compares it with the AHRS heading: open loop a gyro bias is a ramp. With the
designed gain it must (i) stay within its noise on a fault-free flight it was not designed on,
and (ii) keep, 1 s after a gyro-bias step, the share of the open-loop response that the
design's linearisation predicts.
"""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from fdi.errors import SolverError
from testbed.config import Observer, load_scenario
from testbed.errors import ScenarioError
from testbed.run.calibrate.calibration import read_calibration
from testbed.run.calibrate.observers import design_observers
from testbed.run.flights import fly_flight
from testbed.run.pipeline import calibrate_unit, unit_of
from testbed.run.unit import scenario_unit

ROOT = Path(__file__).resolve().parents[3]
POLICY = Observer(keep=0.5, at=1.0)


@pytest.fixture(scope="module")
def setup():
    base = load_scenario(ROOT / "scenarios" / "prop_blade.yaml")
    base = replace(
        base,
        truth=replace(base.truth, duration=25.0, faults=()),
        fdi=replace(base.fdi, observer=POLICY),
    )
    unit = scenario_unit(base, seed=1)
    flights = [fly_flight(base, unit, s) for s in (11, 12)]
    design = design_observers(unit, flights[0], POLICY)
    return base, unit, flights, design


def test_heading_observer_is_designed_and_holds_on_another_flight(setup) -> None:
    _, unit, flights, design = setup
    rep = design.residuals["r_s9_7"]
    assert rep.used, rep.reason
    assert rep.kept_1s >= POLICY.keep * (1 - 1e-3)
    assert rep.drift_closed < rep.drift_open / 3  # the bound on a constant rate error's effect
    closed = unit.with_observers(design.gains)
    other = flights[1]
    late = other.time > 10.0
    r_open = unit.evaluate(other)["r_s9_7"][late]
    r_obs = closed.evaluate(other)["r_s9_7"][late]
    # open loop the integrated heading keeps its initial error and the gyro biases' ramp
    assert np.ptp(r_obs) < np.ptp(r_open)
    assert abs(np.mean(r_obs[-200:]) - np.mean(r_obs[:200])) < 0.5 * abs(
        np.mean(r_open[-200:]) - np.mean(r_open[:200])
    )


def test_fault_retention_matches_the_linearised_prediction(setup) -> None:
    """A yaw-gyro bias of 0.02 rad/s from 15 s: the residual's change 1 s later, observer over
    open loop, against the design's prediction for fault s6 at the same time (+-0.1)."""
    from fdi.numeric.observer import Linearizer, fault_retention

    _, unit, flights, design = setup
    closed = unit.with_observers(design.gains)
    fl = flights[1]
    sig = fl.inputs(unit.bank.inputs)
    onset = 15.0
    step = np.where(fl.time >= onset, 0.02, 0.0)
    faulty = {"r_m": sig["r_m"] + step}
    k0 = int(np.searchsorted(fl.time, onset))
    k1 = int(np.searchsorted(fl.time, onset + 1.0))

    def change(u):
        r0 = u.evaluate(fl)["r_s9_7"]
        r1 = u.evaluate(fl, signals=faulty)["r_s9_7"]
        return float(np.mean((r1 - r0)[k1 - 5 : k1 + 5]))

    kept = change(closed) / change(unit)
    plan = next(p for p in closed.bank.plans if p.name == "r_s9_7")
    states = closed.bank.states(fl.time, sig, only=["r_s9_7"])["r_s9_7"]
    # the observer plan with zero gains is the open loop
    lin = Linearizer(unit.model, plan)(
        {**unit.bank.parameters, **dict.fromkeys(closed.bank.gains, 0.0)},
        {i: float(sig[i][k0]) for i in plan.inputs},
        [float(states[s][k0]) for s in plan.states],
    )
    predicted = fault_retention(lin, np.array(design.residuals["r_s9_7"].gain), (1.0,))["s6"][0]
    assert kept == pytest.approx(predicted, abs=0.1)
    assert 0.3 < kept < 1.0


def test_calibration_keeps_the_gains_and_unit_of_applies_them(setup) -> None:
    base, unit, flights, _ = setup
    cal, calibrated = calibrate_unit(unit, flights, base.fdi.thresholds, key="test", observer=POLICY)
    assert cal.observers is not None and cal.observers.used
    back = read_calibration(cal.to_json())
    assert back.to_json()["observers"] == cal.to_json()["observers"]
    assert back.observers is not None and back.observers.gains == cal.observers.gains
    again = unit_of(unit, back)
    assert again.bank.gains == calibrated.bank.gains
    assert any(v != 0.0 for v in again.bank.gains.values())
    assert again.bank._c is None or again.bank._c.so_path == unit.bank._c.so_path  # not recompiled


def test_a_unit_without_observers_refuses_gains(setup) -> None:
    base, _, _, design = setup
    plain = scenario_unit(replace(base, fdi=replace(base.fdi, observer=None)), seed=1)
    assert not plain.bank.observers
    with pytest.raises(SolverError, match="without observers"):
        plain.with_observers(design.gains)


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("observer: {keep: 1.5}", "keep"),
        ("observer: {kep: 0.5}", "keep"),
        ("observer: {at: -1}", "at"),
    ],
)
def test_bad_observer_section_is_refused(tmp_path, text, message) -> None:
    src = (ROOT / "scenarios" / "prop_blade.yaml").read_text(encoding="utf-8")
    path = tmp_path / "bad.yaml"
    path.write_text(src.replace("  integrator: rk4\n", f"  integrator: rk4\n  {text}\n"), encoding="utf-8")
    with pytest.raises(ScenarioError, match=message) as err:
        load_scenario(path)
    assert "observer" in str(err.value) and "bad.yaml" in str(err.value)
