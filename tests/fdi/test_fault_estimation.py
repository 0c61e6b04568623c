"""Fault estimation per hypothesis on data simulated from the textbook DC motor."""

from __future__ import annotations

import numpy as np
import pytest

from fdi.errors import AnalysisError
from fdi.fault_estimation import (
    FaultFit,
    FaultModel,
    NoiseLevel,
    ResidualCorrelation,
    verdict,
    with_parameter_uncertainty,
)
from fdi.identify import autocorrelation_time
from fdi.mso import mso_sets
from fdi.numeric import ResidualBank
from fdi.resgen import residual_generators

from .numeric.simulate import dc_motor as simulate_motor

ONSET = 15.0


@pytest.fixture(scope="module")
def motor(dc_motor):
    gens = [g for s in mso_sets(dc_motor) for g in residual_generators(dc_motor, s) if g.valid]
    bank = ResidualBank(dc_motor, gens, initial={"I": 1.0, "w": 50.0})
    t, clean = simulate_motor(dc_motor.symbolic.parameters, t_end=30.0)
    rng = np.random.default_rng(11)
    sig = {
        k: v if k == "V" else v + (0.01 * np.std(v) + 1e-3) * rng.standard_normal(len(t))
        for k, v in clean.items()
    }
    healthy = bank.run(t, sig)
    live = t > 5.0
    noise = {
        n: NoiseLevel(float(np.std(healthy[n][live])), autocorrelation_time(healthy[n][live]))
        for n in bank.names
    }
    return bank, t, sig, noise


def _models(sig):
    out = [
        FaultModel(
            f"sensor:{y}", kind, (y,), 0.05 if kind == "gain" else 0.1 * float(np.std(sig[y])), label=kind
        )
        for y in ("yi", "yw", "yT")
        for kind in ("bias", "gain")
    ]
    return [*out, FaultModel("winding", "scale", ("R",), 0.1, label="R increase")]


@pytest.mark.parametrize(
    ("channel", "kind", "size"),
    [("yi", "bias", 0.2), ("yT", "gain", 0.1), ("yw", "bias", -2.0)],
)
def test_estimation_recovers_an_injected_sensor_fault_and_ranks_it_first(motor, channel, kind, size) -> None:
    bank, t, sig, noise = motor
    y = sig[channel]
    faulty = dict(sig)
    faulty[channel] = np.where(t >= ONSET, y + size if kind == "bias" else y * (1.0 + size), y)
    fit = FaultFit(bank, t, faulty, onset=ONSET, window=(ONSET + 0.5, 25.0), reference=5.0, noise=noise)
    ranking = fit.rank(_models(sig))
    best = ranking.estimates[0]
    assert best.hypothesis == f"sensor:{channel}" and best.kind == kind
    assert abs(best.value - size) <= max(4 * best.std, 0.01 * abs(size))
    assert abs(best.value - size) < 0.02 * abs(size)  # and tight in absolute terms
    assert best.glr > 0 and best.settled is not None and ONSET < best.settled <= 25.0
    v = verdict(ranking, level=25.0)
    assert v.unique and v.candidates == (f"sensor:{channel}",)
    assert ranking.margin() > 25.0


def test_no_fault_leaves_every_estimate_near_zero_and_the_verdict_ambiguous(motor) -> None:
    bank, t, sig, noise = motor
    fit = FaultFit(bank, t, sig, onset=ONSET, window=(ONSET + 0.5, 25.0), reference=5.0, noise=noise)
    ranking = fit.rank(_models(sig))
    for e in ranking.estimates:
        assert abs(e.value) <= 5 * e.std + 1e-3, e
    # fault-free data give no hypothesis a decisive margin
    assert ranking.margin() < 25.0
    v = verdict(ranking, level=25.0)
    assert not v.unique and len(v.candidates) >= 2


def test_a_parameter_the_bank_cannot_express_is_a_clear_error(motor) -> None:
    bank, t, sig, noise = motor
    fit = FaultFit(bank, t, sig, onset=ONSET, window=(ONSET + 0.5, 25.0), reference=5.0, noise=noise)
    with pytest.raises(AnalysisError, match=r"no parameter 'Rm'.*did you mean 'R'"):
        fit.estimate(FaultModel("winding", "scale", ("Rm",), 0.1))
    with pytest.raises(AnalysisError, match="'yx' is not an input of the bank"):
        fit.estimate(FaultModel("sensor:yx", "bias", ("yx",), 0.1))
    with pytest.raises(AnalysisError, match="unknown kind 'offset'"):
        FaultModel("s", "offset", ("yi",), 0.1)  # type: ignore[arg-type]
    with pytest.raises(AnalysisError, match="empty window"):
        FaultFit(bank, t, sig, onset=ONSET, window=(25.0, 20.0), reference=5.0, noise=noise)


