# How the carbonz_t28 FDI model (carbonz_t28.yaml) meets the logs of the real aircraft: the
# ALFA dataset's processed CSV exports (Keipour, Mousaei & Scherer, IJRR 2021; ICRA 2019).
# No truth aircraft: this model is replayed on recorded logs only (`testbed replay`).
# Columns keep their ROS frames in the files (ENU world, FLU body); the scales below turn them
# into the model's NED / FRD (a sign, or the other horizontal axis). SI units, radians.
model: carbonz_t28

# Measured variable -> its sensor equation: the hypothesis "sensor:<variable>" of isolation.
sensors:
  phi_m: {equation: y_phi, fault_size: 0.05}
  theta_m: {equation: y_theta, fault_size: 0.05}
  psi_m: {equation: y_psi, fault_size: 0.05}
  phi_dot_m: {equation: y_phi_dot, fault_size: 0.1}
  theta_dot_m: {equation: y_theta_dot, fault_size: 0.1}
  psi_dot_m: {equation: y_psi_dot, fault_size: 0.1}
  p_m: {equation: y_p, fault_size: 0.05}
  q_m: {equation: y_q, fault_size: 0.05}
  r_m: {equation: y_r, fault_size: 0.05}
  ax_m: {equation: y_ax, fault_size: 0.5}
  ay_m: {equation: y_ay, fault_size: 0.5}
  az_m: {equation: y_az, fault_size: 0.5}
  vn_m: {equation: y_vn, fault_size: 0.5}
  ve_m: {equation: y_ve, fault_size: 0.5}
  vd_m: {equation: y_vd, fault_size: 0.5}
  vn_dot_m: {equation: y_vn_dot, fault_size: 0.5}
  ve_dot_m: {equation: y_ve_dot, fault_size: 0.5}
  vd_dot_m: {equation: y_vd_dot, fault_size: 0.5}
  eh_m: {equation: y_eh, fault_size: 2.0}
  eV_m: {equation: y_eV, fault_size: 1.0}
  Vg_m: {equation: y_Vg, fault_size: 1.0}
  Va_m: {equation: y_Va, fault_size: 1.0}
  thr_m: {equation: y_thr, fault_size: 0.1}
  h_dot_m: {equation: y_h_dot, fault_size: 0.5}
  climb_m: {equation: y_climb, fault_size: 0.5}
  wn_m: {equation: y_wn, fault_size: 1.0}
  we_m: {equation: y_we, fault_size: 1.0}
  e_roll_m: {equation: y_e_roll, fault_size: 0.1}
  e_pitch_m: {equation: y_e_pitch, fault_size: 0.1}

# Physical components and autopilot functions: the equations a fault of each violates.
components:
  throttle_command:
    equations: [throttle_path]     # the autopilot's throttle output (where ALFA cuts the engine)
  throttle_law:
    equations: [tecs_law]          # the energy controller's throttle demand
  propulsion:
    equations: [prop_thrust]       # motor and propeller: thrust from the throttle
  airframe:
    equations: [drag]
  airspeed_estimate:
    equations: [ap_airspeed]       # the autopilot's airspeed against its demand and error
  aileron:
    equations: [c117]
  elevator:
    equations: [c118]
  rudder:
    equations: [c120]

groups: {sensors: sensors, autopilot: autopilot, airframe: airframe, propulsion: propulsion, surfaces: surfaces}
angle_residuals: [y_psi, air_heading]

highlight:
  label: TECS throttle law against the logged throttle
  residual: throttle_path
  requires: [tecs_law, y_thr]
  closest_to: [throttle_path, tecs_law, tecs_energy, tecs_rate, tecs_vdot, y_thr, y_eh, y_eV, ap_airspeed,
               y_ax, y_theta, y_phi, y_vd]

