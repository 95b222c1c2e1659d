"""Simulation: compiled system + parameter values + settings -> time series.

``simulate`` checks the settings, works out the parameter values and the initial state, and
dispatches to the chosen entry of the integrator registry (:mod:`bondstudio.solving.integrators`:
each entry carries its ``solve`` and its capabilities, such as a Jacobian sparsity pattern or the
entry to repeat a run with when it loses the solution); the states it returns are made into a
:class:`~bondstudio.solving.result.Result` (:mod:`bondstudio.solving.result`).
"""

from __future__ import annotations

import functools
import math
import time
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from bondstudio.core import budget
from bondstudio.core import expressions as ex
from bondstudio.core.budget import Deadline
from bondstudio.core.diagnostics import Diagnostic, ModelError
from bondstudio.model.document import ModelDocument
from bondstudio.model.settings import SETTINGS, IntegratorName, Simulation
from bondstudio.pipeline import native, tables, watching
from bondstudio.pipeline.analysis import Analysis, analyze, flattened
from bondstudio.pipeline.compiler import LoopSolveError, rhs_calls
from bondstudio.pipeline.equations import EquationSystem
from bondstudio.pipeline.jacobian import Jacobian
from bondstudio.pipeline.switching import Relation, describe
from bondstudio.solving import impacts, teaching
from bondstudio.solving.events import (
    CHATTER_EVENTS,
    CHATTER_WINDOW,
    Held,
    SimulationError,
    Stopped,
    Trajectory,
    integrate,
)
from bondstudio.solving.integrators import INTEGRATORS, Integrator, analytic_jacobian, solver_maker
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
#: Events listed in a result at most (``event_count`` says how many there were).
MAX_LISTED_EVENTS = 1000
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
    following = _following(doc) if overrides else set()
    problems += [_follows_data(doc, name) for name in overrides if name in following]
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
            if isinstance(n, ex.Ref) and n.owner in doc.datasets:  # following data: its value at t = 0
                return ex.Num(_column_at_start(doc, n.owner, n.attr, name))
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


def _following(doc: ModelDocument) -> set[str]:
    """The parameters whose expression reads a measured column (``NAME.COLUMN``), directly or
    through other parameters."""
    if not doc.datasets:
        return set()
    reads: dict[str, set[str]] = {}
    following: set[str] = set()
    for name, parameter in doc.parameters.items():
        if not isinstance(parameter.value, str):
            continue
        try:
            found = ex.names(ex.parse(parameter.value))
        except ex.ExpressionError:
            continue
        reads[name] = {n.name for n in found if isinstance(n, ex.Name)}
        if any(isinstance(n, ex.Ref) and n.owner in doc.datasets for n in found):
            following.add(name)
    grown = True
    while grown:
        more = {n for n, r in reads.items() if n not in following and r & following}
        following |= more
        grown = bool(more)
    return following


def _follows_data(doc: ModelDocument, name: str) -> Diagnostic:
    return Diagnostic(
        "follows-data",
        f"parameters.{name}: it follows a measured column in time, so it cannot be set",
        field=f"parameters.{name}",
        hint="set the parameters its expression reads, or change the data set",
    )


def _column_at_start(doc: ModelDocument, dataset: str, column: str, name: str) -> float:
    """A column's value at t = 0, as a parameter that follows it is shown and starts."""
    table = doc.datasets[dataset]
    if column not in table.columns:
        raise ModelError(
            [
                Diagnostic(
                    "unknown-name",
                    f"parameters.{name}.value: data set {dataset} has no column {column!r}",
                    field=f"parameters.{name}.value",
                )
            ]
        )
    return tables.Table.of(dataset, table, column).scalar()(0.0)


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
    if INTEGRATORS[method].fixed_step and settings.max_step is not None and not math.isfinite(settings.max_step):
        raise _settings_error(
            "max_step",
            f"{method} takes a fixed step of max_step: it must be finite, got {settings.max_step!r}",
            hint="leave max_step out to step by the output interval",
        )


def _output_times(t_end: float, points: int) -> np.ndarray:
    """The output times, evenly spaced from 0 to ``t_end``; a span too short for them to be
    distinct and increasing is refused, naming ``t_end`` (made and checked once per span and
    count: a slider pull asks for the same ones again; each run gets its own copy)."""
    return _checked_output_times(float(t_end), int(points)).copy()


