"""The shared parameter file: flat, unique leaves, located errors."""

from __future__ import annotations

import pytest

from testbed.errors import SimulationError
from testbed.truth.parameters import load_parameters


def test_shared_values_are_the_published_ones(params) -> None:
    assert params["K_v"] == 13.333
    assert params["D_p"] == 0.305
    assert params["C_D_0"] == 0.02824  # the truth polar expanded in alpha (attached flow)
    k = 1 / (3.141592653589793 * params["oswald"] * params["b"] ** 2 / params["S"])
    assert params["C_D_0"] == pytest.approx(params["C_D_p"] + k * params["C_L_0"] ** 2, abs=1e-5)
    assert params["C_D_alpha"] == pytest.approx(2 * k * params["C_L_0"] * params["C_L_alpha"], abs=1e-3)
    assert params["C_D_alpha2"] == pytest.approx(k * params["C_L_alpha"] ** 2, abs=1e-4)


def test_local_gravity_is_wgs84_normal_gravity(params) -> None:
    """Somigliana's closed form at the home latitude against the WGS84 normal gravity at the
    equator and the pole (NIMA TR8350.2: 9.7803253359 and 9.8321849378 m/s^2)."""
    import math

    def normal(lat: float) -> float:
        s2 = math.sin(lat) ** 2
        return params["g_e"] * (1 + params["k_g"] * s2) / math.sqrt(1 - params["e2"] * s2)

    assert normal(0.0) == pytest.approx(9.7803253359, abs=1e-9)
    assert normal(math.pi / 2) == pytest.approx(9.8321849378, abs=1e-8)
    assert 9.79 < normal(params["lat0"]) < params["g0"]  # 38 deg N: below standard gravity


def test_unknown_name_suggests(params) -> None:
    with pytest.raises(KeyError, match="did you mean 'K_v'"):
        params["K_vv"]


def test_duplicate_leaf_is_rejected(tmp_path) -> None:
    f = tmp_path / "p.yaml"
    f.write_text("a:\n  x: 1\nb:\n  x: 2\n")
    with pytest.raises(SimulationError, match=r"p.yaml:4: b.x: duplicate leaf name"):
        load_parameters(f)


def test_non_number_is_rejected(tmp_path) -> None:
    f = tmp_path / "p.yaml"
    f.write_text("a:\n  x: one\n")
    with pytest.raises(SimulationError, match=r"p.yaml:2: a.x: expected a number"):
        load_parameters(f)
