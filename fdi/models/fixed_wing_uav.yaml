name: fixed_wing_uav
description: >
  The large-scale fixed-wing electric UAV model of Zogopoulos Papaliakos & Kyriakopoulos,
  "Generating Semi-Explicit DAEs with Structural Index 1 for Fault Diagnosis Using Structural
  Analysis", Tables I-XI: kinematics, inertial model with an additional point mass, rigid-body
  dynamics, gravity, linear aerodynamics, polynomial propeller, four-constant DC motor with
  battery and ESC, Earth, atmosphere, wind, the sensor suite s1-s22 and the input and parameter
  constraints c117-c129. Labels and var_s (the 'solvable' lists) follow the paper; garbled
  cells are corrected as recorded in fixed_wing_uav.md. SI units, angles in rad, body axes
  x forward / y right / z down, NED, propeller speed n in rev/s, omega in rad/s. Known
  signals carry the truth simulator's log channel names.
dependent_sets:
  # c108 is c107 solved for z, and c111 is c109 and c110 solved for h: an MSO holding a whole
  # set has an identically zero residual, so residual generator searches exclude it.
  - [c107, c108]
  - [c109, c110, c111]
notes: >
  Complies with Propositions 1 and 2: every derivative variable appears in exactly one model
  equation besides its generated differentiation equation d_<x>. The inertial position
  derivatives are kept only in c1-c3; ground course and flight-path angle (c8, c9) and the
  inertial speed (c7) are stated in body velocities. Products of inertia J0_xy, J0_xz, J0_yz
  of the parameter file are the integrals of x*y dm etc. (Beard & McLain); the inertia tensor
  elements j_xy, j_xz, ... used here are their negatives.
parameters:
  resource: testbed.data.aircraft/skywalker2013/parameters.yaml
