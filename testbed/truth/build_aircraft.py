"""Render the JSBSim truth aircraft from ``parameters.yaml``.

The JSBSim files under ``aircraft/<name>/`` are *generated*: every number in them comes
from the shared parameter file, so the truth aircraft and the FDI model cannot drift
apart. The generated files are committed; a test regenerates them and asserts they are
byte-identical.

Layout written (JSBSim looks up ``engine/`` and ``systems/`` inside the aircraft folder)::

    aircraft/skywalker2013/skywalker2013.xml   metrics, mass, propulsion, aerodynamics
    aircraft/skywalker2013/engine/electric_1W.xml
    aircraft/skywalker2013/engine/prop_damageable.xml
    aircraft/skywalker2013/systems/autopilot.xml
    aircraft/skywalker2013/systems/actuators.xml
    aircraft/skywalker2013/systems/motor.xml

Models (SI in the comments; JSBSim works in ft, lbf, slug internally)
----------------------------------------------------------------------
Aerodynamics (wind axes, higher fidelity than the FDI model's linear Table V)
    sigma(a)  = (1 + e^{-M(a-a0)} + e^{M(a+a0)}) / ((1 + e^{-M(a-a0)})(1 + e^{M(a+a0)}))
    C_L       = (1-sigma)(C_L_0 + C_L_alpha a) + sigma 2 sign(a) sin^2(a) cos(a)
                + C_L_q c/(2V) q + C_L_de de
    C_D       = (1-sigma)(C_D_p + (C_L_0 + C_L_alpha a)^2/(pi e AR)) + sigma (C_D_p + C_D_flat sin^2 a)
                + C_D_q c/(2V) q + C_D_de |de|
    C_Y, C_l, C_m, C_n linear in beta, p, r (aero rates), de, da, dr as in Table V.
    The deflections seen by the aerodynamics are the *effective* ones (actual servo
    position times the surface effectiveness, the loss-of-effectiveness fault hook).

Propeller (``engine/prop_damageable.xml``)
    A variable-pitch propeller in manual-pitch mode whose "pitch" axis is the blade-damage
    level d in [0, 1]: C_THRUST(J, d) and C_POWER(J, d) are the parameter file's cubics
    sampled in J (column d = 0) and 0 (column d = 1), so linear interpolation gives exactly
    C_T(J, d) = (1 - d) C_T(J) and C_P(J, d) = (1 - d) C_P(J). The motor system copies the
    fault property ``fault/prop-damage`` to ``propulsion/engine[0]/blade-angle``.
    Rotating inertia J_p + J_mot.

Battery, ESC and DC motor (``systems/motor.xml``), with the ESC duty d = throttle command
    n      = propeller speed [rev/s] (start of the frame, the same value the propeller uses)
    E      = n / K_v                                   back-EMF
    V_oc   = V_bat_empty + (V_bat_full - V_bat_empty) f(SOC) - V_drop   LiPo rest voltage
    R_b    = k_Rbat R_bat + R_s                         battery + ESC series resistance
    I      = clip((d V_oc - E) / (k_Rm R_m + d^2 R_b), 0, I_esc_max)
    V_mot  = E + I k_Rm R_m                             motor terminal voltage
    I_i    = I - I_0 - E/R_1                            armature current
    P_mot  = E I_i                                      shaft power
    I_bat  = (V_oc - sqrt(V_oc^2 - 4 R_b V_mot I)) / (2 R_b)   lossless ESC: V_term I_bat = V_mot I
    SOC    = SOC_0 - int I_bat dt / (3600 capacity_Ah)
    The current follows from V_mot = d (V_oc - I_bat R_b) with I_bat = d I (average-model
    buck converter; exact below the current limit). The shaft power is written to
    ``fcs/throttle-pos-norm[0]`` of a 1 W ``<electric_engine>``; as the shaft speed at
    spin-up is ~0, the power sent is the torque times max(omega, omega_start), which equals
    P_mot whenever omega > omega_start.

Actuators (``systems/actuators.xml``)
    commanded deflection -> clip(+-delta_max) -> first-order lag (servo_tau) with rate limit
    (servo_rate_max) -> clip(+-delta_max) -> stuck switch (fault) -> actual position;
    effective = actual * (1 - loss) (fault).

Autopilot (``systems/autopilot.xml``), runs every ``ap_execrate`` frames on JSBSim truth
    Longitudinal: total energy control (TECS, after Lambregts), with specific energy rates
        hdot_dem  = clip(k_h (h_cmd - h), hdot_min, hdot_max)
        Vdot_dem  = clip(k_V (V_cmd - V_a), +-Vdot_max)
        STE rate  = g hdot + V_a Vdot,   SEB rate = g hdot - V_a Vdot
        (Vdot = f_x/m - g sin(theta), lag-filtered with ap_Vdot_tau)
        throttle  = clip(trim + ff STE_dem + PI(STE_dem - STE), 0, 1)
        theta_cmd = clip(alpha_trim + (SEB_dem + PI(SEB_dem - SEB))/(g V_cmd), +-theta_max)
        de        = de_trim + k_theta (theta_cmd - theta) - k_q q
      with the static level-turn trim of the linear model at the commanded speed:
      C_L,req = 2 m g / (rho V_cmd^2 S cos phi), alpha_trim = (C_L,req - C_L_0)/C_L_alpha,
      de_trim = -(C_m_0 + C_m_alpha alpha_trim)/C_m_de. Integrators freeze while saturated.
    Lateral: phi_cmd = clip(PI(wrap(chi_cmd - chi)), +-phi_max), chi = atan2(v_E, v_N);
        da = k_phi (phi_cmd - phi) - k_p p;  dr = k_beta beta.
    The channel runs only while ``ap/enabled`` is non-zero.

Run ``python -m testbed.truth.build_aircraft`` to regenerate, ``--check`` to verify.
"""

