"""Fitting parameters to measured data: which values make the model's series match the measurements.

A fit names the parameters to choose (bounds, a start, log scale where the bounds span decades),
the measured columns the model must match (each against a result series, with a weight) and the
time window. ``scipy.optimize.least_squares`` (trust-region reflective) minimises

    cost = 1/2 sum over matches and measured times in the window of (weight (simulated - measured))^2

with the compiled system analysed once: every evaluation is one re-integration. The answer is
the fitted values, the cost and each match's residual, the standard errors and correlations from
the Jacobian at the fit (``cov = s^2 (J^T J)^-1``, ``s^2 = 2 cost / (m - n)``), the fitted curves
at the measured times and, in words, any parameter the data cannot fix: one whose column of the
Jacobian is zero (it does not change the matched series), one whose standard error is as large as
its value, and pairs so correlated that only a combination of them is fixed.

Runs are simulated on a grid of output times that holds the measured times when they are evenly
spaced from 0 (the usual sampled data: the series are then read off exactly); otherwise on a fine
grid, and the series are read at the measured times by a cubic spline (see :func:`plan`). The
fit's runs take tighter tolerances than the model's own (:data:`FIT_RTOL`), so that the finite
differences of the Jacobian are differences of the parameters, not of the integrator's steps.
"""

from __future__ import annotations

import math
import threading
import time
from collections import OrderedDict
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any, cast

import numpy as np
from scipy.interpolate import CubicSpline
from scipy.optimize import least_squares

from bondstudio.core import budget
from bondstudio.core.budget import Deadline
from bondstudio.core.diagnostics import Diagnostic, ModelError
from bondstudio.model.document import ModelDocument
from bondstudio.pipeline.analysis import Analysis, analyze
from bondstudio.solving.result import Result
from bondstudio.solving.simulate import SimulationTimeout, simulate

#: Measured times (per column) a fit may take.
MAX_DATA_POINTS = 20_000
#: Output points of one of the fit's runs at most (as ``BONDSTUDIO_MAX_POINTS``).
MAX_GRID_POINTS = 20_001
#: Model evaluations (runs) of one fit at most, Jacobian columns included.
MAX_EVALUATIONS = 500
#: Bounds spanning this ratio or more (both positive) are searched in log scale by default.
LOG_RATIO = 100.0
#: The tolerances of the fit's runs at most: the Jacobian's finite differences (a step of
#: :data:`STEP` in each parameter) then stand well above the integrator's error.
FIT_RTOL = 1e-10
#: Relative step of the forward differences (of ln p in log scale, else of p). The string tube's
#: thetaP moves by only 2e-8 rad for 0.1 % of Ks1, near its integration error even at FIT_RTOL:
#: the Jacobian's Ks1 column then varied by 5.6 % from one point to the next (0.01 % apart),
#: 1.3 % at a 0.3 % step and 0.05 % at 1 %, while a 1 % step's own truncation error is about
#: 1 % of the slope (a 3 % step gave a column 0.8 % smaller), far below a standard error's use.
STEP = 1e-2
#: The optimiser stops when a step lowers the cost by less than this fraction of it: the fit is
#: then within about sqrt(FTOL m) standard errors of the optimum (0.02 for 400 points), and the
#: string tube's last three of nine iterations, each of three runs, changed nothing the answer
#: shows. XTOL likewise for a step of the parameters (in the optimiser's scale).
FTOL = 1e-6
XTOL = 1e-6
#: A correlation beyond this means the data fix only a combination of the two parameters.
CORRELATED = 0.99
#: A standard error beyond this fraction of the value means the data hardly fix the parameter.
LOOSE = 1.0


@dataclass(frozen=True)
class FitParameter:
    """A parameter to fit: its bounds, its start (default: the model's value, else the middle of
    the bounds) and whether to search it in log scale (default: bounds > 0 spanning 100x)."""

    name: str
    min: float
    max: float
    start: float | None = None
    log: bool | None = None

    def in_log(self) -> bool:
        if self.log is not None:
            return self.log
        return self.min > 0 and self.max / self.min >= LOG_RATIO


@dataclass(frozen=True)
class Match:
    """A measured column the result series must match, and the weight of its residuals."""

    series: str
    column: str
    weight: float = 1.0


