"""The native model format (YAML): what users write.

.. code-block:: yaml

    name: dc_motor
    description: Separately excited DC motor with a speed sensor.
    parameters:
      file: motor_params.yaml        # optional, relative to this file; nested groups are flattened
      # resource: testbed.data.aircraft/skywalker2013/parameters.yaml   (a packaged file instead)
      values: {R: 1.0, L: 0.01}      # optional inline values, override the file
    variables:
      unknown:
        - I
        - {name: w, unit: rad/s, range: [0, 500]}
      measured: [y_w]
      input: [V]
      parameter: [R, L, K, J, b]
    derivatives:                     # derivative: variable; d_<variable> equations are generated
      dI: I
      dw: w
    equations:
      - id: e1
        eq: "V = R*I + L*dI + K*w"
        group: electrical
        fault: true                  # fault named after the equation: 'e1'
        solvable: [dI, I]            # optional var_s; default derived with sympy and reported
      - {id: e2, eq: "J*dw = K*I - b*w", group: mechanical}
      - {id: s1, eq: "y_w = w", group: sensors, fault: true}
    sensor_candidates:               # optional: unknowns that could be measured, and the price
      I: {cost: 2, note: "shunt on the armature"}
      dw: 5                          # a bare number is the cost
      w: {}                          # cost 1

Equations are parsed with :mod:`fdi.model.expressions` (a whitelist, never ``eval``).

Names are checked when the file is read (each breach a :class:`~fdi.errors.ModelError` naming
the key and line):

* the model ``name`` and equation ids: portable names, characters from ``A-Z a-z 0-9 _ . -``
  not starting with ``.`` or ``-``, at most 100 (model) or 64 (ids) characters: they name
  cache files, faults and residuals in tables and generated code (free text belongs in
  ``description``);
* variable and derivative names: Python identifiers in NFKC normal form (the form the
  equation parser sees), at most 64 characters, not reserved (``sin``, ``pi``...) and not
  starting with ``_``.

A model holds at most :data:`MAX_EQUATIONS` equations (loading costs a few milliseconds of
sympy work per equation; a progress bar shows on a terminal when it takes over a second).
The YAML itself is bounded by :mod:`fdi.yamlio` (size, depth, nodes).

``sensor_candidates`` marks where :func:`fdi.placement.sensor_placement` may add sensors; the
same section, alone in a file, is a candidates file (:func:`load_sensor_candidates`). A
candidate must be a declared unknown or derivative (not a known signal or parameter), its
cost a number >= 0; the allowed keys of an entry are ``cost`` and ``note``.
"""

from __future__ import annotations

import re
import unicodedata
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any

from fdi.progress import progress_bar

from ..errors import ExpressionError, ModelError, did_you_mean
from ..yamlio import YamlDoc, check_mapping, expect_number, load_yaml, parse_yaml
from .expressions import RESERVED, ParsedEquation, parse_equation
from .solve import Isolation, isolate
from .structural import Equation, StructuralModel
from .symbolic import Role, SymbolicData, Variable

if TYPE_CHECKING:  # pragma: no cover
    from .sensors import SensorCandidate

TOP_KEYS = (
    "name",
    "description",
    "parameters",
    "variables",
    "derivatives",
    "equations",
    "notes",
    "dependent_sets",
    "sensor_candidates",
)
EQ_KEYS = ("id", "eq", "group", "fault", "solvable", "description", "note")
VAR_SECTIONS = {
    "unknown": Role.UNKNOWN,
    "measured": Role.MEASURED,
    "input": Role.INPUT,
    "parameter": Role.PARAMETER,
}
VAR_KEYS = ("name", "unit", "range", "description")
CANDIDATE_KEYS = ("cost", "note")
CANDIDATES_FILE_KEYS = ("sensor_candidates", "name", "description")

#: Largest model a file may hold (equations as written, before differentiation equations).
MAX_EQUATIONS = 10_000
MAX_NAME = 64
MAX_MODEL_NAME = 100
_EQUATION_ID = re.compile(r"[A-Za-z0-9_][A-Za-z0-9_.\-]{0,63}")
_MODEL_NAME = re.compile(r"[A-Za-z0-9_][A-Za-z0-9_.\-]{0,99}")


