"""The campaign format: parsing, validation messages, seeds and per-run draws."""

from __future__ import annotations

import math
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from testbed.campaign import CampaignError, Choice, Uniform, campaign_from_text, load_campaign
from testbed.config.campaign import child_sequence, dispersion_bins

ROOT = Path(__file__).resolve().parents[3]
SHIPPED = ROOT / "scenarios" / "campaigns" / "prop_blade_mc.yaml"
SCENARIOS = ROOT / "scenarios"


def test_mixed_fault_campaign_parses_and_draws_every_family() -> None:
    c = load_campaign(ROOT / "scenarios" / "campaigns" / "mixed_faults_mc.yaml")
    labels = [f.label for f in c.faults]
    assert labels == [
        "propeller_damage:propeller",
        "motor_resistance:motor",
        "sensor_bias:I_mot_m",
        "sensor_bias:Pt_m",
    ]
    drawn = [c.draw("faulty", i).family.label for i in range(60)]
    assert set(drawn) == set(labels)  # equal weights: 60 draws meet all four
    for i in range(8):
        d = c.draw("faulty", i)
        lo, hi = d.family.magnitude.low, d.family.magnitude.high
        assert lo <= d.magnitude <= hi and c.base.fdi.thresholds.live_from <= d.onset <= 32.0


MINIMAL = """\
name: t
base: prop_blade.yaml
root_seed: 5
runs: {faulty: 4, fault_free: 2}
calibration: {flights: 3, fdi_units: 2}
faults:
  - kind: propeller_damage
    magnitude: [0.1, 0.3]
    onset: {uniform: [20.0, 30.0]}
dispersions:
  wind: {speed: {uniform: [0.0, 3.0]}, direction: {uniform: [0.0, 6.283185]}}
  turbulence: [none, light]
  parameter_error: {uniform: [0.0, 0.1]}
  sensors: {bias_scale: {uniform: [0.5, 1.5]}, noise_scale: 2.0}
"""


def parse(text: str):
    return campaign_from_text(text, source="c.yaml", base_dir=SCENARIOS)


def error(text: str) -> str:
    with pytest.raises(CampaignError) as exc:
        parse(text)
    return str(exc.value)


def test_shipped_campaign_parses() -> None:
    c = load_campaign(SHIPPED)
    assert c.name == "prop_blade_mc"
    assert (c.faulty_runs, c.fault_free_runs) == (150, 50)
    assert c.fdi_units == 5 and c.calibration_flights == 16
    (fam,) = c.faults
    assert fam.label == "propeller_damage:propeller"
    assert isinstance(fam.magnitude, Choice) and 0.2 in fam.magnitude.options
    assert isinstance(fam.onset, Uniform) and fam.onset.low >= c.base.fdi.thresholds.live_from
    assert c.base.name == "prop_blade"
    assert c.dispersions.turbulence is not None and c.dispersions.turbulence.wind_speed_20ft is not None
    assert c.base.fdi.parameter_error == pytest.approx(0.1)


def test_unknown_key_is_located_with_a_suggestion() -> None:
    msg = error(MINIMAL.replace("  turbulence:", "  turbulance:"))
    assert msg.startswith("c.yaml:12: dispersions.turbulance: unknown key")
    assert "did you mean 'turbulence'" in msg


def test_unknown_top_level_key() -> None:
    msg = error(MINIMAL + "root_sed: 3\n")
    assert "c.yaml:15: root_sed" in msg and "did you mean 'root_seed'" in msg


def test_onset_inside_the_tare_window_is_rejected_where_written() -> None:
    msg = error(MINIMAL.replace("onset: {uniform: [20.0, 30.0]}", "onset: {uniform: [10.0, 30.0]}"))
    assert msg.startswith("c.yaml:9: faults[0].onset:")
    assert "settling and tare windows (15 s)" in msg


def test_onset_after_the_flight_is_rejected() -> None:
    msg = error(MINIMAL.replace("[20.0, 30.0]", "[20.0, 45.0]"))
    assert "faults[0].onset" in msg and "not inside the flight (40 s)" in msg


def test_magnitude_outside_the_fault_kind_range() -> None:
    msg = error(MINIMAL.replace("magnitude: [0.1, 0.3]", "magnitude: [0.1, 1.5]"))
    assert msg.startswith("c.yaml:8: faults[0].magnitude:") and "<= 0.99" in msg


