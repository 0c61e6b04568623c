"""The JSBSim aircraft, shipped as the package data ``testbed.data.aircraft``.

This file only anchors the folder for :mod:`importlib.resources` (see ``pyproject.toml``,
``[tool.setuptools.package-dir]``); the folder holds data, no code.
"""