logs:
  # Replay policy: the testbed's default thresholds (settle 5 s, tare 10 s, per-sample budget 0.01
  # split over the bank, empirical quantile x 1.5, alarm while 25 of the last 50 rows exceed),
  # plus a 1 s first-order low-pass: the topics publish at 2.5-10 Hz and are held on the 20 Hz rows.
  thresholds:
    lowpass: 1.0
  identify:
    prior_std:
      a_0: 0.003
      a_1: 0.1
      a_2: 2.0
      t_2: 5.0
      t_1: 0.3
      V_dem: 3.0
      K_0: 0.2
      K_E: 0.002
      K_D: 0.005
      K_phi: 0.1
    max_shift: 4.0
    residuals: [throttle_path, drag, ap_airspeed]   # fit the generators that check these equations,
    smallest: [drag]                                # of the force balances only the most direct (logged throttle)
  failures:
    engine: [throttle_command, propulsion]
    aileron: [aileron]
    elevator: [elevator]
    rudder: [rudder]
  formats:
    alfa_topics20hz:
      description: ALFA processed sequence, ROS topics on a 20 Hz clock (imu/data, local_position, nav_controller_output)
      reader: alfa
      time: {column: "%time", unit: utc}
      fault: field.data
      signals:
        phi_m: {column: attitude.roll, unit: rad, angle: true}
        theta_m: {column: attitude.pitch, unit: rad}
        psi_m: {column: attitude.yaw, unit: rad, angle: true}
        phi_dot_m: {column: attitude.roll, unit: rad, derivative: true, angle: true}
        theta_dot_m: {column: attitude.pitch, unit: rad, derivative: true}
        psi_dot_m: {column: attitude.yaw, unit: rad, derivative: true, angle: true}
        p_m: {column: field.angular_velocity.x, unit: rad/s, max_rate: 100.0}
        q_m: {column: field.angular_velocity.y, unit: rad/s, scale: -1.0, max_rate: 100.0}
        r_m: {column: field.angular_velocity.z, unit: rad/s, scale: -1.0, max_rate: 100.0}
        ax_m: {column: field.linear_acceleration.x, unit: m/s^2, range: [-80.0, 80.0]}
        ay_m: {column: field.linear_acceleration.y, unit: m/s^2, scale: -1.0, range: [-80.0, 80.0]}
        az_m: {column: field.linear_acceleration.z, unit: m/s^2, scale: -1.0, range: [-80.0, 80.0]}
        vn_m: {column: field.twist.linear.y, unit: m/s}
        ve_m: {column: field.twist.linear.x, unit: m/s}
        vd_m: {column: field.twist.linear.z, unit: m/s, scale: -1.0}
        vn_dot_m: {column: field.twist.linear.y, unit: m/s, derivative: true}
        ve_dot_m: {column: field.twist.linear.x, unit: m/s, derivative: true}
        vd_dot_m: {column: field.twist.linear.z, unit: m/s, scale: -1.0, derivative: true}
        eh_m: {column: field.alt_error, unit: m}
        eV_m: {column: field.aspd_error, unit: cm/s}
    alfa_vfr_hud:
      description: ALFA processed sequence with mavros vfr_hud and wind_estimation, interpolated by the exporter
      reader: alfa
      time: {column: time, unit: utc}
      fault: label
      signals:
        Va_m: {column: airspeed, unit: m/s, range: [3.0, 50.0]}
        Vg_m: {column: groundspeed, unit: m/s, range: [0.0, 60.0]}
        thr_m: {column: throttle, unit: "-", range: [0.0, 1.0], frozen: 0.0}
        h_dot_m: {column: altitude, unit: m, derivative: true}
        climb_m: {column: climb, unit: m/s}
        wn_m: {column: wind_estimation_linear_y, unit: m/s}
        we_m: {column: wind_estimation_linear_x, unit: m/s}
        phi_m: {column: attitude.roll, unit: rad, angle: true}
        theta_m: {column: attitude.pitch, unit: rad}
        psi_m: {column: attitude.yaw, unit: rad, angle: true}
        phi_dot_m: {column: attitude.roll, unit: rad, derivative: true, angle: true}
        theta_dot_m: {column: attitude.pitch, unit: rad, derivative: true}
        psi_dot_m: {column: attitude.yaw, unit: rad, derivative: true, angle: true}
        p_m: {column: angular_velocity_x, unit: rad/s}
        q_m: {column: angular_velocity_y, unit: rad/s, scale: -1.0}
        r_m: {column: angular_velocity_z, unit: rad/s, scale: -1.0}
        ax_m: {column: linear_acceleration_x, unit: m/s^2}
        ay_m: {column: linear_acceleration_y, unit: m/s^2, scale: -1.0}
        az_m: {column: linear_acceleration_z, unit: m/s^2, scale: -1.0}