def _name_problem(name: Any) -> str | None:
    """Why ``name`` cannot name a variable or derivative, or None."""
    if not isinstance(name, str) or not name.isidentifier():
        return "not an identifier"
    if len(name) > MAX_NAME:
        return f"longer than {MAX_NAME} characters"
    if unicodedata.normalize("NFKC", name) != name:
        return f"not in NFKC normal form (equations would read it as '{unicodedata.normalize('NFKC', name)}')"
    if name in RESERVED:
        return "reserved (a function or constant of the equations)"
    if name.startswith("_"):
        return "starts with '_'"
    return None


def _short(value: Any) -> str:
    text = repr(value)
    return text if len(text) <= 60 else text[:57] + "..."


def differentiation_equation_name(variable: str) -> str:
    """Name of the generated differentiation equation of ``variable``: ``d_<variable>``."""
    return f"d_{variable}"


def flatten_parameters(doc: YamlDoc, data: Any, path: tuple = ()) -> dict[str, float]:
    """Flatten a (possibly grouped) parameter mapping to ``{name: value}``."""
    if not isinstance(data, dict):
        raise doc.fail(ModelError, path, "a parameter file must be a mapping of names (or groups) to numbers")
    out: dict[str, float] = {}
    for key, value in data.items():
        sub = (*path, key)
        if isinstance(value, dict):
            for k, v in flatten_parameters(doc, value, sub).items():
                if k in out:
                    raise doc.fail(ModelError, sub, f"parameter '{k}' is defined twice")
                out[k] = v
        else:
            if key in out:
                raise doc.fail(ModelError, sub, f"parameter '{key}' is defined twice")
            out[str(key)] = expect_number(doc, value, sub, error=ModelError)
    return out


def load_parameter_file(path: str | Path) -> dict[str, float]:
    """Read a parameter YAML file into a flat ``{name: value}`` mapping."""
    doc = load_yaml(path, error=ModelError)
    return flatten_parameters(doc, doc.data or {})


def _variables(doc: YamlDoc, spec: Any) -> dict[str, Variable]:
    spec = check_mapping(doc, spec, ("variables",), allowed=VAR_SECTIONS, error=ModelError)
    out: dict[str, Variable] = {}
    for section, role in VAR_SECTIONS.items():
        items = spec.get(section) or []
        path = ("variables", section)
        if not isinstance(items, list):
            raise doc.fail(ModelError, path, "expected a list of names or {name, unit, range} mappings")
        for k, item in enumerate(items):
            ipath = (*path, k)
            if isinstance(item, str):
                name, unit, rng, desc = item, "", (-float("inf"), float("inf")), ""
            else:
                item = check_mapping(doc, item, ipath, allowed=VAR_KEYS, required=("name",), error=ModelError)
                name = item["name"]
                unit = str(item.get("unit", ""))
                desc = str(item.get("description", ""))
                rng = (-float("inf"), float("inf"))
                if "range" in item:
                    r = item["range"]
                    if not (isinstance(r, list) and len(r) == 2):
                        raise doc.fail(ModelError, (*ipath, "range"), "range must be [low, high]")
                    lo = expect_number(doc, r[0], (*ipath, "range"), error=ModelError)
                    hi = expect_number(doc, r[1], (*ipath, "range"), error=ModelError)
                    if lo > hi:
                        raise doc.fail(ModelError, (*ipath, "range"), f"empty range [{lo}, {hi}]")
                    rng = (lo, hi)
            problem = _name_problem(name)
            if problem:
                raise doc.fail(ModelError, ipath, f"invalid variable name {_short(name)}: {problem}")
            if name in out:
                raise doc.fail(ModelError, ipath, f"variable '{name}' is declared twice")
            out[name] = Variable(name=name, role=role, unit=unit, range=rng, description=desc)
    return out


