"""The shipped scenarios and campaigns, package data ``testbed.data.scenarios``.

This file only anchors the folder for :mod:`importlib.resources` (see ``pyproject.toml``,
``[tool.setuptools.package-dir]``); the folder holds data, no code.
"""
