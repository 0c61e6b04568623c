"""The FDI unit: a model, its binding, a residual bank and the unit's parameter values.

One type, :class:`FdiUnit`, and one builder, :func:`build_unit`, for every caller: a single
run and a campaign worker build it from a scenario (:func:`scenario_unit`: the scenario's
bank choice, binding overrides and parameter draw), a replay from the model file alone (the
binding and the bank file beside it). The binding file (:mod:`testbed.config.binding`) says
how the model meets the aircraft or its logs; the bank choice resolves to (names,
generators); the parameters are the model's nominal values, or those scaled by factors drawn
from U[1 - e, 1 + e] with a recorded seed (:meth:`FdiUnit.drawn`; the parameter groups the
binding names as exact, physical constants and the home point, stay exact).

A unit evaluates any :class:`~testbed.signals.flight.Flight`: a time base and known signals
by name, simulated or logged (:meth:`FdiUnit.evaluate`).
"""

from __future__ import annotations

import hashlib
import json
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import TYPE_CHECKING, Any, TypedDict

import numpy as np

from fdi.errors import ModelError, did_you_mean
from fdi.model import StructuralModel, load_model
from fdi.resgen import ConditionedSearch, ResidualGenerator
from fdi.resgen.bankspec import load_bank_spec, structure_hash, unique_names
from testbed.config import BankChoice, ModelBinding, Scenario, bank_file, load_binding
from testbed.config.scenario import Integrator, packaged_models, resolve_model
from testbed.errors import ScenarioError
from testbed.truth.parameters import load_parameters, parameters_path

from .binding import Binding, bind

if TYPE_CHECKING:  # pragma: no cover
    from fdi.numeric import BankResult, ResidualBank
    from testbed.signals.flight import Flight


def seed_streams(root: int, n_calibration: int) -> dict[str, Any]:
    """Child seeds of the root seed (``SeedSequence(root).spawn``): FDI parameters, the run's
    flight, and one per calibration flight."""
    children = np.random.SeedSequence(root).spawn(2 + n_calibration)
    as_int = [int(c.generate_state(1, dtype=np.uint32)[0]) for c in children]
    return {"parameters": as_int[0], "flight": as_int[1], "calibration": tuple(as_int[2:])}


@dataclass(frozen=True)
class BiasState:
    """A sensor turn-on bias the unit estimates online: the known variable it sits on, its
    datasheet prior (1-sigma) and its wander (Gauss-Markov correlation time)."""

    variable: str
    std: float
    tau: float | None = None


