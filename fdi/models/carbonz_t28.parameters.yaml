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
