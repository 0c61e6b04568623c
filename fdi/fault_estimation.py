"""Fault estimation per single-fault hypothesis, and the ranking that isolates.

A residual bank detects a fault; which component it is follows from *how well* each
structurally consistent hypothesis explains the residuals once its fault parameter is fitted.
Each hypothesis ``h`` is one scalar fault parameter ``theta`` entering the bank
(:class:`FaultModel`):

* ``bias``: the measured signals carry ``theta``; the bank sees ``y - theta`` from ``onset``;
* ``gain``: the measured signals are ``(1 + theta)`` times the truth; the bank sees
  ``y / (1 + theta)`` from ``onset``;
* ``scale``: bank parameters are ``p (1 + sign theta)`` from ``onset`` (``sign = -1``: a loss
  fraction, such as blade damage on C_T and C_P; ``+1``: a relative increase, such as a
  winding resistance), the generators' states carried over, so the hypothesis shows the
  transient a fault that starts there excites (``ResidualBank.run(changes_from=...)``);
* ``constant``: an input stuck at ``theta`` from ``onset`` (a jammed surface).

With residual ``i`` tared by its mean ``c_i`` over a reference window before ``onset`` (the
healthy bank: turn-on biases and parameter offsets removed) and weighted by its noise level
``sigma_i`` and integrated autocorrelation time ``tau_i`` (samples per independent sample),
the fit minimises over the post-alarm window

    J_h(theta) = sum_i sum_k (r_ik(theta) - c_i)^2 / (sigma_i^2 tau_i)

by Gauss-Newton with a secant derivative (a scalar, so each iteration is one bank run). For
Gaussian residuals ``J_h(theta0) - J_h(theta_hat)`` is the generalised likelihood ratio
statistic of ``h`` against the fault-free model (Basseville & Nikiforov 1993, Sec. 4.2), and
since every hypothesis has one parameter, ranking by ``J_h(theta_hat)`` is ranking by AIC or
BIC alike. The margin of the best hypothesis over the next, ``J_2 - J_1``, is twice the log
likelihood ratio between them; :func:`verdict` names the best one when the margin passes a
level (calibrated elsewhere, on fault-free and emulated data), and otherwise the ambiguity
set of every hypothesis within the level of the best.

Residuals of one bank share sensors, so their noise is cross-correlated (a 43-residual bank
of the fixed-wing UAV has about 4 independent ones). The weights above treat them as
independent; with the residuals' correlation matrix ``R`` (calibrated on fault-free data,
:class:`ResidualCorrelation`) a weighted direction ``d`` carries noise of variance
``kappa(d) = sum_k d_k' R d_k / sum_k d_k' d_k`` times what independence assumes (the
"effective number of degrees of freedom" of correlated fields, Bretherton et al. 1999). So:

* the interval is the sandwich (misspecified weighting) standard deviation
  ``sqrt(kappa(g) / g'g)`` of the Gauss-Newton fit (``g``: the derivative of the weighted
  residuals), inflated by the reduced chi-square when the fit leaves more than noise
  (quasi-likelihood dispersion; Ljung 1999, Sec. 9.2; McCullagh & Nelder 1989, Ch. 9);
* the margin of hypothesis ``h`` over the best, ``J_h - J_1``, is divided by ``kappa`` of the
  direction that tells them apart (the difference of their fitted residual vectors), never by
  less than 1: a margin in units of independent residuals;
* a margin is also compared with what the model error can produce: with the bank's
  parameters known to a relative accuracy ``delta``, a hypothesis reproduces the fault's
  effect only to about ``delta``, so it may leave ``delta^2`` of the explained cost
  ``J_0 - J_1`` unexplained. :func:`verdict` keeps in the ambiguity set every hypothesis whose
  margin is below ``delta^2 (J_0 - J_1)`` (``model_error``).

For a ``scale`` hypothesis the parameters it scales are themselves known only to a relative
standard deviation ``s`` (a parameter error margin ``e`` drawn uniformly: ``s = e / sqrt(3)``),
and a fitted factor ``1 + sign theta`` absorbs that error: :func:`with_parameter_uncertainty`
adds ``s |1 + sign theta|`` to the interval in quadrature. The other parameters' errors are not
in the interval.

The estimate *settles* at the first window end after which the estimate on every longer
window stays within its interval.

References
----------
M. Basseville and I. Nikiforov, *Detection of Abrupt Changes: Theory and Application*,
Prentice Hall, 1993 (generalised likelihood ratio).
L. Ljung, *System Identification: Theory for the User*, 2nd ed., Prentice Hall, 1999.
H. Akaike, "A new look at the statistical model identification", IEEE Trans. Automatic
Control 19(6), 1974.
C. S. Bretherton, M. Widmann, V. P. Dymnikov, J. M. Wallace and I. Bladé, "The effective
number of spatial degrees of freedom of a time-varying field", J. Climate 12(7), 1999.
P. McCullagh and J. A. Nelder, *Generalized Linear Models*, 2nd ed., Chapman & Hall, 1989.
"""

