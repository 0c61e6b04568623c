"""The tutorial runs where a user runs it: in an empty folder, not the repository root (every
file it names is a packaged name, so it must not depend on the working directory)."""

from __future__ import annotations

from pathlib import Path

import pytest


@pytest.fixture(autouse=True)
def _in_an_empty_folder(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.chdir(tmp_path)
