"""Calibration of a replay from fault-free logs: identify the parameters, then set thresholds.

1. **Identification** (:func:`fdi.identify.identify`): the bank's parameters that the binding
   gives a prior standard deviation (``logs.identify.prior_std``; the model's parameter file
   holds the prior means) are estimated on the fault-free segments by regularised
   prediction error. A residual enters the fit on the segments whose flights log what it reads.
2. **Thresholds** (:func:`testbed.run.calibrate.calibration.calibrate_from`, the one calibration rule of
   the testbed): each segment's residuals, evaluated with the identified parameters and
   conditioned as detection conditions them (wrap, tare, low-pass), are pooled per residual.
   A residual with no finite sample on any segment has no threshold and never alarms.

A segment is a flight without a fault label, or the part of a labelled flight before its
onset minus :data:`ONSET_GUARD` seconds (the label is published by its own topic and may lag
the failure). The result is cached under ``<out>/.calibration/`` keyed by everything it
depends on: the unit (model structure, bank, binding, priors), the code, the policy and the
bytes and segments of every calibration log.
"""

from __future__ import annotations

import hashlib
import json
import math
from collections.abc import Callable, Sequence
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any

import numpy as np

from testbed.config import ThresholdPolicy
from testbed.errors import ScenarioError
from testbed.run.cache import cache_dir, code_version, read_json, write_json_atomic
from testbed.run.calibrate.calibration import Calibration, CalibrationFlight, calibrate_from

from .flight import Flight, log_map
from .unit import ReplayUnit

#: Seconds before a labelled onset that calibration leaves out.
ONSET_GUARD = 1.0
#: Fewest calibration logs a residual's threshold may rest on.
MIN_LOGS = 2

Progress = Callable[[str], None]


@dataclass(frozen=True)
class ReplayCalibration:
    """Identified parameters and thresholds of a unit (what is cached)."""

    key: str
    flights: tuple[str, ...]
    parameters: dict[str, float]
    identification: dict[str, Any] | None
    calibration: Calibration
    seconds: float  #: fault-free seconds calibrated on (after settling)
    cached: bool = False

    def table(self) -> dict[str, tuple[float, float, float]]:
        return self.calibration.table()

    def to_json(self) -> dict[str, Any]:
        return {
            "key": self.key,
            "flights": list(self.flights),
            "parameters": self.parameters,
            "identification": self.identification,
            "calibration": self.calibration.to_json(),
            "seconds": self.seconds,
        }

    @classmethod
    def from_json(cls, d: dict[str, Any]) -> ReplayCalibration:
        return cls(
            key=d["key"],
            flights=tuple(d["flights"]),
            parameters={k: float(v) for k, v in d["parameters"].items()},
            identification=d.get("identification"),
            calibration=Calibration.from_json(d["calibration"]),
            seconds=float(d["seconds"]),
            cached=True,
        )


def fault_free(flight: Flight) -> Flight:
    """The fault-free part of a flight (module docstring)."""
    if flight.onset is None:
        return flight
    return flight.segment(max(0.0, flight.onset - ONSET_GUARD))


def _file_digest(flight: Flight) -> str:
    h = hashlib.sha256()
    for path, fmt in flight.files:
        h.update(fmt.encode())
        with open(path, "rb") as f:
            for chunk in iter(lambda: f.read(1 << 20), b""):
                h.update(chunk)
    return h.hexdigest()[:16]


def _padded(x: np.ndarray, n: int) -> np.ndarray:
    return np.concatenate((x, np.full(n - len(x), np.nan))) if len(x) < n else x


def _padded_time(t: np.ndarray, n: int) -> np.ndarray:
    if len(t) >= n:
        return t
    step = float(t[-1] - t[-2]) if len(t) > 1 else 1.0
    return np.concatenate((t, t[-1] + step * np.arange(1, n - len(t) + 1)))


def calibration_key(
    unit: ReplayUnit, segments: Sequence[Flight], policy: ThresholdPolicy, identify: bool
) -> str:
    """Hash of everything a replay calibration depends on."""
    payload = [
        unit.digest(),
        code_version(),
        _replay_code(),
        json.dumps(asdict(policy), sort_keys=True, default=str),
        identify,
        [(_file_digest(f), round(float(f.time[-1]), 6) if len(f.time) else 0.0) for f in segments],
    ]
    return hashlib.sha256(json.dumps(payload).encode()).hexdigest()[:20]


def _replay_code() -> str:
    from fdi.resources import package_dir

    h = hashlib.sha256()
    for p in sorted(package_dir("testbed.replay").glob("*.py")):
        h.update(p.name.encode())
        h.update(p.read_bytes())
    h.update((package_dir("fdi") / "identify.py").read_bytes())
    return h.hexdigest()[:16]


