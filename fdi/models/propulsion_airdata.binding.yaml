# How the propulsion_airdata FDI model (propulsion_airdata.yaml) meets the skywalker2013 truth
# aircraft. The model names its signals its own way; this file maps them onto the flight log.
model: propulsion_airdata
aircraft: skywalker2013

signals:
  rpm_sensor: {channel: n_m, unit: "rev/s"}
  volt_sensor: {channel: V_mot_m, unit: "V"}
  amp_sensor: {channel: I_mot_m, unit: "A"}
  baro: {channel: P_bar, unit: "Pa"}
  pitot: {channel: Pt_m, unit: "Pa"}
  oat: {channel: T_m, unit: "K"}
  gps_alt: {channel: z_gps, unit: "m"}

# Sensor channel -> its sensor equation here, and the bias emulated for isolation.
sensors:
  n_m: {equation: y_rpm, fault_size: 2.0, bias_std: 0.1}
  V_mot_m: {equation: y_volt, fault_size: 0.5, bias_std: 0.126}
  I_mot_m: {equation: y_amp, fault_size: 1.0, bias_std: 0.4}
  P_bar: {equation: y_baro, fault_size: 100.0, bias_std: 30.0, bias_tau: 600.0}
  Pt_m: {equation: y_pitot, fault_size: 20.0, bias_std: 2.0}
  T_m: {equation: y_oat, fault_size: 2.0, bias_std: 0.5}
  z_gps: {equation: y_gps_alt, fault_size: 5.0, bias_std: 2.0, bias_tau: 1100.0}

components:
  propeller:
    equations: [cp_polynomial]
    faults: {propeller_damage: [propeller]}
    emulate: {parameters: {"C_P_*": 1.25}, one_way: true}   # C_P / (1 - 0.2): 20 % blade damage
    estimate: {label: blade damage, parameters: ["C_P_*"], effect: loss, size: 0.1, range: [-0.5, 0.95], reference: 0.3}
  motor:
    equations: [winding_drop]
    faults: {motor_resistance: [motor]}
    emulate: {parameters: {R_m: 0.5}, one_way: true}       # the winding resistance doubled
    estimate: {label: winding resistance increase, parameters: [R_m], effect: increase, size: 0.5, range: [-0.9, 20.0], reference: 1.0}

groups:
  propeller: propeller
  motor: motor
  airdata: air data
  sensors: sensors

exact_parameter_groups: [environment, home]

highlight:
  label: propeller power balance
  residual: y_rpm
  requires: [cp_polynomial, rotor_balance]
  closest_to: [advance_ratio, cp_polynomial, prop_power, rotor_balance, d_n, y_rpm, emf_constant,
               winding_drop, armature_current, shaft_power, y_volt, y_amp, y_pitot, pitot_static,
               y_baro, y_oat, gas_law]

# Data validity of the sensor channels on simulated flights (testbed.run.validity): the same
# sensors and limits as fixed_wing_uav.binding.yaml, which gives the physical reasons.
validity:
  channels:
    n_m: {range: [-5.0, 500.0], max_rate: 3000.0}
    V_mot_m: {range: [-1.0, 60.0]}
    I_mot_m: {range: [-5.0, 120.0]}
    P_bar: {range: [1000.0, 120000.0], max_rate: 10000.0}
    Pt_m: {range: [1000.0, 127000.0], max_rate: 5000.0}
    T_m: {range: [233.15, 358.15], max_rate: 50.0}
    z_gps: {range: [-500.0, 18000.0], max_rate: 50.0}
