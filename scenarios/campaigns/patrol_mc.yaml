# The long-flight campaign: 400 five-minute manoeuvring patrols without a fault (over 30
# monitored flight hours) and 90 with 20, 30 or 40 % blade damage at a random time, for an
# identified FDI unit with sequential tests set for 0.1 false alarms per flight hour.
#   testbed campaign scenarios/campaigns/patrol_mc.yaml        (all cores; resumable)
# All values SI: m, s, rad, m/s.
name: patrol_mc
description: >
  Five-minute patrols of scenarios/patrol_seq.yaml (turns, climbs, descents, speed changes)
  in calm, light or moderate MIL-F-8785C turbulence with a mean wind of 0-5 m/s from any
  direction and dispersed sensor turn-on biases. Four FDI units, each with its own parameter
  errors (up to 10 %), identified on two fault-free patrols of their own and calibrated on
  twenty more. Blade damage (loss of C_T and C_P) of 20, 30 or 40 % starts at a random time
  between 40 and 280 s.
base: ../patrol_seq.yaml
root_seed: 20261216

runs:
  faulty: 90
  fault_free: 400
calibration:
  fdi_units: 4
  flights: 22            # 2 identify the unit, 20 (100 min) set its thresholds

faults:
  - kind: propeller_damage
    target: propeller
    magnitude: [0.20, 0.30, 0.40]
    onset: {uniform: [40.0, 280.0]}
    profile: step

dispersions:
  wind:
    speed: {uniform: [0.0, 5.0]}
    direction: {uniform: [0.0, 6.283185]}
  turbulence: [none, light, moderate]
  parameter_error: 0.1
  sensors:
    bias_scale: {uniform: [0.5, 1.5]}
    noise_scale: 1.0

statistics:
  confidence: 0.95
  multipliers: {from: 0.5, to: 5.0, count: 48}

executor:
  kind: process
  workers: null          # every core
