"""The shared parameter file: flat, unique leaves, located errors."""

from __future__ import annotations

import pytest

from testbed.errors import SimulationError
from testbed.truth.parameters import load_parameters


def test_shared_values_are_the_published_ones(params) -> None:
    assert params["K_v"] == 13.333
    assert params["D_p"] == 0.305
    assert params["C_D_0"] == 0.02824  # tangent of the truth polar at alpha = 0
    k = 1 / (3.141592653589793 * params["oswald"] * params["b"] ** 2 / params["S"])
    assert params["C_D_0"] == pytest.approx(params["C_D_p"] + k * params["C_L_0"] ** 2, abs=1e-5)
    assert params["C_D_alpha"] == pytest.approx(2 * k * params["C_L_0"] * params["C_L_alpha"], abs=1e-3)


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