def _derivatives(doc: YamlDoc, spec: Any, variables: dict[str, Variable]) -> dict[str, str]:
    if spec is None:
        return {}
    if not isinstance(spec, dict):
        raise doc.fail(ModelError, ("derivatives",), "expected a mapping 'derivative: variable'")
    links: dict[str, str] = {}
    for dx, x in spec.items():
        path = ("derivatives", dx)
        problem = _name_problem(dx)
        if problem:
            raise doc.fail(ModelError, path, f"invalid derivative name {_short(dx)}: {problem}")
        if not isinstance(x, str) or x not in variables:
            hint = did_you_mean(str(x), [n for n, v in variables.items() if v.role is Role.UNKNOWN])
            raise doc.fail(ModelError, path, f"derivative '{dx}' of undeclared variable {x!r}{hint}")
        if variables[x].role is not Role.UNKNOWN:
            raise doc.fail(
                ModelError, path, f"'{x}' is {variables[x].role.value}; only unknowns can be differentiated"
            )
        if dx in variables:
            raise doc.fail(ModelError, path, f"'{dx}' is already declared as a variable")
        if x in links.values():
            raise doc.fail(ModelError, path, f"'{x}' has two derivatives")
        links[dx] = x
        base = variables[x]
        variables[dx] = Variable(
            name=dx, role=Role.DERIVATIVE, unit=f"{base.unit}/s" if base.unit else "", derivative_of=x
        )
    return links


def _parameters(doc: YamlDoc, spec: Any, base_dir: Path) -> dict[str, float]:
    spec = check_mapping(
        doc, spec, ("parameters",), allowed=("file", "files", "resource", "values"), error=ModelError
    )
    values: dict[str, float] = {}
    if "resource" in spec:  # a file shipped inside an installed package (fdi.resources)
        from fdi.resources import resource_path

        ref = spec["resource"]
        if not isinstance(ref, str):
            raise doc.fail(ModelError, ("parameters", "resource"), "expected 'package/relative/path'")
        try:
            values.update(load_parameter_file(resource_path(ref)))
        except ModelError as exc:
            raise doc.fail(ModelError, ("parameters", "resource"), str(exc)) from None
    files = spec.get("files") or ([spec["file"]] if "file" in spec else [])
    for _k, f in enumerate(files):
        if not isinstance(f, str):
            raise doc.fail(ModelError, ("parameters", "file"), "expected a file path")
        p = (base_dir / f).resolve()
        if not p.exists():
            raise doc.fail(
                ModelError,
                ("parameters", "files" if "files" in spec else "file"),
                f"parameter file not found: {p}",
            )
        values.update(load_parameter_file(p))
    inline = spec.get("values") or {}
    if inline:
        values.update(flatten_parameters(doc, inline, ("parameters", "values")))
    return values


def _solvable(
    doc: YamlDoc, path: tuple, spec: Any, eq_id: str, unknowns: list[str]
) -> tuple[str, ...] | None:
    if spec is None:
        return None
    if not isinstance(spec, list) or not all(isinstance(v, str) for v in spec):
        raise doc.fail(ModelError, path, "solvable must be a list of variable names")
    for v in spec:
        if v not in unknowns:
            raise doc.fail(
                ModelError,
                path,
                f"'{v}' is not an unknown of equation {eq_id} (its unknowns: {', '.join(unknowns)})"
                f"{did_you_mean(v, unknowns)}",
            )
    return tuple(spec)


def _dependent_sets(doc: YamlDoc, spec: Any, ids: set[str]) -> tuple[tuple[str, ...], ...]:
    """Sets of equations that are algebraically dependent (one follows from the others).

    An MSO containing a whole set has a residual that is identically zero, so residual
    generator searches exclude them.
    """
    if spec is None:
        return ()
    if not isinstance(spec, list):
        raise doc.fail(ModelError, ("dependent_sets",), "expected a list of lists of equation ids")
    out = []
    for k, group in enumerate(spec):
        path = ("dependent_sets", k)
        if not isinstance(group, list) or len(group) < 2 or not all(isinstance(e, str) for e in group):
            raise doc.fail(ModelError, path, "each dependent set is a list of at least two equation ids")
        for e in group:
            if e not in ids:
                raise doc.fail(ModelError, path, f"unknown equation '{e}'{did_you_mean(e, ids)}")
        out.append(tuple(group))
    return tuple(out)


def _model_name(doc: YamlDoc, data: dict) -> str:
    name = data.get("name")
    if name is None:
        return Path(doc.source).stem
    if not isinstance(name, str) or not _MODEL_NAME.fullmatch(name):
        raise doc.fail(
            ModelError,
            ("name",),
            f"model name {_short(name)} is not allowed: 1 to {MAX_MODEL_NAME} characters from "
            "A-Z a-z 0-9 _ . - (not starting with . or -); free text goes in 'description'",
        )
    return name


