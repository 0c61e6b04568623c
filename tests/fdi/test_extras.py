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


def test_resource_references_name_only_trusted_packages() -> None:
    from fdi.errors import ModelError
    from fdi.resources import resource_path

    assert resource_path("testbed.data.aircraft/skywalker2013/parameters.yaml").is_file()
    for bad, why in (
        ("os/path.py", "only data of the packages"),
        ("testbed/../../etc/passwd", "package/relative/path"),
        ("testbed.data.aircraft/nothing.yaml", "no such file"),
        ("testbed", "package/relative/path"),
    ):
        with pytest.raises(ModelError, match=why):
            resource_path(bad)
