"""Generate the C translation unit of a residual bank (used by the C backend and the export).

The code mirrors :mod:`fdi.numeric.pyback` step for step: the same plans, integrators, causal
input midpoints, Newton with the analytic Jacobian, damped least squares and previous-value
fallbacks with flags. It is ISO C99 and needs only ``<math.h>`` and ``<string.h>``.
"""

from __future__ import annotations

from collections.abc import Mapping

import sympy as sp
from sympy.printing.c import C99CodePrinter

from ..errors import SolverError
from .ctext import c_double, check_c_expression
from .ir import Assign, LoopSolve, ScalarSolve, Step, step_outputs
from .program import BankProgram
from .pyback import IMPLICIT_FD, IMPLICIT_MAX_ITER, IMPLICIT_THETA, IMPLICIT_TOL, Integrator


class _Printer(C99CodePrinter):
    def _print_Pow(self, expr: sp.Pow) -> str:
        base, ex = expr.args
        if ex.is_Integer and 1 <= abs(int(ex)) <= 4:
            prod = "*".join([f"({self._print(base)})"] * abs(int(ex)))
            return prod if int(ex) > 0 else f"(1.0/({prod}))"
        if ex == sp.Rational(1, 2):
            return f"sqrt({self._print(base)})"
        if ex == -sp.Rational(1, 2):
            return f"(1.0/sqrt({self._print(base)}))"
        return super()._print_Pow(expr)

    def _print_Pi(self, expr: sp.Expr) -> str:  # M_PI is not ISO C
        return "3.14159265358979323846"

    def _print_Exp1(self, expr: sp.Expr) -> str:
        return "2.71828182845904523536"

    def _print_FiniteOrZero(self, expr: sp.Expr) -> str:
        a = self._print(expr.args[0])
        return f"((fabs({a}) < HUGE_VAL) ? ({a}) : 0.0)"

    def _print_sign(self, expr: sp.Expr) -> str:
        a = self._print(expr.args[0])
        return f"((double)(({a}) > 0) - (double)(({a}) < 0))"


_PRINTER = _Printer()


def _print(expr: sp.Expr) -> str:
    try:
        return check_c_expression(_PRINTER.doprint(expr))
    except NotImplementedError as exc:  # sympy's PrintMethodNotImplementedError
        raise SolverError(f"no C code for {expr}: {str(exc).splitlines()[0]}") from None


def _c(expr: sp.Expr, names: Mapping[str, str]) -> tuple[list[str], str]:
    """CSE'd C code for ``expr`` with symbols mapped to array slots.

    Model names never reach the C text: every symbol becomes its slot (``u[k]``, ``p[k]``,
    ``v[k]``, ``x[k]``) and the printed code is checked (:func:`~.ctext.check_c_expression`).
    """
    missing = sorted(str(s) for s in expr.free_symbols if str(s) not in names)
    if missing:
        raise SolverError(f"expression {expr} uses {missing}, which have no slot in the bank")
    sub = {s: sp.Symbol(names[str(s)]) for s in expr.free_symbols}
    reps, (red,) = sp.cse([expr.xreplace(sub)], symbols=sp.numbered_symbols("t_"))
    lines = [f"double {_print(k)} = {_print(v)};" for k, v in reps]
    return lines, _print(red)


