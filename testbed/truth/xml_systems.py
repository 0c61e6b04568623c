"""The JSBSim ``<system>`` files of the truth aircraft: battery, ESC and DC motor; servos; autopilot.

Rendered from ``parameters.yaml`` by :mod:`testbed.truth.build_aircraft`, whose docstring
states the models.
"""

from __future__ import annotations

from testbed.signals.units import FT, KG_PER_SLUG, KGM3_PER_SLUGFT3, N_PER_LBF

from .parameters import AircraftParameters
from .xml_common import HEADER, OCV_KEYS, OCV_SOC, SURFACES, num


def _fn(name: str, body: str, *, clip: tuple[float | str, float | str] | None = None, desc: str = "") -> str:
    """An fcs_function component writing ``name``."""
    c = ""
    if clip is not None:
        lo, hi = (v if isinstance(v, str) else num(v) for v in clip)
        c = f"      <clipto><min>{lo}</min><max>{hi}</max></clipto>\n"
    d = f"      <!-- {desc} -->\n" if desc else ""
    return (
        f'    <fcs_function name="{name}">\n{d}'
        f"      <function>{body}</function>\n{c}"
        f"      <output>{name}</output>\n"
        "    </fcs_function>\n"
    )


def render_motor(p: AircraftParameters, src: str) -> str:
    """Battery (SOC-dependent open-circuit voltage), ESC and 4-constant DC motor."""
    cap_As = 3600.0 * p["capacity_Ah"]
    dV = p["V_bat_full"] - p["V_bat_empty"]
    ocv_rows = "\n".join(f"            {s:.1f}  {num(p[k])}" for s, k in zip(OCV_SOC, OCV_KEYS, strict=True))
    props = [
        ("motor/Kv-rps_V", p["K_v"], "speed constant [rev/s per V]"),
        ("motor/Rm-ohm", p["R_m"], "winding resistance"),
        ("motor/I0-A", p["I_0"], "no-load current"),
        ("motor/R1-ohm", p["R_1"], "iron-loss shunt resistance"),
        ("battery/R-ohm", p["R_bat"], "battery internal resistance"),
        ("esc/Rs-ohm", p["R_s"], "ESC series resistance"),
        ("esc/I-max-A", p["I_esc_max"], "ESC current limit"),
        ("fault/motor-R-factor", 1.0, "fault hook: winding resistance multiplier"),
        ("fault/battery-R-factor", 1.0, "fault hook: battery resistance multiplier"),
        ("fault/battery-V-drop", 0.0, "fault hook: open-circuit voltage drop [V]"),
        ("fault/prop-damage", 0.0, "fault hook: blade damage, loss fraction of C_T and C_P"),
    ]
    decl = "".join(f'  <property value="{num(v)}">{n}</property>  <!-- {d} -->\n' for n, v, d in props)
    w_start = p["omega_start"]
    body = (
        _fn(
            "fault/prop-damage-applied",
            "<property>fault/prop-damage</property>",
            clip=(0.0, 1.0),
            desc="blade-damage level -> propeller 'pitch' axis",
        ).replace(
            "      <output>fault/prop-damage-applied</output>\n",
            "      <output>propulsion/engine[0]/blade-angle</output>\n",
        )
        + _fn(
            "motor/n-rps",
            "<max><quotient><property>propulsion/engine[0]/propeller-rpm</property><value>60</value></quotient>"
            "<value>0</value></max>",
            desc="shaft speed at the start of the frame [rev/s]",
        )
        + _fn(
            "motor/E-V",
            "<quotient><property>motor/n-rps</property><property>motor/Kv-rps_V</property></quotient>",
            desc="back-EMF E = n/K_v",
        )
        + _fn(
            "battery/V-oc",
            f"<difference><sum><value>{num(p['V_bat_empty'])}</value><product><value>{num(dV)}</value>"
            "<table><independentVar>battery/soc</independentVar><tableData>\n"
            f"{ocv_rows}\n"
            "          </tableData></table></product></sum><property>fault/battery-V-drop</property></difference>",
            clip=(0.0, 100.0),
            desc="open-circuit voltage V_oc(SOC) - V_drop",
        )
        + _fn(
            "esc/duty",
            "<property>fcs/throttle-cmd-norm</property>",
            clip=(0.0, 1.0),
            desc="ESC duty = throttle",
        )
        + _fn(
            "esc/R-batt-ohm",
            "<sum><product><property>battery/R-ohm</property><property>fault/battery-R-factor</property></product>"
            "<property>esc/Rs-ohm</property></sum>",
            desc="R_b = k R_bat + R_s",
        )
        + _fn(
            "motor/R-ohm",
            "<product><property>motor/Rm-ohm</property><property>fault/motor-R-factor</property></product>",
            desc="effective winding resistance",
        )
        + _fn(
            "motor/I-A",
            "<quotient><difference><product><property>esc/duty</property><property>battery/V-oc</property></product>"
            "<property>motor/E-V</property></difference>"
            "<sum><property>motor/R-ohm</property><product><property>esc/duty</property><property>esc/duty</property>"
            "<property>esc/R-batt-ohm</property></product></sum></quotient>",
            clip=(0.0, "esc/I-max-A"),
            desc="I = (d V_oc - E)/(R_m + d^2 R_b), no regeneration, ESC current limit",
        )
        + _fn(
            "motor/V-V",
            "<sum><property>motor/E-V</property><product><property>motor/I-A</property>"
            "<property>motor/R-ohm</property></product></sum>",
            desc="V_mot = E + I R_m",
        )
        + _fn(
            "motor/Ii-A",
            "<difference><property>motor/I-A</property><sum><property>motor/I0-A</property>"
            "<quotient><property>motor/E-V</property><property>motor/R1-ohm</property></quotient></sum></difference>",
            desc="I_i = I - I_0 - E/R_1",
        )
        + _fn(
            "motor/P-shaft-W",
            "<product><property>motor/E-V</property><property>motor/Ii-A</property></product>",
            desc="P_mot = E I_i",
        )
        + _fn(
            "motor/power-cmd-W",
            "<product><quotient><property>motor/Ii-A</property><product><value>6.283185307179586</value>"
            "<property>motor/Kv-rps_V</property></product></quotient>"
            f"<max><product><value>6.283185307179586</value><property>motor/n-rps</property></product>"
            f"<value>{num(w_start)}</value></max></product>",
            desc="torque * max(omega, omega_start) -> 1 W electric engine",
        ).replace(
            "      <output>motor/power-cmd-W</output>\n",
            "      <output>motor/power-cmd-W</output>\n      <output>fcs/throttle-pos-norm[0]</output>\n",
        )
        + _fn(
            "battery/I-A",
            "<quotient><difference><property>battery/V-oc</property><sqrt><max><difference>"
            "<pow><property>battery/V-oc</property><value>2</value></pow>"
            "<product><value>4</value><property>esc/R-batt-ohm</property><property>motor/V-V</property>"
            "<property>motor/I-A</property></product></difference><value>0</value></max></sqrt></difference>"
            "<product><value>2</value><property>esc/R-batt-ohm</property></product></quotient>",
            desc="battery current of a lossless ESC: (V_oc - I_bat R_b) I_bat = V_mot I",
        )
        + '    <integrator name="battery/discharged">\n'
        "      <!-- state-of-charge loss: int I_bat dt / capacity -->\n"
        "      <input>battery/I-A</input>\n"
        f"      <c1>{num(1.0 / cap_As)}</c1>\n"
        "      <output>battery/discharged</output>\n"
        "    </integrator>\n"
        + _fn(
            "battery/soc",
            f"<difference><value>{num(p['soc0'])}</value><property>battery/discharged</property></difference>",
            clip=(0.0, 1.0),
            desc="state of charge",
        )
    )
    return (
        '<?xml version="1.0"?>\n'
        + HEADER.format(src=src)
        + '<system name="motor">\n'
        + decl
        + f'  <property value="{num(p["soc0"])}">battery/soc</property>\n'
        + '  <channel name="battery, ESC and DC motor">\n'
        + body
        + "  </channel>\n</system>\n"
    )


