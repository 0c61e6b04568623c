"""The FDI side of a run: model, binding, residual bank and perturbed parameters.

Built once per run from the scenario (:func:`build_fdi`). The model's binding file
(:mod:`testbed.config.binding`) says how the model meets the aircraft; the bank choice
resolves to (names, generators); the FDI parameters are the model's nominal values scaled
by factors drawn from U[1 - e, 1 + e] with the scenario's root seed (one FDI unit: the
calibration flights and the run share them). The parameter groups the binding names as
exact (physical constants, the home point) stay exact.
"""

from __future__ import annotations

import hashlib
import json
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from fdi.errors import ModelError, did_you_mean
from fdi.model import StructuralModel, load_model
from fdi.resgen import ConditionedSearch, ResidualGenerator
from fdi.resgen.bankspec import load_bank_spec, structure_hash, unique_names
from testbed.config import ModelBinding, Scenario, ThresholdPolicy, bank_file, load_binding
from testbed.errors import ScenarioError
from testbed.truth.parameters import load_parameters, parameters_path

from .binding import Binding, bind

if TYPE_CHECKING:  # pragma: no cover
    from fdi.numeric import BankResult, ResidualBank
    from testbed.truth import FlightLog


def seed_streams(root: int, n_calibration: int) -> dict[str, Any]:
    """Child seeds of the root seed (``SeedSequence(root).spawn``): FDI parameters, the run's
    flight, and one per calibration flight."""
    children = np.random.SeedSequence(root).spawn(2 + n_calibration)
    as_int = [int(c.generate_state(1, dtype=np.uint32)[0]) for c in children]
    return {"parameters": as_int[0], "flight": as_int[1], "calibration": tuple(as_int[2:])}


def resolve_bank(
    scenario: Scenario, model: StructuralModel
) -> tuple[list[str], list[ResidualGenerator], str]:
    """(names, generators, source) of the scenario's bank choice."""
    choice = scenario.fdi.bank
    path = bank_file(scenario.model)
    if choice.kind == "selected":
        names, gens = load_bank_spec(path, model)
        return names, gens, str(path.name)
    if choice.kind == "all":
        from .cache import all_generators

        names, gens = all_generators(model, path)
        return names, gens, f"all valid generators of the fault-driven search ({len(gens)})"
    names: list[str] = []
    gens: list[ResidualGenerator] = []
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


def fdi_parameters(
    scenario: Scenario, model: StructuralModel, seed: int, binding: ModelBinding
) -> tuple[dict[str, float], dict[str, float]]:
    """(perturbed parameters, their factors) of the FDI unit."""
    from fdi.numeric import perturb_parameters

    assert model.symbolic is not None
    nominal = dict(model.symbolic.parameters)
    groups = load_parameters(parameters_path(scenario.aircraft)).groups
    keep = [p for p in nominal if groups.get(p) in binding.exact_parameter_groups]
    values = perturb_parameters(nominal, margin=scenario.fdi.parameter_error, seed=seed, keep=keep)
    factors = {k: (values[k] / v if v != 0 else 1.0) for k, v in nominal.items()}
    return values, factors


@dataclass
class FdiSetup:
    """Everything the FDI side of a run needs, built and checked once."""

    model: StructuralModel
    declared: ModelBinding  #: the model's binding file
    binding: Binding  #: its signal binding with the scenario's overrides
    names: tuple[str, ...]
    generators: tuple[ResidualGenerator, ...]
    bank: ResidualBank
    parameters: dict[str, float]
    factors: dict[str, float]
    source: str
    model_hash: str

    @property
    def sensitivity(self) -> dict[str, tuple[str, ...]]:
        """Residual id -> structural faults (equations) it is sensitive to."""
        return {n: tuple(g.faults) for n, g in zip(self.names, self.generators, strict=True)}

    @property
    def highlight_residual(self) -> str | None:
        """The binding's highlighted residual: the generator with its residual equation over
        its required equations whose set is closest to its reference set."""
        return self.declared.highlighted(self.names, self.generators)

    @property
    def angle_residuals(self) -> frozenset[str]:
        angles = set(self.declared.angle_residuals)
        return frozenset(n for n, g in zip(self.names, self.generators, strict=True) if g.residual in angles)

    def conditioned(
        self, result: BankResult, time: np.ndarray, policy: ThresholdPolicy
    ) -> dict[str, np.ndarray]:
        """Residuals wrapped (angles) and tared over the policy's baseline window."""
        from .detection import condition

        angles = self.angle_residuals
        return {
            n: condition(
                result.residuals[n],
                time,
                settling=policy.settling,
                baseline=policy.baseline,
                angle=n in angles,
                lowpass=policy.lowpass,
            )
            for n in self.names
        }

    def bank_hash(self) -> str:
        payload = [(n, list(g.mso), g.residual) for n, g in zip(self.names, self.generators, strict=True)]
        return hashlib.sha256(json.dumps(payload).encode()).hexdigest()[:16]

    def evaluate(self, log: FlightLog, *, signals: Mapping[str, np.ndarray] | None = None) -> BankResult:
        """Residuals of a flight log (``signals`` replaces bound channels, for emulated faults)."""
        sig = self.binding.signals_from(log, self.bank.inputs)
        if signals:
            sig.update(signals)
        return self.bank.run(log.time, sig)

    def with_parameters(self, changes: Mapping[str, float]) -> ResidualBank:
        """A bank with some FDI parameters changed (emulated parameter faults)."""
        from fdi.numeric import ResidualBank

        params = dict(self.parameters)
        params.update(changes)
        return ResidualBank(
            self.model,
            self.generators,
            names=self.names,
            parameters=params,
            integrator=self.bank.integrator,
        )


def build_fdi(scenario: Scenario, *, seed: int, model: StructuralModel | None = None) -> FdiSetup:
    """Load the model, check the binding, resolve the bank and build it with perturbed parameters.

    Raises
    ------
    ScenarioError
        Binding problems, unknown generator names, invalid inline generators.
    """
    from fdi.numeric import ResidualBank

    if model is None:
        try:
            model = load_model(scenario.model)
        except ModelError as exc:
            raise ScenarioError(f"{scenario.source}: model: {exc}") from None
    params_truth = load_parameters(parameters_path(scenario.aircraft))
    declared = load_binding(model, scenario.model)
    if declared.aircraft != scenario.aircraft:
        raise ScenarioError(
            f"{declared.source}: binds model '{model.name}' to aircraft '{declared.aircraft}', "
            f"but the scenario flies '{scenario.aircraft}'"
        )
    binding = bind(model, declared, scenario.fdi.binding, parameters=params_truth)
    names, gens, source = resolve_bank(scenario, model)
    values, factors = fdi_parameters(scenario, model, seed, declared)
    bank = ResidualBank(model, gens, names=names, parameters=values, integrator=scenario.fdi.integrator)
    unbound = [k for k in bank.inputs if k not in binding.mapping]
    if unbound:
        raise ScenarioError(f"bank inputs {unbound} are not bound to flight-log channels")
    return FdiSetup(
        model=model,
        declared=declared,
        binding=binding,
        names=tuple(names),
        generators=tuple(gens),
        bank=bank,
        parameters=values,
        factors=factors,
        source=source,
        model_hash=structure_hash(model),
    )


def file_digest(paths: list[Path]) -> str:
    h = hashlib.sha256()
    for p in sorted(paths):
        h.update(str(p.name).encode())
        h.update(p.read_bytes())
    return h.hexdigest()[:16]
