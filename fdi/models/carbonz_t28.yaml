name: carbonz_t28
description: >
  The Carbon-Z T-28 of the ALFA dataset (Keipour, Mousaei & Scherer, IJRR 2021): a 2 m electric
  trainer flown by a Pixhawk with ArduPlane 3.9. The paper's fixed-wing equations (Zogopoulos
  Papaliakos & Kyriakopoulos, Tables I, III, V, VI, X, XI) reduced to what the ALFA logs measure:
  attitude kinematics (gyro against the rate of the logged attitude), navigation (accelerometer
  against the rate of the logged velocity, velocity against altitude rate, climb and ground
  speed), air data (airspeed, ground velocity and the wind estimate; the autopilot's airspeed
  error against its demand), the longitudinal force balance (thrust from the throttle, drag from
  the load factor), the autopilot's throttle path (ArduPlane TECS: throttle demand from the
  specific energy error and its rate, saturated, to the logged throttle), and the rotational
  dynamics with the control surfaces. SI units, angles in rad, body axes x forward / y right /
  z down (FRD), NED; the ALFA readers convert the ROS ENU/FLU topics.
notes: >
  Rates of logged signals (attitude, velocity, altitude) are causal differences of consecutive
  samples, computed by the log map (binding `logs`, `derivative: true`); they are separate known
  signals, not derivatives of the model's states, so every residual here is algebraic (the logs
  sample the attitude at 2.5 Hz: integrating the gyro open loop drifts by tens of degrees in a
  minute). The rotational dynamics carry the control-surface deflections, which the logs do not
  record (no servo output), nor the servo commands. The attitude loops' laws (servo command from the
  attitude error and the body rate) are in the model with their inputs, the attitude errors the
  ALFA exports carry as delta_roll and delta_pitch; the binding leaves those columns unbound (the
  loops' gains, integrators and limits are not identified here), so with the bound channels the
  surfaces are structurally undetectable, and binding them would make aileron and elevator
  detectable (docs/experiments/alfa.md).
  Parameters are priors (parameters.values below, with their sources), identified on fault-free flight.
# Prior parameter values of the carbonz_t28 FDI model (the ALFA dataset's Carbon-Z T-28, Pixhawk
# with ArduPlane 3.9), SI units.
#
# These are PRIORS, not estimates: order-of-magnitude physics of a 2 m, 2.5 kg electric trainer
# and the default gains of ArduPlane's energy controller (TECS). `testbed replay --calibrate`
# identifies them on fault-free flight segments (fdi.identify: regularised prediction error, the
# prior standard deviations are in carbonz_t28.binding.yaml under logs.identify); the values a
# replay uses are the identified ones, written to its calibration and its summary.json.
#
# Sources of the priors:
#   thrust and drag   Beard & McLain, Small Unmanned Aircraft (2012), ch. 4: propeller thrust
#                     quadratic in the rotor speed (proportional to the throttle), drag polar
#                     C_D = C_D0 + k C_L^2, lift slope C_L_alpha ~ 5/rad, C_D0 ~ 0.03, k ~ 0.04
#                     (aspect ratio ~10), rho S / (2 m) ~ 0.09 1/m (S ~ 0.39 m^2, m ~ 2.5 kg).
#   throttle law      ArduPlane AP_TECS defaults: TECS_TIME_CONST 5 s, TECS_THR_DAMP 0.5,
#                     TECS_CLMB_MAX 5 m/s, TECS_SINK_MIN 2 m/s, TECS_RLL2THR 10, THR_MAX 75 %,
#                     TRIM_THROTTLE 45 %: K_STE2Thr = 1 / (5 s * (49 + 19.6) / 0.75) = 0.0022 s^2/m^2.
parameters:
  values:
    environment:
      g0: 9.80665        # standard gravity [m/s^2]

    aerodynamics:        # specific x force of the airframe: a_0 V^2 + a_1 f_z + a_2 f_z^2 / V^2
      a_0: -0.0028       # -C_D0 rho S / (2 m) [1/m]
      a_1: 0.06          # C_L0 / C_L_alpha [-]
      a_2: 1.7           # (1 / C_L_alpha - k) 2 m / (rho S) [m]

    propulsion:          # specific thrust t_2 thr^2 - t_1 thr V_a
      t_2: 10.0          # [m/s^2] at full throttle, static
      t_1: 0.1           # [1/s] advance-ratio loss

    autopilot:           # ArduPlane TECS throttle path
      V_dem: 15.0        # airspeed demand (TRIM_ARSPD) [m/s]
      K_0: 0.45          # cruise throttle plus integrator (TRIM_THROTTLE) [-]
      K_E: 0.0022        # specific energy error -> throttle [s^2/m^2]
      K_D: 0.0           # energy rate error -> throttle [s^3/m^2]: damping minus the climb-rate feed-forward, sign not known a priori
      K_phi: 0.11        # bank-angle compensation (1/cos^2 phi - 1) -> throttle [-]
      thr_max: 0.75      # THR_MAX [-]

    moments:             # angular accelerations per unit dynamic-pressure-like term V_a^2 [1/(m rad)]
      l_da: 0.5
      l_p: -0.05
      m_de: 0.3
      m_q: -0.05
      m_0: 0.0
      n_dr: 0.1
      n_r: -0.02
      n_b: 0.01

    attitude_loops:      # ArduPlane roll and pitch controllers, reduced (servo rad per rad of error, per rad/s)
      K_ra: 0.5
      K_rp: 0.1
      K_pa: 0.5
      K_pq: 0.1
variables:
  unknown:
    # --- attitude and body rates (Table I)
    - {name: phi, unit: rad, range: [-1.2, 1.2], description: "roll angle"}
    - {name: theta, unit: rad, range: [-0.8, 0.8], description: "pitch angle"}
    - {name: psi, unit: rad, range: [-3.1416, 3.1416], description: "heading"}
    - {name: phi_dot, unit: rad/s, range: [-5.0, 5.0], description: "roll-angle rate"}
    - {name: theta_dot, unit: rad/s, range: [-5.0, 5.0], description: "pitch-angle rate"}
    - {name: psi_dot, unit: rad/s, range: [-5.0, 5.0], description: "heading rate"}
    - {name: p, unit: rad/s, range: [-5.0, 5.0], description: "body roll rate"}
    - {name: q, unit: rad/s, range: [-5.0, 5.0], description: "body pitch rate"}
    - {name: r, unit: rad/s, range: [-5.0, 5.0], description: "body yaw rate"}
    # --- specific force and navigation
    - {name: f_x, unit: m/s^2, range: [-30.0, 30.0], description: "specific force, body x"}
    - {name: f_y, unit: m/s^2, range: [-30.0, 30.0], description: "specific force, body y"}
    - {name: f_z, unit: m/s^2, range: [-60.0, -1.0], description: "specific force, body z (about -g in level flight)"}
    - {name: v_n, unit: m/s, range: [-40.0, 40.0], description: "north velocity"}
    - {name: v_e, unit: m/s, range: [-40.0, 40.0], description: "east velocity"}
    - {name: v_d, unit: m/s, range: [-15.0, 15.0], description: "down velocity"}
    - {name: vn_dot, unit: m/s^2, range: [-30.0, 30.0], description: "north acceleration"}
    - {name: ve_dot, unit: m/s^2, range: [-30.0, 30.0], description: "east acceleration"}
    - {name: vd_dot, unit: m/s^2, range: [-30.0, 30.0], description: "down acceleration"}
    - {name: h_dot, unit: m/s, range: [-15.0, 15.0], description: "altitude rate"}
    - {name: V_g, unit: m/s, range: [0.0, 40.0], description: "horizontal ground speed"}
    # --- air data and wind (Table X)
    - {name: V_a, unit: m/s, range: [5.0, 35.0], description: "true airspeed"}
    - {name: w_n, unit: m/s, range: [-15.0, 15.0], description: "wind north (the air moves to)"}
    - {name: w_e, unit: m/s, range: [-15.0, 15.0], description: "wind east"}
    # --- longitudinal force balance (Tables V, VI)
    - {name: T_s, unit: m/s^2, range: [-5.0, 20.0], description: "specific thrust T / m"}
    - {name: X_s, unit: m/s^2, range: [-20.0, 10.0], description: "specific x aerodynamic force X / m"}
    - {name: thr, range: [0.0, 1.0], description: "throttle output (ESC command)"}
    # --- autopilot throttle path (ArduPlane TECS)
    - {name: e_h, unit: m, range: [-200.0, 200.0], description: "altitude error of the autopilot (demand minus estimate)"}
    - {name: e_V, unit: m/s, range: [-20.0, 20.0], description: "airspeed error of the autopilot (demand minus estimate)"}
    - {name: E_err, unit: m^2/s^2, range: [-3000.0, 3000.0], description: "specific total energy error"}
    - {name: Edot_err, unit: m^2/s^3, range: [-1000.0, 1000.0], description: "specific total energy rate error"}
    - {name: V_dot, unit: m/s^2, range: [-30.0, 30.0], description: "airspeed rate as TECS estimates it"}
    - {name: thr_dem, range: [-5.0, 5.0], description: "unsaturated throttle demand of TECS"}
    # --- rotational dynamics and control surfaces (Tables III, V, XI)
    - {name: delta_a, unit: rad, range: [-0.5, 0.5], description: "aileron deflection"}
    - {name: delta_e, unit: rad, range: [-0.5, 0.5], description: "elevator deflection"}
    - {name: delta_r, unit: rad, range: [-0.5, 0.5], description: "rudder deflection"}
    - {name: delta_a_cmd, unit: rad, range: [-0.5, 0.5], description: "aileron servo command (not logged)"}
    - {name: delta_e_cmd, unit: rad, range: [-0.5, 0.5], description: "elevator servo command (not logged)"}
    - {name: delta_r_cmd, unit: rad, range: [-0.5, 0.5], description: "rudder servo command (not logged)"}
    - {name: beta, unit: rad, range: [-0.5, 0.5], description: "sideslip angle"}
    - {name: e_roll, unit: rad, range: [-2.0, 2.0], description: "roll demand minus roll (attitude loop error)"}
    - {name: e_pitch, unit: rad, range: [-2.0, 2.0], description: "pitch demand minus pitch"}
  measured:
    - {name: phi_m, unit: rad, description: "roll, autopilot attitude estimate (imu/data orientation)"}
    - {name: theta_m, unit: rad, description: "pitch"}
    - {name: psi_m, unit: rad, description: "heading"}
    - {name: phi_dot_m, unit: rad/s, description: "rate of the logged roll (causal difference)"}
    - {name: theta_dot_m, unit: rad/s, description: "rate of the logged pitch"}
    - {name: psi_dot_m, unit: rad/s, description: "rate of the logged heading"}
    - {name: p_m, unit: rad/s, description: "gyro, body x"}
    - {name: q_m, unit: rad/s, description: "gyro, body y"}
    - {name: r_m, unit: rad/s, description: "gyro, body z"}
    - {name: ax_m, unit: m/s^2, description: "accelerometer, body x"}
    - {name: ay_m, unit: m/s^2, description: "accelerometer, body y"}
    - {name: az_m, unit: m/s^2, description: "accelerometer, body z"}
    - {name: vn_m, unit: m/s, description: "north velocity (local position estimate)"}
    - {name: ve_m, unit: m/s, description: "east velocity"}
    - {name: vd_m, unit: m/s, description: "down velocity"}
    - {name: vn_dot_m, unit: m/s^2, description: "rate of the logged north velocity (causal difference)"}
    - {name: ve_dot_m, unit: m/s^2, description: "rate of the logged east velocity"}
    - {name: vd_dot_m, unit: m/s^2, description: "rate of the logged down velocity"}
    - {name: eh_m, unit: m, description: "altitude error (nav_controller_output alt_error)"}
    - {name: eV_m, unit: m/s, description: "airspeed error (nav_controller_output aspd_error)"}
    - {name: Vg_m, unit: m/s, description: "ground speed (vfr_hud)"}
    - {name: Va_m, unit: m/s, description: "airspeed (vfr_hud)"}
    - {name: thr_m, description: "throttle output (vfr_hud), 0..1"}
    - {name: h_dot_m, unit: m/s, description: "rate of the logged altitude (vfr_hud, causal difference)"}
    - {name: climb_m, unit: m/s, description: "climb rate (vfr_hud)"}
    - {name: wn_m, unit: m/s, description: "wind estimate, north (wind_estimation)"}
    - {name: we_m, unit: m/s, description: "wind estimate, east"}
    - {name: e_roll_m, unit: rad, description: "roll demand minus roll (ALFA delta_roll; not bound: see notes)"}
    - {name: e_pitch_m, unit: rad, description: "pitch demand minus pitch (ALFA delta_pitch; not bound)"}
  parameter: [g0, a_0, a_1, a_2, t_2, t_1, V_dem, K_0, K_E, K_D, K_phi, thr_max,
              l_da, l_p, m_de, m_q, m_0, n_dr, n_r, n_b, K_ra, K_rp, K_pa, K_pq]
derivatives:
  dp: p
  dq: q
  dr: r
equations:
  # ---------------------------------------------------------------- attitude kinematics (Table I, c4-c6)
  - {id: c4, group: kinematics, eq: "phi_dot = p + tan(theta)*sin(phi)*q + tan(theta)*cos(phi)*r", solvable: [phi_dot, p]}
  - {id: c5, group: kinematics, eq: "theta_dot = cos(phi)*q - sin(phi)*r", solvable: [theta_dot]}
  - {id: c6, group: kinematics, eq: "psi_dot = sin(phi)/cos(theta)*q + cos(phi)/cos(theta)*r", solvable: [psi_dot]}
  # ---------------------------------------------------------------- navigation: d v_NED / dt = R(phi, theta, psi) f + g
  - id: nav_n
    group: navigation
    eq: >-
      vn_dot = cos(theta)*cos(psi)*f_x + (sin(phi)*sin(theta)*cos(psi) - cos(phi)*sin(psi))*f_y
      + (cos(phi)*sin(theta)*cos(psi) + sin(phi)*sin(psi))*f_z
    solvable: [vn_dot]
  - id: nav_e
    group: navigation
    eq: >-
      ve_dot = cos(theta)*sin(psi)*f_x + (sin(phi)*sin(theta)*sin(psi) + cos(phi)*cos(psi))*f_y
      + (cos(phi)*sin(theta)*sin(psi) - sin(phi)*cos(psi))*f_z
    solvable: [ve_dot]
  - id: nav_d
    group: navigation
    eq: "vd_dot = -sin(theta)*f_x + sin(phi)*cos(theta)*f_y + cos(phi)*cos(theta)*f_z + g0"
    solvable: [vd_dot]
  - {id: nav_h, group: navigation, eq: "h_dot = -v_d", solvable: [h_dot, v_d]}
  - {id: nav_vg, group: navigation, eq: "V_g = sqrt(v_n**2 + v_e**2)", solvable: [V_g]}
  # ---------------------------------------------------------------- air data and wind (Table X; zero sideslip, small angle of attack)
  - {id: air_speed, group: airdata, eq: "V_a*cos(theta) = sqrt((v_n - w_n)**2 + (v_e - w_e)**2)", solvable: [V_a]}
  - {id: air_heading, group: airdata, eq: "psi = atan2(v_e - w_e, v_n - w_n)", solvable: [psi]}
  - {id: ap_airspeed, group: autopilot, fault: true, eq: "V_a = V_dem - e_V", solvable: [V_a, e_V]}
  # ---------------------------------------------------------------- longitudinal force balance (Tables V, VI)
  - {id: force_x, group: airframe, eq: "f_x = T_s + X_s", solvable: [f_x, T_s, X_s]}
  - {id: drag, group: airframe, fault: true, eq: "X_s = a_0*V_a**2 + a_1*f_z + a_2*f_z**2/V_a**2", solvable: [X_s]}
  - {id: prop_thrust, group: propulsion, fault: true, eq: "T_s = t_2*thr**2 - t_1*thr*V_a", solvable: [T_s]}
  # ---------------------------------------------------------------- autopilot throttle path (ArduPlane AP_TECS)
  - {id: tecs_energy, group: autopilot, eq: "E_err = g0*e_h + V_dem*e_V - e_V**2/2", solvable: [E_err, e_h]}
  - {id: tecs_vdot, group: autopilot, eq: "V_dot = f_x - g0*sin(theta)", solvable: [V_dot, f_x]}
  - {id: tecs_rate, group: autopilot, eq: "Edot_err = g0*v_d - V_a*V_dot", solvable: [Edot_err, v_d]}
  - id: tecs_law
    group: autopilot
    fault: true
    eq: "thr_dem = K_0 + K_E*E_err + K_D*Edot_err + K_phi*(1/cos(phi)**2 - 1)"
    solvable: [thr_dem]
  - id: throttle_path
    group: autopilot
    fault: true
    eq: "thr = ((thr_dem + abs(thr_dem))/2 + thr_max - abs((thr_dem + abs(thr_dem))/2 - thr_max))/2"
    solvable: [thr]
  # ---------------------------------------------------------------- rotational dynamics and control surfaces (Tables III, V, XI)
  - {id: roll_dyn, group: dynamics, eq: "dp = V_a**2*l_da*delta_a + V_a*l_p*p", solvable: [dp, delta_a]}
  - {id: pitch_dyn, group: dynamics, eq: "dq = V_a**2*(m_de*delta_e + m_0) + V_a*m_q*q", solvable: [dq, delta_e]}
  - {id: yaw_dyn, group: dynamics, eq: "dr = V_a**2*(n_dr*delta_r + n_b*beta) + V_a*n_r*r", solvable: [dr, delta_r]}
  - {id: side_force, group: dynamics, eq: "f_y = -V_a**2*beta*a_1", solvable: [beta, f_y]}
  # ArduPlane's attitude loops (AP_RollController, AP_PitchController): the servo command from the
  # attitude error and the body rate, scaled by the airspeed (reduced: no integrator, no feed-forward)
  - {id: roll_loop, group: autopilot, eq: "delta_a_cmd = (K_ra*e_roll - K_rp*p)*V_dem**2/V_a**2", solvable: [delta_a_cmd]}
  - {id: pitch_loop, group: autopilot, eq: "delta_e_cmd = (K_pa*e_pitch - K_pq*q)*V_dem**2/V_a**2", solvable: [delta_e_cmd]}
  - {id: c117, group: surfaces, fault: true, eq: "delta_a = delta_a_cmd", solvable: [delta_a, delta_a_cmd]}
  - {id: c118, group: surfaces, fault: true, eq: "delta_e = delta_e_cmd", solvable: [delta_e, delta_e_cmd]}
  - {id: c120, group: surfaces, fault: true, eq: "delta_r = delta_r_cmd", solvable: [delta_r, delta_r_cmd]}
  # ---------------------------------------------------------------- sensors (Table XI)
  - {id: y_phi, group: sensors, fault: true, eq: "phi_m = phi", solvable: [phi]}
  - {id: y_theta, group: sensors, fault: true, eq: "theta_m = theta", solvable: [theta]}
  - {id: y_psi, group: sensors, fault: true, eq: "psi_m = psi", solvable: [psi]}
  - {id: y_phi_dot, group: sensors, fault: true, eq: "phi_dot_m = phi_dot", solvable: [phi_dot]}
  - {id: y_theta_dot, group: sensors, fault: true, eq: "theta_dot_m = theta_dot", solvable: [theta_dot]}
  - {id: y_psi_dot, group: sensors, fault: true, eq: "psi_dot_m = psi_dot", solvable: [psi_dot]}
  - {id: y_p, group: sensors, fault: true, eq: "p_m = p", solvable: [p]}
  - {id: y_q, group: sensors, fault: true, eq: "q_m = q", solvable: [q]}
  - {id: y_r, group: sensors, fault: true, eq: "r_m = r", solvable: [r]}
  - {id: y_ax, group: sensors, fault: true, eq: "ax_m = f_x", solvable: [f_x]}
  - {id: y_ay, group: sensors, fault: true, eq: "ay_m = f_y", solvable: [f_y]}
  - {id: y_az, group: sensors, fault: true, eq: "az_m = f_z", solvable: [f_z]}
  - {id: y_vn, group: sensors, fault: true, eq: "vn_m = v_n", solvable: [v_n]}
  - {id: y_ve, group: sensors, fault: true, eq: "ve_m = v_e", solvable: [v_e]}
  - {id: y_vd, group: sensors, fault: true, eq: "vd_m = v_d", solvable: [v_d]}
  - {id: y_vn_dot, group: sensors, fault: true, eq: "vn_dot_m = vn_dot", solvable: [vn_dot]}
  - {id: y_ve_dot, group: sensors, fault: true, eq: "ve_dot_m = ve_dot", solvable: [ve_dot]}
  - {id: y_vd_dot, group: sensors, fault: true, eq: "vd_dot_m = vd_dot", solvable: [vd_dot]}
  - {id: y_eh, group: sensors, fault: true, eq: "eh_m = e_h", solvable: [e_h]}
  - {id: y_eV, group: sensors, fault: true, eq: "eV_m = e_V", solvable: [e_V]}
  - {id: y_Vg, group: sensors, fault: true, eq: "Vg_m = V_g", solvable: [V_g]}
  - {id: y_Va, group: sensors, fault: true, eq: "Va_m = V_a", solvable: [V_a]}
  - {id: y_thr, group: sensors, fault: true, eq: "thr_m = thr", solvable: [thr]}
  - {id: y_h_dot, group: sensors, fault: true, eq: "h_dot_m = h_dot", solvable: [h_dot]}
  - {id: y_climb, group: sensors, fault: true, eq: "climb_m = h_dot", solvable: [h_dot]}
  - {id: y_wn, group: sensors, fault: true, eq: "wn_m = w_n", solvable: [w_n]}
  - {id: y_we, group: sensors, fault: true, eq: "we_m = w_e", solvable: [w_e]}
  - {id: y_e_roll, group: sensors, fault: true, eq: "e_roll_m = e_roll", solvable: [e_roll]}
  - {id: y_e_pitch, group: sensors, fault: true, eq: "e_pitch_m = e_pitch", solvable: [e_pitch]}