@dataclass(frozen=True)
class Data:
    """Measured data: the times and the columns, each a value per time."""

    t: tuple[float, ...]
    columns: dict[str, tuple[float, ...]]


@dataclass
class Fit:
    document: ModelDocument
    parameters: list[FitParameter]
    matches: list[Match]
    data: Data
    #: Only the measured times t0 <= t <= t1 count (None: from the first, to the last).
    window: tuple[float | None, float | None] = (None, None)
    #: Other parameters held at these values in every run.
    overrides: dict[str, float] = field(default_factory=dict)
    #: Simulation settings of the runs: method, rtol, atol, max_step (default: the model's own).
    settings: dict[str, Any] = field(default_factory=dict)
    max_evaluations: int = 200


class FitStopped(Exception):
    """The fit stopped before it converged: cancelled, or past its time or evaluation budget."""

    def __init__(self, code: str, message: str):
        self.code = code
        #: The best parameters it had found (set by :func:`fit`).
        self.best: dict[str, float] | None = None
        super().__init__(message)


@dataclass
class FitResult:
    parameters: dict[str, float]
    std: dict[str, float | None]
    correlation: list[list[float | None]]
    cost: float
    rms: dict[str, float]
    evaluations: int
    iterations: int
    message: str
    success: bool
    scales: dict[str, str]
    identifiability: list[dict[str, Any]]
    curves: dict[str, Any]
    seconds: float

    def to_dict(self) -> dict[str, Any]:
        return {
            "parameters": self.parameters,
            "std": self.std,
            "correlation": self.correlation,
            "cost": self.cost,
            "rms": self.rms,
            "evaluations": self.evaluations,
            "iterations": self.iterations,
            "message": self.message,
            "success": self.success,
            "scales": self.scales,
            "identifiability": self.identifiability,
            "curves": self.curves,
            "seconds": self.seconds,
        }


# -- checks --------------------------------------------------------------------------------------


def _problem(code: str, field_name: str, message: str, hint: str | None = None) -> Diagnostic:
    return Diagnostic(code, f"{field_name}: {message}", field=field_name, hint=hint)


def _finite(v: object) -> bool:
    return isinstance(v, (int, float, np.integer, np.floating)) and not isinstance(v, bool) and math.isfinite(v)


def validate(fit: Fit, series: list[str] | None = None) -> None:
    """Refuse a fit that cannot run, naming each field at fault (``fit[1].parameter``,
    ``match[0].column``, ``data.series.x``, ...); ``series`` are the result's series names,
    when known, to check the matches against."""
    problems = _parameter_problems(fit) + _data_problems(fit.data)
    problems += _match_problems(fit, series)
    if not problems:
        problems += _window_problems(fit)
    if problems:
        raise ModelError(problems)


def _parameter_problems(fit: Fit) -> list[Diagnostic]:
    doc = fit.document
    problems = []
    if not fit.parameters:
        problems.append(_problem("bad-fit", "fit", "give one or more parameters to fit"))
    for name, value in fit.overrides.items():
        if name not in doc.parameters:
            problems.append(_problem("unknown-parameter", f"parameters.{name}", f"the model has no parameter {name!r}"))
        elif not _finite(value):
            problems.append(_problem("bad-value", f"parameters.{name}", f"{value!r} is not a finite number"))
    seen: set[str] = set()
    for i, p in enumerate(fit.parameters):
        where = f"fit[{i}]"
        if p.name not in doc.parameters:
            known = ", ".join(doc.parameters) or "none"
            problems.append(
                _problem(
                    "unknown-parameter",
                    f"{where}.parameter",
                    f"the model has no parameter {p.name!r}",
                    hint=f"parameters: {known}",
                )
            )
        elif p.name in seen:
            problems.append(_problem("bad-fit", f"{where}.parameter", f"{p.name!r} is fitted twice"))
        elif p.name in fit.overrides:
            problems.append(
                _problem("bad-fit", f"{where}.parameter", f"{p.name!r} is both fitted and held in parameters")
            )
        seen.add(p.name)
        if not _finite(p.min):
            problems.append(_problem("bad-value", f"{where}.min", f"{p.min!r} is not a finite number"))
        if not _finite(p.max):
            problems.append(_problem("bad-value", f"{where}.max", f"{p.max!r} is not a finite number"))
        if not (_finite(p.min) and _finite(p.max)):
            continue
        if not p.min < p.max:
            problems.append(_problem("bad-bounds", f"{where}.min", f"min {p.min:g} must be below max {p.max:g}"))
            continue
        if p.log and p.min <= 0:
            problems.append(
                _problem("bad-bounds", f"{where}.log", f"log scale needs min > 0, got {p.min:g}", hint="set min > 0")
            )
        if p.start is not None and (not _finite(p.start) or not p.min <= p.start <= p.max):
            problems.append(
                _problem("bad-value", f"{where}.start", f"{p.start!r} is not a number from {p.min:g} to {p.max:g}")
            )
    return problems


