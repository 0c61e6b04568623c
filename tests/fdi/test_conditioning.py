"""Singular var_s edges: detection on the declared envelope, removal, and what it does to generators."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
import sympy as sp

from fdi.model import load_model, native_model_from_text
from fdi.model.conditioning import singular_edges, uses_singular_edge, well_conditioned
from fdi.resgen import residual_generator
from fdi.resgen.bankspec import load_bank_spec, write_bank_spec

ROOT = Path(__file__).resolve().parents[2]

# Flat-earth position and altitude: z can be had from the position equation e1 (singular at
# lat = lat0, which the range allows) or from a barometric altitude e3 (well conditioned).
FLAT_EARTH = """
name: flat_earth
parameters:
  values: {lat0: 0.65, R: 6.4e6}
variables:
  unknown:
    - {name: z, range: [0, 1000]}
    - {name: pn, range: [-5000, 5000]}
    - {name: lat, range: [0.6, 0.7]}
  measured: [pn_m, lat_m, h_m]
  parameter: [lat0, R]
equations:
  - {id: e1, eq: "pn = (R + z)*sin(lat - lat0)", solvable: [pn, z, lat]}
  - {id: e2, eq: "pn_m = pn", fault: true}
  - {id: e3, eq: "h_m = z", fault: true}
  - {id: e4, eq: "lat_m = lat", fault: true}
  - {id: e5, eq: "2*z = pn_m + z + 3", solvable: [z]}