def _progress(progress: bool | None, total: int, desc: str) -> Any:
    """A bar on stderr while loading (None: only on a terminal, once a second has passed)."""
    return progress_bar(
        total=total,
        desc=desc[:60],
        unit=" eq",
        delay=1.0 if progress is None else 0.0,
        leave=False,
        disable=None if progress is None else not progress,
    )


def model_from_yaml(
    doc: YamlDoc, *, base_dir: Path | None = None, progress: bool | None = None
) -> StructuralModel:
    """Build a model from a parsed native YAML document (see the module docstring).

    ``progress``: show a progress bar (None: only when stderr is a terminal).
    """
    base_dir = base_dir or Path(doc.source).resolve().parent
    data = check_mapping(
        doc, doc.data, (), allowed=TOP_KEYS, required=("equations", "variables"), error=ModelError
    )
    name = _model_name(doc, data)
    eqs_spec = data["equations"]
    if not isinstance(eqs_spec, list) or not eqs_spec:
        raise doc.fail(ModelError, ("equations",), "expected a non-empty list of equations")
    if len(eqs_spec) > MAX_EQUATIONS:
        raise doc.fail(
            ModelError,
            ("equations",),
            f"{len(eqs_spec):,} equations; a model file holds at most {MAX_EQUATIONS:,}",
        )
    variables = _variables(doc, data["variables"])
    links = _derivatives(doc, data.get("derivatives"), variables)
    params = _parameters(doc, data.get("parameters"), base_dir)
    declared_params = [n for n, v in variables.items() if v.role is Role.PARAMETER]
    missing = [p for p in declared_params if p not in params]
    if missing:
        raise doc.fail(ModelError, ("variables", "parameter"), f"no value given for parameter(s) {missing}")
    param_values = {p: params[p] for p in declared_params}

    parsed: dict[str, ParsedEquation] = {}
    equations: list[Equation] = []
    declared: dict[str, tuple[str, ...]] = {}
    solvability: dict[str, dict[str, Isolation]] = {}
    pending: list[tuple[int, dict, ParsedEquation, list[str]]] = []
    domain = {n: v.range for n, v in variables.items()}
    domain.update({p: (val, val) for p, val in param_values.items()})
    order = {n: i for i, n in enumerate(variables)}
    with _progress(progress, len(eqs_spec), f"parsing {name}") as bar:
        for k, spec in enumerate(eqs_spec):
            path = ("equations", k)
            spec = check_mapping(doc, spec, path, allowed=EQ_KEYS, required=("id", "eq"), error=ModelError)
            eq_id = spec["id"]
            if not isinstance(eq_id, str) or not _EQUATION_ID.fullmatch(eq_id):
                raise doc.fail(
                    ModelError,
                    (*path, "id"),
                    f"equation id {_short(eq_id)} is not allowed: ids are 1 to 64 characters from "
                    "A-Z a-z 0-9 _ . - (not starting with . or -)",
                )
            if eq_id in parsed:
                raise doc.fail(ModelError, (*path, "id"), f"duplicate equation id '{eq_id}'")
            source = f"{doc.where((*path, 'eq'))} (equation {eq_id})"
            try:
                pe = parse_equation(spec["eq"], source=source)
            except ExpressionError as exc:
                raise ExpressionError(str(exc)) from None
            undeclared = sorted(n for n in pe.names if n not in variables)
            if undeclared:
                raise doc.fail(
                    ModelError,
                    (*path, "eq"),
                    f"equation {eq_id} uses undeclared variable '{undeclared[0]}'{did_you_mean(undeclared[0], variables)}",
                )
            parsed[eq_id] = pe
            fault = spec.get("fault", False)
            if not isinstance(fault, bool):
                raise doc.fail(ModelError, (*path, "fault"), "fault must be true or false")
            ordered = sorted(pe.names, key=order.__getitem__)
            unknowns = [n for n in ordered if not variables[n].role.known]
            knowns = [n for n in ordered if variables[n].role in (Role.MEASURED, Role.INPUT)]
            if not unknowns:
                raise doc.fail(ModelError, (*path, "eq"), f"equation {eq_id} has no unknown variable")
            solv = _solvable(doc, (*path, "solvable"), spec.get("solvable"), eq_id, unknowns)
            if solv is not None:
                declared[eq_id] = solv
            pending.append((k, spec, pe, unknowns))
            bar.update()
            equations.append(
                Equation(
                    name=eq_id,
                    unknowns=tuple(unknowns),
                    knowns=tuple(knowns),
                    faults=(eq_id,) if fault else (),
                    solvable=solv,
                    group=str(spec.get("group", "")),
                )
            )
        bar.reset(total=len(pending))
        bar.set_description(f"solvability of {name}")
        for i, (_, _spec, pe, unknowns) in enumerate(pending):
            eq = equations[i]
            bar.update()
            if eq.name in declared:
                continue
            results = {v: isolate(pe.residual, v, domain) for v in unknowns}
            solvability[eq.name] = results
            equations[i] = Equation(
                name=eq.name,
                unknowns=eq.unknowns,
                knowns=eq.knowns,
                faults=eq.faults,
                solvable=tuple(v for v in unknowns if results[v].solvable),
                group=eq.group,
            )
    used = {n for pe in parsed.values() for n in pe.names}
    for dx, x in links.items():
        if dx not in used:
            raise doc.fail(
                ModelError, ("derivatives", dx), f"derivative '{dx}' is declared but used by no equation"
            )
        dname = differentiation_equation_name(x)
        if dname in parsed:
            raise doc.fail(
                ModelError,
                ("derivatives", dx),
                f"generated equation name '{dname}' clashes with an equation id",
            )
        equations.append(
            Equation(name=dname, unknowns=(x, dx), derivative_of=(x, dx), group="differentiation")
        )
    dependent = _dependent_sets(doc, data.get("dependent_sets"), set(parsed))
    if "sensor_candidates" in data:
        kinds = {n: _role_phrase(v.role) for n, v in variables.items()}
        sensor_candidates_from_yaml(
            doc, data["sensor_candidates"], [n for n, v in variables.items() if not v.role.known], kinds
        )
    symbolic = SymbolicData(
        variables=variables,
        equations=parsed,
        parameters=param_values,
        solvability=solvability,
        declared_solvable=declared,
        source=doc.source,
        dependent_sets=dependent,
    )
    try:
        return StructuralModel(tuple(equations), name=name, symbolic=symbolic)
    except ModelError as exc:
        raise ModelError(f"{doc.source}: {exc}") from None