@dataclass(frozen=True)
class FdiUnit:
    """Everything one FDI unit evaluates a flight with, built and checked once."""

    model: StructuralModel
    model_file: Path
    declared: ModelBinding  #: the model's binding file
    names: tuple[str, ...]
    generators: tuple[ResidualGenerator, ...]
    bank: ResidualBank
    parameters: dict[str, float]
    source: str  #: where the bank came from (a bank file, a list, the search)
    binding: Binding | None = None  #: truth-log channels (None: a unit of recorded logs only)
    #: parameter -> its group in the aircraft's parameter file (what a draw keeps exact)
    parameter_groups: dict[str, str] = field(default_factory=dict)
    model_hash: str = ""

    # ----------------------------------------------------------------- what it is
    @property
    def nominal(self) -> dict[str, float]:
        """The model's nominal parameter values (its parameter file)."""
        sym = self.model.symbolic
        return dict(sym.parameters) if sym is not None else {}

    @property
    def factors(self) -> dict[str, float]:
        """Parameter -> its value over the nominal one (1 where the nominal is 0)."""
        nominal = self.nominal
        return {k: (v / nominal[k] if nominal.get(k) else 1.0) for k, v in self.parameters.items()}

    @property
    def sensitivity(self) -> dict[str, tuple[str, ...]]:
        """Residual id -> structural faults (equations) it is sensitive to."""
        return {n: tuple(g.faults) for n, g in zip(self.names, self.generators, strict=True)}

    @property
    def reads(self) -> dict[str, tuple[str, ...]]:
        """Residual id -> the known variables its equations read."""
        eq = {e.name: e for e in self.model.equations}
        return {
            n: tuple(dict.fromkeys(k for e in g.mso for k in eq[e].knowns))
            for n, g in zip(self.names, self.generators, strict=True)
        }

    @property
    def units(self) -> dict[str, str]:
        """Variable -> its unit in the model."""
        sym = self.model.symbolic
        return {n: v.unit for n, v in sym.variables.items()} if sym is not None else {}

    @property
    def highlight_residual(self) -> str | None:
        """The binding's highlighted residual: the generator with its residual equation over
        its required equations whose set is closest to its reference set."""
        return self.declared.highlighted(self.names, self.generators)

    @property
    def angle_residuals(self) -> frozenset[str]:
        angles = set(self.declared.angle_residuals)
        return frozenset(n for n, g in zip(self.names, self.generators, strict=True) if g.residual in angles)

    @property
    def biases(self) -> tuple[BiasState, ...]:
        """The turn-on biases of the bank's measured inputs, from the binding's datasheet figures."""
        out = []
        inputs = set(self.bank.inputs)
        for channel, entry in self.declared.sensors.items():
            if entry.bias_std is None:
                continue
            for var in sorted(v for v in inputs if v in self.declared.variables_of(channel)):
                out.append(BiasState(var, float(entry.bias_std), entry.bias_tau))
        return tuple(out)

    def bank_hash(self) -> str:
        payload = [(n, list(g.mso), g.residual) for n, g in zip(self.names, self.generators, strict=True)]
        return hashlib.sha256(json.dumps(payload).encode()).hexdigest()[:16]

    def digest(self) -> str:
        """What a calibration of this unit depends on: model structure, bank, binding, parameters."""
        binding = hashlib.sha256(Path(self.declared.source).read_bytes()).hexdigest()[:16]
        payload = [self.model_hash, self.bank_hash(), binding, sorted(self.parameters.items())]
        return hashlib.sha256(json.dumps(payload).encode()).hexdigest()[:16]

    # ----------------------------------------------------------------- other units
    def with_parameters(self, values: Mapping[str, float]) -> FdiUnit:
        """The same unit with some parameter values replaced (identified or drawn values; the
        bank is not rebuilt: its compiled kernel takes parameters at run time)."""
        if not values:
            return self
        params = dict(self.parameters)
        params.update({k: float(v) for k, v in values.items()})
        return replace(self, bank=self.bank.with_parameters(params), parameters=params)

    def with_observers(self, gains: Mapping[str, Sequence[float]]) -> FdiUnit:
        """The same unit with designed observer gains (residual -> K, one per state; a
        residual left out keeps K = 0, its open loop). The kernel is not rebuilt.

        Raises
        ------
        SolverError
            When the unit's bank has no observers, or for a residual without one.
        """
        if not gains:
            return self
        from fdi.errors import SolverError

        if not self.bank.observers:
            raise SolverError("this FDI unit's bank was built without observers (scenario fdi.observer)")
        states = dict(zip(self.names, (g.dynamic for g in self.generators), strict=True))
        full = {n: list(gains.get(n, [0.0] * len(states[n]))) for n in self.bank.observers}
        unknown = sorted(set(gains) - set(full))
        if unknown:
            raise SolverError(f"no observer on residual '{unknown[0]}'")
        return replace(self, bank=self.bank.with_gains(full))

    def drawn(self, margin: float, seed: int) -> FdiUnit:
        """The unit whose parameters are the nominal ones scaled by factors drawn from
        U[1 - margin, 1 + margin] with ``seed`` (the groups the binding names as exact stay)."""
        from fdi.numeric import perturb_parameters

        nominal = self.nominal
        keep = [p for p in nominal if self.parameter_groups.get(p) in self.declared.exact_parameter_groups]
        values = perturb_parameters(nominal, margin=margin, seed=seed, keep=keep)
        return self.with_parameters(values)

    def bank_with(self, changes: Mapping[str, float]) -> ResidualBank:
        """A bank with some parameters changed (an emulated parameter fault)."""
        return self.bank.with_parameters({**self.parameters, **changes})

    # ----------------------------------------------------------------- a flight
    def evaluable(self, flight: Flight) -> dict[str, str]:
        """Residual -> why it cannot run on ``flight`` ('' when it can): it reads a variable
        the flight does not log, or one the flight's producer judged unusable."""
        out = {}
        for n, reads in self.reads.items():
            miss = [v for v in reads if v in flight.missing]
            bad = [v for v in reads if v in flight.unusable]
            if miss:
                out[n] = "reads " + ", ".join(miss) + " (not logged)"
            elif bad:
                out[n] = "reads " + ", ".join(bad) + f" ({flight.unusable_reason(bad)})"
            else:
                out[n] = ""
        return out

    def evaluate(self, flight: Flight, *, signals: Mapping[str, np.ndarray] | None = None) -> BankResult:
        """Residuals of a flight (``signals`` replaces known signals, for emulated faults).

        A residual that cannot run on the flight (:meth:`evaluable`) is NaN throughout: NaN
        inputs alone do not make every such residual NaN (a generator with an integrated state
        keeps the state's previous value where its step cannot be taken).
        """
        sig = flight.inputs(tuple(self.bank.inputs))
        if signals:
            sig.update(signals)
        gone = [n for n, why in self.evaluable(flight).items() if why]
        if not gone:
            return self.bank.run(flight.time, sig)
        with np.errstate(all="ignore"):
            out = self.bank.run(flight.time, sig)
        nan = np.full(len(flight.time), np.nan)
        return replace(out, residuals={**out.residuals, **dict.fromkeys(gone, nan)})


