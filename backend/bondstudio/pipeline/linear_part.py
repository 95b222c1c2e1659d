"""The linear part of an equation system: its rates as ``A x + B w + c``.

Most assignments of a large bond graph are affine in what they read (a junction's sum, a linear
resistor's ``R f``, a capacitor's ``q / C``): followed through the evaluation order they make each
state's rate an affine combination of the states ``x``, of a few *terms* ``w`` (the assignments
that are not affine: a source's ``F0 sin(2 t)``, a switching law, a measured column, an algebraic
loop's members) and of a constant. The coefficients are trees of the parameters only (never
constants of the code: a slider pull re-evaluates them, nothing is re-derived), so

    rates = A(p) x + B(p) w(t, x) + c(p)

holds exactly, with ``A = d(rate)/dx`` for the linear paths: the Jacobian's linear block, read off
the trees and free of finite differences.

``extract`` returns None when the system has nothing worth it (no state, or the forms grow past
a budget: a dense linear part is cheaper as straight-line code). The compiled right-hand side
(``bondstudio.pipeline.compiler``) evaluates ``w`` as scalar code and the rest as one sparse
product.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
from scipy.sparse import csr_matrix

from bondstudio.core import expressions as ex
from bondstudio.pipeline.equations import EquationSystem, Loop

#: The column of the constant part of an affine form.
CONSTANT = ""

#: The forms of all assignments together may hold this many entries per assignment (and state)
#: before the linear part is given up: past it, the rates' rows are dense enough that the
#: straight-line code is the cheaper evaluation.
MAX_ENTRIES_PER_ASSIGNMENT = 24

Form = dict[str, ex.Node]


@dataclass(frozen=True)
class LinearPart:
    """The rates as ``A x + B w + c``: entries ``(row, column, coefficient)`` of ``A`` (columns:
    the states in order) and ``B`` (columns: ``terms``), and ``(row, coefficient)`` of ``c``; the
    rows are the states' rates in order. A coefficient is a tree of parameters (``par:NAME``)
    and numbers only."""

    n_states: int
    #: The assignments the rates read that are not affine (values of scalar code), in order.
    terms: list[str]
    a: list[tuple[int, int, ex.Node]]
    b: list[tuple[int, int, ex.Node]]
    c: list[tuple[int, ex.Node]]

    @property
    def coefficients(self) -> list[ex.Node]:
        """Every coefficient tree: ``a``'s, then ``b``'s, then ``c``'s."""
        return [k for _, _, k in self.a] + [k for _, _, k in self.b] + [k for _, k in self.c]

    def matrices(self, parameter: Callable[[str], float]) -> tuple[csr_matrix, csr_matrix, np.ndarray]:
        """``A``, ``B`` and ``c`` as numbers for parameter values (``parameter(NAME)``)."""

        def value(node: ex.Node) -> float:
            return ex.evaluate(node, lambda key: parameter(key.removeprefix("par:")))

        n, m = self.n_states, len(self.terms)
        a = _csr([(i, j, value(k)) for i, j, k in self.a], (n, n))
        b = _csr([(i, j, value(k)) for i, j, k in self.b], (n, m))
        c = np.zeros(n)
        for i, k in self.c:
            c[i] += value(k)
        return a, b, c


def _csr(entries: Sequence[tuple[int, int, float]], shape: tuple[int, int]) -> csr_matrix:
    rows = np.array([e[0] for e in entries], dtype=np.int32)
    cols = np.array([e[1] for e in entries], dtype=np.int32)
    data = np.array([e[2] for e in entries], dtype=float)
    return csr_matrix((data, (rows, cols)), shape=shape)


def structure(entries: Sequence[tuple[int, int, object]], n_rows: int) -> tuple[np.ndarray, np.ndarray, list[int]]:
    """A CSR layout of ``entries`` (no two share a place): ``indptr``, ``indices`` and the order
    of the entries that fills ``data``."""
    order = sorted(range(len(entries)), key=lambda e: (entries[e][0], entries[e][1]))
    indptr = np.zeros(n_rows + 1, dtype=np.int32)
    for i, _, _ in entries:
        indptr[i + 1] += 1
    np.cumsum(indptr, out=indptr)
    indices = np.array([entries[e][1] for e in order], dtype=np.int32)
    return indptr, indices, order


class _TooLarge(Exception):
    pass


