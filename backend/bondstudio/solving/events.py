"""The stepping loop: an integrator's steps, the output times, and events located exactly.

:func:`integrate` steps a scipy ``OdeSolver`` (the registry's entry: LSODA, Radau, ..., or a
teaching method) itself rather than through ``solve_ivp``, for three things ``solve_ivp`` cannot
give:

* **held relations** (:mod:`bondstudio.pipeline.switching`): the right-hand side reads each
  relation's truth from a list of modes, so it is smooth within a step. After every accepted
  step each relation's surface is evaluated (one call for all of them); where one's truth
  differs from its mode, the crossing is found on the step's dense output (Brent's method on
  the surface, to a few ulps of t), the output times up to it are filled, the mode flips and the
  integrator starts afresh from the crossing: nothing is stepped over, and the result lists
  each switch (:class:`Event`). A time event (``step(t - 1)``, a pulse) is such a relation of t;
* **chattering**: a relation that flips ``CHATTER_EVENTS`` times in a row within
  ``CHATTER_WINDOW`` of the run is caught instead of ground through. Where both sides' fields
  point at its surface the state *slides* on it (Filippov's convex combination of the two
  fields that keeps the surface's rate at zero: a mass held by Coulomb friction stays stuck, its
  velocity held at 0, until the force on it exceeds the friction, then slips); the slide starts
  and ends as events. Where they do not (a ball coming to rest on a stiff floor) the relation is
  no longer held, but evaluated as written from then on, and the run says so, naming the element;
* **breaks**: instants the integrator must not step over (the instants where a measured column
  a law reads jumps): each integrator's span ends at the next one and a new one starts there
  (:class:`Breaks`);
* **end stops** (:mod:`bondstudio.solving.impacts`): a Stop's limits are watched after every step
  too; where one is crossed the step is cut there, the impulse (or the rest, or the leave) is
  applied and the integrator starts afresh from the state after it;
* **a partial result**: when the work is stopped (the right-hand side raises
  ``TimeBudgetExceeded``) the output times reached so far are kept in :class:`Stopped`.
"""

from __future__ import annotations

import bisect
import math
from collections import deque
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from functools import cached_property, lru_cache
from typing import Any, Protocol, cast

import numpy as np
from scipy.integrate import OdeSolver
from scipy.optimize import brentq

from bondstudio.core import expressions as ex
from bondstudio.core.diagnostics import Diagnostic, ModelError
from bondstudio.pipeline.compiler import TimeBudgetExceeded
from bondstudio.pipeline.switching import HELD, Relation
from bondstudio.solving import lsoda, watch
from bondstudio.solving.lsoda import DirectLSODA, Outputs

#: A relation flipping this many times in a row ...
CHATTER_EVENTS = 12
#: ... within this fraction of the run is chattering (faster than any tolerance can follow).
CHATTER_WINDOW = 1e-6
#: Events in one run at most (every job has a budget; the time budget stops a slow run anyway).
MAX_EVENTS = 20_000
_EPS = float(np.finfo(float).eps)


class SimulationError(ModelError):
    """The integration itself failed (the model is valid)."""


@dataclass(frozen=True)
class Event:
    """At ``t`` a held relation (its index) flipped to ``now`` (``kind`` "switch"), or the state
    began (``"slide"``) or ended (``"leave"``, ``now`` the side it left to) sliding on its surface;
    or (``relation`` -1, ``stop`` the limit's index) an end stop's ``"impact"``, ``"rest"`` or
    ``"leave"``."""

    t: float
    relation: int
    now: bool
    kind: str = "switch"
    stop: int = -1


@dataclass
class Trajectory:
    """The states at the first ``reached`` output times, the integrator's counts and the events."""

    y: np.ndarray
    reached: int
    nfev: int = 0
    njev: int = 0
    nlu: int = 0
    events: list[Event] = field(default_factory=list)
    #: Relations given up as chattering (evaluated as written after the time given).
    chattering: list[tuple[int, float]] = field(default_factory=list)
    #: Relations whose surface the state slid on, and from when.
    slid: list[tuple[int, float]] = field(default_factory=list)
    #: The last time the integration reached.
    t: float = 0.0
    #: Output intervals LSODA integrated whole (interval mode), and those it took again one step
    #: at a time because a relation came near its surface (or the routine failed) in them.
    intervals: int = 0
    redone: int = 0


