"""Synthetic structural models: chains with sensors and random sparse models."""

from __future__ import annotations

import numpy as np

from ..model.structural import Equation, StructuralModel


def chain_model(
    n_unknowns: int = 130, redundancy: int = 18, *, seed: int = 0, extra_edges: int = 0
) -> StructuralModel:
    """A chain ``x1 - x2 - ... - xn`` of equations with ``redundancy + 1`` sensors.

    Equation ``c_i`` links ``x_i`` and ``x_{i+1}``; sensors ``s_k`` measure unknowns spread
    along the chain. Every equation is fault-susceptible. Without extra edges the MSOs are
    the chain segments between two sensors: ``C(redundancy + 1, 2)`` of them.

    Parameters
    ----------
    n_unknowns, redundancy : int
    seed : int
        Seed for the sensor positions and the extra edges.
    extra_edges : int
        Extra local couplings ``x_i`` in ``c_{i+2}``, which multiply the MSO count.
    """
    rng = np.random.default_rng(seed)
    xs = [f"x{i + 1}" for i in range(n_unknowns)]
    eqs = []
    couple = (
        set(rng.choice(n_unknowns - 3, size=min(extra_edges, n_unknowns - 3), replace=False).tolist())
        if extra_edges
        else set()
    )
    for i in range(n_unknowns - 1):
        unknowns = [xs[i], xs[i + 1]]
        if i - 2 in couple:
            unknowns.append(xs[i - 2])
        eqs.append(Equation(f"c{i + 1}", tuple(unknowns), faults=(f"c{i + 1}",), group="chain"))
    positions = np.sort(rng.choice(n_unknowns, size=redundancy + 1, replace=False))
    for k, j in enumerate(positions):
        eqs.append(
            Equation(
                f"s{k + 1}", (xs[int(j)],), knowns=(f"y{k + 1}",), faults=(f"s{k + 1}",), group="sensors"
            )
        )
    return StructuralModel(tuple(eqs), name=f"chain{n_unknowns}_r{redundancy}")


def random_model(
    n_equations: int, n_unknowns: int, *, density: float = 0.25, n_faults: int | None = None, seed: int = 0
) -> StructuralModel:
    """A random sparse model; every unknown appears at least once."""
    rng = np.random.default_rng(seed)
    xs = [f"x{j + 1}" for j in range(n_unknowns)]
    rows: list[set[int]] = [
        set(np.nonzero(rng.random(n_unknowns) < density)[0].tolist()) for _ in range(n_equations)
    ]
    for j in range(n_unknowns):
        if not any(j in r for r in rows):
            rows[int(rng.integers(n_equations))].add(j)
    for r in rows:
        if not r:
            r.add(int(rng.integers(n_unknowns)))
    n_faults = n_equations if n_faults is None else n_faults
    faulty = set(rng.choice(n_equations, size=min(n_faults, n_equations), replace=False).tolist())
    eqs = [
        Equation(f"e{i + 1}", tuple(xs[j] for j in sorted(r)), faults=(f"f{i + 1}",) if i in faulty else ())
        for i, r in enumerate(rows)
    ]
    return StructuralModel(tuple(eqs), name=f"random{n_equations}x{n_unknowns}_s{seed}")


def random_dynamic_model(
    n_equations: int,
    n_unknowns: int,
    n_states: int,
    *,
    density: float = 0.25,
    n_faults: int | None = None,
    solvable_fraction: float = 1.0,
    seed: int = 0,
) -> StructuralModel:
    """A random model with ``n_states`` differentiated unknowns and their d_i equations.

    Each derivative ``dx_k`` appears in one or two random algebraic equations, so some models
    comply with Proposition 2 and some do not. ``solvable_fraction`` < 1 removes random var_s
    edges (never the last one of an equation).
    """
    rng = np.random.default_rng(seed)
    base = random_model(n_equations, n_unknowns, density=density, n_faults=n_faults, seed=seed)
    n_states = min(n_states, n_unknowns)
    states = [f"x{j + 1}" for j in rng.choice(n_unknowns, size=n_states, replace=False)]
    eqs = list(base.equations)
    for x in states:
        dx = f"d{x}"
        hosts = rng.choice(len(eqs), size=int(rng.integers(1, 3)), replace=False)
        for h in hosts:
            e = eqs[int(h)]
            eqs[int(h)] = Equation(e.name, (*e.unknowns, dx), e.knowns, e.faults, None, None, e.group)
    out = []
    for e in eqs:
        solv = None
        if solvable_fraction < 1.0:
            keep = [v for v in e.unknowns if rng.random() < solvable_fraction]
            solv = tuple(keep or [e.unknowns[int(rng.integers(len(e.unknowns)))]])
        out.append(Equation(e.name, e.unknowns, e.knowns, e.faults, solv, None, e.group))
    for x in states:
        out.append(Equation(f"d_{x}", (x, f"d{x}"), derivative_of=(x, f"d{x}"), group="differentiation"))
    return StructuralModel(tuple(out), name=f"dyn{n_equations}x{n_unknowns}_s{seed}")


def sensor_model(
    n_unknowns: int = 40,
    n_sensors: int = 8,
    n_faults: int = 10,
    n_extra: int = 3,
    *,
    density: float = 0.0475,
    seed: int = 0,
) -> StructuralModel:
    """A random plant with sensors: a dense lattice of MSO sets at a modest redundancy.

    Process equation ``p_i`` contains ``x_i`` and each other unknown with probability
    ``density``; ``n_extra`` extra relations draw their unknowns the same way (at least one);
    ``n_sensors`` sensors measure distinct random unknowns; ``n_faults`` random equations are
    fault-susceptible. The redundancy is ``n_sensors + n_extra``. With the defaults, seed 511
    has 739,194 MSO sets (the Fault Diagnosis Toolbox agrees; ``tests/benchmarks/bench_mso.py``).

    Parameters
    ----------
    n_unknowns, n_sensors, n_faults, n_extra : int
    density : float
        Probability of each extra unknown in an equation.
    seed : int
    """
    rng = np.random.default_rng(seed)
    xs = [f"x{j + 1}" for j in range(n_unknowns)]
    rows: list[set[int]] = []
    for i in range(n_unknowns):
        rows.append({i, *np.nonzero(rng.random(n_unknowns) < density)[0].tolist()})
    for _ in range(n_extra):
        cols = set(np.nonzero(rng.random(n_unknowns) < density)[0].tolist())
        rows.append(cols or {int(rng.integers(n_unknowns))})
    for j in rng.choice(n_unknowns, size=n_sensors, replace=False):
        rows.append({int(j)})
    faulty = set(rng.choice(len(rows), size=min(n_faults, len(rows)), replace=False).tolist())
    eqs = [
        Equation(f"e{i + 1}", tuple(xs[j] for j in sorted(r)), faults=(f"f{i + 1}",) if i in faulty else ())
        for i, r in enumerate(rows)
    ]
    return StructuralModel(tuple(eqs), name=f"sensor{n_unknowns}_{n_sensors}s_{n_extra}x_s{seed}")
