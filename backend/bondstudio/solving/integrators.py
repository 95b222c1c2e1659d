"""The integrator registry: each entry carries its ``solve`` and what it can do.

As in SciPy's ``solve_ivp`` method table, ``simulate`` dispatches through the entry and reads its
capabilities; it has no branch on a method's name. Every ``solve`` keeps one contract: integrate
``dx/dt = rhs(t, x)`` from ``x0`` over ``[0, t_eval[-1]]``, return the states at exactly the
output times ``t_eval``, honour ``rtol``, ``atol`` and ``max_step``, and raise
:class:`SimulationError` on failure rather than return a partial result. An entry that accepts a
Jacobian sparsity pattern is given one (``jac_sparsity``) on large, sparse systems.

All current entries are scipy's ``solve_ivp`` methods; LSODA (stiffness-switching) is the
default because the string-tube models are stiff (natural frequencies near 1000 rad/s). The
names are declared with the settings (:data:`bondstudio.model.settings.INTEGRATOR_NAMES`, below
this stage, so that the document and the API can list them); the registry is checked against
them at import.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any, Protocol

import numpy as np
from scipy.integrate import solve_ivp

from bondstudio.core.diagnostics import Diagnostic, ModelError
from bondstudio.model.settings import INTEGRATOR_NAMES
from bondstudio.pipeline.equations import EquationSystem


class SimulationError(ModelError):
    """The integration itself failed (the model is valid)."""


@dataclass(frozen=True)
class Solution:
    """What a ``solve`` returns: the states at the output times (one row per state) and its counts."""

    y: np.ndarray
    nfev: int
    njev: int = 0
    nlu: int = 0


class Solve(Protocol):
    """The one contract of an integrator (see the module docstring)."""

    def __call__(
        self,
        rhs: Callable[[float, np.ndarray], Any],
        x0: np.ndarray,
        t_eval: np.ndarray,
        rtol: float,
        atol: float,
        max_step: float,
        jac_sparsity: Any = None,
    ) -> Solution: ...


@dataclass(frozen=True)
class Integrator:
    """A registry entry: its name, how to call it and its capabilities."""

    name: str
    description: str
    solve: Solve
    #: Meant for stiff models (implicit, or switching to implicit formulas).
    stiff: bool
    #: Estimates a Jacobian (its finite-difference calls are outside scipy's nfev).
    jacobian: bool = False
    #: Accepts the Jacobian's sparsity pattern (finite differences column group by column group).
    sparsity: bool = False
    #: Supports locating events (all of scipy's methods do; the ``solve`` contract takes none yet).
    events: bool = True
    #: The entry a run is repeated with when this one returns NaN states while reporting success.
    nan_fallback: str | None = None


def scipy_solve(method: str) -> Solve:
    """The ``solve`` of one of scipy's ``solve_ivp`` methods."""

    def solve(rhs, x0, t_eval, rtol, atol, max_step, jac_sparsity=None) -> Solution:
        extra = {} if jac_sparsity is None else {"jac_sparsity": jac_sparsity}
        span = (0.0, float(t_eval[-1]))
        opts = dict(method=method, t_eval=t_eval, rtol=rtol, atol=atol, max_step=max_step)
        sol = solve_ivp(rhs, span, x0, **opts, **extra)
        if not sol.success:
            stop = sol.t[-1] if len(sol.t) else 0
            raise SimulationError(
                [
                    Diagnostic(
                        "integration-failed",
                        f"the integrator {method} stopped at t = {stop:.6g}: {sol.message}",
                        hint="try another method, a smaller max_step or looser tolerances",
                    )
                ]
            )
        return Solution(sol.y, int(sol.nfev), int(sol.njev), int(sol.nlu))

    return solve


INTEGRATORS: dict[str, Integrator] = {
    i.name: i
    for i in [
        Integrator(
            "LSODA",
            "Adams/BDF with automatic stiffness detection (default)",
            scipy_solve("LSODA"),
            stiff=True,
            jacobian=True,  # a banded pattern only, so no sparsity
            nan_fallback="BDF",
        ),
        Integrator(
            "Radau",
            "implicit Runge-Kutta of order 5, for stiff models",
            scipy_solve("Radau"),
            stiff=True,
            jacobian=True,
            sparsity=True,
        ),
        Integrator(
            "BDF",
            "backward differentiation formulas, for stiff models",
            scipy_solve("BDF"),
            stiff=True,
            jacobian=True,
            sparsity=True,
        ),
        Integrator("RK45", "explicit Runge-Kutta 5(4), for non-stiff models", scipy_solve("RK45"), stiff=False),
        Integrator(
            "DOP853", "explicit Runge-Kutta of order 8, for smooth non-stiff models", scipy_solve("DOP853"), stiff=False
        ),
    ]
}

if tuple(INTEGRATORS) != INTEGRATOR_NAMES:  # (the settings' list of names and the registry agree)
    raise ImportError(f"the integrator registry {tuple(INTEGRATORS)} differs from INTEGRATOR_NAMES {INTEGRATOR_NAMES}")


#: With a sparsity pattern the integrators also factor the Jacobian as a sparse matrix, which
#: only pays on large, sparse systems: on chains of mass-spring cells (non-stiff, 2 s) Radau and
#: BDF ran 1.1-1.3x faster at 100 states, 2.6x at 400 and 12-21x at 800; the two-link finger
#: (44 states, 37% filled) ran 1.6x slower with it (``bench/engine_bench.py`` prints the ratios).
SPARSE_JACOBIAN_MIN_STATES = 40
SPARSE_JACOBIAN_MAX_FILL = 0.1


def _jacobian_options(system: EquationSystem, method: str) -> dict[str, Any]:
    """``jac_sparsity`` for the integrators that accept it, on systems large and sparse enough."""
    n = len(system.states)
    if not INTEGRATORS[method].sparsity or n < SPARSE_JACOBIAN_MIN_STATES:
        return {}
    pattern = system.jacobian_sparsity
    return {"jac_sparsity": pattern} if pattern.nnz <= SPARSE_JACOBIAN_MAX_FILL * n * n else {}


def run(
    integrator: Integrator,
    rhs: Callable[[float, np.ndarray], Any],
    system: EquationSystem,
    x0: np.ndarray,
    t_eval: np.ndarray,
    rtol: float,
    atol: float,
    max_step: float,
) -> Solution:
    """One entry's ``solve`` on a system, with its sparsity pattern when the entry takes one."""
    return integrator.solve(rhs, x0, t_eval, rtol, atol, max_step, **_jacobian_options(system, integrator.name))
