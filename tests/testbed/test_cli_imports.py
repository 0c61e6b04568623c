"""The CLI starts without the heavy modules: `testbed --help` must stay instant.

Deterministic checks on ``sys.modules`` in a fresh interpreter, not timings (the timing is
measured by tests/benchmarks/bench_cli.py).
"""

from __future__ import annotations

import json
import subprocess
import sys

HEAVY = ("sympy", "scipy", "matplotlib", "pandas", "jsbsim", "dask")


def _loaded(code: str) -> list[str]:
    probe = f"{code}\nimport json, sys\nprint(json.dumps(sorted(m for m in {HEAVY!r} if m in sys.modules)))"
    out = subprocess.run([sys.executable, "-c", probe], capture_output=True, text=True, check=True)
    return json.loads(out.stdout.strip().splitlines()[-1])


def test_importing_the_cli_loads_no_heavy_module() -> None:
    assert _loaded("import testbed.cli") == []


def test_building_every_subcommand_parser_loads_no_heavy_module() -> None:
    assert _loaded("from testbed.cli import build_parser\nbuild_parser()") == []


def test_help_of_every_subcommand_loads_no_heavy_module() -> None:
    code = (
        "import contextlib, io\n"
        "from testbed.cli import main\n"
        "from testbed.commands import COMMAND_MODULES\n"
        "for name in ['', *[m.rsplit('.', 1)[1] for m in COMMAND_MODULES]]:\n"
        "    with contextlib.redirect_stdout(io.StringIO()):\n"
        "        try:\n"
        "            main([name, '--help'] if name else ['--help'])\n"
        "        except SystemExit:\n"
        "            pass\n"
    )
    assert _loaded(code) == []


def test_codegen_integrators_match_the_numeric_backend() -> None:
    from fdi.numeric.pyback import INTEGRATORS
    from testbed.commands.codegen import INTEGRATORS as CLI_INTEGRATORS

    assert CLI_INTEGRATORS == INTEGRATORS


def test_analyze_help_documents_the_mso_method() -> None:
    out = subprocess.run(
        [sys.executable, "-m", "testbed.cli", "analyze", "--help"], capture_output=True, text=True
    )
    assert out.returncode == 0
    text = " ".join(out.stdout.split())
    assert "--mso-method" in text and "(default: decomposed," in text


def test_listing_the_scenarios_loads_no_numerical_stack() -> None:
    # `testbed scenarios` parses scenario files only (jsbsim's module is a 6 ms import)
    code = (
        "import contextlib, io\n"
        "from testbed.cli import main\n"
        "with contextlib.redirect_stdout(io.StringIO()):\n"
        "    main(['scenarios'])\n"
    )
    assert set(_loaded(code)) <= {"jsbsim"}