def test_the_correlation_of_duplicated_residuals_counts_them_once() -> None:
    rng = np.random.default_rng(3)
    z, w = rng.standard_normal(4000), rng.standard_normal(4000)
    same = ResidualCorrelation.estimate({"a": z, "b": 2.0 * z + 1.0})
    assert same.effective() == pytest.approx(1.0, abs=1e-9)
    indep = ResidualCorrelation.estimate({"a": z, "b": w})
    assert indep.effective() == pytest.approx(2.0, abs=0.01)
    # an unknown residual is uncorrelated; round trip through JSON
    assert np.array_equal(same.sub(["b", "x"]), np.eye(2))
    again = ResidualCorrelation.from_json(same.to_json())
    assert again.names == ("a", "b") and again.matrix[0, 1] == pytest.approx(1.0)
    with pytest.raises(AnalysisError, match="2x2 matrix"):
        ResidualCorrelation(("a", "b"), np.eye(3))


def test_correlated_residuals_widen_the_interval_and_shrink_the_margin(motor) -> None:
    bank, t, sig, noise = motor
    healthy = bank.run(t, sig)
    live = t > 5.0
    corr = ResidualCorrelation.estimate(
        {n: np.asarray(healthy[n])[live] for n in bank.names if np.isfinite(healthy[n][live]).all()}
    )
    assert corr.effective() < len(corr.names)  # the DC motor's residuals share its sensors
    faulty = dict(sig)
    faulty["yi"] = np.where(t >= ONSET, sig["yi"] + 0.2, sig["yi"])
    kw = {"onset": ONSET, "window": (ONSET + 0.5, 25.0), "reference": 5.0, "noise": noise}
    plain = FaultFit(bank, t, faulty, **kw).rank(_models(sig))
    scaled = FaultFit(bank, t, faulty, correlation=corr, **kw).rank(_models(sig))
    assert scaled.estimates[0].hypothesis == plain.estimates[0].hypothesis == "sensor:yi"
    assert scaled.estimates[0].value == plain.estimates[0].value
    assert scaled.estimates[0].std >= plain.estimates[0].std
    assert scaled.margin() <= plain.margin()
    assert scaled.raw_margins() == plain.raw_margins()


def test_a_margin_inside_the_model_error_floor_is_ambiguous(motor) -> None:
    bank, t, sig, noise = motor
    faulty = dict(sig)
    faulty["yi"] = np.where(t >= ONSET, sig["yi"] + 0.2, sig["yi"])
    fit = FaultFit(bank, t, faulty, onset=ONSET, window=(ONSET + 0.5, 25.0), reference=5.0, noise=noise)
    ranking = fit.rank(_models(sig))
    second = ranking.estimates[1].hypothesis
    share = ranking.raw_margins()[second] / ranking.explained()  # what the runner-up leaves out
    assert 0 < share < 1
    exact = verdict(ranking, level=25.0, model_error=0.0)
    assert exact.unique and exact.floor == 0.0
    # parameters known only to sqrt(2 share): the runner-up is within model error
    loose = verdict(ranking, level=25.0, model_error=float(np.sqrt(2 * share)))
    assert not loose.unique and {"sensor:yi", second} <= set(loose.candidates)
    assert loose.floor == pytest.approx(2 * ranking.raw_margins()[second])


def test_a_scaled_parameter_known_to_ten_percent_widens_its_interval(motor) -> None:
    bank, t, sig, noise = motor
    winding = FaultModel("winding", "scale", ("R",), 0.1, label="R increase")
    fit = FaultFit(bank, t, sig, onset=ONSET, window=(ONSET + 0.5, 25.0), reference=5.0, noise=noise)
    ranking = fit.rank([winding, *_models(sig)[:2]])
    wide = with_parameter_uncertainty(ranking, [winding], 0.1 / np.sqrt(3))
    for a, b in zip(ranking.estimates, wide.estimates, strict=True):
        if a.hypothesis == "winding":
            assert b.std == pytest.approx(np.hypot(a.std, 0.1 / np.sqrt(3) * abs(1 + a.value)))
        else:
            assert b == a  # a sensor bias does not scale a parameter
    assert with_parameter_uncertainty(ranking, [winding], 0.0) is ranking
