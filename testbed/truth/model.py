"""The truth model: a JSBSim flight, closed loop, with faults, sensors and a flight log.

Gymnasium-like protocol::

    model = TruthModel(config)
    obs, info = model.reset(seed=7)       # fresh JSBSim instance, warm-up, sample 0
    obs, terminated, truncated, info = model.step({"altitude": 120.0})  # one log interval
    log = model.run()                     # ... to the end (or ``until``); a FlightLog
    model.close()

``step`` returns the sensor sample of the new log instant (``observation``: every measured
channel and every input the FDI system knows, by name) and optionally takes autopilot
commands (``airspeed`` [m/s], ``altitude`` [m], ``heading`` [rad]) that act from the next
frame on, so an on-board FDI system can run inside the flight loop and a controller can
react to its alarms. The observations equal the batch log's sensors sample for sample
(:class:`~testbed.truth.sensors.base.SensorStream` draws the same noise from the same
seeds). ``terminated`` means the flight diverged, ``truncated`` that the configured end is
reached.

Per log interval the Python side only (1) applies the scheduled events whose sample has
come (mission commands, physical-fault property values, both precomputed), (2) runs the
JSBSim frames, (3) reads one row of cached property nodes into a preallocated array and
(4) checks for divergence with a few comparisons. The autopilot, servos, battery, ESC
and motor run inside JSBSim. Derived truth, sensors (vectorised noise, drawn for the
whole flight) and the fault ground truth are computed from the array afterwards by
:meth:`TruthModel.flight_log`; :meth:`TruthModel.step` computes the newest sample of each
sensor as it goes.

Timing convention: the row of sample k holds the state at ``t_k = k / log_rate`` on the
log clock (0 = end of the warm-up). An event of sample k is written right after row k is
recorded, so it acts from the next frame on; the fault ground truth at sample k says
whether the fault is present from ``t_k``.
"""

from __future__ import annotations

import math
import struct
import time
import zlib
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, NamedTuple, cast

import numpy as np

from fdi.errors import did_you_mean
from testbed.errors import SimulationError
from testbed.signals.units import FT

from .adapter import RAW_FACTORS, RAW_INDEX, RAW_KEYS, TURB_MILSPEC, WRITES, JSBSimAdapter, seed_for_jsbsim
from .autopilot import (
    COMMAND_HOOKS,
    GUIDANCE_RATE,
    Event,
    WaypointGuidance,
    command_events,
    initial_commands,
    sample_index,
)
from .config import TruthConfig, fault_channels
from .faults import PhysicalFault, SensorFault, build_fault
from .log import Divergence, FaultTrace, FlightLog, Signals, Timings
from .parameters import AircraftParameters, load_parameters, parameters_path
from .sensors import SENSOR_TYPES
from .sensors.base import SensorStream

if TYPE_CHECKING:
    from typing_extensions import Buffer

#: Healthy value of every physical-fault hook.
HOOK_BASE = {k: 0.0 for k in WRITES}
HOOK_BASE.update(motor_R_factor=1.0, battery_R_factor=1.0)
#: Range of each physical-fault hook after summing the faults' increments.
HOOK_RANGE = {"prop_damage": (0.0, 0.99), "motor_R_factor": (0.05, 100.0), "battery_R_factor": (0.05, 100.0)}
for _s in ("aileron", "elevator", "rudder"):
    HOOK_RANGE[f"{_s}_stuck"] = (0.0, 1.0)
    HOOK_RANGE[f"{_s}_loss"] = (0.0, 1.0)

INPUT_KEYS = ("delta_a_inp", "delta_e_inp", "delta_r_inp", "delta_t_inp")
COMMAND_KEYS = {"airspeed_cmd": "V_a_cmd", "altitude_cmd": "z_cmd", "course_cmd": "chi_cmd"}


@dataclass(frozen=True)
class StepInfo:
    """Where a step left the flight."""

    time: float  #: log time of the newest sample [s]
    index: int  #: its index
    divergence: Divergence | None  #: why the flight stopped, when it diverged