def render_actuators(p: AircraftParameters, src: str) -> str:
    """First-order servos with rate and position limits, stuck and loss-of-effectiveness hooks."""
    dmax, tau, rate = p["delta_max"], p["servo_tau"], p["servo_rate_max"]
    decl, body = [], []
    for s in SURFACES:
        decl.append(f'  <property value="0">fault/{s}-stuck</property>  <!-- fault hook: 1 = stuck -->\n')
        decl.append(f'  <property value="0">fault/{s}-stuck-rad</property>  <!-- position while stuck -->\n')
        decl.append(
            f'  <property value="0">fault/{s}-loss</property>  <!-- fault hook: effectiveness loss -->\n'
        )
        body.append(
            f'    <actuator name="fcs/{s}-servo-rad">\n'
            f"      <input>fcs/{s}-cmd-rad</input>\n"
            f"      <lag>{num(1.0 / tau)}</lag>\n"
            f"      <rate_limit>{num(rate)}</rate_limit>\n"
            f"      <clipto><min>{num(-dmax)}</min><max>{num(dmax)}</max></clipto>\n"
            f"      <output>fcs/{s}-servo-rad</output>\n"
            "    </actuator>\n"
            f'    <switch name="fcs/{s}-pos-rad">\n'
            f'      <default value="fcs/{s}-servo-rad"/>\n'
            f'      <test value="fault/{s}-stuck-rad">fault/{s}-stuck GT 0.5</test>\n'
            f"      <output>fcs/{s}-pos-rad</output>\n"
            "    </switch>\n"
            + _fn(
                f"fcs/{s}-eff-rad",
                f"<product><property>fcs/{s}-pos-rad</property><difference><value>1</value>"
                f"<property>fault/{s}-loss</property></difference></product>",
                desc="effective deflection seen by the aerodynamics",
            )
        )
    return (
        '<?xml version="1.0"?>\n'
        + HEADER.format(src=src)
        + '<system name="actuators">\n'
        + "".join(decl)
        + '  <channel name="servos">\n'
        + "".join(body)
        + "  </channel>\n</system>\n"
    )


