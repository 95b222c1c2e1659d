"""Simulation: compiled system + parameter values + settings -> time series.

Integrators sit behind a small registry. The contract of every entry: integrate ``dx/dt =
rhs(t, x)`` from ``x0`` over ``[0, t_end]``, return the states at exactly the requested output
times, honour ``rtol``/``atol``/``max_step``, and report failure rather than return a partial
result. All current entries are scipy's ``solve_ivp`` methods; LSODA (stiffness-switching) is the
default because the string-tube models are stiff (natural frequencies near 1000 rad/s).

The result holds every state and observer, every bond's effort, flow and power, each storage
element's energy and the model's named outputs.
"""

from __future__ import annotations

import csv
import io
import math
import time
import warnings
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from scipy.integrate import IntegrationWarning, cumulative_trapezoid, quad, solve_ivp

from bondstudio.core import expressions as ex
from bondstudio.core.diagnostics import Diagnostic, ModelError
from bondstudio.model.document import ModelDocument
from bondstudio.pipeline.analysis import Analysis, analyze, flattened
from bondstudio.pipeline.compiler import LoopSolveError, TimeBudgetExceeded, rhs_calls
from bondstudio.pipeline.equations import EquationSystem


@dataclass(frozen=True)
class Integrator:
    name: str
    description: str
    stiff: bool


INTEGRATORS: dict[str, Integrator] = {
    i.name: i
    for i in [
        Integrator("LSODA", "Adams/BDF with automatic stiffness detection (default)", True),
        Integrator("Radau", "implicit Runge-Kutta of order 5, for stiff models", True),
        Integrator("BDF", "backward differentiation formulas, for stiff models", True),
        Integrator("RK45", "explicit Runge-Kutta 5(4), for non-stiff models", False),
        Integrator("DOP853", "explicit Runge-Kutta of order 8, for smooth non-stiff models", False),
    ]
}

MAX_POINTS = 1_000_000
#: The shortest output interval (``t_end / (points - 1)``) a run may ask for, in seconds: a
#: femtosecond, far below any mechanism's or circuit's time scale. Below it the output times
#: stop being distinct (``t_end = 5e-324``: "t_eval not properly sorted") and LSODA, given a
#: span of 1e-200 s, spun until the time budget.
MIN_INTERVAL = 1e-15


class SimulationError(ModelError):
    """The integration itself failed (the model is valid)."""


class SimulationTimeout(SimulationError):
    """The simulation ran past its wall-clock budget and was stopped."""


@dataclass
class Result:
    """Time series of one simulation, by name."""

    t: np.ndarray
    series: dict[str, np.ndarray]
    #: Column order of the CSV: states, observers, outputs, then each bond's e and f.
    columns: list[str]
    stats: dict[str, Any]
    #: For the power balance: element id -> (category, [(bond, inward)]).
    ports: dict[str, tuple[str, list[tuple[str, bool]]]] = field(repr=False, default_factory=dict)

    def __getitem__(self, name: str) -> np.ndarray:
        try:
            return self.series[name]
        except KeyError:
            raise KeyError(f"no series {name!r}; there are: {', '.join(self.series)}") from None

    @property
    def names(self) -> list[str]:
        return list(self.series)

    def to_dict(self, names: list[str] | None = None) -> dict[str, Any]:
        chosen = self.series if names is None else {n: self[n] for n in names}
        return {
            "t": self.t.tolist(),
            "series": {k: _json_floats(v) for k, v in chosen.items()},
            "stats": self.stats,
        }

    def to_csv(self) -> str:
        buf = io.StringIO()
        writer = csv.writer(buf, lineterminator="\n")
        writer.writerow(["t", *self.columns])
        cols = [self.t] + [self.series[c] for c in self.columns]
        for row in np.column_stack(cols):
            writer.writerow([repr(float(v)) for v in row])
        return buf.getvalue()


def _json_floats(a: np.ndarray) -> list[float | None]:
    if np.all(np.isfinite(a)):
        return a.tolist()
    return [float(v) if math.isfinite(v) else None for v in a.tolist()]