def _data_problems(data: Data) -> list[Diagnostic]:
    problems = []
    n = len(data.t)
    if n == 0:
        problems.append(_problem("bad-data", "data.t", "give one or more measured times"))
    if n > MAX_DATA_POINTS:
        problems.append(
            _problem("too-many-points", "data.t", f"{n} measured times are more than the limit of {MAX_DATA_POINTS}")
        )
        return problems
    t = np.asarray(data.t, dtype=float)
    if not np.all(np.isfinite(t)):
        i = int(np.argmin(np.isfinite(t)))
        problems.append(_problem("bad-data", "data.t", f"time {i} is {data.t[i]!r}, not a finite number"))
    elif n and (t[0] < 0 or np.any(np.diff(t) <= 0)):
        problems.append(
            _problem("bad-data", "data.t", "the times must be increasing, from 0 or later (runs start at t = 0)")
        )
    if not data.columns:
        problems.append(_problem("bad-data", "data.series", "give one or more measured columns"))
    for name, values in data.columns.items():
        where = f"data.series.{name}"
        if len(values) != n:
            problems.append(_problem("bad-data", where, f"{len(values)} values for {n} times"))
            continue
        v = np.asarray(values, dtype=float)
        if not np.all(np.isfinite(v)):
            i = int(np.argmin(np.isfinite(v)))
            problems.append(_problem("bad-data", where, f"value {i} is {values[i]!r}, not a finite number"))
    return problems


def _match_problems(fit: Fit, series: list[str] | None) -> list[Diagnostic]:
    problems = []
    if not fit.matches:
        problems.append(_problem("bad-fit", "match", "give one or more measured columns to match"))
    known = set(series) if series is not None else None
    for i, m in enumerate(fit.matches):
        where = f"match[{i}]"
        if known is not None and m.series not in known:
            shown = ", ".join(sorted(n for n in known if "." not in n)[:30])
            problems.append(
                _problem(
                    "unknown-series",
                    f"{where}.series",
                    f"the model's results have no series {m.series!r}",
                    hint=f"a state, observer or output ({shown}), or a bond's e, f or P, or a storage's E",
                )
            )
        if m.column not in fit.data.columns:
            columns = ", ".join(fit.data.columns) or "none"
            problems.append(
                _problem("unknown-column", f"{where}.column", f"the data have no column {m.column!r} ({columns})")
            )
        if not (_finite(m.weight) and m.weight > 0):
            problems.append(_problem("bad-value", f"{where}.weight", f"{m.weight!r} is not a positive number"))
    return problems


def _window_problems(fit: Fit) -> list[Diagnostic]:
    t0, t1 = fit.window
    for name, v in (("window.t0", t0), ("window.t1", t1)):
        if v is not None and not _finite(v):
            return [_problem("bad-value", name, f"{v!r} is not a finite number")]
    if t0 is not None and t1 is not None and not t0 < t1:
        return [_problem("bad-window", "window.t0", f"t0 {t0:g} must be before t1 {t1:g}")]
    inside = _in_window(np.asarray(fit.data.t, dtype=float), fit.window)
    m = int(inside.sum()) * len(fit.matches)
    if not inside.any() or np.asarray(fit.data.t)[inside][-1] <= 0:
        return [_problem("bad-window", "window", "no measured time after t = 0 lies in the window")]
    if m < len(fit.parameters):
        return [
            _problem(
                "too-few-points",
                "fit",
                f"{len(fit.parameters)} parameters to fit from {m} measured values: give fewer parameters or more data",
            )
        ]
    return []