class StepResult(NamedTuple):
    """What :meth:`TruthModel.step` returns (Gymnasium's step without a reward)."""

    observation: dict[str, float]  #: measured channels and inputs at the new sample
    terminated: bool  #: the flight diverged
    truncated: bool  #: the configured end of the flight is reached
    info: StepInfo

    @property
    def time(self) -> float:
        return self.info.time

    @property
    def index(self) -> int:  # type: ignore[override]  # shadows tuple.index on purpose: the sample index
        return self.info.index

    @property
    def divergence(self) -> Divergence | None:
        return self.info.divergence

    @property
    def done(self) -> bool:
        """The flight goes no further (diverged or at its end)."""
        return self.terminated or self.truncated


class ResetResult(NamedTuple):
    """What :meth:`TruthModel.reset` returns: sample 0 (Gymnasium's ``obs, info``)."""

    observation: dict[str, float]
    info: StepInfo

    @property
    def time(self) -> float:
        return self.info.time

    @property
    def index(self) -> int:  # type: ignore[override]  # shadows tuple.index on purpose: the sample index
        return self.info.index


def _copier(set_value: Callable[[float], object], get: Callable[[], float]) -> Callable[[float], object]:
    """A scheduled setter that ignores its value and writes ``get()`` (a stuck surface's hold)."""
    return lambda _v: set_value(get())


def _stream(seed: int, *key: int) -> np.random.SeedSequence:
    return np.random.SeedSequence(seed, spawn_key=key)


def _name_key(name: str) -> int:
    return zlib.crc32(name.encode("utf-8"))


def _wrap(a: np.ndarray) -> np.ndarray:
    """Wrap angles to (-pi, pi]."""
    return np.angle(np.exp(1j * a))


@dataclass
class _Pending:
    """Onset sample of a sustained divergence condition (stall, loss of airspeed)."""

    stall: int | None = None
    slow: int | None = None


