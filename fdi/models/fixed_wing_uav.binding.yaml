# How the fixed_wing_uav FDI model (fixed_wing_uav.yaml) meets the skywalker2013 truth
# aircraft: which log channel feeds each known variable, which model equations each
# injectable fault violates, and how each fault hypothesis is emulated for isolation.
# Parsed once into a frozen testbed.config.ModelBinding and checked against the model and
# the aircraft at load time (`testbed scenarios --schema binding` prints its JSON Schema).
# SI units, radians.
model: fixed_wing_uav
aircraft: skywalker2013

# Known variable of the model -> flight-log channel and its unit (Table XI and the inputs).
signals:
  a_m_x: {channel: a_m_x, unit: "m/s^2"}
  a_m_y: {channel: a_m_y, unit: "m/s^2"}
  a_m_z: {channel: a_m_z, unit: "m/s^2"}
  p_m: {channel: p_m, unit: "rad/s"}
  q_m: {channel: q_m, unit: "rad/s"}
  r_m: {channel: r_m, unit: "rad/s"}
  phi_m: {channel: phi_m, unit: "rad"}
  theta_m: {channel: theta_m, unit: "rad"}
  psi_m: {channel: psi_m, unit: "rad"}
  lat_gps: {channel: lat_gps, unit: "rad"}
  lon_gps: {channel: lon_gps, unit: "rad"}
  z_gps: {channel: z_gps, unit: "m"}
  Vg_gps: {channel: Vg_gps, unit: "m/s"}
  chi_gps: {channel: chi_gps, unit: "rad"}
  P_bar: {channel: P_bar, unit: "Pa"}
  T_m: {channel: T_m, unit: "K"}
  Pt_m: {channel: Pt_m, unit: "Pa"}
  alpha_m: {channel: alpha_m, unit: "rad"}
  beta_m: {channel: beta_m, unit: "rad"}
  V_mot_m: {channel: V_mot_m, unit: "V"}
  I_mot_m: {channel: I_mot_m, unit: "A"}
  n_m: {channel: n_m, unit: "rev/s"}
  delta_a_inp: {channel: delta_a_inp, unit: "rad"}
  delta_e_inp: {channel: delta_e_inp, unit: "rad"}
  delta_r_inp: {channel: delta_r_inp, unit: "rad"}
  delta_t_inp: {channel: delta_t_inp, unit: "-"}

# Measured channel -> its sensor equation (s1-s22), the reference fault size used to emulate
# a bias of that sensor (about 5-10 times its noise, in the channel's unit), and the sensor's
# turn-on bias from its datasheet (1-sigma, and the correlation time of a slowly wandering
# one): the FDI unit estimates each flight's biases online (testbed.run.compensation). A fault
# of the sensor is the hypothesis "sensor:<channel>"; isolation estimates its bias (a term on
# the reading, in the channel's unit) and, where `estimate` lists it, its relative gain error
# (testbed.run.estimation).
sensors:
  a_m_x: {equation: s1, fault_size: 0.5, bias_std: 0.2}
  a_m_y: {equation: s2, fault_size: 0.5, bias_std: 0.2}
  a_m_z: {equation: s3, fault_size: 0.5, bias_std: 0.2}
  p_m: {equation: s4, fault_size: 0.02, bias_std: 0.008726646259971648}
  q_m: {equation: s5, fault_size: 0.02, bias_std: 0.008726646259971648}
  r_m: {equation: s6, fault_size: 0.02, bias_std: 0.008726646259971648}
  phi_m: {equation: s7, fault_size: 0.05, bias_std: 0.008726646259971648}
  theta_m: {equation: s8, fault_size: 0.05, bias_std: 0.008726646259971648}
  psi_m: {equation: s9, fault_size: 0.05, bias_std: 0.008726646259971648}
  lat_gps: {equation: s10, fault_size: 7.849293563579278e-07, bias_std: 1.570e-07, bias_tau: 1100.0}   # 5 m / 6.37e6 m
  lon_gps: {equation: s11, fault_size: 1.0e-06, bias_std: 2.000e-07, bias_tau: 1100.0}                 # 5 m / 5.0e6 m
  z_gps: {equation: s12, fault_size: 5.0, bias_std: 2.0, bias_tau: 1100.0}
  Vg_gps: {equation: s13, fault_size: 1.0, bias_std: 0.01}
  chi_gps: {equation: s14, fault_size: 0.1, bias_std: 0.0006}
  P_bar: {equation: s15, fault_size: 100.0, bias_std: 30.0, bias_tau: 600.0}
  T_m: {equation: s16, fault_size: 2.0, bias_std: 0.5}
  Pt_m: {equation: s17, fault_size: 20.0, bias_std: 2.0, estimate: [bias, gain]}
  alpha_m: {equation: s18, fault_size: 0.05, bias_std: 0.008726646259971648}
  beta_m: {equation: s19, fault_size: 0.05, bias_std: 0.008726646259971648}
  V_mot_m: {equation: s20, fault_size: 0.5, bias_std: 0.126}
  I_mot_m: {equation: s21, fault_size: 1.0, bias_std: 0.4, estimate: [bias, gain]}
  n_m: {equation: s22, fault_size: 2.0, bias_std: 0.1}

