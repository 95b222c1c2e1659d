"""Running analyses and simulations for the API (HTTP and the live channel alike).

This is where limits are applied (points, time span, wall-clock budgets, simulations at once)
and where engine diagnostics are placed in the request: a diagnostic about the document gets the
``model.`` prefix (``model.elements[2].parameters.inertance``), one about the request's own
fields does not (``parameters.Ks1``, ``t_end``).

Heavy work (analysis, simulation, the power view, classroom checks, a module's inside) runs on a
pool of its own, :class:`HeavyWork` (``BONDSTUDIO_MAX_SIMULATIONS`` threads, at most
``BONDSTUDIO_MAX_QUEUE`` requests waiting; more answer 503 with ``Retry-After``), through
:func:`run_heavy`. The default thread pool of the sync routes then stays free for the health
check and cheap reads: with runaway simulations and a queue on the default pool,
``/api/health`` had taken 8 s. ``run_heavy`` also watches the client: when it disconnects, the
work's cancel flag is set, and the analysis checkpoints and the compiled right-hand side (see
``bondstudio.core.budget``) stop it within one right-hand-side call. The client may also stop
the work itself: a request's ``run`` id is registered while its work is in flight
(:mod:`bondstudio.services.stopping`), and ``POST /api/runs/{run}/stop`` sets the same flag; a
simulation then answers what it computed so far, marked ``partial`` with ``stopped_at``.
"""

from __future__ import annotations

import asyncio
import contextvars
import dataclasses
import math
import threading
from collections.abc import Awaitable, Callable, Iterator
from concurrent.futures import ThreadPoolExecutor
from contextlib import contextmanager
from typing import Any, TypeVar

import numpy as np
import orjson
from pydantic import Field

from bondstudio.core import budget
from bondstudio.core.budget import Deadline, WorkStopped
from bondstudio.core.diagnostics import Diagnostic, ModelError
from bondstudio.core.expressions import ExpressionError
from bondstudio.model import ModelDocument
from bondstudio.model.settings import SETTINGS, SimulationSettings
from bondstudio.pipeline import jacobian
from bondstudio.pipeline.analysis import Analysis, analyze
from bondstudio.services.container import Services
from bondstudio.services.problems import ApiError, Problem, problems_from_diagnostics
from bondstudio.services.simulation_memo import run_key, simulation_memo
from bondstudio.services.stopping import StopFlag, run_registry, stopped_by_client, stopped_problem
from bondstudio.solving.simulate import Result, SimulationTimeout, simulate

#: Codes of diagnostics that leave a graph well-formed: analysis answers 200 with ``ok: false``
#: for these (the editor shows the strokes it could place); any other error is a malformed
#: model (unknown element type, broken bond, bad expression, unknown name) and answers 422.
CAUSAL_CODES = frozenset(
    {
        "causal-conflict",
        "fixed-causality-conflict",
        "derivative-causality",
        "algebraic-loop",
        "nonlinear-algebraic-loop",
        "nonlinear-derivative-storage",
        "law-not-invertible",
        "not-analysable",
    }
)

#: Codes of diagnostics about a field's value that leave causality assignable: an unknown name
#: in a value (``F0`` typed before the parameter exists). Causality does not depend on values,
#: so analysis answers 200 with ``ok: false``, the strokes and the diagnostic naming the element
#: and field (the editor offers to create the parameter) when the strokes could be assigned.
VALUE_CODES = frozenset({"unknown-name"})

_REQUEST_FIELDS = SETTINGS


#: Seconds of analysis when the caller gives no settings (``Settings.analysis_budget``).
DEFAULT_ANALYSIS_BUDGET = 10.0

T = TypeVar("T")


@contextmanager
def analysis_budget(seconds: float | None = None) -> Iterator[Deadline]:
    """A block of analysis work within ``seconds`` (default 10 s) and the cancel flag of the work
    in progress: stopped past it at the next checkpoint, as a 422 ``analysis-budget``."""
    seconds = DEFAULT_ANALYSIS_BUDGET if seconds is None else seconds
    outer = budget.current()
    deadline = outer.within(seconds) if outer is not None else Deadline(seconds)
    try:
        with budget.working_within(deadline):
            yield deadline
    except WorkStopped as exc:
        if stopped_by_client(deadline.cancel):
            raise ApiError(422, [stopped_problem()]) from None
        raise _stopped(exc, seconds) from None


def analyzed(doc: ModelDocument, energy: bool = False, seconds: float | None = None) -> Analysis:
    """``engine.analyze`` within the analysis budget: past it, 422 ``analysis-budget`` (the
    analysis is then not cached: it says nothing about the model)."""
    with analysis_budget(seconds):
        return analyze(doc, energy=energy)