def load_native_model(path: str | Path, *, progress: bool | None = None) -> StructuralModel:
    """Load a native YAML model file (``progress``: see :func:`model_from_yaml`).

    Raises
    ------
    ModelError
        With file, key path and line, for any problem in the file.
    """
    doc = load_yaml(path, error=ModelError)
    return model_from_yaml(doc, base_dir=Path(path).resolve().parent, progress=progress)


def native_model_from_text(
    text: str, *, source: str = "<text>", base_dir: str | Path = "."
) -> StructuralModel:
    """Load a native model from YAML text (tests, notebooks)."""
    return model_from_yaml(parse_yaml(text, source, error=ModelError), base_dir=Path(base_dir))


def _role_phrase(role: Role) -> str:
    return f"{'an' if role.value[0] in 'aeiou' else 'a'} {role.value} variable"


def sensor_candidates_from_yaml(
    doc: YamlDoc,
    spec: Any,
    unknowns: Sequence[str],
    kinds: Mapping[str, str] | None = None,
    *,
    path: tuple = ("sensor_candidates",),
) -> tuple[SensorCandidate, ...]:
    """Read a ``sensor_candidates`` mapping (``variable: cost`` or ``variable: {cost, note}``).

    Parameters
    ----------
    doc : YamlDoc
        The parsed file, for ``file:line: key`` messages.
    spec : Any
        The section's value.
    unknowns : sequence of str
        The model's unknowns (derivatives included): the only allowed candidates.
    kinds : mapping of str to str, optional
        Role of other declared names ("measured", "parameter", ...), for the message.

    Raises
    ------
    ModelError
        For a non-mapping section, a name that is not an unknown (with a near-miss
        suggestion), an unknown entry key, or a cost that is not a number >= 0.
    """
    from .sensors import SensorCandidate

    if spec is None:
        return ()
    if not isinstance(spec, dict):
        raise doc.fail(ModelError, path, "expected a mapping 'variable: cost' or 'variable: {cost, note}'")
    known = set(unknowns)
    out = []
    for name, entry in spec.items():
        ipath = (*path, name)
        if not isinstance(name, str) or name not in known:
            role = (kinds or {}).get(str(name))
            what = f"is {role}, not an unknown" if role else "is not an unknown of the model"
            raise doc.fail(
                ModelError, ipath, f"sensor candidate '{name}' {what}{did_you_mean(str(name), unknowns)}"
            )
        note = ""
        if isinstance(entry, dict):
            entry = check_mapping(doc, entry, ipath, allowed=CANDIDATE_KEYS, error=ModelError)
            cost = entry.get("cost", 1.0)
            note = entry.get("note", "")
            if not isinstance(note, str):
                raise doc.fail(ModelError, (*ipath, "note"), f"note must be text, got {note!r}")
            cpath = (*ipath, "cost")
        else:
            cost, cpath = (1.0 if entry is None else entry), ipath
        value = expect_number(doc, cost, cpath, error=ModelError)
        if not 0.0 <= value < float("inf"):
            raise doc.fail(ModelError, cpath, f"sensor cost must be a finite number >= 0, got {value:g}")
        out.append(SensorCandidate(name, value, note))
    return tuple(out)