# Physical components: the model equations a fault of the component violates, the truth
# faults (kind: targets) that act on it, and how the hypothesis is emulated on a fault-free
# flight (numerical fault sensitivity, testbed.run.sensitivity):
#   parameters: FDI parameter (glob) -> factor, the model mismatch of a reference fault;
#   jam: the input variable whose surface sticks at the start of detection.
# estimate: the fault parameter isolation fits after an alarm (testbed.run.estimation), in the
# unit of the truth fault's magnitude: FDI parameters scaled by 1 - x (effect: loss) or 1 + x
# (effect: increase), or an input stuck at the constant x; size is its typical size; reference:
# the magnitude of a fault of the first kind in faults flown in the truth model to calibrate
# the margin level (what the FDI model does not reproduce of a real fault).
# one_way: the fault has a single physical sign (damage lowers C_T and C_P, a winding
# resistance rises); biases and jams may have either sign.
components:
  propeller:
    # Sec. V-C: blade damage changes the C_T(J) and C_P(J) polynomials
    equations: [c93, c95]
    faults: {propeller_damage: [propeller]}
    emulate: {parameters: {"C_T_*": 1.25, "C_P_*": 1.25}, one_way: true}   # 1 / (1 - 0.2): 20 % damage
    estimate: {label: blade damage, parameters: ["C_T_*", "C_P_*"], effect: loss, size: 0.1, range: [-0.5, 0.95], reference: 0.3}
  motor:
    # E_i = V_mot - I_mot R_m
    equations: [c99]
    faults: {motor_resistance: [motor]}
    emulate: {parameters: {R_m: 0.5}, one_way: true}                       # the winding resistance doubled
    estimate: {label: winding resistance increase, parameters: [R_m], effect: increase, size: 0.5, range: [-0.9, 20.0], reference: 1.0}
  rotor:
    # dn_p = (P_mot - P_p) / (2 pi omega_p (J_p + J_mot)): the rotor's inertia (a thrown
    # balance weight, a slipping hub); no truth fault acts on it, but isolation must be able
    # to rule it out
    equations: [c96]
    estimate: {label: rotor inertia change, parameters: [J_p, J_mot], effect: increase, size: 0.2, range: [-0.9, 10.0]}
  motor bearings:
    # I_i = I_mot - I_0 - E_i / R_1: the no-load current (bearing friction, iron losses)
    equations: [c101]
    estimate: {label: no-load current increase, parameters: [I_0], effect: increase, size: 0.5, range: [-0.9, 20.0]}
  battery/ESC:
    # V_mot = delta_t (V_bat - delta_t I_mot (R_bat + R_s)); V_bat is unknown, so c103 is
    # structurally undetectable (the paper's result)
    equations: [c103]
    faults: {battery_resistance: [battery], battery_voltage_drop: [battery]}
  aileron:
    equations: [c117]                      # delta_a = delta_a_inp
    faults: {surface_stuck: [aileron], surface_loss: [aileron]}
    emulate: {jam: delta_a_inp}
    estimate: {label: "stuck aileron [rad]", input: delta_a_inp, size: 0.02, range: [-0.6, 0.6]}
  elevator:
    equations: [c118]
    faults: {surface_stuck: [elevator], surface_loss: [elevator]}
    emulate: {jam: delta_e_inp}
    estimate: {label: "stuck elevator [rad]", input: delta_e_inp, size: 0.02, range: [-0.6, 0.6]}
  rudder:
    equations: [c120]
    faults: {surface_stuck: [rudder], surface_loss: [rudder]}
    emulate: {jam: delta_r_inp}
    estimate: {label: "stuck rudder [rad]", input: delta_r_inp, size: 0.02, range: [-0.6, 0.6]}

# Component of every other fault-susceptible equation, by its model group.
groups:
  propulsion: propeller
  motor: motor
  aerodynamics: airframe aerodynamics
  parameters: mass and inertia
  inputs: actuators
  sensors: sensors

# Residual equations that equate two angles: their residual is wrapped to (-pi, pi]
# (fixed_wing_uav.md: s9 and s14 wrap at +-pi; c8 is an atan2 course).
angle_residuals: [c8, s9, s14]

# Parameter groups of the aircraft's parameter file that are physical constants, not model
# parameters: the FDI unit's parameter error leaves them exact.
exact_parameter_groups: [environment, home]