from __future__ import annotations

import argparse
import math
import sys
from collections.abc import Mapping, Sequence
from pathlib import Path

from .parameters import DEFAULT_AIRCRAFT, AircraftParameters, load_parameters
from .xml_common import HEADER, SURFACES, num
from .xml_systems import render_actuators, render_autopilot, render_motor

ENGINE_FILE = "electric_1W"
PROP_FILE = "prop_damageable"
SYSTEM_FILES = ("autopilot", "actuators", "motor")


def ct(p: Mapping[str, float], J: float) -> float:
    """Thrust coefficient cubic C_T(J) of the parameter file."""
    return p["C_T_0"] + p["C_T_1"] * J + p["C_T_2"] * J**2 + p["C_T_3"] * J**3


def cp(p: Mapping[str, float], J: float) -> float:
    """Power coefficient cubic C_P(J) of the parameter file."""
    return p["C_P_0"] + p["C_P_1"] * J + p["C_P_2"] * J**2 + p["C_P_3"] * J**3


#: Advance-ratio grid of the propeller tables (JSBSim clamps beyond the ends).
J_GRID = tuple(round(0.01 * i, 2) for i in range(0, 121))


def _loc(name: str | None, x: float, y: float, z: float, indent: str) -> str:
    """A JSBSim location in the structural frame from a body-frame offset to the CG.

    Structural frame: x aft, y right, z up; CG at the origin.
    """
    attr = f' name="{name}"' if name else ""
    return (
        f'{indent}<location{attr} unit="M">\n'
        f"{indent}  <x>{num(-x)}</x>\n{indent}  <y>{num(y)}</y>\n{indent}  <z>{num(-z)}</z>\n"
        f"{indent}</location>\n"
    )


def _prop(name: str) -> str:
    return f"<property>{name}</property>"


def _value(x: float) -> str:
    return f"<value>{num(x)}</value>"


def _lin_terms(terms: Sequence[tuple[float, str | None, str | None]], indent: str) -> str:
    """Sum of coefficient * [scale] * [variable] terms, zero coefficients dropped."""
    out = []
    for coef, scale, var in terms:
        if coef == 0.0:
            continue
        if scale is None and var is None:
            out.append(f"{indent}{_value(coef)}")
            continue
        if coef == 1.0 and scale is None:
            assert var is not None  # both None is the constant term above
            out.append(f"{indent}{_prop(var)}")
            continue
        parts = [_value(coef)]
        if scale:
            parts.append(_prop(scale))
        if var:
            parts.append(_prop(var))
        out.append(f"{indent}<product>{''.join(parts)}</product>")
    if not out:
        out.append(f"{indent}{_value(0.0)}")
    return "\n".join(out) + "\n"


# --------------------------------------------------------------------------- aircraft


