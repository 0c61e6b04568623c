name: propulsion_airdata
description: >
  A compact propulsion and air-data model of a small electric fixed-wing UAV, written as a user
  would write one for their own aircraft, with their own names: a four-constant DC motor (back-EMF,
  winding resistance, no-load and iron-loss currents), a propeller whose power coefficient is a
  cubic in the advance ratio, the rotor's power balance as the one dynamic state, the standard
  atmosphere (troposphere) from GPS altitude, and the Pitot-static relation for the airspeed.
  Measured: propeller speed, motor voltage and current, static and total pressure, outside
  temperature and GPS altitude. It shares no equation name with fixed_wing_uav; its binding file
  (propulsion_airdata.binding.yaml) maps its variables onto the truth aircraft's log channels.
  SI units; propeller speed in rev/s.
notes: >
  Physics after Beard & McLain, Small Unmanned Aircraft (2012), ch. 4 (propulsion) and the
  U.S. Standard Atmosphere 1976 (troposphere), the same relations as the paper's Tables VI, VII and
  IX, restricted to what these seven sensors can check. The battery and ESC are left out (their
  open-circuit voltage is not measured, so they could not be diagnosed anyway).
parameters:
  resource: testbed.data.aircraft/skywalker2013/parameters.yaml
variables:
  unknown:
    - {name: n, unit: rev/s, range: [10.0, 250.0], description: "propeller speed (the dynamic state)"}
    - {name: V_air, unit: m/s, range: [5.0, 35.0], description: "true airspeed"}
    - {name: adv, range: [0.05, 1.2], description: "advance ratio V_air / (n D_p)"}
    - {name: cp, range: [-0.05, 0.1], description: "propeller power coefficient"}
    - {name: P_prop, unit: W, range: [-50.0, 800.0], description: "power absorbed by the propeller"}
    - {name: P_shaft, unit: W, range: [-50.0, 800.0], description: "motor shaft power"}
    - {name: emf, unit: V, range: [0.5, 19.0], description: "back-EMF"}
    - {name: i_arm, unit: A, range: [-2.0, 45.0], description: "torque-producing current"}
    - {name: i_motor, unit: A, range: [0.0, 45.0], description: "motor current"}
    - {name: v_motor, unit: V, range: [0.0, 13.0], description: "motor terminal voltage"}
    - {name: density, unit: kg/m^3, range: [0.9, 1.35], description: "air density"}
    - {name: p_s, unit: Pa, range: [80000.0, 108000.0], description: "static pressure"}
    - {name: temp, unit: K, range: [250.0, 320.0], description: "static temperature"}
    - {name: p_tot, unit: Pa, range: [80000.0, 109000.0], description: "total (Pitot) pressure"}
    - {name: h_geo, unit: m, range: [-50.0, 1500.0], description: "geopotential altitude"}
    - {name: alt, unit: m, range: [-50.0, 1500.0], description: "geometric altitude above MSL"}
  measured:
    - {name: rpm_sensor, unit: rev/s, description: "propeller speed sensor"}
    - {name: volt_sensor, unit: V, description: "motor voltage sensor"}
    - {name: amp_sensor, unit: A, description: "motor current sensor"}
    - {name: baro, unit: Pa, description: "static-pressure barometer"}
    - {name: pitot, unit: Pa, description: "Pitot probe, absolute total pressure"}
    - {name: oat, unit: K, description: "outside-air thermometer"}
    - {name: gps_alt, unit: m, description: "GPS altitude above MSL"}
  parameter:
    [D_p, C_P_0, C_P_1, C_P_2, C_P_3, J_p, J_mot, K_v, R_m, I_0, R_1,
     g0, T0, P0, L0, h0, M0, R_star, r0]
derivatives:
  dn: n
equations:
  # ---------------------------------------------------------------- propeller
  - {id: advance_ratio, group: propeller, eq: "adv = V_air/(n*D_p)", solvable: [adv, V_air, n]}
  - {id: cp_polynomial, group: propeller, fault: true, eq: "cp = C_P_0 + C_P_1*adv + C_P_2*adv**2 + C_P_3*adv**3", solvable: [cp]}
  - {id: prop_power, group: propeller, eq: "P_prop = cp*density*n**3*D_p**5", solvable: [P_prop, cp]}
  # ---------------------------------------------------------------- rotor: shaft power minus propeller power
  - id: rotor_balance
    group: motor
    eq: "dn = (P_shaft - P_prop)/(4*pi**2*n*(J_p + J_mot))"
    solvable: [dn, P_shaft, P_prop]
  # ---------------------------------------------------------------- motor
  - {id: emf_constant, group: motor, fault: true, eq: "n = K_v*emf", solvable: [n, emf]}
  - {id: winding_drop, group: motor, fault: true, eq: "emf = v_motor - i_motor*R_m", solvable: [emf, v_motor, i_motor]}
  - {id: armature_current, group: motor, fault: true, eq: "i_arm = i_motor - I_0 - emf/R_1", solvable: [i_arm, i_motor, emf]}
  - {id: shaft_power, group: motor, eq: "P_shaft = emf*i_arm", solvable: [P_shaft]}
  # ---------------------------------------------------------------- atmosphere and air data
  - {id: geopotential_alt, group: atmosphere, eq: "h_geo = r0*alt/(r0 + alt)", solvable: [h_geo]}
  - {id: lapse_rate, group: atmosphere, eq: "temp = T0 + L0*(h_geo - h0)", solvable: [temp]}
  - {id: barometric_law, group: atmosphere, eq: "p_s = P0*(T0/temp)**(g0*M0/(R_star*L0))", solvable: [p_s]}
  - {id: gas_law, group: atmosphere, eq: "density = p_s*M0/(R_star*temp)", solvable: [density, p_s, temp]}
  - {id: pitot_static, group: airdata, fault: true, eq: "p_tot = p_s + 0.5*density*V_air**2", solvable: [p_tot, p_s, density, V_air]}
  # ---------------------------------------------------------------- sensors
  - {id: y_rpm, group: sensors, fault: true, eq: "rpm_sensor = n", solvable: [n]}
  - {id: y_volt, group: sensors, fault: true, eq: "volt_sensor = v_motor", solvable: [v_motor]}
  - {id: y_amp, group: sensors, fault: true, eq: "amp_sensor = i_motor", solvable: [i_motor]}
  - {id: y_baro, group: sensors, fault: true, eq: "baro = p_s", solvable: [p_s]}
  - {id: y_pitot, group: sensors, fault: true, eq: "pitot = p_tot", solvable: [p_tot]}
  - {id: y_oat, group: sensors, fault: true, eq: "oat = temp", solvable: [temp]}
  - {id: y_gps_alt, group: sensors, fault: true, eq: "gps_alt = alt", solvable: [alt]}