# The residual plotted first and named in summary.json: the Sec. V-C propeller residual, the
# generator with residual equation s22 over c95 and c96 closest to the paper's set.
highlight:
  label: Sec. V-C propeller residual
  residual: s22
  requires: [c95, c96]
  closest_to: [c91, c92, c94, c95, c96, c99, c100, c101, c107, c109, c110, c112, c113,
               s12, s17, s20, s21, s22, d_n_p]

# Data validity of the sensor channels on simulated flights (testbed.run.validity; docs/
# detection.md): a channel with no finite sample for `gap` sensor periods has dropped out, one
# exactly constant for `frozen` s (at least `frozen_samples` sensor samples; every sensor of the
# suite has white noise, so a healthy one never repeats a value) is frozen. Per channel, in its
# unit: `range`, the physically possible readings (the sensor's full scale, or what the airframe
# can reach); `max_rate`, the fastest physical change between two sensor samples plus a 10-sigma
# step of the sensor's white noise (10 sqrt(2) sigma x rate). Measured on fault-free 300 s
# flights in moderate turbulence (cruise_turns, patrol), the largest steps are 5-30 % of these.
# The motor voltage and current have no rate limit: the ESC output steps with the throttle.
validity:
  frozen: 1.0
  frozen_samples: 5
  gap: 3.0
  channels:
    # MEMS accelerometer full scale +-16 g; jerk: a 2 g step in one 10 ms sample (noise: 42)
    a_m_x: {range: [-156.9, 156.9], max_rate: 2000.0}
    a_m_y: {range: [-156.9, 156.9], max_rate: 2000.0}
    a_m_z: {range: [-156.9, 156.9], max_rate: 2000.0}
    # gyroscope full scale +-2000 deg/s; angular acceleration of a 2 kg airframe < 50 rad/s^2
    # (measured <= 7.5 in moderate turbulence; noise: 2.5)
    p_m: {range: [-34.9, 34.9], max_rate: 50.0}
    q_m: {range: [-34.9, 34.9], max_rate: 50.0}
    r_m: {range: [-34.9, 34.9], max_rate: 50.0}
    # Euler angles: roll and heading in (-pi, pi], pitch in [-pi/2, pi/2]; attitude rates
    # < 15 rad/s (noise: 3.7)
    phi_m: {range: [-3.1416, 3.1416], max_rate: 20.0}
    theta_m: {range: [-1.6, 1.6], max_rate: 20.0}
    psi_m: {range: [-3.1416, 3.1416], max_rate: 20.0, angle: true}
    # GPS: latitude and longitude on the globe; 100 m/s over ground at most (1.6e-5 rad/s of
    # latitude, 3.1e-5 rad/s of longitude up to 60 deg latitude), noise 0.2 m at 5 Hz: 2.2e-6
    lat_gps: {range: [-1.5708, 1.5708], max_rate: 2.0e-5}
    lon_gps: {range: [-3.1416, 3.1416], max_rate: 4.0e-5, angle: true}
    # altitude from the Dead Sea (-430 m) to the 18 km COCOM limit; climb < 20 m/s (noise: 28)
    z_gps: {range: [-500.0, 18000.0], max_rate: 50.0}
    # ground speed of a small UAV < 100 m/s; acceleration < 20 m/s^2 (noise: 3.5)
    Vg_gps: {range: [0.0, 100.0], max_rate: 25.0}
    # course: turn rate < 2 rad/s, course noise 0.05 m/s / Vg (3.5 rad/s at 1 m/s)
    chi_gps: {range: [-3.1416, 3.1416], max_rate: 10.0, angle: true}
    # barometer full scale 10-1200 mbar (MS5611); 20 m/s of climb is 240 Pa/s (noise: 7100)
    P_bar: {range: [1000.0, 120000.0], max_rate: 10000.0}
    # thermometer operating range -40 to +85 degC (noise 0.2 K at 10 Hz: 28)
    T_m: {range: [233.15, 358.15], max_rate: 50.0}
    # total pressure: static range plus the dynamic pressure at 100 m/s (6.1 kPa); a gust of
    # 20 m/s^2 at 30 m/s changes it by 720 Pa/s (noise: 2800)
    Pt_m: {range: [1000.0, 127000.0], max_rate: 5000.0}
    # vanes: +-90 deg of travel; gust-driven angle rates < 15 rad/s (noise: 3.7)
    alpha_m: {range: [-1.5708, 1.5708], max_rate: 20.0}
    beta_m: {range: [-1.5708, 1.5708], max_rate: 20.0}
    # power module: 0-60 V and 0-120 A; the lower bounds sit 16-25 sigma of the sensor noise
    # below a zero reading (a stopped motor reads noise around 0)
    V_mot_m: {range: [-1.0, 60.0]}
    I_mot_m: {range: [-5.0, 120.0]}
    # rpm: up to 30000 rpm; spin-up of the motor and propeller < 1500 rev/s^2 (noise: 212)
    n_m: {range: [-5.0, 500.0], max_rate: 3000.0}