def _in_window(t: np.ndarray, window: tuple[float | None, float | None]) -> np.ndarray:
    t0, t1 = window
    inside = np.ones(t.shape, dtype=bool)
    if t0 is not None:
        inside &= t >= t0
    if t1 is not None:
        inside &= t <= t1
    return inside


# -- the output grid -----------------------------------------------------------------------------


@dataclass(frozen=True)
class Plan:
    """How the runs are read at the measured times: on a grid of ``points`` output times from 0 to
    ``t_end``, taking the outputs at ``index`` when the measured times are on it, else by a cubic
    spline through the grid's values (``index`` None)."""

    t_end: float
    points: int
    index: np.ndarray | None


def plan(times: np.ndarray, limit: int = MAX_GRID_POINTS) -> Plan:
    """The output grid of the fit's runs for these measured times (increasing, the last > 0).

    Evenly spaced times from 0 (or from a multiple of their spacing) lie on the grid of that
    spacing, and are read off exactly. Other times are read by a cubic spline through a grid of
    at least 4 points per measured time (and 2,001): its error, (5/384) h^4 |y''''|, is below
    1e-7 of an oscillation's amplitude with 60 grid points a period, far under the noise of a
    measurement."""
    t_last = float(times[-1])
    steps = np.diff(np.concatenate([[0.0], times]))
    steps = steps[steps > 0]
    if steps.size:
        n = round(t_last / float(steps.min()))
        if 1 <= n <= limit - 1:
            h = t_last / n
            k = times / h
            index = np.rint(k)
            if np.all(np.abs(k - index) <= 1e-6):
                return Plan(t_last, n + 1, index.astype(int))
    return Plan(t_last, int(min(limit, max(2001, 4 * len(times)))), None)


def _read(result: Result, name: str, times: np.ndarray, grid: Plan) -> np.ndarray:
    values = result[name]
    if grid.index is not None:
        return values[grid.index]
    return CubicSpline(result.t, values)(times)


# -- the fit -------------------------------------------------------------------------------------


