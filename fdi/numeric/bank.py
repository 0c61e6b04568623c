"""The residual bank: many generators evaluated together on one log, batch or streaming."""

from __future__ import annotations

import time as _time
from collections.abc import Collection, Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any, Literal

import numpy as np

from ..errors import SolverError, did_you_mean
from ..model.structural import StructuralModel
from ..resgen.bankspec import unique_names
from ..resgen.generator import ResidualGenerator
from .ir import GeneratorPlan, build_plan
from .program import BankProgram, build_program
from .pyback import INTEGRATORS, Integrator, PythonBank
from .solvers import FLAG_DLS, FLAG_NONFINITE, FLAG_PREVIOUS, FLAG_STEP

Backend = Literal["auto", "c", "python"]


@dataclass(frozen=True)
class BankResult:
    """Residuals of a bank over one log.

    Attributes
    ----------
    time : ndarray (N,)
    residuals : mapping of str to ndarray (N,)
    flags : mapping of str to ndarray (N,) of uint8
        Bit 1: damped-least-squares fallback; bit 2: previous value kept; bit 4: not finite.
    stats : dict
        Backend, timings, fallback counts.
    units : mapping of str to str
        Unit of each residual, its residual equation's ('' when the model cannot tell).
    """

    time: np.ndarray
    residuals: Mapping[str, np.ndarray]
    flags: Mapping[str, np.ndarray]
    stats: dict[str, Any] = field(default_factory=dict)
    units: Mapping[str, str] = field(default_factory=dict)
    checkpoint: BankCheckpoint | None = None

    @property
    def names(self) -> tuple[str, ...]:
        """Residual ids in bank order."""
        return tuple(self.residuals)

    def __getitem__(self, name: str) -> np.ndarray:
        if name not in self.residuals:
            raise KeyError(f"no residual '{name}'{did_you_mean(name, self.residuals)}")
        return self.residuals[name]

    def to_pandas(self) -> Any:
        """DataFrame indexed by time, one column per residual (and ``<name>.flags``)."""
        import pandas as pd

        data: dict[str, Any] = dict(self.residuals)
        data.update({f"{k}.flags": v for k, v in self.flags.items()})
        return pd.DataFrame(data, index=pd.Index(self.time, name="time"))

    def plot(self, names: Sequence[str] | None = None, ax: Any = None) -> Any:
        """Plot residuals against time; flagged samples are marked."""
        import matplotlib.pyplot as plt

        names = list(names or self.residuals)
        if ax is None:
            _, ax = plt.subplots(
                len(names), 1, figsize=(9, 1.8 * len(names) + 0.5), sharex=True, squeeze=False
            )
            axes = ax[:, 0]
        else:
            axes = [ax] * len(names)
        for a, n in zip(axes, names, strict=True):
            a.plot(self.time, self.residuals[n], lw=0.8)
            bad = self.flags[n] != 0
            if bad.any():
                a.plot(self.time[bad], self.residuals[n][bad], "rx", ms=3, label="solver fallback")
            a.set_ylabel(f"{n} [{self.units.get(n) or '?'}]", fontsize=7)
            a.grid(True, lw=0.3)
        axes[-1].set_xlabel("time [s]")
        return axes


def same_bits(a: np.ndarray, b: np.ndarray) -> bool:
    """The same shape, dtype and bytes (so -0.0 is not 0.0, and a NaN equals itself): what
    "the same input" means for a run that must give the same numbers bit for bit."""
    a, b = np.asarray(a), np.asarray(b)
    return a.shape == b.shape and a.dtype == b.dtype and a.tobytes() == b.tobytes()


@dataclass(frozen=True, eq=False)
class BankCheckpoint:
    """The compiled bank's state before sample ``index`` of a full run (``run(checkpoint_at=)``),
    with what that run saw: a later run whose time, inputs before ``index`` and parameters
    before ``index`` are the same resumes there (``run(resume=)``) and gives the full run's
    numbers bit for bit, at the cost of the samples from ``index`` on."""

    index: int
    state: bytes
    kernel: str
    params: np.ndarray
    initial: np.ndarray  #: the initial states (data of the kernel, not in its file)
    time: np.ndarray
    inputs: Mapping[str, np.ndarray]  #: each input's samples before ``index``
    residuals: np.ndarray  #: (generators, index) residuals before ``index``
    flags: np.ndarray