@functools.lru_cache(maxsize=64)
def _checked_output_times(t_end: float, points: int) -> np.ndarray:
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
    tables.check_span(system.tables.values(), float(t_end))
    values = parameter_values(flattened(doc).document, system.parameters, parameters)
    p = tuple(values[n] for n in system.parameters)

    def lookup(key: str) -> float:
        return values[key[4:]]

    try:
        x0 = np.array([ex.evaluate(st.initial, lookup) for st in system.states], dtype=float)
    except (ArithmeticError, ValueError) as exc:
        raise ModelError([Diagnostic("bad-initial", f"initial value: {exc}")]) from None
    start = time.perf_counter()
    deadline = _deadline(start + time_budget if time_budget else math.inf)
    stopped_at: float | None = None
    try:
        if system.states:
            run = _integrate(compiled, p, deadline, system, INTEGRATORS[method], t_eval, x0, rtol, atol, step)
        else:
            run = Run(Trajectory(np.zeros((0, points)), points))
    except _StoppedRun as exc:
        if not _cancelled(deadline):
            raise _timeout(time_budget) from None
        run = exc.run  # the work was stopped: what was reached is the (partial) result
        stopped_at = run.trajectory.t
    except LoopSolveError as exc:
        raise SimulationError(
            [Diagnostic("loop-failed", f"algebraic loop: {exc}", hint="add a storage element to break the loop")]
        ) from None
    except (OverflowError, ZeroDivisionError, ValueError) as exc:
        raise SimulationError([_arithmetic(f"arithmetic error while integrating: {exc}")]) from None
    trajectory = run.trajectory
    y, counts, notes = trajectory.y[:, : trajectory.reached], run.counts, run.notes
    if INTEGRATORS[method].fixed_step and system.states:
        notes += _stability(compiled, p, system, method, x0, step)
    t_eval = t_eval[: trajectory.reached]
    nfev = run.nfev
    integrate_seconds = time.perf_counter() - start
    inputs = run.stops.series(t_eval, y) if run.stops is not None else None  # (the stops' efforts)
    try:  # (models whose loops are not on the states' path meet them only here)
        with np.errstate(all="ignore"):
            values_at = compiled.evaluate(p, t_eval, y, inputs)
    except LoopSolveError as exc:
        raise SimulationError(
            [Diagnostic("loop-failed", f"algebraic loop: {exc}", hint="add a storage element to break the loop")]
        ) from None
    except (OverflowError, ZeroDivisionError, ValueError) as exc:
        raise SimulationError([_arithmetic(f"arithmetic error while evaluating the outputs: {exc}")]) from None
    values_at.update(_stop_efforts(compiled, t_eval, inputs))
    # a variable that is just a parameter (an Se of effort "V") is aliased to it: give it a series
    values_at.update({"par:" + n: np.full(len(t_eval), v) for n, v in values.items()})  # (float v: float64)
    few = _few_steps_warning(nfev, points, step) if system.states and stopped_at is None else None
    notes += [few] if few else []
    result = build_result(
        analysis,
        t_eval,
        y,
        values_at,
        {
            "method": method,
            "nfev": nfev,
            **counts,
            "seconds": integrate_seconds,
            "points": len(t_eval),
            "t_end": float(t_end),
            "max_step": step if math.isfinite(step) else None,
            "warnings": [d.to_dict() for d in notes],
            "events": run.events,
            "event_count": len(trajectory.events),
            "partial": stopped_at is not None,
            "stopped_at": stopped_at,
        },
    )
    if run.stops is not None:
        _stop_losses(result, compiled, run.stops)
    return result


def _stop_losses(result: Result, compiled, stops: impacts.Stops) -> None:
    """Each Stop's part in the energy balance: the energy its impacts took (``ID.W``, a step at
    each impact: ``(1 - e^2) / 2`` of the kinetic energy of the relative motion), as a dissipator's."""
    for key, absorbed in zip(compiled.inputs, stops.absorbed(result.t)):
        element = key.partition(":")[2]
        result.series[f"{element}.W"] = absorbed
        result.ports[element] = ("resistor", result.ports[element][1])


@dataclass
class Run:
    """What one integration gave: the trajectory, counts, warnings and the events as listed."""

    trajectory: Trajectory
    counts: dict[str, Any] = field(default_factory=lambda: {"nfev_scipy": 0, "njev": 0, "nlu": 0})
    notes: list[Diagnostic] = field(default_factory=list)
    events: list[dict[str, Any]] = field(default_factory=list)
    nfev: int = 0
    #: The run's end stops (their rests give their efforts' series), None without any.
    stops: impacts.Stops | None = None


