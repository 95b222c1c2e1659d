"""End stops as impacts (issue #15): a Stop's limit reached is an impulse with restitution.

A ``Stop`` (``bondstudio.elements.types``) sits on a 1-junction; its displacement ``q`` is a state
(the integral of the junction's flow ``v``) and its effort ``u`` is an input of the compiled code
that this module owns (``rhs.inputs``: 0 while the stop is free). Each limit (``lower``,
``upper``) is watched by the stepping loop (:func:`bondstudio.solving.events.integrate`) after
every step, as a held relation is; where ``q`` crosses it moving outward the crossing is located
on the step's dense output (Brent) and the state jumps there:

* **impact**: with ``B = d(xdot)/du`` (the states' response to the stop's effort: one difference
  of the right-hand side, exact where the momenta's rates are affine in the effort, as they are
  at a junction) and ``G = dv/dx . B`` (how the flow answers it, a central difference along
  ``B``), the impulse ``J = -(1 + e) v / G`` moves the state to ``x + B J``: the flow leaves at
  ``-e v`` exactly, and what the impulse does to every other momentum is what the junctions
  pass on, so the momentum of the rest of the system is conserved as it should be;
* **rest**: a rebound slower than the tolerance resolves (``rtol`` times the fastest impact of
  that limit, or one rising less than ``atol + rtol |limit|`` from it), one that lands again
  before the integrator can see it fly, or impacts coming
  ``CHATTER_EVENTS`` times within ``CHATTER_WINDOW`` of the run (a bouncing ball's Zeno point)
  end in a rest: the stop's effort becomes the constraint effort that keeps ``v`` at 0
  (``u = -(dv/dt at u = 0) / G``) for as long as it pushes away from the limit; where it would
  have to pull, the body **leaves** (an event, located on the dense output as the impacts are).

The efforts during each rest are kept (:meth:`Stops.series`), so the results show the contact
effort (``m g`` under a resting ball) and everything it drives, not 0.
"""

from __future__ import annotations

import math
from collections import deque
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Any, cast

import numpy as np
from scipy.optimize import brentq

from bondstudio.core import expressions as ex
from bondstudio.core.diagnostics import Diagnostic, ModelError
from bondstudio.pipeline.compiler import CompiledSystem
from bondstudio.pipeline.equations import EquationSystem
from bondstudio.pipeline.laws import stop_limit
from bondstudio.solving.events import CHATTER_EVENTS, CHATTER_WINDOW, MAX_EVENTS, Event, SimulationError, Trajectory

#: Points of a step's dense output sampled for a limit's first crossing (evenly, and halving
#: towards the step's start, where a short rebound lands again).
_EVEN, _HALVINGS = 32, 48
_EPS = float(np.finfo(float).eps)


@dataclass(frozen=True)
class Limit:
    """One side of a Stop: ``q >= value`` (``lower``) or ``q <= value`` (``upper``)."""

    stop: int  # the stop's index in ``CompiledSystem.inputs``
    element: str
    side: str  # "lower" or "upper"
    value: float
    state: int  # the index of the stop's q among the states
    restitution: float
    #: The relation the limit is reached at, as a reader writes it: ``ball_stop.q <= 0``.
    text: str

    @property
    def outward(self) -> float:
        """+1 when moving away from the limit is an increasing q (a lower limit), else -1."""
        return 1.0 if self.side == "lower" else -1.0

    def gap(self, x: np.ndarray) -> float:
        """How far q is inside the limit (negative: beyond it)."""
        return self.outward * (float(x[self.state]) - self.value)


@dataclass(frozen=True)
class Hit:
    """A limit's event found in a step: ``"impact"``, ``"land"`` (it landed again before the step
    could see it leave: a rest) or ``"leave"``, at ``t`` with the state ``x`` there."""

    kind: str
    limit: int
    t: float
    x: np.ndarray