def parameter_values(
    doc: ModelDocument, names: list[str], overrides: dict[str, float] | None = None
) -> dict[str, float]:
    """The value of every parameter: overrides first, then numbers, then expressions of others."""
    overrides = dict(overrides or {})
    problems = []
    for name, value in overrides.items():
        if name not in doc.parameters:
            known = ", ".join(doc.parameters) or "none"
            problems.append(
                Diagnostic(
                    "unknown-parameter",
                    f"parameters.{name}: the model has no parameter {name!r} (it has: {known})",
                    field=f"parameters.{name}",
                )
            )
        elif (
            isinstance(value, bool)
            or not isinstance(value, (int, float, np.integer, np.floating))
            or not math.isfinite(value)
        ):
            problems.append(
                Diagnostic(
                    "bad-value", f"parameters.{name}: {value!r} is not a finite number", field=f"parameters.{name}"
                )
            )
    if problems:
        raise ModelError(problems)
    values: dict[str, float] = {}
    visiting: set[str] = set()

    def value_of(name: str) -> float:
        if name in values:
            return values[name]
        if name in overrides:
            values[name] = float(overrides[name])
            return values[name]
        raw = doc.parameters[name].value
        if isinstance(raw, (int, float)):
            values[name] = float(raw)
            return values[name]
        if name in visiting:
            raise ModelError(
                [
                    Diagnostic(
                        "parameter-cycle",
                        f"parameters.{name}: defined in terms of itself",
                        field=f"parameters.{name}.value",
                    )
                ]
            )
        visiting.add(name)
        try:
            tree = ex.parse(raw)
        except ex.ExpressionError as exc:
            raise ModelError(
                [Diagnostic("bad-expression", f"parameters.{name}.value: {exc}", field=f"parameters.{name}.value")]
            ) from None

        def rep(n):
            if isinstance(n, ex.Name):
                if n.name not in doc.parameters:
                    raise ModelError(
                        [
                            Diagnostic(
                                "unknown-name",
                                f"parameters.{name}.value: {n.name!r} is not a parameter",
                                field=f"parameters.{name}.value",
                            )
                        ]
                    )
                return ex.Var(n.name)
            return None

        try:
            v = ex.evaluate(ex.substitute(tree, rep), value_of)
        except (ArithmeticError, ValueError) as exc:
            raise ModelError(
                [Diagnostic("bad-value", f"parameters.{name}.value: {exc}", field=f"parameters.{name}.value")]
            ) from None
        visiting.discard(name)
        if not math.isfinite(v):
            raise ModelError(
                [
                    Diagnostic(
                        "bad-value",
                        f"parameters.{name}.value: its value is {v!r}, not a finite number",
                        field=f"parameters.{name}.value",
                        hint="check the parameters it is computed from",
                    )
                ]
            )
        values[name] = float(v)
        return values[name]

    return {n: value_of(n) for n in names}


def _settings_error(field_name: str, message: str, hint: str | None = None) -> ModelError:
    return ModelError([Diagnostic("bad-setting", f"{field_name}: {message}", field=field_name, hint=hint)])


def _output_times(t_end: float, points: int) -> np.ndarray:
    """The output times, evenly spaced from 0 to ``t_end``; a span too short for them to be
    distinct and increasing is refused, naming ``t_end``."""
    interval = float(t_end) / (points - 1)
    t_eval = np.linspace(0.0, float(t_end), points)
    if not interval >= MIN_INTERVAL or not np.all(np.diff(t_eval) > 0):
        raise _settings_error(
            "t_end",
            f"{t_end!r} s is too short for {points} output points: they would be less than {MIN_INTERVAL:g} s apart",
            hint=f"simulate at least {MIN_INTERVAL * (points - 1):g} s, or ask for fewer points",
        )
    return t_eval


def default_max_step(t_end: float, points: int) -> float:
    """The largest step an integrator takes when the run does not set ``max_step``: the output
    interval. Without it a switching law can go unseen: a diode (``e/R if e > 0 else 0``) that
    is off at t = 0 gives a zero right-hand side there, and LSODA stepped over the whole span,
    returning the initial charge at every output time.

    Its cost, measured by ``bench/engine_bench.py 6`` (best of 3, against no limit): on the
    library models with their own settings (LSODA) 1.0-3.1x the time, median 1.7x (the
    string-tube models 30-100 ms -> 90-150 ms, 1.0-1.6x the calls); the two-link finger 1.2-1.3x
    with Radau (fewer calls: 4,971 against 6,659) and 0.84x with BDF."""
    return float(t_end) / (points - 1)