class TruthModel:
    """A closed-loop JSBSim flight of the configured aircraft (see the module docstring).

    Parameters
    ----------
    config
        The validated flight configuration.
    params
        Aircraft parameters; read from ``aircraft/<config.aircraft>/parameters.yaml`` by
        default (the same file the JSBSim XML is generated from).
    """

    def __init__(self, config: TruthConfig, *, params: AircraftParameters | None = None) -> None:
        self.config = config
        self.params = params if params is not None else load_parameters(parameters_path(config.aircraft))
        self._faults = [build_fault(f) for f in config.faults]
        self._sensors = {s.name: SENSOR_TYPES[s.name](s, self.params) for s in config.sensors}
        self._adapter: JSBSimAdapter | None = None
        self._seed: int | None = None
        self._k = -1
        self._divergence: Divergence | None = None

    # ------------------------------------------------------------------ protocol
    def reset(self, *, seed: int | None = None, options: Mapping[str, object] | None = None) -> ResetResult:
        """Start a new flight: fresh JSBSim instance, initial state, warm-up, sample 0.

        ``seed`` fixes every random draw (JSBSim turbulence, sensor noise, fault noise);
        without one a fresh seed is drawn from the OS and recorded in the log. ``options``
        is accepted for the Gymnasium protocol; no option is defined yet.
        """
        if options:
            raise SimulationError(f"reset: unknown options {sorted(options)}")
        t0 = time.perf_counter()
        cfg = self.config
        if seed is None:
            seed = int(np.random.SeedSequence().entropy)  # type: ignore[arg-type]
        if not isinstance(seed, (int, np.integer)) or seed < 0:
            raise SimulationError(f"seed must be a non-negative integer, got {seed!r}")
        self.close()
        self._seed = int(seed)
        ad = self._adapter = JSBSimAdapter(cfg.aircraft, cfg.dt)
        p = self.params
        ini = cfg.initial
        lat = p["lat0"] if ini.lat is None else ini.lat
        lon = p["lon0"] if ini.lon is None else ini.lon
        alpha0 = self._trim_alpha(ini.altitude, ini.airspeed)
        ad.set_initial(
            altitude=ini.altitude,
            airspeed=ini.airspeed,
            heading=ini.heading,
            lat=lat,
            lon=lon,
            alpha=alpha0,
            gamma=0.0,
            wind=(cfg.wind.north, cfg.wind.east, cfg.wind.down),
        )
        w20, severity = cfg.turbulence.resolved
        if cfg.turbulence.enabled:
            ad.write("turb_type", TURB_MILSPEC)
            ad.write("turb_w20", w20)
            ad.write("turb_severity", severity)
        ad.write("random_seed", seed_for_jsbsim(int(_stream(self._seed, 0).generate_state(1)[0])))
        for key, value in initial_commands(cfg).items():
            ad.write(key, value)
        ad.run_ic()
        self._mass = ad.mass
        self._home = (lat, lon)

        n = cfg.n_samples
        self._buf = np.empty((n, len(RAW_KEYS)))
        self._fault_time = np.arange(n) / cfg.log_rate
        self._schedule = self._build_schedule()
        self._ev = 0
        # (sample, hook, value) of every reference change; -1 marks the warm-up references
        self._applied: list[tuple[int, str, float]] = [(-1, k, v) for k, v in initial_commands(cfg).items()]
        self._guidance = self._build_guidance(lat, lon)
        self._pending = _Pending()
        self._divergence = None
        t1 = time.perf_counter()

        run = ad.fdm.run
        for _ in range(round(cfg.warmup / cfg.dt)):
            run()
        t2 = time.perf_counter()
        self._k = 0
        self._record(0)
        self._timing = {"setup": t1 - t0, "warmup": t2 - t1, "flight": 0.0, "post": 0.0}
        self._streams: dict[str, SensorStream] | None = None
        self._rows: dict[int, dict[str, np.ndarray]] = {}
        if self._divergence is None:
            self._apply_events(0)
        return ResetResult(self.observation(), StepInfo(0.0, 0, self._divergence))

    def step(self, action: Mapping[str, float] | None = None) -> StepResult:
        """Apply ``action`` (autopilot commands, from the next frame on), advance one log
        interval, record the new sample and return its observation.

        ``action`` maps ``airspeed`` [m/s], ``altitude`` [m] and ``heading`` [rad] (course
        over ground; waypoint guidance, when active, overrides it at its next update) to new
        references. At the end of the flight, or after a divergence, the flight stays where
        it is and the same sample is returned.

        Raises
        ------
        SimulationError
            Before :meth:`reset`, or for an unknown or non-finite command.
        """
        self._require_running()
        if action:
            self._command(action)
        last = self.config.n_samples - 1
        if self._divergence is None and self._k < last:
            self._advance(self._k + 1)
        k = self._k
        info = StepInfo(k / self.config.log_rate, k, self._divergence)
        return StepResult(self.observation(), self._divergence is not None, k >= last, info)

    def observation(self) -> dict[str, float]:
        """The newest sample of every measured channel and input, as the log will hold it."""
        self._require_running()
        k = self._k
        if self._streams is None:
            self._streams = {
                name: SensorStream(
                    self._sensors[name], self.config.log_rate, self.config.duration, rng, faults
                )
                for name, (rng, faults) in self._sensor_draws().items()
            }
        out: dict[str, float] = {}
        for stream in self._streams.values():
            out.update(stream.at(k, self._truth_row))
        raw = self._buf[k]
        for key in INPUT_KEYS:
            out[key] = float(raw[RAW_INDEX[key]] * RAW_FACTORS[RAW_INDEX[key]])
        return out

    def _truth_row(self, i: int) -> dict[str, np.ndarray]:
        """Derived truth of log row ``i`` as one-element arrays (cached while it is needed)."""
        row = self._rows.get(i)
        if row is None:
            raw = np.multiply(self._buf[i : i + 1].T, np.asarray(RAW_FACTORS)[:, None], order="C")
            row = self._rows[i] = self._derive_truth({key: raw[j] for j, key in enumerate(RAW_KEYS)})
            if len(self._rows) > 4096:  # rows a delayed sensor may still read stay
                for old in sorted(self._rows)[:2048]:
                    del self._rows[old]
        return row

    def _command(self, action: Mapping[str, float]) -> None:
        for field, value in action.items():
            hook = COMMAND_HOOKS.get(field)
            if hook is None:
                raise SimulationError(
                    f"unknown command '{field}'{did_you_mean(str(field), COMMAND_HOOKS)}; allowed: "
                    f"{', '.join(COMMAND_HOOKS)}"
                )
            x = float(value)
            if not math.isfinite(x):
                raise SimulationError(f"command '{field}' must be finite, got {value!r}")
            assert self._adapter is not None
            self._adapter.writer(hook)(x)
            self._applied.append((self._k, hook, x))

    def run(self, until: float | None = None) -> FlightLog:
        """Fly to ``until`` [s] (default: the end of the flight) and return the log so far."""
        self._require_running()
        n = self.config.n_samples
        k_stop = n - 1 if until is None else min(n - 1, sample_index(until, self.config.log_rate))
        if self._divergence is None and k_stop > self._k:
            self._advance(k_stop)
        return self.flight_log()

    def close(self) -> None:
        """Release the JSBSim instance."""
        self._adapter = None

    def __enter__(self) -> TruthModel:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    @property
    def time(self) -> float:
        """Log time of the newest sample [s]."""
        return self._k / self.config.log_rate

    @property
    def seed(self) -> int | None:
        return self._seed

    @property
    def adapter(self) -> JSBSimAdapter:
        """The live JSBSim adapter (for inspection and tests)."""
        self._require_running()
        assert self._adapter is not None
        return self._adapter

    # ------------------------------------------------------------------ set-up helpers
    def _require_running(self) -> None:
        if self._adapter is None or self._k < 0:
            raise SimulationError("call reset() before step() or run()")

    def _trim_alpha(self, altitude: float, airspeed: float) -> float:
        p = self.params
        T = p["T0"] + p["L0"] * altitude
        P = p["P0"] * (p["T0"] / T) ** (p["g0"] * p["M0"] / (p["R_star"] * p["L0"]))
        rho = P * p["M0"] / (p["R_star"] * T)
        CL = 2 * p["m0"] * p["g0"] / (rho * airspeed**2 * p["S"])
        return (CL - p["C_L_0"]) / p["C_L_alpha"]

    def _build_schedule(self) -> list[tuple[int, int, Callable[[float], object], float, str]]:
        """Every precomputed write: (sample, order, setter, value, hook), sorted."""
        cfg = self.config
        ad = self._adapter
        assert ad is not None
        t = self._fault_time
        events: list[Event] = list(command_events(cfg))
        totals: dict[str, np.ndarray] = {}
        holds: dict[str, str] = {}
        for f in self._faults:
            if isinstance(f, PhysicalFault):
                for hook, inc in f.increments(t).items():
                    if hook.endswith("_stuck_rad"):
                        totals[hook] = inc  # a position, not an increment
                    else:
                        totals[hook] = totals.get(hook, 0.0) + inc
                holds.update(f.hold_hooks())
        for hook, arr in totals.items():
            values = arr if hook.endswith("_stuck_rad") else HOOK_BASE[hook] + arr
            lo, hi = HOOK_RANGE.get(hook, (-np.inf, np.inf))
            values = np.clip(values, lo, hi)
            prev = np.concatenate(([HOOK_BASE[hook]], values[:-1]))
            for k in np.flatnonzero(values != prev):
                events.append(Event(int(k), hook, float(values[k]), order=1))
        out: list[tuple[int, int, Callable[[float], object], float, str]] = []
        for e in events:
            out.append((e.index, e.order, ad.writer(e.key), e.value, e.key))
        # "stuck where it is": copy the surface position at each onset, before the flag
        for hook, prop in holds.items():
            flag = hook.replace("_stuck_rad", "_stuck")
            flags = totals.get(flag)
            if flags is None:
                continue
            onsets = np.flatnonzero((flags > 0.5) & (np.concatenate(([0.0], flags[:-1])) <= 0.5))
            node = ad.node(prop)
            set_hold = ad.writer(hook)
            for k in onsets:
                out.append((int(k), 0, _copier(set_hold, node.get_double_value), 0.0, hook))
        out.sort(key=lambda e: (e[0], e[1]))
        return out

    def _build_guidance(self, lat: float, lon: float) -> WaypointGuidance | None:
        m = self.config.mission
        if not m.waypoints:
            return None
        p = self.params
        g = WaypointGuidance(m, lat0=p["lat0"], lon0=p["lon0"], R_M=p["R_M"], R_N=p["R_N"])
        self._guidance_every = max(1, round(self.config.log_rate / GUIDANCE_RATE))
        self._guidance_start = sample_index(m.waypoint_start, self.config.log_rate)
        self._set_course = self.adapter_writer("course_cmd")
        self._set_altitude = self.adapter_writer("altitude_cmd")
        return g

    def adapter_writer(self, key: str) -> Callable[[float], object]:
        assert self._adapter is not None
        return self._adapter.writer(key)

    # ------------------------------------------------------------------ the loop
    def _apply_events(self, k: int) -> None:
        sched = self._schedule
        i = self._ev
        applied = self._applied
        while i < len(sched) and sched[i][0] <= k:
            _, _, setter, value, key = sched[i]
            setter(value)
            if key in COMMAND_KEYS:
                applied.append((k, key, value))
            i += 1
        self._ev = i
        g = self._guidance
        if g is not None and k >= self._guidance_start and k % self._guidance_every == 0:
            row = self._buf[k]
            cmd = g.update(row[RAW_INDEX["lat"]], row[RAW_INDEX["lon"]], row[RAW_INDEX["z"]])
            if cmd is not None:
                course, altitude = cmd
                self._set_course(course)
                applied.append((k, "course_cmd", course))
                if altitude is not None:
                    self._set_altitude(altitude)
                    applied.append((k, "altitude_cmd", altitude))

    def _advance(self, k_stop: int) -> None:
        """Run log intervals until sample ``k_stop`` is recorded (or the flight diverges)."""
        assert self._adapter is not None
        t0 = time.perf_counter()
        run = self._adapter.fdm.run
        nodes = self._adapter.read_nodes
        gdv = type(nodes[0]).get_double_value
        width = len(nodes) * 8
        pack = struct.Struct(f"{len(nodes)}d").pack_into
        # rows are packed straight into the array (numpy types its buffer for Python >= 3.12 only)
        raw = memoryview(cast("Buffer", self._buf)).cast("B")
        fps = self.config.frames_per_sample
        sched = self._schedule
        n_sched = len(sched)
        guidance = self._guidance is not None
        lim = self.config.limits
        zg = lim.ground_elevation
        amax = lim.alpha_max
        vmin = lim.airspeed_min / FT
        pmax, tmax = lim.phi_max, lim.theta_max
        iz, ia, iv, ip, it = (RAW_INDEX[k] for k in ("z", "alpha", "V_a", "phi", "theta"))
        pending = self._pending
        k = self._k
        frames = range(fps)
        while k < k_stop:
            for _ in frames:
                run()
            k += 1
            row = tuple(map(gdv, nodes))
            pack(raw, k * width, *row)
            z, a, va, phi, th = row[iz], row[ia], row[iv], row[ip], row[it]
            if not (zg < z and -amax < a < amax and va > vmin and -pmax < phi < pmax and -tmax < th < tmax):
                if self._check(k, row):
                    break
            elif pending.stall is not None or pending.slow is not None:
                pending.stall = pending.slow = None
            if (self._ev < n_sched and sched[self._ev][0] <= k) or guidance:
                self._apply_events(k)
        self._k = k
        self._timing["flight"] += time.perf_counter() - t0

    def _record(self, k: int) -> None:
        assert self._adapter is not None
        nodes = self._adapter.read_nodes
        self._buf[k] = [n.get_double_value() for n in nodes]
        self._check(k, list(self._buf[k]))

    def _check(self, k: int, row: Sequence[float]) -> bool:
        """Full divergence diagnosis of sample k; True (and the flight stops) if diverged."""
        lim = self.config.limits
        rate = self.config.log_rate
        z, a, va, phi, th = (row[RAW_INDEX[n]] for n in ("z", "alpha", "V_a", "phi", "theta"))
        va *= FT
        pending = self._pending
        reason = None
        onset = k
        if not all(math.isfinite(x) for x in row):
            bad = [RAW_KEYS[i] for i, x in enumerate(row) if not math.isfinite(x)]
            reason = f"non-finite state ({', '.join(bad[:5])})"
        elif z <= lim.ground_elevation:
            reason = f"ground impact (z = {z:.1f} m, ground at {lim.ground_elevation:g} m)"
        elif abs(phi) >= lim.phi_max or abs(th) >= lim.theta_max:
            reason = f"loss of control (phi = {phi:.2f} rad, theta = {th:.2f} rad)"
        else:
            if abs(a) >= lim.alpha_max:
                pending.stall = k if pending.stall is None else pending.stall
                if (k - pending.stall) / rate >= lim.stall_time:
                    onset = pending.stall
                    reason = f"stall (|alpha| > {lim.alpha_max:.3f} rad for {lim.stall_time:g} s)"
            else:
                pending.stall = None
            if reason is None and va <= lim.airspeed_min:
                pending.slow = k if pending.slow is None else pending.slow
                if (k - pending.slow) / rate >= lim.airspeed_time:
                    onset = pending.slow
                    reason = f"loss of airspeed (V_a < {lim.airspeed_min:g} m/s for {lim.airspeed_time:g} s)"
            elif va > lim.airspeed_min:
                pending.slow = None
        if reason is None:
            return False
        self._k = k
        self._divergence = Divergence(time=onset / rate, reason=reason, index=onset)
        if self.config.raise_on_divergence:
            raise SimulationError(f"truth flight (seed {self._seed}) {self._divergence}")
        return True

    # ------------------------------------------------------------------ the log
    def flight_log(self) -> FlightLog:
        """The log up to the newest sample (derived truth, sensors and faults included)."""
        self._require_running()
        t0 = time.perf_counter()
        cfg = self.config
        n = self._k + 1
        # one scaled, transposed copy: every raw channel becomes a contiguous row
        raw = np.multiply(self._buf[:n].T, np.asarray(RAW_FACTORS)[:, None], order="C")
        col = {key: raw[i] for i, key in enumerate(RAW_KEYS)}
        truth = self._derive_truth(col)
        inputs = {k: col[k] for k in INPUT_KEYS}
        commands = self._command_arrays(n)
        sensors, biases = self._measure(truth, n)
        t_log = np.arange(n) / cfg.log_rate
        traces = tuple(FaultTrace(spec=f, active=f.active(t_log), value=f.value(t_log)) for f in cfg.faults)
        for tr in traces:
            tr.active.setflags(write=False)
            tr.value.setflags(write=False)
        self._timing["post"] = time.perf_counter() - t0
        tm = self._timing
        timings = Timings(
            setup=tm["setup"],
            warmup=tm["warmup"],
            flight=tm["flight"],
            post=tm["post"],
            sim_time=cfg.warmup + (n - 1) / cfg.log_rate,
            frames=round(cfg.warmup / cfg.dt) + (n - 1) * cfg.frames_per_sample,
        )
        assert self._seed is not None
        return FlightLog(
            time=t_log,
            truth=Signals("truth", truth),
            sensors=Signals("sensor", sensors),
            inputs=Signals("input", inputs),
            commands=Signals("command", commands),
            faults=traces,
            config=cfg,
            seed=self._seed,
            timings=timings,
            divergence=self._divergence,
            sensor_biases=biases,
        )

    def _derive_truth(self, c: dict[str, np.ndarray]) -> dict[str, np.ndarray]:
        p = self.params
        phi, th, psi = c["phi"], c["theta"], c["psi"]
        cf, sf, ct, st, cp, sp = np.cos(phi), np.sin(phi), np.cos(th), np.sin(th), np.cos(psi), np.sin(psi)
        u, v, w = c["u"], c["v"], c["w"]
        v_n = ct * cp * u + (sf * st * cp - cf * sp) * v + (cf * st * cp + sf * sp) * w
        v_e = ct * sp * u + (sf * st * sp + cf * cp) * v + (cf * st * sp - sf * cp) * w
        v_d = -st * u + sf * ct * v + cf * ct * w
        V_g = np.hypot(v_n, v_e)
        n_p = c["n_p"]
        omega = 2 * np.pi * n_p
        D = p["D_p"]
        with np.errstate(divide="ignore", invalid="ignore"):
            torque = np.where(omega > 1e-6, c["P_prop"] / omega, 0.0)
            C_p = np.where(n_p > 1e-6, c["P_prop"] / (c["rho"] * n_p**3 * D**5), 0.0)
        m = np.full(len(u), self._mass)
        z = c["z"]
        t = {
            "u": u,
            "v": v,
            "w": w,
            "p": c["p"],
            "q": c["q"],
            "r": c["r"],
            "phi": phi,
            "theta": th,
            "psi": _wrap(psi),
            "lat": c["lat"],
            "lon": c["lon"],
            "z": z,
            "h": p["r0"] * z / (p["r0"] + z),
            "v_n": v_n,
            "v_e": v_e,
            "v_d": v_d,
            "V_a": c["V_a"],
            "alpha": c["alpha"],
            "beta": c["beta"],
            "V_g": V_g,
            "chi": np.arctan2(v_e, v_n),
            "gamma": np.arctan2(-v_d, V_g),
            "wind_n": c["wind_n"],
            "wind_e": c["wind_e"],
            "wind_d": c["wind_d"],
            "rho": c["rho"],
            "P": c["P"],
            "T": c["T"],
            "Pt": c["Pt"],
            "n_p": n_p,
            "omega_p": omega,
            "V_mot": c["V_mot"],
            "I_mot": c["I_mot"],
            "E_i": n_p / p["K_v"],
            "P_shaft": c["P_shaft"],
            "P_elec": c["V_mot"] * c["I_mot"],
            "P_prop": c["P_prop"],
            "thrust": c["thrust"],
            "torque_p": torque,
            "C_t": c["C_t"],
            "C_p": C_p,
            "J_a": c["J_a"],
            "V_bat_oc": c["V_bat_oc"],
            "I_bat": c["I_bat"],
            "soc": c["soc"],
            "delta_a": c["delta_a"],
            "delta_e": c["delta_e"],
            "delta_r": c["delta_r"],
            "delta_t": np.clip(c["delta_t_inp"], 0.0, 1.0),
            "F_D": c["F_D"],
            "F_Y": c["F_Y"],
            "F_L": c["F_L"],
            "a_x": c["f_x"] / m,
            "a_y": c["f_y"] / m,
            "a_z": c["f_z"] / m,
            "m": m,
        }
        return t

    def _command_arrays(self, n: int) -> dict[str, np.ndarray]:
        out = {name: np.empty(n) for name in COMMAND_KEYS.values()}
        by_key: dict[str, list[tuple[int, float]]] = {k: [] for k in COMMAND_KEYS}
        for k, key, value in self._applied:
            by_key[key].append((k, value))
        for key, name in COMMAND_KEYS.items():
            arr = out[name]
            changes = by_key[key]
            for k, value in changes:
                # a reference written after sample k acts from sample k + 1 on
                arr[min(n, k + 1) :] = value
        return out

    def _sensor_draws(
        self,
    ) -> dict[str, tuple[np.random.Generator, list[tuple[str, SensorFault, np.random.Generator]]]]:
        """Each sensor's noise generator and its faults (channel, fault, generator), seeded
        from the flight's seed: one stream per sensor and one per fault and channel."""
        assert self._seed is not None
        per_sensor: dict[str, list[tuple[str, SensorFault, np.random.Generator]]] = {
            s: [] for s in self._sensors
        }
        for i, f in enumerate(self._faults):
            if isinstance(f, SensorFault):
                target = fault_channels(f.spec)
                assert target is not None
                sensor, channels = target
                for ch in channels:
                    rng = np.random.default_rng(_stream(self._seed, 2, i, _name_key(ch)))
                    per_sensor[sensor].append((ch, f, rng))
        return {
            name: (np.random.default_rng(_stream(self._seed, 1, _name_key(name))), per_sensor[name])
            for name in self._sensors
        }

    def _measure(
        self, truth: dict[str, np.ndarray], n: int
    ) -> tuple[dict[str, np.ndarray], dict[str, float]]:
        cfg = self.config
        out: dict[str, np.ndarray] = {}
        biases: dict[str, float] = {}
        for name, (rng, faults) in self._sensor_draws().items():
            sensor = self._sensors[name]
            values, b = sensor.measure(truth, cfg.log_rate, cfg.duration, n, rng, faults)
            out.update(values)
            biases.update({f"{name}.{term}": v for term, v in b.items()})
        return out, biases