from __future__ import annotations

import fnmatch
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field, replace
from typing import Any, Literal

import numpy as np

from .errors import AnalysisError, did_you_mean

FaultKind = Literal["bias", "gain", "scale", "constant"]
KINDS: tuple[str, ...] = ("bias", "gain", "scale", "constant")

#: Interval half-width in standard deviations (about 95 %).
Z95 = 1.96


@dataclass(frozen=True)
class FaultModel:
    """How hypothesis ``hypothesis`` enters the bank: one scalar fault parameter.

    ``targets`` are bank inputs (``bias``, ``gain``, ``constant``) or bank parameter names or
    glob patterns (``scale``). ``step`` is the typical size of the parameter (the first
    secant step); ``bounds`` the physically possible range; ``sign`` the direction of a
    ``scale`` (``-1``: loss, ``+1``: increase).
    """

    hypothesis: str
    kind: FaultKind
    targets: tuple[str, ...]
    step: float
    label: str = ""
    sign: float = 1.0
    bounds: tuple[float, float] = (-math.inf, math.inf)

    def __post_init__(self) -> None:
        if self.kind not in KINDS:
            raise AnalysisError(
                f"fault model of '{self.hypothesis}': unknown kind '{self.kind}'{did_you_mean(self.kind, KINDS)}"
            )
        if not self.targets:
            raise AnalysisError(f"fault model of '{self.hypothesis}': no target")
        if not self.step > 0:
            raise AnalysisError(f"fault model of '{self.hypothesis}': step must be > 0, not {self.step}")

    @property
    def nominal(self) -> float:
        """The parameter of the fault-free bank (NaN: a stuck input starts where the input is)."""
        return math.nan if self.kind == "constant" else 0.0

    def resolve(self, bank: Any) -> tuple[str, ...]:
        """The bank inputs or parameters this model changes.

        Raises
        ------
        AnalysisError
            A target the bank cannot express (not an input, or no parameter of its kernel).
        """
        if self.kind == "scale":
            used = set(bank.used_parameters) if hasattr(bank, "used_parameters") else set(bank.parameters)
            out: list[str] = []
            for pattern in self.targets:
                hit = [p for p in fnmatch.filter(sorted(bank.parameters), pattern) if p in used]
                if not hit:
                    raise AnalysisError(
                        f"hypothesis '{self.hypothesis}': the bank has no parameter '{pattern}' to "
                        f"estimate{did_you_mean(pattern, sorted(used))}"
                    )
                out.extend(hit)
            return tuple(dict.fromkeys(out))
        missing = [v for v in self.targets if v not in bank.inputs]
        if missing:
            raise AnalysisError(
                f"hypothesis '{self.hypothesis}': '{missing[0]}' is not an input of the bank"
                f"{did_you_mean(missing[0], bank.inputs)}"
            )
        return self.targets


@dataclass(frozen=True)
class NoiseLevel:
    """A residual's noise: standard deviation and integrated autocorrelation time [samples]."""

    std: float
    tau: float = 1.0


