"""Python glue of the XML autopilot: mission schedule and waypoint guidance.

The control loops themselves run inside JSBSim (``systems/autopilot.xml``, see
:mod:`testbed.truth.build_aircraft`); Python only changes their references:

* timed :class:`~testbed.truth.config.Command` entries become events on the log clock;
* waypoint following sets the course reference towards the active waypoint at
  :data:`GUIDANCE_RATE` and advances through the list.

Positions are local north/east of the home point on the parameter file's radii of
curvature, n = (R_M + z) sin(lat - lat0), e = (R_N + z) cos(lat) sin(lon - lon0) (the paper's
Earth equations, with the cos(lat) factor that its garbled east-position cell omits).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from .config import Mission, TruthConfig

#: Waypoint guidance update rate [Hz].
GUIDANCE_RATE = 10.0

#: Command field -> adapter write hook.
COMMAND_HOOKS = {"airspeed": "airspeed_cmd", "altitude": "altitude_cmd", "heading": "course_cmd"}


@dataclass(frozen=True)
class Event:
    """Write ``value`` to hook ``key`` at log sample ``index`` (before the next frames)."""

    index: int
    key: str
    value: float
    order: int = 0  #: tie-break among events of one sample (lower first)


def sample_index(t: float, log_rate: float) -> int:
    """First log sample at or after time ``t``."""
    return math.ceil(t * log_rate - 1e-9)


def initial_commands(config: TruthConfig) -> dict[str, float]:
    """References flown during the warm-up: hold the initial state."""
    ini = config.initial
    return {"airspeed_cmd": ini.airspeed, "altitude_cmd": ini.altitude, "course_cmd": ini.heading}


def command_events(config: TruthConfig) -> list[Event]:
    """Events of the timed mission commands."""
    m = config.mission
    out = []
    for c in m.commands:
        k = sample_index(c.time, config.log_rate)
        for field_name, hook in COMMAND_HOOKS.items():
            value = getattr(c, field_name)
            if value is None:
                continue
            if field_name == "heading" and m.waypoints and c.time >= m.waypoint_start:
                continue  # the waypoint guidance owns the course
            out.append(Event(k, hook, float(value)))
    return out


class WaypointGuidance:
    """Course (and optional altitude) references towards the active waypoint."""

    def __init__(self, mission: Mission, *, lat0: float, lon0: float, R_M: float, R_N: float) -> None:
        self.mission = mission
        self.lat0, self.lon0, self.R_M, self.R_N = lat0, lon0, R_M, R_N
        self.active = 0
        self.passed = 0  #: number of waypoints reached

    def local(self, lat: float, lon: float, z: float) -> tuple[float, float]:
        """North, east [m] of a geodetic position relative to home."""
        n = (self.R_M + z) * math.sin(lat - self.lat0)
        e = (self.R_N + z) * math.cos(lat) * math.sin(lon - self.lon0)
        return n, e

    def update(self, lat: float, lon: float, z: float) -> tuple[float, float | None] | None:
        """(course command, altitude command or None); None once a non-looping list is done."""
        wps = self.mission.waypoints
        if self.active >= len(wps):
            return None
        n, e = self.local(lat, lon, z)
        wp = wps[self.active]
        if math.hypot(wp.north - n, wp.east - e) < self.mission.acceptance_radius:
            self.passed += 1
            self.active += 1
            if self.active >= len(wps):
                if not self.mission.loop:
                    return None
                self.active = 0
            wp = wps[self.active]
        return math.atan2(wp.east - e, wp.north - n), wp.altitude
