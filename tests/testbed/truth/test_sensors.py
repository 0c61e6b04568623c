"""Sensors: rates, non-zero-mean Gaussian errors, units, GPS geometry, independence."""

from __future__ import annotations

import math

import numpy as np
import pytest
from truth_flights import fly, segment_config

from testbed.truth import SENSOR_TYPES, ErrorModel, SensorSpec
from testbed.truth.channels import SENSOR_CHANNELS
from testbed.truth.sensors.gps import GPS, WGS84_A, WGS84_E2

TABLE_XI = {
    "a_m_x", "a_m_y", "a_m_z", "p_m", "q_m", "r_m", "phi_m", "theta_m", "psi_m",
    "lat_gps", "lon_gps", "z_gps", "Vg_gps", "chi_gps", "P_bar", "T_m", "Pt_m",
    "alpha_m", "beta_m", "V_mot_m", "I_mot_m", "n_m",
}  # fmt: skip


@pytest.fixture(scope="module")
def log(healthy_segment):
    return healthy_segment


def test_the_suite_covers_table_xi(log) -> None:
    assert set(log.sensors) == TABLE_XI == set(SENSOR_CHANNELS)
    owned = [c for cls in SENSOR_TYPES.values() for c in cls.channels]
    assert sorted(owned) == sorted(TABLE_XI)


@pytest.mark.parametrize(
    ("channel", "truth"),
    [("a_m_x", "a_x"), ("a_m_z", "a_z"), ("q_m", "q"), ("theta_m", "theta"), ("P_bar", "P"), ("T_m", "T"),
     ("Pt_m", "Pt"), ("alpha_m", "alpha"), ("V_mot_m", "V_mot"), ("I_mot_m", "I_mot"), ("n_m", "n_p")],
)  # fmt: skip
def test_direct_sensor_errors_have_the_configured_statistics(log, channel, truth) -> None:
    sensor = next(cls for cls in SENSOR_TYPES.values() if channel in cls.channels)
    spec = log.config.sensor(sensor.name)
    model = spec.error(channel)
    # compare at the sensor's own sample instants (held values repeat on the log clock)
    step = round(log.config.log_rate / spec.rate)
    err = (log.sensors[channel] - log.truth[truth])[::step]
    bias = log.sensor_biases[f"{sensor.name}.{channel}"]
    assert bias != 0.0  # non-zero mean, drawn per run
    if model.bias_tau is None:
        assert np.mean(err) == pytest.approx(bias, abs=4 * model.noise / math.sqrt(len(err)))
    assert np.std(err) == pytest.approx(model.noise, rel=0.15)


def test_sensor_rates_are_sample_and_hold(log) -> None:
    for cls in SENSOR_TYPES.values():
        rate = log.config.sensor(cls.name).rate
        step = round(log.config.log_rate / rate)
        y = log.sensors[cls.channels[0]]
        changes = np.flatnonzero(np.diff(y) != 0) + 1
        assert np.all(changes % step == 0), cls.name
        assert len(changes) >= 0.9 * (len(y) - 1) / step, cls.name


def test_gps_position_errors_in_metres(log) -> None:
    lat, z = log["lat"], log["z"]
    s2 = np.sin(lat) ** 2
    r_n = WGS84_A / np.sqrt(1 - WGS84_E2 * s2)
    r_m = r_n * (1 - WGS84_E2) / (1 - WGS84_E2 * s2)
    e_north = (log["lat_gps"] - lat) * (r_m + z)
    e_east = (log["lon_gps"] - log["lon"]) * (r_n + z) * np.cos(lat)
    e_up = log["z_gps"] - z
    spec = log.config.sensor("gps")
    for e, term in ((e_north, "north"), (e_east, "east"), (-e_up, "down")):
        m = spec.error(term)
        assert np.max(np.abs(e)) < 5 * (m.bias + m.noise)
        assert np.std(e[::20]) < 3 * (m.noise + 0.1 * m.bias)
    # ground speed and course from noisy velocity components
    assert np.allclose(log["Vg_gps"], log["V_g"], atol=0.3)
    assert np.max(np.abs(np.angle(np.exp(1j * (log["chi_gps"] - log["chi"]))))) < 0.05


def test_angles_are_wrapped(nominal_log) -> None:
    for name in ("psi", "psi_m", "chi", "chi_gps"):
        a = nominal_log[name]
        assert np.all(a > -math.pi - 1e-12) and np.all(a <= math.pi + 1e-12), name
    # the flight heads south for a while: the wrap is exercised
    assert np.any(np.abs(nominal_log["psi"]) > 3.0)


def test_sensor_override_changes_only_that_sensor(log) -> None:
    cfg = log.config
    gyro = cfg.sensor("gyroscope")
    quiet = SensorSpec(
        "gyroscope", rate=gyro.rate, errors=tuple((t, ErrorModel(0.0, 0.0)) for t, _ in gyro.errors)
    )
    other = fly(cfg.with_sensor(quiet), seed=5)
    assert np.array_equal(other["p_m"], other["p"][np.floor(np.arange(len(other.time)) / 1).astype(int)])
    assert np.array_equal(other["a_m_x"], log["a_m_x"])


def test_gps_has_its_own_error_terms() -> None:
    assert GPS.terms == ("north", "east", "down", "v_north", "v_east")
    assert GPS.default_errors["north"].bias_tau == 1100.0
    spec = GPS.default_spec()
    assert spec.rate == 5.0


def test_sensor_config_is_validated() -> None:
    from testbed.errors import ScenarioError

    with pytest.raises(ScenarioError, match=r"unknown sensor 'gpss'.*did you mean 'gps'"):
        SensorSpec("gpss", 5.0, ())
    with pytest.raises(ScenarioError, match=r"ErrorModel.noise: must be >= 0, got -1"):
        ErrorModel(noise=-1.0, bias=0.0)
    with pytest.raises(ScenarioError, match="error terms must be"):
        SensorSpec("gps", 5.0, (("north", ErrorModel(0.1, 0.1)),))


def test_segment_config_default_sensors() -> None:
    cfg = segment_config()
    assert [s.name for s in cfg.sensors] == list(SENSOR_TYPES)


def test_sensor_delay(log) -> None:
    gps = log.config.sensor("gps")
    late = SensorSpec(
        "gps", rate=gps.rate, errors=tuple((t, ErrorModel(0.0, 0.0)) for t, _ in gps.errors), delay=0.2
    )
    other = fly(log.config.with_sensor(late), seed=5)
    k = np.arange(len(other.time))
    held = (np.floor(k / 20) * 20).astype(int)  # 5 Hz samples on the 100 Hz clock
    src = np.maximum(held - 20, 0)  # 0.2 s = 20 log samples earlier
    assert np.array_equal(other["z_gps"], other["z"][src])
