# The second, user-written FDI model (fdi/models/propulsion_airdata.yaml) on dispersed runs of
# its scenario (scenarios/propulsion_blade.yaml): propeller damage, winding resistance and a
# motor-current sensor bias against fault-free runs.
#   testbed campaign scenarios/campaigns/propulsion_mc.yaml
# All values SI: m, s, rad, m/s, A.
name: propulsion_mc
description: >
  One of three faults at an onset between 20 and 32 s of the 40 s flight of propulsion_blade.yaml:
  propeller blade damage (20-50 % of C_T and C_P lost), motor winding resistance x2-x3, a
  motor-current sensor bias of +2 to +4 A; plus fault-free runs. Three FDI units of the compact
  propulsion and air-data model (parameters off by up to 10 %) calibrated on 16 dispersed
  fault-free flights each; turbulence from calm to a quarter of the MIL-F-8785C light preset, a
  mean wind of 0-3 m/s and sensor turn-on biases scaled by 0.5-1.5.
base: ../propulsion_blade.yaml
root_seed: 20261216

runs:
  faulty: 90
  fault_free: 30
calibration:
  fdi_units: 3
  flights: 16

faults:
  - kind: propeller_damage
    magnitude: {uniform: [0.2, 0.5]}
    onset: {uniform: [20.0, 32.0]}
  - kind: motor_resistance
    magnitude: {uniform: [1.0, 2.0]}
    onset: {uniform: [20.0, 32.0]}
  - kind: sensor_bias
    target: I_mot_m
    magnitude: {uniform: [2.0, 4.0]}
    onset: {uniform: [20.0, 32.0]}

dispersions:
  wind:
    speed: {uniform: [0.0, 3.0]}
    direction: {uniform: [0.0, 6.283185]}
  turbulence:
    level: light
    wind_speed_20ft: {uniform: [0.0, 2.0]}
  parameter_error: 0.1
  sensors:
    bias_scale: {uniform: [0.5, 1.5]}
    noise_scale: 1.0

statistics:
  confidence: 0.95
  multipliers: {from: 0.5, to: 5.0, count: 48}