def extract(system: EquationSystem, trees: dict[str, ex.Node] | None = None) -> LinearPart | None:
    """The linear part of the system's rates (``trees`` stands for its assignments: the switched
    variant's, with the relations held). None: no states, or the forms grew past the budget."""
    trees = system.assignments if trees is None else trees
    if not system.states:
        return None
    states = {st.key: i for i, st in enumerate(system.states)}
    budget = [MAX_ENTRIES_PER_ASSIGNMENT * (len(trees) + len(states))]
    forms: dict[str, Form | None] = {}  # None: a term (scalar code)
    for block in system.order:
        keys = block.tears + block.order if isinstance(block, Loop) else [block]
        for key in keys:
            if isinstance(block, Loop):
                forms[key] = None
                continue
            try:
                forms[key] = _form(trees[key], states, forms, trees, budget)
            except _TooLarge:
                return None
    terms: dict[str, int] = {}
    a: list[tuple[int, int, ex.Node]] = []
    b: list[tuple[int, int, ex.Node]] = []
    c: list[tuple[int, ex.Node]] = []
    for row, st in enumerate(system.states):
        key = system.key_of(st.rate)
        try:
            form = _form(ex.Var(key), states, forms, trees, budget)
        except _TooLarge:
            return None
        if form is None:  # (a rate that is itself not affine is its own term)
            form = {key: ex.ONE}
        for column, k in form.items():
            if column == CONSTANT:
                c.append((row, k))
            elif column in states:
                a.append((row, states[column], k))
            else:
                b.append((row, terms.setdefault(column, len(terms)), k))
    return LinearPart(len(states), list(terms), a, b, c)


def _parameters_only(node: ex.Node) -> bool:
    return all(not isinstance(n, ex.Var) or n.key.startswith("par:") for n in ex.walk(node))


def _form(
    node: ex.Node,
    states: dict[str, int],
    forms: dict[str, Form | None],
    trees: dict[str, ex.Node],
    budget: list[int],
) -> Form | None:
    """The affine form of a tree over the states, the terms and the constant; None if the tree
    is not affine in them with coefficients of parameters only."""
    if isinstance(node, ex.Num):
        return {CONSTANT: node}
    if isinstance(node, ex.Var):
        key = node.key
        if key.startswith("par:"):
            return {CONSTANT: node}
        if key in states:
            return {key: ex.ONE}
        if key in forms:
            form = forms[key]
            return {key: ex.ONE} if form is None else form
        return None  # t, a Stop's input, a measured column, a held relation's mode: not affine
    if not isinstance(node, ex.Op):
        return None
    op, args = node.op, node.args
    if op in ("sum", "+", "-", "neg"):
        parts = [_form(x, states, forms, trees, budget) for x in args]
        if any(p is None for p in parts):
            return None
        signs = [-1.0] if op == "neg" else [1.0, -1.0] if op == "-" else [1.0] * len(parts)
        gathered: dict[str, list[ex.Node]] = {}
        for sign, part in zip(signs, parts):
            assert part is not None
            for column, k in part.items():
                gathered.setdefault(column, []).append(k if sign > 0 else ex.neg(k))
        out: Form = {}
        for column, ks in gathered.items():
            k = ex.add(*ks)
            if not (isinstance(k, ex.Num) and k.value == 0.0):
                out[column] = k
        return _charged(out, budget)
    if _parameters_only(node):
        return {CONSTANT: node}
    if op == "*":
        left, right = args
        if _parameters_only(left) or _parameters_only(right):
            scale, other = (left, right) if _parameters_only(left) else (right, left)
            form = _form(other, states, forms, trees, budget)
            return None if form is None else _charged({col: ex.mul(scale, k) for col, k in form.items()}, budget)
        return None
    if op == "/" and _parameters_only(args[1]):
        form = _form(args[0], states, forms, trees, budget)
        return None if form is None else _charged({col: ex.div(k, args[1]) for col, k in form.items()}, budget)
    return None


def _charged(form: Form, budget: list[int]) -> Form:
    budget[0] -= len(form)
    if budget[0] < 0:
        raise _TooLarge
    return form


def matvec(indptr: np.ndarray, indices: np.ndarray, data: np.ndarray, shape: tuple[int, int]) -> Callable[[Any], Any]:
    """``x -> A x`` for a CSR matrix, a new array per call. SciPy's compiled kernel is called
    directly where it is importable (the ``@`` operator's dispatch costs more than the product on
    a few thousand entries); otherwise, or for an argument it refuses, the matrix's own product."""
    a = csr_matrix((data, indices, indptr), shape=shape)
    try:
        from scipy.sparse._sparsetools import csr_matvec  # pyright: ignore[reportMissingModuleSource]
    except ImportError:  # pragma: no cover - (a SciPy without the private kernel module)
        return a.dot
    n_rows, n_cols = shape
    zeros = np.zeros

    def product(x):
        y = zeros(n_rows)
        try:
            csr_matvec(n_rows, n_cols, indptr, indices, data, x, y)
        except (TypeError, ValueError):  # (not a float64 vector: the general product converts it)
            return a.dot(np.asarray(x, dtype=float))
        return y

    return product


__all__ = ["CONSTANT", "LinearPart", "extract", "matvec", "structure"]
