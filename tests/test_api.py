"""The package-level API: ``import fdi; help(fdi)`` lists it, every name resolves, and importing
a package stays light (its heavy modules load on first use)."""

from __future__ import annotations

import pydoc
import subprocess
import sys

import pytest

import fdi
import testbed


@pytest.mark.parametrize("package", [fdi, testbed], ids=["fdi", "testbed"])
def test_help_lists_the_api_and_every_name_resolves(package) -> None:
    text = pydoc.render_doc(package, renderer=pydoc.plaintext)
    names = [n for n in package.__all__ if n != "__version__"]
    assert len(names) >= 20
    for name in names:
        assert name in text, name
        assert getattr(package, name) is not None
    assert set(names) <= set(dir(package))
    with pytest.raises(AttributeError, match="no attribute 'nonsense'"):
        package.nonsense  # noqa: B018


def test_importing_the_packages_loads_no_heavy_module() -> None:
    code = "import fdi, testbed, sys; print(sorted(m for m in ('sympy', 'scipy', 'pandas', 'jsbsim', 'pydantic', 'matplotlib') if m in sys.modules))"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "[]"
