"""The truth model stepped online (Gymnasium manner): observations equal the batch log's
sensors sample for sample, and commands given to ``step`` fly."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from testbed.errors import SimulationError
from testbed.truth import FaultSpec, Profile, TruthConfig, TruthModel
from testbed.truth.faults import FAULT_KINDS, SensorFault

FAULTS = (
    FaultSpec("sensor_drift", "P_bar", 2.0, 2.0),
    FaultSpec("sensor_stuck", "gps", 3.0),
    FaultSpec("sensor_noise", "p_m", 1.0, 0.01),
    FaultSpec("sensor_dropout", "n_m", 4.0, None, Profile("intermittent", period=2.0, duty=0.5)),
    FaultSpec("sensor_scale", "I_mot_m", 1.5, 0.1),
    FaultSpec("sensor_bias", "Pt_m", 2.5, 20.0, Profile("ramp", duration=3.0)),
)


def test_online_observations_equal_the_batch_log_sample_for_sample() -> None:
    cfg = TruthConfig(duration=8.0, warmup=2.0, faults=FAULTS)
    with TruthModel(cfg) as m:
        obs, info = m.reset(seed=5)
        assert info.index == 0
        rows = [obs]
        while True:
            r = m.step()
            rows.append(r.observation)
            if r.done:
                break
        log = m.flight_log()
    assert len(rows) == len(log.time) == cfg.n_samples
    for channel in rows[0]:
        online = np.array([o[channel] for o in rows])
        assert np.array_equal(online, np.asarray(log[channel]), equal_nan=True), channel
    assert np.isnan([o["n_m"] for o in rows]).any()  # the dropout is in the observations too


def test_commands_given_to_step_fly_and_are_logged() -> None:
    cfg = TruthConfig(duration=20.0, warmup=2.0)
    with TruthModel(cfg) as m:
        m.reset(seed=1)
        for _ in range(100):
            m.step()
        m.step({"altitude": 130.0, "airspeed": 17.0})
        log = m.run()
    k = 101  # commanded after sample 100: acts from sample 101 on
    assert log["z_cmd"][k - 1] == 100.0 and log["z_cmd"][k] == 130.0 and log["V_a_cmd"][-1] == 17.0
    assert log["z"][-1] > 115.0 and abs(log["V_a"][-1] - 17.0) < 1.5


def test_bad_commands_are_refused() -> None:
    with TruthModel(TruthConfig(duration=2.0, warmup=1.0)) as m:
        m.reset(seed=0)
        with pytest.raises(SimulationError, match=r"unknown command 'altitud' \(did you mean 'altitude'\?\)"):
            m.step({"altitud": 120.0})
        with pytest.raises(SimulationError, match="must be finite"):
            m.step({"heading": float("nan")})
        with pytest.raises(SimulationError, match="unknown options"):
            m.reset(seed=0, options={"fast": True})


@settings(max_examples=60, deadline=None, derandomize=True)
@given(
    kind=st.sampled_from(sorted(k for k, c in FAULT_KINDS.items() if issubclass(c, SensorFault))),
    y=st.lists(st.floats(-1e3, 1e3), min_size=2, max_size=40),
    shape=st.sampled_from(["step", "ramp", "intermittent"]),
    seed=st.integers(0, 2**32 - 1),
)
def test_every_sensor_fault_streams_exactly_as_it_applies(
    kind: str, y: list[float], shape: str, seed: int
) -> None:
    cls = FAULT_KINDS[kind]
    if shape not in cls.shapes:
        shape = "step"
    profile = {
        "step": Profile(),
        "ramp": Profile("ramp", duration=0.5),
        "intermittent": Profile("intermittent", period=0.4, duty=0.5),
    }[shape]
    magnitude = None if cls.magnitude_optional else 0.7
    fault = cls(FaultSpec(kind, "P_bar", start=0.3, magnitude=magnitude, profile=profile, end=1.5))
    t = np.arange(len(y)) * 0.1
    batch = fault.apply(t, np.asarray(y), np.random.default_rng(seed))
    f = fault.stream(t, np.random.default_rng(seed))
    online = np.array([f(j, v) for j, v in enumerate(y)])
    assert np.array_equal(online, batch, equal_nan=True)
