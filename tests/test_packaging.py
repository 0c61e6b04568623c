"""The wheel is a complete product: built, installed into a fresh environment, run elsewhere.

The fresh environment gets the wheel alone (``--no-deps``); its dependencies come from this
test environment's site-packages through a ``.pth`` line, so the test downloads nothing.
A ``.pth`` line adds a folder without processing the ``.pth`` files inside it, so the
editable install of this checkout stays invisible to the fresh environment. ``analyze`` runs
with ``--no-mtes`` and node budgets of 1,000: the MSO and MTES counts are CPU time (12 of the
test's 30 s with the default budgets), not a lookup of packaged data.
"""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
import sysconfig
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
#: Repository folder -> the package it is installed as.
TREES = {
    "fdi": "fdi",
    "testbed": "testbed",
    "aircraft": "testbed.data.aircraft",
    "scenarios": "testbed.data.scenarios",
}
DATA_SUFFIXES = {".py", ".yaml", ".json", ".xml", ".md", ".c", ".h"}
NOT_PACKAGED = {"__pycache__", "figures"}


def _pyproject() -> dict:
    tomllib = pytest.importorskip("tomllib")
    return tomllib.loads((ROOT / "pyproject.toml").read_text(encoding="utf-8"))


def _folders_with_files() -> dict[str, set[str]]:
    """Installed package name -> the suffixes of the files in its folder."""
    found: dict[str, set[str]] = {}
    for folder, package in TREES.items():
        for d in [ROOT / folder, *(p for p in (ROOT / folder).rglob("*") if p.is_dir())]:
            rel = d.relative_to(ROOT / folder).parts
            suffixes = {f.suffix for f in d.iterdir() if f.is_file()} & DATA_SUFFIXES
            if suffixes and not NOT_PACKAGED & set(rel):
                found[".".join((package, *rel))] = suffixes
    return found


def test_every_code_and_data_folder_is_a_listed_package() -> None:
    setuptools = _pyproject()["tool"]["setuptools"]
    listed = set(setuptools["packages"])
    found = _folders_with_files()
    assert set(found) - listed == set(), "add these folders to [tool.setuptools] packages in pyproject.toml"
    assert listed - set(found) == set(), "pyproject.toml lists packages with no files"
    data = setuptools["package-data"]
    for package, suffixes in found.items():
        for suffix in suffixes - {".py"}:
            assert f"*{suffix}" in data.get(package, []), (
                f"{package}: its {suffix} files are not package data"
            )


def _run(cmd: list[str], cwd: Path, env: dict[str, str], timeout: float = 600) -> subprocess.CompletedProcess:
    proc = subprocess.run(cmd, cwd=cwd, env=env, capture_output=True, text=True, timeout=timeout)
    assert proc.returncode == 0, (
        f"{' '.join(cmd)} -> {proc.returncode}\n{proc.stdout[-2000:]}\n{proc.stderr[-3000:]}"
    )
    return proc


@pytest.mark.slow
def test_installed_wheel_runs_from_another_folder(tmp_path: Path, private_cache: Path) -> None:
    # a cache folder of its own: the installed copy's sources are the repository's, so the
    # session's calibration of prop_blade would serve it, and its run would not fly
    env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "VIRTUAL_ENV")}
    source = tmp_path / "source"  # a copy: the build leaves build/ and *.egg-info behind
    source.mkdir()
    for name in ("pyproject.toml", "README.md", "LICENSE"):
        shutil.copy2(ROOT / name, source / name)
    for folder in TREES:
        shutil.copytree(ROOT / folder, source / folder, ignore=shutil.ignore_patterns("__pycache__", "*.so"))
    wheels = tmp_path / "wheels"
    _run(
        [
            sys.executable,
            "-m",
            "pip",
            "wheel",
            "-q",
            "--no-deps",
            "--no-build-isolation",
            "-w",
            str(wheels),
            str(source),
        ],
        tmp_path,
        env,
    )
    (wheel,) = wheels.glob("fdi_testbed-*.whl")
    venv = tmp_path / "venv"
    _run([sys.executable, "-m", "venv", "--without-pip", str(venv)], tmp_path, env)
    python = venv / "bin" / "python"
    _run(
        [sys.executable, "-m", "pip", "--python", str(python), "install", "-q", "--no-deps", str(wheel)],
        tmp_path,
        env,
    )
    purelib = Path(
        _run(
            [str(python), "-c", "import sysconfig; print(sysconfig.get_paths()['purelib'])"], tmp_path, env
        ).stdout.strip()
    )
    deps = {sysconfig.get_paths()["purelib"], sysconfig.get_paths()["platlib"]}
    (purelib / "zz_test_dependencies.pth").write_text("\n".join(sorted(deps)) + "\n", encoding="utf-8")

    work = tmp_path / "elsewhere"
    work.mkdir()
    where = _run(
        [
            str(python),
            "-c",
            "import fdi, testbed, testbed.data as d; print(fdi.__file__, testbed.__file__, d.aircraft_dir())",
        ],
        work,
        env,
    )
    assert all(str(venv) in p for p in where.stdout.split()), where.stdout

    testbed = str(venv / "bin" / "testbed")
    # the run (16 calibration flights) flies while the other three commands run beside it
    flight = subprocess.Popen(
        [testbed, "run", "prop_blade", "--no-plot", "--quiet"],
        cwd=work,
        env=env,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    try:
        listing = _run([testbed, "scenarios"], work, env).stdout
        assert "prop_blade" in listing and "cruise_nominal" in listing
        budgets = ["--no-mtes", "--mso-nodes", "1000", "--estimate-nodes", "1000"]  # counts: CPU, not data
        analyze = _run([testbed, "analyze", "fixed_wing_uav", *budgets], work, env).stdout
        assert "detectable faults" in analyze
        _run([testbed, "lint", "fixed_wing_uav"], work, env)
        out, err = flight.communicate(timeout=600)
    finally:
        if flight.poll() is None:
            flight.kill()
    assert flight.returncode == 0 and "verdict: PASS" in out, err[-3000:]
    assert list((work / "results" / "prop_blade").glob("*/summary.json")), "results go to ./results"


def test_no_path_is_computed_from_the_source_layout() -> None:
    """Package code finds its data with importlib.resources (fdi.resources, testbed.data)."""
    offenders = [
        f"{p.relative_to(ROOT)}:{i}"
        for package in ("fdi", "testbed")
        for p in sorted((ROOT / package).rglob("*.py"))
        for i, line in enumerate(p.read_text(encoding="utf-8").splitlines(), 1)
        if "__file__" in line or ".parents[" in line
    ]
    assert offenders == [], "use fdi.resources.package_dir / testbed.data instead"