def render_aircraft(p: AircraftParameters, name: str, src: str) -> str:
    """The main aircraft file: metrics, mass balance, propulsion, systems, aerodynamics."""
    AR = p["b"] ** 2 / p["S"]
    k_ind = 1.0 / (math.pi * p["oswald"] * AR)
    M, a0 = p["stall_blend"], p["alpha_stall"]
    i = "      "
    da, de, dr = (f"fcs/{s}-eff-rad" for s in SURFACES)
    pr, qr, rr = "velocities/p-aero-rad_sec", "velocities/q-aero-rad_sec", "velocities/r-aero-rad_sec"
    side = _lin_terms(
        [
            (p["C_Y_0"], None, None),
            (p["C_Y_beta"], None, "aero/beta-rad"),
            (p["C_Y_p"], "aero/bi2vel", pr),
            (p["C_Y_r"], "aero/bi2vel", rr),
            (p["C_Y_da"], None, da),
            (p["C_Y_dr"], None, dr),
        ],
        i,
    )
    roll = _lin_terms(
        [
            (p["C_l_0"], None, None),
            (p["C_l_beta"], None, "aero/beta-rad"),
            (p["C_l_p"], "aero/bi2vel", pr),
            (p["C_l_r"], "aero/bi2vel", rr),
            (p["C_l_da"], None, da),
            (p["C_l_dr"], None, dr),
        ],
        i,
    )
    pitch = _lin_terms(
        [
            (p["C_m_0"], None, None),
            (p["C_m_alpha"], None, "aero/alpha-rad"),
            (p["C_m_q"], "aero/ci2vel", qr),
            (p["C_m_de"], None, de),
        ],
        i,
    )
    yaw = _lin_terms(
        [
            (p["C_n_0"], None, None),
            (p["C_n_beta"], None, "aero/beta-rad"),
            (p["C_n_p"], "aero/bi2vel", pr),
            (p["C_n_r"], "aero/bi2vel", rr),
            (p["C_n_da"], None, da),
            (p["C_n_dr"], None, dr),
        ],
        i,
    )
    lift_extra = _lin_terms(
        [(1.0, None, "aero/truth/CL-static"), (p["C_L_q"], "aero/ci2vel", qr), (p["C_L_de"], None, de)], i
    )
    drag_terms = [(1.0, None, "aero/truth/CD-static"), (p["C_D_q"], "aero/ci2vel", qr)]
    drag_extra = _lin_terms(drag_terms, i)
    if p["C_D_de"] != 0.0:
        drag_extra += f"{i}<product>{_value(p['C_D_de'])}<abs>{_prop(de)}</abs></product>\n"

    def axis(axis_name: str, fname: str, desc: str, length: str | None, terms: str) -> str:
        ref = f"<property>metrics/{length}</property>" if length else ""
        return (
            f'    <axis name="{axis_name}">\n'
            f'      <function name="aero/truth/{fname}">\n'
            f"        <description>{desc}</description>\n"
            f"        <product>\n"
            f"          <property>aero/qbar-psf</property><property>metrics/Sw-sqft</property>{ref}\n"
            + (
                f"          <sum>\n{terms.replace(i, '            ')}          </sum>\n"
                if terms.count("\n") > 1
                else terms.replace(i, "          ")
            )
            + "        </product>\n"
            "      </function>\n"
            "    </axis>\n"
        )

    g = p
    return (
        '<?xml version="1.0"?>\n'
        + HEADER.format(src=src)
        + f'<fdm_config name="{name}" version="2.0" release="BETA">\n'
        "  <fileheader>\n"
        "    <author>fdi-testbed</author>\n"
        "    <description>Skywalker-2013-class electric fixed-wing UAV, truth model of the FDI testbed."
        "</description>\n"
        "  </fileheader>\n\n"
        "  <metrics>\n"
        f'    <wingarea unit="M2">{num(g["S"])}</wingarea>\n'
        f'    <wingspan unit="M">{num(g["b"])}</wingspan>\n'
        f'    <chord unit="M">{num(g["c"])}</chord>\n'
        + _loc("AERORP", g["p_CL_x"], g["p_CL_y"], g["p_CL_z"], "    ")
        + _loc("EYEPOINT", 0.0, 0.0, 0.0, "    ")
        + _loc("VRP", 0.0, 0.0, 0.0, "    ")
        + "  </metrics>\n\n"
        '  <mass_balance negated_crossproduct_inertia="false">\n'
        "    <!-- products of inertia as integral(x z dm), the Beard and McLain convention -->\n"
        f'    <ixx unit="KG*M2">{num(g["J0_xx"])}</ixx>\n'
        f'    <iyy unit="KG*M2">{num(g["J0_yy"])}</iyy>\n'
        f'    <izz unit="KG*M2">{num(g["J0_zz"])}</izz>\n'
        f'    <ixy unit="KG*M2">{num(g["J0_xy"])}</ixy>\n'
        f'    <ixz unit="KG*M2">{num(g["J0_xz"])}</ixz>\n'
        f'    <iyz unit="KG*M2">{num(g["J0_yz"])}</iyz>\n'
        f'    <emptywt unit="KG">{num(g["m0"])}</emptywt>\n'
        + _loc("CG", 0.0, 0.0, 0.0, "    ")
        + "  </mass_balance>\n\n"
        "  <!-- no contact points: the flight starts airborne and ends at ground impact -->\n"
        "  <ground_reactions/>\n\n"
        "  <propulsion>\n"
        f'    <engine file="{ENGINE_FILE}">\n'
        f'      <thruster file="{PROP_FILE}">\n'
        + _loc(None, g["p_p_x"], g["p_p_y"], g["p_p_z"], "        ")
        + '        <orient unit="DEG"><roll>0</roll><pitch>0</pitch><yaw>0</yaw></orient>\n'
        "        <sense>1</sense>\n"
        "      </thruster>\n"
        "    </engine>\n"
        "  </propulsion>\n\n"
        + "".join(f'  <system file="{s}"/>\n' for s in SYSTEM_FILES)
        + "\n  <aerodynamics>\n"
        '    <function name="aero/truth/stall-sigma">\n'
        "      <description>Stall blending sigmoid, 0 attached flow, 1 fully stalled</description>\n"
        "      <quotient>\n"
        "        <sum>\n"
        "          <value>1</value>\n"
        f"          <exp><product><value>{num(-M)}</value>"
        f"<difference><property>aero/alpha-rad</property><value>{num(a0)}</value></difference></product></exp>\n"
        f"          <exp><product><value>{num(M)}</value>"
        f"<sum><property>aero/alpha-rad</property><value>{num(a0)}</value></sum></product></exp>\n"
        "        </sum>\n"
        "        <product>\n"
        f"          <sum><value>1</value><exp><product><value>{num(-M)}</value>"
        f"<difference><property>aero/alpha-rad</property><value>{num(a0)}</value></difference></product></exp></sum>\n"
        f"          <sum><value>1</value><exp><product><value>{num(M)}</value>"
        f"<sum><property>aero/alpha-rad</property><value>{num(a0)}</value></sum></product></exp></sum>\n"
        "        </product>\n"
        "      </quotient>\n"
        "    </function>\n"
        '    <function name="aero/truth/CL-linear">\n'
        "      <description>Attached-flow lift C_L_0 + C_L_alpha alpha</description>\n"
        f"      <sum><value>{num(g['C_L_0'])}</value>"
        f"<product><value>{num(g['C_L_alpha'])}</value><property>aero/alpha-rad</property></product></sum>\n"
        "    </function>\n"
        '    <function name="aero/truth/CL-static">\n'
        "      <description>Lift blended with the flat-plate post-stall lift</description>\n"
        "      <sum>\n"
        "        <product><difference><value>1</value><property>aero/truth/stall-sigma</property></difference>"
        "<property>aero/truth/CL-linear</property></product>\n"
        "        <product><value>2</value><property>aero/truth/stall-sigma</property>"
        "<sign><property>aero/alpha-rad</property></sign>"
        "<pow><sin><property>aero/alpha-rad</property></sin><value>2</value></pow>"
        "<cos><property>aero/alpha-rad</property></cos></product>\n"
        "      </sum>\n"
        "    </function>\n"
        '    <function name="aero/truth/CD-static">\n'
        "      <description>Quadratic polar C_D_p + C_L^2/(pi e AR) blended with flat-plate drag</description>\n"
        "      <sum>\n"
        "        <product><difference><value>1</value><property>aero/truth/stall-sigma</property></difference>"
        f"<sum><value>{num(g['C_D_p'])}</value><product><value>{num(k_ind)}</value>"
        "<pow><property>aero/truth/CL-linear</property><value>2</value></pow></product></sum></product>\n"
        "        <product><property>aero/truth/stall-sigma</property>"
        f"<sum><value>{num(g['C_D_p'])}</value><product><value>{num(g['C_D_flat'])}</value>"
        "<pow><sin><property>aero/alpha-rad</property></sin><value>2</value></pow></product></sum></product>\n"
        "      </sum>\n"
        "    </function>\n"
        + axis("DRAG", "drag-lbs", "Drag", None, drag_extra)
        + axis("SIDE", "side-lbs", "Side force", None, side)
        + axis("LIFT", "lift-lbs", "Lift", None, lift_extra)
        + axis("ROLL", "roll-lbsft", "Rolling moment", "bw-ft", roll)
        + axis("PITCH", "pitch-lbsft", "Pitching moment", "cbarw-ft", pitch)
        + axis("YAW", "yaw-lbsft", "Yawing moment", "bw-ft", yaw)
        + "  </aerodynamics>\n"
        "</fdm_config>\n"
    )