def render_autopilot(p: AircraftParameters, src: str) -> str:
    """Airspeed, altitude and course hold (successive loop closure) with a trim schedule."""
    mg = p["m0"] * p["g0"]
    dmax = p["delta_max"]
    decl = (
        '  <property value="1">ap/enabled</property>  <!-- 0 freezes the autopilot outputs -->\n'
        '  <property value="15">ap/airspeed-cmd-mps</property>\n'
        '  <property value="100">ap/altitude-cmd-m</property>\n'
        '  <property value="0">ap/course-cmd-rad</property>\n'
    )
    g = p["g0"]
    body = (
        # ---- measured quantities (JSBSim truth, SI)
        _fn("ap/V-mps", f"<product><property>velocities/vt-fps</property><value>{num(FT)}</value></product>")
        + _fn(
            "ap/V-err",
            "<difference><property>ap/airspeed-cmd-mps</property><property>ap/V-mps</property></difference>",
        )
        + _fn(
            "ap/h-err-m",
            "<difference><property>ap/altitude-cmd-m</property><property>position/h-sl-meters</property></difference>",
        )
        + _fn(
            "ap/hdot-mps",
            f"<product><property>velocities/v-down-fps</property><value>{num(-FT)}</value></product>",
        )
        + _fn(
            "ap/Vdot-mps2",
            f"<difference><quotient><product><property>forces/fbx-total-lbs</property><value>{num(N_PER_LBF)}</value>"
            f"</product><product><property>inertia/mass-slugs</property><value>{num(KG_PER_SLUG)}</value></product>"
            f"</quotient><product><value>{num(g)}</value><sin><property>attitude/theta-rad</property></sin>"
            "</product></difference>",
            desc="along-track acceleration from the specific force: f_x/m - g sin(theta)",
        )
        + '    <lag_filter name="ap/Vdot-filt">\n'
        "      <!-- breaks the algebraic loops thrust -> f_x -> throttle and alpha -> f_x -> pitch -->\n"
        "      <input>ap/Vdot-mps2</input>\n"
        f"      <c1>{num(1.0 / p['ap_Vdot_tau'])}</c1>\n"
        "      <output>ap/Vdot-filt</output>\n"
        "    </lag_filter>\n"
        # ---- total energy control (TECS): demands
        + _fn(
            "ap/hdot-dem",
            f"<product><value>{num(p['ap_k_h'])}</value><property>ap/h-err-m</property></product>",
            clip=(p["ap_hdot_min"], p["ap_hdot_max"]),
            desc="climb-rate demand",
        )
        + _fn(
            "ap/Vdot-dem",
            f"<product><value>{num(p['ap_k_V'])}</value><property>ap/V-err</property></product>",
            clip=(-p["ap_Vdot_max"], p["ap_Vdot_max"]),
            desc="acceleration demand",
        )
        + _fn(
            "ap/ste-dot-dem",
            f"<sum><product><value>{num(g)}</value><property>ap/hdot-dem</property></product>"
            "<product><property>ap/V-mps</property><property>ap/Vdot-dem</property></product></sum>",
            desc="specific total energy rate demand g hdot + V Vdot [W/kg]",
        )
        + _fn(
            "ap/ste-dot-err",
            f"<difference><property>ap/ste-dot-dem</property><sum><product><value>{num(g)}</value>"
            "<property>ap/hdot-mps</property></product><product><property>ap/V-mps</property>"
            "<property>ap/Vdot-filt</property></product></sum></difference>",
        )
        + _fn(
            "ap/seb-dot-dem",
            f"<difference><product><value>{num(g)}</value><property>ap/hdot-dem</property></product>"
            "<product><property>ap/V-mps</property><property>ap/Vdot-dem</property></product></difference>",
            desc="specific energy balance rate demand g hdot - V Vdot [W/kg]",
        )
        + _fn(
            "ap/seb-dot-err",
            f"<difference><property>ap/seb-dot-dem</property><difference><product><value>{num(g)}</value>"
            "<property>ap/hdot-mps</property></product><product><property>ap/V-mps</property>"
            "<property>ap/Vdot-filt</property></product></difference></difference>",
        )
        # ---- throttle: total energy rate
        + _fn(
            "ap/throttle-windup",
            "<or><and><ge><property>fcs/throttle-cmd-norm</property><value>1</value></ge>"
            "<gt><property>ap/ste-dot-err</property><value>0</value></gt></and>"
            "<and><le><property>fcs/throttle-cmd-norm</property><value>0</value></le>"
            "<lt><property>ap/ste-dot-err</property><value>0</value></lt></and></or>",
            desc="freeze the throttle integrator while the throttle saturates",
        )
        + '    <pid name="ap/throttle-pi">\n'
        "      <input>ap/ste-dot-err</input>\n"
        f"      <kp>{num(p['ap_tecs_kp_t'])}</kp>\n"
        f'      <ki type="trap">{num(p["ap_tecs_ki_t"])}</ki>\n'
        "      <trigger>ap/throttle-windup</trigger>\n"
        "      <output>ap/throttle-pi</output>\n"
        "    </pid>\n"
        + _fn(
            "fcs/throttle-cmd-norm",
            f"<sum><value>{num(p['ap_throttle_trim'])}</value><property>ap/throttle-pi</property>"
            f"<product><value>{num(p['ap_tecs_ff_t'])}</value><property>ap/ste-dot-dem</property></product></sum>",
            clip=(0.0, 1.0),
        )
        # ---- trim schedule (static level turn of the linear model at the commanded speed)
        + _fn(
            "ap/CL-req",
            f"<quotient><value>{num(2.0 * mg / p['S'])}</value><product>"
            f"<property>atmosphere/rho-slugs_ft3</property><value>{num(KGM3_PER_SLUGFT3)}</value>"
            "<pow><property>ap/airspeed-cmd-mps</property><value>2</value></pow>"
            "<max><cos><property>attitude/phi-rad</property></cos><value>0.5</value></max>"
            "</product></quotient>",
            clip=(-0.5, 1.5),
            desc="C_L,req = 2 m g/(rho V_cmd^2 S cos phi)",
        )
        + _fn(
            "ap/alpha-trim-rad",
            f"<quotient><difference><property>ap/CL-req</property><value>{num(p['C_L_0'])}</value></difference>"
            f"<value>{num(p['C_L_alpha'])}</value></quotient>",
        )
        + _fn(
            "ap/elevator-trim-rad",
            f"<quotient><sum><value>{num(p['C_m_0'])}</value><product><value>{num(p['C_m_alpha'])}</value>"
            f"<property>ap/alpha-trim-rad</property></product></sum><value>{num(-p['C_m_de'])}</value></quotient>",
        )
        # ---- pitch: energy balance rate
        + _fn(
            "ap/pitch-windup",
            f"<or><and><ge><property>ap/theta-cmd-rad</property><value>{num(p['ap_theta_max'])}</value></ge>"
            "<gt><property>ap/seb-dot-err</property><value>0</value></gt></and>"
            f"<and><le><property>ap/theta-cmd-rad</property><value>{num(-p['ap_theta_max'])}</value></le>"
            "<lt><property>ap/seb-dot-err</property><value>0</value></lt></and></or>",
            desc="freeze the pitch integrator while the pitch command saturates",
        )
        + '    <pid name="ap/pitch-pi">\n'
        "      <input>ap/seb-dot-err</input>\n"
        f"      <kp>{num(p['ap_tecs_kp_b'])}</kp>\n"
        f'      <ki type="trap">{num(p["ap_tecs_ki_b"])}</ki>\n'
        "      <trigger>ap/pitch-windup</trigger>\n"
        "      <output>ap/pitch-pi</output>\n"
        "    </pid>\n"
        + _fn(
            "ap/theta-cmd-rad",
            "<sum><property>ap/alpha-trim-rad</property><quotient><sum><property>ap/seb-dot-dem</property>"
            f"<property>ap/pitch-pi</property></sum><product><value>{num(g)}</value>"
            "<max><property>ap/airspeed-cmd-mps</property><value>5</value></max></product></quotient></sum>",
            clip=(-p["ap_theta_max"], p["ap_theta_max"]),
            desc="theta = alpha_trim + (SEB rate demand + PI(SEB rate error))/(g V)",
        )
        + _fn(
            "fcs/elevator-cmd-rad",
            f"<sum><property>ap/elevator-trim-rad</property>"
            f"<product><value>{num(p['ap_k_theta'])}</value><difference><property>ap/theta-cmd-rad</property>"
            "<property>attitude/theta-rad</property></difference></product>"
            f"<product><value>{num(-p['ap_k_q'])}</value><property>velocities/q-rad_sec</property></product></sum>",
            clip=(-dmax, dmax),
        )
        # ---- course -> roll -> aileron
        + _fn(
            "ap/course-rad",
            "<atan2><property>velocities/v-east-fps</property><property>velocities/v-north-fps</property></atan2>",
            desc="course over ground chi = atan2(v_E, v_N)",
        )
        + _fn(
            "ap/course-err-rad",
            "<atan2><sin><difference><property>ap/course-cmd-rad</property><property>ap/course-rad</property>"
            "</difference></sin><cos><difference><property>ap/course-cmd-rad</property>"
            "<property>ap/course-rad</property></difference></cos></atan2>",
            desc="course error wrapped to (-pi, pi]",
        )
        + _fn(
            "ap/course-windup",
            f"<gt><abs><property>ap/course-err-rad</property></abs><value>{num(0.35)}</value></gt>",
            desc="course integrator runs only for small errors",
        )
        + '    <pid name="ap/phi-pi">\n'
        "      <input>ap/course-err-rad</input>\n"
        f"      <kp>{num(p['ap_k_chi'])}</kp>\n"
        f'      <ki type="trap">{num(p["ap_ki_chi"])}</ki>\n'
        "      <trigger>ap/course-windup</trigger>\n"
        "      <output>ap/phi-pi</output>\n"
        "    </pid>\n"
        + _fn("ap/phi-cmd-rad", "<property>ap/phi-pi</property>", clip=(-p["ap_phi_max"], p["ap_phi_max"]))
        + _fn(
            "fcs/aileron-cmd-rad",
            f"<sum><product><value>{num(p['ap_k_phi'])}</value><difference><property>ap/phi-cmd-rad</property>"
            "<property>attitude/phi-rad</property></difference></product>"
            f"<product><value>{num(-p['ap_k_p'])}</value><property>velocities/p-rad_sec</property></product></sum>",
            clip=(-dmax, dmax),
        )
        + _fn(
            "fcs/rudder-cmd-rad",
            f"<product><value>{num(p['ap_k_beta'])}</value><property>aero/beta-rad</property></product>",
            clip=(-dmax, dmax),
        )
    )
    return (
        '<?xml version="1.0"?>\n'
        + HEADER.format(src=src)
        + '<system name="autopilot">\n'
        + decl
        + f'  <channel name="autopilot" execute="ap/enabled" execrate="{int(p["ap_execrate"])}">\n'
        + body
        + "  </channel>\n</system>\n"
    )


# --------------------------------------------------------------------------- driver