# --------------------------------------------------------------------------- the builder


def model_path(value: str | Path, base: Path | None = None) -> Path:
    """``carbonz_t28`` -> the packaged model; a path (relative to ``base``) otherwise.

    Raises
    ------
    ScenarioError
        When the file does not exist (with the packaged models when a bare name was given).
    """
    p = resolve_model(str(value), base or Path.cwd())
    if not p.is_file():
        from fdi.resources import models_dir

        hint = f" (packaged models: {', '.join(packaged_models())})" if p.parent == models_dir() else ""
        raise ScenarioError(f"model file not found: {p}{hint}")
    return p.resolve()


def resolve_bank(
    choice: BankChoice, model: StructuralModel, path: Path
) -> tuple[list[str], list[ResidualGenerator], str]:
    """(names, generators, source) of a bank choice; ``path`` is the model's bank file."""
    if choice.kind == "selected":
        names, gens = load_bank_spec(path, model)
        return names, gens, str(path.name)
    if choice.kind == "all":
        from .cache import all_generators

        names, gens = all_generators(model)
        return names, gens, f"all valid generators of the fault-driven search ({len(gens)})"
    names = []
    gens = []
    singular_used: list[str] = []
    if choice.names:
        shipped_names, shipped = load_bank_spec(path, model)
        by_name = dict(zip(shipped_names, shipped, strict=True))
        for n in choice.names:
            if n not in by_name:
                raise ScenarioError(f"fdi.bank: no generator '{n}' in {path.name}{did_you_mean(n, by_name)}")
            names.append(n)
            gens.append(by_name[n])
    search = ConditionedSearch(model) if choice.inline else None
    for i, g in enumerate(choice.inline):
        assert search is not None
        missing = [e for e in g.mso if e not in model.eq_index]
        if missing:
            raise ScenarioError(
                f"fdi.bank[{len(choice.names) + i}]: equations {missing} are not in model '{model.name}'"
                f"{did_you_mean(missing[0], model.eq_index)}"
            )
        # a well-conditioned matching when there is one; the declared var_s otherwise (the
        # user asked for this set), and the source says which singular edges it needs
        built = search.build(g.mso, g.residual)
        gen = built.generator
        singular_used += [f"{e.equation}->{e.variable}" for e in built.singular]
        if not gen.valid:
            raise ScenarioError(
                f"fdi.bank[{len(choice.names) + i}]: no valid residual generator: {gen.reason}"
            )
        gens.append(gen)
        names.append(g.name or unique_names([*gens])[-1])
    if len(set(names)) != len(names):
        raise ScenarioError(f"fdi.bank: duplicate generator names {sorted(names)}")
    note = f" (singular var_s edges used: {', '.join(sorted(set(singular_used)))})" if singular_used else ""
    return names, gens, "scenario list" + note


class _BankOptions(TypedDict, total=False):
    """The keyword arguments :func:`build_unit` passes on to ``ResidualBank`` when given."""

    integrator: Integrator