# --------------------------------------------------------------------------- propulsion


def render_engine(src: str) -> str:
    """A 1 W electric engine: the motor system writes shaft watts to the throttle position."""
    return (
        '<?xml version="1.0"?>\n' + HEADER.format(src=src) + '<electric_engine name="electric_1W">\n'
        "  <!-- power = 1 W * fcs/throttle-pos-norm[0]; systems/motor.xml writes the shaft power in W -->\n"
        '  <power unit="WATTS">1.0</power>\n'
        "</electric_engine>\n"
    )


def render_propeller(p: AircraftParameters, src: str) -> str:
    """Variable-pitch propeller whose pitch axis is the blade-damage level (0 healthy, 1 gone)."""

    def table(name: str, f) -> str:
        rows = "\n".join(f"        {J:.2f}  {num(f(p, J))}  0" for J in J_GRID)
        return (
            f'  <table name="{name}" type="internal">\n'
            "    <tableData>\n"
            "                0     1\n"
            f"{rows}\n"
            "    </tableData>\n"
            "  </table>\n"
        )

    return (
        '<?xml version="1.0"?>\n'
        + HEADER.format(src=src)
        + '<propeller name="prop_damageable" version="1.1">\n'
        "  <!-- rotating inertia J_p + J_mot -->\n"
        f'  <ixx unit="KG*M2">{num(p["J_p"] + p["J_mot"])}</ixx>\n'
        f'  <diameter unit="M">{num(p["D_p"])}</diameter>\n'
        "  <numblades>2</numblades>\n"
        "  <gearratio>1</gearratio>\n"
        "  <!-- 'pitch' is the blade-damage level d: C(J, d) = (1 - d) C(J) -->\n"
        "  <minpitch>0</minpitch>\n"
        "  <maxpitch>1</maxpitch>\n"
        "  <constspeed>0</constspeed>\n"
        "  <!-- rows J, columns d; column d = 0 is the parameter file's cubic -->\n"
        + table("C_THRUST", ct)
        + table("C_POWER", cp)
        + "</propeller>\n"
    )


