# Sensor candidates for fdi/models/fixed_wing_uav.yaml: where a designer could add a sensor
# on the next airframe, with a rough relative cost (1 = a signal the avionics already have,
# 10 = new hardware on the airframe). Used by docs/sensor_placement.md:
#   testbed analyze fdi/models/fixed_wing_uav.yaml --sensor-placement --candidates docs/fixed_wing_uav.sensors.yaml
description: Candidate sensor locations for the Skywalker 2013 UAV model.
sensor_candidates:
  V_bat: {cost: 2, note: "battery open-circuit voltage estimate (BMS: SoC by coulomb counting -> OCV curve)"}
  delta_t: {cost: 1, note: "ESC duty-cycle telemetry"}
  n_mot: {cost: 1, note: "ESC electrical-RPM telemetry (motor side of c97)"}
  P_elec: {cost: 1, note: "power-module power reading V*I"}
  delta_a: {cost: 3, note: "aileron servo position feedback"}
  delta_e: {cost: 3, note: "elevator servo position feedback"}
  delta_r: {cost: 3, note: "rudder servo position feedback"}
  dpn: {cost: 1, note: "GPS north velocity"}
  dpe: {cost: 1, note: "GPS east velocity"}
  dpd: {cost: 1, note: "GPS down velocity"}
  dp: {cost: 10, note: "angular accelerometer, roll"}
  dq: {cost: 10, note: "angular accelerometer, pitch"}
  dr: {cost: 10, note: "angular accelerometer, yaw"}
  F_p_x: {cost: 20, note: "thrust load cell in the motor mount"}
  T_p_x: {cost: 20, note: "reaction-torque cell in the motor mount"}