@dataclass
class Stops:
    """The Stops of a run: the limits watched, the ones resting, and the rests kept."""

    rhs: Callable[[float, np.ndarray], Any]
    limits: list[Limit]
    t_end: float
    rtol: float
    atol: float
    resting: list[int] = field(default_factory=list)
    #: (limit, start, end) of every rest (``end`` inf while it lasts).
    rests: list[list[float]] = field(default_factory=list)
    #: The impacts before each rest, per limit; the fastest impact speed of each limit.
    impacts: dict[int, int] = field(default_factory=dict)
    fastest: dict[int, float] = field(default_factory=dict)
    #: (t, limit, energy) the stop took at each impulse: its effort's impulse times the mean of
    #: its flow before and after (exact for an impulse on rates affine in the effort).
    losses: list[tuple[float, int, float]] = field(default_factory=list)
    _recent: dict[int, deque[float]] = field(default_factory=dict)

    # -- what the system does -------------------------------------------------------------------
    @property
    def inputs(self) -> list[float]:
        return self.rhs.inputs  # type: ignore[attr-defined]  (set by the compiled code)

    def _rates(self, t: float, x: np.ndarray) -> np.ndarray:
        return np.asarray(self.rhs(t, x), dtype=float)

    def flow(self, t: float, x: np.ndarray, k: int) -> float:
        """The flow of limit K's stop (the rate of its q: it does not depend on the stop's effort)."""
        return float(self._rates(t, x)[self.limits[k].state])

    def _response(self, t: float, x: np.ndarray, k: int, free: np.ndarray) -> np.ndarray:
        """``B``: how the states' rates answer a unit effort of limit K's stop."""
        j = self.limits[k].stop
        u = self.inputs[j]
        self.inputs[j] = u + 1.0
        try:
            return self._rates(t, x) - free
        finally:
            self.inputs[j] = u

    def _along(self, t: float, x: np.ndarray, k: int, d: np.ndarray, dt: float = 0.0) -> float:
        """The derivative of limit K's flow along the state direction ``d`` (and ``dt`` in time):
        a central difference, exact to rounding for a flow affine in the states."""
        scale = float(np.max(np.abs(d))) if len(d) else 0.0
        if scale == 0.0 and dt == 0.0:
            return 0.0
        h = 1e-4 * (1.0 + float(np.max(np.abs(x)))) / max(scale, _EPS)
        h = min(h, 1e-6 * max(1.0, abs(t)) / abs(dt)) if dt else h
        ahead = self.flow(t + h * dt, x + h * d, k)
        behind = self.flow(t - h * dt, x - h * d, k)
        return (ahead - behind) / (2 * h)

    def _constraint(self, t: float, x: np.ndarray, held: Sequence[int]) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """The efforts of the ``held`` limits' stops that keep their flows at 0, the free rates and
        the responses (the others' efforts at 0)."""
        for k in held:
            self.inputs[self.limits[k].stop] = 0.0
        free = self._rates(t, x)
        responses = [self._response(t, x, k, free) for k in held]
        a = np.array([[self._along(t, x, i, b) for b in responses] for i in held]).reshape(len(held), len(held))
        drift = np.array([self._along(t, x, i, free, 1.0) for i in held])
        try:
            u = np.linalg.solve(a, -drift)
        except np.linalg.LinAlgError:
            u = np.linalg.lstsq(a, -drift, rcond=None)[0]
        return u, free, np.array(responses).reshape(len(held), len(x))

    def field(self, t: float, x: np.ndarray) -> np.ndarray:
        """The rates with the resting stops' efforts holding their flows at 0."""
        u, free, responses = self._constraint(t, x, self.resting)
        for k, uk in zip(self.resting, u):
            self.inputs[self.limits[k].stop] = float(uk)
        return free + u @ responses

    def _pushes(self, t: float, x: np.ndarray) -> list[float]:
        """For each resting limit, how hard its effort pushes the flow away from the limit
        (negative: it would have to pull)."""
        u, free, responses = self._constraint(t, x, self.resting)
        pushes = [
            self.limits[k].outward * float(uk) * self._along(t, x, k, responses[i])
            for i, (k, uk) in enumerate(zip(self.resting, u))
        ]
        for k, uk in zip(self.resting, u):  # (what a held relation reads of the efforts meanwhile)
            self.inputs[self.limits[k].stop] = float(uk)
        return pushes

    # -- the loop's side --------------------------------------------------------------------------
    def start(self, x: np.ndarray, out: Trajectory) -> np.ndarray:
        """The state at t = 0: beyond a limit is refused; on one and moving into it, an impact;
        on one and still, a rest (while its effort pushes)."""
        for k, limit in enumerate(self.limits):
            gap = limit.gap(x)
            if gap < 0.0:
                raise ModelError([_beyond(limit, float(x[limit.state]))])
            moving = limit.outward * self.flow(0.0, x, k) if gap == 0.0 else 0.0
            if gap == 0.0 and moving < 0.0:
                x = self._impact(Hit("impact", k, 0.0, x), out)
            elif gap == 0.0 and moving == 0.0:  # at rest on it: held there while pressed onto it
                x = self._rest(k, 0.0, x, out)
        return x

    def watch(self, dense: Callable[[], Any], t_old: float, t_new: float, x_new: np.ndarray) -> Hit | None:
        """The first limit event in the step ``[t_old, t_new]``, None without one (none is applied
        yet: the loop applies it with :meth:`apply` when no held relation flips before it)."""
        hits: list[Hit] = []
        interpolant = None
        for k, limit in enumerate(self.limits):
            if k in self.resting or limit.gap(x_new) >= 0.0:
                continue
            interpolant = interpolant or dense()
            hits.append(self._crossing(interpolant, k, t_old, t_new))
        if self.resting and min(self._pushes(t_new, x_new)) < 0.0:
            interpolant = interpolant or dense()
            hits.append(self._leaving(interpolant, t_old, t_new))
        if not hits:
            return None
        return min(hits, key=lambda h: h.t)

    def apply(self, hit: Hit, out: Trajectory) -> np.ndarray:
        """Apply a hit the loop restarts from; the state after it."""
        if hit.kind == "leave":
            limit = self.limits[hit.limit]
            x = np.array(hit.x, dtype=float)
            x[limit.state] = limit.value  # (it leaves from the limit, not a rounding beyond it)
            self.resting.remove(hit.limit)
            self.inputs[self.limits[hit.limit].stop] = 0.0
            for rest in self.rests:
                if rest[0] == hit.limit and rest[2] == math.inf:
                    rest[2] = hit.t
            self._event(out, Event(hit.t, -1, False, "leave", stop=hit.limit))
            return x
        if hit.kind == "land":
            return self._rest(hit.limit, hit.t, hit.x, out)
        return self._impact(hit, out)

    def fun(self, rhs: Callable[[float, np.ndarray], Any]) -> Callable[[float, np.ndarray], Any]:
        """The field to integrate: ``rhs`` while every stop is free, else the held one."""
        return self.field if self.resting else rhs

    # -- events -----------------------------------------------------------------------------------
    def _crossing(self, dense: Any, k: int, t_old: float, t_new: float) -> Hit:
        """Where limit K is first crossed in the step (sampled, then Brent's method on its gap);
        ``land`` when the gap is never positive before it (a rebound too short to see)."""
        limit = self.limits[k]

        def gap(s: float) -> float:
            return limit.gap(np.asarray(dense(s), dtype=float))

        h = t_new - t_old
        times = np.unique(
            np.concatenate([np.linspace(t_old, t_new, _EVEN), t_old + h * 0.5 ** np.arange(1, _HALVINGS)])
        )
        inside = t_old
        for s in times:
            g = gap(float(s))
            if g < 0.0:
                if gap(inside) <= 0.0:
                    return Hit("land", k, t_old, np.asarray(dense(t_old), dtype=float))
                t = _root(gap, inside, float(s))
                x = np.asarray(dense(t), dtype=float)
                return Hit("impact", k, t, x)
            if g > 0.0:
                inside = float(s)
        return Hit("impact", k, t_new, np.asarray(dense(t_new), dtype=float))  # (unreachable: gap(t_new) < 0)

    def _leaving(self, dense: Any, t_old: float, t_new: float) -> Hit:
        """Where a resting stop's push first falls to 0 in the step."""

        def push(s: float) -> float:
            return min(self._pushes(s, np.asarray(dense(s), dtype=float)))

        t = t_old if push(t_old) <= 0.0 else _root(push, t_old, t_new)
        for _ in range(4):  # (nudged by a few ulps to where it pulls: the body goes from there)
            if push(t) < 0.0 or t >= t_new:
                break
            t = min(t_new, float(np.nextafter(t, np.inf)) + 2 * _EPS * abs(t))
        x = np.asarray(dense(t), dtype=float)
        pushes = self._pushes(t, x)
        k = self.resting[int(np.argmin(pushes))]
        return Hit("leave", k, t, x)

    def _impact(self, hit: Hit, out: Trajectory) -> np.ndarray:
        """The impulse at limit K: the flow leaves at ``-e v``; a rebound too slow, or impacts too
        fast, end in a rest."""
        k, t = hit.limit, hit.t
        limit = self.limits[k]
        x = np.array(hit.x, dtype=float)
        x[limit.state] = limit.value  # (on the limit: the crossing is within a few ulps of it)
        v = self.flow(t, x, k)
        free = self._rates(t, x)
        b = self._response(t, x, k, free)
        g = self._along(t, x, k, b)
        if g == 0.0 or not math.isfinite(g):
            raise SimulationError([_not_moved(limit)])
        impulse = -(1.0 + limit.restitution) * v / g
        x = x + b * impulse
        x[limit.state] = limit.value
        self.losses.append((t, k, impulse * (v + self.flow(t, x, k)) / 2))
        self._event(out, Event(t, -1, True, "impact", stop=k))
        self.impacts[k] = self.impacts.get(k, 0) + 1
        self.fastest[k] = max(self.fastest.get(k, 0.0), abs(v))
        recent = self._recent.setdefault(k, deque(maxlen=CHATTER_EVENTS))
        recent.append(t)
        rebound = limit.outward * self.flow(t, x, k)
        zeno = len(recent) == CHATTER_EVENTS and recent[-1] - recent[0] <= CHATTER_WINDOW * self.t_end
        if rebound <= self.rtol * self.fastest[k] or self._rise(t, x, k, rebound) <= self._resolved(limit) or zeno:
            recent.clear()
            return self._rest(k, t, x, out)
        return x

    def _rise(self, t: float, x: np.ndarray, k: int, rebound: float) -> float:
        """How far the rebound carries q from the limit, at the free acceleration there (inf when
        that acceleration carries it away)."""
        pull = -self.limits[k].outward * self._along(t, x, k, self._rates(t, x), 1.0)
        return rebound * rebound / (2.0 * pull) if pull > 0.0 else math.inf

    def _resolved(self, limit: Limit) -> float:
        """The smallest distance from the limit the integrator's tolerances resolve in q."""
        return self.atol + self.rtol * abs(limit.value)

    def _rest(self, k: int, t: float, x: np.ndarray, out: Trajectory) -> np.ndarray:
        """Limit K's body at rest on it: its flow set to 0 (an impulse with e = 0) and held there
        while the stop's effort pushes (else it is left free, at rest, to go)."""
        limit = self.limits[k]
        x = np.array(x, dtype=float)
        x[limit.state] = limit.value
        free = self._rates(t, x)
        b = self._response(t, x, k, free)
        g = self._along(t, x, k, b)
        if g == 0.0 or not math.isfinite(g):
            raise SimulationError([_not_moved(limit)])
        v = self.flow(t, x, k)
        x = x - b * (v / g)
        x[limit.state] = limit.value
        self.losses.append((t, k, -v / g * v / 2))
        self.resting.append(k)
        if min(self._pushes(t, x)) < 0.0:  # pulled away already: nothing holds it
            self.resting.remove(k)
            self.inputs[limit.stop] = 0.0
            return x
        self.rests.append([float(k), t, math.inf])
        self._event(out, Event(t, -1, True, "rest", stop=k))
        return x

    def _event(self, out: Trajectory, event: Event) -> None:
        out.events.append(event)
        if len(out.events) > MAX_EVENTS:
            raise SimulationError([_too_many(self.limits[event.stop], out.t)])

    # -- the results ------------------------------------------------------------------------------
    def series(self, t: np.ndarray, y: np.ndarray) -> list[np.ndarray]:
        """Each stop's effort at the output times: 0 but while it rests, the constraint effort."""
        n_stops = 1 + max(limit.stop for limit in self.limits)
        out = [np.zeros_like(t, dtype=float) for _ in range(n_stops)]
        saved = list(self.resting)
        try:
            for i, ti in enumerate(t):
                held = [int(k) for k, a, b in self.rests if a < ti < b]
                if not held:
                    continue
                self.resting = held
                u, _, _ = self._constraint(float(ti), y[:, i], held)
                for k, uk in zip(held, u):
                    out[self.limits[k].stop][i] = float(uk)
        finally:
            self.resting = saved
        return out

    def absorbed(self, t: np.ndarray) -> list[np.ndarray]:
        """Each stop's energy taken by its impulses up to each output time (an impact at an
        output time is counted from the next one: the output there is the state before it)."""
        n_stops = 1 + max(limit.stop for limit in self.limits)
        out = [np.zeros_like(t, dtype=float) for _ in range(n_stops)]
        for at, k, energy in self.losses:
            out[self.limits[k].stop] += np.where(t > at, energy, 0.0)
        return out

    def describe(self, event: Event) -> tuple[str, str]:
        """The element and relation text of a stop event."""
        limit = self.limits[event.stop]
        return limit.element, limit.text

    def notes(self) -> list[Diagnostic]:
        """An info note for each limit that came to rest (its first rest)."""
        first: dict[int, float] = {}
        for k, a, _ in self.rests:
            first.setdefault(int(k), a)
        return [_resting_note(self.limits[k], t, self.impacts.get(k, 0)) for k, t in first.items()]