@dataclass
class _Problem:
    """The least-squares problem of a fit: parameters in the optimiser's scale, residuals, counts."""

    fit: Fit
    analysis: Analysis
    grid: Plan
    times: np.ndarray
    measured: list[np.ndarray]
    settings: dict[str, Any]
    deadline: Deadline
    run_budget: float | None
    max_evaluations: int
    progress: Callable[[int, float, int], None] | None
    evaluations: int = 0
    iterations: int = 0
    best: tuple[float, np.ndarray] | None = None
    #: The runs' series by parameters (the last few): the curves and the Jacobian at the
    #: solution reuse the runs made there instead of repeating them.
    runs: OrderedDict[bytes, list[np.ndarray]] = field(default_factory=OrderedDict)
    last_jacobian: tuple[np.ndarray, np.ndarray] | None = None

    def to_values(self, x: np.ndarray) -> dict[str, float]:
        return {p.name: float(10.0 ** x[i]) if p.in_log() else float(x[i]) for i, p in enumerate(self.fit.parameters)}

    def to_x(self, values: list[float]) -> np.ndarray:
        return np.array([math.log10(v) if p.in_log() else v for p, v in zip(self.fit.parameters, values)])

    def simulated(self, x: np.ndarray) -> list[np.ndarray]:
        """The matched series at the measured times for the parameters ``x``."""
        key = x.tobytes()
        if key in self.runs:
            return self.runs[key]
        if self.deadline.cancelled:
            raise FitStopped("cancelled", "the fit was cancelled")
        if self.deadline.passed():
            raise FitStopped("fit-budget", f"the fit used its budget of {self.deadline.seconds:g} s")
        if self.evaluations >= self.max_evaluations + 2 * len(x) + 2:  # (the last Jacobian and curves)
            raise FitStopped("evaluation-budget", f"the fit used its {self.max_evaluations} evaluations")
        self.evaluations += 1
        remaining = self.deadline.at - time.perf_counter()
        run_budget = min(self.run_budget or math.inf, remaining)
        try:
            result = simulate(
                self.fit.document,
                parameters={**self.fit.overrides, **self.to_values(x)},
                t_end=self.grid.t_end,
                points=self.grid.points,
                analysis=self.analysis,
                time_budget=run_budget if math.isfinite(run_budget) else None,
                **self.settings,
            )
        except SimulationTimeout:
            if self.deadline.passed():  # the fit's budget ran out during the run, not the run's own
                raise FitStopped("fit-budget", f"the fit used its budget of {self.deadline.seconds:g} s") from None
            raise
        if result.stats.get("partial"):
            raise FitStopped("cancelled", "the fit was cancelled")
        series = [_read(result, m.series, self.times, self.grid) for m in self.fit.matches]
        self.runs[key] = series
        while len(self.runs) > 2 * len(x) + 2:
            self.runs.popitem(last=False)
        return series

    def residuals(self, x: np.ndarray) -> np.ndarray:
        sim = self.simulated(x)
        r = np.concatenate([m.weight * (s - y) for m, s, y in zip(self.fit.matches, sim, self.measured)])
        if not np.all(np.isfinite(r)):
            r = np.where(np.isfinite(r), r, 1e150)  # a run that blew up is a very bad fit, not a crash
        cost = 0.5 * float(r @ r)
        if self.best is None or cost < self.best[0]:
            self.best = (cost, x.copy())
        return r

    def jacobian(self, x: np.ndarray) -> np.ndarray:
        """The optimiser's Jacobian: each call is one of its iterations, reported to ``progress``."""
        r0 = self.residuals(x)  # (least squares has just evaluated them: the run is reused)
        self.iterations += 1
        if self.progress is not None:
            self.progress(self.iterations, 0.5 * float(r0 @ r0), self.evaluations)
        return self.differences(x)

    def differences(self, x: np.ndarray) -> np.ndarray:
        """Forward differences (one run a parameter), stepping inwards at an upper bound."""
        if self.last_jacobian is not None and np.array_equal(self.last_jacobian[0], x):
            return self.last_jacobian[1]
        r0 = self.residuals(x)
        jac = np.empty((r0.size, x.size))
        lo, hi = self.bounds()
        for j, p in enumerate(self.fit.parameters):
            h = STEP / math.log(10.0) if p.in_log() else STEP * max(abs(x[j]), 1e-3 * (p.max - p.min))
            if x[j] + h > hi[j]:
                h = -h
            xj = x.copy()
            xj[j] += h
            r = self.residuals(xj)
            jac[:, j] = (r - r0) / h
        self.last_jacobian = (x.copy(), jac)
        return jac

    def bounds(self) -> tuple[np.ndarray, np.ndarray]:
        ps = self.fit.parameters
        return self.to_x([p.min for p in ps]), self.to_x([p.max for p in ps])


