"""The paper's fixed-wing electric UAV model (fdi/models/fixed_wing_uav.yaml).

Checks the encoding against the paper (labels, fault set, Propositions 1 and 2, detectability,
the Sec. V-C residual generator) and the physics against noise-free flight data of the JSBSim
truth model. Run with ``-s`` to see the size, redundancy and isolability summary.
"""

from __future__ import annotations

from collections import Counter
from pathlib import Path

import numpy as np
import pytest
import sympy as sp

from fdi.diagnosability import detectability, isolability
from fdi.model import StructuralModel, load_model
from fdi.model.solve import isolate
from fdi.mso import SmallestMSOSearch
from fdi.structure import dulmage_mendelsohn, is_pso, redundancy

MODEL = Path(__file__).resolve().parents[3] / "fdi" / "models" / "fixed_wing_uav.yaml"

#: Sec. V-A, "c67-c78, c79-c81, c83-c84, c93-c95, c96-c99, c101, c103, s1-s22, c117-c128".
PAPER_FAULTS = (
    [f"c{i}" for i in range(67, 82)]
    + ["c83", "c84", "c93", "c94", "c95", "c96", "c97", "c98", "c99", "c101", "c103"]
    + [f"s{i}" for i in range(1, 23)]
    + [f"c{i}" for i in range(117, 129)]
)
#: Sec. V-C: the demonstrated residual generator, s22 being the residual equation.
PAPER_VC = ["c91", "c92", "c94", "c95", "c96", "c97", "c99", "c100", "c101"]
PAPER_VC += ["c109", "c110", "c112", "c113", "s17", "s20", "s21", "s22", "d_n_p"]
#: The propulsion and motor chain every Sec. V-C style generator needs.
CORE_CHAIN = ["c92", "c94", "c95", "c96", "c99", "c100", "c101", "s17", "s20", "s21", "c112", "c113"]

#: (equation, variable) pairs the paper declares solvable that our sympy isolation cannot invert
#: (documented in fixed_wing_uav.md; numerics solve them with a scalar numerical solve).
NOT_ISOLATED = {
    ("c9", "V_i"),
    ("c10", "gamma"),
    ("c14", "u_r"),
    ("c15", "V_a"),
    ("c54", "theta"),
    ("c55", "phi"),
    ("c56", "phi"),
    ("c56", "theta"),
    ("c104", "z"),
    ("c104", "lat"),
    ("c105", "z"),
    ("c105", "lon"),
    ("s1", "theta"),
    ("s2", "phi"),
    ("s3", "phi"),
    ("s3", "theta"),
}


@pytest.fixture(scope="module")
def uav() -> StructuralModel:
    return load_model(MODEL)


def _names(m: StructuralModel, rows) -> set[str]:
    return {m.equation_names[i] for i in rows}


# ------------------------------------------------------------------------------- encoding


def test_all_paper_labels_and_generated_differentiation_equations(uav: StructuralModel) -> None:
    labels = [f"c{i}" for i in range(1, 130)] + [f"s{i}" for i in range(1, 23)]
    model_eqs = [e.name for e in uav.equations if not e.is_differential]
    assert sorted(model_eqs) == sorted(labels)
    diff = {e.name: e.derivative_of for e in uav.equations if e.is_differential}
    states = ["pn", "pe", "pd", "phi", "theta", "psi", "p", "q", "r", "u", "v", "w", "n_p"]
    assert diff == {f"d_{x}": (x, f"d{x}") for x in states}
    assert uav.n_equations == 151 + 13


def test_every_constraint_is_a_real_equation(uav: StructuralModel) -> None:
    sym = uav.symbolic
    rng = np.random.default_rng(0)
    for name, eq in sym.equations.items():
        res = eq.residual
        names = sorted(str(s) for s in res.free_symbols)
        # every unknown of the structure really occurs in the expression
        assert set(uav.equation(name).unknowns) <= set(names), name
        # not an identity: the residual is non-zero at a random point of the operating envelope
        f = sp.lambdify([sp.Symbol(n, real=True) for n in names], res, "numpy")
        box = [sym.domain.get(n, (-1.0, 1.0)) for n in names]
        box = [b if np.isfinite(b[0]) and np.isfinite(b[1]) else (-1.0, 1.0) for b in box]
        point = [rng.uniform(lo, hi) for lo, hi in box]
        assert abs(float(f(*point))) > 0.0, name