def stops_of(
    compiled: CompiledSystem,
    p: tuple[float, ...],
    rhs: Callable[[float, np.ndarray], Any],
    t_end: float,
    rtol: float,
    atol: float,
) -> Stops | None:
    """The Stops of a compiled system with parameter values ``p`` and a right-hand side made for
    them (None without any). A restitution outside [0, 1], a limit that is not finite, or a lower
    limit not below the upper one is refused, naming the element and the field."""
    if not compiled.inputs:
        return None
    system = compiled.system
    values = dict(zip(system.parameters, p))
    states = {st.key: i for i, st in enumerate(system.states)}
    limits: list[Limit] = []
    for j, key in enumerate(compiled.inputs):
        element = key.partition(":")[2]
        el = system.causal.graph.elements[element]
        given = {
            name: _value(system, values, stop_limit(element, name))
            for name in ("lower", "upper", "restitution")
            if stop_limit(element, name) in system.assignments or stop_limit(element, name) in system.alias
        }
        _check(el.id, el.index, given)
        for side in ("lower", "upper"):
            if side in given:
                text = f"{element}.q {'<=' if side == 'lower' else '>='} {_written(el.doc.parameters.get(side))}"
                limits.append(Limit(j, element, side, given[side], states["x:" + element], given["restitution"], text))
    return Stops(rhs, limits, t_end, rtol, atol)