class _StoppedRun(Stopped):
    def __init__(self, run: Run):
        super().__init__(run.trajectory)
        self.run = run


def _integrate(
    compiled, p, deadline, system: EquationSystem, integrator: Integrator, t_eval, x0, rtol, atol, step
) -> Run:
    """The states at the output times, the integrator's counts, any warning and the events.

    A system whose laws switch is integrated with its relations held and its events located
    (:mod:`bondstudio.solving.events`); when holding a branch beyond its surface fails (a
    ``sqrt`` of what only the other branch keeps positive) it is integrated as written instead,
    and says so. An entry with a ``nan_fallback`` that returns NaN states while reporting success
    is repeated with that entry, and says so. LSODA does this as a state decays through the
    smallest floats (below 1e-308: a joint stopped by tanh friction, with the step capped at the
    output interval; scipy 1.x's Fortran code divides 0 by 0), and is repeated with BDF, the same
    family of stiff formulas. A model that itself goes to infinity fails on both and is reported
    (``not-finite``)."""
    notes: list[Diagnostic] = []
    run = _attempt(compiled, p, deadline, system, integrator, t_eval, x0, rtol, atol, step, notes)
    if integrator.nan_fallback and not np.all(np.isfinite(run.trajectory.y[:, : run.trajectory.reached])):
        fallback = INTEGRATORS[integrator.nan_fallback]
        notes.append(_fallback_warning(integrator, fallback))
        run = _attempt(compiled, p, deadline, system, fallback, t_eval, x0, rtol, atol, step, notes)
    _check_finite(system, t_eval, run.trajectory.y[:, : run.trajectory.reached])
    run.notes = notes + run.notes
    return run


def _attempt(compiled, p, deadline, system, integrator, t_eval, x0, rtol, atol, step, notes) -> Run:
    """One integration with one entry (held relations first, as written if holding them fails)."""
    switching = compiled.switching
    if switching is not None:
        modes = native.Modes([0.0] * len(switching.relations))  # (mirrored for the native code)
        rhs, _, surfaces = compiled.make_switched(p, deadline, modes, compiled=True)
        held = Held(surfaces, modes, switching.relations, _watcher(compiled, p, deadline, modes, rhs))
        stops = impacts.stops_of(compiled, p, rhs, float(t_eval[-1]), rtol, atol)
        jac = _jacobian(integrator, compiled, p, rhs, modes)  # (of the current modes)
        try:
            return _run(rhs, held, system, integrator, t_eval, x0, rtol, atol, step, stops, jac)
        except (OverflowError, ZeroDivisionError, ValueError, LoopSolveError) as exc:
            notes.append(_unheld_warning(exc))
    rhs, _ = compiled.make(p, deadline, compiled=True)
    stops = impacts.stops_of(compiled, p, rhs, float(t_eval[-1]), rtol, atol)
    jac = _jacobian(integrator, compiled, p, rhs)
    return _run(rhs, None, system, integrator, t_eval, x0, rtol, atol, step, stops, jac)


#: LSODA with the native right-hand side may difference its own Jacobian on systems of at most
#: this many states: n calls of machine code cost less than the analytic Jacobian's Python (the
#: string tube's slider path 1.18x -> 1.09x the hand-written RHS at load 17). Off (0): its steps
#: then differ from the Python code's, so the same request would answer other last digits once
#: the topology's compile finished (a Reset after slider pulls did not give back the plot it
#: started from); with the analytic Jacobian both take the very same steps.
NATIVE_DIFFERENCES_MAX_STATES = 0


def _jacobian(integrator: Integrator, compiled, p, rhs, modes: list[float] | None = None) -> Jacobian | None:
    """The analytic Jacobian the entry is given (None: it differences its own, or needs none)."""
    if (
        integrator.name == "LSODA"
        and getattr(rhs, "form", None) == "native"
        and len(compiled.system.states) <= NATIVE_DIFFERENCES_MAX_STATES
    ):
        return None
    return analytic_jacobian(integrator, compiled, p, rhs, modes)


def _watcher(compiled, p, deadline, modes: list[float], rhs):
    """The maker of the switched right-hand side that watches its surfaces (LSODA's interval
    mode), counting its calls with ``rhs``'s."""

    def watcher(sides: list[float], margins: list[float], flag: list[int], before) -> Any:
        return watching.make_watched(compiled, p, deadline, modes, rhs.calls, sides, margins, flag, before)

    return watcher if hasattr(rhs, "calls") else None


