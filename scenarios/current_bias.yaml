# Current-sensor bias: +3 A offset on the motor current sensor at 25 s.
# All values SI: m, s, rad, m/s.
name: current_bias
description: >
  Sensor fault: at 25 s the motor current sensor gains a +3 A offset (a Hall-effect sensor
  zero shift after a supply glitch; 7.5 % of its 40 A full scale, about 55 % of the 5.4 A
  cruise current, 15x its 0.2 A noise; in the dispersed mixed_faults_mc campaign +2 to +2.5 A
  is detected in 12 of 15 runs). It violates s21 (I_mot_m = I_mot). Expected: detected within seconds and
  isolated to the current sensor, not to the propeller or the motor, whose power-balance
  residuals also see it.
seed: 11
aircraft: skywalker2013
model: fixed_wing_uav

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
  - kind: sensor_bias
    target: I_mot_m
    start: 25.0
    magnitude: 3.0

fdi:
  parameter_error: 0.1
  bank: selected
  thresholds:
    false_alarm_budget: 0.01
    calibration_flights: 16
    margin: 1.5
    settling: 5.0
    baseline: 10.0
    filter: {kind: persistence, k: 25, n: 50}
