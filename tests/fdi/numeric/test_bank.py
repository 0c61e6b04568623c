"""Numerical residual generators on consistent data, under faults, batch vs streaming."""

from __future__ import annotations

import numpy as np
import pytest

from fdi.errors import SolverError
from fdi.model import native_model_from_text
from fdi.mso import mso_sets
from fdi.numeric import FLAG_DLS, ResidualBank, perturb_parameters
from fdi.resgen import residual_generator, residual_generators

from . import simulate
from .simulate import pd_mass, three_tank

dc_motor_sim = simulate.dc_motor

BACKENDS = ["python", "c"]


def valid_generators(model):
    return [g for s in mso_sets(model) for g in residual_generators(model, s) if g.valid]


def scale(sig) -> float:
    return max(float(np.max(np.abs(v))) for v in sig.values())


@pytest.fixture(params=BACKENDS)
def backend(request):
    if request.param == "c":
        from fdi.numeric.cback import compiler_available

        if not compiler_available():
            pytest.skip("no C compiler")
    return request.param


CASES = [
    ("dc_motor", dc_motor_sim, {"I": 1.0, "w": 50.0}),
    ("three_tank", three_tank, {"p1": 3.0, "p2": 2.0, "p3": 1.0}),
    ("pd_mass_fixed", pd_mass, {"v": 3.0}),
]


@pytest.mark.parametrize(("name", "sim", "x0"), CASES)
def test_exact_on_consistent_data(request, name, sim, x0, backend) -> None:
    model = request.getfixturevalue(name)
    gens = valid_generators(model)
    classes = {g.klass for g in gens}
    t, sig = sim(model.symbolic.parameters)
    bank = ResidualBank(model, gens, initial=x0, backend=backend)
    res = bank.run(t, sig)
    for n in bank.names:
        assert np.max(np.abs(res[n])) <= 1e-6 * scale(sig), n
        assert not res.flags[n].any()
    if name == "pd_mass_fixed":
        assert {"triangular", "algebraic-loop"} <= classes
    assert any(g.dynamic for g in gens)


def test_arbitrary_initial_state_converges(dc_motor, backend) -> None:
    """Index-1 semi-explicit generators need no consistent initialisation (Sec. III-B)."""
    gens = valid_generators(dc_motor)
    t, sig = dc_motor_sim(dc_motor.symbolic.parameters)
    res = ResidualBank(dc_motor, gens, backend=backend).run(t, sig)  # states start mid-envelope
    for n in res.names:
        r = np.abs(res[n])
        assert r[:5].max() > 1e-3 * scale(sig)  # a real transient ...
        assert r[t > 18].max() <= 1e-5 * scale(sig)  # ... that dies out


def test_a_parameter_change_during_the_run(dc_motor, backend) -> None:
    """``changes_from``: a winding resistance that rises at 10 s, states carried over, explains
    data simulated that way; the same change over the whole run, or none, does not."""
    gens = valid_generators(dc_motor)
    p = dc_motor.symbolic.parameters
    t, sig = dc_motor_sim(p, r_after=1.3 * p["R"])
    bank = ResidualBank(dc_motor, gens, initial={"I": 1.0, "w": 50.0}, backend=backend)
    switched = bank.run(t, sig, changes_from=(10.0, {"R": 1.3 * p["R"]}))
    whole = bank.with_parameters({"R": 1.3 * p["R"]}).run(t, sig)
    plain = bank.run(t, sig)
    tol = 1e-5 * scale(sig)
    before, after = t < 10.0, t >= 10.5
    sensitive = [n for n in bank.names if np.max(np.abs(plain[n][after])) > 100 * tol]
    assert sensitive  # the fault shows without the change
    settled = (t < 10.0) | (t >= 14.0)  # the step in dI/dt excites a transient that dies out
    for n in bank.names:
        assert np.max(np.abs(switched[n][settled])) <= tol, n
        assert np.allclose(switched[n][before], plain[n][before], atol=1e-12), n
    assert all(np.max(np.abs(whole[n][before])) > 100 * tol for n in sensitive)
    with pytest.raises(SolverError, match="unknown parameter 'Rm'"):
        bank.run(t, sig, changes_from=(10.0, {"Rm": 1.0}))


