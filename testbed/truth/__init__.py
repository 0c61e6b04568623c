"""The JSBSim truth model: closed-loop flights with faults, sensors and a flight log.

Pipeline (one module per step)::

    parameters.yaml --build_aircraft--> JSBSim XML (aircraft, propeller, motor, servos, autopilot)
    TruthConfig (frozen, validated; built in Python or by testbed.config from a scenario file)
    TruthConfig --model.TruthModel--> JSBSim frames + events (autopilot refs, fault hooks)
                --> truth rows --> derived truth, sensors/ (seeded noise), faults/ ground truth
                --> log.FlightLog (.to_pandas(), .plot())
    check.check_truth_model: same seed, bit-identical flight.
"""

from .check import check_truth_model
from .config import (
    FLIGHT_FIELDS,
    Command,
    DivergenceLimits,
    InitialState,
    Mission,
    TruthConfig,
    Turbulence,
    Waypoint,
    Wind,
)
from .faults import FAULT_KINDS, FaultSpec, Profile
from .log import Divergence, FaultTrace, FlightLog, Signals, Timings
from .model import ResetResult, StepInfo, StepResult, TruthModel
from .sensors import SENSOR_TYPES, ErrorModel, SensorSpec, default_sensor_specs

__all__ = [
    "FAULT_KINDS",
    "FLIGHT_FIELDS",
    "SENSOR_TYPES",
    "Command",
    "Divergence",
    "DivergenceLimits",
    "ErrorModel",
    "FaultSpec",
    "FaultTrace",
    "FlightLog",
    "InitialState",
    "Mission",
    "Profile",
    "ResetResult",
    "SensorSpec",
    "Signals",
    "StepInfo",
    "StepResult",
    "Timings",
    "TruthConfig",
    "TruthModel",
    "Turbulence",
    "Waypoint",
    "Wind",
    "check_truth_model",
    "default_sensor_specs",
]
