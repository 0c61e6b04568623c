# prop_blade_mc.yaml with one change: sequential detection (a bias filter, whitened
# innovations, two-sided CUSUM) with thresholds set for 0.1 false alarms per flight hour,
# instead of persistence-filtered bands. Same root seed, runs, units and dispersions, so
# `testbed compare` of the three prop_blade_mc campaigns compares the tests alone.
#   testbed campaign scenarios/campaigns/prop_blade_mc_seq.yaml
name: prop_blade_mc_seq
description: >
  The prop_blade_mc campaign (blade damage of 5 to 40 % at an onset in [20, 32] s, five FDI
  units with parameters off by up to 10 %, dispersed wind, Dryden turbulence and sensor
  biases, 150 faulty and 50 fault-free runs) with sequential tests set for 0.1 false alarms
  per flight hour. Sixteen 40 s calibration flights are 0.11 monitored hours, so the rate is
  extrapolated by the extreme-value fit, and the campaign says so.
base: ../prop_blade.yaml
thresholds: {sequential: {false_alarms_per_hour: 0.1, block: 10.0}}
root_seed: 20240617

runs:
  faulty: 150
  fault_free: 50
calibration:
  fdi_units: 5
  flights: 16

faults:
  - kind: propeller_damage
    target: propeller
    magnitude: [0.05, 0.10, 0.20, 0.30, 0.40]
    onset: {uniform: [20.0, 32.0]}
    profile: step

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