def _value(system: EquationSystem, values: dict[str, float], key: str) -> float:
    tree = system.assignments.get(key)
    node = tree if tree is not None else ex.Var(system.key_of(key))
    return float(ex.evaluate(node, lambda k: values[k[4:]]))


def _written(raw: Any) -> str:
    """A limit as the document gives it (a number without a trailing ``.0``)."""
    if isinstance(raw, float) and raw.is_integer():
        return str(int(raw))
    return str(raw)


def _check(element: str, index: int, given: dict[str, float]) -> None:
    where = f"elements[{index}].parameters"
    problems = [
        Diagnostic(
            "bad-parameter",
            f"element {element}: {name} is {value!r}, not a finite number",
            elements=(element,),
            field=f"{where}.{name}",
        )
        for name, value in given.items()
        if not math.isfinite(value)
    ]
    e = given.get("restitution", 0.0)
    if math.isfinite(e) and not 0.0 <= e <= 1.0:
        problems.append(
            Diagnostic(
                "bad-parameter",
                f"element {element}: restitution is {e:g}; it must be from 0 (no rebound) to 1 (no loss)",
                elements=(element,),
                field=f"{where}.restitution",
                hint="a coefficient of restitution above 1 would give the body energy at every impact",
            )
        )
    lo, hi = given.get("lower"), given.get("upper")
    if lo is not None and hi is not None and math.isfinite(lo) and math.isfinite(hi) and lo >= hi:
        problems.append(
            Diagnostic(
                "bad-parameter",
                f"element {element}: lower ({lo:g}) must be below upper ({hi:g})",
                elements=(element,),
                field=f"{where}.lower",
                hint="swap them, or leave one out for a limit on one side only",
            )
        )
    if problems:
        raise ModelError(problems)