def _stopped(exc: WorkStopped, seconds: float) -> ApiError:
    if exc.code == budget.CLIENT_GONE:  # nobody reads this answer; it ends the request
        return ApiError(
            422,
            [
                Problem(
                    code=budget.CLIENT_GONE,
                    field="model",
                    message="the client has gone; the work was stopped",
                    hint="send the request again",
                )
            ],
        )
    return ApiError(
        422,
        [
            Problem(
                code=budget.ANALYSIS_BUDGET,
                field="model",
                message=f"analysing the model took longer than the budget of {seconds:g} s and was stopped",
                hint="make the model smaller (fewer module instances, fewer elements), or raise BONDSTUDIO_ANALYSIS_BUDGET",
            )
        ],
    )


def analysis_of(doc: ModelDocument, energy: bool = False, seconds: float | None = None) -> Analysis:
    """The (cached) analysis within the analysis budget (``seconds``, default 10 s; 422
    ``analysis-budget`` past it); 422 when the graph is malformed rather than causally at fault
    (an unknown name in a value is not malformed once causality was assigned: ``VALUE_CODES``)."""
    analysis = analyzed(doc, energy=energy, seconds=seconds)
    tolerated = CAUSAL_CODES | VALUE_CODES if analysis.causal is not None else CAUSAL_CODES
    malformed = [d for d in analysis.errors if d.code not in tolerated] if analysis.graph else analysis.errors
    if malformed or (analysis.graph is None and not analysis.errors):
        raise ApiError(422, problems_from_diagnostics(malformed or analysis.diagnostics, "model"))
    return analysis


class SimulationOptions(SimulationSettings):
    """A run as a request asks for it: the settings (each ``None`` for the model's own), the
    parameters it overrides, the series it answers and whether it integrates energy."""

    parameters: dict[str, float] = Field(default_factory=dict)
    series: list[str] | None = None
    #: Also integrate the energy through sources, resistors and NCTFs (the power view).
    energy: bool = False

    @classmethod
    def of(cls, request: Any, **changes: Any) -> SimulationOptions:
        """The options of a validated request (the fields it shares with these), with ``changes``."""
        fields = {k: getattr(request, k) for k in cls.model_fields if hasattr(request, k)}
        return cls.model_construct(**{**fields, **changes})


def _place(diagnostics: list[Diagnostic], overrides: dict[str, float]) -> list[Problem]:
    """Problems from a failed simulate(): request fields as they are, document fields prefixed."""
    out = []
    for d in diagnostics:
        field = d.field
        if field is None:  # about the model as a whole (time budget, integrator failure)
            out += problems_from_diagnostics([d], "model")
            continue
        request_level = (
            field in _REQUEST_FIELDS
            or d.code == "unknown-parameter"
            or (field.startswith("parameters.") and field.split(".", 1)[1] in overrides)
        )
        out += problems_from_diagnostics([d], "" if request_level else "model")
    return out


def check_limits(doc: ModelDocument, opts: SimulationOptions, services: Services) -> None:
    s = services.settings
    problems = []
    t_end = opts.t_end if opts.t_end is not None else doc.simulation.t_end
    points = opts.points if opts.points is not None else doc.simulation.points
    where_t = "t_end" if opts.t_end is not None else "model.simulation.t_end"
    where_n = "points" if opts.points is not None else "model.simulation.points"
    if t_end > s.max_t_end:
        problems.append(
            Problem(
                code="out-of-range",
                field=where_t,
                message=f"t_end {t_end:g} s is longer than the limit of {s.max_t_end:g} s",
                hint="simulate a shorter span, or raise BONDSTUDIO_MAX_T_END",
            )
        )
    if points > s.max_points:
        problems.append(
            Problem(
                code="out-of-range",
                field=where_n,
                message=f"{points} points are more than the limit of {s.max_points}",
                hint="ask for fewer points, or raise BONDSTUDIO_MAX_POINTS",
            )
        )
    if problems:
        raise ApiError(422, problems)


def run_simulation(services: Services, doc: ModelDocument, opts: SimulationOptions) -> Result:
    """Simulate within the limits; any failure is an ApiError naming what is at fault.

    Blocks (call it from a worker thread): waits for a free simulation slot for at most the
    time budget, then answers 503 so that a burst of requests cannot pile up without end.
    Identical runs (same model, parameters and settings) are computed once per process: those
    in flight together share the one run, recent results are kept (``services/simulation_memo``).
    """
    check_limits(doc, opts, services)
    memo = simulation_memo(services)
    if not memo.enabled:
        return _simulate(services, doc, opts)
    options = {"parameters": opts.parameters, "settings": opts.given(), "energy": opts.energy}
    return memo.run(run_key(doc, options), lambda: _simulate(services, doc, opts))


