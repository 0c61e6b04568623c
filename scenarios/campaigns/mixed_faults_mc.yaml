# Isolation across components: the Sec. V-C flight (scenarios/prop_blade.yaml) with one of
# four faults the single-run scenarios isolate (propeller damage, doubled-to-tripled winding
# resistance, a motor-current sensor bias, a Pitot bias), dispersed like prop_blade_mc.
#   testbed campaign scenarios/campaigns/mixed_faults_mc.yaml
# All values SI: m, s, rad, m/s, Pa, A.
name: mixed_faults_mc
description: >
  One of four faults at an onset between 20 and 32 s of the 40 s Sec. V-C flight: propeller
  blade damage (30-50 % of C_T and C_P lost), motor winding resistance x2-x3, a motor-current
  sensor bias of +2 to +4 A, a Pitot bias of +50 to +150 Pa; plus fault-free runs. Five FDI
  units (parameters off by up to 10 %) calibrated on 16 dispersed fault-free flights each;
  turbulence from calm to a quarter of the MIL-F-8785C light preset, a mean wind of 0-3 m/s and
  sensor turn-on biases scaled by 0.5-1.5, as in prop_blade_mc. The confusion matrix says
  which component the bank blames for each injected one.
base: ../prop_blade.yaml
root_seed: 20261213

runs:
  faulty: 160
  fault_free: 40
calibration:
  fdi_units: 5
  flights: 16

faults:
  - kind: propeller_damage
    target: propeller
    magnitude: {uniform: [0.3, 0.5]}
    onset: {uniform: [20.0, 32.0]}
  - kind: motor_resistance
    target: motor
    magnitude: {uniform: [2.0, 3.0]}
    onset: {uniform: [20.0, 32.0]}
  - kind: sensor_bias
    target: I_mot_m
    magnitude: {uniform: [2.0, 4.0]}
    onset: {uniform: [20.0, 32.0]}
  - kind: sensor_bias
    target: Pt_m
    magnitude: {uniform: [50.0, 150.0]}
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

executor:
  kind: process
  workers: null