# --------------------------------------------------------------------------- systems


def render_all(p: AircraftParameters, name: str = DEFAULT_AIRCRAFT) -> dict[str, str]:
    """Every generated file, keyed by its path relative to ``aircraft/<name>/``."""
    src = f"aircraft/{name}/parameters.yaml"
    return {
        f"{name}.xml": render_aircraft(p, name, src),
        f"engine/{ENGINE_FILE}.xml": render_engine(src),
        f"engine/{PROP_FILE}.xml": render_propeller(p, src),
        "systems/autopilot.xml": render_autopilot(p, src),
        "systems/actuators.xml": render_actuators(p, src),
        "systems/motor.xml": render_motor(p, src),
    }


def build(name: str = DEFAULT_AIRCRAFT, *, root: Path | None = None, check: bool = False) -> list[Path]:
    """Write (or with ``check`` compare) the generated files; return those that differ.

    ``root`` holds one folder per aircraft (default: :func:`testbed.data.aircraft_dir`).
    """
    if root is None:
        from testbed.data import aircraft_dir

        root = aircraft_dir()
    folder = root / name
    params = load_parameters(folder / "parameters.yaml")
    stale = []
    for rel, text in render_all(params, name).items():
        path = folder / rel
        old = path.read_bytes() if path.exists() else None
        if old != text.encode("utf-8"):
            stale.append(path)
            if not check:
                path.parent.mkdir(parents=True, exist_ok=True)
                path.write_bytes(text.encode("utf-8"))
    return stale


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--aircraft", default=DEFAULT_AIRCRAFT)
    parser.add_argument("--check", action="store_true", help="only report files that are out of date")
    args = parser.parse_args(argv)
    stale = build(args.aircraft, check=args.check)
    for path in stale:
        print(f"{'out of date' if args.check else 'wrote'}: {path}")
    return 1 if (args.check and stale) else 0


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