def _root(f: Callable[[float], float], a: float, b: float) -> float:
    """Where ``f`` changes sign in ``[a, b]``, to a few ulps of t (Brent's method)."""
    root = brentq(f, a, b, xtol=4 * _EPS * max(1.0, abs(b)), rtol=np.float64(4 * _EPS))
    return float(cast(float, root))


def _beyond(limit: Limit, q: float) -> Diagnostic:
    return Diagnostic(
        "stop-initial-beyond",
        f"element {limit.element}: its initial q ({q:g}) is beyond its {limit.side} limit ({limit.value:g})",
        elements=(limit.element,),
        hint="start the body inside its limits (on a limit at most)",
    )


def _not_moved(limit: Limit) -> Diagnostic:
    return Diagnostic(
        "stop-not-moved",
        f"element {limit.element}: its effort does not change its flow, so no impulse can stop the motion "
        "at its limit (the junction's flow is set by a flow source or a storage element in derivative causality)",
        elements=(limit.element,),
        hint="put the stop on a 1-junction whose flow an inertia (I) gives",
    )


def _too_many(limit: Limit, t: float) -> Diagnostic:
    return Diagnostic(
        "too-many-events",
        f"more than {MAX_EVENTS} events by t = {t:.6g} s, the last at the end stop {limit.element!r}",
        elements=(limit.element,),
        hint="a restitution below 1 lets a bouncing body come to rest",
    )


def _resting_note(limit: Limit, t: float, impacts: int) -> Diagnostic:
    return Diagnostic(
        "resting",
        f"the end stop {limit.element!r} came to rest on its limit ({limit.text}) at t = {t:.6g} s after "
        f"{impacts} impact{'s' if impacts != 1 else ''}: from there its effort holds the velocity at 0, "
        "until the body is pulled away",
        severity="info",
        elements=(limit.element,),
    )


__all__ = ["Hit", "Limit", "Stops", "stops_of"]