def fit(
    spec: Fit,
    progress: Callable[[int, float, int], None] | None = None,
    cancel: threading.Event | None = None,
    time_budget: float | None = None,
    run_budget: float | None = None,
    analysis: Analysis | None = None,
) -> FitResult:
    """Fit the parameters; ``progress(iteration, cost, evaluations)`` at each iteration.

    ``cancel`` (set from another thread) stops the fit within one run: the compiled right-hand
    side reads it as well. Past ``time_budget`` seconds in all or ``spec.max_evaluations`` runs
    the fit stops too. A stopped fit raises :class:`FitStopped`; a bad fit, ModelError naming
    the field."""
    validate(spec)
    start = time.perf_counter()
    deadline = Deadline(time_budget or math.inf, cancel)
    analysis = analysis or analyze(spec.document)
    if not analysis.ok:
        raise ModelError(analysis.errors)
    t = np.asarray(spec.data.t, dtype=float)
    inside = _in_window(t, spec.window)
    times = t[inside]
    grid = plan(times)
    measured = [np.asarray(spec.data.columns[m.column], dtype=float)[inside] for m in spec.matches]
    problem = _Problem(
        spec,
        analysis,
        grid,
        times,
        measured,
        _fit_settings(spec),
        deadline,
        run_budget,
        min(spec.max_evaluations, MAX_EVALUATIONS),
        progress,
    )
    x0 = problem.to_x([_start_of(spec, p) for p in spec.parameters])
    lo, hi = problem.bounds()
    with budget.working_within(deadline):
        _check_series(problem, x0)
        n = len(spec.parameters)
        try:
            solution = least_squares(
                problem.residuals,
                x0,
                jac=cast(Any, problem.jacobian),  # (scipy's stubs type jac as a method name only)
                bounds=(lo, hi),
                method="trf",
                x_scale="jac",
                max_nfev=max(1, problem.max_evaluations // (n + 1)),
                ftol=FTOL,
                xtol=XTOL,
            )
        except FitStopped as exc:
            exc.best = problem.to_values(problem.best[1]) if problem.best else None
            raise
        jac = problem.differences(solution.x)  # at the solution, for the standard errors
    return _result(problem, solution, jac, time.perf_counter() - start)


def _fit_settings(spec: Fit) -> dict[str, Any]:
    """The runs' settings: the fit's, else the model's, with tolerances no looser than FIT_RTOL
    (atol tightened in proportion to rtol, since it stands for the same error near zero)."""
    sim = spec.document.simulation
    rtol = float(spec.settings.get("rtol") or sim.rtol)
    atol = float(spec.settings.get("atol") or sim.atol)
    tight = min(rtol, FIT_RTOL)
    out = {k: v for k, v in spec.settings.items() if k in ("method", "max_step") and v is not None}
    return {**out, "rtol": tight, "atol": atol * tight / rtol}


def _start_of(spec: Fit, p: FitParameter) -> float:
    if p.start is not None:
        return float(p.start)
    raw = spec.document.parameters[p.name].value
    if isinstance(raw, (int, float)) and p.min <= raw <= p.max:
        return float(raw)
    return math.sqrt(p.min * p.max) if p.in_log() else 0.5 * (p.min + p.max)


def _check_series(problem: _Problem, x0: np.ndarray) -> None:
    """Run once at the start: a match naming a series the results lack is refused, naming it."""
    result = simulate(
        problem.fit.document,
        parameters={**problem.fit.overrides, **problem.to_values(x0)},
        t_end=problem.grid.t_end,
        points=2,
        analysis=problem.analysis,
        time_budget=problem.run_budget,
        **{k: v for k, v in problem.settings.items() if k == "method"},
    )
    validate(problem.fit, list(result.series))


def _result(problem: _Problem, solution: Any, jac_x: np.ndarray, seconds: float) -> FitResult:
    spec = problem.fit
    x = solution.x
    values = problem.to_values(x)
    r = problem.residuals(x)
    cost = 0.5 * float(r @ r)
    names = [p.name for p in spec.parameters]
    # dp/dx: the Jacobian in the parameters' own units
    dpdx = np.array([values[p.name] * math.log(10.0) if p.in_log() else 1.0 for p in spec.parameters])
    jac = jac_x / dpdx
    m, n = jac.shape
    cov = _covariance(jac, np.array([values[n] for n in names]), cost, m, n)
    std: dict[str, float | None] = {}
    for i, name in enumerate(names):
        v = cov[i, i] if cov is not None else math.nan
        std[name] = float(math.sqrt(v)) if math.isfinite(v) and v >= 0 else None
    correlation = _correlation(cov, n)
    sim = problem.simulated(x)
    rms = {}
    curves: dict[str, Any] = {"t": problem.times.tolist(), "series": {}, "measured": {}}
    for mt, s, y in zip(spec.matches, sim, problem.measured):
        rms[f"{mt.series}={mt.column}"] = float(np.sqrt(np.mean((s - y) ** 2)))
        curves["series"][mt.series] = s.tolist()
        curves["measured"][mt.column] = y.tolist()
    return FitResult(
        parameters=values,
        std=std,
        correlation=correlation,
        cost=cost,
        rms=rms,
        evaluations=problem.evaluations,
        iterations=problem.iterations,
        message=str(solution.message),
        success=bool(solution.success),
        scales={p.name: "log" if p.in_log() else "linear" for p in spec.parameters},
        identifiability=identifiability(spec, values, std, correlation, jac),
        curves=curves,
        seconds=seconds,
    )


def _dead_columns(jac: np.ndarray, values: np.ndarray) -> np.ndarray:
    """Columns of the Jacobian (scaled to a relative change of each parameter) that are zero
    beside the largest: the series do not change with that parameter."""
    scaled = np.linalg.norm(jac, axis=0) * np.maximum(np.abs(values), 1e-300)
    top = float(scaled.max()) if scaled.size else 0.0
    return scaled <= 1e-9 * top if top > 0 else np.ones(scaled.shape, dtype=bool)


def _covariance(jac: np.ndarray, values: np.ndarray, cost: float, m: int, n: int) -> np.ndarray | None:
    """``s^2 (J^T J)^-1`` over the columns that are not zero (the others: infinite variance);
    None when there are no more residuals than parameters (no estimate of s). The columns are
    scaled to unit length before inverting: the string tube's thetaP moves 1e13 times more per
    unit of RjointA (N m s) than per unit of Ks1 (N/m)."""
    if m <= n:
        return None
    s2 = 2.0 * cost / (m - n)
    cov = np.full((n, n), np.nan)
    live = ~_dead_columns(jac, values)
    if not live.any():
        return cov
    j = jac[:, live]
    scale = 1.0 / np.linalg.norm(j, axis=0)
    js = j * scale
    inv = np.linalg.pinv(js.T @ js, rcond=1e-15, hermitian=True)
    cov[np.ix_(live, live)] = s2 * inv * np.outer(scale, scale)
    return cov


def _correlation(cov: np.ndarray | None, n: int) -> list[list[float | None]]:
    out: list[list[float | None]] = [[None] * n for _ in range(n)]
    if cov is None:
        return out
    d = np.sqrt(np.abs(np.diag(cov)))
    for i in range(n):
        for k in range(n):
            c = cov[i, k] / (d[i] * d[k]) if d[i] > 0 and d[k] > 0 else math.nan
            if math.isfinite(c):
                out[i][k] = float(max(-1.0, min(1.0, c)))
    return out


def identifiability(
    spec: Fit,
    values: dict[str, float],
    std: dict[str, float | None],
    correlation: list[list[float | None]],
    jac: np.ndarray,
) -> list[dict[str, Any]]:
    """What the data cannot fix, in words: each entry ``{kind, parameters, message}``."""
    names = [p.name for p in spec.parameters]
    series = ", ".join(dict.fromkeys(m.series for m in spec.matches))
    notes: list[dict[str, Any]] = []
    dead = _dead_columns(jac, np.array([values[n] for n in names]))
    for i, name in enumerate(names):
        if dead[i]:
            notes.append(
                {
                    "kind": "no-effect",
                    "parameters": [name],
                    "message": f"{name} does not change {series}: it cannot be fitted from these data",
                }
            )
        elif (s := std[name]) is not None and s > LOOSE * abs(values[name]):
            notes.append(
                {
                    "kind": "loose",
                    "parameters": [name],
                    "message": f"{name} is hardly fixed by these data: its standard error ({s:.3g}) "
                    f"is as large as its value ({values[name]:.3g})",
                }
            )
    for i in range(len(names)):
        for k in range(i + 1, len(names)):
            c = correlation[i][k]
            if c is not None and abs(c) > CORRELATED:
                notes.append(
                    {
                        "kind": "correlated",
                        "parameters": [names[i], names[k]],
                        "message": f"{names[i]} and {names[k]} are correlated ({c:+.3f}): these data fix "
                        "only a combination of them, not each one",
                    }
                )
    return notes


def data_of_dataset(doc: ModelDocument, name: str) -> Data:
    """A data set the model carries (``datasets``), as fit data; ModelError naming
    ``data.dataset`` when there is no such set."""
    datasets = getattr(doc, "datasets", None) or {}
    if name not in datasets:
        known = ", ".join(datasets) or "none"
        raise ModelError(
            [_problem("unknown-dataset", "data.dataset", f"the model has no data set {name!r} (it has: {known})")]
        )
    dataset = datasets[name]
    return Data(
        tuple(float(v) for v in dataset.time),
        {c: tuple(float(v) for v in col.values) for c, col in dataset.columns.items()},
    )


__all__ = [
    "MAX_DATA_POINTS",
    "Data",
    "Fit",
    "FitParameter",
    "FitResult",
    "FitStopped",
    "Match",
    "data_of_dataset",
    "fit",
    "plan",
    "validate",
]