"""


@pytest.fixture(scope="module")
def flat():
    return native_model_from_text(FLAT_EARTH)


def test_singular_edge_is_the_one_whose_derivative_vanishes_in_the_envelope(flat) -> None:
    edges = singular_edges(flat)
    assert [(e.equation, e.variable) for e in edges] == [("e1", "z")]
    e = edges[0]
    assert e.declared and "lat - lat0" in e.derivative
    # independent check: the derivative is zero at a point inside the declared ranges ...
    sym = flat.symbolic.symbols

    def at(expr, **values):
        return float(expr.subs({sym[k]: v for k, v in values.items()}))

    d = sp.diff(flat.symbolic.residual("e1"), sym["z"])
    assert at(d, lat=0.65, lat0=0.65) == 0.0 and 0.6 <= 0.65 <= 0.7
    # ... while the kept edges never vanish there: d/dpn = 1, d/dlat = -(R + z)*cos(lat - lat0)
    for v, lo in (("pn", 1.0), ("lat", 6.4e6 * math.cos(0.05))):
        dv = sp.diff(flat.symbolic.residual("e1"), sym[v])
        vals = [abs(at(dv, lat=x, lat0=0.65, R=6.4e6, z=zz)) for x in (0.6, 0.7) for zz in (0, 1000)]
        assert min(vals) >= 0.99 * lo


def test_well_conditioned_model_keeps_structure_and_drops_only_the_edge(flat) -> None:
    wc = well_conditioned(flat)
    assert wc.equation("e1").solvable == ("pn", "lat")
    assert [e.unknowns for e in wc.equations] == [e.unknowns for e in flat.equations]
    assert wc.symbolic is flat.symbolic and singular_edges(wc) == ()
    assert well_conditioned(wc) is wc


def test_generator_that_needs_the_singular_edge_has_no_valid_matching_once_it_is_removed(flat) -> None:
    mso = ["e1", "e2", "e3", "e4"]
    declared = residual_generator(flat, mso, "e3")  # e3 compares h_m with z solved from e1
    assert declared.valid and declared.matching["e1"] == "z"
    assert uses_singular_edge(dict(declared.matching), singular_edges(flat))
    strict = residual_generator(well_conditioned(flat), mso, "e3")
    assert not strict.valid
    # with e1 as the residual equation the same MSO is fine: nothing is solved through sin(lat - lat0)
    assert residual_generator(well_conditioned(flat), mso, "e1").valid


@pytest.mark.parametrize("backend", ["python", "c"])
def test_the_singular_generator_amplifies_position_noise_by_one_over_sin(flat, backend) -> None:
    """Why it matters: 100 m north of home, 1 cm of position noise is ~640 m of altitude."""
    from fdi.numeric import ResidualBank

    mso = ["e1", "e2", "e3", "e4"]
    singular = residual_generator(flat, mso, "e3")
    sound = residual_generator(well_conditioned(flat), mso, "e1")
    R, lat0, z, pn = 6.4e6, 0.65, 100.0, 100.0
    n = 2000
    t = np.arange(n) * 0.01
    rng = np.random.default_rng(1)
    signals = {
        "pn_m": pn + 0.01 * rng.standard_normal(n),
        "lat_m": np.full(n, lat0 + math.asin(pn / (R + z))),
        "h_m": np.full(n, z),
    }
    if backend == "c":
        from fdi.numeric.cback import compiler_available

        if not compiler_available():
            pytest.skip("no C compiler")
    bank = ResidualBank(flat, [singular, sound], names=["singular", "sound"], backend=backend)
    res = bank.run(t, signals).residuals
    assert np.std(res["singular"]) == pytest.approx(0.01 * (R + z) / pn, rel=0.1)  # ~640 m
    assert np.std(res["sound"]) == pytest.approx(0.01, rel=0.1)  # the noise itself


def test_uav_singular_edges_are_exactly_the_trigonometric_and_flat_earth_inversions() -> None:
    uav = load_model(ROOT / "fdi" / "models" / "fixed_wing_uav.yaml")
    found = {(e.equation, e.variable) for e in singular_edges(uav)}
    assert found == {
        ("c9", "V_i"),  # gamma = asin(climb rate / V_i): singular in level flight
        ("c10", "gamma"),  # V_g = V_i cos(gamma): singular at gamma = 0
        ("c14", "u_r"),  # alpha = atan(w_r / u_r): singular at w_r = 0
        ("c15", "V_a"),  # beta = asin(v_r / V_a): singular at v_r = 0
        ("c56", "phi"),
        ("c56", "theta"),  # F_g_z = m g cos(theta) cos(phi): singular at wings level
        ("c104", "z"),
        ("c105", "z"),  # flat-earth position: singular at the home latitude / longitude
        ("s3", "phi"),
        ("s3", "theta"),  # accelerometer z: cos(theta) cos(phi), as c56
    }
    dom = uav.symbolic.domain
    for name in ("phi", "theta", "gamma"):
        lo, hi = dom[name]
        assert lo < 0.0 < hi  # the envelope contains the zero of the derivative
    assert dom["lat"][0] < dom["lat0"][0] < dom["lat"][1]


def test_shipped_bank_is_well_conditioned() -> None:
    uav = load_model(ROOT / "fdi" / "models" / "fixed_wing_uav.yaml")
    path = ROOT / "fdi" / "models" / "fixed_wing_uav.bank.json"
    names, gens = load_bank_spec(path, uav)
    edges = singular_edges(uav)
    assert all(not uses_singular_edge(dict(g.matching), edges) for g in gens)
    assert "r_s22_18" in names  # the Sec. V-C propeller residual survives
    # GPS altitude is still tested, through a small well-conditioned generator (not c104/c105)
    assert any("s12" in g.mso and len(g.mso) <= 5 for g in gens)


def test_bank_file_records_and_honours_its_var_s(flat, tmp_path) -> None:
    mso = ["e1", "e2", "e3", "e4"]
    gen = residual_generator(well_conditioned(flat), mso, "e1")
    path = tmp_path / "bank.json"
    write_bank_spec(flat, [gen], path, excluded_edges=singular_edges(flat))
    _, back = load_bank_spec(path, flat)
    assert back[0].matching == gen.matching and "z" not in [back[0].matching.get("e1")]
    bad = tmp_path / "bad.json"
    bad.write_text(path.read_text().replace('"well-conditioned"', '"loose"'))
    with pytest.raises(Exception, match="var_s must be"):
        load_bank_spec(bad, flat)


def test_analysis_report_lists_the_singular_edges(flat) -> None:
    from fdi.analysis import analyze

    report = analyze(flat)
    assert [(e["equation"], e["variable"]) for e in report.to_dict()["singular_edges"]] == [("e1", "z")]
    assert "e1->z" in report.summary()


def test_analyze_lists_which_generators_need_a_singular_edge(tmp_path) -> None:
    import json
    import subprocess
    import sys

    path = tmp_path / "flat_earth.yaml"
    path.write_text(FLAT_EARTH)
    out = subprocess.run(
        [sys.executable, "-m", "testbed.cli", "analyze", str(path), "--json", "--residual-generators", "all"],
        capture_output=True,
        text=True,
        cwd=ROOT,
    )
    assert out.returncode == 0, out.stderr
    gens = {(tuple(g["mso"]), g["residual"]): g for g in json.loads(out.stdout)["residual_generators"]}
    mso = ("e1", "e2", "e3", "e4")
    assert gens[(mso, "e3")]["singular_edges"] == ["e1->z"]  # only closes through z from e1
    assert gens[(mso, "e1")]["singular_edges"] == []


@pytest.mark.parametrize("which", ["all", "selected"])
def test_analyze_text_report_marks_singular_generators(tmp_path, capsys, which) -> None:
    from testbed.cli import main

    path = tmp_path / "flat_earth.yaml"
    path.write_text(FLAT_EARTH)
    assert main(["analyze", str(path), "--residual-generators", which]) == 0
    out = capsys.readouterr().out
    if which == "all":
        assert "SINGULAR: e1->z" in out  # the e3 generator closes only through z from e1
    else:
        assert "SINGULAR" not in out  # the selection runs on the well-conditioned var_s
    assert "residual generators" in out.lower()
