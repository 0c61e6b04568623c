"""The ALFA aircraft's model on its logs: channels, dead sensor, structure, evaluation statistics."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from scipy.stats import poisson

from testbed.intervals import poisson_rate, wilson
from testbed.replay.evaluate import failure_of, summarise
from testbed.replay.flight import load_flight
from testbed.replay.structure import channel_sets, logged_by_formats, what_logs_show
from testbed.run.unit import FdiUnit, build_unit

DATA = Path(__file__).resolve().parents[2] / "data" / "alfa"
ENGINE = "carbonZ_2018-07-18-15-53-31_1_engine_failure"
DEAD = "carbonZ_2018-09-11-14-22-07_1_engine_failure"


@pytest.fixture(scope="module")
def unit() -> FdiUnit:
    return build_unit("carbonz_t28")


def _flight(unit: FdiUnit, name: str, vfr: bool = True):
    files = [DATA / "topics20hz" / f"{name}.csv"] + ([DATA / "vfr_hud" / f"{name}.csv"] if vfr else [])
    return load_flight(files, unit.declared, unit.units, tuple(unit.model.knowns), name=name)


def test_both_exports_of_a_flight_are_merged_in_the_models_frame(unit: FdiUnit) -> None:
    f = _flight(unit, ENGINE)
    assert f.missing == ("e_roll_m", "e_pitch_m") and f.failed == ()  # the attitude-loop errors are not bound
    assert f.sources["eV_m"] == (f"{ENGINE}.csv", "field.aspd_error")
    assert f.sources["thr_m"][1] == "throttle"
    t = f.time
    live = t > 1.0
    # NED/FRD: the accelerometer reads about -g on the body z axis in flight, the down
    # velocity agrees with minus the vfr_hud climb rate, the airspeed error is in m/s
    assert -13.0 < np.nanmedian(f.signals["az_m"][live]) < -7.0
    vd, climb = f.signals["vd_m"][live], f.signals["climb_m"][live]
    ok = np.isfinite(vd) & np.isfinite(climb)
    assert np.corrcoef(vd[ok], -climb[ok])[0, 1] > 0.8
    assert np.nanmax(np.abs(f.signals["eV_m"])) < 10.0
    # the 2.5 Hz attitude on 20 Hz rows: most rows hold
    assert 0.8 < f.resampled["phi_m"].hold.mean() < 0.95
    # the vfr_hud file starts 30 ms before the topics file: aligned on absolute time
    assert f.validity["Va_m"].reasons == {}


def test_the_dead_airspeed_is_a_failed_sensor_and_its_residuals_leave_the_bank(unit: FdiUnit) -> None:
    f = _flight(unit, DEAD)
    assert f.failed == ("Va_m",)
    assert set(f.validity["Va_m"].reasons) == {"out_of_range", "frozen"}
    assert np.isnan(f.signals["Va_m"]).all()
    why = unit.evaluable(f)
    reads = unit.reads
    gone = {n for n, w in why.items() if w}
    assert gone == {n for n, r in reads.items() if "Va_m" in r}
    assert all("(failed: frozen, out_of_range)" in why[n] for n in gone)
    # the throttle law can still be checked without the airspeed sensor
    left = [
        n
        for n, g in zip(unit.names, unit.generators, strict=True)
        if not why[n] and g.residual == "throttle_path"
    ]
    assert left


def test_a_topics_only_flight_runs_the_residuals_of_its_channels(unit: FdiUnit) -> None:
    f = _flight(unit, ENGINE, vfr=False)
    assert set(f.missing) == {
        "Va_m",
        "Vg_m",
        "thr_m",
        "h_dot_m",
        "climb_m",
        "wn_m",
        "we_m",
        "e_roll_m",
        "e_pitch_m",
    }
    why = unit.evaluable(f)
    assert all(w.endswith("(not logged)") for w in why.values() if w)
    assert sum(not w for w in why.values()) >= 5
    # a residual that reads an unlogged channel is no sample, even where the generator's
    # integrated state would keep it finite (it must not enter a calibration)
    res = unit.evaluate(f).residuals
    gone = [n for n, w in why.items() if w]
    assert "r_nav_n_19_b" in gone and all(np.isnan(res[n]).all() for n in gone)
    assert all(np.isfinite(res[n]).any() for n, w in why.items() if not w)


def test_what_the_alfa_logs_can_show(unit: FdiUnit) -> None:
    b = unit.declared
    topics = what_logs_show(unit.model, b, logged_by_formats(b, ["alfa_topics20hz"]))
    both = what_logs_show(unit.model, b, logged_by_formats(b, ["alfa_topics20hz", "alfa_vfr_hud"]))
    # the engine is detectable from the IMU, velocity and navigation errors alone (through the
    # throttle law, the thrust and the force balance) but the command path and the propulsion
    # are one ambiguity group; with the logged throttle they separate
    assert topics["failures"]["engine"]["detectable"] and both["failures"]["engine"]["detectable"]
    assert any({"throttle_path", "prop_thrust"} <= set(g) for g in topics["ambiguity_groups"])
    assert not any({"throttle_path", "prop_thrust"} <= set(g) for g in both["ambiguity_groups"])
    # the surfaces: neither deflections nor servo commands are logged
    for s in (topics, both):
        for failure in ("aileron", "elevator", "rudder"):
            assert s["failures"][failure]["verdict"] == "structurally undetectable with these channels"
    assert len(channel_sets(b)) > 3


def test_failure_types_and_intervals() -> None:
    assert failure_of("carbonZ_2018-09-11-14-52-54_left_aileron__right_aileron__failure") == "aileron"
    assert failure_of("carbonZ_2018-07-30-16-29-45_engine_failure_with_emr_traj") == "engine"
    # Garwood: the interval's ends are where the Poisson tail probabilities are 2.5 %
    lo, hi = poisson_rate(4, 2.0)
    assert poisson.sf(3, 2.0 * lo) == pytest.approx(0.025, rel=1e-6)
    assert poisson.cdf(4, 2.0 * hi) == pytest.approx(0.025, rel=1e-6)
    assert poisson_rate(0, 1.0) == (0.0, pytest.approx(3.6889, abs=1e-4))
    lo, hi = wilson(0, 3)
    assert lo == pytest.approx(0.0, abs=1e-12) and hi == pytest.approx(0.5615, abs=1e-4)


def test_summary_pools_fault_free_time() -> None:
    rows = [
        {
            "failure": "none",
            "false_alarms": 0,
            "flight_hours": 0.5,
            "detected": None,
            "detection_delay_s": None,
            "structural": "fault-free",
        },
        {
            "failure": "engine",
            "false_alarms": 1,
            "flight_hours": 0.5,
            "detected": True,
            "detection_delay_s": 2.0,
            "structural": "detectable",
        },
        {
            "failure": "engine",
            "false_alarms": 0,
            "flight_hours": 0.25,
            "detected": False,
            "detection_delay_s": None,
            "structural": "detectable",
        },
    ]
    s = summarise(rows)
    assert s["fault_free_hours"] == 1.25 and s["false_alarms"] == 1
    assert s["false_alarms_per_hour"] == 0.8
    assert (
        s["by_failure"]["engine"]["detection_rate"] == 0.5
        and s["by_failure"]["engine"]["median_delay_s"] == 2.0
    )