def test_fault_set_is_exactly_the_papers(uav: StructuralModel) -> None:
    assert sorted(uav.faults) == sorted(PAPER_FAULTS)
    assert len(uav.faults) == 60
    # a fault is named after, and affects only, its own equation
    assert all(uav.fault_equations[f] == (uav.eq_index[f],) for f in uav.faults)


def test_known_signals_are_the_truth_simulator_channels(uav: StructuralModel) -> None:
    channels = pytest.importorskip("testbed.truth.channels")
    roles = {n: v.role.value for n, v in uav.symbolic.variables.items()}
    measured = {n for n, r in roles.items() if r == "measured"}
    inputs = {n for n, r in roles.items() if r == "input"}
    assert measured == set(channels.SENSOR_CHANNELS)
    assert inputs == set(channels.INPUT_CHANNELS)
    for n in measured | inputs:
        assert uav.symbolic.variables[n].unit.replace("-", "") == channels.unit_of(n).replace("-", ""), n


def test_every_unknown_has_a_finite_operating_range(uav: StructuralModel) -> None:
    for n, v in uav.symbolic.variables.items():
        if v.role.value == "unknown":
            lo, hi = v.range
            assert np.isfinite(lo) and np.isfinite(hi) and lo < hi, n
    assert uav.symbolic.variables["n_p"].nominal == pytest.approx(130.0)


def test_propositions_1_and_2(uav: StructuralModel) -> None:
    dvars = uav.derivative_variables
    assert len(dvars) == 13
    # Prop. 2: every derivative variable is in at most two equations, one its differentiation equation
    count = Counter(v for e in uav.equations for v in e.unknowns if v in dvars)
    assert max(count.values()) <= 2
    for dx in dvars:
        holders = [e for e in uav.equations if dx in e.unknowns]
        assert sum(e.is_differential for e in holders) == 1, dx
    # Prop. 1: no equation with two or more derivatives can be solved for one of them
    for e in uav.equations:
        if e.is_differential:
            continue
        ds = [v for v in e.unknowns if v in dvars]
        solvable_ds = [v for v in e.solvable if v in dvars]
        assert not (len(ds) > 1 and solvable_ds), e.name


@pytest.mark.slow
def test_declared_var_s_versus_sympy_isolation(uav: StructuralModel) -> None:
    sym = uav.symbolic
    missing = set()
    for e in uav.equations:
        if e.is_differential:
            continue
        for v in e.solvable:
            if not isolate(sym.residual(e.name), v, sym.domain).solvable:
                missing.add((e.name, v))
    # every pair kept solvable by the paper against our solver is documented in fixed_wing_uav.md
    assert missing <= NOT_ISOLATED
    # and the propulsion chain of Sec. V-C is isolated symbolically throughout
    for eq, v in [("c91", "omega_p"), ("c92", "J_a"), ("c94", "P_p"), ("c95", "C_p"), ("c96", "dn_p")]:
        assert isolate(sym.residual(eq), v, sym.domain).solvable


# ------------------------------------------------------------------------------- analysis


@pytest.mark.parametrize("causality", ["mixed", "int"])
def test_detectability_matches_the_paper(uav: StructuralModel, causality: str) -> None:
    det = detectability(uav, causality=causality)
    assert set(det.undetectable) == {"c103", "c119"}
    assert len(det.detectable) == 58


def test_undetectable_pair_is_the_esc_with_unknown_battery_voltage(uav: StructuralModel) -> None:
    # c103 and c119 alone determine V_bat and delta_t: just-determined, so never in M+
    assert set(uav.equation("c103").unknowns) == {"delta_t", "I_mot", "V_mot", "V_bat"}
    holders = {v: [e.name for e in uav.equations if v in e.unknowns] for v in ("V_bat", "delta_t")}
    assert holders == {"V_bat": ["c103"], "delta_t": ["c103", "c119"]}


