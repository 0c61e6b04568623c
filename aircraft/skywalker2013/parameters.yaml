# Nominal parameters of the Skywalker-2013-class electric fixed-wing UAV, SI units.
#
# This is the single source of nominal values. The FDI model
# (fdi/models/fixed_wing_uav.yaml) reads the symbols it needs from here, and the JSBSim truth
# aircraft (aircraft/skywalker2013/) is generated from the same file.  Groups are for reading
# only: leaf names are global and must be unique.
#
# Sources: the Skywalker-2013 parameter set of the paper's authors' simulator, last_letter
# (G. Zogopoulos Papaliakos, https://github.com/Georacer/last_letter), ISA (US Standard
# Atmosphere 1976), WGS84.  Deviations from the published numbers are marked.

geometry:
  S: 0.45            # wing area [m^2]
  b: 1.88            # span [m]
  c: 0.24            # mean aerodynamic chord [m]

mass:
  m0: 2.0            # take-off mass [kg]

inertia:             # body-frame inertia about the CG [kg m^2]
  J0_xx: 0.8244
  J0_yy: 1.135
  J0_zz: 1.759
  J0_xz: 0.1204
  J0_xy: 0.0
  J0_yz: 0.0

positions:           # body frame, relative to the CG [m]
  p_CL_x: 0.0        # aerodynamic reference point
  p_CL_y: 0.0
  p_CL_z: 0.0
  p_p_x: 0.0         # propeller hub
  p_p_y: 0.0
  p_p_z: 0.0

aerodynamics:        # stability-axis coefficients, per rad
  C_L_0: 0.56
  C_L_alpha: 6.9
  C_L_q: 0.0
  C_L_de: 0.0
  # Drag, the FDI model's form: the truth's attached-flow polar C_D_p + C_L^2/(pi e AR) in alpha,
  # C_D_0 = C_D_p + C_L_0^2/(pi e AR), C_D_alpha = 2 C_L_0 C_L_alpha/(pi e AR) (= 0.348, as
  # published) and C_D_alpha2 = C_L_alpha^2/(pi e AR) (not in the paper, whose drag is linear).
  C_D_0: 0.02824
  C_D_alpha: 0.348
  C_D_alpha2: 2.1439
  C_D_q: 0.0
  C_D_de: 0.0
  C_Y_0: 0.0
  C_Y_beta: -0.98
  C_Y_p: 0.0
  C_Y_r: 0.0
  C_Y_da: 0.0
  C_Y_dr: -0.2
  C_l_0: 0.0
  C_l_beta: -0.12
  C_l_p: -1.0
  C_l_r: 0.14
  C_l_da: 0.25
  C_l_dr: -0.037
  C_m_0: 0.045
  C_m_alpha: -0.7
  C_m_q: -20.0
  C_m_de: 1.0
  C_n_0: 0.0
  C_n_beta: 0.25
  C_n_p: 0.022
  C_n_r: -1.0
  C_n_da: 0.0
  C_n_dr: 0.1

aerodynamics_truth:  # higher-fidelity effects only the truth model has
  C_D_p: 0.01412     # parasitic drag of the quadratic polar C_D = C_D_p + C_L^2/(pi e AR)
  oswald: 0.9
  alpha_stall: 0.4712  # [rad]
  stall_blend: 50.0    # sigmoid steepness of the post-stall blend [1/rad]
  delta_max: 0.349     # control-surface deflection limit [rad]
  C_D_flat: 2.0        # post-stall flat-plate drag, C_D -> C_D_p + C_D_flat sin^2(alpha)

propeller:
  D_p: 0.305         # diameter [m]
  # C_T(J) = C_T_0 + C_T_1 J + C_T_2 J^2 + C_T_3 J^3. Derived so that the efficiency
  # J C_T/C_P peaks at 0.71 near J = 0.6 and thrust vanishes at J = 0.8 (the published eta(J)
  # fit gives an unphysical C_T near J = 0).
  C_T_0: 0.09
  C_T_1: -0.1025
  C_T_2: 0.020833
  C_T_3: -0.041667
  # C_P(J), as published.
  C_P_0: 0.0661
  C_P_1: -0.1647
  C_P_2: 0.2958
  C_P_3: -0.2355
  J_p: 1.6e-4        # propeller inertia [kg m^2] (published 0.008 is not physical for a 12 in prop)

motor:
  K_v: 13.333        # speed constant [rev/s per V]
  R_m: 0.041         # winding resistance [ohm]
  I_0: 0.9           # no-load current [A]
  R_1: 200.0         # iron-loss (shunt) resistance [ohm]
  J_mot: 4.0e-5      # rotor inertia [kg m^2]