def build_unit(
    model: str | Path,
    *,
    binding: Path | None = None,
    bank: BankChoice | Path | None = None,
    aircraft: str | None = None,
    overrides: Sequence[tuple[str, str]] = (),
    integrator: Integrator | None = None,
    loaded: StructuralModel | None = None,
    observers: bool = False,
) -> FdiUnit:
    """Load the model, check its binding, resolve the bank and build it with the nominal
    parameters: the one builder of an FDI unit (module docstring).

    ``observers`` builds every dynamic generator in observer form with zero gains (the open
    loop's numbers until :meth:`FdiUnit.with_observers` sets designed gains).

    ``aircraft`` asks for a binding to that truth aircraft (a unit that evaluates simulated
    flights, with ``overrides`` of its signal binding); without it a binding of recorded logs
    is accepted too. ``bank`` is a bank choice, a bank file, or None (the bank file beside the
    model). ``loaded`` is the model when the caller has already loaded it.

    Raises
    ------
    ScenarioError
        A missing or invalid model, binding or bank file, binding problems, unknown generator
        names, invalid inline generators, bank inputs bound to no channel.
    """
    from fdi.numeric import ResidualBank

    path = model_path(model)
    m = loaded
    if m is None:
        try:
            m = load_model(path)
        except ModelError as exc:
            raise ScenarioError(f"model: {exc}") from None
    declared = load_binding(m, path, binding, truth=aircraft is not None)
    if aircraft is not None and declared.aircraft != aircraft:
        raise ScenarioError(
            f"{declared.source}: binds model '{m.name}' to aircraft '{declared.aircraft}', "
            f"but the scenario flies '{aircraft}'"
        )
    groups: dict[str, str] = {}
    checked: Binding | None = None
    if declared.aircraft is not None:
        truth = load_parameters(parameters_path(declared.aircraft))
        groups = dict(truth.groups)
        if aircraft is not None:
            checked = bind(m, declared, overrides, parameters=truth)
    if isinstance(bank, BankChoice):
        names, gens, source = resolve_bank(bank, m, bank_file(path))
    else:
        bpath = Path(bank) if bank is not None else bank_file(path)
        if not bpath.is_file():
            raise ScenarioError(
                f"model '{m.name}' has no bank file {bpath}: write one with `testbed replay --model {m.name} "
                f"--write-bank {bpath}` (or `testbed bank`)"
            )
        try:
            names, gens = load_bank_spec(bpath, m)
        except ModelError as exc:
            raise ScenarioError(f"bank: {exc}") from None
        source = bpath.name
    assert m.symbolic is not None
    params = dict(m.symbolic.parameters)
    kw: _BankOptions = {"integrator": integrator} if integrator is not None else {}
    injected = (
        {n: [0.0] * len(g.dynamic) for n, g in zip(names, gens, strict=True) if g.dynamic}
        if observers
        else None
    )
    rb = ResidualBank(m, gens, names=names, parameters=params, observers=injected, **kw)
    if checked is not None:
        unbound = [k for k in rb.inputs if k not in checked.mapping]
        if unbound:
            raise ScenarioError(f"bank inputs {unbound} are not bound to flight-log channels")
    return FdiUnit(
        model=m,
        model_file=path,
        declared=declared,
        names=tuple(names),
        generators=tuple(gens),
        bank=rb,
        parameters=params,
        source=source,
        binding=checked,
        parameter_groups=groups,
        model_hash=structure_hash(m),
    )


def scenario_unit(scenario: Scenario, *, seed: int, model: StructuralModel | None = None) -> FdiUnit:
    """The FDI unit of a scenario: :func:`build_unit` with the scenario's model, aircraft,
    bank choice, binding overrides and integrator, its parameters drawn with ``seed``
    within ``fdi.parameter_error``.

    Raises
    ------
    ScenarioError
        As :func:`build_unit`, prefixed with the scenario file.
    """
    try:
        base = build_unit(
            scenario.model,
            bank=scenario.fdi.bank,
            aircraft=scenario.aircraft,
            overrides=scenario.fdi.binding,
            integrator=scenario.fdi.integrator,
            loaded=model,
            observers=scenario.fdi.observer is not None,
        )
    except ScenarioError as exc:
        msg = str(exc)
        if msg.startswith("model:"):
            raise ScenarioError(f"{scenario.source}: {msg}") from None
        raise
    return base.drawn(scenario.fdi.parameter_error, seed)


def file_digest(paths: list[Path]) -> str:
    h = hashlib.sha256()
    for p in sorted(paths):
        h.update(str(p.name).encode())
        h.update(p.read_bytes())
    return h.hexdigest()[:16]


__all__ = ["BiasState", "FdiUnit", "build_unit", "model_path", "scenario_unit", "seed_streams"]
