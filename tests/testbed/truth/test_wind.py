"""Mean wind and turbulence: the configured steady wind is flown, turbulence adds on top.

Regression: JSBSim's ``RunIC`` resets ``atmosphere/wind-*-fps``, so a mean wind written
before it was lost (calm flights logged a wind of exactly 0).
"""

from __future__ import annotations

import math

import jsbsim
import numpy as np
import pytest
from truth_flights import fly

from testbed.signals.units import FT
from testbed.truth import Command, Mission, TruthConfig, TruthModel, Turbulence, Wind
from testbed.truth.adapter import MEAN_WIND, WRITES, JSBSimAdapter, seed_for_jsbsim

INITIAL = dict(altitude=100.0, airspeed=15.0, heading=0.3, lat=0.6628, lon=0.4142, alpha=0.05, gamma=0.0)


def _adapter() -> JSBSimAdapter:
    return JSBSimAdapter("skywalker2013", 0.005)


def _mean_wind(ad: JSBSimAdapter) -> list[float]:
    return [ad.read(p) * FT for p in MEAN_WIND]


def _air_speed_from_ground(log, wind) -> np.ndarray:
    """|v_ground - wind|: the airspeed the logged ground velocity and wind imply."""
    wn, we, wd = wind
    return np.sqrt((log["v_n"] - wn) ** 2 + (log["v_e"] - we) ** 2 + (log["v_d"] - wd) ** 2)


# ---------------------------------------------------------------- JSBSim behaviour (root cause)
def test_jsbsim_run_ic_resets_a_mean_wind_written_before_it() -> None:
    """Pins JSBSim 1.3 behaviour the adapter works around (see JSBSimAdapter.run_ic)."""
    ad = _adapter()
    ad.fdm["atmosphere/wind-north-fps"] = 2.0 / FT
    assert not ad.node("ic/vw-north-fps").get_attribute(jsbsim.Attribute.WRITE)  # no IC route either
    ad.fdm.run_ic()
    assert ad.read("atmosphere/wind-north-fps") == pytest.approx(0.0, abs=1e-9)


def test_jsbsim_reset_to_initial_conditions_resets_the_hooks() -> None:
    """Why TruthModel.reset() builds a fresh JSBSim instance instead of resetting one."""
    ad = _adapter()
    ad.set_initial(**INITIAL, wind=(2.0, 1.0, 0.0))
    ad.write("motor_R_factor", 2.0)
    ad.write("airspeed_cmd", 17.0)
    ad.run_ic()
    ad.fdm.reset_to_initial_conditions(0)
    assert ad.read("fault/motor-R-factor") == 1.0  # back to the XML default
    assert ad.read("ap/airspeed-cmd-mps") == 15.0
    assert _mean_wind(ad) == pytest.approx([0.0, 0.0, 0.0], abs=1e-9)


# ---------------------------------------------------------------- adapter
def test_every_hook_written_before_run_ic_survives_it() -> None:
    values = {
        "turb_type": 3.0,
        "turb_w20": 7.5,
        "turb_severity": 4.0,
        "random_seed": 12345.0,
        "ap_enabled": 0.0,
        "airspeed_cmd": 16.0,
        "altitude_cmd": 110.0,
        "course_cmd": 0.5,
        "prop_damage": 0.3,
        "motor_R_factor": 1.7,
        "battery_R_factor": 2.5,
        "battery_V_drop": 1.2,
    }
    for i, s in enumerate(("aileron", "elevator", "rudder")):
        values[f"{s}_stuck"] = 1.0
        values[f"{s}_stuck_rad"] = 0.1 * (i + 1)
        values[f"{s}_loss"] = 0.2 * (i + 1)
    assert set(values) == set(WRITES), "every write hook is covered"
    ad = _adapter()
    ad.set_initial(**INITIAL, wind=(-3.0, 4.0, 0.3))
    for key, v in values.items():
        ad.write(key, v)
    ad.run_ic()
    for _ in range(20):
        ad.fdm.run()
    for key, v in values.items():
        path, factor = WRITES[key]
        assert ad.read(path) / factor == pytest.approx(v, rel=1e-12), key
    assert _mean_wind(ad) == pytest.approx([-3.0, 4.0, 0.3], rel=1e-12)
    # the damage drives the propeller's damage axis; turbulence is on top of the mean
    assert ad.read("propulsion/engine[0]/blade-angle") == pytest.approx(0.3)
    total = [ad.read(f"atmosphere/total-wind-{a}-fps") * FT for a in ("north", "east", "down")]
    assert total != pytest.approx([-3.0, 4.0, 0.3], abs=1e-6)


