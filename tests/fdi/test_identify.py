"""Parameter identification on data simulated from textbook models with known parameters."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from fdi.errors import AnalysisError
from fdi.identify import autocorrelation_time, identify
from fdi.model import native_model_from_text
from fdi.numeric import ResidualBank
from fdi.resgen import residual_generator

LAG = """
name: first_order_lag
variables:
  unknown: [{name: x, range: [-10, 10]}]
  measured: [y]
  input: [u]
  parameter: [K, T]
parameters: {values: {K: 1.8, T: 0.55}}
derivatives: {dx: x}
equations:
  - {id: plant, eq: "T*dx = -x + K*u", solvable: [dx], fault: true}
  - {id: sensor, eq: "y = x", fault: true}
"""

TRUE_K, TRUE_T = 2.0, 0.5


def _lag_segment(seed: int, duration: float = 40.0, noise: float = 0.01):
    t = np.arange(0.0, duration, 0.01)

    def u_of(tt):
        return np.sin(0.7 * tt) + 0.5 * np.sin(2.3 * tt + seed)

    sol = solve_ivp(
        lambda tt, x: (-x + TRUE_K * u_of(tt)) / TRUE_T,
        (0.0, t[-1]),
        [0.0],
        t_eval=t,
        rtol=1e-10,
        atol=1e-12,
        max_step=0.01,
    )
    y = sol.y[0] + noise * np.random.default_rng(seed).standard_normal(len(t))
    return t, {"u": u_of(t), "y": y}


@pytest.fixture(scope="module")
def lag():
    m = native_model_from_text(LAG)
    gen = residual_generator(m, ["plant", "sensor", "d_x"], "sensor")
    assert gen.valid
    return ResidualBank(m, [gen], names=["r"])


def test_identification_recovers_known_parameters_within_their_reported_std(lag) -> None:
    fit = [_lag_segment(s) for s in (1, 2)]
    held = [_lag_segment(3)]
    out = identify(
        lag, fit, prior_std={"K": 0.2, "T": 0.1}, held_out=held, skip=2.0, remove_offset=False, decimate=5
    )
    k, t = out.estimates["K"], out.estimates["T"]
    assert k.informed and t.informed
    assert abs(k.estimate - TRUE_K) < 3 * k.std and abs(t.estimate - TRUE_T) < 3 * t.std
    assert k.std < 0.05 * k.prior_std  # the data say much more than the prior
    assert out.spread_after["r"] < 0.2 * out.spread_before["r"]  # on a flight it did not see
    assert out.cost_after < out.cost_before


STATIC = """
name: product
variables:
  unknown: [x]
  measured: [y1, y2, y3]
  input: [w]
  parameter: [a, b, c, d]
parameters: {values: {a: 1.0, b: 1.0, c: 1.9, d: 0.5}}
equations:
  - {id: e1, eq: "y1 = a*b*x"}
  - {id: e2, eq: "y2 = x + d*w"}
  - {id: e3, eq: "y3 = c*x"}
"""


def test_unidentifiable_parameters_are_flagged_and_keep_their_prior() -> None:
    m = native_model_from_text(STATIC)
    gens = [residual_generator(m, ["e1", "e2"], "e1"), residual_generator(m, ["e2", "e3"], "e3")]
    bank = ResidualBank(m, gens, names=["r1", "r3"])
    rng = np.random.default_rng(4)
    segments = []
    for _ in range(2):
        t = np.arange(0.0, 20.0, 0.01)
        x = 1.0 + np.sin(t) + 0.3 * rng.standard_normal(len(t))
        noise = 0.01 * rng.standard_normal((3, len(t)))
        # truth: a b = 1.2 (only the product shows), c = 2.0, w = 0 (d has no effect)
        segments.append(
            (t, {"y1": 1.2 * x + noise[0], "y2": x + noise[1], "y3": 2.0 * x + noise[2], "w": 0 * t})
        )
    prior = {"a": 0.1, "b": 0.1, "c": 0.2, "d": 0.1}
    out = identify(bank, segments, prior_std=prior, remove_offset=False, decimate=1)
    assert set(out.uninformed) == {"a", "b", "d"} and out.informed == ("c",)
    for p in ("a", "b", "d"):
        e = out.estimates[p]
        assert e.estimate == e.prior and out.parameters[p] == e.prior and e.std == e.prior_std
    c = out.estimates["c"]
    assert abs(c.estimate - 2.0) < 3 * c.std and c.std < 0.01


def test_bad_input_is_refused(lag) -> None:
    with pytest.raises(AnalysisError, match="at least one fit segment"):
        identify(lag, [], prior_std={"K": 0.1})
    with pytest.raises(AnalysisError, match=r"no parameter 'KK'.*did you mean 'K'"):
        identify(lag, [_lag_segment(1, 5.0)], prior_std={"KK": 0.1})


def test_effective_sample_size_of_white_and_ar_noise() -> None:
    rng = np.random.default_rng(9)
    assert autocorrelation_time(rng.standard_normal(50_000)) == pytest.approx(1.0, abs=0.1)
    e = rng.standard_normal(200_000)
    x = np.empty_like(e)
    x[0] = 0.0
    for k in range(1, len(e)):
        x[k] = 0.5 * x[k - 1] + e[k]
    assert autocorrelation_time(x) == pytest.approx(3.0, rel=0.1)  # (1 + 0.5) / (1 - 0.5)


BILINEAR = """
name: bilinear_lag
variables:
  unknown: [{name: x, range: [-10, 10]}]
  measured: [y, w]
  input: [u]
  parameter: [K, T]