class Stopped(Exception):  # noqa: N818 (it is not an error: the work was asked to stop)
    """The work stopped mid-run (its budget passed or it was cancelled); ``trajectory`` holds the
    output times reached so far."""

    def __init__(self, trajectory: Trajectory):
        super().__init__(f"stopped at t = {trajectory.t:g}")
        self.trajectory = trajectory


class LimitHit(Protocol):
    """An end stop's event found in a step (``bondstudio.solving.impacts.Hit``): when it is and
    the state there."""

    @property
    def t(self) -> float: ...

    @property
    def x(self) -> np.ndarray: ...


class Stops(Protocol):
    """What the loop needs of a model's end stops (``bondstudio.solving.impacts.Stops``, which
    imports this module: the loop knows them by this shape only, so the two do not import each
    other)."""

    def start(self, x: np.ndarray, out: Trajectory) -> np.ndarray: ...

    def watch(self, dense: Callable[[], Any], t_old: float, t_new: float, x_new: np.ndarray) -> LimitHit | None: ...

    def apply(self, hit: Any, out: Trajectory) -> np.ndarray: ...

    def fun(self, rhs: Callable[[float, np.ndarray], Any]) -> Callable[[float, np.ndarray], Any]: ...


@dataclass
class Held:
    """What the loop needs of a switched system: its surfaces, the modes its right-hand side
    reads (the loop flips them) and the relations."""

    surfaces: Callable[[float, np.ndarray], Sequence[float]]
    modes: list[float]
    relations: list[Relation]
    #: ``watcher(sides, margins, flag, before)``: the right-hand side with the surfaces watched
    #: in the same call (see :mod:`bondstudio.solving.watch`; ``bondstudio.pipeline.watching``),
    #: or None (then a wrapper calls the right-hand side and ``surfaces``).
    watcher: Callable[..., Callable[[float, np.ndarray], Any] | None] | None = None

    def start(self, x0: np.ndarray) -> None:
        """Set every mode to its relation's truth at t = 0 (a relation inside another one's sides
        settles in a few rounds; there are at most as many rounds as relations)."""
        for _ in range(len(self.modes) + 1):
            g = self.surfaces(0.0, x0)
            new = [1.0 if r.truth(v) else 0.0 for r, v in zip(self.relations, g)]
            if new == self.modes:
                return
            self.modes[:] = new

    def flipped(self, g: Sequence[float]) -> list[int]:
        """The held relations whose truth at surfaces ``g`` is not their mode."""
        return [r.index for r, m, v in zip(self.relations, self.modes, g) if m >= 0.0 and r.truth(v) != (m > 0.5)]

    @cached_property
    def any_flipped(self) -> Callable[[Sequence[float]], bool]:
        """Whether :meth:`flipped` would list any relation at surfaces ``g``: one expression of
        every relation's test, checked after every step (printed from the relations' operators,
        which are only ever those of ``HELD``, and their positions)."""
        return _flip_test(tuple(r.op for r in self.relations))(self.modes)


@lru_cache(maxsize=256)
def _flip_test(ops: tuple[str, ...]) -> Callable[[list[float]], Callable[[Sequence[float]], bool]]:
    """``make(modes)``: the test of :meth:`Held.any_flipped` for relations of these operators
    (printed and compiled once per tuple of operators, every one of them one of ``HELD``)."""
    terms = []
    for i, op in enumerate(ops):
        if op not in HELD:
            raise ValueError(f"not a held relation: {op!r}")
        terms.append(f"(_m[{i}] >= 0.0 and (_g[{i}] {op} 0.0) != (_m[{i}] > 0.5))")
    source = f"def make(_m):\n    def any_flipped(_g):\n        return {' or '.join(terms) or 'False'}\n    return any_flipped\n"
    namespace: dict[str, Any] = {}
    exec(source, namespace)  # noqa: S102 (operators of HELD and indices only)
    return namespace["make"]