def test_all_three_classes_covered(three_tank, pd_mass_fixed) -> None:
    kinds = {g.klass for m in (three_tank, pd_mass_fixed) for g in valid_generators(m)}
    dae = [g for g in valid_generators(pd_mass_fixed) if g.dynamic and g.structural_index == 1]
    assert {"triangular", "algebraic-loop"} <= kinds and dae  # semi-explicit index-1 DAEs


@pytest.mark.parametrize(
    ("name", "sim", "fault_kw", "eq"),
    [
        ("dc_motor", dc_motor_sim, {"fault_e1": 0.5}, "e1"),
        ("three_tank", three_tank, {"fault_e5": 0.2}, "e5"),
    ],
)
def test_fault_shows_in_sensitive_residuals_only(request, name, sim, fault_kw, eq, backend) -> None:
    model = request.getfixturevalue(name)
    gens = valid_generators(model)
    x0 = dict(CASES[[c[0] for c in CASES].index(name)][2])
    t, sig = sim(model.symbolic.parameters, **fault_kw)
    res = ResidualBank(model, gens, initial=x0, backend=backend).run(t, sig)
    sensitive = insensitive = 0
    for n, g in zip(res.names, gens, strict=True):
        after = np.abs(res[n][t > 11.0]).max()
        before = np.abs(res[n][t < 10.0]).max()
        assert before <= 1e-6 * scale(sig)
        if eq in g.mso:
            assert after > 1e-3 * scale(sig), n
            sensitive += 1
        else:
            # the step kinks the data at t = 10: allow the integration transient to decay
            assert np.abs(res[n][t > 16.0]).max() <= 1e-6 * scale(sig), n
            insensitive += 1
    assert sensitive and (insensitive or name == "dc_motor")


def test_batch_and_streaming_agree(three_tank, pd_mass_fixed, backend) -> None:
    for model, sim in ((three_tank, three_tank_sim), (pd_mass_fixed, pd_mass)):
        gens = valid_generators(model)
        t, sig = sim(model.symbolic.parameters)
        rng = np.random.default_rng(1)
        noisy = {k: v + 0.01 * rng.standard_normal(len(v)) for k, v in sig.items()}
        bank = ResidualBank(model, gens, backend=backend)
        batch = bank.run(t, noisy)
        stream = bank.stream()
        rows = np.array([stream.step(tk, {k: noisy[k][i] for k in noisy})[0] for i, tk in enumerate(t)]).T
        for i, n in enumerate(bank.names):
            np.testing.assert_allclose(rows[i], batch[n], rtol=0, atol=1e-9)


three_tank_sim = three_tank

SINGULAR = """
name: singular_loop
variables:
  unknown: [x, y]
  measured: [z1, z2, z3]
  input: [k]
equations:
  - {id: e1, eq: "z1 = x + y"}
  - {id: e2, eq: "z2 = k*(x - y)", solvable: [x, y]}   # forced: singular when k = 0
  - {id: e3, eq: "z3 = x - 2*y"}
"""


def test_singular_loop_is_flagged_and_recovers(backend) -> None:
    m = native_model_from_text(SINGULAR)
    g = residual_generator(m, ["e1", "e2", "e3"], "e3")
    assert g.klass == "algebraic-loop"
    n = 1001
    t = np.arange(n) * 0.01
    k = (np.arange(n) - 500) / 100.0  # exactly zero at sample 500
    x, y = 2.0 + np.sin(t), 1.0 + 0.5 * np.cos(t)
    sig = {"z1": x + y, "z2": k * (x - y), "z3": x - 2 * y, "k": k}
    res = ResidualBank(m, [g], backend=backend).run(t, sig)
    r, flags = res[res.names[0]], res.flags[res.names[0]]
    assert flags[500] & FLAG_DLS  # the singular sample used the fallback, and says so
    assert np.isfinite(r).all()
    assert np.abs(r[510:]).max() < 1e-9 and np.abs(r[:490]).max() < 1e-9  # recovered
    assert not flags[:490].any() and not flags[510:].any()