@dataclass(frozen=True)
class ResidualCorrelation:
    """The residuals' noise correlation matrix (lag 0), estimated on fault-free data."""

    names: tuple[str, ...]
    matrix: np.ndarray

    def __post_init__(self) -> None:
        m = np.asarray(self.matrix, dtype=float)
        if m.shape != (len(self.names), len(self.names)) or not np.isfinite(m).all():
            raise AnalysisError(
                f"residual correlation: a finite {len(self.names)}x{len(self.names)} matrix is needed, "
                f"not shape {m.shape}"
            )

    @classmethod
    def estimate(cls, samples: Mapping[str, np.ndarray]) -> ResidualCorrelation:
        """From residual -> its normalised (zero-mean, unit-variance) noise samples, all of
        one length."""
        names = tuple(samples)
        if not names:
            return cls((), np.zeros((0, 0)))
        z = np.array([np.asarray(samples[n], dtype=float) for n in names])
        z = z - z.mean(axis=1, keepdims=True)
        sd = np.sqrt(np.mean(z**2, axis=1))
        z = z / np.where(sd > 0, sd, 1.0)[:, None]
        return cls(names, np.clip(z @ z.T / z.shape[1], -1.0, 1.0))

    def sub(self, names: Sequence[str]) -> np.ndarray:
        """The matrix for ``names`` (a residual it does not know: uncorrelated)."""
        at = {n: i for i, n in enumerate(self.names)}
        idx = [at.get(n, -1) for n in names]
        out = np.eye(len(names))
        for a, i in enumerate(idx):
            for b, j in enumerate(idx):
                if a != b and i >= 0 and j >= 0:
                    out[a, b] = self.matrix[i, j]
        return out

    def effective(self) -> float:
        """Effective number of independent residuals, ``tr(R)^2 / ||R||_F^2``."""
        m = np.asarray(self.matrix)
        return float(np.trace(m) ** 2 / np.sum(m * m)) if len(m) else 0.0

    def to_json(self) -> dict[str, Any]:
        return {"names": list(self.names), "matrix": np.round(np.asarray(self.matrix), 4).tolist()}

    @classmethod
    def from_json(cls, d: Mapping[str, Any]) -> ResidualCorrelation:
        return cls(tuple(d["names"]), np.asarray(d["matrix"], dtype=float).reshape(len(d["names"]), -1))


@dataclass(frozen=True)
class FaultEstimate:
    """One hypothesis's fitted fault parameter and how well it explains the residuals."""

    hypothesis: str
    kind: str
    label: str
    value: float
    std: float  #: interval: value +- Z95 std
    cost: float  #: J_h at the estimate
    glr: float  #: J_h(theta0) - J_h(theta_hat): the GLR statistic against no fault
    settled: float | None  #: window end [s] from which the estimate stays in its interval
    iterations: int
    at_bound: bool = False

    @property
    def half_width(self) -> float:
        return Z95 * self.std

    def text(self, digits: int = 3) -> str:
        """``"blade damage 0.22 +- 0.04"``."""
        return f"{self.label or self.kind} {self.value:.{digits}g} ± {self.half_width:.2g}"

    def to_json(self) -> dict[str, Any]:
        return {
            "hypothesis": self.hypothesis,
            "kind": self.kind,
            "label": self.label,
            "value": _f(self.value),
            "std": _f(self.std),
            "interval": [_f(self.value - self.half_width), _f(self.value + self.half_width)],
            "cost": _f(self.cost),
            "glr": _f(self.glr),
            "settled_s": self.settled,
            "iterations": self.iterations,
            "at_bound": self.at_bound,
            "text": self.text(),
        }


def _same_bits(a: np.ndarray, b: np.ndarray) -> bool:
    """The same shape, dtype and bytes (-0.0 is not 0.0): as ``fdi.numeric.bank.same_bits``,
    which this layer may not import."""
    a, b = np.asarray(a), np.asarray(b)
    return a.shape == b.shape and a.dtype == b.dtype and a.tobytes() == b.tobytes()


def _f(x: float, nd: int = 6) -> float | None:
    return None if not math.isfinite(x) else float(f"{x:.{nd}g}")


@dataclass(frozen=True)
class Ranking:
    """Every estimated hypothesis, best (lowest cost) first."""

    estimates: tuple[FaultEstimate, ...]
    cost0: float  #: J with no fault
    samples: int  #: fitted samples (after decimation)
    residuals: tuple[str, ...]  #: the residuals in the fit
    #: per estimate: its cost above the best's over the correlation inflation of the
    #: direction between them (0 for the best); empty: the raw cost differences
    scaled: tuple[float, ...] = ()

    def margins(self) -> dict[str, float]:
        """Hypothesis -> its correlation-scaled margin over the best (module docstring)."""
        if self.scaled:
            return {e.hypothesis: m for e, m in zip(self.estimates, self.scaled, strict=True)}
        c1 = self.estimates[0].cost if self.estimates else 0.0
        return {e.hypothesis: e.cost - c1 for e in self.estimates}

    def raw_margins(self) -> dict[str, float]:
        """Hypothesis -> ``J_h - J_best``."""
        c1 = self.estimates[0].cost if self.estimates else 0.0
        return {e.hypothesis: e.cost - c1 for e in self.estimates}

    def margin(self) -> float:
        """The smallest scaled margin of another hypothesis over the best (inf with a single
        hypothesis)."""
        if len(self.estimates) < 2:
            return math.inf if self.estimates else 0.0
        return min(m for h, m in self.margins().items() if h != self.estimates[0].hypothesis)

    def explained(self) -> float:
        """``J_0 - J_best``: what the best hypothesis explains."""
        return max(0.0, self.cost0 - self.estimates[0].cost) if self.estimates else 0.0