def integrate(
    new_solver: Callable[..., OdeSolver],
    rhs: Callable[[float, np.ndarray], Any],
    x0: np.ndarray,
    t_eval: np.ndarray,
    held: Held | None = None,
    breaks: Sequence[float] = (),
    stops: Stops | None = None,
) -> Trajectory:
    """Integrate ``dx/dt = rhs(t, x)`` from ``x0`` at t = 0 to ``t_eval[-1]``; the states at
    every output time.

    ``new_solver(fun, t, x)`` makes the integrator afresh at a point (its span ends at
    ``t_eval[-1]``); ``fun`` is ``rhs`` or, while the state slides on a surface, the sliding field
    (while an end stop rests, its held field: ``stops``, see :mod:`bondstudio.solving.impacts`).
    Raises :class:`SimulationError` when the integrator fails, :class:`Stopped` (with what was
    reached) when the right-hand side says the work must stop. ``breaks`` (sorted times) are never
    stepped over: the integrator's span ends at each and it starts afresh there."""
    n, m = len(x0), len(t_eval)
    t_end = float(t_eval[-1])
    out = Trajectory(np.full((n, m), np.nan), 1)
    out.y[:, 0] = x0
    if held is not None:
        held.start(x0)
    recent: dict[int, deque[float]] = {}
    solver: OdeSolver | None = None
    slide: Slide | None = None
    g_old = list(held.surfaces(0.0, x0)) if held is not None else []
    ahead = Breaks(breaks, t_end)

    watched: Callable[[float, np.ndarray], Any] | None = None  # (rhs watching the surfaces)
    flag: list[int] | None = None  # (raised by it; None: no interval mode)
    redo_to = math.inf  # (one step at a time up to here: an interval being taken again)
    arm: Callable[[], None] | None = None  # (sets the watch's sides from the modes)

    def fun() -> Callable[[float, np.ndarray], Any]:
        """The field to integrate now: sliding, an end stop resting, or the right-hand side."""
        field = slide.field if slide is not None else watched or rhs
        return stops.fun(field) if stops is not None else field

    times, later = t_eval.tolist(), Outputs(n, m)
    surfaces, any_flipped = (held.surfaces, held.any_flipped) if held is not None else (None, None)
    # the native code's test of every relation at once (``bondstudio.pipeline.native``)
    flipped, (p_args, m_args) = getattr(surfaces, "flipped", (None, (None, None)))
    # and its test of a step with the output bookkeeping, in one call: (function, p, m)
    noting = getattr(rhs, "quiet", None) if lsoda.NATIVE_NOTING and (held is None or flipped is not None) else None
    noted_times = np.ascontiguousarray(t_eval, dtype=float)

    def quiet(t: float, x: np.ndarray) -> bool:
        """Whether the loop has nothing to do at a step but note it: no relation flipped (no slide,
        no end stop: see below). It fills the output times the step passed, as the loop does.
        :class:`bondstudio.solving.lsoda.DirectLSODA` takes such steps one after another without
        coming back to the loop (``steps_while``)."""
        if flipped is not None:
            if flipped(t, x, p_args, m_args):
                return False
        elif surfaces is not None:
            if any_flipped(surfaces(t, x)):  # pyright: ignore[reportOptionalCall]
                return False
        out.t = t
        if out.reached < m and times[out.reached] <= t:
            stop = bisect.bisect_right(times, t)
            later.add(cast(DirectLSODA, solver), t, out.reached, stop)  # (filled when the run ends)
            out.reached = stop
        return True

    def quiet_until(t: float, x: np.ndarray) -> bool:
        return quiet(t, x) and t < redo_to

    def noted(solver: DirectLSODA) -> str | None:
        """The steps ``quiet`` would pass, tested and noted by the native code (its book says
        how far the output times and the time reached go: set from ``out`` and read back)."""
        assert noting is not None
        book = later.book
        book[0], book[2] = out.reached, out.t
        try:
            return solver.steps_noting(noting[0], noting[1], noting[2], noted_times, later)
        finally:
            out.reached, out.t = int(book[0]), float(book[2])

    def intervals(solver: DirectLSODA) -> bool:
        """Interval mode: whole output intervals in one call of the routine each, as long as
        each is clean (see :mod:`bondstudio.solving.watch`: no relation flipped at any of its
        steps, so the loop has nothing to do but fill the output time). True: the solver
        finished (a break or the end) for the loop to look at; False: the next interval is to be
        taken one step at a time (it is put back as it was; ``redo_to`` its end)."""
        nonlocal redo_to
        assert flag is not None
        if arm is not None:
            arm()  # (the modes may have flipped since the last interval)
        reached = out.reached
        try:
            while reached < m:
                tout = times[reached]
                if not solver.interval(tout, flag):
                    redo_to, out.redone = min(tout, solver.t_bound), out.redone + 1
                    return False
                out.intervals += 1
                t = solver.t
                if t >= tout:  # (from the last step's history, as in step mode: the routine's own
                    # value at tout leaves out its highest column where the order is to drop)
                    stop = bisect.bisect_right(times, t, reached + 1)
                    later.add(solver, t, reached, stop)
                    reached = stop
                out.t = t
                if solver.status != "running":
                    return True
            return False
        finally:
            out.reached = reached

    try:
        x_start = stops.start(x0, out) if stops is not None else x0
        solver = ahead.start(new_solver, fun(), 0.0, x_start)
        if lsoda.INTERVALS and isinstance(solver, DirectLSODA) and stops is None:  # interval mode
            flag, redo_to = [0], -math.inf
            if held is not None:  # (every evaluation watches the surfaces)
                floor = watch.floors(held.surfaces, x_start, solver.rtol, solver.atol)
                ops, k = [r.op for r in held.relations], len(held.relations)
                sides, w2 = [0.0] * k, [-math.inf] * k
                watched = held.watcher(sides, w2, flag, g_old) if held.watcher is not None else None
                if watched is None:
                    watched = watch.watched(rhs, held.surfaces, sides, w2, flag, g_old)

                def arm_watch() -> None:
                    watch.arm(ops, held.modes, floor, sides, w2)

                arm = arm_watch

                watched.field = rhs  # pyright: ignore[reportFunctionMemberAccess] (its Jacobian is rhs's)
                solver = ahead.start(new_solver, fun(), 0.0, x_start)
        while True:
            if isinstance(solver, DirectLSODA) and slide is None and stops is None:
                message = None
                if flag is None or solver.t < redo_to or not intervals(solver):
                    # (the steps quiet() passes, then one to look at; up to redo_to in interval mode)
                    if noting is not None and flag is None:
                        message = noted(solver)
                    else:
                        message = solver.steps_while(quiet if flag is None else quiet_until)
            else:
                message = solver.step()
            if solver.status == "failed":
                out.t = float(solver.t)
                _count(out, solver)
                raise SimulationError([_failed(solver, message)])
            t_old, t_new = float(cast(float, solver.t_old)), float(solver.t)
            y_new = solver.y
            hit = stops.watch(solver.dense_output, t_old, t_new, y_new) if stops is not None else None
            if hit is not None:  # the step is cut at the end stop's event
                t_new, y_new = hit.t, hit.x
            out.t = t_new
            restart: tuple[float, np.ndarray, Any] | None = None
            if held is not None:
                g_new = list(held.surfaces(t_new, y_new))
                flips = held.flipped(g_new)
                leaving = slide.leaving(t_new, y_new) if slide is not None else None
                if flips or leaving is not None:
                    dense = solver.dense_output()
                    t_star, crossed = _locate(held, flips, dense, t_old, t_new) if flips else (math.inf, [])
                    if slide is not None and leaving is not None:
                        t_leave = slide.locate(dense, t_old, t_new, leaving)
                        if t_leave <= t_star:
                            t_star, crossed = t_leave, []
                            out.events.append(Event(t_star, slide.index, leaving, "leave"))
                            slide.leave(leaving)
                            slide = None
                    _fill(out, t_eval, dense, t_star)
                    x_star = np.asarray(dense(t_star), dtype=float)
                    for k in crossed:
                        if held.modes[k] < 0.0:  # (slid on or given up with another of its surface)
                            continue
                        if _flip(held, k, t_star, out, recent, t_end):
                            slide = _start_sliding(held, rhs, k, t_star, x_star, out) or slide
                    restart = (t_star, x_star, dense)
                else:
                    g_old = g_new
            if restart is None and hit is not None:
                assert stops is not None
                dense = solver.dense_output()
                _fill(out, t_eval, dense, hit.t)
                restart = (hit.t, stops.apply(hit, out), dense)
            if restart is not None:
                t_star, x_star, dense = restart
                _count(out, solver)
                out.t = t_star
                if t_end - t_star <= 4 * _EPS * max(1.0, abs(t_end)):
                    _fill(out, t_eval, dense, t_end)
                    return out
                solver = None  # (counted: a failure to start afresh must not count it twice)
                solver = ahead.start(new_solver, fun(), t_star, x_star)
                if held is not None:
                    g_old = list(held.surfaces(t_star, x_star))
                continue
            if out.reached < m and t_eval[out.reached] <= t_new:
                _fill(out, t_eval, solver.dense_output(), t_new)
            if solver.status == "finished":
                _count(out, solver)
                if not ahead.before_end(t_new):
                    return out
                x_new = np.array(solver.y, dtype=float)  # (a break: afresh from it, on the same field)
                solver = None
                solver = ahead.start(new_solver, fun(), t_new, x_new)
                if held is not None:
                    g_old = list(held.surfaces(t_new, x_new))
    except TimeBudgetExceeded:
        if solver is not None:
            _count(out, solver)
        raise Stopped(out) from None
    finally:
        later.write(out.y, t_eval)


