"""Small nonlinear solvers for algebraic loops, with flagged fallbacks (paper Sec. III-B).

Newton with the analytic Jacobian first; on a singular or ill-conditioned Jacobian, or no
convergence, damped least squares (Levenberg-Marquardt); if that fails too, the previous
value is kept. Every fallback is reported in the returned flag, never silently used.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

FLAG_DLS = 1
"""The sample needed the damped-least-squares fallback."""
FLAG_PREVIOUS = 2
"""The solve failed; the previous value was kept."""
FLAG_NONFINITE = 4
"""The residual or a state is not finite (domain error)."""
FLAG_STEP = 8
"""An implicit integration step did not converge; the state kept its previous value."""

COND_MAX = 1e12


def newton_solve(
    f: Callable[[np.ndarray], np.ndarray],
    jac: Callable[[np.ndarray], np.ndarray],
    x0: np.ndarray,
    *,
    tol: float = 1e-11,
    max_iter: int = 30,
) -> tuple[np.ndarray, int]:
    """Solve ``f(x) = 0`` from ``x0``; return ``(x, flags)``."""
    x = np.array(x0, dtype=float)
    ok = False
    with np.errstate(all="ignore"):
        for _ in range(max_iter):
            fx = f(x)
            if not np.all(np.isfinite(fx)):
                break
            j = jac(x)
            if not np.all(np.isfinite(j)) or np.linalg.cond(j) > COND_MAX:
                break
            dx = np.linalg.solve(j, -fx)
            x = x + dx
            if np.all(np.abs(dx) <= tol * (1.0 + np.abs(x))):
                ok = bool(np.all(np.isfinite(f(x))))
                break
    if ok:
        return x, 0
    x_dls, ok = _damped_least_squares(f, jac, np.array(x0, dtype=float), tol=tol)
    if ok:
        return x_dls, FLAG_DLS
    return np.array(x0, dtype=float), FLAG_DLS | FLAG_PREVIOUS


def _damped_least_squares(
    f: Callable[[np.ndarray], np.ndarray],
    jac: Callable[[np.ndarray], np.ndarray],
    x: np.ndarray,
    *,
    tol: float,
    max_iter: int = 200,
) -> tuple[np.ndarray, bool]:
    """Levenberg-Marquardt (:func:`scipy.optimize.least_squares`, MINPACK's ``lm``) from ``x``;
    converged when the squared residual is below ``1e-16 (1 + |x|^2)``. (The C kernel runs its
    own damped least squares; both only ever accept a root, so they agree where it exists.)"""
    from scipy.optimize import least_squares

    with np.errstate(all="ignore"):
        fx = f(x)
        if not np.all(np.isfinite(fx)) or not np.all(np.isfinite(jac(x))):
            return x, False
        try:
            out = least_squares(
                f, x, jac=jac, method="lm", xtol=tol, ftol=1e-15, gtol=1e-15, max_nfev=max_iter
            )
        except (ValueError, np.linalg.LinAlgError):  # a non-finite value met on the way
            return x, False
        xs = np.asarray(out.x, dtype=float)
        fs = f(xs)
        if not np.all(np.isfinite(fs)):
            return x, False
        return xs, float(fs @ fs) < 1e-16 * (1.0 + float(xs @ xs))
