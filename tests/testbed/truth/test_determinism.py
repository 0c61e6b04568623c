"""Same seed, bit-identical flight (check_truth_model); different seeds differ."""

from __future__ import annotations

import numpy as np
import pytest
from truth_flights import fly

from testbed.errors import SimulationError
from testbed.truth import FaultSpec, Profile, TruthConfig, Turbulence, Wind, check_truth_model
from testbed.truth.check import compare_logs

CONFIG = TruthConfig(
    duration=10.0,
    warmup=5.0,
    wind=Wind(2.0, -1.5, 0.2),  # the mean wind is re-applied after RunIC: still bit-identical
    turbulence=Turbulence("moderate"),
    faults=(
        FaultSpec(kind="propeller_damage", target="propeller", start=4.0, magnitude=0.2),
        FaultSpec(
            kind="sensor_noise",
            target="gps",
            start=2.0,
            magnitude=0.5,
            profile=Profile("intermittent", period=2.0, duty=0.5),
        ),
    ),
)


def test_same_seed_gives_a_bit_identical_flight() -> None:
    log = check_truth_model(CONFIG, seed=3)
    assert len(log.time) == CONFIG.n_samples
    assert log.seed == 3


def test_different_seeds_give_different_flights() -> None:
    a, b = fly(CONFIG, seed=1), fly(CONFIG, seed=2)
    diff = compare_logs(a, b)
    assert "truth.wind_n" in diff  # JSBSim's turbulence follows the seed
    assert "sensors.a_m_x" in diff  # and so does the sensor noise
    assert not np.array_equal(a["a_m_x"], b["a_m_x"])


def test_sensor_noise_does_not_depend_on_other_sensors_faults() -> None:
    from dataclasses import replace

    a = fly(CONFIG, seed=1)
    b = fly(replace(CONFIG, faults=CONFIG.faults[:1]), seed=1)  # drop the GPS fault
    for name in a.sensors:
        if not name.endswith("_gps"):
            assert np.array_equal(a.sensors[name], b.sensors[name]), name


def test_unseeded_reset_records_its_seed() -> None:
    from testbed.truth import TruthModel

    with TruthModel(TruthConfig(duration=1.0, warmup=1.0)) as m:
        m.reset()
        log = m.run()
    assert isinstance(log.seed, int)
    again = fly(TruthConfig(duration=1.0, warmup=1.0), seed=log.seed)
    assert compare_logs(log, again) == []


def test_bad_seed_is_refused() -> None:
    from testbed.truth import TruthModel

    with pytest.raises(SimulationError, match="seed"):
        TruthModel(CONFIG).reset(seed=-1)