def _simulate(services: Services, doc: ModelDocument, opts: SimulationOptions) -> Result:
    analysis = analysis_of(doc, energy=opts.energy, seconds=services.settings.analysis_budget)
    if not analysis.ok:
        raise ApiError(422, problems_from_diagnostics(analysis.errors, "model"))
    time_budget = services.settings.time_budget
    _take_slot(services, time_budget)
    try:
        return simulate(
            doc,
            parameters=opts.parameters,
            **opts.given(),
            time_budget=time_budget,
            analysis=cancellable(analysis),
            energy=opts.energy,
        )
    except SimulationTimeout as exc:
        current = budget.current()
        if current is not None and stopped_by_client(current.cancel):  # stopped before any output time
            raise ApiError(422, [stopped_problem("the simulation")]) from None
        raise ApiError(422, _place(exc.diagnostics, opts.parameters)) from None
    except ModelError as exc:
        raise ApiError(422, _place(exc.diagnostics, opts.parameters)) from None
    except ExpressionError as exc:
        # Normally reported by the engine as a diagnostic; this names the parameter if it escapes.
        raise ApiError(422, [_expression_problem(doc, exc)]) from None
    finally:
        services.simulation_slots.release()


def _take_slot(services: Services, seconds: float) -> None:
    """Wait (at most ``seconds``) for a simulation slot; 503 when none frees, nothing when the
    client has gone meanwhile (the simulation then stops at its first step)."""
    deadline = budget.current()
    waited = 0.0
    while not services.simulation_slots.acquire(timeout=min(0.25, seconds)):
        waited += 0.25
        if deadline is not None and stopped_by_client(deadline.cancel):
            raise ApiError(422, [stopped_problem("the simulation")])
        if waited >= seconds or (deadline is not None and deadline.cancelled):
            raise ApiError(
                503,
                [
                    Problem(
                        code="busy", message="the server is busy with other simulations", hint="try again in a moment"
                    )
                ],
                headers={"Retry-After": "1"},
            )


class _CancellableSystem:
    """A compiled system whose ``make(p, deadline)`` also stops when the work is cancelled: the
    deadline simulate() gives becomes a ``budget.Deadline`` sharing the work's cancel flag (it
    compares as that moment in the right-hand side's ``clock() > deadline`` check)."""

    def __init__(self, compiled: Any, cancel: threading.Event):
        self._compiled = compiled
        self._cancel = cancel
        jacobian.shared_cache(self, compiled)  # (the system's analytic Jacobians, not made again)

    def make(self, parameters: tuple[float, ...], deadline: float = math.inf, **options: Any):
        return self._compiled.make(parameters, Deadline.until(float(deadline), self._cancel), **options)

    def __getattr__(self, name: str) -> Any:
        return getattr(self._compiled, name)


def cancellable(analysis: Analysis) -> Analysis:
    """The analysis as simulate() should see it in this work: its right-hand side stops when the
    work's cancel flag is set (the client has gone). Unchanged outside :func:`run_heavy`."""
    deadline = budget.current()
    if deadline is None or analysis.compiled is None:
        return analysis
    return dataclasses.replace(analysis, compiled=_CancellableSystem(analysis.compiled, deadline.cancel))


# -- the pool of heavy work --------------------------------------------------------------------

#: How often a waiting request checks that its client is still there (seconds).
DISCONNECT_POLL = 0.2


class HeavyWork:
    """The threads that run heavy requests, apart from the default pool: ``max_simulations``
    run at once and at most ``max_queue`` wait; beyond that a request is refused (503)."""

    def __init__(self, workers: int, max_queue: int):
        self.workers = workers
        self.max_queue = max_queue
        self.pool = ThreadPoolExecutor(max_workers=workers, thread_name_prefix="bondstudio-heavy")
        self.pending = 0  # running and waiting
        self._lock = threading.Lock()

    def submit(self, cancel: threading.Event, fn: Callable[..., T], *args: Any):
        """Queue ``fn(*args)`` with ``cancel`` as its work's flag (503 when the queue is full)."""
        with self._lock:
            if self.pending >= self.workers + self.max_queue:
                raise ApiError(
                    503,
                    [
                        Problem(
                            code="busy",
                            message=f"{self.pending} heavy requests are running or waiting, the most this server queues",
                            hint="try again in a moment, or raise BONDSTUDIO_MAX_QUEUE",
                        )
                    ],
                    headers={"Retry-After": "2"},
                )
            self.pending += 1
        context = contextvars.copy_context()
        try:
            future = self.pool.submit(context.run, _within, cancel, fn, args)
        except BaseException:
            self._done()
            raise
        future.add_done_callback(lambda _: self._done())
        return future

    def _done(self) -> None:
        with self._lock:
            self.pending -= 1


