"""Where a table came from: the commit, the root seeds and the machine that produced it.

``testbed report`` and ``testbed compare`` end their tables with :func:`stamp_line`, so a
table pasted into ``docs/experiments/`` can be told current or stale::

    Produced by fdi-testbed 0.1.0 at commit 1a2b3c4 (root seed 20240617) on x86_64, 2 cores, Python 3.11.7.
"""

from __future__ import annotations

import os
import platform
import subprocess
from collections.abc import Iterable
from functools import lru_cache
from typing import Any


@lru_cache(maxsize=1)
def commit() -> str:
    """The git commit of the running code (``+dirty`` with uncommitted changes), or
    ``unknown`` for an install outside a checkout."""
    from fdi.resources import package_dir

    here = str(package_dir("testbed"))
    try:
        head = subprocess.run(
            ["git", "-C", here, "rev-parse", "--short=10", "HEAD"], capture_output=True, text=True, timeout=10
        )
        if head.returncode != 0:
            return "unknown"
        dirty = subprocess.run(
            ["git", "-C", here, "status", "--porcelain", "--untracked-files=no"],
            capture_output=True,
            text=True,
            timeout=10,
        )
    except (OSError, subprocess.SubprocessError):
        return "unknown"
    return head.stdout.strip() + ("+dirty" if dirty.stdout.strip() else "")


def machine() -> str:
    """Architecture, cores and Python version (no host name)."""
    return f"{platform.machine()}, {os.cpu_count()} cores, Python {platform.python_version()}"


def stamp(root_seeds: Iterable[int] = ()) -> dict[str, Any]:
    """The stamp as data (``--json`` outputs)."""
    from testbed import __version__

    return {"version": __version__, "commit": commit(), "root_seeds": list(root_seeds), "machine": machine()}


def stamp_line(root_seeds: Iterable[int] = ()) -> str:
    """One Markdown line naming the version, commit, root seeds and machine."""
    s = stamp(root_seeds)
    seeds = s["root_seeds"]
    seed_text = f" (root seed{'s' if len(seeds) > 1 else ''} {', '.join(map(str, seeds))})" if seeds else ""
    return f"Produced by fdi-testbed {s['version']} at commit `{s['commit']}`{seed_text} on {s['machine']}."
