# The paper's blade-damage experiment seen by a second, user-written FDI model: the compact
# propulsion and air-data model fdi/models/propulsion_airdata.yaml, bound to the same truth
# aircraft by its own binding file.   `testbed run scenarios/propulsion_blade.yaml`
# All values SI: m, s, rad, m/s.
name: propulsion_blade
description: >
  The Sec. V-C flight of prop_blade.yaml (40 s of cruise at 15 m/s and 100 m, calm air, a light
  mean wind and a gentle turn) with 40 % blade damage at 31.5 s, diagnosed by the compact
  propulsion and air-data model instead of the paper's full UAV model. Its rotor power balance
  (motor shaft power against propeller power, integrated and compared with the rpm sensor) sees
  the damage; the model cannot tell the propeller from a Pitot or armature fault (one structural
  ambiguity group), so isolation must name that group. FDI parameters off by up to 10 %.
seed: 7
aircraft: skywalker2013
model: propulsion_airdata

flight:
  duration: 40.0
  dt: 0.005
  log_rate: 100.0
  warmup: 20.0
  initial: {altitude: 100.0, airspeed: 15.0, heading: 0.0}
  wind: {north: 1.0, east: 0.5, down: 0.0}
  turbulence: none
  mission:
    commands:
      - {time: 12.0, heading: 0.35}

sensors: {}

faults:
  - kind: propeller_damage
    target: propeller
    start: 31.5
    magnitude: 0.4

fdi:
  parameter_error: 0.1
  bank: selected
  integrator: rk4
  thresholds:
    false_alarm_budget: 0.01
    calibration_flights: 16
    quantile: empirical
    margin: 1.5
    settling: 5.0
    filter: {kind: persistence, k: 25, n: 50}