@dataclass(frozen=True)
class Verdict:
    """The isolation verdict of a ranking at a margin level."""

    best: str | None
    unique: bool
    candidates: tuple[str, ...]  #: the best alone, or the ambiguity set
    margins: dict[str, float] = field(default_factory=dict)  #: hypothesis -> scaled margin
    level: float = 0.0
    floor: float = 0.0  #: the model-error floor of the raw margins, ``delta^2 (J_0 - J_1)``


def verdict(ranking: Ranking, level: float, *, model_error: float = 0.0) -> Verdict:
    """The best hypothesis when every other's scaled margin reaches ``level`` and its raw
    margin the model-error floor ``model_error^2 (J_0 - J_best)``; otherwise the ambiguity
    set: the best and every hypothesis short of either."""
    if not ranking.estimates:
        return Verdict(None, False, (), {}, level)
    best = ranking.estimates[0]
    margins = ranking.margins()
    raw = ranking.raw_margins()
    floor = model_error**2 * ranking.explained()
    cand = tuple(
        e.hypothesis
        for e in ranking.estimates
        if e is best or margins[e.hypothesis] < level or raw[e.hypothesis] < floor
    )
    return Verdict(best.hypothesis, len(cand) == 1, cand, margins, level, floor)


def with_parameter_uncertainty(
    ranking: Ranking, models: Sequence[FaultModel], relative_std: float
) -> Ranking:
    """``ranking`` with each ``scale`` estimate's standard deviation widened by the relative
    uncertainty ``relative_std`` of the parameters it scales (module docstring)."""
    if not relative_std > 0:
        return ranking
    sign: dict[tuple[str, str], float] = {(m.hypothesis, m.kind): m.sign for m in models}
    out = []
    for e in ranking.estimates:
        sg = sign.get((e.hypothesis, e.kind))
        if e.kind == "scale" and sg is not None and math.isfinite(e.value):
            e = replace(e, std=math.hypot(e.std, relative_std * abs(1.0 + sg * e.value)))
        out.append(e)
    return replace(ranking, estimates=tuple(out))


def _wrap(x: np.ndarray) -> np.ndarray:
    return np.angle(np.exp(1j * x))