def test_size_redundancy_and_isolability(uav: StructuralModel) -> None:
    dm = dulmage_mendelsohn(uav)
    # no under-determined part: every unknown is determined, so redundancy = |C| - |X|
    assert len(dm.under) == 0
    assert dm.redundancy == uav.n_equations - uav.n_unknowns == 21
    assert set(dm.just.equations) == {"c102", "c103", "c119"}
    groups = {e.name: e.group for e in uav.equations}
    for causality in ("mixed", "int"):
        iso = isolability(uav, causality=causality)
        F, M = iso.faults, iso.isolable
        amb = [g for g in iso.ambiguity_groups() if len(g) > 1]
        cross = sorted(
            (F[i], F[j])
            for i in range(len(F))
            for j in range(len(F))
            if i != j and not M[i, j] and {groups[F[i]], groups[F[j]]} == {"aerodynamics", "propulsion"}
        )
        print(
            f"\n[{causality}] {uav.n_equations} equations, {uav.n_unknowns} unknowns, redundancy "
            f"{dm.redundancy}; isolable ordered pairs {iso.n_isolable_pairs}/{len(F) * (len(F) - 1)}, "
            f"both ways {iso.n_fully_isolable_pairs}; ambiguity groups {amb}; aero/propeller "
            f"non-isolable pairs {cross}"
        )
        # the paper's cross-coupling: aerodynamic pitch and yaw moments with the propeller's
        # (zero) pitch and yaw torques; under integral causality the three rotational equations
        # are integrated together, which also couples the roll moment with the propeller power
        # (reaction torque c82) and all moments with the inertia knowledge
        assert ("c83", "c74") in cross and ("c84", "c78") in cross
        if causality == "mixed":
            assert ("c74", "c77", "c83") in amb and ("c75", "c78", "c84") in amb
            assert len(cross) == 8
        else:
            assert ("c73", "c94") in cross and ("c76", "c95") in cross
            assert {"c73", "c77", "c84", "c122", "c128"} <= next(set(g) for g in amb if "c73" in g)
    iso = isolability(uav, causality="mixed")
    assert iso.n_isolable_pairs == 3392


# ------------------------------------------------------------------------------- Sec. V-C


def _check_generator(m: StructuralModel, eqs: set[str], residual: str, matching: dict[int, int]) -> None:
    """MSO, realizable, integrally causal, one dynamic variable, triangular (Case 1)."""
    assert is_pso(m, eqs) and redundancy(m, eqs) == 1
    assert all(redundancy(m, eqs - {e}) == 0 for e in eqs), "not minimal"
    rows = m.rows(eqs)
    assert set(matching) == set(rows) - {m.eq_index[residual]}
    var = m.unknowns
    for r, c in matching.items():
        e = m.equations[r]
        if e.is_differential:
            assert var[c] == e.derivative_of[0]  # integral causality
        else:
            assert var[c] in e.solvable  # realizable
    diff = [m.equations[r] for r in rows if m.equations[r].is_differential]
    assert [e.derivative_of for e in diff] == [("n_p", "dn_p")]
    # triangular: with the state n_p known, the algebraic evaluations have no loop
    solved_by = {var[c]: r for r, c in matching.items() if not m.equations[r].is_differential}
    graph = {
        x: [v for v in m.equations[r].unknowns if v != x and v in solved_by] for x, r in solved_by.items()
    }
    state: dict[str, int] = {}

    def visit(x: str) -> None:
        assert state.get(x) != 1, f"algebraic loop through {x}"
        if state.get(x) == 2:
            return
        state[x] = 1
        for y in graph[x]:
            visit(y)
        state[x] = 2

    for x in graph:
        visit(x)


def test_paper_vc_set_is_not_overdetermined(uav: StructuralModel) -> None:
    rows = uav.rows(PAPER_VC)
    occ = Counter(v for r in rows for v in uav.equations[r].unknowns)
    # 18 equations in 18 unknowns: n_mot (c97 without c98) and h (c109 without an altitude
    # source) each occur once, so the set has no redundancy
    assert len(rows) == len(occ) == 18
    assert sorted(v for v, k in occ.items() if k == 1) == ["h", "n_mot"]
    assert redundancy(uav, PAPER_VC) == 0