variables:
  unknown:
    # --- kinematics (Table I)
    - {name: pn, unit: m, range: [-5000.0, 5000.0], description: "north position of the NED frame at home"}
    - {name: pe, unit: m, range: [-5000.0, 5000.0], description: "east position"}
    - {name: pd, unit: m, range: [-1500.0, 50.0], description: "down position, -(z - z0)"}
    - {name: phi, unit: rad, range: [-1.0, 1.0], description: "roll angle"}
    - {name: theta, unit: rad, range: [-0.6, 0.6], description: "pitch angle"}
    - {name: psi, unit: rad, range: [-3.1416, 3.1416], description: "heading, wrapped to (-pi, pi]"}
    - {name: p, unit: rad/s, range: [-3.0, 3.0], description: "body roll rate"}
    - {name: q, unit: rad/s, range: [-3.0, 3.0], description: "body pitch rate"}
    - {name: r, unit: rad/s, range: [-3.0, 3.0], description: "body yaw rate"}
    - {name: u, unit: m/s, range: [5.0, 35.0], description: "body-x velocity relative to the ground"}
    - {name: v, unit: m/s, range: [-10.0, 10.0], description: "body-y velocity relative to the ground"}
    - {name: w, unit: m/s, range: [-10.0, 10.0], description: "body-z velocity relative to the ground"}
    - {name: V_i, unit: m/s, range: [5.0, 40.0], description: "inertial (ground-relative) speed"}
    - {name: chi, unit: rad, range: [-3.1416, 3.1416], description: "course over ground"}
    - {name: gamma, unit: rad, range: [-0.5, 0.5], description: "flight-path angle, climb positive"}
    - {name: V_g, unit: m/s, range: [3.0, 40.0], description: "horizontal ground speed"}
    - {name: u_r, unit: m/s, range: [5.0, 35.0], description: "body-x airspeed component"}
    - {name: v_r, unit: m/s, range: [-10.0, 10.0], description: "body-y airspeed component"}
    - {name: w_r, unit: m/s, range: [-10.0, 15.0], description: "body-z airspeed component"}
    - {name: alpha, unit: rad, range: [-0.3, 0.45], description: "angle of attack"}
    - {name: beta, unit: rad, range: [-0.4, 0.4], description: "sideslip angle"}
    - {name: V_a, unit: m/s, range: [5.0, 35.0], description: "true airspeed"}
    # --- inertial (Table II)
    - {name: m, unit: kg, range: [1.0, 5.0], description: "total mass"}
    - {name: m_0, unit: kg, range: [1.0, 4.0], description: "basic (empty) mass"}
    - {name: m_e, unit: kg, range: [0.0, 1.0], description: "additional point mass"}
    - {name: p_me_x, unit: m, range: [-0.5, 0.5], description: "position of the additional mass"}
    - {name: p_me_y, unit: m, range: [-0.5, 0.5]}
    - {name: p_me_z, unit: m, range: [-0.5, 0.5]}
    - {name: p_CM_x, unit: m, range: [-0.2, 0.2], description: "centre of mass relative to the basic CG"}
    - {name: p_CM_y, unit: m, range: [-0.2, 0.2]}
    - {name: p_CM_z, unit: m, range: [-0.2, 0.2]}
    - {name: j0_xx, unit: kg m^2, range: [0.4, 1.6], description: "basic inertia tensor, diagonal"}
    - {name: j0_yy, unit: kg m^2, range: [0.5, 2.2]}
    - {name: j0_zz, unit: kg m^2, range: [0.8, 3.4]}
    - {name: j_xx, unit: kg m^2, range: [0.4, 1.8], description: "inertia tensor about the CM"}
    - {name: j_xy, unit: kg m^2, range: [-0.5, 0.5]}
    - {name: j_xz, unit: kg m^2, range: [-0.5, 0.5]}
    - {name: j_yx, unit: kg m^2, range: [-0.5, 0.5]}
    - {name: j_yy, unit: kg m^2, range: [0.5, 2.4]}
    - {name: j_yz, unit: kg m^2, range: [-0.5, 0.5]}
    - {name: j_zx, unit: kg m^2, range: [-0.5, 0.5]}
    - {name: j_zy, unit: kg m^2, range: [-0.5, 0.5]}
    - {name: j_zz, unit: kg m^2, range: [0.8, 3.6]}
    - {name: jI_11, unit: 1/(kg m^2), range: [0.3, 3.0], description: "inverse inertia tensor"}
    - {name: jI_12, unit: 1/(kg m^2), range: [-1.0, 1.0]}
    - {name: jI_13, unit: 1/(kg m^2), range: [-1.0, 1.0]}
    - {name: jI_21, unit: 1/(kg m^2), range: [-1.0, 1.0]}
    - {name: jI_22, unit: 1/(kg m^2), range: [0.3, 2.5]}
    - {name: jI_23, unit: 1/(kg m^2), range: [-1.0, 1.0]}
    - {name: jI_31, unit: 1/(kg m^2), range: [-1.0, 1.0]}
    - {name: jI_32, unit: 1/(kg m^2), range: [-1.0, 1.0]}
    - {name: jI_33, unit: 1/(kg m^2), range: [0.2, 1.6]}
    # --- rigid-body dynamics (Table III)
    - {name: wxH_x, unit: N m, range: [-30.0, 30.0], description: "gyroscopic term omega x (J omega), the paper's c_1"}
    - {name: wxH_y, unit: N m, range: [-30.0, 30.0], description: "the paper's c_2"}
    - {name: wxH_z, unit: N m, range: [-30.0, 30.0], description: "the paper's c_3"}
    - {name: F_x, unit: N, range: [-80.0, 80.0], description: "total force, body axes"}
    - {name: F_y, unit: N, range: [-80.0, 80.0]}
    - {name: F_z, unit: N, range: [-150.0, 80.0]}
    - {name: T_x, unit: N m, range: [-20.0, 20.0], description: "total moment about the CM"}
    - {name: T_y, unit: N m, range: [-20.0, 20.0]}
    - {name: T_z, unit: N m, range: [-20.0, 20.0]}
    # --- gravity (Table IV)
    - {name: F_g_x, unit: N, range: [-50.0, 50.0], description: "gravity force, body axes"}
    - {name: F_g_y, unit: N, range: [-50.0, 50.0]}
    - {name: F_g_z, unit: N, range: [0.0, 50.0]}
    - {name: g, unit: m/s^2, range: [9.7, 9.9], description: "gravity acceleration"}
    # --- aerodynamics (Table V)
    - {name: F_a_x, unit: N, range: [-40.0, 40.0], description: "aerodynamic force, body axes"}
    - {name: F_a_y, unit: N, range: [-40.0, 40.0]}
    - {name: F_a_z, unit: N, range: [-150.0, 40.0]}
    - {name: F_D, unit: N, range: [-5.0, 60.0], description: "drag"}
    - {name: F_Y, unit: N, range: [-40.0, 40.0], description: "side force"}
    - {name: F_L, unit: N, range: [-40.0, 150.0], description: "lift"}
    - {name: dx_CL, unit: m, range: [-0.3, 0.3], description: "aerodynamic reference point relative to the CM"}
    - {name: dy_CL, unit: m, range: [-0.3, 0.3]}
    - {name: dz_CL, unit: m, range: [-0.3, 0.3]}
    - {name: T_a_x, unit: N m, range: [-20.0, 20.0], description: "aerodynamic moment about the reference point"}
    - {name: T_a_y, unit: N m, range: [-20.0, 20.0]}
    - {name: T_a_z, unit: N m, range: [-20.0, 20.0]}
    - {name: T_at_x, unit: N m, range: [-20.0, 20.0], description: "aerodynamic moment about the CM"}
    - {name: T_at_y, unit: N m, range: [-20.0, 20.0]}
    - {name: T_at_z, unit: N m, range: [-20.0, 20.0]}
    - {name: qbar, unit: Pa, range: [10.0, 800.0], description: "dynamic pressure"}
    - {name: rho, unit: kg/m^3, range: [0.9, 1.35], description: "air density"}
    - {name: C_D, range: [-0.1, 1.5], description: "drag coefficient"}
    - {name: C_Y, range: [-1.0, 1.0], description: "side-force coefficient"}
    - {name: C_L, range: [-1.5, 2.5], description: "lift coefficient"}
    - {name: C_l, range: [-0.5, 0.5], description: "rolling-moment coefficient"}
    - {name: C_m, range: [-0.5, 0.5], description: "pitching-moment coefficient"}
    - {name: C_n, range: [-0.5, 0.5], description: "yawing-moment coefficient"}
    - {name: delta_a, unit: rad, range: [-0.35, 0.35], description: "actual aileron deflection"}
    - {name: delta_e, unit: rad, range: [-0.35, 0.35], description: "actual elevator deflection"}
    - {name: delta_r, unit: rad, range: [-0.35, 0.35], description: "actual rudder deflection"}
    - {name: delta_t, range: [0.0, 1.0], description: "actual ESC duty cycle"}
    # --- propulsion (Table VI)
    - {name: F_p_x, unit: N, range: [-5.0, 40.0], description: "propeller force (thrust), body axes"}
    - {name: F_p_y, unit: N, range: [-1.0, 1.0]}
    - {name: F_p_z, unit: N, range: [-1.0, 1.0]}
    - {name: T_p_x, unit: N m, range: [-3.0, 0.5], description: "propeller moment (reaction torque)"}
    - {name: T_p_y, unit: N m, range: [-1.0, 1.0]}
    - {name: T_p_z, unit: N m, range: [-1.0, 1.0]}
    - {name: dx_p, unit: m, range: [-0.5, 0.5], description: "propeller hub relative to the CM"}
    - {name: dy_p, unit: m, range: [-0.5, 0.5]}
    - {name: dz_p, unit: m, range: [-0.5, 0.5]}
    - {name: T_pt_x, unit: N m, range: [-5.0, 5.0], description: "propeller moment about the CM"}
    - {name: T_pt_y, unit: N m, range: [-5.0, 5.0]}
    - {name: T_pt_z, unit: N m, range: [-5.0, 5.0]}
    - {name: n_p, unit: rev/s, range: [10.0, 250.0], description: "propeller speed (the dynamic state)"}
    - {name: omega_p, unit: rad/s, range: [62.0, 1580.0], description: "propeller angular speed"}
    - {name: J_a, range: [0.05, 1.2], description: "advance ratio"}
    - {name: C_t, range: [-0.1, 0.12], description: "thrust coefficient"}
    - {name: C_p, range: [-0.05, 0.1], description: "power coefficient"}
    - {name: P_p, unit: W, range: [-50.0, 800.0], description: "power absorbed by the propeller"}
    # --- motor, ESC and battery (Table VII)
    - {name: P_mot, unit: W, range: [-50.0, 800.0], description: "motor shaft power"}
    - {name: n_mot, unit: rev/s, range: [10.0, 250.0], description: "motor speed"}
    - {name: E_i, unit: V, range: [0.5, 19.0], description: "back-EMF"}
    - {name: V_mot, unit: V, range: [0.0, 13.0], description: "motor terminal voltage"}
    - {name: I_mot, unit: A, range: [0.0, 45.0], description: "motor current"}
    - {name: I_i, unit: A, range: [-2.0, 45.0], description: "torque-producing current"}
    - {name: P_elec, unit: W, range: [0.0, 600.0], description: "electrical power"}
    - {name: V_bat, unit: V, range: [9.0, 12.8], description: "battery open-circuit voltage; unknown (state of charge), not the parameter file's nominal V_bat"}
    # --- Earth and atmosphere (Tables VIII, IX)
    - {name: lat, unit: rad, range: [0.61, 0.71], description: "geodetic latitude (within 0.05 rad of home)"}
    - {name: lon, unit: rad, range: [0.36, 0.46], description: "longitude (within 0.05 rad of home)"}
    - {name: z, unit: m, range: [-50.0, 1500.0], description: "geometric altitude above MSL"}
    - {name: h, unit: m, range: [-50.0, 1500.0], description: "geopotential altitude"}
    - {name: T, unit: K, range: [250.0, 320.0], description: "static temperature"}
    - {name: P, unit: Pa, range: [80000.0, 108000.0], description: "static pressure"}
    - {name: P_t, unit: Pa, range: [80000.0, 109000.0], description: "total pressure"}
    # --- wind (Table X)
    - {name: u_w, unit: m/s, range: [-15.0, 15.0], description: "wind velocity, body axes"}
    - {name: v_w, unit: m/s, range: [-15.0, 15.0]}
    - {name: w_w, unit: m/s, range: [-15.0, 15.0]}
    - {name: v_wn, unit: m/s, range: [-15.0, 15.0], description: "wind velocity north"}
    - {name: v_we, unit: m/s, range: [-15.0, 15.0], description: "wind velocity east"}
  measured:
    - {name: a_m_x, unit: m/s^2, description: "accelerometer (specific force), body x"}
    - {name: a_m_y, unit: m/s^2}
    - {name: a_m_z, unit: m/s^2}
    - {name: p_m, unit: rad/s, description: "gyroscope"}
    - {name: q_m, unit: rad/s}
    - {name: r_m, unit: rad/s}
    - {name: phi_m, unit: rad, description: "AHRS"}
    - {name: theta_m, unit: rad}
    - {name: psi_m, unit: rad}
    - {name: lat_gps, unit: rad, description: "GPS"}
    - {name: lon_gps, unit: rad}
    - {name: z_gps, unit: m}
    - {name: Vg_gps, unit: m/s}
    - {name: chi_gps, unit: rad}
    - {name: P_bar, unit: Pa, description: "barometer"}
    - {name: T_m, unit: K, description: "thermometer"}
    - {name: Pt_m, unit: Pa, description: "Pitot, absolute total pressure"}
    - {name: alpha_m, unit: rad, description: "angle-of-attack vane"}
    - {name: beta_m, unit: rad, description: "sideslip vane"}
    - {name: V_mot_m, unit: V, description: "motor voltage sensor"}
    - {name: I_mot_m, unit: A, description: "motor current sensor"}
    - {name: n_m, unit: rev/s, description: "propeller speed sensor"}
  input:
    - {name: delta_a_inp, unit: rad, description: "aileron command"}
    - {name: delta_e_inp, unit: rad, description: "elevator command"}
    - {name: delta_r_inp, unit: rad, description: "rudder command"}
    - {name: delta_t_inp, description: "throttle / ESC duty command, 0..1"}
  parameter:
    [S, b, c, m0, J0_xx, J0_yy, J0_zz, J0_xy, J0_xz, J0_yz,
     p_CL_x, p_CL_y, p_CL_z, p_p_x, p_p_y, p_p_z,
     C_D_0, C_D_alpha, C_D_alpha2, C_D_q, C_D_de,
     C_Y_0, C_Y_beta, C_Y_p, C_Y_r, C_Y_da, C_Y_dr,
     C_L_0, C_L_alpha, C_L_q, C_L_de,
     C_l_0, C_l_beta, C_l_p, C_l_r, C_l_da, C_l_dr,
     C_m_0, C_m_alpha, C_m_q, C_m_de,
     C_n_0, C_n_beta, C_n_p, C_n_r, C_n_da, C_n_dr,
     D_p, C_T_0, C_T_1, C_T_2, C_T_3, C_P_0, C_P_1, C_P_2, C_P_3, J_p,
     K_v, R_m, I_0, R_1, J_mot, R_bat, R_s,
     g0, g_e, k_g, e2, dg_dz, T0, P0, L0, h0, M0, R_star, r0, R_M, R_N, lat0, lon0, z0]
