"""Initial states fitted to a flight's first seconds (``thresholds.sequential.initial_fit``), on a
JSBSim flight of the Sec. V-C scenario in calm air, with white sensor noise and no turn-on
biases, the unit's parameters exact: the bank's default airspeed state is 20 m/s (the middle of
its envelope) for an aircraft flying at 16; the fit must find the flight's own, and the
north-position residual, which integrates it, must stop ramping. (With turn-on biases a
few seconds of straight flight do not tell the states from the biases: measured in
docs/experiments/exclusion-causes.md, and the reason the option is off by default.)"""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from fdi.numeric.initial import fit_initial_states
from testbed.config import Sequential, load_scenario
from testbed.errors import ScenarioError
from testbed.run.detect.sequential import flight_frames
from testbed.run.flights import fly_flight
from testbed.run.unit import scenario_unit

ROOT = Path(__file__).resolve().parents[3]


@pytest.fixture(scope="module")
def flight():
    base = load_scenario(ROOT / "scenarios" / "prop_blade.yaml")
    tr = base.truth
    sensors = tuple(
        replace(x, errors=tuple((k, replace(e, bias=0.0)) for k, e in x.errors)) for x in tr.sensors
    )
    tr = replace(
        tr,
        duration=25.0,
        faults=(),
        sensors=sensors,
        turbulence=replace(tr.turbulence, level="none", wind_speed_20ft=0.0),
        wind=replace(tr.wind, north=0.0, east=0.0, down=0.0),
    )
    base = replace(base, truth=tr)
    unit = scenario_unit(base, seed=1)
    unit = unit.with_parameters(unit.nominal)
    return unit, fly_flight(base, unit, 11)


def test_the_flight_state_is_found(flight) -> None:
    unit, fl = flight
    sig = fl.inputs(unit.bank.inputs)
    fit = fit_initial_states(unit.bank, fl.time, sig, until=5.0, angles=unit.angle_residuals)
    u0 = float(np.interp(fl.time[0], fl.log.time, fl.log.truth["u"]))
    assert unit.bank.initial_states["r_c104_99.u"] == 20.0 and abs(u0 - 20.0) > 3.0
    assert fit.initial["r_c104_99.u"] == pytest.approx(u0, abs=0.5)
    # one state for the whole bank: every generator that integrates u starts from the same value
    assert len({v for k, v in fit.initial.items() if k.endswith(".u")}) == 1
    # the position residual integrates the airspeed error: with the fitted state its spread over
    # the rest of the flight (which the fit never saw) falls by an order of magnitude
    late = fl.time >= 5.0
    before = unit.bank.run(fl.time, sig, only=["r_c104_99"]).residuals["r_c104_99"][late]
    after = fit.bank(unit.bank).run(fl.time, sig, only=["r_c104_99"]).residuals["r_c104_99"][late]
    assert np.std(after) < 0.1 * np.std(before)


def test_frames_use_it_when_asked(flight) -> None:
    unit, fl = flight
    plain = flight_frames(unit, fl, Sequential())
    fitted = flight_frames(unit, fl, Sequential(initial_fit=5.0))
    r0, r1 = plain.residuals["r_c104_99"], fitted.residuals["r_c104_99"]
    assert np.std(r1[10:]) < 0.1 * np.std(r0[10:])
    assert np.array_equal(plain.residuals["r_c109_4"], fitted.residuals["r_c109_4"])  # no states


def test_a_negative_window_is_refused() -> None:
    with pytest.raises(ScenarioError, match="initial_fit"):
        Sequential(initial_fit=-1.0)
