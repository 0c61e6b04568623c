"""Optional dependencies fail with the extra to install, not an ImportError traceback."""

from __future__ import annotations

import sys

import pytest

from fdi.extras import MissingExtraError, require


def test_missing_module_names_the_extra() -> None:
    with pytest.raises(MissingExtraError, match=r"pip install 'fdi-testbed\[cluster\]'"):
        require("no_such_module_for_fdi_tests", "cluster", "a test")


def test_dask_engine_without_distributed(monkeypatch: pytest.MonkeyPatch) -> None:
    from testbed.campaign.execute import DaskEngine

    monkeypatch.setitem(sys.modules, "distributed", None)  # import fails as if not installed
    with pytest.raises(MissingExtraError, match=r"fdi-testbed\[cluster\]"):
        DaskEngine(scheduler="local")


def test_fdt_export_without_the_toolbox(monkeypatch: pytest.MonkeyPatch) -> None:
    from fdi.model.fdt import to_fdt
    from fdi.model.structural import model_from_rows

    monkeypatch.setitem(sys.modules, "faultdiagnosistoolbox", None)
    with pytest.raises(MissingExtraError, match=r"fdi-testbed\[fdt\]"):
        to_fdt(model_from_rows([["x"], ["x"]]))
