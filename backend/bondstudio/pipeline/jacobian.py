"""Equation system -> compiled analytic Jacobian ``d(rates)/d(states)`` for the implicit integrators.

Each assignment's partial derivatives by the variables it reads are taken symbolically from its
expression tree (``core.expressions.diff``; a piecewise law on the branch it is on), and the chain
rule is printed, in the compiler's evaluation order, as straight-line code over the nonzero
entries only: an assignment's tangent is the list of states it depends on, so the code is as
sparse as the Jacobian (a pure alias costs no line). The source is compiled once per topology and
per variant, like the right-hand side: the plain laws, or the switched laws with their relations
held (the Jacobian of the current mode: it reads the same list of modes as the switched
right-hand side, and the same end-stop efforts). Parameters are unpacked when it is made, never
constants of the code.

Through a torn algebraic loop (derivative causality eliminated, resistors in a loop) the members'
tangents are printed through the tears, and the tears' own follow from the loop's residuals by
the implicit function theorem, solved at each evaluation. At a point where a law has no
derivative (``sqrt`` of 0, a division by zero, a singular loop), :class:`Jacobian` falls back to
forward differences of the right-hand side for that evaluation. A law with no symbolic
derivative leaves the system without a compiled Jacobian (``None``): the integrators estimate it.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from dataclasses import dataclass
from functools import cached_property
from typing import Any

import numpy as np
from scipy.sparse import csc_matrix

from bondstudio.core import expressions as ex
from bondstudio.pipeline.compiler import CompiledSystem, _body, _compiled_make, _needed, _Slots, _unpack
from bondstudio.pipeline.equations import Loop
from bondstudio.pipeline.switching import mode_key

#: The variants a compiled system's Jacobians are cached under (in the system's own dict; a
#: wrapper of a system shares the system's dict under this key, see ``shared_cache``).
_CACHE_KEY = "_bondstudio_jacobians"


def shared_cache(wrapper: Any, compiled: Any) -> None:
    """Have ``wrapper`` (an object standing for ``compiled``, forwarding its attributes) find
    the Jacobians compiled for ``compiled`` and keep those it compiles there: without it each
    wrapper compiled them again (a request's cancellable system did, every slider pull)."""
    vars(wrapper)[_CACHE_KEY] = vars(compiled).setdefault(_CACHE_KEY, {})


@dataclass
class JacobianCode:
    """The printed and compiled Jacobian of one system (one variant): its nonzero entries' rows
    and columns, in the order the compiled function returns their values (column by column)."""

    source: str
    rows: np.ndarray
    cols: np.ndarray
    n: int
    _make: Callable[..., Any]

    @property
    def nnz(self) -> int:
        return len(self.rows)

    @cached_property
    def structure(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Where the values go: the csc matrix's column pointers and row indices, and the flat
        positions in a dense n x n array (made once per topology, not at every run)."""
        indptr = np.zeros(self.n + 1, dtype=np.int32)
        np.add.at(indptr, self.cols + 1, 1)
        return np.cumsum(indptr).astype(np.int32), self.rows.astype(np.int32), self.rows * self.n + self.cols


class Jacobian:
    """``jac(t, x)``: the analytic Jacobian of one right-hand side (bound to its parameters, its
    modes and its end-stop efforts), dense or sparse (csc). Its code is compiled on the first
    evaluation (an LSODA run that never turns stiff needs none: printing and compiling the
    1,000-cell chain's takes about a second). ``calls`` counts its evaluations, ``fallbacks``
    those answered by finite differences (a law without a derivative there, or none known)."""

    def __init__(
        self, n: int, code: Callable[[], JacobianCode | None], bind: Callable[[JacobianCode], Any], rhs, sparse: bool
    ):
        self.n = n
        self.sparse = sparse
        self.calls = 0
        self.fallbacks = 0
        self.code: JacobianCode | None = None
        self._code, self._bind, self._rhs = code, bind, rhs
        self._evaluate: Callable[[float, np.ndarray], list[float]] | None = None
        self._made = False

    @property
    def analytic(self) -> bool:
        """False once it has found that the system has no compiled Jacobian (differences only)."""
        return not self._made or self.code is not None

    def _make(self) -> None:
        self._made = True
        code = self.code = self._code()
        if code is None:
            return
        self._indptr, self._indices, self._flat = code.structure
        self._flat_columns = code.cols * self.n + code.rows  # (the same entries, column by column)
        self._evaluate = self._bind(code)

    def __call__(self, t: float, x: np.ndarray) -> Any:
        self.calls += 1
        if not self._made:
            self._make()
        x = np.asarray(x, dtype=float)
        if self._evaluate is None:
            self.fallbacks += 1
            return self._differences(t, x)
        try:
            data = np.array(self._evaluate(t, x), dtype=float)
            if not np.all(np.isfinite(data)):
                raise ArithmeticError("not finite")
        except (ArithmeticError, ValueError, np.linalg.LinAlgError):
            self.fallbacks += 1
            return self._differences(t, x)
        n = self.n
        if self.sparse:
            return csc_matrix((data, self._indices, self._indptr), shape=(n, n))
        out = np.zeros(n * n)
        out[self._flat] = data
        return out.reshape(n, n)

    def into(self, t: float, x: np.ndarray, out: np.ndarray) -> None:
        """The dense Jacobian at ``(t, x)`` written into ``out`` (n * n values, column by column:
        LSODA's layout), which the caller has zeroed: the values a call gives, without the
        arrays a call makes (LSODA stepped from C, ``bondstudio.solving.lsoda``)."""
        if self.sparse:
            out[:] = np.asarray(self(t, x).todense()).ravel(order="F")
            return
        self.calls += 1
        if not self._made:
            self._make()
        if self._evaluate is not None:
            try:
                data = np.array(self._evaluate(t, x), dtype=float)
                if np.all(np.isfinite(data)):
                    out[self._flat_columns] = data
                    return
            except (ArithmeticError, ValueError, np.linalg.LinAlgError):
                pass
        self.fallbacks += 1
        out[:] = self._differences(t, x).ravel(order="F")

    def _differences(self, t: float, x: np.ndarray) -> Any:
        """Forward differences of the right-hand side, column by column (no derivative here)."""
        n = self.n
        f0 = np.asarray(self._rhs(t, x), dtype=float)
        out = np.empty((n, n))
        for j in range(n):
            h = math.sqrt(np.finfo(float).eps) * max(1.0, abs(float(x[j])))
            y = x.copy()
            y[j] += h
            out[:, j] = (np.asarray(self._rhs(t, y), dtype=float) - f0) / h
        return csc_matrix(out) if self.sparse else out


def jacobian_code(compiled: CompiledSystem, switched: bool) -> JacobianCode | None:
    """The compiled Jacobian of a system's plain laws (or, ``switched``, its laws with the
    relations held), made on first use and kept with the compiled system; None when a law has
    no symbolic derivative."""
    cache: dict[bool, JacobianCode | None] = vars(compiled).setdefault(_CACHE_KEY, {})
    if switched not in cache:
        cache[switched] = _compile(compiled, switched)
    return cache[switched]


def make_jacobian(
    compiled: CompiledSystem,
    parameters: tuple[float, ...],
    rhs,
    sparse: bool,
    modes: list[float] | None = None,
    deadline: float = math.inf,
) -> Jacobian:
    """The analytic Jacobian of ``rhs`` (from ``compiled.make``, or ``make_switched`` with
    ``modes``), bound to the same parameters, modes and end-stop efforts (compiled when first
    evaluated; differences of ``rhs`` when the system has none: a law without a symbolic
    derivative)."""
    switched = modes is not None
    inputs = getattr(rhs, "inputs", [])

    def bind(code: JacobianCode) -> Any:
        return code._make(parameters, time.perf_counter, deadline, modes if switched else [], inputs, _tangent_solve)

    return Jacobian(len(compiled.system.states), lambda: jacobian_code(compiled, switched), bind, rhs, sparse)


def _compile(compiled: CompiledSystem, switched: bool) -> JacobianCode | None:
    system = compiled.system
    base = _Slots(system)
    trees = system.assignments
    slot: Callable[[str], str] = base
    if switched:
        switching = compiled.switching
        if switching is None:
            return None
        trees = switching.assignments
        live: dict[str, str] = {}

        def held_slot(key: str) -> str:
            return live[key] if key in live else base(key)

        for r in switching.relations:  # (as the switched right-hand side reads its modes)
            k = r.index
            text = f"{ex.to_python(r.lhs, held_slot)} {r.op} {ex.to_python(r.rhs, held_slot)}"
            live[mode_key(k)] = f"(_m[{k}] if _m[{k}] >= 0.0 else (1.0 if {text} else 0.0))"
        slot = held_slot
    rates = [system.key_of(st.rate) for st in system.states]
    needed = _needed(system, rates, trees)
    n = len(system.states)
    printer = _Printer(system, trees, slot)
    try:
        for block in system.order:
            if isinstance(block, str):
                if block in needed:
                    printer.tangent[block] = printer.chain(trees[block])
            elif set(block.tears) & needed:
                printer.loop(block)
    except (ValueError, TypeError):  # a law with no derivative known: the integrators estimate it
        return None
    entries: dict[tuple[int, int], str] = {}
    for i, key in enumerate(rates):
        for s, d in printer.tangent.get(key, {}).items():
            entries[(s, i)] = d
    order = sorted(entries)  # column by column (csc), rows ascending
    head = ["def _make(_p, _clock, _deadline, _m, _u, _tangent_solve):"]
    head += _unpack([base("par:" + name) for name in system.parameters], "_p", "    ")
    head += [f"    _guess{loop.index} = [0.0] * {len(loop.tears)}" for loop in system.loops if not loop.linear]
    head += ["    def jac(t, _x):"]
    head += _unpack([base(st.key) for st in system.states], "_x.tolist()", "        ")
    body = _body(system, slot, needed, "        ", assignments=trees)
    values = ", ".join(entries[e] for e in order)
    source = "\n".join([*head, *body, *printer.lines, f"        return [{values}]", "    return jac"]) + "\n"
    make = _compiled_make(source, "<bondstudio jacobian>", system)
    rows = np.array([i for _, i in order], dtype=np.int64)
    cols = np.array([s for s, _ in order], dtype=np.int64)
    return JacobianCode(source, rows, cols, n, make)


class _Printer:
    """Prints the chain rule: ``tangent[key]`` maps a state's index to the source of
    d(key)/d(state); indices from n on stand, inside a torn loop, for its tears."""

    def __init__(self, system, trees: dict[str, ex.Node], slot: Callable[[str], str]):
        self.system = system
        self.trees = trees
        self.slot = slot
        self.n = len(system.states)
        self.tangent: dict[str, dict[int, str]] = {st.key: {i: "1.0"} for i, st in enumerate(system.states)}
        self.lines: list[str] = []
        self._count = 0

    def name(self, stem: str) -> str:
        self._count += 1
        return f"{stem}{self._count}"

    def emit(self, text: str, stem: str = "_d") -> str:
        if _is_name(text):
            return text
        name = self.name(stem)
        self.lines.append(f"        {name} = {text}")
        return name

    def chain(self, tree: ex.Node) -> dict[int, str]:
        """The tangent of one tree from those of the variables it reads."""
        terms: dict[int, list[str]] = {}
        for var in sorted(ex.variables(tree)):
            var_tangent = self.tangent.get(self.system.key_of(var))
            if not var_tangent:
                continue
            partial = ex.diff(tree, var)
            if isinstance(partial, ex.Num):
                if partial.value == 0.0:
                    continue
                factor = None if partial.value == 1.0 else repr(float(partial.value))
            else:
                factor = self.emit(ex.to_python(partial, self.slot), "_a")
            for s, d in var_tangent.items():
                if factor is None:
                    terms.setdefault(s, []).append(d)
                elif d == "1.0":
                    terms.setdefault(s, []).append(factor)
                else:
                    terms.setdefault(s, []).append(f"{factor} * {d}")
        return {s: self.emit(" + ".join(parts)) for s, parts in sorted(terms.items())}

    def loop(self, loop: Loop) -> None:
        """A torn loop's members: their tangents through the tears, whose own tangents follow
        from the residuals ``g(tears) - tears = 0`` (implicit function theorem:
        dz/dx = -(dr/dz)^-1 dr/dx, solved at each evaluation)."""
        n, k = self.n, len(loop.tears)
        for i, tear in enumerate(loop.tears):
            self.tangent[tear] = {n + i: "1.0"}
        for key in loop.order:
            self.tangent[key] = self.chain(self.trees[key])
        residuals = [self.chain(self.trees[tear]) for tear in loop.tears]
        states = sorted({s for r in residuals for s in r if s < n})
        dz: list[dict[int, str]] = [{} for _ in range(k)]
        if k == 1:
            r = residuals[0]
            inverse = self.emit(f"1.0 / ({r.get(n, '0.0')} - 1.0)", "_g")
            for s in states:
                if s in r:
                    dz[0][s] = self.emit(f"-{r[s]} * {inverse}")
        else:
            rz = (
                "["
                + ", ".join(
                    "[" + ", ".join(f"{r.get(n + j, '0.0')}{' - 1.0' if i == j else ''}" for j in range(k)) + "]"
                    for i, r in enumerate(residuals)
                )
                + "]"
            )
            rs = "[" + ", ".join("[" + ", ".join(r.get(s, "0.0") for s in states) + "]" for r in residuals) + "]"
            solved = self.emit(f"_tangent_solve({rz}, {rs})", "_z")
            for i in range(k):
                for j, s in enumerate(states):
                    dz[i][s] = self.emit(f"{solved}[{i}][{j}]")
        for key in loop.order:
            own = self.tangent[key]
            full: dict[int, list[str]] = {s: [d] for s, d in own.items() if s < n}
            for i in range(k):
                through = own.get(n + i)
                if through is None:
                    continue
                for s, d in dz[i].items():
                    full.setdefault(s, []).append(f"{through} * {d}")
            self.tangent[key] = {s: self.emit(" + ".join(parts)) for s, parts in sorted(full.items())}
        for i, tear in enumerate(loop.tears):
            self.tangent[tear] = dz[i]


def _tangent_solve(rz: list[list[float]], rs: list[list[float]]) -> list[list[float]]:
    """-(rz^-1 rs): the tears' tangents of a loop of more than one tear."""
    return (-np.linalg.solve(np.array(rz, dtype=float), np.array(rs, dtype=float))).tolist()


def _is_name(text: str) -> bool:
    return text.isidentifier() or text == "1.0"


__all__ = ["Jacobian", "JacobianCode", "jacobian_code", "make_jacobian"]