def test_closest_valid_vc_generator(uav: StructuralModel) -> None:
    s = SmallestMSOSearch(uav, valid_only=True)
    keep = [e for e in PAPER_VC if e not in ("c97", "s22", "d_n_p")]
    degenerate = ["c108", "c111"]  # inverses of c107 and of c109+c110: only fake redundancy
    sol = s.solve(
        residual=uav.eq_index["s22"],
        require=[uav.eq_index[e] for e in keep],
        forbid=[uav.eq_index[e] for e in degenerate],
    )
    assert sol is not None
    eqs = _names(uav, sol.equations)
    assert eqs == (set(PAPER_VC) - {"c97"}) | {"c107", "s12"}
    _check_generator(uav, eqs, "s22", sol.matching)
    assert {uav.unknowns[sol.matching[uav.eq_index[e]]] for e in ("c107", "s12", "c109", "c96")} == {
        "h",
        "z",
        "T",
        "dn_p",
    }


def test_smallest_valid_generator_on_the_propulsion_chain(uav: StructuralModel) -> None:
    s = SmallestMSOSearch(uav, valid_only=True)
    sol = s.solve(residual=uav.eq_index["s22"], require=[uav.eq_index[e] for e in CORE_CHAIN])
    assert sol is not None
    eqs = _names(uav, sol.equations)
    assert len(eqs) == 17 and set(CORE_CHAIN) | {"c91", "s22", "d_n_p"} <= eqs
    _check_generator(uav, eqs, "s22", sol.matching)


def test_inverse_pairs_create_structural_but_not_analytical_redundancy(uav: StructuralModel) -> None:
    # c108 restates c107, and c111 restates c109 with c110: structurally these sets are MSOs,
    # analytically their residual is identically zero (documented in fixed_wing_uav.md)
    for eqs in ({"s12", "c107", "c108"}, {"s15", "c109", "c110", "c111"}):
        assert is_pso(uav, eqs) and redundancy(uav, eqs) == 1
        sym = uav.symbolic
        vals = {"z": 321.0, "P": 97000.0, "h": 0.0, "T": 0.0}
        if "c108" in eqs:
            vals["h"] = float(isolate(sym.residual("c107"), "h", sym.domain).solution.subs(_subs(uav, vals)))
            r = sym.residual("c108")
        else:
            vals["h"] = float(isolate(sym.residual("c111"), "h", sym.domain).solution.subs(_subs(uav, vals)))
            vals["T"] = float(isolate(sym.residual("c109"), "T", sym.domain).solution.subs(_subs(uav, vals)))
            r = sym.residual("c110")
        assert abs(float(r.subs(_subs(uav, vals)))) < 1e-6 * (1 + abs(vals["P"]))


def _subs(m: StructuralModel, values: dict[str, float]) -> dict[sp.Symbol, float]:
    sym = m.symbolic
    out = {sp.Symbol(k, real=True): v for k, v in sym.parameters.items()}
    out.update({sp.Symbol(k, real=True): v for k, v in values.items()})
    return out


# ------------------------------------------------------------------------------- physics


@pytest.fixture(scope="module")
def flight():
    """A noise-free 40 s truth flight (no turbulence) with a climb and a 90 degree turn."""
    pytest.importorskip("jsbsim")
    cfgmod = pytest.importorskip("testbed.truth.config")
    model = pytest.importorskip("testbed.truth.model")
    cfg = cfgmod.TruthConfig(duration=40.0)
    cfg = cfg.replace(
        mission=cfgmod.Mission(
            commands=(
                cfgmod.Command(time=3.0, altitude=115.0),
                cfgmod.Command(time=15.0, heading=1.5707963),
                cfgmod.Command(time=28.0, airspeed=17.0),
            )
        )
    )
    with model.TruthModel(cfg) as tm:
        tm.reset(seed=3)
        log = tm.run()
    return log


