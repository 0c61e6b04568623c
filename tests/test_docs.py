"""The docs stay true: a short README, every measured number stamped with its commit, the
output reference in step with the writers, links that resolve."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
COMMIT = re.compile(r"[Cc]ommits?:? `?([0-9a-f]{7,40})\b")
LINK = re.compile(r"\]\(([^)#\s]+)(#[^)]*)?\)")


def test_readme_is_short_and_starts_with_the_two_commands() -> None:
    lines = (ROOT / "README.md").read_text(encoding="utf-8").splitlines()
    assert len(lines) <= 250
    head = "\n".join(lines[:6])
    assert head.index("make run") < head.index("make test")


def _sections(text: str) -> list[str]:
    """The page split at its level-2 headings (the part before the first one included)."""
    return re.split(r"\n(?=## )", text)


@pytest.mark.parametrize("page", sorted((ROOT / "docs" / "experiments").glob("*.md")), ids=lambda p: p.name)
def test_every_measured_section_names_its_commit(page: Path) -> None:
    text = page.read_text(encoding="utf-8")
    assert COMMIT.search(text.split("\n## ")[0]) or all(COMMIT.search(s) for s in _sections(text)[1:]), (
        f"{page.name}: name the commit that produced the numbers"
    )
    for section in _sections(text):
        has_table = any(line.startswith("|") and re.search(r"\d", line) for line in section.splitlines())
        if has_table:
            assert COMMIT.search(section) or COMMIT.search(text.split("\n## ")[0]), (
                f"{page.name}: a table without its commit: {section.splitlines()[0]}"
            )


def test_the_named_commits_exist() -> None:
    import subprocess

    if not (ROOT / ".git").exists():
        pytest.skip("not a git checkout")
    named = {c for p in (ROOT / "docs" / "experiments").glob("*.md") for c in COMMIT.findall(p.read_text())}
    assert named
    for c in sorted(named):
        found = subprocess.run(
            ["git", "-C", str(ROOT), "cat-file", "-e", f"{c}^{{commit}}"], capture_output=True
        )
        assert found.returncode == 0, (
            f"docs/experiments names commit {c}, which this repository does not have"
        )


def test_outputs_reference_lists_every_rows_column() -> None:
    from testbed.campaign.rows import arrow_schema

    doc = (ROOT / "docs" / "outputs.md").read_text(encoding="utf-8")
    missing = [f.name for f in arrow_schema() if f"| `{f.name}` |" not in doc]
    assert missing == [], "regenerate the rows.parquet table of docs/outputs.md"


@pytest.mark.parametrize(
    "page", [ROOT / "README.md", *sorted((ROOT / "docs").rglob("*.md"))], ids=lambda p: p.name
)
def test_relative_links_resolve(page: Path) -> None:
    for target, _ in LINK.findall(page.read_text(encoding="utf-8")):
        if "://" in target:
            continue
        assert (page.parent / target).exists(), f"{page.relative_to(ROOT)}: broken link {target}"


def test_nothing_shipped_cites_a_file_outside_the_repository() -> None:
    """Docstrings and data files cite the primary literature, not the team's notes."""
    outside = ("REFERENCE.md", "/work/shared")
    offenders = [
        f"{p.relative_to(ROOT)}:{i}"
        for folder in ("fdi", "testbed", "aircraft", "scenarios", "docs")
        for p in sorted((ROOT / folder).rglob("*"))
        if p.suffix in {".py", ".yaml", ".md", ".xml", ".json", ".c", ".h"} and "__pycache__" not in p.parts
        for i, line in enumerate(p.read_text(encoding="utf-8").splitlines(), 1)
        if any(s in line for s in outside)
    ]
    assert offenders == [], "cite the paper or book instead"


def test_the_tutorial_runs_from_an_empty_folder(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    """docs/tutorial.md, every example, where a user runs it: an empty folder, not the
    repository root (issue 28: it named files relative to the root). Its outputs are checked
    as doctests."""
    import doctest

    monkeypatch.chdir(tmp_path)
    result = doctest.testfile(
        str(ROOT / "docs" / "tutorial.md"),
        module_relative=False,
        optionflags=doctest.ELLIPSIS | doctest.NORMALIZE_WHITESPACE,
        raise_on_error=False,
        report=True,
    )
    assert result.attempted > 25 and result.failed == 0, result