class Breaks:
    """The breaks of a run ahead of the integrator: where each integrator's span must end."""

    def __init__(self, times: Sequence[float], t_end: float):
        self.times = [float(b) for b in times if 0.0 < b < t_end]
        self.t_end = t_end

    def _gap(self, t: float) -> float:
        return 4 * _EPS * max(1.0, abs(t))

    def next(self, t: float) -> float | None:
        """The first break after ``t`` (by more than a few ulps), or None."""
        i = bisect.bisect_right(self.times, t + self._gap(t))
        return self.times[i] if i < len(self.times) else None

    def before_end(self, t: float) -> bool:
        """Whether an integrator that finished at ``t`` stopped at a break short of the end."""
        return self.t_end - t > self._gap(self.t_end)

    def start(self, new_solver: Callable[..., OdeSolver], fun: Callable[[float, np.ndarray], Any], t: float, x):
        """A new integrator at ``(t, x)`` whose span ends at the next break (or the run's end).

        Up to a break the field is read from its left: a step that ends on the break (the last
        stage of RK4, of RK45) sees the value held before the jump, not the one after it."""
        bound = self.next(t)
        if bound is None:
            return new_solver(fun, t, x)
        before = float(np.nextafter(bound, -np.inf))

        def left(s: float, y: np.ndarray) -> Any:
            return fun(s if s < bound else before, y)

        left.field = getattr(
            fun, "field", fun
        )  # (the field it reads: an integrator started on it is given its Jacobian)
        return new_solver(left, t, x, bound)


