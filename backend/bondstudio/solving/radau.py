"""scipy's Radau with its dense LU factorisations and solves called straight into LAPACK, and a
leaner step.

Radau IIA solves, at every Newton iteration, one real and one complex linear system with the
LU factors of ``mu/h I - J``, and factors both again whenever the step size or the Jacobian
changes. scipy does this through ``scipy.linalg.lu_factor`` and ``lu_solve``, whose Python
layers (array-API conversion, the batch decorator, ``asarray_chkfinite``, the LAPACK routine
looked up on every call) cost several times the LAPACK work on a system the size of the
two-link finger (44 states): about 45% of a Radau run's time there went into them. Its
interpolant's powers went through ``np.tile`` and ``np.cumprod`` at every call (every output
time and every step).

:class:`Radau` is scipy's class with those two callables and its interpolant replaced:
``getrf`` and ``getrs`` (fetched once per dtype) are the routines ``lu_factor`` and ``lu_solve``
call, with the same arguments, and the interpolant's powers are the same products in the same
order, so every factor, solve, step and count is the same to the last bit (the tests compare
whole runs with scipy's class). What the wrappers check is kept: a matrix or a
right-hand side that is not finite raises the ``ValueError`` they raise, and an exactly
singular factor warns as they do. A sparse Jacobian (``jac_sparsity``, a sparse ``jac``) keeps
scipy's ``splu``.

With those, the two-link finger's run (44 states, 560 steps, 1,190 Newton iterations, 902
factorisations) was still about 60% scipy's Python around them, so each step is taken by
:meth:`Radau._lean_step` (``LEAN``), scipy's ``_step_impl`` and ``solve_collocation_system``
with the same arithmetic in the same order, and less Python: the model called without scipy's two
wrappers (a native right-hand side, ``fun.native``, without its own: the deadline checked once
per Newton iteration instead), the solves and factors straight into LAPACK in the loop, the
matrices ``mu/h I - J`` built from ``0.0 - J`` kept per Jacobian, the norms as one dot product,
the step size's factor on Python floats, and the interpolant's guess and the next interpolant
formed without their constructors. Every step, count and value is still scipy's to the bit (the
tests compare whole runs, and steps one by one with ``scipy.integrate.Radau`` on problems that
reject steps and fail Newton iterations).
"""

from __future__ import annotations

import cmath
import math
from collections.abc import Callable
from typing import Any
from warnings import warn

import numpy as np
import scipy.integrate
import scipy.linalg
from scipy.integrate._ivp.radau import (  # (scipy pinned: backend/pyproject.toml)
    MAX_FACTOR,
    MIN_FACTOR,
    MU_COMPLEX,
    MU_REAL,
    NEWTON_MAXITER,
    TI,
    TI_COMPLEX,
    TI_REAL,
    C,
    E,
    P,
    RadauDenseOutput,
    T,
)
from scipy.linalg import LinAlgWarning
from scipy.linalg.lapack import get_lapack_funcs
from scipy.sparse import issparse

from bondstudio.pipeline.compiler import TimeBudgetExceeded

_REAL = np.empty(0, dtype=np.float64)
_COMPLEX = np.empty(0, dtype=np.complex128)
#: dtype -> (getrf, getrs), the routines lu_factor / lu_solve would look up for it.
_ROUTINES = {a.dtype: tuple(get_lapack_funcs(("getrf", "getrs"), (a,))) for a in (_REAL, _COMPLEX)}

#: Replace scipy's wrappers by the direct calls (False: scipy's class as it is; the tests
#: compare the two).
DIRECT = True
#: With DIRECT, take each step with :meth:`Radau._lean_step` (False: scipy's own step, with the
#: direct calls only; the benchmark compares the two).
LEAN = True