def _run(rhs, held: Held | None, system, integrator, t_eval, x0, rtol, atol, step, stops=None, jac=None) -> Run:
    new = solver_maker(integrator, system, float(t_eval[-1]), rtol, atol, step, (rhs, jac) if jac else None)
    try:
        trajectory = integrate(new, rhs, x0, t_eval, held, _breaks(system, float(t_eval[-1])), stops)
    except Stopped as exc:
        raise _StoppedRun(_finish(exc.trajectory, rhs, held, system, integrator, stops, jac)) from None
    return _finish(trajectory, rhs, held, system, integrator, stops, jac)


def _breaks(system: EquationSystem, t_end: float) -> list[float]:
    """The instants not to step over: the sample times of the measured columns the laws read."""
    return tables.breaks(system.tables.values(), t_end)


def _finish(
    trajectory: Trajectory,
    rhs,
    held: Held | None,
    system,
    integrator: Integrator,
    stops: impacts.Stops | None = None,
    jac: Jacobian | None = None,
) -> Run:
    run = Run(trajectory)
    run.nfev = rhs_calls(rhs) if hasattr(rhs, "calls") else trajectory.nfev
    run.counts = {
        "rhs": getattr(rhs, "form", "python"),  # (which right-hand side ran: native, sparse or python)
        "nfev_scipy": trajectory.nfev,
        "njev": trajectory.njev,
        "nlu": trajectory.nlu,
        "solved_by": integrator.name,
        **_jacobian_counts(trajectory, run.nfev, system, integrator, jac),
    }
    texts = _relation_texts(system, held.relations) if held is not None else []
    run.events = [_listed(e, held, texts, stops) for e in trajectory.events[:MAX_LISTED_EVENTS]]
    if held is not None:
        run.notes += [_chattering_warning(held.relations[k], texts[k], t) for k, t in trajectory.chattering]
        run.notes += [_sliding_note(held.relations[k], texts[k], t) for k, t in trajectory.slid]
    if stops is not None:
        run.notes += stops.notes()
        run.stops = stops
    return run


def _jacobian_counts(
    trajectory: Trajectory, nfev: int, system, integrator: Integrator, jac: Jacobian | None
) -> dict[str, Any]:
    """How the run's Jacobians were made: ``jacobian`` ("analytic", "finite-differences" or None
    for an explicit method), ``jacobian_evaluations`` (the analytic ones, counted as made) and
    ``nfev_jacobian``, the right-hand-side calls spent on Jacobians (part of ``nfev``, which counts
    every call): n + 1 for each analytic evaluation answered by differences (a law without a
    derivative there); with finite differences LSODA's n a Jacobian (its own count includes
    them), Radau's and BDF's the calls outside scipy's count (its difference columns, and an end
    stop's own calls)."""
    if jac is not None:
        return {
            "jacobian": "analytic" if jac.analytic else "finite-differences",
            "jacobian_evaluations": jac.calls,
            "nfev_jacobian": jac.fallbacks * (len(system.states) + 1),
        }
    if not integrator.jacobian:
        return {"jacobian": None, "jacobian_evaluations": 0, "nfev_jacobian": 0}
    if integrator.sparsity:  # (scipy's count leaves the difference columns out)
        spent = max(0, nfev - trajectory.nfev)
    else:
        spent = trajectory.njev * len(system.states)
    return {"jacobian": "finite-differences", "jacobian_evaluations": 0, "nfev_jacobian": spent}


def _listed(e, held: Held | None, texts: list[str], stops: impacts.Stops | None) -> dict[str, Any]:
    """An event as a result lists it: a held relation's (its element and relation text) or an end
    stop's (its element and the limit reached: ``ball_stop.q <= 0``)."""
    if e.stop >= 0 and stops is not None:
        element, text = stops.describe(e)
    else:
        assert held is not None  # (every other event is a held relation's)
        element, text = held.relations[e.relation].element, texts[e.relation]
    return {"t": e.t, "element": element, "relation": text, "now": e.now, "kind": e.kind}


def _stop_efforts(compiled, t_eval: np.ndarray, inputs: list[np.ndarray] | None) -> dict[str, np.ndarray]:
    """Each Stop's effort series (its bond's effort is aliased to it): 0 where it is free."""
    if inputs is None:
        return {key: np.zeros_like(t_eval) for key in compiled.inputs}
    return dict(zip(compiled.inputs, inputs))