class Slide:
    """The state sliding on the surface of relation ``index`` (and of the relations sharing it,
    ``sign``'s two, say): the field is ``a f+ + (1 - a) f-``, the fields with the relations on
    the surface's positive and negative sides, mixed so that the surface's rate is 0. It lasts
    while both sides' rates point at the surface (``r+ <= 0 <= r-``); where one stops doing so
    the state leaves to that side."""

    def __init__(self, held: Held, rhs: Callable[[float, np.ndarray], Any], index: int):
        self.held, self.rhs, self.index = held, rhs, index
        key = _surface_key(held.relations[index])
        self.group = [r.index for r in held.relations if _surface_key(r) == key]
        tiny = float(np.finfo(float).tiny)
        self.above = [1.0 if held.relations[k].truth(tiny) else 0.0 for k in self.group]
        self.below = [1.0 if held.relations[k].truth(-tiny) else 0.0 for k in self.group]
        self._rest()

    def _set(self, modes: list[float]) -> None:
        for k, v in zip(self.group, modes):
            self.held.modes[k] = v

    def _rest(self) -> None:
        self._set([SLIDING] * len(self.group))  # (watched by the slide, not as flips)

    def sides(self, t: float, x: np.ndarray) -> tuple[float, float, np.ndarray, np.ndarray]:
        """The surface's rate along each side's field, and the two fields."""
        self._set(self.above)
        f_plus = np.asarray(self.rhs(t, x), dtype=float)
        r_plus = self._rate(t, x, f_plus)
        self._set(self.below)
        f_minus = np.asarray(self.rhs(t, x), dtype=float)
        r_minus = self._rate(t, x, f_minus)
        self._rest()
        return r_plus, r_minus, f_plus, f_minus

    def _rate(self, t: float, x: np.ndarray, f: np.ndarray) -> float:
        """d/dt of the surface along ``f`` (a central difference: exact to rounding for a surface
        affine in the state, as a velocity or an effort of linear elements is)."""
        h = 1e-6 * max(1.0, abs(t))
        ahead = self.held.surfaces(t + h, x + h * f)[self.index]
        behind = self.held.surfaces(t - h, x - h * f)[self.index]
        return (ahead - behind) / (2 * h)

    def attracts(self, t: float, x: np.ndarray) -> bool:
        r_plus, r_minus, _, _ = self.sides(t, x)
        return r_plus < 0.0 < r_minus

    def field(self, t: float, x: np.ndarray) -> np.ndarray:
        r_plus, r_minus, f_plus, f_minus = self.sides(t, x)
        a = r_minus / (r_minus - r_plus) if r_minus != r_plus else 0.5
        a = min(1.0, max(0.0, a))
        return a * f_plus + (1.0 - a) * f_minus

    def leaving(self, t: float, x: np.ndarray) -> bool | None:
        """None while the slide lasts; else True (to the positive side) or False."""
        r_plus, r_minus, _, _ = self.sides(t, x)
        if r_plus > 0.0:
            return True
        if r_minus < 0.0:
            return False
        return None

    def locate(self, dense: Any, t_old: float, t_new: float, side: bool) -> float:
        """Where the side's rate crosses 0 within the step."""

        def rate(s: float) -> float:
            r_plus, r_minus, _, _ = self.sides(s, np.asarray(dense(s), dtype=float))
            return r_plus if side else r_minus

        start = rate(t_old)
        if (start > 0.0) == side and start != 0.0:
            return t_old
        return _root(rate, t_old, t_new)

    def leave(self, side: bool) -> None:
        self._set(self.above if side else self.below)