derivatives:
  dpn: pn
  dpe: pe
  dpd: pd
  dphi: phi
  dtheta: theta
  dpsi: psi
  dp: p
  dq: q
  dr: r
  du: u
  dv: v
  dw: w
  dn_p: n_p
equations:
  # ---------------------------------------------------------------- Table I: kinematics
  - id: c1
    group: kinematics
    eq: >-
      dpn = cos(theta)*cos(psi)*u + (-cos(phi)*sin(psi) + sin(phi)*sin(theta)*cos(psi))*v
      + (sin(phi)*sin(psi) + cos(phi)*sin(theta)*cos(psi))*w
    solvable: [dpn]
  - id: c2
    group: kinematics
    eq: >-
      dpe = cos(theta)*sin(psi)*u + (cos(phi)*cos(psi) + sin(phi)*sin(theta)*sin(psi))*v
      + (-sin(phi)*cos(psi) + cos(phi)*sin(theta)*sin(psi))*w
    solvable: [dpe]
  - id: c3
    group: kinematics
    eq: "dpd = -sin(theta)*u + sin(phi)*cos(theta)*v + cos(phi)*cos(theta)*w"
    solvable: [dpd]
  - id: c4
    group: kinematics
    eq: "dphi = p + tan(theta)*sin(phi)*q + tan(theta)*cos(phi)*r"
    solvable: [dphi, p]
  - id: c5
    group: kinematics
    eq: "dtheta = cos(phi)*q - sin(phi)*r"
    solvable: [dtheta, q]
  - id: c6
    group: kinematics
    eq: "dpsi = sin(phi)/cos(theta)*q + cos(phi)/cos(theta)*r"
    solvable: [dpsi, r]
  - id: c7
    group: kinematics
    eq: "V_i = sqrt(u**2 + v**2 + w**2)"
    solvable: [V_i]
  - id: c8
    group: kinematics
    eq: >-
      chi = atan2(cos(theta)*sin(psi)*u + (cos(phi)*cos(psi) + sin(phi)*sin(theta)*sin(psi))*v
      + (-sin(phi)*cos(psi) + cos(phi)*sin(theta)*sin(psi))*w,
      cos(theta)*cos(psi)*u + (-cos(phi)*sin(psi) + sin(phi)*sin(theta)*cos(psi))*v
      + (sin(phi)*sin(psi) + cos(phi)*sin(theta)*cos(psi))*w)
    solvable: [chi]
  - id: c9
    group: kinematics
    eq: "gamma = asin((sin(theta)*u - sin(phi)*cos(theta)*v - cos(phi)*cos(theta)*w)/V_i)"
    solvable: [gamma, V_i]
  - id: c10
    group: kinematics
    eq: "V_g = V_i*cos(gamma)"
    solvable: [V_g, V_i, gamma]
  - {id: c11, group: kinematics, eq: "u_r = u - u_w", solvable: [u_r, u, u_w]}
  - {id: c12, group: kinematics, eq: "v_r = v - v_w", solvable: [v_r, v, v_w]}
  - {id: c13, group: kinematics, eq: "w_r = w - w_w", solvable: [w_r, w, w_w]}
  - {id: c14, group: kinematics, eq: "alpha = atan(w_r/u_r)", solvable: [alpha, u_r, w_r]}
  - {id: c15, group: kinematics, eq: "beta = asin(v_r/V_a)", solvable: [beta, v_r, V_a]}
  - {id: c16, group: kinematics, eq: "V_a = sqrt(u_r**2 + v_r**2 + w_r**2)", solvable: [V_a]}
  # ---------------------------------------------------------------- Table II: inertial
  - {id: c17, group: inertial, eq: "m = m_0 + m_e", solvable: [m, m_0, m_e]}
  - {id: c18, group: inertial, eq: "p_CM_x = p_me_x*m_e/m", solvable: [p_CM_x]}
  - {id: c19, group: inertial, eq: "p_CM_y = p_me_y*m_e/m", solvable: [p_CM_y]}
  - {id: c20, group: inertial, eq: "p_CM_z = p_me_z*m_e/m", solvable: [p_CM_z]}
  - id: c21
    group: inertial
    eq: "j_xx = j0_xx + (p_me_y**2 + p_me_z**2)*m_0*m_e/(m_0 + m_e)"
    solvable: [j_xx, j0_xx]
  - id: c22
    group: inertial
    eq: "j_yy = j0_yy + (p_me_x**2 + p_me_z**2)*m_0*m_e/(m_0 + m_e)"
    solvable: [j_yy, j0_yy]
  - id: c23
    group: inertial
    eq: "j_zz = j0_zz + (p_me_x**2 + p_me_y**2)*m_0*m_e/(m_0 + m_e)"
    solvable: [j_zz, j0_zz]
  - {id: c24, group: inertial, eq: "j_xy = -J0_xy - p_me_x*p_me_y*m_0*m_e/(m_0 + m_e)", solvable: [j_xy]}
  - {id: c25, group: inertial, eq: "j_xz = -J0_xz - p_me_x*p_me_z*m_0*m_e/(m_0 + m_e)", solvable: [j_xz]}
  - {id: c26, group: inertial, eq: "j_yx = -J0_xy - p_me_y*p_me_x*m_0*m_e/(m_0 + m_e)", solvable: [j_yx]}
  - {id: c27, group: inertial, eq: "j_yz = -J0_yz - p_me_y*p_me_z*m_0*m_e/(m_0 + m_e)", solvable: [j_yz]}
  - {id: c28, group: inertial, eq: "j_zx = -J0_xz - p_me_z*p_me_x*m_0*m_e/(m_0 + m_e)", solvable: [j_zx]}
  - {id: c29, group: inertial, eq: "j_zy = -J0_yz - p_me_z*p_me_y*m_0*m_e/(m_0 + m_e)", solvable: [j_zy]}
  # inverse of J = [[j_xx, j_xy, j_xz], [j_yx, j_yy, j_yz], [j_zx, j_zy, j_zz]]: adjugate / det
  - id: c30
    group: inertial
    eq: >-
      jI_11 = (j_yy*j_zz - j_yz*j_zy) / (j_xx*(j_yy*j_zz - j_yz*j_zy)
      - j_xy*(j_yx*j_zz - j_yz*j_zx) + j_xz*(j_yx*j_zy - j_yy*j_zx))
    solvable: [jI_11]
  - id: c31
    group: inertial
    eq: >-
      jI_12 = (j_xz*j_zy - j_xy*j_zz) / (j_xx*(j_yy*j_zz - j_yz*j_zy)
      - j_xy*(j_yx*j_zz - j_yz*j_zx) + j_xz*(j_yx*j_zy - j_yy*j_zx))
    solvable: [jI_12]
  - id: c32
    group: inertial
    eq: >-
      jI_13 = (j_xy*j_yz - j_xz*j_yy) / (j_xx*(j_yy*j_zz - j_yz*j_zy)
      - j_xy*(j_yx*j_zz - j_yz*j_zx) + j_xz*(j_yx*j_zy - j_yy*j_zx))
    solvable: [jI_13]
  - id: c33
    group: inertial
    eq: >-
      jI_21 = (j_yz*j_zx - j_yx*j_zz) / (j_xx*(j_yy*j_zz - j_yz*j_zy)
      - j_xy*(j_yx*j_zz - j_yz*j_zx) + j_xz*(j_yx*j_zy - j_yy*j_zx))
    solvable: [jI_21]
  - id: c34
    group: inertial
    eq: >-
      jI_22 = (j_xx*j_zz - j_xz*j_zx) / (j_xx*(j_yy*j_zz - j_yz*j_zy)
      - j_xy*(j_yx*j_zz - j_yz*j_zx) + j_xz*(j_yx*j_zy - j_yy*j_zx))
    solvable: [jI_22]
  - id: c35
    group: inertial
    eq: >-
      jI_23 = (j_xz*j_yx - j_xx*j_yz) / (j_xx*(j_yy*j_zz - j_yz*j_zy)
      - j_xy*(j_yx*j_zz - j_yz*j_zx) + j_xz*(j_yx*j_zy - j_yy*j_zx))
    solvable: [jI_23]
  - id: c36
    group: inertial
    eq: >-
      jI_31 = (j_yx*j_zy - j_yy*j_zx) / (j_xx*(j_yy*j_zz - j_yz*j_zy)
      - j_xy*(j_yx*j_zz - j_yz*j_zx) + j_xz*(j_yx*j_zy - j_yy*j_zx))
    solvable: [jI_31]
  - id: c37
    group: inertial
    eq: >-
      jI_32 = (j_xy*j_zx - j_xx*j_zy) / (j_xx*(j_yy*j_zz - j_yz*j_zy)
      - j_xy*(j_yx*j_zz - j_yz*j_zx) + j_xz*(j_yx*j_zy - j_yy*j_zx))
    solvable: [jI_32]
  - id: c38
    group: inertial
    eq: >-
      jI_33 = (j_xx*j_yy - j_xy*j_yx) / (j_xx*(j_yy*j_zz - j_yz*j_zy)
      - j_xy*(j_yx*j_zz - j_yz*j_zx) + j_xz*(j_yx*j_zy - j_yy*j_zx))
    solvable: [jI_33]
  # ---------------------------------------------------------------- Table III: dynamics
  - id: c39
    group: dynamics
    eq: "wxH_x = q*(j_zx*p + j_zy*q + j_zz*r) - r*(j_yx*p + j_yy*q + j_yz*r)"
    solvable: [wxH_x]
  - id: c40
    group: dynamics
    eq: "wxH_y = r*(j_xx*p + j_xy*q + j_xz*r) - p*(j_zx*p + j_zy*q + j_zz*r)"
    solvable: [wxH_y]
  - id: c41
    group: dynamics
    eq: "wxH_z = p*(j_yx*p + j_yy*q + j_yz*r) - q*(j_xx*p + j_xy*q + j_xz*r)"
    solvable: [wxH_z]
  - id: c42
    group: dynamics
    eq: "dp = jI_11*(T_x - wxH_x) + jI_12*(T_y - wxH_y) + jI_13*(T_z - wxH_z)"
    solvable: [dp]
  - id: c43
    group: dynamics
    eq: "dq = jI_21*(T_x - wxH_x) + jI_22*(T_y - wxH_y) + jI_23*(T_z - wxH_z)"
    solvable: [dq]
  - id: c44
    group: dynamics
    eq: "dr = jI_31*(T_x - wxH_x) + jI_32*(T_y - wxH_y) + jI_33*(T_z - wxH_z)"
    solvable: [dr]
  - {id: c45, group: dynamics, eq: "du = r*v - q*w + F_x/m", solvable: [du, F_x]}
  - {id: c46, group: dynamics, eq: "dv = -r*u + p*w + F_y/m", solvable: [dv, r, F_y]}
  - {id: c47, group: dynamics, eq: "dw = q*u - p*v + F_z/m", solvable: [dw, q, F_z]}
  - {id: c48, group: dynamics, eq: "F_x = F_g_x + F_a_x + F_p_x", solvable: [F_x, F_g_x, F_a_x, F_p_x]}
  - {id: c49, group: dynamics, eq: "F_y = F_g_y + F_a_y + F_p_y", solvable: [F_y, F_g_y, F_a_y, F_p_y]}
  - {id: c50, group: dynamics, eq: "F_z = F_g_z + F_a_z + F_p_z", solvable: [F_z, F_g_z, F_a_z, F_p_z]}
  - {id: c51, group: dynamics, eq: "T_x = T_at_x + T_pt_x", solvable: [T_x, T_at_x, T_pt_x]}
  - {id: c52, group: dynamics, eq: "T_y = T_at_y + T_pt_y", solvable: [T_y, T_at_y, T_pt_y]}
  - {id: c53, group: dynamics, eq: "T_z = T_at_z + T_pt_z", solvable: [T_z, T_at_z, T_pt_z]}
  # ---------------------------------------------------------------- Table IV: gravity
  - {id: c54, group: gravity, eq: "F_g_x = -sin(theta)*m*g", solvable: [F_g_x, theta]}
  - {id: c55, group: gravity, eq: "F_g_y = sin(phi)*cos(theta)*m*g", solvable: [F_g_y, phi]}
  - {id: c56, group: gravity, eq: "F_g_z = cos(phi)*cos(theta)*m*g", solvable: [F_g_z, phi, theta, m, g]}
  # ---------------------------------------------------------------- Table V: aerodynamics
  - id: c57
    group: aerodynamics
    eq: "F_a_x = -cos(alpha)*cos(beta)*F_D - cos(alpha)*sin(beta)*F_Y + sin(alpha)*F_L"
    solvable: [F_a_x, F_D]
  - id: c58
    group: aerodynamics
    eq: "F_a_y = -sin(beta)*F_D + cos(beta)*F_Y"
    solvable: [F_a_y, F_Y]
  - id: c59
    group: aerodynamics
    eq: "F_a_z = -sin(alpha)*cos(beta)*F_D - sin(alpha)*sin(beta)*F_Y - cos(alpha)*F_L"
    solvable: [F_a_z, F_L]
  - {id: c60, group: aerodynamics, eq: "dx_CL = p_CL_x - p_CM_x", solvable: [dx_CL, p_CM_x]}
  - {id: c61, group: aerodynamics, eq: "dy_CL = p_CL_y - p_CM_y", solvable: [dy_CL, p_CM_y]}
  - {id: c62, group: aerodynamics, eq: "dz_CL = p_CL_z - p_CM_z", solvable: [dz_CL, p_CM_z]}
  - {id: c63, group: aerodynamics, eq: "T_at_x = T_a_x - dz_CL*F_a_y + dy_CL*F_a_z", solvable: [T_at_x, T_a_x]}
  - {id: c64, group: aerodynamics, eq: "T_at_y = T_a_y + dz_CL*F_a_x - dx_CL*F_a_z", solvable: [T_at_y, T_a_y]}
  - {id: c65, group: aerodynamics, eq: "T_at_z = T_a_z - dy_CL*F_a_x + dx_CL*F_a_y", solvable: [T_at_z, T_a_z]}
  - {id: c66, group: aerodynamics, eq: "qbar = 0.5*rho*V_a**2", solvable: [qbar, rho, V_a]}
  - {id: c67, group: aerodynamics, fault: true, eq: "F_D = qbar*S*C_D", solvable: [F_D, C_D]}
  - {id: c68, group: aerodynamics, fault: true, eq: "F_Y = qbar*S*C_Y", solvable: [F_Y, C_Y]}
  - {id: c69, group: aerodynamics, fault: true, eq: "F_L = qbar*S*C_L", solvable: [F_L, C_L]}
  - id: c70
    group: aerodynamics
    fault: true
    eq: "C_D = C_D_0 + C_D_alpha*alpha + C_D_alpha2*alpha**2 + C_D_q*c/(2*V_a)*q + C_D_de*delta_e"
    solvable: [C_D]
  - id: c71
    group: aerodynamics
    fault: true
    eq: >-
      C_Y = C_Y_0 + C_Y_beta*beta + C_Y_p*b/(2*V_a)*p + C_Y_r*b/(2*V_a)*r
      + C_Y_da*delta_a + C_Y_dr*delta_r
    solvable: [C_Y]
  - id: c72
    group: aerodynamics
    fault: true
    eq: "C_L = C_L_0 + C_L_alpha*alpha + C_L_q*c/(2*V_a)*q + C_L_de*delta_e"
    solvable: [C_L]
  - {id: c73, group: aerodynamics, fault: true, eq: "T_a_x = qbar*S*b*C_l", solvable: [T_a_x, C_l]}
  - {id: c74, group: aerodynamics, fault: true, eq: "T_a_y = qbar*S*c*C_m", solvable: [T_a_y, C_m]}
  - {id: c75, group: aerodynamics, fault: true, eq: "T_a_z = qbar*S*b*C_n", solvable: [T_a_z, C_n]}
  - id: c76
    group: aerodynamics
    fault: true
    eq: >-
      C_l = C_l_0 + C_l_beta*beta + C_l_p*b/(2*V_a)*p + C_l_r*b/(2*V_a)*r
      + C_l_da*delta_a + C_l_dr*delta_r
    solvable: [C_l]
  - id: c77
    group: aerodynamics
    fault: true
    eq: "C_m = C_m_0 + C_m_alpha*alpha + C_m_q*c/(2*V_a)*q + C_m_de*delta_e"
    solvable: [C_m]
  - id: c78
    group: aerodynamics
    fault: true
    eq: >-
      C_n = C_n_0 + C_n_beta*beta + C_n_p*b/(2*V_a)*p + C_n_r*b/(2*V_a)*r
      + C_n_da*delta_a + C_n_dr*delta_r
    solvable: [C_n]
  # ---------------------------------------------------------------- Table VI: propulsion
  - {id: c79, group: propulsion, fault: true, eq: "F_p_x = C_t*rho*n_p**2*D_p**4", solvable: [F_p_x, C_t]}
  - {id: c80, group: propulsion, fault: true, eq: "F_p_y = 0", solvable: [F_p_y]}
  - {id: c81, group: propulsion, fault: true, eq: "F_p_z = 0", solvable: [F_p_z]}
  - {id: c82, group: propulsion, eq: "T_p_x = -P_p/omega_p", solvable: [T_p_x, P_p]}
  - {id: c83, group: propulsion, fault: true, eq: "T_p_y = 0", solvable: [T_p_y]}
  - {id: c84, group: propulsion, fault: true, eq: "T_p_z = 0", solvable: [T_p_z]}
  - {id: c85, group: propulsion, eq: "dx_p = p_p_x - p_CM_x", solvable: [dx_p, p_CM_x]}
  - {id: c86, group: propulsion, eq: "dy_p = p_p_y - p_CM_y", solvable: [dy_p, p_CM_y]}
  - {id: c87, group: propulsion, eq: "dz_p = p_p_z - p_CM_z", solvable: [dz_p, p_CM_z]}
  - {id: c88, group: propulsion, eq: "T_pt_x = T_p_x - dz_p*F_p_y + dy_p*F_p_z", solvable: [T_pt_x, T_p_x]}
  - {id: c89, group: propulsion, eq: "T_pt_y = T_p_y + dz_p*F_p_x - dx_p*F_p_z", solvable: [T_pt_y, T_p_y]}
  - {id: c90, group: propulsion, eq: "T_pt_z = T_p_z - dy_p*F_p_x + dx_p*F_p_y", solvable: [T_pt_z, T_p_z]}
  - {id: c91, group: propulsion, eq: "n_p = omega_p/(2*pi)", solvable: [n_p, omega_p]}
  - {id: c92, group: propulsion, eq: "J_a = V_a/(n_p*D_p)", solvable: [J_a, V_a, n_p]}
  - {id: c93, group: propulsion, fault: true, eq: "C_t = C_T_0 + C_T_1*J_a + C_T_2*J_a**2 + C_T_3*J_a**3", solvable: [C_t]}
  - {id: c94, group: propulsion, fault: true, eq: "P_p = C_p*rho*n_p**3*D_p**5", solvable: [P_p, C_p]}
  - {id: c95, group: propulsion, fault: true, eq: "C_p = C_P_0 + C_P_1*J_a + C_P_2*J_a**2 + C_P_3*J_a**3", solvable: [C_p]}
  # ---------------------------------------------------------------- Table VII: motor
  - id: c96
    group: motor
    fault: true
    eq: "dn_p = (P_mot - P_p)/(2*pi*omega_p*(J_p + J_mot))"
    solvable: [dn_p, P_mot, P_p]
  - {id: c97, group: motor, fault: true, eq: "n_p = n_mot", solvable: [n_p, n_mot]}
  - {id: c98, group: motor, fault: true, eq: "n_mot = K_v*E_i", solvable: [n_mot, E_i]}
  - {id: c99, group: motor, fault: true, eq: "E_i = V_mot - I_mot*R_m", solvable: [E_i, V_mot, I_mot]}
  - {id: c100, group: motor, eq: "P_mot = E_i*I_i", solvable: [P_mot]}
  - {id: c101, group: motor, fault: true, eq: "I_i = I_mot - I_0 - E_i/R_1", solvable: [I_i, I_mot, E_i]}
  - {id: c102, group: motor, eq: "P_elec = V_mot*I_mot", solvable: [P_elec]}
  - id: c103
    group: motor
    fault: true
    eq: "V_mot = delta_t*(V_bat - delta_t*I_mot*(R_bat + R_s))"
    solvable: [V_mot]
  # ---------------------------------------------------------------- Table VIII: Earth
  - {id: c104, group: earth, eq: "pn = (R_M + z)*sin(lat - lat0)", solvable: [pn, z, lat]}
  - {id: c105, group: earth, eq: "pe = (R_N + z)*cos(lat0)*sin(lon - lon0)", solvable: [pe, z, lon]}
  - {id: c106, group: earth, eq: "pd = -(z - z0)", solvable: [pd, z]}
  # ---------------------------------------------------------------- Table IX: atmosphere
  - {id: c107, group: atmosphere, eq: "h = r0*z/(r0 + z)", solvable: [h]}
  - {id: c108, group: atmosphere, eq: "z = r0*h/(r0 - h)", solvable: [z]}
  - {id: c109, group: atmosphere, eq: "T = T0 + L0*(h - h0)", solvable: [T]}
  - {id: c110, group: atmosphere, eq: "P = P0*(T0/T)**(g0*M0/(R_star*L0))", solvable: [P]}
  - {id: c111, group: atmosphere, eq: "h = T0/L0*((P/P0)**(-R_star*L0/(g0*M0)) - 1) + h0", solvable: [h]}
  - {id: c112, group: atmosphere, eq: "rho = P*M0/(R_star*T)", solvable: [rho, P, T]}
  - {id: c113, group: atmosphere, eq: "P_t = P + 0.5*rho*V_a**2", solvable: [P_t, P, rho, V_a]}
  # ---------------------------------------------------------------- Table X: wind (no vertical wind)
  - {id: c114, group: wind, eq: "u_w = cos(theta)*cos(psi)*v_wn + cos(theta)*sin(psi)*v_we", solvable: [u_w]}
  - id: c115
    group: wind
    eq: "v_w = (sin(phi)*sin(theta)*cos(psi) - cos(phi)*sin(psi))*v_wn + (sin(phi)*sin(theta)*sin(psi) + cos(phi)*cos(psi))*v_we"
    solvable: [v_w]
  - id: c116
    group: wind
    eq: "w_w = (cos(phi)*sin(theta)*cos(psi) + sin(phi)*sin(psi))*v_wn + (cos(phi)*sin(theta)*sin(psi) - sin(phi)*cos(psi))*v_we"
    solvable: [w_w]
  # ---------------------------------------------------------------- Table XI: sensors
  - {id: s1, group: sensors, fault: true, eq: "a_m_x = F_x/m + sin(theta)*g", solvable: [F_x, theta]}
  - {id: s2, group: sensors, fault: true, eq: "a_m_y = F_y/m - sin(phi)*cos(theta)*g", solvable: [F_y, phi]}
  - {id: s3, group: sensors, fault: true, eq: "a_m_z = F_z/m - cos(phi)*cos(theta)*g", solvable: [F_z, phi, theta]}
  - {id: s4, group: sensors, fault: true, eq: "p_m = p", solvable: [p]}
  - {id: s5, group: sensors, fault: true, eq: "q_m = q", solvable: [q]}
  - {id: s6, group: sensors, fault: true, eq: "r_m = r", solvable: [r]}
  - {id: s7, group: sensors, fault: true, eq: "phi_m = phi", solvable: [phi]}
  - {id: s8, group: sensors, fault: true, eq: "theta_m = theta", solvable: [theta]}
  - {id: s9, group: sensors, fault: true, eq: "psi_m = psi", solvable: [psi]}
  - {id: s10, group: sensors, fault: true, eq: "lat_gps = lat", solvable: [lat]}
  - {id: s11, group: sensors, fault: true, eq: "lon_gps = lon", solvable: [lon]}
  - {id: s12, group: sensors, fault: true, eq: "z_gps = z", solvable: [z]}
  - {id: s13, group: sensors, fault: true, eq: "Vg_gps = V_g", solvable: [V_g]}
  - {id: s14, group: sensors, fault: true, eq: "chi_gps = chi", solvable: [chi]}
  - {id: s15, group: sensors, fault: true, eq: "P_bar = P", solvable: [P]}
  - {id: s16, group: sensors, fault: true, eq: "T_m = T", solvable: [T]}
  - {id: s17, group: sensors, fault: true, eq: "Pt_m = P_t", solvable: [P_t]}
  - {id: s18, group: sensors, fault: true, eq: "alpha_m = alpha", solvable: [alpha]}
  - {id: s19, group: sensors, fault: true, eq: "beta_m = beta", solvable: [beta]}
  - {id: s20, group: sensors, fault: true, eq: "V_mot_m = V_mot", solvable: [V_mot]}
  - {id: s21, group: sensors, fault: true, eq: "I_mot_m = I_mot", solvable: [I_mot]}
  - {id: s22, group: sensors, fault: true, eq: "n_m = n_p", solvable: [n_p]}
  # ---------------------------------------------------------------- Table XI: inputs and parameters
  - {id: c117, group: inputs, fault: true, eq: "delta_a = delta_a_inp", solvable: [delta_a]}
  - {id: c118, group: inputs, fault: true, eq: "delta_e = delta_e_inp", solvable: [delta_e]}
  - {id: c119, group: inputs, fault: true, eq: "delta_t = delta_t_inp", solvable: [delta_t]}
  - {id: c120, group: inputs, fault: true, eq: "delta_r = delta_r_inp", solvable: [delta_r]}
  - {id: c121, group: parameters, fault: true, eq: "m_0 = m0", solvable: [m_0]}
  - {id: c122, group: parameters, fault: true, eq: "j0_xx = J0_xx", solvable: [j0_xx]}
  - {id: c123, group: parameters, fault: true, eq: "j0_yy = J0_yy", solvable: [j0_yy]}
  - {id: c124, group: parameters, fault: true, eq: "j0_zz = J0_zz", solvable: [j0_zz]}
  - {id: c125, group: parameters, fault: true, eq: "m_e = 0", solvable: [m_e]}
  - {id: c126, group: parameters, fault: true, eq: "p_me_x = 0", solvable: [p_me_x]}
  - {id: c127, group: parameters, fault: true, eq: "p_me_y = 0", solvable: [p_me_y]}
  - {id: c128, group: parameters, fault: true, eq: "p_me_z = 0", solvable: [p_me_z]}
  - {id: c129, group: parameters, eq: "g = g_e*(1 + k_g*sin(lat0)**2)/sqrt(1 - e2*sin(lat0)**2) - dg_dz*z0", solvable: [g]}
