"""Determinism check of the truth model (cf. Gymnasium's ``check_env``)."""

from __future__ import annotations

import numpy as np

from testbed.errors import SimulationError

from .config import TruthConfig
from .log import FlightLog
from .model import TruthModel


def _same(a: np.ndarray, b: np.ndarray) -> bool:
    return a.shape == b.shape and a.dtype == b.dtype and (a.tobytes() == b.tobytes())


def compare_logs(a: FlightLog, b: FlightLog) -> list[str]:
    """Names of the signals (and fault traces) that are not bit-identical."""
    diff = []
    if not _same(a.time, b.time):
        diff.append("time")
    for group in ("truth", "sensors", "inputs", "commands"):
        ga, gb = a.groups[group], b.groups[group]
        if set(ga) != set(gb):
            diff.append(f"{group}: channel sets differ")
            continue
        diff.extend(f"{group}.{n}" for n in ga if not _same(ga[n], gb[n]))
    for i, (fa, fb) in enumerate(zip(a.faults, b.faults, strict=True)):
        if not (_same(fa.active, fb.active) and _same(fa.value, fb.value)):
            diff.append(f"faults[{i}]")
    if (a.divergence is None) != (b.divergence is None) or (
        a.divergence is not None and b.divergence is not None and a.divergence != b.divergence
    ):
        diff.append("divergence")
    if dict(a.sensor_biases) != dict(b.sensor_biases):
        diff.append("sensor_biases")
    return diff


def check_truth_model(config: TruthConfig, seed: int = 0) -> FlightLog:
    """Fly ``config`` three times with ``seed`` and assert bit-identical logs.

    Once on a fresh model, once more after ``reset`` of that same model (no state may
    leak between flights), and once on a second, independent model. Also checks the log
    invariants (uniform clock, every channel present and as long as the clock).

    Returns the first log.

    Raises
    ------
    SimulationError
        Naming the signals that differ or the broken invariant.
    """
    model = TruthModel(config)
    model.reset(seed=seed)
    first = model.run()
    model.reset(seed=seed)
    again = model.run()
    model.close()
    with TruthModel(config) as other:
        other.reset(seed=seed)
        third = other.run()
    for label, log in (("after reset", again), ("on a second model", third)):
        diff = compare_logs(first, log)
        if diff:
            raise SimulationError(f"seed {seed}: flight {label} is not bit-identical: {', '.join(diff[:10])}")
    n = len(first.time)
    if not np.allclose(np.diff(first.time), 1.0 / config.log_rate, rtol=0, atol=1e-12):
        raise SimulationError("log clock is not uniform")
    for group, signals in first.groups.items():
        for name, arr in signals.items():
            if arr.shape != (n,):
                raise SimulationError(f"{group}.{name}: shape {arr.shape} != ({n},)")
    return first