class _DenseOutput(RadauDenseOutput):
    """scipy's interpolant of a Radau step, its powers of ``x`` multiplied out one by one rather
    than through ``np.tile`` and ``np.cumprod`` (the same products in the same order: the same
    bits); the stepping loop asks it at every output time and Radau at every step."""

    def _call_impl(self, t: np.ndarray) -> np.ndarray:
        x = (t - self.t_old) / self.h
        p = np.empty((self.order + 1, *np.shape(x)))
        p[0] = x
        for k in range(1, self.order + 1):
            p[k] = p[k - 1] * x
        y = np.dot(self.Q, p)
        y += self.y_old[:, None] if y.ndim == 2 else self.y_old
        return y

    @classmethod
    def made(cls, t_old: float, t: float, y_old: np.ndarray, Q: np.ndarray) -> _DenseOutput:  # noqa: N803
        """``cls(t_old, t, y_old, Q)`` without running the two constructors (their attributes set
        as they set them)."""
        sol = cls.__new__(cls)
        sol.t_old = t_old
        sol.t = t
        sol.t_min = min(t, t_old)
        sol.t_max = max(t, t_old)
        sol.h = t - t_old
        sol.Q = Q
        sol.order = Q.shape[1] - 1
        sol.y_old = y_old
        return sol


def _direct_call(fun: Any) -> tuple[Callable[[float, np.ndarray], Any], Callable[[], bool] | None]:
    """``(call, over)``: what the lean step calls for ``fun(t, x)`` and the deadline check it
    makes once per Newton iteration and step (None: ``fun`` checks it). A native right-hand side
    (``bondstudio.pipeline.native``: ``fun.native``, as LSODA stepped directly calls it) is called
    without its wrapper, whose checks of the state array the step's own contiguous float arrays
    pass anyway; any other function is called as it is."""
    native = getattr(fun, "native", None)
    if native is None:
        return fun, None
    rates, (p, m, calls), over = native

    def call(t: float, x: np.ndarray) -> Any:
        return rates(t, x, p, m, calls)

    return call, over


def _predict_factor(h_abs: float, h_abs_old: float | None, error_norm: float, error_norm_old: float | None) -> float:
    """scipy's ``predict_factor`` on Python floats (the same ``pow`` calls; a zero error norm
    gives an infinite factor, as numpy's ``0 ** -0.25`` does)."""
    if error_norm_old is None or h_abs_old is None or error_norm == 0:
        multiplier = 1
    else:
        multiplier = h_abs / h_abs_old * (error_norm_old / error_norm) ** 0.25
    if error_norm == 0:
        return math.inf
    return min(1, multiplier) * error_norm**-0.25


