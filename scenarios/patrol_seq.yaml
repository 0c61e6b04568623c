# scenarios/patrol.yaml with an identified FDI unit and sequential, rate-set detection.
# Turns, climbs, descents and speed changes at 18 m/s and 150 m, a 4 m/s crosswind, light
# Dryden turbulence; 20 % blade damage at 200 s, during the second climb.
#   testbed run scenarios/patrol_seq.yaml
# All values SI: m, s, rad, m/s.
name: patrol_seq
description: >
  Five minutes of patrol at 18 m/s and 150 m in light MIL-F-8785C turbulence with a 4 m/s mean
  crosswind: a racetrack of four turns, climbs of 20 m, descents and speed changes between 16 and
  20 m/s, as a mapping or surveillance UAV flies. Blade damage of 20 % (loss of C_T and C_P) at
  200 s, inside a climb. The FDI unit's parameters are each off by up to 10 % and are
  identified on two fault-free patrols; its sequential tests are set for 0.1 false alarms
  per flight hour on ten more.
seed: 3
aircraft: skywalker2013
model: fixed_wing_uav

flight:
  duration: 300.0
  dt: 0.005
  log_rate: 100.0
  warmup: 20.0
  initial: {altitude: 150.0, airspeed: 18.0, heading: 0.0}
  wind: {north: 0.0, east: 4.0, down: 0.0}
  turbulence: light
  mission:
    commands:
      - {time: 30.0, heading: 1.5707963}
      - {time: 60.0, altitude: 170.0}
      - {time: 90.0, heading: 3.1415927, airspeed: 20.0}
      - {time: 120.0, altitude: 150.0}
      - {time: 150.0, heading: -1.5707963, airspeed: 16.0}
      - {time: 195.0, altitude: 170.0}
      - {time: 230.0, heading: 0.0, airspeed: 18.0}
      - {time: 260.0, altitude: 150.0}

sensors: {}

faults:
  - kind: propeller_damage
    target: propeller
    start: 200.0
    magnitude: 0.2

# The FDI unit as an engineer would deploy it: its parameters identified on four fault-free
# patrols (each flight's sensor turn-on biases estimated as nuisance), then a Kalman filter
# tracking the flight's sensor biases, CUSUM tests on its normalised innovations and
# thresholds set for 0.1 false alarms per flight hour on eight more patrols.
fdi:
  parameter_error: 0.1
  bank: selected
  integrator: rk4
  identify: {fit_flights: 2}
  thresholds:
    calibration_flights: 12
    sequential: {false_alarms_per_hour: 0.1}