_SOLVE_SYS = r"""static unsigned char solve_sys(int n, sysfn F, sysfn J, const double *u, const double *p, const double *v, double *x0) {
  double x[32], f[32], jac[1024], b[32];
  if (n > 32) return 3;
  memcpy(x, x0, n * sizeof(double));
  int ok = 0;
  for (int it = 0; it < 30; it++) {
    F(x, u, p, v, f);
    if (!allfinite(n, f)) break;
    J(x, u, p, v, jac);
    if (!allfinite(n * n, jac)) break;
    for (int i = 0; i < n; i++) b[i] = -f[i];
    if (gauss(n, jac, b)) break;
    int small = 1;
    for (int i = 0; i < n; i++) { x[i] += b[i]; if (!(fabs(b[i]) <= 1e-11 * (1.0 + fabs(x[i])))) small = 0; }
    if (small) { F(x, u, p, v, f); ok = allfinite(n, f); break; }
  }
  if (ok) { memcpy(x0, x, n * sizeof(double)); return 0; }
  /* damped least squares (Levenberg-Marquardt) from the previous value */
  memcpy(x, x0, n * sizeof(double));
  double lam = 1e-3, cost = 0.0, xn[32], fn[32], a[1024];
  F(x, u, p, v, f);
  if (!allfinite(n, f)) return 3;
  for (int i = 0; i < n; i++) cost += f[i] * f[i];
  for (int it = 0; it < 200; it++) {
    J(x, u, p, v, jac);
    if (!allfinite(n * n, jac)) return 3;
    for (int i = 0; i < n; i++) {
      double g = 0.0;
      for (int k = 0; k < n; k++) g += jac[k * n + i] * f[k];
      b[i] = -g;
      for (int j = 0; j < n; j++) {
        double s2 = 0.0;
        for (int k = 0; k < n; k++) s2 += jac[k * n + i] * jac[k * n + j];
        a[i * n + j] = s2 + (i == j ? lam : 0.0);
      }
    }
    if (gauss(n, a, b) == 1) { lam *= 10.0; continue; }
    for (int i = 0; i < n; i++) xn[i] = x[i] + b[i];
    F(xn, u, p, v, fn);
    double cn = 0.0;
    if (allfinite(n, fn)) for (int i = 0; i < n; i++) cn += fn[i] * fn[i]; else cn = INFINITY;
    if (cn < cost) {
      int small = 1;
      for (int i = 0; i < n; i++) { if (!(fabs(b[i]) <= 1e-11 * (1.0 + fabs(xn[i])))) small = 0; x[i] = xn[i]; f[i] = fn[i]; }
      cost = cn; lam = lam / 3.0 > 1e-12 ? lam / 3.0 : 1e-12;
      if (small || cost < 1e-24) break;
    } else { lam *= 4.0; if (lam > 1e12) break; }
  }
  double xx = 0.0;
  for (int i = 0; i < n; i++) xx += x[i] * x[i];
  if (cost < 1e-16 * (1.0 + xx)) { memcpy(x0, x, n * sizeof(double)); return 1; }
  return 3;
}
"""
"""Newton, then damped least squares, for algebraic loops (emitted only when a bank has one)."""