def test_a_family_without_magnitude_holds_its_value_where_the_kind_allows() -> None:
    held = MINIMAL.replace(
        "  - kind: propeller_damage\n    magnitude: [0.1, 0.3]\n",
        "  - kind: sensor_stuck\n    target: lat_gps\n",
    )
    c = parse(held)
    (fam,) = c.faults
    assert fam.magnitude is None and fam.magnitude_bins() == ()
    d = c.draw("faulty", 0)
    assert d.magnitude is None
    (spec,) = c.scenario(d).truth.faults
    assert (spec.kind, spec.target, spec.magnitude) == ("sensor_stuck", "lat_gps", None)
    msg = error(MINIMAL.replace("    magnitude: [0.1, 0.3]\n", ""))
    assert msg.startswith("c.yaml:7: faults[0]") and "needs a magnitude" in msg


def test_unknown_fault_kind_and_turbulence_level() -> None:
    assert "did you mean 'propeller_damage'" in error(
        MINIMAL.replace("kind: propeller_damage", "kind: propeller_damag")
    )
    msg = error(MINIMAL.replace("[none, light]", "[none, lite]"))
    assert "dispersions.turbulence[1]" in msg and "did you mean 'light'" in msg


def test_wind_beyond_the_envelope_and_bad_range() -> None:
    assert "12 m/s" in error(MINIMAL.replace("speed: {uniform: [0.0, 3.0]}", "speed: {uniform: [0.0, 20.0]}"))
    assert "low (3) must be <= high (1)" in error(MINIMAL.replace("[0.0, 3.0]", "[3.0, 1.0]"))


def test_missing_base_scenario_suggests_a_close_file() -> None:
    msg = error(MINIMAL.replace("base: prop_blade.yaml", "base: prop_blad.yaml"))
    assert "c.yaml:2: base: scenario file not found" in msg and "did you mean 'prop_blade.yaml'" in msg


def test_seeds_are_spawned_from_the_root() -> None:
    a = child_sequence(11, "fault_free", 3)
    b = np.random.SeedSequence(11).spawn(4)[2].spawn(4)[3]
    assert (a.generate_state(8) == b.generate_state(8)).all()
    c = child_sequence(11, "calibration", 1, 2)
    d = np.random.SeedSequence(11).spawn(4)[0].spawn(2)[1].spawn(3)[2]
    assert (c.generate_state(8) == d.generate_state(8)).all()


def test_draws_are_deterministic_and_independent_of_the_run_count() -> None:
    c = parse(MINIMAL)
    more = replace(c, faulty_runs=400)
    assert [c.draw("faulty", i) for i in range(4)] == [more.draw("faulty", i) for i in range(4)]
    other = replace(c, root_seed=6)
    assert c.draw("faulty", 0).flight_seed != other.draw("faulty", 0).flight_seed


def test_draws_stay_within_their_dispersions() -> None:
    c = parse(MINIMAL)
    draws = [c.draw("faulty", i) for i in range(300)]
    mags = {d.magnitude for d in draws}
    assert mags == {0.1, 0.3}
    onsets = np.array([d.onset for d in draws])
    assert onsets.min() >= 20.0 and onsets.max() <= 30.0 and onsets.std() > 2.0
    speeds = np.array([math.hypot(*d.wind) for d in draws])
    assert speeds.max() <= 3.0 + 1e-12 and speeds.min() >= 0.0
    assert {d.turbulence for d in draws} == {"none", "light"}
    assert {d.unit for d in draws} == {0, 1}
    assert all(d.unit == d.index % 2 for d in draws)
    assert all(d.noise_scale == 2.0 and 0.5 <= d.bias_scale <= 1.5 for d in draws)
    assert len({d.flight_seed for d in draws}) == 300


def test_fdi_units_own_the_parameter_draw() -> None:
    c = parse(MINIMAL)
    u0, u1 = c.unit(0), c.unit(1)
    assert u0.parameter_seed != u1.parameter_seed and 0 <= u0.parameter_error <= 0.1
    runs = [c.draw("faulty", i) for i in (0, 2)] + [c.calibration_draw(0, j) for j in range(3)]
    assert {(d.parameter_seed, d.parameter_error) for d in runs} == {(u0.parameter_seed, u0.parameter_error)}
    assert c.calibration_draw(0, 1).flight_seed != c.calibration_draw(1, 1).flight_seed
    assert c.calibration_draw(0, 0).family is None


