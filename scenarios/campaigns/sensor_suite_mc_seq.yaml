# sensor_suite_mc.yaml with the sequential tests of prop_blade_mc_seq.yaml (identification off,
# CUSUM on the bias-tracking filter's innovations, 0.1 false alarms per flight hour).
# Isolation across the whole sensor suite (issue 15, item 4): the Sec. V-C flight
# (scenarios/prop_blade.yaml) with one fault among the propeller, the motor winding, a stuck
# elevator and faults of every sensor family the FDI model reads, at realistic magnitudes
# (docs/sensor_faults.md gives each magnitude's source), plus fault-free runs.
#   testbed campaign scenarios/campaigns/sensor_suite_mc_seq.yaml
# All values SI: m, s, rad, m/s, Pa, A, V.
name: sensor_suite_mc_seq
description: >
  One of seventeen faults at an onset between 20 and 32 s of the 40 s Sec. V-C flight: blade
  damage (20-50 %), winding resistance +100-200 %, the elevator stuck where it is, gyro biases of
  0.02 rad/s on p, q and r, accelerometer biases of 0.3 m/s^2 on x and z, a heading bias of
  5 deg, a barometer drift of 1.2 Pa/s (0.1 m/s of indicated altitude), a GPS altitude jump of
  10 m, the GPS receiver frozen (every output held), a Pitot bias of -25 Pa (an airspeed
  reading about 0.9 of the truth at 15 m/s) or +50, +100, +150 Pa, a current-sensor bias of +2-4 A and gain error of -10 %, a voltage gain
  error of -5 %, the rpm sensor dropping out; plus fault-free runs. Four FDI units (parameters
  off by up to 10 %) calibrated on 16 dispersed fault-free flights each; light turbulence, a
  mean wind of 0-3 m/s and sensor turn-on biases scaled by 0.5-1.5, as in mixed_faults_mc; sequential tests set for 0.1 false alarms per flight hour.
base: ../prop_blade.yaml
thresholds: {sequential: {false_alarms_per_hour: 0.1, block: 10.0}}
root_seed: 20261218

runs:
  faulty: 160
  fault_free: 32
calibration:
  fdi_units: 4
  flights: 16

faults:
  - {kind: propeller_damage, target: propeller, magnitude: {uniform: [0.2, 0.5]}, onset: {uniform: [20.0, 32.0]}}
  - {kind: motor_resistance, target: motor, magnitude: {uniform: [1.0, 2.0]}, onset: {uniform: [20.0, 32.0]}}
  - {kind: surface_stuck, target: elevator, onset: {uniform: [20.0, 32.0]}}              # held where it is
  - {kind: sensor_bias, target: p_m, magnitude: 0.02, onset: {uniform: [20.0, 32.0]}}
  - {kind: sensor_bias, target: q_m, magnitude: 0.02, onset: {uniform: [20.0, 32.0]}}
  - {kind: sensor_bias, target: r_m, magnitude: 0.02, onset: {uniform: [20.0, 32.0]}}
  - {kind: sensor_bias, target: a_m_x, magnitude: 0.3, onset: {uniform: [20.0, 32.0]}}
  - {kind: sensor_bias, target: a_m_z, magnitude: 0.3, onset: {uniform: [20.0, 32.0]}}
  - {kind: sensor_bias, target: psi_m, magnitude: 0.0873, onset: {uniform: [20.0, 32.0]}}
  - {kind: sensor_drift, target: P_bar, magnitude: 1.2, onset: {uniform: [20.0, 32.0]}}
  - {kind: sensor_bias, target: z_gps, magnitude: 10.0, onset: {uniform: [20.0, 32.0]}}
  - {kind: sensor_stuck, target: gps, onset: {uniform: [20.0, 32.0]}}                     # every GPS output frozen
  - {kind: sensor_bias, target: Pt_m, magnitude: [-25.0, 50.0, 100.0, 150.0], onset: {uniform: [20.0, 32.0]}}
  - {kind: sensor_bias, target: I_mot_m, magnitude: {uniform: [2.0, 4.0]}, onset: {uniform: [20.0, 32.0]}}
  - {kind: sensor_scale, target: I_mot_m, magnitude: -0.1, onset: {uniform: [20.0, 32.0]}}
  - {kind: sensor_scale, target: V_mot_m, magnitude: -0.05, onset: {uniform: [20.0, 32.0]}}
  - {kind: sensor_dropout, target: n_m, magnitude: 1.0, onset: {uniform: [20.0, 32.0]}}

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
