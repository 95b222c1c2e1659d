"""Equation system -> compiled right-hand side.

The ordered assignments are emitted as the source of one Python function (``rhs(t, x)`` for the
integrator) and compiled once per topology. Parameters are not constants of that code: they are
unpacked from a tuple when a simulation starts, so a slider pull only calls ``make`` again.

The source is printed from the checked expression trees by ``expressions.to_python``; the only
names it can reach are the whitelisted helpers of ``expressions.namespace`` (no builtins), so no
user text is ever evaluated.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from functools import cached_property
from typing import Any

import numpy as np

from bondstudio.core import expressions as ex
from bondstudio.pipeline import linear_part, native
from bondstudio.pipeline.equations import EquationSystem, Loop
from bondstudio.pipeline.laws import stop_input
from bondstudio.pipeline.switching import HELD, Switching, find_switching, mode_key


class TimeBudgetExceeded(Exception):
    """Raised inside the right-hand side when a simulation runs past its wall-clock budget."""


class LoopSolveError(ArithmeticError):
    """An algebraic loop could not be solved at some instant (singular or not converging)."""


def _solve_linear(block: Callable, n: int):
    """Solve an affine loop block exactly from n + 1 evaluations of its residual, then evaluate it."""
    zero = [0.0] * n
    r0, _ = block(*zero)
    if n == 1:
        r1, _ = block(1.0)
        slope = r1[0] - r0[0]
        if slope == 0.0:
            raise LoopSolveError("singular algebraic loop")
        return block(-r0[0] / slope)[1]
    a = np.empty((n, n))
    for j in range(n):
        z = list(zero)
        z[j] = 1.0
        rj, _ = block(*z)
        a[:, j] = np.subtract(rj, r0)
    try:
        z = np.linalg.solve(a, -np.asarray(r0, dtype=float))
    except np.linalg.LinAlgError:
        raise LoopSolveError("singular algebraic loop") from None
    return block(*z.tolist())[1]


def _solve_newton(block: Callable, n: int, guess: list[float]):
    """Newton's method with a finite-difference Jacobian, warm-started from the last solution.
    One unknown (a nonlinear storage element's state in derivative causality, a loop of one
    nonlinear resistor) is solved with floats: the same steps as the matrix form without numpy's
    overhead on 1x1 arrays (a run of the parallel C's with the cubic one dependent took 12.5 times
    its integral twin's time, 1.3 times with floats)."""
    if n == 1:
        return _solve_newton_scalar(block, guess)
    return _solve_newton_matrix(block, n, guess)


def _solve_newton_scalar(block: Callable, guess: list[float]):
    """``_solve_newton_matrix`` for one unknown, step for step."""
    z = float(guess[0])
    for _ in range(60):
        r = float(block(z)[0][0])
        if not math.isfinite(r):
            break
        h = 1e-7 * (1.0 + abs(z))
        slope = (float(block(z + h)[0][0]) - r) / h
        if slope == 0.0:  # a flat point (a clipped or saturating law): step off it
            z = z + 1e-3 * (1.0 + abs(z))
            continue
        dz = -r / slope
        z = z + dz
        if abs(dz) <= 1e-12 * (1.0 + abs(z)):
            guess[0] = z
            return block(z)[1]
    raise LoopSolveError("nonlinear algebraic loop did not converge")


def _solve_newton_matrix(block: Callable, n: int, guess: list[float]):
    """Newton's method on n unknowns (see ``_solve_newton``)."""
    z = np.array(guess, dtype=float)
    for _ in range(60):
        r = np.asarray(block(*z.tolist())[0], dtype=float)
        if not np.all(np.isfinite(r)):
            break
        jac = np.empty((n, n))
        for j in range(n):
            h = 1e-7 * (1.0 + abs(z[j]))
            zj = z.copy()
            zj[j] += h
            jac[:, j] = (np.asarray(block(*zj.tolist())[0]) - r) / h
        try:
            dz = np.linalg.solve(jac, -r)
        except np.linalg.LinAlgError:  # a flat point (a clipped or saturating law): step off it
            z = z + 1e-3 * (1.0 + np.abs(z))
            continue
        z = z + dz
        if np.max(np.abs(dz)) <= 1e-12 * (1.0 + np.max(np.abs(z))):
            guess[:] = z.tolist()
            return block(*z.tolist())[1]
    raise LoopSolveError("nonlinear algebraic loop did not converge")


@dataclass
class CompiledSystem:
    """A system's right-hand sides, each printed and compiled on its first use: the straight-line
    code (``source``) too, which a large system's runs on the sparse form never call (printing
    and compiling it was a quarter of analysing a 10,000-bond chain)."""

    system: EquationSystem
    #: Keys whose values ``point`` returns, in order.
    value_keys: list[str]
    _vector: Callable | None = field(default=None, repr=False)
    _vector_source: str | None = field(default=None, repr=False)

    _switched: tuple[Switching, Callable] | None = field(default=None, repr=False)
    _switched_source: str | None = field(default=None, repr=False)

    @property
    def n_states(self) -> int:
        return len(self.system.states)

    @cached_property
    def source(self) -> str:
        """The printed source of the straight-line code's maker (``point`` left out: see
        ``_full_make``)."""
        return _scalar_source(self.system, _Slots(self.system), point=False)

    @cached_property
    def _make(self) -> Callable[..., Any]:
        """``(parameters, clock, deadline) -> (rhs, point)``: the straight-line code, compiled on
        first use, with a ``point`` compiled on its first call (see ``_lazy_point``)."""
        plain = _compiled_make(self.source, "<bondstudio rhs>", self.system)

        def make(parameters: tuple[float, ...], clock: Callable[[], float], deadline: float):
            rhs, _ = plain(parameters, clock, deadline)
            return rhs, _lazy_point(self, parameters, clock, deadline, getattr(rhs, "inputs", None))

        return make

    @cached_property
    def _full_make(self) -> Callable[..., Any]:
        """The maker of the straight-line code with ``point`` (every assignment again: 60% of
        compiling a 10,000-bond chain, whose runs never call it: results are evaluated by the
        array code), compiled on the first call of a ``point``."""
        return _compiled_make(_scalar_source(self.system, _Slots(self.system)), "<bondstudio rhs>", self.system)

    @cached_property
    def inputs(self) -> list[str]:
        """The keys of the inputs the stepping loop owns (each Stop's effort, ``in:ID``), in the
        order of ``rhs.inputs``: the list the compiled code reads them from (all 0 when made)."""
        return stop_inputs(self.system)

    @cached_property
    def switching(self) -> Switching | None:
        """The held relations of the system's laws (None: every law is smooth)."""
        return find_switching(self.system)

    def make_switched(
        self, parameters: tuple[float, ...], deadline: float, modes: list[float], *, compiled: bool = False
    ):
        """Bind parameter values and a list of modes: returns ``(rhs, point, surfaces)``.

        ``rhs`` and ``point`` read relation K's truth from ``modes[K]`` (1.0 or 0.0; a negative
        entry evaluates it as written, for a relation given up as chattering); ``surfaces(t, x)``
        gives every relation's ``lhs - rhs`` under the same modes. The caller owns ``modes``
        and flips entries between steps. Only for a system with ``switching``.

        With ``compiled`` and ``modes`` a ``native.Modes``, ``rhs`` and ``surfaces`` are the
        native code's when it is ready (``bondstudio.pipeline.native``; its first use starts the
        compile), the same rates and surfaces to rounding."""
        if self._switched is None:
            self._switched = _compile_switched(self)
        rhs, point, surfaces = self._switched[1](parameters, time.perf_counter, deadline, modes)
        if self.fast_switched_rhs is not None:
            rhs = self.fast_switched_rhs(parameters, deadline, getattr(rhs, "inputs", None), modes) or rhs
        elif compiled and isinstance(modes, native.Modes) and (code := native.get(self)) is not None:
            rhs, surfaces = code.make(parameters, time.perf_counter, deadline, modes, TimeBudgetExceeded)
        return rhs, point, surfaces

    def native_source(self) -> str:
        """The module of the native code (``bondstudio.pipeline.native``): ``rates`` and, with held
        relations, ``surfaces``, printed as the Python code is (raises ``native.NotCompilable``)."""
        return _native_source(self)

    @cached_property
    def fast_switched_rhs(self) -> Callable[..., Any] | None:
        """``(parameters, deadline, inputs, modes) -> rhs | None``: ``fast_rhs`` with the relations
        held (the laws that read them are scalar code), compiled on first use."""
        switching = self.switching
        if switching is None or len(self.system.states) < FAST_MIN_STATES:
            return None
        return _compile_fast(self.system, (switching, _switched_slot(self.system, switching)))

    def make(
        self, parameters: tuple[float, ...], deadline: float = math.inf, *, fast: bool = True, compiled: bool = False
    ):
        """Bind parameter values: returns ``(rhs, point)`` callables for the integrator. On a large
        system with a linear part, ``rhs`` is the sparse ``A x + B w + c`` form (``fast=False``:
        always the straight-line code; both give the same rates). With ``compiled``, on a system
        without the sparse form, ``rhs`` is the native code's when it is ready (see
        ``make_switched``; relations evaluated as written)."""
        if fast and self.fast_rhs is not None:
            # (the straight-line code is not compiled for it: only where the sparse form cannot
            # be made, below, or ``point``'s, on its first call)
            fast_rhs = self.fast_rhs(parameters, deadline, [0.0] * len(self.inputs) if self.inputs else None)
            if fast_rhs is not None:
                return fast_rhs, _lazy_point(self, parameters, time.perf_counter, deadline, fast_rhs.inputs)
            return self._make(parameters, time.perf_counter, deadline)
        rhs, point = self._make(parameters, time.perf_counter, deadline)
        if compiled and fast and self.switching is None and (code := native.get(self)) is not None:
            rhs, _ = code.make(parameters, time.perf_counter, deadline, None, TimeBudgetExceeded)
        return rhs, point

    @cached_property
    def fast_rhs(self) -> Callable[..., Any] | None:
        """``(parameters, deadline, inputs) -> rhs | None``: the right-hand side as the sparse
        product of the system's linear part plus scalar code for the rest, compiled on first use
        (None: a small system, or too little of it is linear for the product to pay)."""
        return _compile_fast(self.system)

    def evaluate(
        self, parameters: tuple[float, ...], t: np.ndarray, x: np.ndarray, inputs: list[np.ndarray] | None = None
    ) -> dict[str, np.ndarray]:
        """Every variable at every output time: ``x`` has one row per state, one column per time;
        ``inputs`` one series per entry of ``inputs`` (left out: all 0, every stop free)."""
        series = inputs if inputs is not None else [np.zeros_like(t, dtype=float) for _ in self.inputs]
        if not self.system.loops:
            if self._vector is None:
                self._vector = _compile_vector(self)
            make = self._vector
            values = (make(parameters, series) if self.inputs else make(parameters))(t, x)
            return {k: _series(v, t.shape) for k, v in zip(self.value_keys, values)}
        rhs, point = self.make(parameters)
        rows = []
        for i, ti in enumerate(t):
            for j, u in enumerate(series):
                rhs.inputs[j] = float(u[i])
            rows.append(point(float(ti), x[:, i]))
        table = np.array(rows, dtype=float).reshape(len(t), -1)
        return {k: table[:, j] for j, k in enumerate(self.value_keys)}


def _series(value: Any, shape: tuple[int, ...]) -> np.ndarray:
    """A value of the array code as a series over the output times: most already are one (a
    constant is broadcast; ``np.broadcast_to`` on every value cost 30 us each, 0.2 s for the
    7,000 values of a 1,000-cell chain)."""
    if type(value) is np.ndarray and value.shape == shape and value.dtype == np.float64:
        view = value.view()  # (read-only, as broadcast_to's: a series may be a row of the states)
        view.flags.writeable = False
        return view
    return np.broadcast_to(np.asarray(value, dtype=float), shape)


class _Slots:
    def __init__(self, system: EquationSystem):
        self.map: dict[str, str] = {"t": "t"}
        for i, st in enumerate(system.states):
            self.map[st.key] = f"x{i}"
        for i, name in enumerate(system.parameters):
            self.map["par:" + name] = f"p{i}"
        for j, key in enumerate(system.assignments):
            self.map[key] = f"v{j}"
        for j, key in enumerate(stop_inputs(system)):
            self.map[key] = f"_u[{j}]"
        for i, key in enumerate(system.tables):  # a measured column: a lookup at the current time
            self.map[key] = f"_data{i}(t)"

    def __call__(self, key: str) -> str:
        return self.map[key]


def _needed(system: EquationSystem, roots: list[str], assignments: dict[str, ex.Node] | None = None) -> set[str]:
    """The assignments that the roots depend on; a loop that any of them needs is needed whole."""
    trees = system.assignments if assignments is None else assignments
    members = {k: loop for loop in system.loops for k in loop.tears + loop.order}
    needed: set[str] = set()
    stack = [r for r in roots if r in trees]
    while stack:
        k = stack.pop()
        if k in needed:
            continue
        needed.add(k)
        stack.extend(v for v in ex.variables(trees[k]) if v in trees)
        if k in members:
            stack.extend(members[k].tears + members[k].order)
    return needed


def _body(
    system: EquationSystem,
    slot: Callable[[str], str],
    keys: set[str] | None,
    indent: str,
    array: bool = False,
    assignments: dict[str, ex.Node] | None = None,
) -> list[str]:
    """The assignments (``keys`` of them, or all) in evaluation order; ``assignments`` stands for
    the system's own (the switched variant gives its laws with the relations held)."""
    trees = system.assignments if assignments is None else assignments
    lines: list[str] = []
    for block in system.order:
        if isinstance(block, str):
            if keys is None or block in keys:
                lines.append(f"{indent}{slot(block)} = {ex.to_python(trees[block], slot, array)}")
            continue
        if keys is not None and not (set(block.tears) & keys or set(block.order) & keys):
            continue
        lines.extend(_loop_lines(trees, block, slot, indent))
    return lines


def _loop_lines(trees: dict[str, ex.Node], loop: Loop, slot: Callable[[str], str], indent: str) -> list[str]:
    z = [f"z{i}" for i in range(len(loop.tears))]
    inner = indent + "    "
    out = [f"{indent}def _loop{loop.index}({', '.join(z)}):"]
    out += [f"{inner}{slot(k)} = {zi}" for k, zi in zip(loop.tears, z)]
    out += [f"{inner}{slot(k)} = {ex.to_python(trees[k], slot)}" for k in loop.order]
    residuals = ", ".join(f"({ex.to_python(trees[k], slot)}) - {zi}" for k, zi in zip(loop.tears, z))
    values = [slot(k) for k in loop.order + loop.tears]
    out.append(f"{inner}return ({residuals},), ({', '.join(values)},)")
    n = len(z)
    if loop.linear:
        call = f"_solve_linear(_loop{loop.index}, {n})"
    else:
        call = f"_solve_newton(_loop{loop.index}, {n}, _guess{loop.index})"
    out.append(f"{indent}({', '.join(values)},) = {call}")
    return out


def _unpack(names: list[str], source: str, indent: str) -> list[str]:
    if not names:
        return []
    return [f"{indent}{', '.join(names)}, = {source}"]


def stop_inputs(system: EquationSystem) -> list[str]:
    """The input keys of a system's Stops, in the order of its graph's elements."""
    return [stop_input(el.id) for el in system.causal.graph.elements.values() if el.spec.type == "Stop"]


def rhs_calls(rhs: Callable) -> int:
    """How many times a right-hand side from ``CompiledSystem.make`` has been called: every call,
    the integrator's steps and its finite-difference Jacobians alike (scipy's ``nfev`` leaves
    out the Jacobian's calls of Radau and BDF: 2,699 of the two-link finger's 6,659)."""
    return int(rhs.calls[0])


def _value_keys(system: EquationSystem) -> list[str]:
    return [k for block in system.order for k in ([block] if isinstance(block, str) else block.order + block.tears)]


def _scalar_source(
    system: EquationSystem,
    slot: Callable[[str], str],
    trees: dict[str, ex.Node] | None = None,
    surfaces: tuple[set[str], list[str]] | None = None,
    point: bool = True,
) -> str:
    """The source of ``_make``: it binds the parameters and returns ``rhs`` and ``point`` (and,
    given ``surfaces`` — the assignments they read and their expressions — ``surfaces`` too, and
    a ``_m`` argument, the modes ``slot`` reads held relations from). ``trees`` stands for the
    system's assignments (the switched variant's, with the relations held). Without ``point``,
    ``_make`` returns None in its place (see ``compile_system``)."""
    base = _Slots(system)
    rates = [system.key_of(st.rate) for st in system.states]
    state_names = [base(st.key) for st in system.states]
    unpack_x = _unpack(state_names, "_x.tolist()", "        ")
    lines = [f"def _make(_p, _clock, _deadline{', _m' if surfaces else ''}):"]
    lines += _unpack([base("par:" + n) for n in system.parameters], "_p", "    ")
    lines += [f"    _guess{loop.index} = [0.0] * {len(loop.tears)}" for loop in system.loops if not loop.linear]
    lines += ["    _calls = [0]"]  # the true count of right-hand-side calls (see rhs_calls)
    inputs = stop_inputs(system)
    lines += [f"    _u = [0.0] * {len(inputs)}"] if inputs else []  # (each Stop's effort: the loop sets it)
    lines += [
        "    def rhs(t, _x):",
        "        _calls[0] += 1",
        "        if _clock() > _deadline:",
        "            raise _TimeBudgetExceeded()",
    ]
    lines += unpack_x
    lines += _body(system, slot, _needed(system, rates, trees), "        ", assignments=trees)
    lines.append(f"        return [{', '.join(base(r) for r in rates)}]")
    if point:
        lines += ["    def point(t, _x):", *unpack_x]
        lines += _body(system, slot, None, "        ", assignments=trees)
        lines.append(f"        return [{', '.join(base(k) for k in _value_keys(system))}]")
    else:
        lines.append("    point = None")
    if surfaces:
        keys, expressions = surfaces
        lines += ["    def surfaces(t, _x):", *unpack_x]
        lines += _body(system, slot, keys, "        ", assignments=trees)
        lines.append(f"        return [{', '.join(expressions)}]")
    lines.append("    rhs.calls = _calls")
    lines += ["    rhs.inputs = _u"] if inputs else []
    lines.append(f"    return rhs, point{', surfaces' if surfaces else ''}")
    return "\n".join(lines) + "\n"


def _data_lookups(system: EquationSystem, array: bool) -> dict[str, Callable[..., Any]]:
    """The ``_dataI`` lookups the printed source calls for the measured columns it reads, bound
    with their samples (``bondstudio.pipeline.tables``)."""
    return {f"_data{i}": table.array() if array else table.scalar() for i, table in enumerate(system.tables.values())}


def _compiled_make(source: str, filename: str, system: EquationSystem | None = None) -> Callable[..., Any]:
    """Run the printed source of ``_make`` among the whitelisted helpers (and the lookups of the
    measured columns ``system`` reads); its ``_make``."""
    namespace = ex.namespace(array=False)
    if system is not None:
        namespace.update(_data_lookups(system, array=False))
    namespace.update(_TimeBudgetExceeded=TimeBudgetExceeded, _solve_linear=_solve_linear, _solve_newton=_solve_newton)
    exec(compile(source, filename, "exec"), namespace)  # source printed from checked trees
    return _defined(namespace, "_make")


def compile_system(system: EquationSystem) -> CompiledSystem:
    """The compiled system of an equation system: each of its right-hand sides is printed and
    compiled on first use (see ``CompiledSystem``)."""
    return CompiledSystem(system, _value_keys(system))


def _lazy_point(
    compiled: CompiledSystem,
    parameters: tuple[float, ...],
    clock: Callable[[], float],
    deadline: float,
    inputs: list[float] | None,
) -> Callable[[float, Any], list[float]]:
    """``point`` bound to the parameters: it compiles, on its first call, the straight-line code
    with ``point`` (once per system), and reads the stepping loop's inputs (each Stop's effort)
    from ``inputs``, the list the ``rhs`` made with it reads them from."""
    own: list[Any] = []  # (the point made, its inputs)

    def point(t, x):
        if not own:
            rhs_with_point, point_made = compiled._full_make(parameters, clock, deadline)  # noqa: SLF001
            own[:] = [point_made, getattr(rhs_with_point, "inputs", None)]
        made, made_inputs = own
        if inputs is not None and made_inputs is not None:
            made_inputs[:] = inputs  # (each Stop's effort, as the stepping loop set it)
        return made(t, x)

    return point


def _defined(namespace: dict[str, object], name: str) -> Callable[..., Any]:
    """The function ``name`` that the printed source run in ``namespace`` defined."""
    function = namespace[name]
    assert callable(function)  # the printed source always defines it
    return function


def _compile_vector(compiled: CompiledSystem) -> Callable[..., Any]:
    """The array version of ``point`` (for systems without loops), compiled on first use."""
    system = compiled.system
    slot = _Slots(system)
    par_names = [slot("par:" + n) for n in system.parameters]
    state_names = [slot(st.key) for st in system.states]
    lines = [f"def _make(_p{', _u' if compiled.inputs else ''}):"]
    lines += _unpack(par_names, "_p", "    ")
    lines += ["    def evaluate(t, _x):"]
    lines += _unpack(state_names, "_x", "        ")
    lines += _body(system, slot, None, "        ", array=True)
    lines.append(f"        return [{', '.join(slot(k) for k in compiled.value_keys)}]")
    lines.append("    return evaluate")
    source = "\n".join(lines) + "\n"
    compiled._vector_source = source
    namespace = ex.namespace(array=True)
    namespace.update(_data_lookups(system, array=True))
    exec(compile(source, "<bondstudio outputs>", "exec"), namespace)  # source printed from checked trees
    return _defined(namespace, "_make")


def _switched_slot(system: EquationSystem, switching: Switching) -> Callable[[str], str]:
    """The slots of the switched code: relation K's mode read from ``_m[K]`` (evaluated as
    written where the entry is negative), the rest as in the plain code."""
    base = _Slots(system)
    live: dict[str, str] = {}

    def slot(key: str) -> str:
        if key in live:
            return live[key]
        return base(key)

    for r in switching.relations:  # (a relation's sides may hold relations listed before it)
        k = r.index
        text = f"{ex.to_python(r.lhs, slot)} {r.op} {ex.to_python(r.rhs, slot)}"
        live[mode_key(k)] = f"(_m[{k}] if _m[{k}] >= 0.0 else (1.0 if {text} else 0.0))"
    return slot


def _compile_switched(compiled: CompiledSystem) -> tuple[Switching, Callable[..., Any]]:
    """The right-hand side, ``point`` and the surfaces with every held relation read from ``_m``
    (see ``CompiledSystem.make_switched``), compiled on first use."""
    system = compiled.system
    switching = compiled.switching
    assert switching is not None  # (make_switched is only called on a switched system)
    slot = _switched_slot(system, switching)
    trees = switching.assignments
    surfaces = [ex.to_python(ex.sub(r.lhs, r.rhs), slot) for r in switching.relations]
    surface_keys = _needed(system, sorted(switching.reads), trees)
    source = _scalar_source(system, slot, trees, (surface_keys, surfaces))
    compiled._switched_source = source
    return switching, _compiled_make(source, "<bondstudio switched rhs>", system)


def _native_source(compiled: CompiledSystem) -> str:
    """The module of a compiled system's native code: the switched rates and surfaces (or the
    plain rates, without held relations) with the slots of the Python code, states and
    parameters read from arrays (see ``bondstudio.pipeline.native``)."""
    system = compiled.system
    if not system.states:
        raise native.NotCompilable("no states")
    if system.loops:
        raise native.NotCompilable("algebraic loops (solved by Newton's method or a linear solve)")
    if system.tables:
        raise native.NotCompilable("measured columns")
    if compiled.inputs:
        raise native.NotCompilable("end stops")
    if len(system.assignments) > native.MAX_ASSIGNMENTS:
        raise native.NotCompilable(f"more than {native.MAX_ASSIGNMENTS} assignments")
    switching = compiled.switching
    if (compiled.fast_switched_rhs if switching is not None else compiled.fast_rhs) is not None:
        raise native.NotCompilable("the sparse form A x + B w + c runs instead")
    base = _Slots(system)
    reads = [f"    {base(st.key)} = _x[{i}]" for i, st in enumerate(system.states)]
    reads += [f"    {base('par:' + n)} = _p[{i}]" for i, n in enumerate(system.parameters)]
    slot = _switched_slot(system, switching) if switching is not None else base
    trees = switching.assignments if switching is not None else None
    rates = [system.key_of(st.rate) for st in system.states]
    body = _body(system, slot, _needed(system, rates, trees), "    ", assignments=trees)
    rate_lines = [*reads, *body, f"    return ({', '.join(base(r) for r in rates)},)"]
    if switching is None:
        return native.module_text(rate_lines, None, None, (len(system.states), len(system.parameters), 0))
    relations = switching.relations
    values = [ex.to_python(ex.sub(r.lhs, r.rhs), slot) for r in relations]
    keys = _needed(system, sorted(switching.reads), trees)
    surface_body = [*reads, *_body(system, slot, keys, "    ", assignments=trees)]
    surface_body += [f"    _g{k} = {v}" for k, v in enumerate(values)]
    g = [f"_g{k}" for k in range(len(relations))]
    for r in relations:
        if r.op not in HELD:
            raise native.NotCompilable(f"not a held relation: {r.op!r}")
    # whether any relation's truth is not its mode (Held.any_flipped)
    flips = [
        f"(_m[{k}] >= 0.0 and ({gk} {r.op} 0.0) != (_m[{k}] > 0.5))" for k, (gk, r) in enumerate(zip(g, relations))
    ]
    return native.module_text(
        rate_lines,
        [*surface_body, f"    return ({', '.join(g)},)"],
        [*surface_body, f"    return {' or '.join(flips)}"],
        (len(system.states), len(system.parameters), len(relations)),
    )


#: The sparse form of the right-hand side is used from this many states on, when its scalar
#: part holds at most ``FAST_MAX_SCALAR_SHARE`` of the straight-line code's assignments: below,
#: the product's fixed cost is more than the straight-line code it saves (``bench/large_models_bench.py``).
FAST_MIN_STATES = 32
FAST_MAX_SCALAR_SHARE = 0.5
#: Up to this many entries of ``B`` and ``c`` are added one by one; more, as sparse products.
FAST_MAX_SCALAR_ADDS = 32


def _compile_fast(
    system: EquationSystem, switched: tuple[Switching, Callable[[str], str]] | None = None
) -> Callable[..., Any] | None:
    """The maker of the sparse right-hand side (see ``CompiledSystem.fast_rhs``); with
    ``switched`` (the relations and the slot reading their modes from ``_m``), of the one with
    the relations held (see ``CompiledSystem.make_switched``): its maker takes the modes too."""
    if len(system.states) < FAST_MIN_STATES:
        return None
    trees = system.assignments if switched is None else switched[0].assignments
    part = linear_part.extract(system, trees)
    if part is None:
        return None
    slot = _Slots(system) if switched is None else switched[1]
    rates = [system.key_of(st.rate) for st in system.states]
    roots = list(part.terms)
    sides: set[str] = set()  # (what a relation given up as chattering reads, evaluated as written)
    if switched is not None:
        roots += sorted(switched[0].reads)
        for r in switched[0].relations:
            sides |= ex.variables(r.lhs) | ex.variables(r.rhs)
    needed = _needed(system, roots, trees)
    if len(needed) > FAST_MAX_SCALAR_SHARE * len(_needed(system, rates, trees)):
        return None
    states = {st.key: i for i, st in enumerate(system.states)}
    read = {v for k in needed for v in ex.variables(trees[k])} | sides
    read = sorted(states[v] for v in read if v in states)
    extra = part.b + [(i, -1, k) for i, k in part.c]
    one_by_one = len(extra) <= FAST_MAX_SCALAR_ADDS
    lines = [f"def _make(_p, _clock, _deadline, _u, _mv, _mvb, _bk{', _m' if switched else ''}):"]
    lines += _unpack([slot("par:" + n) for n in system.parameters], "_p", "    ")
    lines += [f"    _guess{loop.index} = [0.0] * {len(loop.tears)}" for loop in system.loops if not loop.linear]
    lines += ["    _calls = [0]"]
    if one_by_one:
        lines += _unpack([f"_b{e}" for e in range(len(extra))], "_bk", "    ")
    lines += [
        "    def rhs(t, _x):",
        "        _calls[0] += 1",
        "        if _clock() > _deadline:",
        "            raise _TimeBudgetExceeded()",
    ]
    lines += [f"        x{i} = _x.item({i})" for i in read]
    lines += _body(system, slot, needed, "        ", assignments=trees)
    lines.append("        _y = _mv(_x)")
    if one_by_one:
        for e, (row, column, _) in enumerate(extra):
            lines.append(f"        _y[{row}] += _b{e}" + (f" * {slot(part.terms[column])}" if column >= 0 else ""))
    else:
        lines.append(f"        _y += _mvb(_array([{', '.join(slot(k) for k in part.terms)}, 1.0]))")
    lines += ["        return _y", "    rhs.calls = _calls", "    rhs.inputs = _u", "    return rhs"]
    lines += ["def _coefficients(_p):"]
    lines += _unpack([slot("par:" + n) for n in system.parameters], "_p", "    ")
    distinct = {k: None for k in part.coefficients}  # (the same few coefficients recur cell after cell)
    place = {k: i for i, k in enumerate(distinct)}
    lines.append(f"    return [{', '.join(ex.to_python(k, slot) for k in distinct)}]")
    source = "\n".join(lines) + "\n"
    namespace = ex.namespace(array=False)
    namespace.update(_data_lookups(system, array=False))
    namespace.update(
        _TimeBudgetExceeded=TimeBudgetExceeded,
        _solve_linear=_solve_linear,
        _solve_newton=_solve_newton,
        _array=np.array,
    )
    exec(compile(source, "<bondstudio sparse rhs>", "exec"), namespace)  # source printed from checked trees
    make, coefficients = _defined(namespace, "_make"), _defined(namespace, "_coefficients")
    n, n_a = len(system.states), len(part.a)
    a_ptr, a_idx, a_order = linear_part.structure(part.a, n)
    # B and c as one matrix on (w, 1): c is the last column
    b_entries = [(i, j if j >= 0 else len(part.terms), k) for i, j, k in extra]
    b_ptr, b_idx, b_order = linear_part.structure(b_entries, n)
    n_inputs = len(stop_inputs(system))
    places = np.array([place[k] for k in part.coefficients], dtype=np.intp)
    a_order = np.array(a_order, dtype=np.intp)

    def fast(parameters: tuple[float, ...], deadline: float, inputs: list[float] | None, *modes: list[float]):
        try:
            distinct_values = np.array(coefficients(parameters), dtype=float)
        except (ArithmeticError, ValueError):  # (the straight-line code meets it where it happens)
            return None
        if not np.all(np.isfinite(distinct_values)):
            return None
        values = distinct_values[places]
        a_data = values[a_order]
        bk = values[n_a:].tolist()
        mvb = None
        if not one_by_one:
            b_data = values[n_a:][np.array(b_order, dtype=np.intp)]
            mvb = linear_part.matvec(b_ptr, b_idx, b_data, (n, len(part.terms) + 1))
        u = inputs if inputs is not None else [0.0] * n_inputs
        rhs = make(
            parameters,
            time.perf_counter,
            deadline,
            u,
            linear_part.matvec(a_ptr, a_idx, a_data, (n, n)),
            mvb,
            bk,
            *modes,
        )
        rhs.form = "sparse"  # (what a result's stats say ran)
        return rhs

    fast.source = source  # pyright: ignore[reportFunctionMemberAccess]
    return fast
