"""Simulation: compiled system + parameter values + settings -> time series.

``simulate`` checks the settings, works out the parameter values and the initial state, and
dispatches to the chosen entry of the integrator registry (:mod:`bondstudio.solving.integrators`:
each entry carries its ``solve`` and its capabilities, such as a Jacobian sparsity pattern or the
entry to repeat a run with when it loses the solution); the states it returns are made into a
:class:`~bondstudio.solving.result.Result` (:mod:`bondstudio.solving.result`).
"""

from __future__ import annotations

import math
import time
from typing import Any

import numpy as np

from bondstudio.core import expressions as ex
from bondstudio.core.diagnostics import Diagnostic, ModelError
from bondstudio.model.document import ModelDocument
from bondstudio.model.settings import SETTINGS, IntegratorName, Simulation
from bondstudio.pipeline.analysis import Analysis, analyze, flattened
from bondstudio.pipeline.compiler import LoopSolveError, TimeBudgetExceeded, rhs_calls
from bondstudio.pipeline.equations import EquationSystem
from bondstudio.solving.integrators import INTEGRATORS, Integrator, SimulationError, Solution, run
from bondstudio.solving.result import Result, build_result

__all__ = [
    "INTEGRATORS",
    "MAX_POINTS",
    "MIN_INTERVAL",
    "Result",
    "SimulationError",
    "SimulationTimeout",
    "default_max_step",
    "parameter_values",
    "simulate",
]

MAX_POINTS = 1_000_000
#: The shortest output interval (``t_end / (points - 1)``) a run may ask for, in seconds: a
#: femtosecond, far below any mechanism's or circuit's time scale. Below it the output times
#: stop being distinct (``t_end = 5e-324``: "t_eval not properly sorted") and LSODA, given a
#: span of 1e-200 s, spun until the time budget.
MIN_INTERVAL = 1e-15


class SimulationTimeout(SimulationError):
    """The simulation ran past its wall-clock budget and was stopped."""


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


def check_settings(settings: Simulation) -> None:
    """Check the settings of a run (they may come from a script, unvalidated): a bad one is a
    ModelError naming it."""
    t_end, points, method = settings.t_end, settings.points, settings.method
    if not (isinstance(t_end, (int, float, np.integer, np.floating)) and math.isfinite(t_end) and t_end > 0):
        raise _settings_error("t_end", f"must be a positive number, got {t_end!r}")
    if not (isinstance(points, (int, np.integer)) and 2 <= points <= MAX_POINTS):
        raise _settings_error("points", f"must be a whole number from 2 to {MAX_POINTS}, got {points!r}")
    if method not in INTEGRATORS:
        raise _settings_error("method", f"unknown integrator {method!r}; use one of {', '.join(INTEGRATORS)}")
    for name in ("rtol", "atol"):
        v = getattr(settings, name)
        if not (math.isfinite(v) and v > 0):
            raise _settings_error(name, f"must be a positive number, got {v!r}")
    if settings.max_step is not None and not (settings.max_step > 0):
        raise _settings_error("max_step", f"must be positive, got {settings.max_step!r}")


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
    method: IntegratorName | str | None = None,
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
    given = zip(SETTINGS, (t_end, points, method, rtol, atol, max_step))
    settings = doc.simulation.overridden_by(**{k: v for k, v in given if v is not None})
    check_settings(settings)
    t_end, method, rtol, atol, max_step = (
        settings.t_end,
        settings.method,
        settings.rtol,
        settings.atol,
        settings.max_step,
    )
    points = int(settings.points)  # (numpy integers from a script's loop are whole numbers too)
    t_eval = _output_times(t_end, points)
    step = default_max_step(t_end, points) if max_step is None else float(max_step)

    analysis = analysis or analyze(doc, energy=energy)
    _, system, compiled = analysis.simulable()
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
            y, counts, notes = _integrate(rhs, system, INTEGRATORS[method], t_eval, x0, rtol, atol, step)
            nfev = rhs_calls(rhs) if hasattr(rhs, "calls") else counts["nfev_scipy"]
        else:
            y, nfev = np.zeros((0, points)), 0
    except TimeBudgetExceeded:
        raise SimulationTimeout(
            [
                Diagnostic(
                    "time-budget",
                    f"the simulation ran past its budget of {time_budget:g} s and was stopped",
                    hint=f"shorten t_end, loosen the tolerances or choose a stiff method ({', '.join(_stiff())})",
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
    return build_result(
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


def _integrate(
    rhs, system: EquationSystem, integrator: Integrator, t_eval: np.ndarray, x0: np.ndarray, rtol, atol, step
) -> tuple[np.ndarray, dict[str, Any], list[Diagnostic]]:
    """The states at the output times, the integrator's counts and any warning.

    An entry with a ``nan_fallback`` that returns NaN states while reporting success is repeated
    with that entry, and says so. LSODA does this as a state decays through the smallest floats
    (below 1e-308: a joint stopped by tanh friction, with the step capped at the output interval;
    scipy 1.x's Fortran code divides 0 by 0), and is repeated with BDF, the same family of stiff
    formulas. A model that itself goes to infinity fails on both and is reported (``not-finite``)."""
    sol = run(integrator, rhs, system, x0, t_eval, rtol, atol, step)
    notes: list[Diagnostic] = []
    solved_by = integrator
    if integrator.nan_fallback and not np.all(np.isfinite(sol.y)):
        solved_by = INTEGRATORS[integrator.nan_fallback]
        notes.append(_fallback_warning(integrator, solved_by))
        sol = run(solved_by, rhs, system, x0, t_eval, rtol, atol, step)
    _check_finite(system, t_eval, sol.y)
    return sol.y, _counts(sol, solved_by), notes


def _counts(sol: Solution, solved_by: Integrator) -> dict[str, Any]:
    return {"nfev_scipy": sol.nfev, "njev": sol.njev, "nlu": sol.nlu, "solved_by": solved_by.name}


def _fallback_warning(integrator: Integrator, fallback: Integrator) -> Diagnostic:
    return Diagnostic(
        "integrator-fallback",
        f"{integrator.name} lost the solution (NaN) as a state decayed below the smallest float; "
        f"the run was repeated with {fallback.name}",
        severity="warning",
        field="method",
        hint=f"choose {' or '.join([fallback.name, *_stiff(integrator, fallback)])} for this model",
    )


def _stiff(*leaving_out: Integrator) -> list[str]:
    """The names of the registry's stiff integrators, in its order, but for ``leaving_out``."""
    return [i.name for i in INTEGRATORS.values() if i.stiff and i not in leaving_out]