def load_sensor_candidates(path: str | Path, model: StructuralModel) -> tuple[SensorCandidate, ...]:
    """The ``sensor_candidates`` of a native model file or of a candidates file, for ``model``.

    A candidates file holds only ``sensor_candidates`` (and optionally ``name`` and
    ``description``); a model file may hold the section among its other keys. Returns an
    empty tuple when the section is absent.

    Raises
    ------
    ModelError
        With file, line and key, for any problem (see :func:`sensor_candidates_from_yaml`).
    """
    doc = load_yaml(path, error=ModelError)
    data = doc.data
    if not isinstance(data, dict):
        raise doc.fail(ModelError, (), "expected a mapping with a 'sensor_candidates' section")
    if "equations" not in data:
        check_mapping(
            doc, data, (), allowed=CANDIDATES_FILE_KEYS, required=("sensor_candidates",), error=ModelError
        )
    kinds = {v: "a known signal" for v in model.knowns}
    if model.symbolic is not None:
        kinds.update({n: _role_phrase(v.role) for n, v in model.symbolic.variables.items()})
    return sensor_candidates_from_yaml(doc, data.get("sensor_candidates"), model.unknowns, kinds)


def write_native_model(model: StructuralModel, path: str | Path, *, description: str = "") -> None:
    """Write a model that has symbolic data back to the native YAML format.

    Parameter values are written inline; every equation gets its explicit ``solvable`` list,
    so the written file reproduces the model's var_s exactly.
    """
    import yaml

    sym = model.symbolic
    if sym is None:
        raise ModelError(
            "only models with symbolic equations can be written as native YAML; use neutral JSON"
        )
    sections: dict[str, list[Any]] = {s: [] for s in VAR_SECTIONS}
    role_section = {r: s for s, r in VAR_SECTIONS.items()}
    for v in sym.variables.values():
        if v.role is Role.DERIVATIVE:
            continue
        entry: Any = v.name
        if v.unit or v.range != (-float("inf"), float("inf")) or v.description:
            entry = {"name": v.name}
            if v.unit:
                entry["unit"] = v.unit
            if v.range != (-float("inf"), float("inf")):
                entry["range"] = [float(v.range[0]), float(v.range[1])]
            if v.description:
                entry["description"] = v.description
        sections[role_section[v.role]].append(entry)
    derivs = {v.name: v.derivative_of for v in sym.variables.values() if v.role is Role.DERIVATIVE}
    equations = []
    for e in model.equations:
        if e.derivative_of:
            continue
        entry = {"id": e.name, "eq": sym.equations[e.name].text}
        if e.group:
            entry["group"] = e.group
        if e.faults:
            entry["fault"] = True
        entry["solvable"] = list(e.solvable or ())
        equations.append(entry)
    doc: dict[str, Any] = {
        "name": model.name,
        **({"description": description} if description else {}),
        "parameters": {"values": {k: float(v) for k, v in sym.parameters.items()}},
        "variables": {k: v for k, v in sections.items() if v},
        "derivatives": derivs,
        "equations": equations,
    }
    if sym.dependent_sets:
        doc["dependent_sets"] = [list(g) for g in sym.dependent_sets if all(e in sym.equations for e in g)]
    Path(path).write_text(
        yaml.safe_dump(doc, sort_keys=False, default_flow_style=None, width=120), encoding="utf-8"
    )
