"""The FlightLog result object and the Gymnasium-like stepping API."""

from __future__ import annotations

import math

import matplotlib
import numpy as np
import pytest

from testbed.errors import SimulationError
from testbed.truth import FlightLog, TruthConfig, TruthModel
from testbed.truth.channels import COMMAND_CHANNELS, INPUT_CHANNELS, SENSOR_CHANNELS, TRUTH_CHANNELS

matplotlib.use("Agg")

REQUIRED_TRUTH = (
    "u v w p q r phi theta psi lat lon z h V_a alpha beta V_g chi gamma rho P T Pt n_p omega_p V_mot I_mot E_i "
    "P_shaft P_elec thrust torque_p C_t C_p J_a V_bat_oc soc delta_a delta_e delta_r delta_t wind_n wind_e "
    "wind_d a_x a_y a_z m"
).split()


def test_channels_and_groups(healthy_segment: FlightLog) -> None:
    log = healthy_segment
    assert set(REQUIRED_TRUTH) <= set(log.truth)
    assert set(log.truth) == set(TRUTH_CHANNELS)
    assert set(log.sensors) == set(SENSOR_CHANNELS)
    assert (
        set(log.inputs) == set(INPUT_CHANNELS) == {"delta_a_inp", "delta_e_inp", "delta_r_inp", "delta_t_inp"}
    )
    assert set(log.commands) == set(COMMAND_CHANNELS)
    n = len(log.time)
    assert np.allclose(np.diff(log.time), 0.01)
    for g in log.groups.values():
        for name, a in g.items():
            assert a.shape == (n,), name
            assert not a.flags.writeable, name


def test_lookup_by_name_suggests(healthy_segment: FlightLog) -> None:
    assert healthy_segment["V_a"] is healthy_segment.truth["V_a"]
    assert "a_m_x" in healthy_segment
    with pytest.raises(KeyError, match="did you mean 'V_a'"):
        healthy_segment["V_aa"]
    with pytest.raises(KeyError, match="no sensor signal 'a_m_w'"):
        healthy_segment.sensors["a_m_w"]


def test_units_are_si(healthy_segment: FlightLog) -> None:
    log = healthy_segment
    assert 14 < np.mean(log["V_a"]) < 16  # m/s
    assert 90_000 < np.mean(log["P"]) < 102_000  # Pa
    assert 280 < np.mean(log["T"]) < 290  # K
    assert 1.1 < np.mean(log["rho"]) < 1.3  # kg/m^3
    assert abs(np.mean(log["lat"]) - 0.6628) < 1e-3  # rad
    assert np.mean(log["a_z"]) == pytest.approx(-9.8, abs=0.1)  # specific force, body z down
    assert np.allclose(log["omega_p"], 2 * math.pi * log["n_p"])
    assert np.allclose(log["m"], 2.0, rtol=1e-6)  # JSBSim's own kg <-> slug constant


def test_to_pandas(healthy_segment: FlightLog) -> None:
    df = healthy_segment.to_pandas()
    assert df.index.name == "time_s" and len(df) == len(healthy_segment.time)
    assert {"V_a", "a_m_x", "delta_t_inp", "V_a_cmd"} <= set(df.columns)
    assert df.attrs["units"]["V_a"] == "m/s" and df.attrs["seed"] == 5
    only = healthy_segment.to_pandas(groups=("sensors",))
    assert list(only.columns) == list(healthy_segment.sensors)


def test_plot(healthy_segment: FlightLog, tmp_path) -> None:
    from tests.plots import axes_without_unit

    fig = healthy_segment.plot(path=str(tmp_path / "overview.png"))
    assert (tmp_path / "overview.png").stat().st_size > 10_000
    assert len(fig.axes) == 10 and axes_without_unit(fig) == []
    fig = healthy_segment.plot(["V_a", "n_m"])
    fig.canvas.draw()
    assert len(fig.axes) == 2 and axes_without_unit(fig) == []


def test_log_knows_config_seed_and_timings(healthy_segment: FlightLog) -> None:
    log = healthy_segment
    assert log.config.duration == 40.0 and log.seed == 5
    t = log.timings
    assert t.total > 0 and t.frames == round((20.0 + 40.0) / 0.005)
    # the wall-clock speed itself is measured by tests/benchmarks/bench_truth.py, not asserted
    # here (a time budget that changes an answer is a flaky test)
    assert t.realtime_factor == t.sim_time / t.total and t.sim_time == pytest.approx(20.0 + 40.0)
    assert "no divergence" in log.summary()
    from testbed.truth import SENSOR_TYPES

    assert len(log.sensor_biases) == sum(len(cls.terms) for cls in SENSOR_TYPES.values())


def test_step_and_run_until() -> None:
    cfg = TruthConfig(duration=2.0, warmup=1.0)
    with TruthModel(cfg) as m:
        with pytest.raises(SimulationError, match="reset"):
            m.step()
        first = m.reset(seed=4)
        assert first.time == 0.0 and first.index == 0 and "a_m_x" in first.observation
        r = m.step()
        assert r.index == 1 and r.time == pytest.approx(0.01) and not r.done
        part = m.run(until=1.0)
        assert part.time[-1] == pytest.approx(1.0)
        full = m.run()
        assert full.time[-1] == pytest.approx(2.0)
        assert np.array_equal(full["V_a"][: len(part.time)], part["V_a"])
        assert np.array_equal(full["a_m_x"][: len(part.time)], part["a_m_x"])  # noise prefix-stable
        last = m.step()
        assert last.truncated and not last.terminated and last.index == len(full.time) - 1


def test_waypoint_following() -> None:
    from testbed.truth import Mission, Waypoint

    mission = Mission(waypoints=(Waypoint(200.0, 0.0), Waypoint(200.0, 200.0, altitude=110.0)), loop=False)
    with TruthModel(TruthConfig(duration=60.0, warmup=5.0, mission=mission)) as m:
        m.reset(seed=2)
        log = m.run()
    assert not log.diverged
    assert m._guidance is not None and m._guidance.passed == 2
    assert np.any(log["chi_cmd"] > 1.0)  # turned east towards the second waypoint
    assert log["z_cmd"][-1] == 110.0