def test_scenario_applies_the_draw() -> None:
    c = parse(MINIMAL)
    d = c.draw("faulty", 1)
    s = c.scenario(d)
    (f,) = s.faults
    assert (f.kind, f.target, f.start, f.magnitude) == ("propeller_damage", "propeller", d.onset, d.magnitude)
    assert (s.truth.wind.north, s.truth.wind.east) == d.wind
    assert s.truth.turbulence.level == d.turbulence
    assert s.fdi.parameter_error == d.parameter_error
    base_gyro = c.base.truth.sensor("gyroscope").error("p_m")
    gyro = s.truth.sensor("gyroscope").error("p_m")
    assert gyro.bias == pytest.approx(base_gyro.bias * d.bias_scale)
    assert gyro.noise == pytest.approx(base_gyro.noise * 2.0)
    free = c.scenario(c.draw("fault_free", 0))
    assert free.faults == () and free.onset is None


def test_turbulence_intensity_dispersion() -> None:
    text = MINIMAL.replace(
        "  turbulence: [none, light]\n",
        "  turbulence: {level: light, wind_speed_20ft: {uniform: [0.0, 2.0]}}\n",
    )
    c = parse(text)
    d = [c.draw("fault_free", i) for i in range(50)]
    w = [x.turbulence_wind for x in d]
    assert all(0.0 <= v <= 2.0 for v in w) and len(set(w)) == 50
    t = c.scenario(d[0]).truth.turbulence
    assert t.level == "light" and t.resolved == (d[0].turbulence_wind, 3)
    assert "severity" in error(text.replace("{uniform: [0.0, 2.0]}}", "{uniform: [0.0, 2.0]}, severity: 9}"))


def test_fingerprint_ignores_counts_and_statistics_but_not_seeds() -> None:
    c = parse(MINIMAL)
    assert c.fingerprint() == replace(c, faulty_runs=99, fault_free_runs=7, name="x").fingerprint()
    assert c.fingerprint() != replace(c, root_seed=1).fingerprint()
    assert c.fingerprint() != replace(c, calibration_flights=4).fingerprint()
    assert c.fingerprint() != replace(c, fdi_units=3).fingerprint()
    assert c.fingerprint("code-a") != c.fingerprint("code-b")


def test_bins() -> None:
    c = parse(MINIMAL)
    assert c.faults[0].magnitude_bins() == ((0.1, 0.1), (0.3, 0.3))
    assert dispersion_bins(Uniform(0.0, 0.4), [0.0, 0.25, 0.4]) == ((0.0, 0.25), (0.25, 0.4))
    assert "strictly increasing" in error(MINIMAL.replace("    onset:", "    bins: [0.3, 0.1]\n    onset:"))


def test_threshold_overrides_replace_only_the_given_keys() -> None:
    c = parse(MINIMAL.replace("root_seed: 5\n", "root_seed: 5\nthresholds: {lowpass: 1.0, margin: 2.0}\n"))
    base = parse(MINIMAL).base.fdi.thresholds
    got = c.base.fdi.thresholds
    assert (got.lowpass, got.margin) == (1.0, 2.0)
    assert replace(got, lowpass=base.lowpass, margin=base.margin) == base  # the rest is the base's
    assert c.fingerprint() != parse(MINIMAL).fingerprint()  # stored rows are not reused


def test_threshold_override_errors_are_located() -> None:
    msg = error(MINIMAL.replace("root_seed: 5\n", "root_seed: 5\nthresholds: {lowpas: 1.0}\n"))
    assert msg.startswith("c.yaml:4: thresholds.lowpas: unknown key") and "did you mean 'lowpass'" in msg
    msg = error(MINIMAL.replace("root_seed: 5\n", "root_seed: 5\nthresholds: {lowpass: 100}\n"))
    assert "thresholds.lowpass" in msg and "60" in msg
    # an override that moves the tare window past an onset is caught like a base scenario's
    msg = error(MINIMAL.replace("root_seed: 5\n", "root_seed: 5\nthresholds: {baseline: 20.0}\n"))
    assert "faults[0].onset" in msg and "tare windows (25 s)" in msg


def test_shipped_lowpass_campaign_differs_only_in_the_filter() -> None:
    a = load_campaign(SHIPPED)
    b = load_campaign(SHIPPED.with_name("prop_blade_mc_lowpass.yaml"))
    assert b.base.fdi.thresholds.lowpass == 1.0 and a.base.fdi.thresholds.lowpass == 0.0
    assert replace(b.base.fdi.thresholds, lowpass=0.0) == a.base.fdi.thresholds
    assert (b.root_seed, b.faults, b.dispersions, b.fdi_units) == (
        a.root_seed,
        a.faults,
        a.dispersions,
        a.fdi_units,
    )
