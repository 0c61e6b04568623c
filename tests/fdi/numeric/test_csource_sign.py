"""Regression: ``sign(a)`` printed without its parentheses broke ``b*sign(a)`` in C.

``x = y1**(1/3)`` on the reals is ``sign(y1)*|y1|**(1/3)``; the C text was
``cbrt(fabs(y1))*(double)(y1 > 0) - (double)(y1 < 0)``, which is -1, not -2, at y1 = -8.
"""

from __future__ import annotations

import numpy as np
import pytest

from fdi.model import native_model_from_text
from fdi.numeric import ResidualBank
from fdi.numeric.cback import compiler_available
from fdi.resgen import residual_generator

MODEL = """
variables: {unknown: [x], measured: [y1, y2]}
equations: [{id: e1, eq: "y1 = x**3"}, {id: e2, eq: "y2 = x"}]
"""


@pytest.mark.skipif(not compiler_available(), reason="no C compiler")
def test_odd_root_of_a_negative_number_in_c(tmp_path, monkeypatch) -> None:
    monkeypatch.setenv("FDI_CACHE_DIR", str(tmp_path))
    m = native_model_from_text(MODEL)
    gens = [residual_generator(m, ["e1", "e2"], "e2")]
    t = np.arange(4.0)
    x = np.array([-2.0, -0.5, 0.0, 3.0])
    sig = {"y1": x**3, "y2": x}
    bank = ResidualBank(m, gens, backend="c")
    assert bank.backend == "c"
    c = bank.run(t, sig)
    py = ResidualBank(m, gens, backend="python").run(t, sig)
    name = bank.names[0]
    np.testing.assert_allclose(py.residuals[name], 0.0, atol=1e-12)
    np.testing.assert_allclose(c.residuals[name], py.residuals[name], atol=1e-12)
