"""A diverging flight stops and says when and why; no exception unless asked."""

from __future__ import annotations

import numpy as np
import pytest
from truth_flights import fly

from testbed.errors import SimulationError
from testbed.truth import FaultSpec, InitialState, TruthConfig, TruthModel

LOW = InitialState(altitude=30.0)


def test_stuck_elevator_nose_down_crashes() -> None:
    cfg = TruthConfig(
        duration=60.0,
        warmup=5.0,
        initial=LOW,
        faults=(FaultSpec(kind="surface_stuck", target="elevator", start=2.0, magnitude=-0.25),),
    )
    log = fly(cfg)
    assert log.diverged
    d = log.divergence
    assert d is not None
    print(d)
    assert 2.0 < d.time < 20.0
    assert "ground impact" in d.reason or "loss of control" in d.reason
    assert log.time[-1] < 60.0  # the log stops there
    assert len(log.time) == len(log["z"]) == len(log["a_m_z"])
    assert np.all(np.isfinite(log["z"]))


def test_dead_battery_glides_into_the_ground() -> None:
    cfg = TruthConfig(
        duration=120.0,
        warmup=5.0,
        initial=LOW,
        faults=(FaultSpec(kind="battery_voltage_drop", target="battery", start=1.0, magnitude=12.6),),
    )
    log = fly(cfg)
    assert log.diverged
    assert log["I_mot"][-1] == 0.0  # no power: the ESC cannot drive the motor
    print(log.divergence)
    assert log.divergence.time > 5.0  # it glides for a while first


def test_stuck_elevator_nose_up_stalls_or_loses_control() -> None:
    cfg = TruthConfig(
        duration=60.0,
        warmup=5.0,
        faults=(FaultSpec(kind="surface_stuck", target="elevator", start=1.0, magnitude=0.35),),
    )
    log = fly(cfg)
    assert log.diverged
    print(log.divergence)
    assert any(w in log.divergence.reason for w in ("stall", "loss of control", "loss of airspeed", "ground"))


def test_raise_on_divergence() -> None:
    cfg = TruthConfig(
        duration=60.0,
        warmup=5.0,
        initial=LOW,
        raise_on_divergence=True,
        faults=(FaultSpec(kind="surface_stuck", target="elevator", start=2.0, magnitude=-0.25),),
    )
    with pytest.raises(SimulationError, match=r"diverged at t = .* s: "):
        fly(cfg)


def test_step_after_divergence_reports_termination() -> None:
    cfg = TruthConfig(
        duration=60.0,
        warmup=5.0,
        initial=LOW,
        faults=(FaultSpec(kind="surface_stuck", target="elevator", start=1.0, magnitude=-0.3),),
    )
    with TruthModel(cfg) as m:
        m.reset(seed=0)
        for _ in range(3000):
            res = m.step()
            if res.terminated:
                break
        assert res.terminated and res.divergence is not None


def test_nan_is_caught_and_named() -> None:
    with TruthModel(TruthConfig(duration=10.0, warmup=2.0)) as m:
        m.reset(seed=1)
        m.adapter.write("motor_R_factor", float("nan"))  # poison the motor model
        log = m.run()
    assert log.diverged and log.divergence.reason.startswith("non-finite state")
    assert log.divergence.time < 0.1
