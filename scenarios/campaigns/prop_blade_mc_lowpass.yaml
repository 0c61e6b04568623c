# prop_blade_mc.yaml with one change: every residual passes a causal first-order low-pass
# (time constant 1 s) before calibration and detection. Same root seed, runs, units and
# dispersions, so the two campaigns' tables compare the residual evaluation alone.
#   testbed campaign scenarios/campaigns/prop_blade_mc_lowpass.yaml
name: prop_blade_mc_lowpass
description: >
  The prop_blade_mc campaign (blade damage of 5 to 40 % at an onset in [20, 32] s, five FDI
  units with parameters off by up to 10 %, dispersed wind, Dryden turbulence and sensor
  biases, 150 faulty and 50 fault-free runs) with a 1 s low-pass on every residual. The
  propeller residual's fault-free wander is mostly slower than its noise, so filtering
  narrows the calibrated bands relative to a blade-damage step.
base: ../prop_blade.yaml
thresholds: {lowpass: 1.0}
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