BRANCHES = """
name: branches
variables:
  unknown: [{name: x, range: [0, 10]}]
  measured: [y1, y2]
equations:
  - {id: e1, eq: "y1 = x**2 + x"}
  - {id: e2, eq: "y2 = 3*x"}
"""


def test_branch_valid_on_domain_is_chosen(backend) -> None:
    m = native_model_from_text(BRANCHES)
    assert m.equation("e1").solvable == ("x",)  # quadratic, one root in [0, 10]
    g = residual_generator(m, ["e1", "e2"], "e2")
    t = np.linspace(0, 1, 50)
    x = 1.0 + 5.0 * t
    res = ResidualBank(m, [g], backend=backend).run(t, {"y1": x**2 + x, "y2": 3 * x})
    assert np.abs(res[res.names[0]]).max() < 1e-9


def test_parameter_perturbation_is_seeded(dc_motor) -> None:
    p = dc_motor.symbolic.parameters
    a = perturb_parameters(p, margin=0.1, seed=7)
    b = perturb_parameters(p, margin=0.1, seed=7)
    c = perturb_parameters(p, margin=0.1, seed=8)
    assert a == b and a != c
    assert all(0.9 * v - 1e-12 <= a[k] <= 1.1 * v + 1e-12 for k, v in p.items())
    bank = ResidualBank(dc_motor, valid_generators(dc_motor), parameters=a, backend="python")
    assert bank.parameters == a
    # a parameter added to (or removed from) the model leaves the others' factors as they were
    more = perturb_parameters({**p, "zz_new": 1.0, "A_new": 2.0}, margin=0.1, seed=7)
    assert {k: more[k] for k in p} == a
    fewer = perturb_parameters({k: v for k, v in list(p.items())[1:]}, margin=0.1, seed=7)
    assert all(fewer[k] == a[k] for k in fewer)
    # parameters kept exact stay, and still do not shift the others
    kept = perturb_parameters(p, margin=0.1, seed=7, keep=[next(iter(p))])
    assert all(kept[k] == a[k] for k in list(p)[1:]) and kept[next(iter(p))] == p[next(iter(p))]


def test_refuses_non_semi_explicit(pd_mass) -> None:
    g = residual_generator(pd_mass, ["d_v", "e1", "e2", "s1"], "s1")
    with pytest.raises(SolverError, match="not semi-explicit"):
        ResidualBank(pd_mass, [g])


def test_missing_signal_is_named(dc_motor) -> None:
    bank = ResidualBank(dc_motor, valid_generators(dc_motor), backend="python")
    with pytest.raises(SolverError, match="yw"):
        bank.run(np.arange(3.0), {"V": np.ones(3), "yi": np.ones(3), "yT": np.ones(3)})


def test_results_and_plot_axes_carry_the_residual_units() -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    m = native_model_from_text(
        "variables: {unknown: [{name: x, unit: m}], measured: [{name: y1, unit: m}, y2, y3]}\n"
        "equations: [{id: e1, eq: 'y1 = 2*x'}, {id: e2, eq: 'y2 = x + 1'}, {id: e3, eq: 'y3 = x**2'}]"
    )
    gens = [residual_generator(m, ["e1", "e2"], "e2"), residual_generator(m, ["e1", "e3"], "e3")]
    bank = ResidualBank(m, gens, backend="python")
    t = np.arange(3.0)
    res = bank.run(t, {"y1": 2 * t, "y2": t + 1, "y3": t**2})
    # e2: y2 - x - 1, y2 has no unit, x is in m; e3: y3 - x**2 names no unit of a variable
    assert dict(res.units) == dict(bank.units) == {bank.names[0]: "m", bank.names[1]: ""}
    axes = res.plot()
    assert [a.get_ylabel() for a in axes] == [f"{bank.names[0]} [m]", f"{bank.names[1]} [?]"]
    assert axes[-1].get_xlabel() == "time [s]"
    plt.close("all")


