"""The one place that knows JSBSim property paths and units.

:class:`JSBSimAdapter` builds a fresh ``FGFDMExec`` for the generated aircraft, checks
once that every property the testbed reads or writes exists, and hands out cached
property nodes (a node read costs ~50 ns; a by-name ``fdm[...]`` lookup several times more).
Everything leaving the adapter is SI.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from pathlib import Path

import jsbsim

from testbed.errors import SimulationError
from testbed.signals.units import FT, K_PER_RANKINE, KGM3_PER_SLUGFT3, N_PER_LBF, PA_PER_PSF, W_PER_FTLBFPS

#: Raw per-sample reads: (key, JSBSim property, factor to SI). Order is the log row layout.
RAW_READS: tuple[tuple[str, str, float], ...] = (
    ("u", "velocities/u-fps", FT),
    ("v", "velocities/v-fps", FT),
    ("w", "velocities/w-fps", FT),
    ("p", "velocities/p-rad_sec", 1.0),
    ("q", "velocities/q-rad_sec", 1.0),
    ("r", "velocities/r-rad_sec", 1.0),
    ("phi", "attitude/phi-rad", 1.0),
    ("theta", "attitude/theta-rad", 1.0),
    ("psi", "attitude/psi-rad", 1.0),
    ("lat", "position/lat-geod-rad", 1.0),
    ("lon", "position/long-gc-rad", 1.0),
    ("z", "position/h-sl-meters", 1.0),
    ("V_a", "velocities/vt-fps", FT),
    ("alpha", "aero/alpha-rad", 1.0),
    ("beta", "aero/beta-rad", 1.0),
    ("wind_n", "atmosphere/total-wind-north-fps", FT),
    ("wind_e", "atmosphere/total-wind-east-fps", FT),
    ("wind_d", "atmosphere/total-wind-down-fps", FT),
    ("rho", "atmosphere/rho-slugs_ft3", KGM3_PER_SLUGFT3),
    ("P", "atmosphere/P-psf", PA_PER_PSF),
    ("T", "atmosphere/T-R", K_PER_RANKINE),
    ("Pt", "propulsion/pt-lbs_sqft", PA_PER_PSF),
    ("n_p", "motor/n-rps", 1.0),
    ("V_mot", "motor/V-V", 1.0),
    ("I_mot", "motor/I-A", 1.0),
    ("P_shaft", "motor/P-shaft-W", 1.0),
    ("thrust", "propulsion/engine[0]/thrust-lbs", N_PER_LBF),
    ("C_t", "propulsion/engine[0]/thrust-coefficient", 1.0),
    ("J_a", "propulsion/engine[0]/advance-ratio", 1.0),
    ("P_prop", "propulsion/engine[0]/propeller-power-ftlbps", W_PER_FTLBFPS),
    ("V_bat_oc", "battery/V-oc", 1.0),
    ("soc", "battery/soc", 1.0),
    ("I_bat", "battery/I-A", 1.0),
    ("delta_a", "fcs/aileron-pos-rad", 1.0),
    ("delta_e", "fcs/elevator-pos-rad", 1.0),
    ("delta_r", "fcs/rudder-pos-rad", 1.0),
    ("F_D", "forces/fwx-aero-lbs", N_PER_LBF),
    ("F_Y", "forces/fwy-aero-lbs", N_PER_LBF),
    ("F_L", "forces/fwz-aero-lbs", N_PER_LBF),
    ("f_x", "forces/fbx-total-lbs", N_PER_LBF),
    ("f_y", "forces/fby-total-lbs", N_PER_LBF),
    ("f_z", "forces/fbz-total-lbs", N_PER_LBF),
    ("delta_a_inp", "fcs/aileron-cmd-rad", 1.0),
    ("delta_e_inp", "fcs/elevator-cmd-rad", 1.0),
    ("delta_r_inp", "fcs/rudder-cmd-rad", 1.0),
    ("delta_t_inp", "fcs/throttle-cmd-norm", 1.0),
)
RAW_KEYS: tuple[str, ...] = tuple(k for k, _, _ in RAW_READS)
RAW_INDEX: dict[str, int] = {k: i for i, k in enumerate(RAW_KEYS)}
RAW_FACTORS: tuple[float, ...] = tuple(f for _, _, f in RAW_READS)

#: Writable hooks: key -> (property, factor from SI to JSBSim units).
WRITES: dict[str, tuple[str, float]] = {
    "airspeed_cmd": ("ap/airspeed-cmd-mps", 1.0),
    "altitude_cmd": ("ap/altitude-cmd-m", 1.0),
    "course_cmd": ("ap/course-cmd-rad", 1.0),
    "ap_enabled": ("ap/enabled", 1.0),
    "prop_damage": ("fault/prop-damage", 1.0),
    "motor_R_factor": ("fault/motor-R-factor", 1.0),
    "battery_R_factor": ("fault/battery-R-factor", 1.0),
    "battery_V_drop": ("fault/battery-V-drop", 1.0),
    "turb_type": ("atmosphere/turb-type", 1.0),
    "turb_w20": ("atmosphere/turbulence/milspec/windspeed_at_20ft_AGL-fps", 1.0 / FT),
    "turb_severity": ("atmosphere/turbulence/milspec/severity", 1.0),
    "random_seed": ("simulation/randomseed", 1.0),
}
for _s in ("aileron", "elevator", "rudder"):
    WRITES[f"{_s}_stuck"] = (f"fault/{_s}-stuck", 1.0)
    WRITES[f"{_s}_stuck_rad"] = (f"fault/{_s}-stuck-rad", 1.0)
    WRITES[f"{_s}_loss"] = (f"fault/{_s}-loss", 1.0)

#: Initial-condition properties: key -> (property, factor from SI).
IC: dict[str, tuple[str, float]] = {
    "altitude": ("ic/h-sl-ft", 1.0 / FT),
    "airspeed": ("ic/vt-fps", 1.0 / FT),
    "heading": ("ic/psi-true-rad", 1.0),
    "lat": ("ic/lat-geod-rad", 1.0),
    "lon": ("ic/long-gc-rad", 1.0),
    "alpha": ("ic/alpha-rad", 1.0),
    "gamma": ("ic/gamma-rad", 1.0),
}

#: Steady (mean) wind: air-mass velocity north, east, down [fps]. Turbulence adds on top
#: (``atmosphere/total-wind-*``). Set through :meth:`JSBSimAdapter.set_initial`, never by a
#: plain write before ``run_ic``: JSBSim's ``RunIC`` overwrites these with the initial
#: condition's own wind (see :meth:`JSBSimAdapter.run_ic`).
MEAN_WIND: tuple[str, str, str] = (
    "atmosphere/wind-north-fps",
    "atmosphere/wind-east-fps",
    "atmosphere/wind-down-fps",
)
#: Initial velocity over ground, NED [fps] (writable; keeps the attitude).
IC_GROUND_VELOCITY: tuple[str, str, str] = ("ic/vn-fps", "ic/ve-fps", "ic/vd-fps")

#: Milspec turbulence model index of ``atmosphere/turb-type``.
TURB_MILSPEC = 3

_quiet = False


def _existing(pm: jsbsim.FGPropertyManager, path: str) -> jsbsim.FGPropertyNode:
    """The node of a property known to exist (``get_node`` is typed optional)."""
    node = pm.get_node(path)
    assert node is not None
    return node


def _silence_jsbsim() -> None:
    global _quiet
    if not _quiet:
        jsbsim.FGJSBBase().debug_lvl = 0  # a static: silences every later FGFDMExec
        _quiet = True


class JSBSimAdapter:
    """A freshly loaded JSBSim model of ``aircraft`` with cached, checked property nodes.

    Parameters
    ----------
    aircraft
        Folder name under ``aircraft/`` (``engine/`` and ``systems/`` live inside it).
    dt
        Frame time step [s]. It is set *before* loading: JSBSim's PID, integrator and
        actuator components capture the time step when they are built.
    root
        Folder holding one sub-folder per aircraft (default: the packaged
        :func:`testbed.data.aircraft_dir`).

    Raises
    ------
    SimulationError
        If the model does not load or a property the testbed needs does not exist.
    """

    def __init__(self, aircraft: str, dt: float, *, root: Path | None = None) -> None:
        _silence_jsbsim()
        if root is None:
            from testbed.data import aircraft_dir

            root = aircraft_dir()
        folder = root / aircraft
        if not (folder / f"{aircraft}.xml").is_file():
            raise SimulationError(f"{folder / (aircraft + '.xml')}: JSBSim aircraft file not found")
        self.fdm = jsbsim.FGFDMExec(str(root.parent), None)
        self.fdm.set_aircraft_path(str(root))
        self.fdm.set_dt(dt)
        try:
            ok = self.fdm.load_model(aircraft)
        except Exception as exc:  # JSBSim raises its own exception types
            raise SimulationError(f"{folder}: JSBSim could not load '{aircraft}': {exc}") from exc
        if not ok:
            raise SimulationError(f"{folder}: JSBSim could not load '{aircraft}'")
        self.dt = dt
        self.aircraft = aircraft
        pm = self.fdm.get_property_manager()
        written = (
            [p for p, _ in WRITES.values()] + [p for p, _ in IC.values()] + [*MEAN_WIND, *IC_GROUND_VELOCITY]
        )
        missing = [p for p in [p for _, p, _ in RAW_READS] + written if not pm.hasNode(p)]
        if missing:
            raise SimulationError(f"{folder}: JSBSim model lacks properties: {', '.join(missing)}")
        # JSBSim silently ignores a write to a read-only property (e.g. ic/vw-north-fps)
        read_only = [p for p in written if not _existing(pm, p).get_attribute(jsbsim.Attribute.WRITE)]
        if read_only:
            raise SimulationError(f"{folder}: JSBSim properties are read-only: {', '.join(read_only)}")
        self._pm = pm
        self.read_nodes = [_existing(pm, p) for _, p, _ in RAW_READS]
        self._wind_nodes = [_existing(pm, p) for p in MEAN_WIND]
        self.wind: tuple[float, float, float] = (0.0, 0.0, 0.0)

    def node(self, path: str) -> jsbsim.FGPropertyNode:
        """A cached node for an arbitrary, existing property (SimulationError otherwise)."""
        if not self._pm.hasNode(path):
            raise SimulationError(f"JSBSim model '{self.aircraft}' has no property '{path}'")
        return _existing(self._pm, path)

    def writer(self, key: str) -> Callable[[float], object]:
        """A fast setter taking an SI value for one of :data:`WRITES`."""
        path, factor = WRITES[key]
        set_value = _existing(self._pm, path).set_double_value
        if factor == 1.0:
            return set_value
        return lambda x: set_value(x * factor)

    def write(self, key: str, value: float) -> None:
        """Write one SI value to a :data:`WRITES` hook."""
        self.writer(key)(value)

    def read(self, path: str) -> float:
        """Read any property by path (slow path, for set-up and tests)."""
        return self.node(path).get_double_value()

    def set_initial(self, *, wind: tuple[float, float, float] = (0.0, 0.0, 0.0), **values: float) -> None:
        """Set the initial conditions (SI; keys of :data:`IC`) in a steady ``wind``.

        ``airspeed``, ``alpha`` and ``gamma`` are relative to the air mass; ``wind`` is its
        velocity (north, east, down) [m/s, towards], held for the whole flight.

        JSBSim 1.3's initial condition cannot carry this wind: ``ic/vw-north|east|down-fps``
        are read-only, and ``RunIC`` copies the IC's wind (defined there as air-relative
        minus ground velocity) into ``FGWinds`` (where it is ground minus air-relative
        velocity) without changing its sign. So the IC here is set up in still air and
        then given the ground velocity ``air + wind`` (attitude kept); the wind itself is
        written to ``atmosphere/wind-*-fps`` after ``RunIC``. Call once per flight, with
        every initial value.
        """
        for key, value in values.items():
            path, factor = IC[key]
            _existing(self._pm, path).set_double_value(value * factor)
        self.wind = (float(wind[0]), float(wind[1]), float(wind[2]))
        if any(self.wind):
            for path, w in zip(IC_GROUND_VELOCITY, self.wind, strict=True):
                node = _existing(self._pm, path)
                node.set_double_value(node.get_double_value() + w / FT)
        self._apply_wind()

    def _apply_wind(self) -> None:
        for node, w in zip(self._wind_nodes, self.wind, strict=True):
            node.set_double_value(w / FT)

    def run_ic(self) -> None:
        """Apply the initial conditions and the steady wind.

        JSBSim trim is not used (it fails for this class). ``RunIC`` resets the mean wind
        (``atmosphere/wind-*``) to the initial condition's wind, so it is written again
        afterwards. Every other property written before (turbulence model, severity and
        intensity, ``simulation/randomseed``, the ``fault/*`` hooks, autopilot references)
        keeps its value; ``propulsion/engine[0]/blade-angle`` follows ``fault/prop-damage``
        from the motor system, which ``RunIC`` runs once.

        The first frame then sees the wind; its integrator history still holds the
        still-air accelerations of ``RunIC`` (a one-frame transient, well inside the
        warm-up). JSBSim's own ``reset_to_initial_conditions`` is not used: it also zeroes
        the mean wind and puts every ``<property value=...>`` hook (``fault/*``, ``ap/*``)
        back to its XML default, so each flight gets a fresh instance instead.
        """
        try:
            ok = self.fdm.run_ic()
        except Exception as exc:
            raise SimulationError(f"JSBSim run_ic failed: {exc}") from exc
        if ok is False:
            raise SimulationError("JSBSim run_ic failed")
        self._apply_wind()

    @property
    def mass(self) -> float:
        """Current mass [kg]."""
        from testbed.signals.units import KG_PER_SLUG

        return self.read("inertia/mass-slugs") * KG_PER_SLUG

    @property
    def sim_time(self) -> float:
        return self.fdm.get_sim_time()


def seed_for_jsbsim(entropy: int) -> int:
    """Map a 128-bit seed word to JSBSim's ``int`` random seed (positive, < 2**31)."""
    return int(entropy % (2**31 - 1)) + 1


def frames_per_sample(dt: float, log_rate: float) -> int:
    """Number of frames per log sample; SimulationError unless it is a whole number."""
    ratio = 1.0 / (dt * log_rate)
    k = round(ratio)
    if k < 1 or not math.isclose(ratio, k, rel_tol=0, abs_tol=1e-9):
        raise SimulationError(
            f"log_rate {log_rate:g} Hz is not an integer divisor of the frame rate {1 / dt:g} Hz"
        )
    return k
