"""Configuration: every input file parsed once, at the boundary, into frozen dataclasses.

* :mod:`testbed.config.loader`: YAML node -> dataclass through pydantic, errors located as
  ``file:line: key.path: message`` with did-you-mean hints; JSON Schemas of the same classes;
* :mod:`testbed.config.binding`: a model's binding file (:class:`ModelBinding`).
"""

from .binding import ModelBinding, binding_file, load_binding, parse_binding
from .loader import build, json_schema

__all__ = ["ModelBinding", "binding_file", "build", "json_schema", "load_binding", "parse_binding"]