def test_equations_hold_on_truth_flight_data(uav: StructuralModel, flight) -> None:
    X = {k: np.asarray(v, float) for k, v in flight.truth.items()}
    t = np.asarray(flight.time, float)
    P = dict(uav.symbolic.parameters)
    dt = t[1] - t[0]
    val: dict[str, np.ndarray | float] = dict(P)
    for k in ("u", "v", "w", "p", "q", "r", "phi", "theta", "psi", "lat", "lon", "z", "h", "V_a", "alpha"):
        val[k] = X[k]
    for k in ("beta", "rho", "P", "T", "n_p", "omega_p", "V_mot", "I_mot", "E_i", "m", "F_D", "F_Y", "F_L"):
        val[k] = X[k]
    for k in ("delta_a", "delta_e", "delta_r", "delta_t", "V_g", "chi", "gamma"):
        val[k] = X[k]
    val.update(P_t=X["Pt"], P_p=X["P_prop"], V_bat=X["V_bat_oc"], dpn=X["v_n"], dpe=X["v_e"], dpd=X["v_d"])
    val.update(a_m_x=X["a_x"], a_m_y=X["a_y"], a_m_z=X["a_z"])
    for s in ("phi", "theta", "p", "q", "r", "u", "v", "w", "n_p"):
        val["d" + s] = np.gradient(X[s], dt)
    val["dpsi"] = np.gradient(np.unwrap(X["psi"]), dt)
    ca, sa, cb, sb = np.cos(X["alpha"]), np.sin(X["alpha"]), np.cos(X["beta"]), np.sin(X["beta"])
    val.update(u_r=X["V_a"] * ca * cb, v_r=X["V_a"] * sb, w_r=X["V_a"] * sa * cb)
    sym = uav.symbolic

    def solve(eq: str, var: str) -> None:
        expr = isolate(sym.residual(eq), var, sym.domain).solution
        assert expr is not None, (eq, var)
        args = sorted(expr.free_symbols, key=str)
        val[var] = np.broadcast_to(sp.lambdify(args, expr, "numpy")(*[val[str(a)] for a in args]), t.shape)

    def scale(eq: str) -> float:
        lhs = sym.equations[eq].lhs
        args = sorted(lhs.free_symbols, key=str)
        values = np.broadcast_to(sp.lambdify(args, lhs, "numpy")(*[val[str(a)] for a in args]), t.shape)
        return max(float(np.abs(values).max()), 1e-3)

    def residual(eq: str) -> np.ndarray:
        r = sym.residual(eq)
        args = sorted(r.free_symbols, key=str)
        return np.broadcast_to(sp.lambdify(args, r, "numpy")(*[val[str(a)] for a in args]), t.shape)

    # forward evaluation through the model's own equations (a residual generator by hand)
    chain = [("c125", "m_e"), ("c121", "m_0"), ("c129", "g")]
    chain += [(f"c{126 + k}", f"p_me_{a}") for k, a in enumerate("xyz")]
    chain += [(f"c{122 + k}", f"j0_{a}{a}") for k, a in enumerate("xyz")]
    chain += [(f"c{18 + k}", f"p_CM_{a}") for k, a in enumerate("xyz")]
    chain += [(f"c{21 + k}", f"j_{a}{a}") for k, a in enumerate("xyz")]
    chain += [(f"c{24 + k}", f"j_{ij}") for k, ij in enumerate(("xy", "xz", "yx", "yz", "zx", "zy"))]
    chain += [(f"c{30 + k}", f"jI_{i}{j}") for k, (i, j) in enumerate((a, b) for a in "123" for b in "123")]
    chain += [(f"c{60 + k}", f"d{a}_CL") for k, a in enumerate("xyz")]
    chain += [(f"c{85 + k}", f"d{a}_p") for k, a in enumerate("xyz")]
    chain += [("c66", "qbar"), ("c54", "F_g_x"), ("c55", "F_g_y"), ("c56", "F_g_z")]
    chain += [("c57", "F_a_x"), ("c58", "F_a_y"), ("c59", "F_a_z")]
    chain += [("c92", "J_a"), ("c93", "C_t"), ("c79", "F_p_x"), ("c80", "F_p_y"), ("c81", "F_p_z")]
    chain += [("c48", "F_x"), ("c49", "F_y"), ("c50", "F_z")]
    chain += [
        ("c76", "C_l"),
        ("c77", "C_m"),
        ("c78", "C_n"),
        ("c73", "T_a_x"),
        ("c74", "T_a_y"),
        ("c75", "T_a_z"),
    ]
    chain += [("c63", "T_at_x"), ("c64", "T_at_y"), ("c65", "T_at_z")]
    chain += [("c95", "C_p"), ("c82", "T_p_x"), ("c83", "T_p_y"), ("c84", "T_p_z")]
    chain += [
        ("c88", "T_pt_x"),
        ("c89", "T_pt_y"),
        ("c90", "T_pt_z"),
        ("c51", "T_x"),
        ("c52", "T_y"),
        ("c53", "T_z"),
    ]
    chain += [("c39", "wxH_x"), ("c40", "wxH_y"), ("c41", "wxH_z")]
    chain += [("c98", "n_mot"), ("c101", "I_i"), ("c100", "P_mot"), ("c102", "P_elec"), ("c7", "V_i")]
    chain += [("c11", "u_w"), ("c12", "v_w"), ("c13", "w_w")]
    for eq, var in chain:
        solve(eq, var)
    # the propeller relations with the truth's own coefficients and axial advance ratio
    prop = {"C_t": X["C_t"], "C_p": X["C_p"], "J_a": X["J_a"], "P_p": X["P_prop"], "F_p_x": X["thrust"]}
    model_side = {n: val[n] for n in prop}
    val.update(prop)
    for eq in ("c79", "c93", "c94", "c95"):
        assert np.abs(residual(eq)).max() < 1e-3 * scale(eq), eq  # tables (dJ = 0.01) vs cubics
    assert np.abs(residual("c92")).max() < 0.02  # J from V_a instead of the axial airspeed
    solve("c48", "F_x")  # the accelerometer: exactly (aero + propeller force)/m, body axes
    for eq in ("s1", "s2", "s3"):
        assert np.abs(residual(eq)).max() < 1e-6 * scale(eq), eq
    val.update(model_side)
    solve("c48", "F_x")
    k = slice(100, -100)
    steady = (X["I_mot"] > 0.5) & (X["I_mot"] < 39.0)  # ESC conducting, below its current limit
    # exact relations (noise-free truth): tolerance relative to the signal scale
    exact = ["c1", "c2", "c3", "c8", "c9", "c10", "c14", "c15", "c16", "c17", "c91", "c97", "c99"]
    exact += ["c107", "c108", "c109"]
    for eq in exact:
        assert np.abs(residual(eq)[k]).max() < 1e-6 * scale(eq), eq
    # nearly exact: JSBSim's own gas constant and atmosphere, and its compressible pitot
    assert np.abs(residual("c112")[k]).max() < 1e-4 * scale("c112")
    assert np.abs(residual("c110")[k]).max() < 5.0  # Pa
    assert np.abs(residual("c111")[k]).max() < 0.5  # m
    assert np.abs(residual("c113")[k]).max() < 1.0  # Pa
    assert np.abs(X["thrust"] - val["F_p_x"])[k].max() < 0.05 * np.abs(X["thrust"]).max()
    # dynamics against finite differences of the truth states (rms, relative to the signal)
    for eq, state in [("c4", "dphi"), ("c5", "dtheta"), ("c6", "dpsi"), ("c45", "du"), ("c46", "dv")]:
        r = residual(eq)[k]
        assert np.sqrt(np.mean(r**2)) < 0.02 * np.abs(np.asarray(val[state])[k]).max() + 1e-3, eq
    # the mean force balance holds with the local gravity of c129 (WGS84 normal gravity at the
    # home latitude, 0.0069 m/s^2 under standard gravity at 38 deg N); what is left is the
    # Coriolis acceleration of the rotating Earth, 2 Omega V ~ 0.0013 m/s^2, that the
    # flat-Earth model leaves out
    for eq in ("c45", "c46", "c47"):
        assert abs(float(np.mean(residual(eq)[k]))) < 0.003, eq
    # drag: the truth's attached-flow polar, expanded in alpha (c70 with C_D_alpha2)
    val["C_D"] = X["F_D"] / (np.asarray(val["qbar"]) * P["S"])
    assert np.abs(residual("c70")[k]).max() < 1e-4
    for eq in ("c47", "c42", "c43", "c44"):
        r = residual(eq)[k]
        assert np.sqrt(np.mean(r**2)) < 0.05, eq  # m/s^2, rad/s^2
    val["P_p"] = X["P_prop"]
    r96 = residual("c96")[k][steady[k]]
    dn = np.abs(np.asarray(val["dn_p"])[k][steady[k]])
    # the truth's motor power lags one JSBSim frame behind the speed: ~10% of the acceleration
    assert np.median(np.abs(r96)) < 0.15 * np.median(dn) + 0.01
    r103 = residual("c103")[k][steady[k]]
    assert np.abs(r103).max() < 1e-6

    # the sign conventions the roll and yaw balances rely on: flipping either breaks them
    def rms(eq: str) -> float:
        return float(np.sqrt(np.mean(residual(eq)[k] ** 2)))

    rms_p, rms_r = rms("c42"), rms("c44")
    val["T_p_x"] = -np.asarray(val["T_p_x"])  # propeller reaction torque +P_p/omega_p
    solve("c88", "T_pt_x")
    solve("c51", "T_x")
    assert rms("c42") > 3 * rms_p
    val["T_p_x"] = -np.asarray(val["T_p_x"])
    solve("c88", "T_pt_x")
    solve("c51", "T_x")
    val["j_xz"] = val["j_zx"] = P["J0_xz"]  # tensor element +J_xz instead of -J_xz
    for eq, var in [
        (f"c{30 + i}", f"jI_{a}{b}") for i, (a, b) in enumerate((a, b) for a in "123" for b in "123")
    ]:
        solve(eq, var)
    for eq, var in [("c39", "wxH_x"), ("c40", "wxH_y"), ("c41", "wxH_z")]:
        solve(eq, var)
    assert rms("c44") > 3 * rms_r