def _within(cancel: threading.Event, fn: Callable[..., T], args: tuple) -> T:
    if stopped_by_client(cancel):  # stopped while it waited its turn
        raise ApiError(422, [stopped_problem("the work")])
    if cancel.is_set():  # the client left while this waited its turn
        raise ApiError(422, [Problem(code=budget.CLIENT_GONE, message="the client has gone; the work was not started")])
    with budget.working_within(Deadline(math.inf, cancel)):
        return fn(*args)


_HEAVY_LOCK = threading.Lock()


def heavy_work(services: Services) -> HeavyWork:
    """The app's pool of heavy work (made on first use)."""
    with _HEAVY_LOCK:
        heavy = services.__dict__.get("heavy")
        if heavy is None:
            s = services.settings
            heavy = services.__dict__["heavy"] = HeavyWork(s.max_simulations, s.max_queue)
        return heavy


async def run_heavy(
    is_disconnected: Callable[[], Awaitable[bool]],
    services: Services,
    fn: Callable[..., T],
    *args: Any,
    run: str | None = None,
) -> T:
    """``fn(*args)`` on the heavy pool; its work is cancelled when the client disconnects
    (``is_disconnected()`` says so: a request's own method) or this call is cancelled, so a runaway
    whose client has left stops at once. With ``run`` (the request's run id) the work can also be
    stopped by ``POST /api/runs/{run}/stop`` while it is in flight: the id is registered before
    the work is queued and forgotten when it ends (409 when that id is in flight already)."""
    cancel = StopFlag()
    runs, stop = run_registry(services), cancel.stop
    if run is not None:
        runs.add(run, stop)
    try:
        future = heavy_work(services).submit(cancel, fn, *args)
    except BaseException:
        if run is not None:
            runs.remove(run, stop)
        raise
    if run is not None:  # forgotten when the work ends, not when this call does
        future.add_done_callback(lambda _: runs.remove(run, stop))
    watcher = asyncio.ensure_future(_watch(is_disconnected, cancel))
    try:
        return await asyncio.wrap_future(future)
    finally:
        if not future.done():
            cancel.set()
        watcher.cancel()


async def _watch(is_disconnected: Callable[[], Awaitable[bool]], cancel: threading.Event) -> None:
    while not cancel.is_set():
        if await is_disconnected():
            cancel.set()
            return
        await asyncio.sleep(DISCONNECT_POLL)


def _expression_problem(doc: ModelDocument, exc: ExpressionError) -> Problem:
    names = [n for n, p in doc.parameters.items() if isinstance(p.value, str) and p.value == exc.text]
    field = f"model.parameters.{names[0]}.value" if names else "model"
    who = f"parameter {names[0]}: " if names else ""
    return Problem(
        code="bad-expression",
        field=field,
        message=f"{who}{exc}",
        hint="expressions use numbers, parameters, t and the listed functions",
    )


def result_data(result: Result, names: list[str] | None) -> dict[str, Any]:
    """The result as JSON data (only the series ``names`` when given; 422 for an unknown one)."""
    if names is not None:
        unknown = [(i, n) for i, n in enumerate(names) if n not in result.series]
        if unknown:
            known = ", ".join(list(result.series)[:40])
            raise ApiError(
                422,
                [
                    Problem(
                        code="unknown-series",
                        field=f"series[{i}]",
                        message=f"the result has no series {n!r}",
                        hint=f"series: {known}",
                    )
                    for i, n in unknown[:20]
                ],
            )
    chosen = result.series if names is None else {n: result.series[n] for n in names}
    # Result.to_dict's shape, with the arrays left to orjson (to_dict's lists cost 2 ms more).
    data = result.to_dict([])
    data.update(stopped_at(result))
    data["t"] = np.ascontiguousarray(result.t, dtype=float)
    data["series"] = {k: np.ascontiguousarray(v, dtype=float) for k, v in chosen.items()}
    data["columns"] = [c for c in result.columns if names is None or c in chosen]
    return data


def stopped_at(result: Result) -> dict[str, Any]:
    """``partial`` (the run was stopped before its end time) and ``stopped_at`` (the last time it
    reached, None when it was not stopped), from the result's stats."""
    partial = bool(result.stats.get("partial", False))
    at = result.stats.get("stopped_at") if partial else None
    if partial and at is None and len(result.t):
        at = float(result.t[-1])
    return {"partial": partial, "stopped_at": None if at is None else float(at)}


def dumps(data: Any) -> bytes:
    """Fast JSON (numpy arrays welcome; NaN and infinities become null)."""
    return orjson.dumps(data, option=orjson.OPT_SERIALIZE_NUMPY)