#: The mode of a relation the state slides on (neither held true nor false).
SLIDING = -2.0


def _surface_key(relation: Relation) -> tuple[str, str]:
    return (ex.to_python(relation.lhs, str), ex.to_python(relation.rhs, str))


def _start_sliding(
    held: Held, rhs: Callable[[float, np.ndarray], Any], k: int, t: float, x: np.ndarray, out: Trajectory
) -> Slide | None:
    """A chattering relation: slide on its surface when both fields point at it, else give it up
    (it is evaluated as written from here on)."""
    if any(m == SLIDING for m in held.modes):  # one slide at a time: a second surface is given up
        return _give_up(held, k, t, out)
    slide = Slide(held, rhs, k)
    if not slide.attracts(t, x):
        slide.leave(True)
        for j in slide.group:
            held.modes[j] = -1.0
        return _give_up(held, k, t, out)
    out.slid.append((k, t))
    out.events.append(Event(t, k, False, "slide"))
    return slide


def _give_up(held: Held, k: int, t: float, out: Trajectory) -> None:
    held.modes[k] = -1.0  # evaluated as written from here on
    out.chattering.append((k, t))
    return None


def _root(f: Callable[[float], float], a: float, b: float) -> float:
    """Where ``f`` changes sign in ``[a, b]``, to a few ulps of t (Brent's method)."""
    root = brentq(f, a, b, xtol=4 * _EPS * max(1.0, abs(b)), rtol=np.float64(4 * _EPS))
    return float(cast(float, root))


