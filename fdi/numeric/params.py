"""Parameter errors: the paper gives the FDI system its parameters with a 10% margin of error."""

from __future__ import annotations

import zlib
from collections.abc import Iterable, Mapping

import numpy as np


def perturb_parameters(
    values: Mapping[str, float],
    *,
    margin: float = 0.1,
    seed: int | np.random.SeedSequence = 0,
    keep: Iterable[str] = (),
) -> dict[str, float]:
    """Scale every parameter by an independent factor drawn uniformly from [1 - margin, 1 + margin].

    Parameters
    ----------
    values : mapping of str to float
    margin : float
        0.1 for the paper's 10%.
    seed : int or SeedSequence
        Recorded seed; the same seed gives the same factors (independent of dict order, and
        of which other parameters there are: each parameter draws from a stream keyed by its name).
    keep : iterable of str
        Parameters left exact (physical constants such as g0 or R_star).

    Examples
    --------
    >>> p = perturb_parameters({"a": 1.0, "b": 2.0}, margin=0.1, seed=3)
    >>> all(0.9 <= p["a"] <= 1.1 and 1.8 <= p["b"] <= 2.2 for _ in [0])
    True
    >>> p == perturb_parameters({"b": 2.0, "a": 1.0}, margin=0.1, seed=3)
    True
    """
    if not 0.0 <= margin < 1.0:
        raise ValueError(f"margin must be in [0, 1), got {margin}")
    keep = set(keep)
    root = seed if isinstance(seed, np.random.SeedSequence) else np.random.SeedSequence(seed)
    out = {}
    for n, v in values.items():
        if n in keep:
            out[n] = float(v)
            continue
        # each parameter's own stream (keyed by its name): adding or removing a parameter of
        # the model leaves every other parameter's factor as it was
        key = np.random.SeedSequence(root.entropy, spawn_key=(*root.spawn_key, zlib.crc32(n.encode())))
        out[n] = float(v) * float(np.random.default_rng(key).uniform(1.0 - margin, 1.0 + margin))
    return out