parameters: {values: {K: 1.8, T: 0.55}}
derivatives: {dx: x}
equations:
  - {id: plant, eq: "T*dx = -x + K*u*w", solvable: [dx], fault: true}
  - {id: sensor, eq: "y = x", fault: true}
"""


def test_per_segment_sensor_biases_are_estimated_as_nuisance() -> None:
    m = native_model_from_text(BILINEAR)
    bank = ResidualBank(m, [residual_generator(m, ["plant", "sensor", "d_x"], "sensor")], names=["r"])
    segs = []
    for seed, bias in ((1, 0.3), (2, -0.25), (3, 0.1)):
        t = np.arange(0.0, 40.0, 0.01)
        u = np.sin(0.7 * t) + 0.5 * np.sin(2.3 * t + seed)
        w = 1.0 + 0.5 * np.sin(0.31 * t + seed)
        sol = solve_ivp(
            lambda tt, x, s=seed: (
                (
                    -x
                    + TRUE_K
                    * (np.sin(0.7 * tt) + 0.5 * np.sin(2.3 * tt + s))
                    * (1.0 + 0.5 * np.sin(0.31 * tt + s))
                )
                / TRUE_T
            ),
            (0.0, t[-1]),
            [0.0],
            t_eval=t,
            rtol=1e-10,
            atol=1e-12,
            max_step=0.01,
        )
        noise = 0.01 * np.random.default_rng(seed).standard_normal(len(t))
        segs.append((t, {"u": u, "w": w + bias, "y": sol.y[0] + noise}))  # the w sensor is biased
    prior = {"K": 0.2, "T": 0.1}
    plain = identify(bank, segs, prior_std=prior, skip=2.0, decimate=5)
    with_b = identify(bank, segs, prior_std=prior, skip=2.0, decimate=5, segment_biases={"w": 0.5})
    k = with_b.estimates["K"]
    assert abs(k.estimate - TRUE_K) < 3 * k.std and abs(with_b.estimates["T"].estimate - TRUE_T) < 0.01
    # without the nuisance biases the fit absorbs them: an estimate its own std cannot explain
    pk = plain.estimates["K"]
    assert abs(pk.estimate - TRUE_K) > 3 * pk.std and abs(pk.estimate - TRUE_K) > 3 * abs(k.estimate - TRUE_K)


def test_a_segment_holding_a_fault_is_named_in_the_notes(lag) -> None:
    clean = [_lag_segment(s) for s in (1, 2, 3)]
    t, sig = _lag_segment(4)
    y = sig["y"].copy()
    y[t >= 20.0] += 0.3  # a sensor bias half way through: 30 times the noise
    faulty = (t, {**sig, "y": y})
    prior = {"K": 0.2, "T": 0.1}
    ok = identify(lag, clean[:2], prior_std=prior, held_out=clean[2:], skip=2.0, decimate=5)
    assert not [n for n in ok.notes if "hold a fault" in n]
    bad = identify(
        lag, [clean[0], faulty, clean[1]], prior_std=prior, held_out=[clean[2], faulty], skip=2.0, decimate=5
    )
    flagged = [n for n in bad.notes if "hold a fault" in n]
    assert any(n.startswith("fit segment 1:") for n in flagged), bad.notes
    assert any(n.startswith("held-out segment 1:") for n in flagged), bad.notes
    assert not any(n.startswith(("fit segment 0", "fit segment 2", "held-out segment 0")) for n in flagged)