def _identify(
    unit: ReplayUnit, segments: Sequence[Flight], policy: ThresholdPolicy, progress: Progress | None
):
    from fdi.errors import AnalysisError
    from fdi.identify import identify

    spec = log_map(unit.declared).identify
    prior = {p: s for p, s in spec.prior_std.items() if s > 0}
    if not prior:
        return None
    fit = [(f.time, f.inputs(tuple(unit.bank.inputs))) for f in segments if len(f.time) > 10]  # type: ignore[attr-defined]
    chosen = None
    if spec.residuals is not None:
        pairs = [
            (n, g) for n, g in zip(unit.names, unit.generators, strict=True) if g.residual in spec.residuals
        ]
        if spec.smallest:
            # for these residual equations, only the generators with the fewest equations: the
            # fewest model equations between the parameters and the data (a chain through another
            # model's prediction attenuates the estimates: errors in variables)
            least = {
                e: min(len(g.mso) for _, g in pairs if g.residual == e)
                for e in {g.residual for _, g in pairs}
            }
            pairs = [
                (n, g) for n, g in pairs if g.residual not in spec.smallest or len(g.mso) == least[g.residual]
            ]
        chosen = [n for n, _ in pairs]
    try:
        with np.errstate(all="ignore"):
            return identify(
                unit.bank,
                fit,
                prior_std=prior,
                skip=max(spec.skip, policy.settling),
                wrap=sorted(unit.angle_residuals),
                max_shift=spec.max_shift,
                residuals=chosen,
                progress=progress,
            )
    except AnalysisError as exc:
        raise ScenarioError(f"calibration: identification failed: {exc}") from None


def calibrate_replay(
    unit: ReplayUnit,
    flights: Sequence[Flight],
    *,
    results: Path | None = None,
    identify: bool = True,
    only: Sequence[str] | None = None,
    progress: Progress | None = None,
) -> ReplayCalibration:
    """Identify ``unit`` on the fault-free parts of ``flights`` and calibrate its thresholds
    (cached under ``results``; module docstring).

    ``only`` names the residuals the replayed flight's bank can run (its logged channels): the
    false-alarm budget is split over those, the others get no threshold. The identification
    is the same whatever ``only`` is.

    Raises
    ------
    ScenarioError
        No flight, or no fault-free time after the settling window.
    """
    policy = unit.policy
    segments = [fault_free(f) for f in flights]
    segments = [s for s in segments if len(s.time) > 1 and s.time[-1] > policy.live_from]
    if not segments:
        raise ScenarioError(
            f"calibration: no fault-free log time after the first {policy.live_from:g} s (settling and tare)"
        )
    key = calibration_key(unit, segments, policy, identify)
    if only is not None:
        key = hashlib.sha256(json.dumps([key, sorted(only)]).encode()).hexdigest()[:20]
    path = cache_dir(results) / f"replay-{unit.model.name}-{key}.json" if results is not None else None
    if path is not None:
        data = read_json(path)
        if data is not None and data.get("key") == key:
            if progress:
                progress(f"calibration: cached ({len(data['flights'])} logs, {path})")
            return ReplayCalibration.from_json(data)
    ident = _identify(unit, segments, policy, progress) if identify else None
    params = dict(unit.parameters)
    if ident is not None:
        params.update(ident.parameters)
    tuned = unit.with_parameters(params)
    records = []
    per_flight = []
    for i, seg in enumerate(segments):
        res = tuned.conditioned(tuned.evaluate(seg), seg.time, policy)
        per_flight.append(res)
        records.append((i, seg, res))
    # a threshold from one log is no calibration: a residual needs data from MIN_LOGS logs
    usable = [
        n
        for n in unit.names
        if (only is None or n in only)
        and sum(np.isfinite(r[n][seg.time >= policy.live_from]).sum() >= 2 for _, seg, r in records)
        >= MIN_LOGS
    ]
    # calibrate_from reads one flight's tare mask for all: logs of different lengths are
    # padded with NaN (no sample) to the longest, on their own time step
    longest = max(len(seg.time) for _, seg, _ in records)
    flights_in = [
        CalibrationFlight(i, i, _padded_time(seg.time, longest), {n: _padded(r[n], longest) for n in usable})
        for i, seg, r in records
    ]
    if not usable:
        raise ScenarioError("calibration: no residual of the bank can be evaluated on the calibration logs")
    with np.errstate(all="ignore"):
        cal = calibrate_from(flights_in, policy, key=key)
    # residuals with no calibration data: never alarm
    from testbed.run.calibrate.calibration import ResidualCalibration

    table = dict(cal.residuals)
    for n in unit.names:
        if n not in table:
            table[n] = ResidualCalibration(
                n,
                0.0,
                1.0,
                math.inf,
                math.inf,
                0.0,
                0,
                f"not calibrated (data from fewer than {MIN_LOGS} logs)",
            )
    cal = Calibration(cal.key, cal.level, cal.seeds, table, cal.in_sample_alarms, cal.seconds)
    seconds = float(sum(max(0.0, s.time[-1] - policy.live_from) for s in segments))
    out = ReplayCalibration(
        key,
        tuple(s.name for s in segments),
        params,
        ident.to_dict() if ident is not None else None,
        cal,
        round(seconds, 3),
    )
    if path is not None:
        write_json_atomic(path, out.to_json())
    return out