def _few_steps_warning(calls: int, points: int, max_step: float) -> Diagnostic | None:
    """A warning when the integrator called the model fewer times than there are output
    intervals: it took fewer steps still, and may have stepped over a change of the inputs or a
    switching law (the output times between its steps are interpolated)."""
    if calls >= points - 1:
        return None
    return Diagnostic(
        "few-steps",
        f"the integrator evaluated the model only {calls} times for {points} output times "
        f"(max_step {max_step:g} s): it may have stepped over a switch or a short input",
        severity="warning",
        field="max_step",
        hint="set max_step to the output interval or less (the default when none is given)",
    )


def _check_finite(system: EquationSystem, t: np.ndarray, y: np.ndarray) -> None:
    """A state that became infinite or NaN is a failed run, named, never a result of nulls."""
    bad = ~np.isfinite(y)
    if not bad.any():
        return
    row, col = np.argwhere(bad)[np.argmin(np.argwhere(bad)[:, 1])]
    name = system.states[row].name
    raise SimulationError(
        [
            Diagnostic(
                "not-finite",
                f"the state {name} became {y[row, col]!r} at t = {t[col]:.6g}",
                hint="check the laws and parameters for a value that grows without bound, or divides by zero",
            )
        ]
    )


def simulate(
    doc: ModelDocument,
    parameters: dict[str, float] | None = None,
    t_end: float | None = None,
    points: int | None = None,
    method: str | None = None,
    rtol: float | None = None,
    atol: float | None = None,
    max_step: float | None = None,
    time_budget: float | None = None,
    analysis: Analysis | None = None,
    energy: bool = False,
) -> Result:
    """Simulate a model with optional parameter overrides; settings default to the document's.

    With ``energy`` the solver also integrates the energy through every source, resistor and
    NCTF (series ``ID.W``), which makes ``energy_balance`` exact to the solver's tolerance.

    Raises ModelError for an invalid model or bad settings, SimulationError when the integrator
    fails, SimulationTimeout past ``time_budget`` seconds of wall-clock time.
    """
    sim = doc.simulation
    t_end = sim.t_end if t_end is None else t_end
    points = sim.points if points is None else points
    method = sim.method if method is None else method
    rtol = sim.rtol if rtol is None else rtol
    atol = sim.atol if atol is None else atol
    max_step = sim.max_step if max_step is None else max_step
    if not (isinstance(t_end, (int, float, np.integer, np.floating)) and math.isfinite(t_end) and t_end > 0):
        raise _settings_error("t_end", f"must be a positive number, got {t_end!r}")
    if not (isinstance(points, (int, np.integer)) and 2 <= points <= MAX_POINTS):
        raise _settings_error("points", f"must be a whole number from 2 to {MAX_POINTS}, got {points!r}")
    points = int(points)  # (numpy integers from a script's loop are whole numbers too)
    if method not in INTEGRATORS:
        raise _settings_error("method", f"unknown integrator {method!r}; use one of {', '.join(INTEGRATORS)}")
    for name, v in (("rtol", rtol), ("atol", atol)):
        if not (math.isfinite(v) and v > 0):
            raise _settings_error(name, f"must be a positive number, got {v!r}")
    if max_step is not None and not (max_step > 0):
        raise _settings_error("max_step", f"must be positive, got {max_step!r}")
    t_eval = _output_times(t_end, points)
    step = default_max_step(t_end, points) if max_step is None else float(max_step)

    analysis = analysis or analyze(doc, energy=energy)
    analysis.raise_for_errors()
    system, compiled = analysis.system, analysis.compiled
    values = parameter_values(flattened(doc).document, system.parameters, parameters)
    p = tuple(values[n] for n in system.parameters)

    def lookup(key: str) -> float:
        return values[key[4:]]

    try:
        x0 = np.array([ex.evaluate(st.initial, lookup) for st in system.states], dtype=float)
    except (ArithmeticError, ValueError) as exc:
        raise ModelError([Diagnostic("bad-initial", f"initial value: {exc}")]) from None
    start = time.perf_counter()
    deadline = start + time_budget if time_budget else math.inf
    rhs, _ = compiled.make(p, deadline)
    counts: dict[str, Any] = {"nfev_scipy": 0, "njev": 0, "nlu": 0}
    notes: list[Diagnostic] = []
    try:
        if system.states:
            y, counts, notes = _integrate(rhs, system, method, t_eval, x0, rtol, atol, step)
            nfev = rhs_calls(rhs) if hasattr(rhs, "calls") else counts["nfev_scipy"]
        else:
            y, nfev = np.zeros((0, points)), 0
    except TimeBudgetExceeded:
        raise SimulationTimeout(
            [
                Diagnostic(
                    "time-budget",
                    f"the simulation ran past its budget of {time_budget:g} s and was stopped",
                    hint="shorten t_end, loosen the tolerances or choose a stiff method (LSODA, Radau, BDF)",
                )
            ]
        ) from None
    except LoopSolveError as exc:
        raise SimulationError(
            [Diagnostic("loop-failed", f"algebraic loop: {exc}", hint="add a storage element to break the loop")]
        ) from None
    except (OverflowError, ZeroDivisionError, ValueError) as exc:
        raise SimulationError(
            [
                Diagnostic(
                    "arithmetic",
                    f"arithmetic error while integrating: {exc}",
                    hint="check the laws and parameters for divisions by zero or domains (log, sqrt)",
                )
            ]
        ) from None
    integrate_seconds = time.perf_counter() - start
    try:  # (models whose loops are not on the states' path meet them only here)
        with np.errstate(all="ignore"):
            values_at = compiled.evaluate(p, t_eval, y)
    except LoopSolveError as exc:
        raise SimulationError(
            [Diagnostic("loop-failed", f"algebraic loop: {exc}", hint="add a storage element to break the loop")]
        ) from None
    except (OverflowError, ZeroDivisionError, ValueError) as exc:
        raise SimulationError(
            [
                Diagnostic(
                    "arithmetic",
                    f"arithmetic error while evaluating the outputs: {exc}",
                    hint="check the laws and parameters for divisions by zero or domains (log, sqrt)",
                )
            ]
        ) from None
    # a variable that is just a parameter (an Se of effort "V") is aliased to it: give it a series
    values_at.update({"par:" + n: np.full_like(t_eval, v) for n, v in values.items()})
    few = _few_steps_warning(nfev, points, step) if system.states else None
    notes += [few] if few else []
    return _result(
        analysis,
        t_eval,
        y,
        values_at,
        {
            "method": method,
            "nfev": nfev,
            **counts,
            "seconds": integrate_seconds,
            "points": points,
            "t_end": float(t_end),
            "max_step": step if math.isfinite(step) else None,
            "warnings": [d.to_dict() for d in notes],
        },
    )


