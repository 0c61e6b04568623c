"""The layers hold: import-linter's contracts in pyproject.toml pass, and they cover every
package (a new package outside the layers would be held by nothing)."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import grimp
import pytest
import tomllib

ROOT = Path(__file__).resolve().parents[1]
CONTRACTS = tomllib.loads((ROOT / "pyproject.toml").read_text(encoding="utf-8"))["tool"]["importlinter"]


def _layered(container: str) -> set[str]:
    for c in CONTRACTS["contracts"]:
        if c["type"] == "layers" and c["containers"] == [container]:
            return {m.strip() for layer in c["layers"] for m in layer.replace(":", "|").split("|")}
    raise AssertionError(f"no layers contract for {container}")


def test_the_contracts_pass() -> None:
    lint = Path(sys.executable).with_name("lint-imports")
    done = subprocess.run([str(lint), "--no-cache"], cwd=ROOT, capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stdout[-3000:]
    assert "0 broken" in done.stdout


@pytest.mark.parametrize("container", ["fdi", "testbed", "testbed.run"])
def test_every_package_is_in_a_layer(container: str) -> None:
    graph = grimp.build_graph("fdi", "testbed")
    children = {m.rsplit(".", 1)[1] for m in graph.find_children(container)}
    missing = children - _layered(container)
    assert not missing, f"{container}: add {sorted(missing)} to a layer in pyproject.toml [tool.importlinter]"


def test_fdi_never_imports_testbed() -> None:
    graph = grimp.build_graph("fdi", "testbed")
    chains = graph.find_shortest_chains(importer="fdi", imported="testbed", as_packages=True)
    assert not chains, chains
