"""Export a residual bank as standalone C for a flight computer.

The exported source is the same translation unit the C backend compiles (so the exported code
gives the backend's numbers), plus tables naming its inputs, parameters, residuals and states.
It needs only ``<math.h>`` and ``<string.h>``: no allocation, no I/O, no globals written.
The header documents the calling convention.

Names from the model (its name, inputs, parameters, residuals, states) appear only in comments
and in the name tables, escaped by :mod:`fdi.numeric.ctext`; none becomes a C symbol. The
global symbols are exactly :data:`API_SYMBOLS`.
"""

from __future__ import annotations

import os
from dataclasses import dataclass
from pathlib import Path

from .bank import ResidualBank
from .csource import CSource
from .ctext import c_comment, c_double, c_string, check_c_identifier
from .solvers import FLAG_DLS, FLAG_NONFINITE, FLAG_PREVIOUS, FLAG_STEP

#: The global symbols an exported bank defines (its documented API, see the header).
API_SYMBOLS = frozenset(
    {
        "bank_size",
        "bank_nstates",
        "bank_init",
        "bank_step",
        "bank_run",
        "rb_input_names",
        "rb_parameter_names",
        "rb_parameter_values",
        "rb_residual_names",
        "rb_state_names",
        "rb_initial_state",
    }
)


@dataclass(frozen=True)
class CExport:
    """Paths and sizes of an exported bank."""

    source: Path
    header: Path
    inputs: tuple[str, ...]
    parameters: tuple[str, ...]
    residuals: tuple[str, ...]
    states: tuple[str, ...]
    integrator: str

    def summary(self) -> str:
        """A few readable lines about what was written."""
        lines = len(self.source.read_text(encoding="utf-8").splitlines())
        return (
            f"{self.source} ({lines} lines) and {self.header}: {len(self.residuals)} residuals, "
            f"{len(self.inputs)} inputs, {len(self.parameters)} parameters, {len(self.states)} states, "
            f"integrator {self.integrator}"
        )


def write_files(directory: str | Path, files: dict[str, str]) -> list[Path]:
    """Write each ``{file name: text}`` into ``directory`` atomically (created if missing)."""
    d = Path(directory)
    d.mkdir(parents=True, exist_ok=True)
    paths = []
    for fname, text in files.items():
        path = d / fname
        tmp = d / f".{fname}.tmp{os.getpid()}"
        tmp.write_text(text, encoding="utf-8")
        os.replace(tmp, path)
        paths.append(path)
    return paths


def _table(ctype: str, name: str, size: str, values: list[str]) -> str:
    body = ",\n".join(f"  {v}" for v in values) if values else "  0"
    return f"const {ctype} {name}[{size}] = {{\n{body}\n}};"