#: The relations' texts of the last few systems run (by the relations' list, kept with them so an
#: id is not reused while its entry lives): a slider pull lists the same relations again.
_TEXTS: dict[int, tuple[list[Relation], list[str]]] = {}


def _relation_texts(system: EquationSystem, relations: list[Relation]) -> list[str]:
    """Each relation as the results list it (``describe``), made once per system's relations."""
    entry = _TEXTS.get(id(relations))
    if entry is not None and entry[0] is relations:
        return entry[1]
    name = _namer(system)
    texts = [describe(r, name) for r in relations]
    if len(_TEXTS) >= 64:  # (a bound, not an order: the next few are made again)
        _TEXTS.clear()
    _TEXTS[id(relations)] = (relations, texts)
    return texts


def _namer(system: EquationSystem):
    """Names of the variables a relation reads, as the equations and plots call them."""
    states = {st.key: st.name for st in system.states}

    def name(key: str) -> str:
        if key in states:
            return states[key]
        kind, _, rest = key.partition(":")
        if kind in ("e", "f"):
            return f"{rest}.{kind}"
        return rest or key

    return name


def _chattering_warning(relation: Relation, text: str, t: float) -> Diagnostic:
    where = f"the law of {relation.element!r}" if relation.element else "a law"
    return Diagnostic(
        "chattering",
        f"{where} switches ({text}) back and forth {CHATTER_EVENTS} times within "
        f"{CHATTER_WINDOW:g} of the run at t = {t:.6g} s: from there it is integrated as written",
        severity="warning",
        elements=(relation.element,) if relation.element else (),
        hint="a mass held by Coulomb friction, or a contact coming to rest, chatters: use a stick-slip "
        "element or an end stop, or a smooth law (tanh instead of sign)",
    )


#: A teaching method's stability is checked on models of up to this many states (an eigenvalue
#: problem or a few dozen: about 2.5 s at 200 states for symplectic Euler on a damped model).
STABILITY_MAX_STATES = 120


def _stability(compiled, p, system: EquationSystem, method: str, x0: np.ndarray, step: float) -> list[Diagnostic]:
    """The ``unstable-step`` warning of a fixed-step method whose step is beyond the largest
    stable one for the model linearised at its start (none when it is stable, or too large to
    check)."""
    if len(system.states) > STABILITY_MAX_STATES:
        return []
    rhs, _ = compiled.make(p)
    try:
        with np.errstate(all="ignore"):
            a = teaching.jacobian_at_start(rhs, x0)
    except (ArithmeticError, ValueError, LoopSolveError):
        return []
    kinds = [st.kind for st in system.states]
    warning = teaching.stability_warning(method, a, kinds, step, [st.name for st in system.states])
    return [warning] if warning else []


def _sliding_note(relation: Relation, text: str, t: float) -> Diagnostic:
    where = f"the law of {relation.element!r}" if relation.element else "a law"
    return Diagnostic(
        "sliding",
        f"{where} switched ({text}) back and forth at t = {t:.6g} s: from there the state slides on its "
        "switch, held there by both sides (a mass stuck by Coulomb friction), until one side lets it go",
        severity="info",
        elements=(relation.element,) if relation.element else (),
    )


def _unheld_warning(exc: Exception) -> Diagnostic:
    return Diagnostic(
        "switching-not-held",
        f"holding a law's branch past its switch failed ({exc}): the switching laws were integrated as "
        "written, so their switches are not located",
        severity="warning",
        hint="write the law so each branch is defined on both sides of its switch (where(x > 0, sqrt(abs(x)), 0))",
    )


def _deadline(at: float) -> float | Deadline:
    """The moment the right-hand side stops at, sharing the cancel flag of the work in progress
    (the Stop button, or the client gone) when there is one."""
    work = budget.current()
    return Deadline.until(at, work.cancel) if work is not None else at


def _cancelled(deadline: float | Deadline) -> bool:
    return isinstance(deadline, Deadline) and deadline.cancelled


def _timeout(time_budget: float | None) -> SimulationTimeout:
    return SimulationTimeout(
        [
            Diagnostic(
                "time-budget",
                f"the simulation ran past its budget of {time_budget:g} s and was stopped",
                hint=f"shorten t_end, loosen the tolerances or choose a stiff method ({', '.join(_stiff())})",
            )
        ]
    )


def _arithmetic(message: str) -> Diagnostic:
    return Diagnostic(
        "arithmetic", message, hint="check the laws and parameters for divisions by zero or domains (log, sqrt)"
    )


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