class Radau(scipy.integrate.Radau):
    """``scipy.integrate.Radau`` whose dense LU factors and solves call LAPACK directly."""

    def __init__(self, fun: Any, *args: Any, **kwargs: Any) -> None:
        super().__init__(fun, *args, **kwargs)
        self._direct = DIRECT
        self._lean = False
        if DIRECT and not issparse(self.J):
            self.lu = self._factor
            self.solve_lu = self._solve
            # (the model's own function, called without scipy's two wrappers; a real state only)
            self._lean = LEAN and self.y.dtype == np.float64
            self._raw, self._over = _direct_call(fun)
            self._root_size = (3 * self.n) ** 0.5  # (scipy's norm: the 2-norm over sqrt(size))
            #: (J, whether it is finite, 0.0 - J, the same as complex, J's diagonal): see _factors
            self._kept: tuple[np.ndarray, bool, np.ndarray, np.ndarray, np.ndarray] | None = None

    def _step_impl(self) -> tuple[bool, str | None]:
        if not self._lean:
            return super()._step_impl()
        return self._lean_step()

    def _lean_step(self) -> tuple[bool, str | None]:
        """scipy's ``Radau._step_impl`` with the same arithmetic in the same order (every array
        expression as scipy writes it, scalars as Python floats: the same IEEE operations and
        ``pow`` calls), with less Python around it: the model called directly, the LAPACK
        routines called in the loop, the norms as one dot product, the interpolant's guess
        formed in place and the next interpolant made without its constructors."""
        t = self.t
        y = self.y
        f = self.f
        max_step = self.max_step
        atol = self.atol
        rtol = self.rtol
        direction = self.direction
        min_step = 10 * abs(math.nextafter(t, direction * math.inf) - t)
        if self.h_abs > max_step:
            h_abs = max_step
            h_abs_old = None
            error_norm_old = None
        elif self.h_abs < min_step:
            h_abs = min_step
            h_abs_old = None
            error_norm_old = None
        else:
            h_abs = self.h_abs
            h_abs_old = self.h_abs_old
            error_norm_old = self.error_norm_old
        J = self.J
        LU_real = self.LU_real  # noqa: N806 (scipy's names)
        LU_complex = self.LU_complex  # noqa: N806
        current_jac = self.current_jac
        jac = self.jac
        sol = self.sol
        rejected = False
        step_accepted = False
        while not step_accepted:
            if h_abs < min_step:
                return False, self.TOO_SMALL_STEP
            h = h_abs * direction
            t_new = t + h
            if direction * (t_new - self.t_bound) > 0:
                t_new = self.t_bound
            h = t_new - t
            h_abs = abs(h)
            if sol is None:
                Z0 = np.zeros((3, y.shape[0]))  # noqa: N806
            else:  # (sol(t + h * C).T - y, as _DenseOutput computes it)
                x = (t + h * C - sol.t_old) / sol.h
                p = np.empty((3, 3))
                p[0] = x
                p[1] = p[0] * x
                p[2] = p[1] * x
                guess = np.dot(sol.Q, p)
                guess += sol.y_old[:, None]
                Z0 = guess.T - y  # noqa: N806
            scale = atol + np.abs(y) * rtol
            converged = False
            while not converged:
                if LU_real is None or LU_complex is None:
                    LU_real, LU_complex = self._factors(h, J)  # noqa: N806
                converged, n_iter, Z, rate = self._collocation(t, y, h, Z0, scale, LU_real, LU_complex)  # noqa: N806
                if not converged:
                    if current_jac:
                        break
                    J = self.jac(t, y, f)
                    current_jac = True
                    LU_real = None  # noqa: N806
                    LU_complex = None  # noqa: N806
            if not converged:
                h_abs *= 0.5
                LU_real = None  # noqa: N806
                LU_complex = None  # noqa: N806
                continue
            y_new = y + Z[-1]
            ZE = Z.T.dot(E) / h  # noqa: N806
            error = self._solve_real(LU_real, f + ZE)
            scale = atol + np.maximum(np.abs(y), np.abs(y_new)) * rtol
            error_norm = self._norm(error / scale)
            safety = 0.9 * (2 * NEWTON_MAXITER + 1) / (2 * NEWTON_MAXITER + n_iter)
            if rejected and error_norm > 1:
                self.nfev += 1
                error = self._solve_real(LU_real, np.asarray(self._raw(float(t), y + error), dtype=float) + ZE)
                error_norm = self._norm(error / scale)
            if error_norm > 1:
                factor = _predict_factor(h_abs, h_abs_old, error_norm, error_norm_old)
                h_abs *= max(MIN_FACTOR, safety * factor)
                LU_real = None  # noqa: N806
                LU_complex = None  # noqa: N806
                rejected = True
            else:
                step_accepted = True
        recompute_jac = jac is not None and n_iter > 2 and rate is not None and rate > 1e-3  # (set from 2 on)
        factor = _predict_factor(h_abs, h_abs_old, error_norm, error_norm_old)
        factor = min(MAX_FACTOR, safety * factor)
        if not recompute_jac and factor < 1.2:
            factor = 1
        else:
            LU_real = None  # noqa: N806
            LU_complex = None  # noqa: N806
        if self._over is not None and self._over():
            raise TimeBudgetExceeded()
        self.nfev += 1
        f_new = np.asarray(self._raw(float(t_new), y_new), dtype=float)
        if recompute_jac:
            assert jac is not None
            J = jac(t_new, y_new, f_new)
            current_jac = True
        elif jac is not None:
            current_jac = False
        self.h_abs_old = self.h_abs
        self.error_norm_old = error_norm
        self.h_abs = h_abs * factor
        self.y_old = y
        self.t = t_new
        self.y = y_new
        self.f = f_new
        self.Z = Z
        self.LU_real = LU_real
        self.LU_complex = LU_complex
        self.current_jac = current_jac
        self.J = J
        self.t_old = t
        self.sol = _DenseOutput.made(t, t_new, y, np.dot(Z.T, P))
        return step_accepted, None

    def _factors(self, h: float, J: Any) -> tuple[Any, Any]:  # noqa: N803 (a dense array here)
        """The LU factors of ``MU_REAL / h * I - J`` and ``MU_COMPLEX / h * I - J``, the matrices
        built from ``0.0 - J`` (kept per Jacobian, a new array at each evaluation) with the
        diagonal set: the same entries to the bit (``s * 0.0 - J`` is ``0.0 - J`` off the
        diagonal, ``s * 1.0 - J`` is ``s - J`` on it, and the complex ones' imaginary parts are
        ``0.0`` off it and ``s.imag`` on it), and finite, so not checked again. A Jacobian or a
        step that is not finite is factored as scipy writes it (and refused as it is)."""
        s_real = MU_REAL / h
        s_complex = MU_COMPLEX / h
        kept = self._kept
        if kept is None or kept[0] is not J:
            negative = 0.0 - J
            finite = bool(np.isfinite(J).all())
            kept = self._kept = (J, finite, negative, negative.astype(np.complex128), J.diagonal().copy())
        _, finite, negative, negative_complex, diagonal = kept
        if not (finite and math.isfinite(s_real) and cmath.isfinite(s_complex)):
            return self.lu(s_real * self.I - J), self.lu(s_complex * self.I - J)
        step = self.n + 1
        a = negative.copy()
        a.flat[::step] = s_real - diagonal
        b = negative_complex.copy()
        b.flat[::step] = s_complex - diagonal
        self.nlu += 2
        return self._getrf(a), self._getrf(b)

    def _collocation(
        self,
        t: float,
        y: np.ndarray,
        h: float,
        Z0: np.ndarray,  # noqa: N803 (scipy's names)
        scale: np.ndarray,
        LU_real: tuple[np.ndarray, np.ndarray],  # noqa: N803
        LU_complex: tuple[np.ndarray, np.ndarray],  # noqa: N803
    ) -> tuple[bool, int, np.ndarray, float | None]:
        """scipy's ``solve_collocation_system`` (the simplified Newton iterations of a step) with
        the same arithmetic: the three stages' states as one sum, the model called directly,
        the two solves straight into LAPACK and the norm as one dot product."""
        fun = self._raw
        tol = self.newton_tol
        n = y.shape[0]
        M_real = MU_REAL / h  # noqa: N806
        M_complex = MU_COMPLEX / h  # noqa: N806
        W = TI.dot(Z0)  # noqa: N806
        Z = Z0  # noqa: N806
        F = np.empty((3, n))  # noqa: N806
        t0, t1, t2 = (t + h * C).tolist()  # (t + ch[i], ch = h * C: the same sums)
        lu_r, piv_r = LU_real
        lu_c, piv_c = LU_complex
        solve_r = _ROUTINES[lu_r.dtype][1]
        solve_c = _ROUTINES[lu_c.dtype][1]
        root_size = self._root_size
        isfinite = np.isfinite
        dW_norm_old = None  # noqa: N806
        dW = np.empty_like(W)  # noqa: N806
        converged = False
        rate = None
        k = 0
        over = self._over
        for k in range(NEWTON_MAXITER):  # noqa: B007 (k + 1 iterations are returned)
            if over is not None and over():
                raise TimeBudgetExceeded()
            stages = np.add(y, Z, order="C")  # (row i: y + Z[i], a contiguous row as native code needs)
            F[0] = fun(t0, stages[0])
            F[1] = fun(t1, stages[1])
            F[2] = fun(t2, stages[2])
            self.nfev += 3
            if not isfinite(F).all():
                break
            f_real = F.T.dot(TI_REAL) - M_real * W[0]
            f_complex = F.T.dot(TI_COMPLEX) - M_complex * (W[1] + 1j * W[2])
            if not (isfinite(f_real).all() and isfinite(f_complex).all()):
                raise ValueError("array must not contain infs or NaNs")  # (as lu_solve)
            dW_real, info_r = solve_r(lu_r, piv_r, f_real, 0, 1)  # noqa: N806 (trans 0, overwrite_b)
            dW_complex, info_c = solve_c(lu_c, piv_c, f_complex, 0, 1)  # noqa: N806
            if info_r != 0 or info_c != 0:
                raise ValueError(f"illegal value in {-(info_r or info_c)}th argument of internal gesv|posv")
            dW[0] = dW_real
            dW[1] = dW_complex.real
            dW[2] = dW_complex.imag
            d = (dW / scale).ravel()
            dW_norm = math.sqrt(d.dot(d)) / root_size  # noqa: N806
            if dW_norm_old is not None:
                rate = dW_norm / dW_norm_old
            if rate is not None and (rate >= 1 or rate ** (NEWTON_MAXITER - k) / (1 - rate) * dW_norm > tol):
                break
            W += dW  # noqa: N806
            Z = T.dot(W)  # noqa: N806
            if dW_norm == 0 or rate is not None and rate / (1 - rate) * dW_norm < tol:
                converged = True
                break
            dW_norm_old = dW_norm  # noqa: N806
        return converged, k + 1, Z, rate

    def _solve_real(self, factors: Any, b: np.ndarray) -> np.ndarray:
        """``_solve`` of a real right-hand side with real factors."""
        lu, piv = factors
        if not np.isfinite(b).all():
            raise ValueError("array must not contain infs or NaNs")
        x, info = _ROUTINES[lu.dtype][1](lu, piv, b, 0, 1)
        if info != 0:
            raise ValueError(f"illegal value in {-info}th argument of internal gesv|posv")
        return x

    def _norm(self, x: np.ndarray) -> float:
        """scipy's RMS norm of a (n,) array: ``np.linalg.norm(x) / x.size ** 0.5``."""
        return math.sqrt(x.dot(x)) / x.size**0.5

    def _compute_dense_output(self) -> RadauDenseOutput:
        if not self._direct:
            return super()._compute_dense_output()
        assert self.Z is not None and self.t_old is not None
        return _DenseOutput(self.t_old, self.t, self.y_old, np.dot(self.Z.T, P))

    def _factor(self, a: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """``lu_factor(a, overwrite_a=True)``."""
        self.nlu += 1
        getrf = _ROUTINES[a.dtype][0] if a.dtype in _ROUTINES else None
        if getrf is None or a.ndim != 2 or a.size == 0:
            return scipy.linalg.lu_factor(a, overwrite_a=True)
        if not np.isfinite(a).all():
            raise ValueError("array must not contain infs or NaNs")
        return self._getrf(a)

    @staticmethod
    def _getrf(a: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """``_factor`` of a finite 2-d array of a dtype getrf is kept for (not counted here)."""
        lu, piv, info = _ROUTINES[a.dtype][0](a, overwrite_a=True)
        if info < 0:
            raise ValueError(f"illegal value in {-info}th argument of internal getrf (lu_factor)")
        if info > 0:
            warn(f"Diagonal number {info} is exactly zero. Singular matrix.", LinAlgWarning, stacklevel=2)
        return lu, piv

    @staticmethod
    def _solve(factors: tuple[np.ndarray, np.ndarray], b: np.ndarray) -> np.ndarray:
        """``lu_solve(factors, b, overwrite_b=True)``."""
        lu, piv = factors
        routines = _ROUTINES.get(np.result_type(lu.dtype, b.dtype)) if isinstance(b, np.ndarray) else None
        if routines is None or b.ndim != 1 or b.shape[0] != lu.shape[0] or b.size == 0:
            return scipy.linalg.lu_solve(factors, b, overwrite_b=True)
        if not np.isfinite(b).all():
            raise ValueError("array must not contain infs or NaNs")
        x, info = routines[1](lu, piv, b, trans=0, overwrite_b=True)
        if info != 0:
            raise ValueError(f"illegal value in {-info}th argument of internal gesv|posv")
        return x


__all__ = ["DIRECT", "Radau"]