class FaultFit:
    """The post-alarm problem of one flight, shared by every hypothesis.

    Parameters
    ----------
    bank
        A :class:`~fdi.numeric.ResidualBank` (the fault-free FDI unit).
    time, signals
        The flight's time [s] and the bank's known signals.
    onset
        Where a hypothesis's fault starts (signal faults) and the reference window ends [s].
    window
        ``(start, end)`` of the fit [s]; the bank is evaluated up to ``end``.
    reference
        Length [s] of the reference window before ``onset`` (the residuals' tare).
    noise
        Residual -> :class:`NoiseLevel`; residuals without one (or with a zero or non-finite
        standard deviation) are left out of the fit.
    wrap
        Residuals that are differences of angles.
    decimate
        Fit every ``decimate``-th sample (the bank still runs at full rate).
    correlation
        The residuals' noise correlation; without it they count as independent.
    changes
        Bank parameters that take these values from ``onset`` in the data (a parameter fault
        emulated in the bank rather than in the signals); hypotheses act on top of them.
    nuisance
        Sensor -> (the signals it feeds, its turn-on bias standard deviation): biases present
        over the whole flight, fitted with every hypothesis under their Gaussian prior (module
        docstring).
    settle
        When given, the bank is evaluated from ``settle`` seconds before the reference window
        instead of from the flight's start (its states start mid-envelope and settle; a
        constant offset they leave is tared): the cost of a fit no longer grows with the
        time flown before the alarm.
    """

    def __init__(
        self,
        bank: Any,
        time: np.ndarray,
        signals: Mapping[str, np.ndarray],
        *,
        onset: float,
        window: tuple[float, float],
        reference: float,
        noise: Mapping[str, NoiseLevel],
        wrap: Sequence[str] = (),
        decimate: int = 5,
        correlation: ResidualCorrelation | None = None,
        changes: Mapping[str, float] | None = None,
        nuisance: Mapping[str, tuple[Sequence[str], float]] | None = None,
        settle: float | None = None,
    ) -> None:
        t = np.asarray(time, dtype=float)
        self.changes = dict(changes or {})
        start, end = window
        if not (start < end):
            raise AnalysisError(f"fault estimation: empty window [{start}, {end}]")
        keep = t <= end
        if settle is not None:  # the bank starts this long before the reference window
            keep &= t >= onset - reference - settle
        self.keep = keep
        self._targets: dict[tuple[str, str, tuple[str, ...]], tuple[str, ...]] = {}
        self.bank = bank
        self.time = t[keep]
        self.signals = {k: np.asarray(v, dtype=float)[keep] for k, v in signals.items() if k in bank.inputs}
        self.onset = float(onset)
        self.after = self.time >= self.onset
        ref = (self.time >= onset - reference) & (self.time < onset)
        fit = np.flatnonzero(self.time >= start)[:: max(1, int(decimate))]
        if not ref.any() or not len(fit):
            raise AnalysisError(
                f"fault estimation: no samples in the reference window [{onset - reference:g}, {onset:g}) "
                f"or the fit window [{start:g}, {end:g}]"
            )
        self.fit_index = fit
        self.wrap = frozenset(wrap)
        self.evaluations = 0
        self._checkpoint: Any = None  # the fault-free run's state at the onset (first _raw)
        base = self._raw(bank, self.signals)
        self._base_raw = base
        self.names: list[str] = []
        offsets, weights, share = [], [], []
        for n in bank.names:
            lv = noise.get(n)
            if lv is None or not (math.isfinite(lv.std) and lv.std > 0):
                continue
            x = base[n]
            c = x[ref]
            c = c[np.isfinite(c)]
            if len(c) == 0 or not np.isfinite(x[fit]).all():
                continue
            self.names.append(n)
            offsets.append(float(np.angle(np.mean(np.exp(1j * c)))) if n in self.wrap else float(np.mean(c)))
            # a decimated sample stands for `decimate` samples; tau of them make one independent one
            share.append(min(1.0, max(1, int(decimate)) / max(1.0, lv.tau)))
            weights.append(math.sqrt(share[-1]) / lv.std)
        if not self.names:
            raise AnalysisError("fault estimation: no residual with a noise level is finite in the window")
        self.offsets = np.array(offsets)
        self.weights = np.array(weights)
        self.correlation = correlation.sub(self.names) if correlation is not None else np.eye(len(self.names))
        self.base = self.vector(base)
        self.ref_index = np.flatnonzero(ref)
        self.nuisance_spec = [
            (name, tuple(v for v in fed if v in self.signals), float(std))
            for name, (fed, std) in (nuisance or {}).items()
            if any(v in self.signals for v in fed) and math.isfinite(std) and std > 0
        ]
        #: weighted effect of a one-sigma turn-on bias of each nuisance sensor on the
        #: fault-free bank, columns
        self.nuisance = self._nuisance_columns(self.signals, None, base)
        self.cost0 = self.penalised(self.base)
        #: independent samples in the fit
        self.effective = float(len(fit) * sum(share))
        k0 = int(np.argmax(self.after)) if self.after.any() else len(self.time) - 1
        self.k0 = k0

    def _raw(
        self, bank: Any, signals: Mapping[str, np.ndarray], changes: Mapping[str, float] | None = None
    ) -> dict[str, np.ndarray]:
        """Every residual of ``bank`` on the window with ``signals`` and, from the onset,
        ``changes`` on top of the fit's own. Once the fault-free run is known, only the
        residuals that read a signal or parameter differing from it are evaluated; the others
        are its values, bit for bit (:attr:`fdi.numeric.bank.ResidualBank.reads`)."""
        self.evaluations += 1
        merged = {**self.changes, **(changes or {})}
        first = bank is self.bank and getattr(self, "_base_raw", None) is None
        only = self._affected(signals, merged) if bank is self.bank else None
        if only is not None and not only:
            return dict(self._base_raw)
        res = bank.run(
            self.time,
            signals,
            changes_from=(self.onset, merged) if merged else None,
            only=only,
            # the fault-free run keeps the state at the onset; a hypothesis that leaves the
            # samples before it alone resumes there (the bank checks that it does)
            checkpoint_at=self.onset if first else None,
            resume=self._checkpoint if bank is self.bank and not first else None,
        )
        if first:
            self._checkpoint = res.checkpoint
        out = {n: np.asarray(res.residuals[n], dtype=float) for n in res.residuals}
        if only is not None:
            out = {n: out[n] if n in out else self._base_raw[n] for n in bank.names}
        return out

    def residuals(
        self, signals: Mapping[str, np.ndarray], changes: Mapping[str, float] | None = None
    ) -> dict[str, np.ndarray]:
        """Every residual of the bank on the fit's samples with ``signals`` (the fit's samples
        of them, :attr:`keep`) and ``changes`` from the onset on top of the fit's own."""
        return self._raw(self.bank, signals, changes)

    def _affected(self, signals: Mapping[str, np.ndarray], merged: Mapping[str, float]) -> list[str] | None:
        """The residuals a run with ``signals`` and parameter changes ``merged`` may change
        with respect to the fault-free run (None before that run exists)."""
        base_raw = getattr(self, "_base_raw", None)
        if base_raw is None:
            return None
        moved = {
            k
            for k, v in signals.items()
            if k in self.bank.inputs and v is not self.signals.get(k) and not _same_bits(v, self.signals[k])
        }
        now = {**self.bank.parameters, **self.changes}
        if any(p not in now for p in merged):
            return None  # an unknown parameter: the whole run says so
        moved |= {p for p, v in merged.items() if not _same_bits(np.array(float(v)), np.array(float(now[p])))}
        reads = self.bank.reads
        return [n for n in self.bank.names if reads[n] & moved]

    def targets_of(self, model: FaultModel) -> tuple[str, ...]:
        """``model.resolve(bank)``, once per model."""
        key = (model.hypothesis, model.kind, model.targets)
        if key not in self._targets:
            self._targets[key] = model.resolve(self.bank)
        return self._targets[key]

    def _retared(self, raw: Mapping[str, np.ndarray]) -> np.ndarray:
        """Weighted residuals of the fit window tared on their own reference means."""
        rows = []
        for n, w in zip(self.names, self.weights, strict=True):
            x = np.asarray(raw[n], dtype=float)
            ref = x[self.ref_index]
            ref = ref[np.isfinite(ref)]
            c = (
                (float(np.angle(np.mean(np.exp(1j * ref)))) if n in self.wrap else float(np.mean(ref)))
                if len(ref)
                else 0.0
            )
            d = x[self.fit_index] - c
            rows.append(w * (_wrap(d) if n in self.wrap else d))
        return np.concatenate(rows)

    def _nuisance_columns(
        self,
        signals: Mapping[str, np.ndarray],
        changes: Mapping[str, float] | None,
        raw: Mapping[str, np.ndarray],
    ) -> np.ndarray:
        """Weighted, re-tared effect of each nuisance sensor's one-sigma bias over the whole
        flight on the bank run ``(signals, changes)`` whose residuals are ``raw``."""
        ref = self._retared(raw)
        cols = []
        for _, fed, std in self.nuisance_spec:
            sig = {**signals, **{v: signals[v] + std for v in fed}}
            col = self._retared(self._raw(self.bank, sig, changes)) - ref
            cols.append(np.where(np.isfinite(col), col, 0.0))
        return np.column_stack(cols) if cols else np.zeros((len(ref), 0))

    def project(
        self, e: np.ndarray, g: np.ndarray | None = None, N: np.ndarray | None = None
    ) -> tuple[np.ndarray, float]:
        """``e`` with the nuisance biases (and a step ``delta`` along ``g``) fitted out, the
        minimiser of ``|e + g delta + N beta|^2 + |beta|^2`` (``N``: the nuisance columns
        where ``e`` was evaluated; default those of the fault-free bank).

        Returns the fitted residual vector and the prior's cost ``|beta|^2``; ``e`` and 0
        without nuisance.
        """
        N = self.nuisance if N is None else N
        if N.shape[1] == 0 or (g is not None and not float(g @ g) > 0):
            return e, 0.0
        A = N if g is None else np.column_stack([g, N])
        prior = np.ones(A.shape[1])
        if g is not None:
            prior[0] = 0.0
        try:
            x = -np.linalg.solve(A.T @ A + np.diag(prior), A.T @ e)
        except np.linalg.LinAlgError:
            return e, 0.0
        beta = x[1:] if g is not None else x
        return e + A @ x, float(beta @ beta)

    def penalised(self, e: np.ndarray) -> float:
        """``min_beta |e + N beta|^2 + |beta|^2``: the cost of ``e`` with the nuisance biases
        fitted out (``e'e`` without nuisance)."""
        fitted, prior = self.project(e)
        return float(fitted @ fitted) + prior

    def vector(self, raw: Mapping[str, np.ndarray]) -> np.ndarray:
        """Weighted, tared residuals of the fit window, residual-major."""
        rows = []
        for n, c, w in zip(self.names, self.offsets, self.weights, strict=True):
            x = raw[n][self.fit_index] - c
            if n in self.wrap:
                x = _wrap(x)
            rows.append(w * x)
        return np.concatenate(rows)

    def evaluate(self, model: FaultModel, targets: tuple[str, ...], theta: float) -> np.ndarray:
        """The weighted residual vector with ``model``'s parameter at ``theta``; samples the
        hypothesis makes non-finite keep their fault-free value (no credit for them)."""
        sig, changes = self._hypothesis(model, targets, theta)
        e = self.vector(self._raw(self.bank, sig, changes))
        return np.where(np.isfinite(e), e, self.base)

    def _hypothesis(
        self, model: FaultModel, targets: tuple[str, ...], theta: float
    ) -> tuple[dict[str, np.ndarray], dict[str, float] | None]:
        """The bank's signals and parameter changes from the onset under ``model`` at ``theta``."""
        sig, changes = dict(self.signals), None
        if model.kind == "scale":
            factor = 1.0 + model.sign * theta
            now = {**self.bank.parameters, **self.changes}
            changes = {p: now[p] * factor for p in targets}
        else:
            sig = dict(sig)
            for v in targets:
                x = sig[v]
                if model.kind == "bias":
                    sig[v] = np.where(self.after, x - theta, x)
                elif model.kind == "gain":
                    sig[v] = np.where(self.after, x / (1.0 + theta), x)
                else:
                    sig[v] = np.where(self.after, theta, x)
        return sig, changes

    def inflation(self, d: np.ndarray) -> float:
        """``kappa(d)``: the noise variance along weighted direction ``d`` over what independent
        residuals give (module docstring); at least 1."""
        D = np.asarray(d, dtype=float).reshape(len(self.names), -1)
        dd = float(np.sum(D * D))
        if not dd > 0:
            return 1.0
        return max(1.0, float(np.sum(D * (self.correlation @ D))) / dd)

    def estimate(self, model: FaultModel, *, iterations: int = 6) -> FaultEstimate:
        """Fit ``model``'s parameter (Gauss-Newton with a secant derivative, bounded)."""
        return self._fit(model, iterations)[0]

    def _fit(
        self, model: FaultModel, iterations: int, *, local: bool = True
    ) -> tuple[FaultEstimate, np.ndarray]:
        """Fit ``model``; the nuisance biases' effect is taken at the fitted fault when
        ``local`` (one bank run per nuisance sensor), else on the fault-free bank."""
        targets = self.targets_of(model)
        lo, hi = model.bounds
        if model.kind == "constant":
            theta0 = float(np.mean([self.signals[v][self.k0] for v in targets]))
            e0 = self.evaluate(model, targets, theta0)
        else:
            theta0, e0 = 0.0, self.base
        h = model.step
        theta1 = float(np.clip(theta0 + h, lo, hi))
        if theta1 == theta0:
            theta1 = float(np.clip(theta0 - h, lo, hi))
        e1 = self.evaluate(model, targets, theta1)
        g = (e1 - e0) / (theta1 - theta0)
        best_t, best_e = (theta0, e0) if e0 @ e0 <= e1 @ e1 else (theta1, e1)
        prev_t, prev_e = theta1, e1
        its = 1
        for _ in range(iterations):
            gg = float(g @ g)
            if not gg > 0:
                break
            step = -float(g @ best_e) / gg
            trial = float(np.clip(best_t + step, lo, hi))
            if abs(trial - best_t) < 1e-6 * h:
                break
            et = self.evaluate(model, targets, trial)
            its += 1
            # secant through the two nearest points
            g = (et - prev_e) / (trial - prev_t) if trial != prev_t else g
            prev_t, prev_e = trial, et
            if et @ et < best_e @ best_e:
                converged = abs(trial - best_t) < 1e-3 * h
                best_t, best_e = trial, et
                if converged:
                    break
            else:
                # overshoot: halve towards the best point once
                mid = 0.5 * (best_t + trial)
                em = self.evaluate(model, targets, mid)
                its += 1
                if em @ em < best_e @ best_e:
                    g = (em - best_e) / (mid - best_t) if mid != best_t else g
                    best_t, best_e = mid, em
                else:
                    break
        settled_e, settled_t = best_e, best_t
        # the nuisance turn-on biases fitted jointly with a last linearised step in theta,
        # their effect taken where the hypothesis was fitted (a bias changes how the bank
        # responds to the fault, not only its offset)
        N = None
        if self.nuisance_spec and local:
            sig, changes = self._hypothesis(model, targets, best_t)
            N = self._nuisance_columns(sig, changes, self._raw(self.bank, sig, changes))
        # The joint step moves theta along directions the linearised biases share with the
        # fault (a Pitot or barometer bias and blade damage both move the advance ratio), and
        # moves it too far where the bias effect is nonlinear: the estimate stays the
        # hypothesis's own fit, the cost (what ranks) is the one with the biases fitted out.
        fitted, prior = self.project(best_e, g, N)
        best_e = fitted
        cost = float(fitted @ fitted) + prior
        gg = float(g @ g)
        chi = cost / max(1.0, self.effective - 1.0)  # reduced chi-square, one parameter
        std = math.sqrt(max(1.0, chi) * self.inflation(g) / gg) if gg > 0 else math.inf
        settled = self._settled(g, settled_e, settled_t, std)
        cost_free = self.cost0 if model.kind != "constant" else self.penalised(e0)
        est = FaultEstimate(
            hypothesis=model.hypothesis,
            kind=model.kind,
            label=model.label,
            value=best_t,
            std=std,
            cost=cost,
            glr=max(0.0, min(self.cost0, cost_free) - cost),
            settled=settled,
            iterations=its,
            at_bound=bool(best_t <= lo or best_t >= hi),
        )
        return est, best_e

    def _settled(self, g: np.ndarray, e: np.ndarray, theta: float, std: float) -> float | None:
        """First window end after which the one-step estimate on every longer window stays
        within ``Z95 std`` of ``theta``."""
        m = len(self.fit_index)
        G = g.reshape(len(self.names), m)
        E = e.reshape(len(self.names), m)
        num = np.cumsum((G * E).sum(axis=0))
        den = np.cumsum((G * G).sum(axis=0))
        with np.errstate(divide="ignore", invalid="ignore"):
            est = theta - num / den
        inside = np.isfinite(est) & (np.abs(est - theta) <= Z95 * std)
        if not inside[-1]:
            return None
        out = np.flatnonzero(~inside)
        k = int(out[-1]) + 1 if len(out) else 0
        return float(self.time[self.fit_index[min(k, m - 1)]])

    def rank(self, models: Sequence[FaultModel], *, iterations: int = 6, local: int = 3) -> Ranking:
        """Estimate every model; a hypothesis with several models keeps its best fit. Margins
        are scaled by the correlation inflation of the direction to the best.

        With nuisance biases, every model is first fitted with their effect on the fault-free
        bank, then the ``local`` best hypotheses again with their effect at the fitted fault
        (a bias changes how the bank responds to a fault, not only its offset)."""

        def keep_best(fits: list[tuple[FaultModel, tuple[FaultEstimate, np.ndarray]]]) -> dict:
            best: dict[str, tuple[FaultEstimate, np.ndarray]] = {}
            for m, (est, e) in fits:
                if m.hypothesis not in best or est.cost < best[m.hypothesis][0].cost:
                    best[m.hypothesis] = (est, e)
            return best

        fits = [(m, self._fit(m, iterations, local=False)) for m in models]
        best = keep_best(fits)
        if self.nuisance_spec and local > 0:
            top = sorted(best, key=lambda h: (best[h][0].cost, h))[:local]
            best.update(keep_best([(m, self._fit(m, iterations)) for m in models if m.hypothesis in top]))
        ordered = sorted(best.values(), key=lambda x: (x[0].cost, x[0].hypothesis))
        scaled = tuple(self.scaled_margins([e for _, e in ordered], [x.cost for x, _ in ordered]))
        return Ranking(
            tuple(x for x, _ in ordered), self.cost0, len(self.fit_index), tuple(self.names), scaled
        )

    def scaled_margins(
        self, vectors: Sequence[np.ndarray], costs: Sequence[float] | None = None
    ) -> list[float]:
        """Each fitted residual vector's cost (``e'e`` unless ``costs`` gives it) above the
        first's, over ``kappa`` of the difference (``vectors`` best first)."""
        if not vectors:
            return []
        c = [float(e @ e) for e in vectors] if costs is None else list(costs)
        e1 = vectors[0]
        return [max(0.0, ci - c[0]) / self.inflation(e - e1) for e, ci in zip(vectors, c, strict=True)]


__all__ = [
    "KINDS",
    "Z95",
    "FaultEstimate",
    "FaultFit",
    "FaultModel",
    "NoiseLevel",
    "Ranking",
    "ResidualCorrelation",
    "Verdict",
    "verdict",
    "with_parameter_uncertainty",
]
