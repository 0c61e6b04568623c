"""Names and units of every logged signal (SI units, radians).

The FDI model binds to these names, so they are defined once, here. Groups:

* truth   noise-free JSBSim state and derived quantities;
* sensors measured values (see :mod:`testbed.truth.sensors`);
* inputs  the commanded, pre-actuator control inputs the FDI system knows;
* commands the autopilot references (airspeed, altitude, course).
"""

from __future__ import annotations

from types import MappingProxyType

_TRUTH = {
    "u": ("m/s", "body-x velocity relative to the ground"),
    "v": ("m/s", "body-y velocity relative to the ground"),
    "w": ("m/s", "body-z velocity relative to the ground"),
    "p": ("rad/s", "roll rate"),
    "q": ("rad/s", "pitch rate"),
    "r": ("rad/s", "yaw rate"),
    "phi": ("rad", "roll angle"),
    "theta": ("rad", "pitch angle"),
    "psi": ("rad", "heading, wrapped to (-pi, pi]"),
    "lat": ("rad", "geodetic latitude"),
    "lon": ("rad", "longitude"),
    "z": ("m", "geometric altitude above MSL"),
    "h": ("m", "geopotential altitude"),
    "v_n": ("m/s", "north velocity"),
    "v_e": ("m/s", "east velocity"),
    "v_d": ("m/s", "down velocity"),
    "V_a": ("m/s", "true airspeed"),
    "alpha": ("rad", "angle of attack"),
    "beta": ("rad", "sideslip angle"),
    "V_g": ("m/s", "ground speed (horizontal)"),
    "chi": ("rad", "course over ground atan2(v_e, v_n)"),
    "gamma": ("rad", "flight-path angle"),
    "wind_n": ("m/s", "air-mass velocity north (mean + turbulence)"),
    "wind_e": ("m/s", "air-mass velocity east (mean + turbulence)"),
    "wind_d": ("m/s", "air-mass velocity down (mean + turbulence)"),
    "rho": ("kg/m^3", "air density"),
    "P": ("Pa", "static pressure"),
    "T": ("K", "static temperature"),
    "Pt": ("Pa", "total (pitot) pressure"),
    "n_p": ("rev/s", "propeller speed"),
    "omega_p": ("rad/s", "propeller angular speed"),
    "V_mot": ("V", "motor terminal voltage"),
    "I_mot": ("A", "motor current"),
    "E_i": ("V", "back-EMF n_p/K_v"),
    "P_shaft": ("W", "motor shaft power E_i I_i"),
    "P_elec": ("W", "motor electrical power V_mot I_mot"),
    "P_prop": ("W", "power absorbed by the propeller"),
    "thrust": ("N", "propeller thrust"),
    "torque_p": ("N m", "propeller torque P_prop/omega_p"),
    "C_t": ("-", "thrust coefficient"),
    "C_p": ("-", "power coefficient"),
    "J_a": ("-", "advance ratio (axial airspeed)"),
    "V_bat_oc": ("V", "battery open-circuit voltage"),
    "I_bat": ("A", "battery current"),
    "soc": ("-", "battery state of charge"),
    "delta_a": ("rad", "actual aileron deflection"),
    "delta_e": ("rad", "actual elevator deflection"),
    "delta_r": ("rad", "actual rudder deflection"),
    "delta_t": ("-", "ESC duty cycle"),
    "F_D": ("N", "aerodynamic drag (wind axes)"),
    "F_Y": ("N", "aerodynamic side force (wind axes, positive right)"),
    "F_L": ("N", "aerodynamic lift (wind axes)"),
    "a_x": ("m/s^2", "specific force, body x"),
    "a_y": ("m/s^2", "specific force, body y"),
    "a_z": ("m/s^2", "specific force, body z"),
    "m": ("kg", "mass"),
}

_INPUTS = {
    "delta_a_inp": ("rad", "aileron deflection command"),
    "delta_e_inp": ("rad", "elevator deflection command"),
    "delta_r_inp": ("rad", "rudder deflection command"),
    "delta_t_inp": ("-", "throttle / ESC duty command"),
}

_COMMANDS = {
    "V_a_cmd": ("m/s", "commanded airspeed"),
    "z_cmd": ("m", "commanded geometric altitude"),
    "chi_cmd": ("rad", "commanded course"),
}

_SENSORS = {
    "a_m_x": ("m/s^2", "accelerometer, body x"),
    "a_m_y": ("m/s^2", "accelerometer, body y"),
    "a_m_z": ("m/s^2", "accelerometer, body z"),
    "p_m": ("rad/s", "gyroscope, roll rate"),
    "q_m": ("rad/s", "gyroscope, pitch rate"),
    "r_m": ("rad/s", "gyroscope, yaw rate"),
    "phi_m": ("rad", "AHRS roll"),
    "theta_m": ("rad", "AHRS pitch"),
    "psi_m": ("rad", "AHRS heading, wrapped to (-pi, pi]"),
    "lat_gps": ("rad", "GPS geodetic latitude"),
    "lon_gps": ("rad", "GPS longitude"),
    "z_gps": ("m", "GPS geometric altitude above MSL"),
    "Vg_gps": ("m/s", "GPS ground speed"),
    "chi_gps": ("rad", "GPS course atan2(v_e, v_n)"),
    "P_bar": ("Pa", "barometer static pressure"),
    "T_m": ("K", "thermometer"),
    "Pt_m": ("Pa", "pitot absolute total pressure"),
    "alpha_m": ("rad", "angle-of-attack vane"),
    "beta_m": ("rad", "sideslip vane"),
    "V_mot_m": ("V", "motor voltage sensor"),
    "I_mot_m": ("A", "motor current sensor"),
    "n_m": ("rev/s", "propeller speed sensor"),
}

#: name -> (unit, description), read-only.
TRUTH_CHANNELS = MappingProxyType(_TRUTH)
INPUT_CHANNELS = MappingProxyType(_INPUTS)
COMMAND_CHANNELS = MappingProxyType(_COMMANDS)
SENSOR_CHANNELS = MappingProxyType(_SENSORS)

#: Every channel of a flight log -> its group (truth, commands, inputs, sensors).
LOG_CHANNELS = MappingProxyType(
    {
        **dict.fromkeys(_TRUTH, "truth"),
        **dict.fromkeys(_COMMANDS, "commands"),
        **dict.fromkeys(_INPUTS, "inputs"),
        **dict.fromkeys(_SENSORS, "sensors"),
    }
)


def unit_of(name: str) -> str:
    """Unit of any logged signal (KeyError if the name is unknown)."""
    for table in (TRUTH_CHANNELS, SENSOR_CHANNELS, INPUT_CHANNELS, COMMAND_CHANNELS):
        if name in table:
            return table[name][0]
    raise KeyError(name)