def _count(out: Trajectory, solver: OdeSolver) -> None:
    out.nfev += int(solver.nfev)
    out.njev += int(getattr(solver, "njev", 0))
    out.nlu += int(getattr(solver, "nlu", 0))


def _fill(out: Trajectory, t_eval: np.ndarray, dense: Any, until: float) -> None:
    """The output times up to ``until`` (inclusive) from a step's dense output."""
    stop = int(np.searchsorted(t_eval, until, side="right"))
    if stop > out.reached:
        out.y[:, out.reached : stop] = np.asarray(dense(t_eval[out.reached : stop]), dtype=float).reshape(
            len(out.y), -1
        )
        out.reached = stop


def _locate(
    held: Held,
    flips: list[int],
    dense: Any,
    t_old: float,
    t_new: float,
) -> tuple[float, list[int]]:
    """The first crossing in the step among the flipped relations, and every relation that
    crosses there (within a few ulps)."""
    times: dict[int, float] = {}
    for k in flips:

        def surface(s: float, k: int = k) -> float:
            return float(held.surfaces(s, np.asarray(dense(s), dtype=float))[k])

        # (the step's start as its dense output gives it, which may differ from the state the
        # step started from by a rounding: the bracket must be the interpolant's own)
        a, b = surface(t_old), surface(t_new)
        if a == 0.0 or (a > 0.0) == (b > 0.0) and b != 0.0:
            times[k] = t_old  # on it, or already past it, at the step's start
            continue
        times[k] = _beyond(held.relations[k], surface, _root(surface, t_old, t_new), t_new)
    first = min(times.values())
    tol = 8 * _EPS * max(1.0, abs(first))
    return first, [k for k, s in times.items() if s - first <= tol]


def _beyond(relation: Relation, surface: Callable[[float], float], root: float, t_new: float) -> float:
    """The root, nudged (by a few ulps at most) to where the relation already holds its new truth,
    so the integrator starts on the far side of the surface."""
    now = relation.truth(surface(t_new))
    s = root
    for _ in range(4):
        if relation.truth(surface(s)) == now or s >= t_new:
            return min(s, t_new)
        s = float(np.nextafter(s, np.inf)) + 2 * _EPS * abs(s)
    return min(s, t_new)


def _flip(held: Held, k: int, t: float, out: Trajectory, recent: dict[int, deque[float]], t_end: float) -> bool:
    """Flip relation K's mode at t and record the event; True when it chatters."""
    held.modes[k] = 0.0 if held.modes[k] > 0.5 else 1.0
    out.events.append(Event(t, k, held.modes[k] > 0.5))
    if len(out.events) > MAX_EVENTS:
        raise SimulationError([_too_many(held, out)])
    times = recent.setdefault(k, deque(maxlen=CHATTER_EVENTS))
    times.append(t)
    if len(times) == CHATTER_EVENTS and times[-1] - times[0] <= CHATTER_WINDOW * t_end:
        times.clear()
        return True
    return False


def _failed(solver: OdeSolver, message: str | None) -> Diagnostic:
    name = type(solver).__name__
    return Diagnostic(
        "integration-failed",
        f"the integrator {name} stopped at t = {float(solver.t):.6g}: {message}",
        hint="try another method, a smaller max_step or looser tolerances",
    )


def _too_many(held: Held, out: Trajectory) -> Diagnostic:
    counts: dict[int, int] = {}
    for e in out.events:
        if e.relation >= 0:  # (an end stop's events are counted by the stops)
            counts[e.relation] = counts.get(e.relation, 0) + 1
    busiest = held.relations[max(counts, key=lambda k: counts[k])]
    return Diagnostic(
        "too-many-events",
        f"more than {MAX_EVENTS} switching events by t = {out.t:.6g} s, most of them in the law of "
        f"{busiest.element or busiest.key!r}",
        hint="a law that switches this often is better written smooth (tanh instead of sign, say)",
    )


__all__ = [
    "CHATTER_EVENTS",
    "CHATTER_WINDOW",
    "MAX_EVENTS",
    "Breaks",
    "Event",
    "Held",
    "SimulationError",
    "Stopped",
    "Trajectory",
    "integrate",
]