def test_initial_state_is_air_relative_in_the_wind() -> None:
    """The IC airspeed, alpha and sideslip hold relative to the air mass, not the ground."""
    wind = (-3.0, 4.0, 0.3)
    ad = _adapter()
    ad.set_initial(**INITIAL, wind=wind)
    ad.run_ic()
    ad.fdm.run()
    assert ad.read("velocities/vt-fps") * FT == pytest.approx(15.0, abs=0.05)
    assert abs(ad.read("aero/beta-rad")) < 0.005
    psi = INITIAL["heading"]
    v_ground = np.array([ad.read(f"velocities/v-{a}-fps") * FT for a in ("north", "east", "down")])
    v_air = v_ground - np.array(wind)
    assert v_air[:2] == pytest.approx(15.0 * np.array([math.cos(psi), math.sin(psi)]), abs=0.1)


# ---------------------------------------------------------------- flights
def test_steady_wind_without_turbulence_is_the_logged_wind_and_sets_ground_speed() -> None:
    """4 m/s towards north: tailwind on the northbound leg, headwind on the southbound one."""
    wind = (4.0, 0.0, 0.0)
    mission = Mission(commands=(Command(10.0, heading=math.pi),))
    cfg = TruthConfig(duration=40.0, warmup=10.0, wind=Wind(*wind), mission=mission)
    with TruthModel(cfg) as model:
        model.reset(seed=3)
        log = model.run()
        assert _mean_wind(model.adapter) == pytest.approx(list(wind), rel=1e-12)  # to the end
    assert not log.diverged
    for name, w in zip(("wind_n", "wind_e", "wind_d"), wind, strict=True):
        assert np.allclose(log[name], w, rtol=0, atol=1e-12), name
    assert np.allclose(_air_speed_from_ground(log, wind), log["V_a"], rtol=1e-9, atol=0)
    level = np.abs(log["phi"]) < 0.02
    north = level & (log.time < 10.0)
    south = level & (log.time > 30.0)
    assert np.abs(np.angle(np.exp(1j * (log["chi"][south] - math.pi)))).max() < 0.05
    assert np.median(log["V_g"][north] - log["V_a"][north]) == pytest.approx(4.0, abs=0.2)
    assert np.median(log["V_g"][south] - log["V_a"][south]) == pytest.approx(-4.0, abs=0.2)
    # the autopilot holds airspeed, not ground speed
    assert np.median(log["V_a"][north | south]) == pytest.approx(15.0, abs=0.2)


def test_turbulence_adds_on_top_of_the_mean_wind() -> None:
    """Mean of the logged wind over light-turbulence flights is the configured wind.

    Light Dryden turbulence at 100 m has sigma_u ~ 1 m/s with a ~17 s time constant: the
    60 s mean of one flight scatters by ~0.6 m/s horizontally and ~0.2 m/s vertically
    (measured over 20 seeds). Four flights pooled: ~0.3 and ~0.1; the bounds are ~3 sigma.
    """
    wind = np.array([-3.0, 2.0, 0.3])
    cfg = TruthConfig(duration=60.0, warmup=10.0, wind=Wind(*wind), turbulence=Turbulence("light"))
    means, stds = [], []
    for seed in range(4):
        log = fly(cfg, seed=seed)
        assert not log.diverged
        w = np.array([log["wind_n"], log["wind_e"], log["wind_d"]])
        means.append(w.mean(axis=1))
        stds.append(w.std(axis=1))
        # the aircraft flies in the logged (mean + turbulence) wind
        total = (log["wind_n"], log["wind_e"], log["wind_d"])
        assert np.allclose(_air_speed_from_ground(log, total), log["V_a"], rtol=1e-9, atol=0)
    pooled = np.mean(means, axis=0)
    print("pooled mean wind", pooled, "per-flight means", np.array(means).round(2))
    assert np.abs(pooled[:2] - wind[:2]).max() < 1.0
    assert abs(pooled[2] - wind[2]) < 0.35
    assert np.min(stds) > 0.3  # turbulent on every axis


def test_the_model_reset_sets_every_pre_flight_property() -> None:
    """After reset() (and a second reset() of the same model) JSBSim holds the configuration."""
    cfg = TruthConfig(duration=2.0, warmup=2.0, wind=Wind(2.0, 1.0, -0.2), turbulence=Turbulence("moderate"))
    w20, severity = cfg.turbulence.resolved
    with TruthModel(cfg) as model:
        for seed in (4, 9):
            model.reset(seed=seed)
            ad = model.adapter
            assert _mean_wind(ad) == pytest.approx([2.0, 1.0, -0.2], rel=1e-12)
            assert ad.read("atmosphere/turb-type") == 3
            assert ad.read("atmosphere/turbulence/milspec/windspeed_at_20ft_AGL-fps") * FT == pytest.approx(
                w20
            )
            assert ad.read("atmosphere/turbulence/milspec/severity") == severity
            jsb_seed = seed_for_jsbsim(int(np.random.SeedSequence(seed, spawn_key=(0,)).generate_state(1)[0]))
            assert ad.read("simulation/randomseed") == jsb_seed
            assert ad.read("ap/airspeed-cmd-mps") == cfg.initial.airspeed
            assert ad.read("ap/altitude-cmd-m") == cfg.initial.altitude
            assert ad.read("fault/prop-damage") == 0.0
            assert ad.read("fault/motor-R-factor") == 1.0
            model.run()