def _solve(
    rhs, system: EquationSystem, method: str, t_eval: np.ndarray, x0: np.ndarray, rtol: float, atol: float, step: float
):
    sol = solve_ivp(
        rhs,
        (0.0, float(t_eval[-1])),
        x0,
        method=method,
        t_eval=t_eval,
        rtol=rtol,
        atol=atol,
        max_step=step,
        **_jacobian_options(system, method),
    )
    if not sol.success:
        raise SimulationError(
            [
                Diagnostic(
                    "integration-failed",
                    f"the integrator {method} stopped at t = {sol.t[-1] if len(sol.t) else 0:.6g}: {sol.message}",
                    hint="try another method, a smaller max_step or looser tolerances",
                )
            ]
        )
    return sol


def _integrate(
    rhs, system: EquationSystem, method: str, t_eval: np.ndarray, x0: np.ndarray, rtol: float, atol: float, step: float
) -> tuple[np.ndarray, dict[str, Any], list[Diagnostic]]:
    """The states at the output times, scipy's counts and any warning.

    LSODA turns a state that decays through the smallest floats (below 1e-308) into NaN while
    reporting success (a joint stopped by tanh friction, with the step capped at the output
    interval: scipy 1.x's Fortran code divides 0 by 0). Such a run is repeated with BDF, the
    same family of stiff formulas, and says so; a model that itself goes to infinity fails on
    both and is reported (``not-finite``)."""
    sol = _solve(rhs, system, method, t_eval, x0, rtol, atol, step)
    notes: list[Diagnostic] = []
    if method == "LSODA" and not np.all(np.isfinite(sol.y)):
        notes.append(
            Diagnostic(
                "integrator-fallback",
                "LSODA lost the solution (NaN) as a state decayed below the smallest float; "
                "the run was repeated with BDF",
                severity="warning",
                field="method",
                hint="choose BDF or Radau for this model",
            )
        )
        sol = _solve(rhs, system, "BDF", t_eval, x0, rtol, atol, step)
    _check_finite(system, t_eval, sol.y)
    counts = {
        "nfev_scipy": int(sol.nfev),
        "njev": int(sol.njev),
        "nlu": int(sol.nlu),
        "solved_by": "BDF" if notes else method,
    }
    return sol.y, counts, notes