class ResidualBank:
    """Numerical residual generators for a list of classified generators.

    Parameters
    ----------
    model : StructuralModel
        A model with symbolic equations.
    generators : sequence of ResidualGenerator
    names : sequence of str, optional
        Residual ids (default: unique ``r_<residual>_<size>`` names).
    parameters : mapping of str to float, optional
        Parameter values; default the model's nominal values. Unknown names are an error.
    integrator : {"rk4", "euler", "trapezoidal", "backward-euler"}
        Fixed-step integration of the dynamic variables at the sample rate. The implicit rules
        (Newton per step) are for stiff dynamics such as a motor's electrical time constant far
        below the sample period: "trapezoidal" is A-stable and second order (a very stiff mode
        rings while it decays), "backward-euler" L-stable and first order.
    initial : mapping of str to float, optional
        Initial state values, by state name or ``"<residual id>.<state>"``; default mid-range
        of the declared envelope (no consistent initialisation is needed for index-1
        semi-explicit generators, Sec. III-B).
    backend : {"auto", "c", "python"}
        "c" generates C code for the whole bank, compiled once and cached on disk; "python" is
        the reference backend; "auto" uses C when a compiler is available.
    observers : mapping of str to sequence of float, optional
        Residual id -> output-injection gain K, one per state of its generator (in
        ``generator.dynamic`` order): that generator integrates ``x' = f - K r``
        (:func:`fdi.numeric.observer.observer_plan`). The gains are kernel parameters:
        :meth:`with_gains` changes them without compiling again.

    Raises
    ------
    SolverError
        For generators that cannot be evaluated (see :func:`fdi.numeric.ir.build_plan`).

    Examples
    --------
    >>> import numpy as np
    >>> from fdi.model import native_model_from_text
    >>> from fdi.resgen import residual_generator
    >>> m = native_model_from_text('''
    ... variables: {unknown: [x], measured: [y1, y2]}
    ... equations: [{id: e1, eq: "y1 = 2*x"}, {id: e2, eq: "y2 = x + 1"}]
    ... ''')
    >>> bank = ResidualBank(m, [residual_generator(m, ["e1", "e2"], "e2")], backend="python")
    >>> res = bank.run(np.arange(3.0), {"y1": np.array([2.0, 4.0, 6.0]), "y2": np.array([2.0, 3.0, 5.0])})
    >>> res.residuals[bank.names[0]].tolist()
    [0.0, 0.0, 1.0]
    """

    def __init__(
        self,
        model: StructuralModel,
        generators: Sequence[ResidualGenerator],
        *,
        names: Sequence[str] | None = None,
        parameters: Mapping[str, float] | None = None,
        integrator: Integrator = "rk4",
        initial: Mapping[str, float] | None = None,
        backend: Backend = "auto",
        observers: Mapping[str, Sequence[float]] | None = None,
    ) -> None:
        if integrator not in INTEGRATORS:
            raise SolverError(f"unknown integrator '{integrator}'{did_you_mean(integrator, INTEGRATORS)}")
        if backend not in ("auto", "c", "python"):
            raise SolverError(f"unknown backend '{backend}'{did_you_mean(backend, ['auto', 'c', 'python'])}")
        if model.symbolic is None:
            raise SolverError(f"model '{model.name}' has no symbolic equations")
        gens = list(generators)
        self.names: tuple[str, ...] = tuple(names) if names is not None else tuple(unique_names(gens))
        if len(self.names) != len(gens) or len(set(self.names)) != len(self.names):
            raise SolverError("residual names must be unique, one per generator")
        nominal = dict(model.symbolic.parameters)
        params = dict(nominal)
        for k, v in (parameters or {}).items():
            if k not in nominal:
                raise SolverError(f"unknown parameter '{k}'{did_you_mean(k, nominal)}")
            params[k] = float(v)
        self.model = model
        self.generators = tuple(gens)
        self.parameters = params
        self.integrator = integrator
        self._initial = dict(initial or {})
        self.gains: dict[str, float] = self._gains(observers or {}, check_set=False)
        self.observers: tuple[str, ...] = tuple(n for n in self.names if n in (observers or {}))
        self._plans: tuple[GeneratorPlan, ...] | None = None
        self._program: BankProgram | None = None
        self._python_bank: PythonBank | None = None
        self._units: dict[str, str] | None = None
        self._reads: dict[str, frozenset[str]] | None = None
        self._c: Any = None
        t0 = _time.perf_counter()
        if backend in ("auto", "c"):
            from . import cback

            key = self._cache_key(cback.code_version())
            self._c = cback.kernel(key, lambda: self.program, {**params, **self.gains}, integrator)
            if self._c is None and backend == "c":
                raise SolverError("backend 'c' requested but no C compiler (cc/gcc) was found")
        self.inputs: tuple[str, ...] = self._c.inputs if self._c is not None else self.program.inputs
        self.compile_seconds = _time.perf_counter() - t0
        self.backend = "c" if self._c is not None else "python"

    def _gains(self, observers: Mapping[str, Sequence[float]], *, check_set: bool) -> dict[str, float]:
        from .observer import GAIN_PREFIX, gain_name

        unknown = sorted(set(observers) - set(self.names))
        if unknown:
            raise SolverError(
                f"observer for unknown residual '{unknown[0]}'{did_you_mean(unknown[0], self.names)}"
            )
        if check_set and set(observers) != set(self.observers):
            raise SolverError(
                f"with_gains changes the gains of the bank's observers {list(self.observers)}, "
                f"not which residuals have one (got {sorted(observers)}): build a new bank"
            )
        clash = [p for p in self.parameters if p.startswith(GAIN_PREFIX)]
        if observers and clash:
            raise SolverError(
                f"model parameter '{clash[0]}' uses the observer gains' reserved prefix {GAIN_PREFIX}"
            )
        out = {}
        for n, g in zip(self.names, self.generators, strict=True):
            if n not in observers:
                continue
            k = [float(v) for v in observers[n]]
            if len(k) != len(g.dynamic) or not all(np.isfinite(k)):
                raise SolverError(
                    f"observer of {n}: {len(g.dynamic)} finite gains needed (states {list(g.dynamic)}), got {k}"
                )
            out.update({gain_name(n, s): v for s, v in zip(g.dynamic, k, strict=True)})
        return out

    def with_gains(self, observers: Mapping[str, Sequence[float]]) -> ResidualBank:
        """The same bank with other observer gains (the same residuals with an observer),
        without compiling again.

        Raises
        ------
        SolverError
            For another set of residuals, or a gain vector of the wrong length.
        """
        import copy

        other = copy.copy(self)
        other.gains = self._gains(observers, check_set=True)
        other._python_bank = None
        if self._c is not None:
            kernel = copy.copy(self._c)
            values = {**self.parameters, **other.gains}
            kernel.params = np.array([values[k] for k in kernel.parameter_names] or [0.0], dtype=float)
            other._c = kernel
        return other

    @property
    def state_order(self) -> tuple[tuple[str, str], ...]:
        """``(residual id, state)`` of every integrated state, in the kernel's order."""
        return tuple((n, s) for n, g in zip(self.names, self.generators, strict=True) for s in g.dynamic)

    @property
    def initial_states(self) -> dict[str, float]:
        """``"<residual id>.<state>"`` -> the value each integrated state starts from."""
        init = self._initial
        return {
            f"{p.name}.{s}": float(init.get(f"{p.name}.{s}", init.get(s, p.initial[s])))
            for p in self.plans
            for s in p.states
        }

    def with_initial(self, initial: Mapping[str, float]) -> ResidualBank:
        """The same bank starting from other initial states (by state name, or
        ``"<residual id>.<state>"``; the others keep theirs), without compiling again: the
        initial states are data of the kernel.

        Raises
        ------
        SolverError
            For a name that is no state of the bank.
        """
        import copy

        order = self.state_order
        known = {s for _, s in order} | {f"{n}.{s}" for n, s in order}
        unknown = sorted(set(initial) - known)
        if unknown:
            raise SolverError(f"no state '{unknown[0]}' in the bank{did_you_mean(unknown[0], sorted(known))}")
        plain = {k for k in initial if "." not in k}
        merged = {k: v for k, v in self._initial.items() if not ("." in k and k.split(".", 1)[1] in plain)}
        merged.update({k: float(v) for k, v in initial.items()})  # a plain name now wins over older entries
        other = copy.copy(self)
        other._initial = merged
        other._plans, other._program, other._python_bank = self._plans, None, None
        if self._c is not None:
            kernel = copy.copy(self._c)
            kernel.x0 = self._c.x0.copy()
            for i, (n, s) in enumerate(order):
                value = merged.get(f"{n}.{s}", merged.get(s))
                if value is not None:
                    kernel.x0[i] = float(value)
            other._c = kernel
        return other

    def with_parameters(self, changes: Mapping[str, float]) -> ResidualBank:
        """The same bank with some parameter values changed, without rebuilding anything: the
        compiled kernel takes its parameters at run time (identification evaluates the bank at
        many parameter values this way).

        Raises
        ------
        SolverError
            For a name that is not a parameter of the model.
        """
        import copy

        params = dict(self.parameters)
        for k, v in changes.items():
            if k not in params:
                raise SolverError(f"unknown parameter '{k}'{did_you_mean(k, params)}")
            params[k] = float(v)
        other = copy.copy(self)
        other.parameters = params
        other._python_bank = None  # the reference backend reads its parameters when built
        if self._c is not None:
            kernel = copy.copy(self._c)
            values = {**params, **self.gains}
            kernel.params = np.array([values[k] for k in kernel.parameter_names] or [0.0], dtype=float)
            other._c = kernel
        return other

    def _cache_key(self, code: str, *, initial: bool = True) -> str:
        import hashlib
        import json

        from ..resgen.bankspec import structure_hash

        payload = {
            "model": structure_hash(self.model),
            "generators": [[list(g.mso), g.residual] for g in self.generators],
            "integrator": self.integrator,
            "initial": sorted(self._initial.items()) if initial else "data",
            "code": code,
            # by position: the key names no residual, and the generators are keyed by position
            **(
                {"observers": [i for i, n in enumerate(self.names) if n in self.observers]}
                if self.observers
                else {}
            ),
        }
        return hashlib.sha256(json.dumps(payload).encode()).hexdigest()[:24]

    @property
    def units(self) -> dict[str, str]:
        """Residual name -> the unit of its residual equation ('' when the model cannot tell;
        see :meth:`fdi.model.symbolic.SymbolicData.equation_unit`). Worked out once per bank
        (its copies with other parameters share it): every run's result carries it."""
        if self._units is None:
            sym = self.model.symbolic
            assert sym is not None
            self._units = {
                n: sym.equation_unit(g.residual) if g.residual in sym.equations else ""
                for n, g in zip(self.names, self.generators, strict=True)
            }
        return dict(self._units)

    @property
    def used_parameters(self) -> tuple[str, ...]:
        """The parameters the bank's code reads (its kernel's table: no plan is built when the
        kernel comes from the cache)."""
        names = self._c.parameter_names if self._c is not None else self.program.parameters
        return tuple(p for p in names if p not in self.gains)

    @property
    def reads(self) -> dict[str, frozenset[str]]:
        """Residual name -> the bank inputs and parameters its generator's equations name (a
        superset of what its code reads, from the model alone: no plan is built). A change of
        signals or parameters outside this set leaves the residual bit for bit as it was."""
        if self._reads is None:
            sym = self.model.symbolic
            assert sym is not None
            eqs = {e.name: e for e in self.model.equations}
            known = set(self.inputs) | set(self.parameters)
            out = {}
            for n, g in zip(self.names, self.generators, strict=True):
                names: set[str] = set()
                for e in g.mso:
                    names.update(eqs[e].knowns)
                    if e in sym.equations:
                        names.update(sym.equations[e].names)
                out[n] = frozenset(names & known)
            self._reads = out
        return dict(self._reads)

    @property
    def plans(self) -> tuple[GeneratorPlan, ...]:
        """Evaluation plans, one per generator (built on first use)."""
        if self._plans is None:
            from .observer import observer_plan

            plans = []
            for g, n in zip(self.generators, self.names, strict=True):
                plan = build_plan(self.model, g, name=n)
                plans.append(observer_plan(plan) if n in self.observers else plan)
            self._plans = tuple(plans)
        return self._plans

    @property
    def program(self) -> BankProgram:
        """The merged bank program (built on first use)."""
        if self._program is None:
            self._program = build_program(self.plans, initial=self._initial)
        return self._program

    @property
    def _python(self) -> PythonBank:
        if self._python_bank is None:  # lambdify is slow: build the reference backend on demand
            self._python_bank = PythonBank(self.program, {**self.parameters, **self.gains}, self.integrator)
        return self._python_bank

    def _check(
        self, time: np.ndarray, signals: Mapping[str, np.ndarray]
    ) -> tuple[np.ndarray, dict[str, np.ndarray]]:
        t = np.asarray(time, dtype=float)
        if t.ndim != 1 or len(t) < 1:
            raise SolverError("time must be a non-empty 1-D array")
        if len(t) > 1 and not np.all(np.diff(t) > 0):
            raise SolverError("time must be strictly increasing")
        missing = [k for k in self.inputs if k not in signals]
        if missing:
            raise SolverError(
                f"signals missing for {missing}{did_you_mean(missing[0], list(signals))}; the bank needs {list(self.inputs)}"
            )
        arrays = {}
        for k in self.inputs:
            a = np.asarray(signals[k], dtype=float)
            if a.shape != t.shape:
                raise SolverError(f"signal '{k}' has shape {a.shape}, time has {t.shape}")
            arrays[k] = a
        return t, arrays

    def run(
        self,
        time: np.ndarray,
        signals: Mapping[str, np.ndarray],
        *,
        backend: Backend | None = None,
        changes_from: tuple[float, Mapping[str, float]] | None = None,
        only: Collection[str] | None = None,
        checkpoint_at: float | None = None,
        resume: BankCheckpoint | None = None,
    ) -> BankResult:
        """Evaluate every residual over a whole log (batch mode).

        Parameters
        ----------
        time, signals
            The log's time [s] and the bank's known signals on it.
        backend
            ``"c"`` or ``"python"``; default the bank's own.
        changes_from
            ``(t_c, changes)``: from the first sample at or after ``t_c`` the parameters in
            ``changes`` take their new values, every state carried over (a parameter fault
            that starts during the flight, as fault estimation and emulation need).
        only
            Evaluate only these residuals (the result holds only them): the C backend skips
            the other generators, with bit-identical values for these (no generator reads
            another's states), which is what a search over many hypotheses, each moving a
            few signals (:attr:`reads`), needs.
        checkpoint_at
            Keep the state before the first sample at or after this time in the result's
            ``checkpoint`` (C backend, a run of every residual; else None).
        resume
            A checkpoint of an earlier run: when this run has the same time, the same inputs
            and parameters before the checkpoint (a parameter switch, if any, at or after it),
            it starts there and takes the earlier samples from the checkpoint, bit for bit
            what the whole run gives; otherwise the whole run is evaluated.
            ``stats["resumed_at"]`` says which.
        """
        t, arrays = self._check(time, signals)
        use = backend or self.backend
        if use == "c" and self._c is None:
            raise SolverError("the C backend is not available")
        keep = self.names
        active = None
        if only is not None:
            wanted = set(only)
            unknown = sorted(wanted - set(self.names))
            if unknown:
                raise SolverError(f"unknown residual '{unknown[0]}'{did_you_mean(unknown[0], self.names)}")
            keep = tuple(n for n in self.names if n in wanted)
            active = np.array([n in wanted for n in self.names], dtype=bool)
        t0 = _time.perf_counter()
        switch: tuple[int, Mapping[str, float]] | None = None
        if changes_from is not None:
            t_c, changes = changes_from
            switch = (int(np.searchsorted(t, float(t_c), side="left")), changes)
        checkpoint = None
        resumed = None
        if use == "python":
            if switch is None:
                res, flags = self._python.run(t, arrays)
            else:
                later = self.with_parameters(switch[1])
                res, flags = self._python.run_switched(t, arrays, switch[0], later.parameters)
        else:
            assert self._c is not None
            c_switch = None if switch is None else (switch[0], self.with_parameters(switch[1])._c.params)
            snap = None
            if checkpoint_at is not None and active is None:
                snap = int(np.searchsorted(t, float(checkpoint_at), side="left"))
                if switch is not None and switch[0] < snap:
                    snap = None  # a state past a parameter switch is no fault-free state
            start = None
            if resume is not None and self._resumable(resume, t, arrays, switch):
                start = (resume.index, resume.state)
                resumed = resume.index
                if snap is not None and snap < resume.index:
                    snap = None
            res, flags, state = self._c.run(t, arrays, c_switch, active, start=start, snapshot=snap)
            if start is not None:
                assert resume is not None
                res[:, : resume.index] = resume.residuals
                flags[:, : resume.index] = resume.flags
            if state is not None and snap is not None:
                checkpoint = BankCheckpoint(
                    index=snap,
                    state=state,
                    kernel=self._c.so_path,
                    params=self._c.params.copy(),
                    initial=self._c.x0.copy(),
                    time=t.copy(),
                    inputs={k: v[:snap].copy() for k, v in arrays.items()},
                    residuals=res[:, :snap].copy(),
                    flags=flags[:, :snap].copy(),
                )
        dt = _time.perf_counter() - t0
        duration = float(t[-1] - t[0]) if len(t) > 1 else 0.0
        kept = flags if active is None else flags[active]
        return BankResult(
            time=t,
            residuals={n: res[i] for i, n in enumerate(self.names) if n in keep},
            flags={n: flags[i] for i, n in enumerate(self.names) if n in keep},
            units={n: u for n, u in self.units.items() if n in keep},
            stats={
                "backend": use,
                "seconds": dt,
                "samples": len(t),
                "x_real_time": duration / dt if dt > 0 else float("inf"),
                "dls_fallbacks": int(((kept & FLAG_DLS) != 0).sum()),
                "previous_value_fallbacks": int(((kept & FLAG_PREVIOUS) != 0).sum()),
                "nonfinite": int(((kept & FLAG_NONFINITE) != 0).sum()),
                "implicit_step_failures": int(((kept & FLAG_STEP) != 0).sum()),
                "shared_free_steps": self._program.shared_steps if self._program is not None else None,
                "resumed_at": resumed,
            },
            checkpoint=checkpoint,
        )

    def _resumable(
        self,
        cp: BankCheckpoint,
        t: np.ndarray,
        arrays: Mapping[str, np.ndarray],
        switch: tuple[int, Mapping[str, float]] | None,
    ) -> bool:
        """Does a run of ``(t, arrays, switch)`` see, before ``cp.index``, what ``cp``'s run saw?"""
        assert self._c is not None
        k = cp.index
        return (
            cp.kernel == self._c.so_path
            and same_bits(cp.params, self._c.params)
            and same_bits(cp.initial, self._c.x0)
            and (switch is None or switch[0] >= k)
            and same_bits(t, cp.time)
            and set(cp.inputs) == set(arrays)
            and all(same_bits(arrays[n][:k], v) for n, v in cp.inputs.items())
        )

    def states(
        self, time: np.ndarray, signals: Mapping[str, np.ndarray], *, only: Collection[str] | None = None
    ) -> dict[str, dict[str, np.ndarray]]:
        """The integrated states of the dynamic generators over a log: residual id -> state ->
        samples, as the bank's own run integrates them (observers included).

        One probe program (:func:`fdi.numeric.observer.state_probes`) is compiled and cached
        like the bank's kernel; without a C compiler the reference backend runs it.
        """
        from .observer import state_probes

        t, arrays = self._check(time, signals)
        wanted = [n for n in self.names if only is None or n in set(only)]
        plans = [p for p in self.plans if p.name in wanted and p.states]
        if not plans:
            return {}
        probes: list[GeneratorPlan] = []
        x0: dict[str, float] = {}
        flat: list[float] = []
        init = self._initial
        for p in plans:
            for q in state_probes(p):
                probes.append(q)
                for s in p.states:
                    v = float(init.get(f"{p.name}.{s}", init.get(s, p.initial[s])))
                    x0[f"{q.name}.{s}"] = v
                    flat.append(v)
        program = build_program(probes, initial=x0)
        values = {**self.parameters, **self.gains}
        res = None
        if self._c is not None:
            import copy

            from . import cback

            where = ",".join(str(self.names.index(p.name)) for p in plans)
            tag = cback.code_version() + "|states|" + where
            kern = cback.kernel(self._cache_key(tag, initial=False), lambda: program, values, self.integrator)
            if kern is not None:
                kern = copy.copy(kern)
                kern.x0 = kern.x0.copy()
                kern.x0[: len(flat)] = flat  # initial states are data: one probe kernel for any
                res, _, _ = kern.run(t, {k: arrays[k] for k in kern.inputs})
        if res is None:
            res, _ = PythonBank(program, values, self.integrator).run(t, arrays)
        out: dict[str, dict[str, np.ndarray]] = {p.name: {} for p in plans}
        for i, q in enumerate(probes):
            gen, state = q.name.rsplit(".", 1)
            out[gen][state] = res[i]
        return out

    def stream(self, *, backend: Backend | None = None) -> Any:
        """A streaming evaluator: ``s.step(t, sample) -> (residuals, flags)`` arrays in bank order."""
        use = backend or self.backend
        if use == "c":
            if self._c is None:
                raise SolverError("the C backend is not available")
            return self._c.stream()
        return self._python.stream()