@pytest.mark.parametrize(("name", "sim"), [("three_tank", three_tank), ("pd_mass_fixed", pd_mass)])
def test_only_some_residuals_bit_for_bit(request, name, sim) -> None:
    """``run(only=...)`` evaluates a subset (the C backend skips the other generators) and
    gives exactly the full run's numbers for it, with and without a parameter switch; and a
    signal or parameter outside a residual's :attr:`reads` leaves it bit for bit as it was
    (what fault estimation relies on to run only the residuals a hypothesis moves). The
    Python backend evaluates every generator and keeps the asked ones."""
    from fdi.numeric.cback import compiler_available

    if not compiler_available():
        pytest.skip("no C compiler")
    backend = "c"
    model = request.getfixturevalue(name)
    gens = valid_generators(model)
    t, sig = sim(model.symbolic.parameters)
    noisy = {k: v + 0.01 * np.random.default_rng(3).standard_normal(len(v)) for k, v in sig.items()}
    bank = ResidualBank(model, gens, backend=backend)
    full = bank.run(t, noisy)
    some = bank.names[::2]
    part = bank.run(t, noisy, only=some)
    assert set(part.residuals) == set(some)
    for n in some:
        assert np.array_equal(part[n], full[n], equal_nan=True) and np.array_equal(
            part.flags[n], full.flags[n]
        )
    p0 = sorted(bank.parameters)[0]
    change = (t[len(t) // 2], {p0: 1.5 * bank.parameters[p0]})
    switched = bank.run(t, noisy, changes_from=change)
    assert all(
        np.array_equal(bank.run(t, noisy, changes_from=change, only=[n])[n], switched[n], equal_nan=True)
        for n in bank.names
    )
    reads = bank.reads
    assert all(reads[n] <= set(bank.inputs) | set(bank.parameters) for n in bank.names)
    for k in bank.inputs:
        moved = bank.run(t, {**noisy, k: noisy[k] + 0.3})
        for n in bank.names:
            if k not in reads[n]:
                assert np.array_equal(moved[n], full[n], equal_nan=True), (n, k)
        assert any(k in reads[n] for n in bank.names)  # every input is read by some residual
    for n in bank.names:
        unread = [p for p in bank.parameters if p not in reads[n]]
        if unread:
            again = bank.run(
                t, noisy, changes_from=(t[1], {p: 2.0 * bank.parameters[p] + 1.0 for p in unread})
            )
            assert np.array_equal(again[n], full[n], equal_nan=True), n
    with pytest.raises(SolverError, match="unknown residual 'nope'"):
        bank.run(t, noisy, only=["nope"])


def test_resume_from_a_checkpoint_bit_for_bit(three_tank) -> None:
    """A run that changes nothing before a checkpoint resumes there and gives the whole run's
    numbers exactly; one that changes an earlier sample, or switches a parameter before it,
    is evaluated whole (and still right)."""
    from fdi.numeric.cback import compiler_available

    if not compiler_available():
        pytest.skip("no C compiler")
    gens = valid_generators(three_tank)
    t, sig = three_tank_sim(three_tank.symbolic.parameters)
    noisy = {k: v + 0.01 * np.random.default_rng(5).standard_normal(len(v)) for k, v in sig.items()}
    bank = ResidualBank(three_tank, gens, backend="c")
    t_c = float(t[len(t) // 2])
    base = bank.run(t, noisy, checkpoint_at=t_c)
    cp = base.checkpoint
    assert cp is not None and t[cp.index] >= t_c > t[cp.index - 1]
    k = cp.index
    p0 = sorted(bank.parameters)[0]
    after = {**noisy, bank.inputs[0]: np.where(t >= t_c, noisy[bank.inputs[0]] + 0.2, noisy[bank.inputs[0]])}
    before = {**noisy, bank.inputs[0]: noisy[bank.inputs[0]] + 0.2}
    cases = [
        (after, None, k),
        (noisy, (t_c, {p0: 1.4 * bank.parameters[p0]}), k),
        (after, (float(t[k + 5]), {p0: 0.7 * bank.parameters[p0]}), k),
        (before, None, None),
        (noisy, (float(t[k - 5]), {p0: 1.4 * bank.parameters[p0]}), None),
    ]
    for signals, change, resumed in cases:
        whole = bank.run(t, signals, changes_from=change)
        again = bank.run(t, signals, changes_from=change, resume=cp)
        assert again.stats["resumed_at"] == resumed
        for n in bank.names:
            assert np.array_equal(again[n], whole[n], equal_nan=True), n
            assert np.array_equal(again.flags[n], whole.flags[n]), n
        part = bank.run(t, signals, changes_from=change, resume=cp, only=bank.names[:1])
        assert np.array_equal(part[bank.names[0]], whole[bank.names[0]], equal_nan=True)
    assert bank.run(t, noisy, checkpoint_at=t_c, only=bank.names[:1]).checkpoint is None  # a partial state
    # a state taken past a parameter switch is not the fault-free one: no checkpoint
    early = (float(t[k // 2]), {p0: 3.0 * bank.parameters[p0]})
    assert bank.run(t, noisy, changes_from=early, checkpoint_at=t_c).checkpoint is None
    # another bank on the same kernel file but other initial states does not resume from it
    x0 = {s: 0.5 for g in bank.program.generators for s in g.state_names}
    other = ResidualBank(three_tank, gens, backend="c", initial=x0)
    mine = other.run(t, after)
    theirs = other.run(t, after, resume=cp)
    assert theirs.stats["resumed_at"] is None
    assert all(np.array_equal(theirs[n], mine[n], equal_nan=True) for n in other.names)
    # -0.0 is not 0.0 for a run that must be bit for bit (atan2 and 1/x tell them apart)
    from fdi.numeric.bank import same_bits

    assert not same_bits(np.array([0.0, 1.0]), np.array([-0.0, 1.0]))
    assert same_bits(np.array([np.nan]), np.array([np.nan]))
    signed = {**noisy, bank.inputs[0]: noisy[bank.inputs[0]].copy()}
    signed[bank.inputs[0]][0] = 0.0
    zero = bank.run(t, signed, checkpoint_at=t_c).checkpoint
    signed[bank.inputs[0]][0] = -0.0
    assert bank.run(t, signed, resume=zero).stats["resumed_at"] is None


def test_used_parameters_come_from_the_cached_kernel(three_tank) -> None:
    """A bank whose kernel comes from the cache answers ``used_parameters`` (what fault models
    and identification resolve their targets against) without building its plans (sympy work
    that took 1.6 s of prop_blade's fault estimation), and the answer is the program's."""
    from fdi.numeric.cback import compiler_available

    if not compiler_available():
        pytest.skip("no C compiler")
    gens = valid_generators(three_tank)
    ResidualBank(three_tank, gens, backend="c")  # compiled, or already in the cache
    bank = ResidualBank(three_tank, gens, backend="c")  # from the cache
    used = bank.used_parameters
    assert bank._program is None and bank._plans is None
    assert used == tuple(bank.program.parameters) and set(used) <= set(bank.parameters)
    assert ResidualBank(three_tank, gens, backend="python").used_parameters == used
