"""The FDI unit of a replay: model, binding, residual bank and its parameters.

Built from the model file alone (no scenario, no truth aircraft): the binding beside the
model (or ``--binding``), the bank file beside it (or ``--bank``), the model's parameter
file as the prior values. The bank runs on every flight with all its generators; a generator
whose known signals a flight does not log (or whose channel the validity monitor dropped)
gives NaN there and is left out of that flight's detection.
"""

from __future__ import annotations

import hashlib
import json
from collections.abc import Mapping
from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np

from fdi.errors import ModelError
from fdi.model import StructuralModel, load_model
from fdi.resgen import ResidualGenerator
from fdi.resgen.bankspec import load_bank_spec, structure_hash
from testbed.config import ThresholdPolicy, bank_file
from testbed.config.binding import ModelBinding, load_binding
from testbed.config.scenario import packaged_models, resolve_model
from testbed.errors import ScenarioError

from .flight import Flight, log_map


@dataclass
class ReplayUnit:
    """Everything a replay evaluates a flight with."""

    model: StructuralModel
    model_file: Path
    declared: ModelBinding
    names: tuple[str, ...]
    generators: tuple[ResidualGenerator, ...]
    bank: object  #: fdi.numeric.ResidualBank
    parameters: dict[str, float]
    source: str

    @property
    def policy(self) -> ThresholdPolicy:
        return log_map(self.declared).thresholds

    @property
    def units(self) -> dict[str, str]:
        sym = self.model.symbolic
        return {n: v.unit for n, v in sym.variables.items()} if sym is not None else {}

    @property
    def sensitivity(self) -> dict[str, tuple[str, ...]]:
        """Residual -> structural faults it is sensitive to."""
        return {n: tuple(g.faults) for n, g in zip(self.names, self.generators, strict=True)}

    @property
    def reads(self) -> dict[str, tuple[str, ...]]:
        """Residual -> the known variables its equations read."""
        eq = {e.name: e for e in self.model.equations}
        return {
            n: tuple(dict.fromkeys(k for e in g.mso for k in eq[e].knowns))
            for n, g in zip(self.names, self.generators, strict=True)
        }

    @property
    def angle_residuals(self) -> frozenset[str]:
        angles = set(self.declared.angle_residuals)
        return frozenset(n for n, g in zip(self.names, self.generators, strict=True) if g.residual in angles)

    @property
    def highlight_residual(self) -> str | None:
        """The binding's highlighted residual (as :class:`testbed.run.unit.FdiUnit` picks it)."""
        return self.declared.highlighted(self.names, self.generators)

    def bank_hash(self) -> str:
        payload = [(n, list(g.mso), g.residual) for n, g in zip(self.names, self.generators, strict=True)]
        return hashlib.sha256(json.dumps(payload).encode()).hexdigest()[:16]

    def digest(self) -> str:
        """What a calibration of this unit depends on: model structure, bank, binding, priors."""
        binding = hashlib.sha256(Path(self.declared.source).read_bytes()).hexdigest()[:16]
        payload = [structure_hash(self.model), self.bank_hash(), binding, sorted(self.parameters.items())]
        return hashlib.sha256(json.dumps(payload).encode()).hexdigest()[:16]

    def with_parameters(self, values: Mapping[str, float]) -> ReplayUnit:
        """The same unit with some parameters changed (identified values)."""
        params = dict(self.parameters)
        params.update(values)
        return replace(self, bank=self.bank.with_parameters(values), parameters=params)  # type: ignore[attr-defined]

    def evaluate(self, flight: Flight):  # -> fdi.numeric.BankResult
        """Residuals of a flight: NaN throughout for the generators that read a signal it does
        not log or a channel the validity monitor failed (:meth:`evaluable`).

        NaN inputs alone do not make every such residual NaN: a generator with an integrated
        state keeps the state's previous value where its step cannot be taken, and its residual
        stays finite; calibration must not pool those samples.
        """
        bank = self.bank
        with np.errstate(all="ignore"):
            out = bank.run(flight.time, flight.inputs(tuple(bank.inputs)))  # type: ignore[attr-defined]
        gone = [n for n, why in self.evaluable(flight).items() if why]
        if gone:
            nan = np.full(len(flight.time), np.nan)
            out = replace(out, residuals={**out.residuals, **dict.fromkeys(gone, nan)})
        return out

    def conditioned(self, result, time: np.ndarray, policy: ThresholdPolicy) -> dict[str, np.ndarray]:
        """Residuals wrapped (angles), tared over the policy's baseline and low-passed."""
        from testbed.run.detect.bands import condition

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

    def evaluable(self, flight: Flight) -> dict[str, str]:
        """Residual -> why it cannot run on ``flight`` ('' when it can)."""
        failed = set(flight.failed)
        out = {}
        for n, reads in self.reads.items():
            miss = [v for v in reads if v in flight.missing]
            bad = [v for v in reads if v in failed]
            if miss:
                out[n] = "reads " + ", ".join(miss) + " (not logged)"
            elif bad:
                out[n] = (
                    "reads "
                    + ", ".join(bad)
                    + " (failed: "
                    + ", ".join(sorted({r for v in bad for r in flight.validity[v].reasons}))
                    + ")"
                )
            else:
                out[n] = ""
        return out


def model_path(value: str) -> Path:
    """``carbonz_t28`` -> the packaged model; a path otherwise.

    Raises
    ------
    ScenarioError
        When the file does not exist (with the packaged model closest to the name).
    """
    p = resolve_model(value, Path.cwd())
    if not p.is_file():
        from fdi.resources import models_dir

        hint = f" (packaged models: {', '.join(packaged_models())})" if p.parent == models_dir() else ""
        raise ScenarioError(f"--model: model file not found: {p}{hint}")
    return p.resolve()


def build_unit(model: str | Path, *, binding: Path | None = None, bank: Path | None = None) -> ReplayUnit:
    """Load the model, its binding (logs allowed without an aircraft) and its bank.

    Raises
    ------
    ScenarioError
        A missing or invalid model, binding or bank file.
    """
    from fdi.numeric import ResidualBank

    path = model_path(str(model))
    try:
        m = load_model(path)
    except ModelError as exc:
        raise ScenarioError(f"--model: {exc}") from None
    declared = load_binding(m, path, binding, truth=False)
    bpath = Path(bank) if bank is not None else bank_file(path)
    if not bpath.is_file():
        raise ScenarioError(
            f"model '{m.name}' has no bank file {bpath}: write one with `testbed replay --model {m.name} "
            f"--write-bank {bpath}` (or `testbed bank`)"
        )
    try:
        names, gens = load_bank_spec(bpath, m)
    except ModelError as exc:
        raise ScenarioError(f"--bank: {exc}") from None
    assert m.symbolic is not None
    params = dict(m.symbolic.parameters)
    rb = ResidualBank(m, gens, names=names, parameters=params)
    return ReplayUnit(m, path, declared, tuple(names), tuple(gens), rb, params, bpath.name)
