"""The integrator registry: each entry carries its integrator and what it can do.

As in SciPy's ``solve_ivp`` method table, ``simulate`` dispatches through the entry and reads its
capabilities; it has no branch on a method's name. Every entry's integrator is a scipy
``OdeSolver`` class (``step()``, ``dense_output()``), which the stepping loop of
:mod:`bondstudio.solving.events` drives: it fills the output times, locates events and keeps what
was reached when the work stops. An entry that accepts a Jacobian sparsity pattern is given one
(``jac_sparsity``) on large, sparse systems.

The entries are scipy's ``solve_ivp`` methods and three fixed-step teaching methods
(:mod:`bondstudio.solving.teaching`: explicit Euler, RK4, symplectic Euler); LSODA (stiffness-switching) is the
default because the string-tube models are stiff (natural frequencies near 1000 rad/s). The
names are declared with the settings (:data:`bondstudio.model.settings.INTEGRATOR_NAMES`, below
this stage, so that the document and the API can list them); the registry is checked against
them at import.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np
from scipy.integrate import BDF, DOP853, RK45, OdeSolver

from bondstudio.model.settings import INTEGRATOR_NAMES
from bondstudio.pipeline.compiler import CompiledSystem
from bondstudio.pipeline.equations import EquationSystem
from bondstudio.pipeline.jacobian import Jacobian, make_jacobian
from bondstudio.solving import lsoda, radau
from bondstudio.solving.events import SimulationError
from bondstudio.solving.teaching import ClassicalRK4, ExplicitEuler, SymplecticEuler


@dataclass(frozen=True)
class Integrator:
    """A registry entry: its name, its scipy ``OdeSolver`` class and its capabilities."""

    name: str
    description: str
    solver: Callable[..., OdeSolver]  # an OdeSolver class: (fun, t0, y0, t_bound, rtol=, atol=, max_step=, ...)
    #: Meant for stiff models (implicit, or switching to implicit formulas).
    stiff: bool
    #: Estimates a Jacobian (its finite-difference calls are outside scipy's nfev).
    jacobian: bool = False
    #: Accepts the Jacobian's sparsity pattern (finite differences column group by column group).
    sparsity: bool = False
    #: The entry a run is repeated with when this one returns NaN states while reporting success.
    nan_fallback: str | None = None
    #: Steps by ``max_step`` exactly (a teaching method): its stability on the model is checked.
    fixed_step: bool = False
    #: Is told which states are momenta (``kinds``: p, q, ...), as symplectic Euler must be.
    partitioned: bool = False
    #: Takes an analytic Jacobian ``jac(t, x)`` (:mod:`bondstudio.pipeline.jacobian`): "sparse"
    #: (a csc matrix on large, sparse systems, else dense) or "dense"; None: it needs none.
    analytic_jacobian: str | None = None


INTEGRATORS: dict[str, Integrator] = {
    i.name: i
    for i in [
        Integrator(
            "LSODA",
            "Adams/BDF with automatic stiffness detection (default)",
            lsoda.lsoda,  # (scipy's compiled LSODA stepped directly: bondstudio.solving.lsoda)
            stiff=True,
            jacobian=True,  # a banded pattern only, so no sparsity
            nan_fallback="BDF",
            analytic_jacobian="dense",
        ),
        Integrator(
            "Radau",
            "implicit Runge-Kutta of order 5, for stiff models",
            radau.Radau,  # (scipy's, its dense steps leaner and straight into LAPACK: solving/radau.py)
            stiff=True,
            jacobian=True,
            sparsity=True,
            analytic_jacobian="sparse",
        ),
        Integrator(
            "BDF",
            "backward differentiation formulas, for stiff models",
            BDF,
            stiff=True,
            jacobian=True,
            sparsity=True,
            analytic_jacobian="sparse",
        ),
        Integrator("RK45", "explicit Runge-Kutta 5(4), for non-stiff models", RK45, stiff=False),
        Integrator("DOP853", "explicit Runge-Kutta of order 8, for smooth non-stiff models", DOP853, stiff=False),
        Integrator(
            "Euler", "explicit Euler, fixed step max_step (teaching)", ExplicitEuler, stiff=False, fixed_step=True
        ),
        Integrator(
            "RK4", "classical Runge-Kutta 4, fixed step max_step (teaching)", ClassicalRK4, stiff=False, fixed_step=True
        ),
        Integrator(
            "SymplecticEuler",
            "symplectic Euler: momenta first, then displacements with the new momenta; fixed step (teaching)",
            SymplecticEuler,
            stiff=False,
            fixed_step=True,
            partitioned=True,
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


#: Give the integrators that take one the analytic Jacobian (False: finite differences, as
#: before; the benchmark and the tests compare the two).
ANALYTIC_JACOBIAN = True


def analytic_jacobian(
    integrator: Integrator,
    compiled: CompiledSystem,
    parameters: tuple[float, ...],
    rhs: Callable[[float, np.ndarray], Any],
    modes: list[float] | None = None,
) -> Jacobian | None:
    """The analytic Jacobian of ``rhs`` for an entry that takes one (sparse where the entry
    would be given the sparsity pattern), None otherwise or when the system has none."""
    if not ANALYTIC_JACOBIAN or integrator.analytic_jacobian is None:
        return None
    sparse = integrator.analytic_jacobian == "sparse" and bool(_jacobian_options(compiled.system, integrator.name))
    return make_jacobian(compiled, parameters, rhs, sparse, modes)


def solver_maker(
    integrator: Integrator,
    system: EquationSystem,
    t_end: float,
    rtol: float,
    atol: float,
    max_step: float,
    jacobian: tuple[Callable[[float, np.ndarray], Any], Jacobian] | None = None,
) -> Callable[..., OdeSolver]:
    """``new(fun, t, x, bound=None)``: the entry's integrator of ``dx/dt = fun(t, x)`` started at a
    point, over the rest of ``[0, t_end]`` (or up to ``bound``, a break), with the run's
    tolerances, largest step and (on large, sparse systems) Jacobian pattern. ``jacobian``:
    ``(rhs, jac)``, the analytic Jacobian of ``rhs``, given as ``jac`` to an integrator started on
    ``rhs`` itself or on a wrapper whose ``field`` it is (not on a sliding or resting field)."""
    extra: dict[str, Any] = dict(_jacobian_options(system, integrator.name))
    if integrator.partitioned:
        extra["kinds"] = [st.kind for st in system.states]

    def new(fun: Callable[[float, np.ndarray], Any], t: float, x: np.ndarray, bound: float | None = None) -> OdeSolver:
        # ``bound``: an earlier end of the span, a break it must not step over (a data sample)
        end = t_end if bound is None else bound
        more = extra
        if jacobian is not None and (fun is jacobian[0] or getattr(fun, "field", None) is jacobian[0]):
            more = {**extra, "jac": jacobian[1]}
        return integrator.solver(fun, t, x, end, rtol=rtol, atol=atol, max_step=max_step, **more)

    return new


__all__ = ["INTEGRATORS", "Integrator", "SimulationError", "analytic_jacobian", "solver_maker"]