@pytest.mark.oracle
@pytest.mark.parametrize("causality", ["mixed", "int"])
def test_detectability_and_isolability_equal_fdt(uav: StructuralModel, causality: str) -> None:
    """Exported with every variable solvable, FDT gives the same answers on the UAV structure."""
    import warnings

    from fdi.model.fdt import to_fdt

    m = uav.with_all_solvable()
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        fm = to_fdt(m)
        df, _ = fm.DetectabilityAnalysis(causality=causality)
        im = fm.IsolabilityAnalysis(causality=causality)
    assert set(detectability(m, causality=causality).detectable) == set(df)
    assert np.array_equal(isolability(m, causality=causality).isolable, im == 0)  # FDT: 1 = NOT isolable


def test_lint_cli_reports_compliance(capsys) -> None:
    import json

    from testbed.cli import main

    path = str(Path(__file__).resolve().parents[3] / "fdi" / "models" / "fixed_wing_uav.yaml")
    assert main(["lint", path]) == 0
    assert "10 var_s edge(s) are singular" in capsys.readouterr().out
    assert main(["lint", path, "--json"]) == 0
    assert json.loads(capsys.readouterr().out) == {"compliant": True, "proposition1": [], "proposition2": []}


def test_the_ilp_bound_is_a_node_count_and_reaching_it_is_an_error(uav: StructuralModel) -> None:
    """No wall-clock limit: the same answer on any machine, and a bound reached never reads
    as 'no MSO' (every solve of this file closes at the root node: one node is enough)."""
    from fdi.errors import SolverError

    one = SmallestMSOSearch(uav, valid_only=True, node_limit=1).solve(residual=uav.eq_index["s22"])
    assert one is not None and _names(uav, one.equations) == {"c97", "c98", "c99", "s20", "s21", "s22"}
    with pytest.raises(SolverError, match="branch-and-bound"):
        SmallestMSOSearch(uav, valid_only=True, node_limit=0).solve(residual=uav.eq_index["s22"])