def export_c(bank: ResidualBank, directory: str | Path, *, name: str = "residual_bank") -> CExport:
    """Write ``<name>.c`` and ``<name>.h`` for ``bank`` into ``directory``.

    Parameters
    ----------
    bank : ResidualBank
        Its integrator, parameter values and initial states are exported (parameters and
        initial states are data: the caller may pass others at run time).
    directory : path
        Created if missing.
    name : str
        Base name of the files and prefix of the header guard (a C identifier).

    Returns
    -------
    CExport

    Examples
    --------
    >>> import tempfile
    >>> from fdi.model import native_model_from_text
    >>> from fdi.resgen import residual_generator
    >>> m = native_model_from_text('''
    ... variables: {unknown: [x], measured: [y1, y2]}
    ... equations: [{id: e1, eq: "y1 = 2*x"}, {id: e2, eq: "y2 = x + 1"}]
    ... ''')
    >>> bank = ResidualBank(m, [residual_generator(m, ["e1", "e2"], "e2")], backend="python")
    >>> out = export_c(bank, tempfile.mkdtemp())
    >>> out.inputs, out.residuals
    (('y1', 'y2'), ('r_e2_2',))
    """
    check_c_identifier(name)
    program = bank.program
    source = CSource(program, bank.integrator).source()
    inputs = tuple(program.inputs)
    params = tuple(program.parameters)
    states = tuple(f"{g.name}.{s}" for g in program.generators for s in g.state_names)
    x0 = [float(x) for g in program.generators for x in g.initial]
    residuals = tuple(bank.names)
    guard = name.upper() + "_H"
    n_in, n_par, n_res, n_st = (
        max(1, len(inputs)),
        max(1, len(params)),
        max(1, len(residuals)),
        max(1, len(states)),
    )
    tables = [
        "",
        f"/* ---- tables (see {name}.h) ---- */",
        _table("char *const", "rb_input_names", "RB_NINPUTS", [c_string(s) for s in inputs]),
        _table("char *const", "rb_parameter_names", "RB_NPARAMETERS", [c_string(s) for s in params]),
        _table(
            "double",
            "rb_parameter_values",
            "RB_NPARAMETERS",
            [c_double({**bank.parameters, **bank.gains}[k]) for k in params],
        ),
        _table("char *const", "rb_residual_names", "RB_NRESIDUALS", [c_string(s) for s in residuals]),
        _table("char *const", "rb_state_names", "RB_NSTATES", [c_string(s) for s in states]),
        _table("double", "rb_initial_state", "RB_NSTATES", [c_double(v) for v in x0]),
        "",
    ]
    model_name, integrator = c_comment(bank.model.name), c_comment(bank.integrator)
    head = (
        f"/* {name}.c: generated by fdi-testbed from model '{model_name}' "
        f"({len(residuals)} residual generators, integrator {integrator}); do not edit */\n"
        f'#include "{name}.h"\n'
    )
    # the struct gets its tag; the header's opaque typedef names it
    body = source.replace("typedef struct {\n", "struct Bank {\n", 1).replace("\n} Bank;\n", "\n};\n", 1)
    c_text = head + body + "\n".join(tables)
    h_text = f"""/* {name}.h: residual bank generated by fdi-testbed from model '{model_name}'.

   Integrator: {integrator}. Needs only <math.h> and <string.h>; link with -lm.

   Streaming use, one sample at a time (as on board):

     Bank *b = (Bank *)malloc(bank_size());          (or a static buffer of that size)
     bank_init(b, rb_initial_state);                 (any initial state: index-1 generators
                                                      forget it; see the fdi-testbed README)
     for each sample at time t:
       fill u[RB_NINPUTS] in rb_input_names order (SI units, as in the model file);
       bank_step(b, t, u, rb_parameter_values, r, flags);
       r[RB_NRESIDUALS] are the residuals in rb_residual_names order.

   Times must increase strictly. Parameters are read at every call, so calibrated or
   perturbed values can be passed instead of rb_parameter_values.

   flags[i] bits: {FLAG_DLS} damped-least-squares fallback of an algebraic loop, {FLAG_PREVIOUS} loop
   solve failed (previous value kept), {FLAG_NONFINITE} residual not finite, {FLAG_STEP} implicit integration
   step did not converge (previous state kept). A flagged sample should not be trusted.

   Batch use: bank_run(b, n, t, U, p, R, F) with U row-major n x RB_NINPUTS and R, F
   RB_NRESIDUALS x n (residual-major). It gives exactly the numbers of bank_step.

   The functions are named bank_* and the tables rb_*: link one exported bank per program
   (export several generators as one bank instead). */
#ifndef {guard}
#define {guard}

#define RB_NINPUTS {n_in}
#define RB_NPARAMETERS {n_par}
#define RB_NRESIDUALS {n_res}
#define RB_NSTATES {n_st}

typedef struct Bank Bank;

int bank_size(void);
int bank_nstates(void);
void bank_init(Bank *s, const double *x0);
void bank_step(Bank *s, double t, const double *u, const double *p, double *r, unsigned char *flags);
void bank_run(Bank *s, int n, const double *t, const double *U, const double *p, double *R, unsigned char *F);

extern const char *const rb_input_names[RB_NINPUTS];
extern const char *const rb_parameter_names[RB_NPARAMETERS];
extern const double rb_parameter_values[RB_NPARAMETERS];
extern const char *const rb_residual_names[RB_NRESIDUALS];
extern const char *const rb_state_names[RB_NSTATES];
extern const double rb_initial_state[RB_NSTATES];

#endif
"""
    paths = write_files(directory, {f"{name}.c": c_text, f"{name}.h": h_text})
    return CExport(paths[0], paths[1], inputs, params, residuals, states, bank.integrator)