battery:
  V_bat_full: 12.6   # 3S LiPo open-circuit voltage, full [V]
  V_bat_empty: 9.9   # open-circuit voltage, empty [V]
  V_bat: 11.4        # nominal open-circuit voltage used by the FDI model [V]
  R_bat: 0.03        # internal resistance [ohm]
  R_s: 0.01          # ESC series resistance [ohm]
  capacity_Ah: 5.0

actuators:           # truth only: first-order servo with rate and position limits
  servo_tau: 0.05    # [s]
  servo_rate_max: 6.0  # [rad/s]

environment:
  g0: 9.80665        # standard gravity, of the standard atmosphere [m/s^2]
  # local gravity (gravitation and the Earth's centrifugal term) at the home point: WGS84
  # normal gravity (Somigliana) with the free-air gradient, g = g_e (1 + k_g sin^2 lat0) /
  # sqrt(1 - e2 sin^2 lat0) - dg_dz z0
  g_e: 9.7803253359  # normal gravity at the equator [m/s^2]
  k_g: 0.00193185265241  # Somigliana's constant [-]
  e2: 0.00669437999014   # first eccentricity squared [-]
  dg_dz: 3.086e-6    # free-air gravity gradient [1/s^2]
  T0: 288.15         # sea-level standard temperature [K]
  P0: 101325.0       # sea-level standard pressure [Pa]
  L0: -0.0065        # temperature lapse rate [K/m]
  h0: 0.0            # base geopotential altitude [m]
  M0: 0.0289644      # molar mass of air [kg/mol]
  R_star: 8.3144598  # universal gas constant [J/(mol K)]
  r0: 6356766.0      # Earth radius for geopotential altitude [m]
  R_M: 6359603.2     # WGS84 meridian radius of curvature at lat0 [m]
  R_N: 6386235.6     # WGS84 prime-vertical radius of curvature at lat0 [m]

home:                # local NED origin (also the default start point of the truth flight)
  lat0: 0.6628       # [rad]  (37.976 deg N)
  lon0: 0.4142       # [rad]  (23.734 deg E)
  z0: 0.0            # [m] reference geometric altitude of the NED origin

battery_truth:       # truth only: state-of-charge model and ESC
  soc0: 0.9          # state of charge at the start of the flight
  # LiPo open-circuit voltage as a fraction of [V_bat_empty, V_bat_full] at SOC 0, 0.1, ..., 1
  # (typical rest voltage per cell 3.30 ... 4.20 V).
  ocv_frac_000: 0.0
  ocv_frac_010: 0.433
  ocv_frac_020: 0.478
  ocv_frac_030: 0.522
  ocv_frac_040: 0.544
  ocv_frac_050: 0.578
  ocv_frac_060: 0.633
  ocv_frac_070: 0.700
  ocv_frac_080: 0.778
  ocv_frac_090: 0.878
  ocv_frac_100: 1.0
  I_esc_max: 40.0    # ESC current limit [A]

propulsion_truth:    # truth only
  omega_start: 1.0   # [rad/s] floor of the shaft speed used to turn torque into power at spin-up

autopilot_truth:     # truth only: gains of the XML autopilot (total energy control + attitude loops)
  ap_execrate: 4     # the autopilot runs every 4th frame (50 Hz at the default 200 Hz frame rate)
  ap_throttle_trim: 0.48 # throttle feed-forward [-]
  ap_k_h: 0.25       # altitude error -> climb-rate demand [1/s]
  ap_hdot_min: -1.5  # [m/s]
  ap_hdot_max: 2.5   # [m/s]
  ap_k_V: 1.0        # airspeed error -> acceleration demand [1/s]
  ap_Vdot_max: 1.5   # [m/s^2]
  ap_Vdot_tau: 0.5   # time constant of the along-track acceleration filter [s]
  ap_tecs_ff_t: 0.006  # total energy rate demand -> throttle [kg/W]
  ap_tecs_kp_t: 0.005  # total energy rate error -> throttle [kg/W]
  ap_tecs_ki_t: 0.004  # [kg/J]
  ap_tecs_kp_b: 0.5    # energy balance rate error gain [-]
  ap_tecs_ki_b: 0.3    # [1/s]
  ap_theta_max: 0.25 # pitch command limit [rad]
  ap_k_theta: 1.0    # pitch error -> elevator [-]
  ap_k_q: 0.2        # pitch rate -> elevator [s]
  ap_k_chi: 0.8      # course error -> roll command [-]
  ap_ki_chi: 0.05    # [1/s]
  ap_phi_max: 0.5    # roll command limit [rad]
  ap_k_phi: 0.5      # roll error -> aileron [-]
  ap_k_p: 0.02       # roll rate -> aileron [s]
  ap_k_beta: 0.5     # sideslip -> rudder [-]
