"""scipy's Radau with its dense LU factorisations and solves called straight into LAPACK.

Radau IIA solves, at every Newton iteration, one real and one complex linear system with the
LU factors of ``mu/h I - J``, and factors both again whenever the step size or the Jacobian
changes. scipy does this through ``scipy.linalg.lu_factor`` and ``lu_solve``, whose Python
layers (array-API conversion, the batch decorator, ``asarray_chkfinite``, the LAPACK routine
looked up on every call) cost several times the LAPACK work on a system the size of the
two-link finger (44 states): about 45% of a Radau run's time there went into them. Its
interpolant's powers went through ``np.tile`` and ``np.cumprod`` at every call (every output
time and every step).

:class:`Radau` is scipy's class with only those two callables and its interpolant replaced:
``getrf`` and ``getrs`` (fetched once per dtype) are the routines ``lu_factor`` and ``lu_solve``
call, with the same arguments, and the interpolant's powers are the same products in the same
order, so every factor, solve, step and count is the same to the last bit (the tests compare
whole runs with scipy's class). What the wrappers check is kept: a matrix or a
right-hand side that is not finite raises the ``ValueError`` they raise, and an exactly
singular factor warns as they do. A sparse Jacobian (``jac_sparsity``, a sparse ``jac``) keeps
scipy's ``splu``.
"""

from __future__ import annotations

from typing import Any
from warnings import warn

import numpy as np
import scipy.integrate
import scipy.linalg
from scipy.integrate._ivp.radau import P, RadauDenseOutput  # (scipy pinned: backend/pyproject.toml)
from scipy.linalg import LinAlgWarning
from scipy.linalg.lapack import get_lapack_funcs
from scipy.sparse import issparse

_REAL = np.empty(0, dtype=np.float64)
_COMPLEX = np.empty(0, dtype=np.complex128)
#: dtype -> (getrf, getrs), the routines lu_factor / lu_solve would look up for it.
_ROUTINES = {a.dtype: tuple(get_lapack_funcs(("getrf", "getrs"), (a,))) for a in (_REAL, _COMPLEX)}

#: Replace scipy's wrappers by the direct calls (False: scipy's class as it is; the tests
#: compare the two).
DIRECT = True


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


class Radau(scipy.integrate.Radau):
    """``scipy.integrate.Radau`` whose dense LU factors and solves call LAPACK directly."""

    def __init__(self, *args: Any, **kwargs: Any) -> None:
        super().__init__(*args, **kwargs)
        self._direct = DIRECT
        if DIRECT and not issparse(self.J):
            self.lu = self._factor
            self.solve_lu = self._solve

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
        lu, piv, info = getrf(a, overwrite_a=True)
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