#: Integrators that estimate their Jacobian by finite differences column by column and accept
#: its sparsity pattern (LSODA takes only a band; the explicit ones need no Jacobian).
_SPARSE_JACOBIAN = frozenset({"Radau", "BDF"})


#: With a sparsity pattern the integrators also factor the Jacobian as a sparse matrix, which
#: only pays on large, sparse systems: on chains of mass-spring cells (non-stiff, 2 s) Radau and
#: BDF ran 1.1-1.3x faster at 100 states, 2.6x at 400 and 12-21x at 800; the two-link finger
#: (44 states, 37% filled) ran 1.6x slower with it (``bench/engine_bench.py`` prints the ratios).
SPARSE_JACOBIAN_MIN_STATES = 40
SPARSE_JACOBIAN_MAX_FILL = 0.1


def _jacobian_options(system: EquationSystem, method: str) -> dict[str, Any]:
    """``jac_sparsity`` for the integrators that use it, on systems large and sparse enough."""
    n = len(system.states)
    if method not in _SPARSE_JACOBIAN or n < SPARSE_JACOBIAN_MIN_STATES:
        return {}
    pattern = system.jacobian_sparsity
    return {"jac_sparsity": pattern} if pattern.nnz <= SPARSE_JACOBIAN_MAX_FILL * n * n else {}


def _initial_energy(system: EquationSystem, element: str, get: Callable[[str], np.ndarray]) -> float:
    """A nonlinear storage element's energy at t = 0: its law integrated over its state from 0
    (``E(q0) = integral of e(q) dq`` for a C, of ``f(p) dp`` for an I), so that ``ID.E`` is
    absolute, like a linear element's. 0 when the law involves more than its state and the
    parameters (time, other elements) or cannot be integrated from 0 (a singular law)."""
    law = system.energy_laws.get(element)
    if law is None:
        return 0.0
    x = "x:" + element
    x0 = float(get(x)[0])
    if x0 == 0.0:
        return 0.0

    def integrand(s: float) -> float:
        return ex.evaluate(law, lambda key: s if key == x else float(get(key)[0]))

    try:
        with warnings.catch_warnings():
            warnings.simplefilter("error", IntegrationWarning)
            value, _ = quad(integrand, 0.0, x0, limit=200, epsabs=0.0, epsrel=1e-12)
    except (IntegrationWarning, ArithmeticError, ValueError):
        return 0.0
    return float(value) if math.isfinite(value) else 0.0


def _result(analysis: Analysis, t: np.ndarray, y: np.ndarray, values: dict[str, np.ndarray], stats: dict) -> Result:
    system = analysis.system
    graph = analysis.graph

    def get(key: str) -> np.ndarray:
        key = system.key_of(key)
        if key in values:
            return values[key]
        if key == "t":
            return t
        for i, st in enumerate(system.states):
            if st.key == key:
                return y[i]
        raise KeyError(key)

    series: dict[str, np.ndarray] = {}
    columns: list[str] = []
    for i, st in enumerate(system.states):
        series[st.name] = y[i]
        columns.append(st.name)
    for name, key in system.outputs.items():
        series[name] = get(key)
        columns.append(name)
    for bond in graph.bonds:
        e, f = get("e:" + bond), get("f:" + bond)
        series[f"{bond}.e"] = e
        series[f"{bond}.f"] = f
        series[f"{bond}.P"] = e * f
        columns += [f"{bond}.e", f"{bond}.f"]
    ports: dict[str, tuple[str, list[tuple[str, bool]]]] = {}
    for el in graph.elements.values():
        if el.type.is_junction:
            continue
        ports[el.id] = (el.type.category, [(a.bond, a.inward) for a in el.attachments])
        if el.type.category == "storage":
            key = system.energies.get(el.id)
            if key is not None:
                series[f"{el.id}.E"] = get(key)
                continue
            # a nonlinear law: the energy at the start, then what its bond brought in since
            start = _initial_energy(system, el.id, get)
            if f"{el.id}.W" in series:  # integrated by the solver (energy=True)
                series[f"{el.id}.E"] = start + series[f"{el.id}.W"]
            else:
                a = el.bond
                power_in = series[f"{a.bond}.P"] * (1.0 if a.inward else -1.0)
                series[f"{el.id}.E"] = start + cumulative_trapezoid(power_in, t, initial=0.0)
    return Result(t, series, columns, stats, ports)
