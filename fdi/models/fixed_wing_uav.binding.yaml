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