class CSource:
    """The C translation unit of a bank program (:meth:`source`)."""

    def __init__(self, program: BankProgram, integrator: Integrator, *, masked: bool = False) -> None:
        self.p = program
        self.integrator = integrator
        #: also emit ``bank_run_masked`` (the testbed's backend; not in the exported API)
        self.masked = masked
        self.inputs = {n: k for k, n in enumerate(program.inputs)}
        self.params = {n: k for k, n in enumerate(program.parameters)}
        slots: dict[str, int] = {}
        for st in program.free:
            for v in step_outputs(st):
                slots.setdefault(v, len(slots))
        for g in program.generators:
            for v in (*g.states, *g.derivatives):
                slots.setdefault(v, len(slots))
            for st in (*g.rhs, *g.post):
                for v in step_outputs(st):
                    slots.setdefault(v, len(slots))
        self.slots = slots
        self.nv = max(1, len(slots))
        self.loops: list[tuple[str, Step]] = []
        self.guess_slots: dict[int, int] = {}
        self.ng = 0

    def names(self) -> dict[str, str]:
        out = {n: f"u[{k}]" for n, k in self.inputs.items()}
        out.update({n: f"p[{k}]" for n, k in self.params.items()})
        out.update({n: f"v[{k}]" for n, k in self.slots.items()})
        return out

    def _loop_fn(self, step: Step, idx: int) -> list[str]:
        names = self.names()
        if isinstance(step, LoopSolve):
            unknowns, f, j = step.vars, list(step.f), [list(r) for r in step.jac]
        else:
            assert isinstance(step, ScalarSolve)
            unknowns, f, j = (step.var,), [step.f], [[step.df]]
        for k, u in enumerate(unknowns):
            names[u] = f"x[{k}]"
        n = len(unknowns)
        out = [
            f"static void loopF{idx}(const double *x, const double *u, const double *p, const double *v, double *F) {{",
            "  (void)x; (void)u; (void)p; (void)v;",
        ]
        for i, e in enumerate(f):
            lines, red = _c(e, names)
            out += ["  {", *("    " + ln for ln in lines), f"    F[{i}] = {red};", "  }"]
        out.append("}")
        out.append(
            f"static void loopJ{idx}(const double *x, const double *u, const double *p, const double *v, double *J) {{"
        )
        out.append("  (void)x; (void)u; (void)p; (void)v;")
        for i in range(n):
            for k in range(n):
                lines, red = _c(j[i][k], names)
                out += ["  {", *("    " + ln for ln in lines), f"    J[{i * n + k}] = {red};", "  }"]
        out.append("}")
        return out

    def _steps(self, steps: tuple[Step, ...], guess_base: str) -> tuple[list[str], list[str]]:
        """Body lines evaluating ``steps`` into v[]; returns (body, helper functions)."""
        names = self.names()
        body: list[str] = []
        helpers: list[str] = []
        for st in steps:
            if isinstance(st, Assign):
                lines, red = _c(st.expr, names)
                body += ["{", *("  " + ln for ln in lines), f"  {names[st.var]} = {red};", "}"]
                continue
            idx = len(self.loops)
            self.loops.append((guess_base, st))
            helpers += self._loop_fn(st, idx)
            unknowns = st.vars if isinstance(st, LoopSolve) else (st.var,)
            n = len(unknowns)
            g0 = self.ng
            self.ng += n
            self.guess_slots[idx] = g0
            target = f"s->ff[{idx}] =" if guess_base == "s->G" else "flags |="
            body += [
                "{",
                f"  {target} solve_sys({n}, loopF{idx}, loopJ{idx}, u, p, v, {guess_base} + {g0});",
                *(f"  {names[un]} = {guess_base}[{g0 + k}];" for k, un in enumerate(unknowns)),
                "}",
            ]
        return body, helpers

    def source(self) -> str:
        p = self.p
        ngen = len(p.generators)
        nin = max(1, len(p.inputs))
        state_off: list[int] = []
        ns = 0
        for g in p.generators:
            state_off.append(ns)
            ns += len(g.states)
        nst = max(1, ns)
        # free steps: sample-time guesses in G (main) and midpoint guesses in GM
        free_body, helpers = self._steps(p.free, "s->G")
        n_free_guess = self.ng
        self.ng = 0
        free_body_mid = [ln.replace("s->G", "s->GM").replace("s->ff[", "s->ffm[") for ln in free_body]
        gen_fns: list[str] = []
        owner_flags: list[str] = []
        for gi, g in enumerate(p.generators):
            rhs_body, h1 = self._steps(g.rhs, f"s->GR[{gi}]")
            post_body, h2 = self._steps(g.post, f"s->GR[{gi}]")
            helpers += h1 + h2
            names = self.names()
            lines, red = _c(g.residual, names)
            ld = [f"  v[{self.slots[s]}] = xs[{k}];" for k, s in enumerate(g.states)]
            dd = [f"  dxs[{k}] = v[{self.slots[d]}];" for k, d in enumerate(g.derivatives)]
            gen_fns += [
                f"static unsigned char rhs{gi}(Bank *s, const double *xs, const double *u, const double *p, double *v, double *dxs) {{",
                "  unsigned char flags = 0;",
                "  (void)s; (void)xs; (void)u; (void)p; (void)v; (void)dxs;",
                *ld,
                *("  " + ln for ln in rhs_body),
                *dd,
                "  return flags;",
                "}",
                f"static unsigned char post{gi}(Bank *s, const double *u, const double *p, double *v, double *r) {{",
                "  unsigned char flags = 0;",
                "  (void)s; (void)u; (void)p; (void)v;",
                *("  " + ln for ln in post_body),
                "  {",
                *("    " + ln for ln in lines),
                f"    *r = {red};",
                "  }",
                "  return flags;",
                "}",
            ]
            mine = [
                k
                for k, (base, st) in enumerate(self.loops)
                if base == "s->G" and set(step_outputs(st)) & g.free_outputs
            ]
            owner_flags.append(" | ".join(f"ff[{k}]" for k in mine) or "0")
        n_rhs_guess = max(1, self.ng)
        nloops_free = sum(1 for base, _ in self.loops if base == "s->G")
        rk4 = 1 if self.integrator == "rk4" else 0
        implicit = 1 if self.integrator in IMPLICIT_THETA else 0
        theta = IMPLICIT_THETA.get(self.integrator, 0.5)
        maxns = max([len(g.states) for g in p.generators] + [1])
        guesses = self._guess_init(n_free_guess, n_rhs_guess)
        dispatch_rhs = "\n".join(f"    case {gi}: return rhs{gi}(s, xs, u, p, v, dxs);" for gi in range(ngen))
        dispatch_post = "\n".join(f"    case {gi}: return post{gi}(s, u, p, v, r);" for gi in range(ngen))
        nstates = ", ".join(str(len(g.states)) for g in p.generators) or "0"
        offs = ", ".join(str(o) for o in state_off) or "0"
        solve_sys_src = _SOLVE_SYS if self.loops else ""
        masked = (
            "/* only the generators with active[gi] != 0 (the others' residuals are NaN): bit-identical\n"
            "   to bank_run for those, since no generator reads another's states */\n"
            "void bank_run_masked(Bank *s, int n, const double *t, const double *U, const double *p, double *R,\n"
            "                     unsigned char *F, const unsigned char *active) {\n"
            "  run_of(s, n, t, U, p, R, F, active);\n"
            "}\n"
            if self.masked
            else ""
        )
        src = f"""/* generated by fdi.numeric.cback: do not edit */
#include <math.h>
#include <string.h>
#define NIN {nin}
#define NV {self.nv}
#define NG {max(1, ngen)}
#define NGEN {ngen}
#define NST {nst}
#define NFG {max(1, n_free_guess)}
#define NRG {n_rhs_guess}
#define NFL {max(1, nloops_free)}
#define RK4 {rk4}
#define IMPLICIT {implicit}
#define THETA {theta!r}
#define MAXNS {maxns}
#define IMPLICIT_MAX_ITER {IMPLICIT_MAX_ITER}
#define IMPLICIT_TOL {IMPLICIT_TOL!r}
#define IMPLICIT_FD {IMPLICIT_FD!r}
typedef void (*sysfn)(const double *, const double *, const double *, const double *, double *);
typedef struct {{
  double G[NFG], GM[NFG], GR[NG][NRG];
  double x[NST], dx[NST];
  double hist_t[4], hist_u[4][NIN];
  int nhist, started;
  double v[NV], vm[NV], tprev;
  unsigned char ff[NFL], ffm[NFL];
}} Bank;
static const int nstates[NG] = {{{nstates}}};
static const int state_off[NG] = {{{offs}}};
{guesses}
static int gauss(int n, double *A, double *b) {{
  double amax = 0.0, amin = 1e300;
  for (int c = 0; c < n; c++) {{
    int piv = c; double best = fabs(A[c * n + c]);
    for (int r = c + 1; r < n; r++) if (fabs(A[r * n + c]) > best) {{ best = fabs(A[r * n + c]); piv = r; }}
    if (!(best > 0.0) || !isfinite(best)) return 1;
    if (piv != c) {{
      for (int k = 0; k < n; k++) {{ double t = A[c * n + k]; A[c * n + k] = A[piv * n + k]; A[piv * n + k] = t; }}
      double t = b[c]; b[c] = b[piv]; b[piv] = t;
    }}
    if (best > amax) amax = best;
    if (best < amin) amin = best;
    for (int r = c + 1; r < n; r++) {{
      double f = A[r * n + c] / A[c * n + c];
      for (int k = c; k < n; k++) A[r * n + k] -= f * A[c * n + k];
      b[r] -= f * b[c];
    }}
  }}
  if (amin < 1e-12 * amax) return 2;
  for (int r = n - 1; r >= 0; r--) {{
    double acc = b[r];
    for (int k = r + 1; k < n; k++) acc -= A[r * n + k] * b[k];
    b[r] = acc / A[r * n + r];
  }}
  return 0;
}}
static int allfinite(int n, const double *a) {{ for (int i = 0; i < n; i++) if (!isfinite(a[i])) return 0; return 1; }}
{solve_sys_src}{chr(10).join(helpers)}
static void free_eval(Bank *s, const double *u, const double *p, double *v, int mid) {{
  unsigned char flags = 0;
  (void)s; (void)u; (void)p; (void)v;
  if (!mid) {{
{chr(10).join("    " + ln for ln in free_body)}
  }} else {{
{chr(10).join("    " + ln for ln in free_body_mid)}
  }}
  (void)flags;
}}
{chr(10).join(gen_fns)}
static unsigned char rhs_any(int gi, Bank *s, const double *xs, const double *u, const double *p, double *v, double *dxs) {{
  switch (gi) {{
{dispatch_rhs}
  }}
  return 0;
}}
static unsigned char post_any(int gi, Bank *s, const double *u, const double *p, double *v, double *r) {{
  switch (gi) {{
{dispatch_post}
  }}
  return 0;
}}
static unsigned char owner_flags(int gi, const unsigned char *ff) {{
  (void)ff;
  switch (gi) {{
{chr(10).join(f"    case {gi}: return {owner_flags[gi]};" for gi in range(ngen))}
  }}
  return 0;
}}
/* one implicit step, x1 = x + h ((1 - THETA) f(x) + THETA f(x1)): Newton with a
   forward-difference Jacobian, as fdi.numeric.pyback._implicit_step; when it does not
   converge the state keeps its previous value and flag 8 is raised */
static unsigned char implicit_step(int gi, Bank *s, double *xs, const double *f0, double h,
                               const double *u, const double *p, double *v) {{
  int n = nstates[gi], ok = 0;
  double x0[MAXNS], f[MAXNS], fp[MAXNS], xp[MAXNS], g[MAXNS], cand[MAXNS], J[MAXNS * MAXNS];
  unsigned char flags = 0;
  memcpy(x0, xs, n * sizeof(double));
  for (int it = 0; it < IMPLICIT_MAX_ITER; it++) {{
    flags |= rhs_any(gi, s, xs, u, p, v, f);
    for (int i = 0; i < n; i++) g[i] = xs[i] - x0[i] - h * ((1.0 - THETA) * f0[i] + THETA * f[i]);
    if (!allfinite(n, g)) break;
    for (int j = 0; j < n; j++) {{
      double d = IMPLICIT_FD * fmax(1.0, fabs(xs[j]));
      memcpy(xp, xs, n * sizeof(double));
      xp[j] += d;
      rhs_any(gi, s, xp, u, p, v, fp);
      for (int i = 0; i < n; i++) J[i * n + j] = (i == j ? 1.0 : 0.0) - THETA * h * (fp[i] - f[i]) / d;
    }}
    if (!allfinite(n * n, J)) break;
    for (int i = 0; i < n; i++) g[i] = -g[i];
    if (gauss(n, J, g)) break;
    for (int i = 0; i < n; i++) cand[i] = xs[i] + g[i];
    if (!allfinite(n, cand)) break;
    int small = 1;
    for (int i = 0; i < n; i++) {{
      if (!(fabs(g[i]) <= IMPLICIT_TOL * (1.0 + fabs(cand[i])))) small = 0;
      xs[i] = cand[i];
    }}
    if (small) {{ ok = 1; break; }}
  }}
  if (!ok) memcpy(xs, x0, n * sizeof(double));
  return ok ? flags : (unsigned char)(flags | 8);
}}
int bank_size(void) {{ return (int)sizeof(Bank); }}
int bank_nstates(void) {{ return NST; }}
void bank_init(Bank *s, const double *x0) {{
  memset(s, 0, sizeof(Bank));
  memcpy(s->x, x0, NST * sizeof(double));
  init_guesses(s);
}}
static void midpoint(Bank *s, double *um) {{
  int n = s->nhist;
  const double *a = s->hist_u[(n - 2) & 3], *b = s->hist_u[(n - 1) & 3];
  int cubic = 0;
  if (n >= 4) {{
    double h0 = s->hist_t[(n - 3) & 3] - s->hist_t[(n - 4) & 3];
    double h1 = s->hist_t[(n - 2) & 3] - s->hist_t[(n - 3) & 3];
    double h2 = s->hist_t[(n - 1) & 3] - s->hist_t[(n - 2) & 3];
    cubic = fabs(h1 - h0) <= 1e-9 * fabs(h0) && fabs(h2 - h0) <= 1e-9 * fabs(h0);
  }}
  for (int i = 0; i < NIN; i++) {{
    if (cubic) {{
      const double *m2 = s->hist_u[(n - 4) & 3], *m1 = s->hist_u[(n - 3) & 3];
      um[i] = (m2[i] - 5.0 * m1[i] + 15.0 * a[i] + 5.0 * b[i]) / 16.0;
    }} else um[i] = 0.5 * (a[i] + b[i]);
  }}
}}
static void step_of(Bank *s, double t, const double *u, const double *p, double *r, unsigned char *flags,
                    const unsigned char *active) {{
  double *v = s->v, um[NIN], x1[NST], k2[NST], k3[NST], k4[NST];
  memcpy(s->hist_u[s->nhist & 3], u, NIN * sizeof(double));
  s->hist_t[s->nhist & 3] = t;
  s->nhist++;
  memset(s->ff, 0, sizeof(s->ff));
  free_eval(s, u, p, v, 0);
  for (int gi = 0; gi < NGEN; gi++) flags[gi] = owner_flags(gi, s->ff);
  if (s->started && RK4) {{
    midpoint(s, um);
    memcpy(s->vm, v, sizeof(s->vm));
    free_eval(s, um, p, s->vm, 1);
  }}
  for (int gi = 0; gi < NGEN; gi++) {{
    if (active && !active[gi]) {{ r[gi] = NAN; continue; }}  /* not evaluated: its own states only */
    int ns = nstates[gi], o = state_off[gi];
    double *xs = s->x + o, *dx = s->dx + o;
    if (ns > 0) {{
      if (s->started) {{
        double h = t - s->tprev;
        if (IMPLICIT) {{
          flags[gi] |= implicit_step(gi, s, xs, dx, h, u, p, v);
        }} else if (!RK4) {{
          for (int i = 0; i < ns; i++) xs[i] += h * dx[i];
        }} else {{
          for (int i = 0; i < ns; i++) x1[i] = xs[i] + 0.5 * h * dx[i];
          flags[gi] |= rhs_any(gi, s, x1, um, p, s->vm, k2);
          for (int i = 0; i < ns; i++) x1[i] = xs[i] + 0.5 * h * k2[i];
          flags[gi] |= rhs_any(gi, s, x1, um, p, s->vm, k3);
          for (int i = 0; i < ns; i++) x1[i] = xs[i] + h * k3[i];
          flags[gi] |= rhs_any(gi, s, x1, u, p, v, k4);
          for (int i = 0; i < ns; i++) xs[i] = xs[i] + h / 6.0 * (dx[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
        }}
      }}
      flags[gi] |= rhs_any(gi, s, xs, u, p, v, dx);
    }}
    flags[gi] |= post_any(gi, s, u, p, v, &r[gi]);
    if (!isfinite(r[gi])) flags[gi] |= 4;
  }}
  s->tprev = t;
  s->started = 1;
}}
void bank_step(Bank *s, double t, const double *u, const double *p, double *r, unsigned char *flags) {{
  step_of(s, t, u, p, r, flags, 0);
}}
static void run_of(Bank *s, int n, const double *t, const double *U, const double *p, double *R, unsigned char *F,
                   const unsigned char *active) {{
  double r[NG];
  unsigned char f[NG];
  for (int k = 0; k < n; k++) {{
    step_of(s, t[k], U + (size_t)k * NIN, p, r, f, active);
    for (int gi = 0; gi < NGEN; gi++) {{ R[(size_t)gi * n + k] = r[gi]; F[(size_t)gi * n + k] = f[gi]; }}
  }}
}}
void bank_run(Bank *s, int n, const double *t, const double *U, const double *p, double *R, unsigned char *F) {{
  run_of(s, n, t, U, p, R, F, 0);
}}
{masked}"""
        return src

    def _guess_init(self, n_free: int, n_rhs: int) -> str:
        lines = ["static void init_guesses(Bank *s) {", "  (void)s;"]
        for idx, (base, st) in enumerate(self.loops):
            unknowns = st.vars if isinstance(st, LoopSolve) else (st.var,)
            g0 = self.guess_slots[idx]
            for k, un in enumerate(unknowns):
                val = float(self.p.guesses.get(un, 0.0))
                for g in self.p.generators:
                    val = float(g.guesses.get(un, val))
                if base == "s->G":
                    lines.append(f"  s->G[{g0 + k}] = {c_double(val)}; s->GM[{g0 + k}] = {c_double(val)};")
                else:
                    lines.append(f"  {base}[{g0 + k}] = {c_double(val)};")
        lines.append("}")
        return "\n".join(lines)
