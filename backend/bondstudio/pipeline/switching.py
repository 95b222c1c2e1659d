"""Equation system -> its switching relations, and the laws with each relation's branch held.

A law with a switch (``where``, ``max``, ``min``, ``abs``, ``sign``, ``step``, ``ramp``, ``pulse``,
``clip`` or a comparison) is not smooth where the switch flips. An integrator that meets the flip
inside a step either shrinks its step around it or steps over it. So each switch is written as
*relations* ``lhs < rhs`` (``<=``, ``>``, ``>=``) whose truth the integrator is given as a held
*mode* instead of evaluating it: between two events the right-hand side is smooth, each
relation's *surface* ``lhs - rhs`` is watched, and where one crosses zero the integration stops,
the mode flips and it starts again from there (``bondstudio.solving.events``). This is how
Modelica tools treat relations, and 20-sim's state events.

How the functions are written with relations (``m(...)`` is a held relation, 1.0 or 0.0):

==================  ===================================================
``a < b``           ``m(a < b)``   (and ``<=``, ``>``, ``>=``)
``abs(x)``          ``where(m(x >= 0), x, -x)``
``sign(x)``         ``m(x > 0) - m(x < 0)``   (0 at 0, as ``sign`` is)
``step(x)``         ``m(x >= 0)``
``ramp(x)``         ``where(m(x > 0), x, 0)``
``pulse(x, w)``     ``m(x >= 0) * m(x < w)``
``max(a, b, ...)``  ``where(m(a >= b), a, b)``, folded left
``min(a, b, ...)``  ``where(m(a <= b), a, b)``, folded left
``clip(x, lo, hi)`` ``where(m(x < lo), lo, where(m(x > hi), hi, x))``
==================  ===================================================

A relation of parameters alone cannot flip during a run and stays as written, and so do ``==``
and ``!=`` (they hold on a set of measure zero: no sign change to locate) and ``where`` on a
condition that is not a relation.
"""

from __future__ import annotations

import re
from collections.abc import Callable
from dataclasses import dataclass, field

from bondstudio.core import expressions as ex
from bondstudio.core.expressions import Node, Op, Var
from bondstudio.pipeline.equations import EquationSystem

_WHOLE = re.compile(r"(?<![\w.])(\d+)\.0(?![\d.eE])")

#: The relations that are held and located; the others are evaluated as written.
HELD = ("<", "<=", ">", ">=")


@dataclass(frozen=True)
class Relation:
    """One held relation: ``lhs op rhs``, watched through its surface ``lhs - rhs``."""

    index: int
    op: str
    lhs: Node
    rhs: Node
    #: The element whose law (or junction) holds it, and the assignment it is in.
    element: str | None
    key: str

    @property
    def surface(self) -> Node:
        return ex.sub(self.lhs, self.rhs)

    def truth(self, surface: float) -> bool:
        """The relation's truth for a value of its surface (``lhs - rhs``; exact in floats: with
        gradual underflow ``a - b`` is 0 only when ``a == b``, and has the sign of the comparison)."""
        if self.op == "<":
            return surface < 0.0
        if self.op == "<=":
            return surface <= 0.0
        if self.op == ">":
            return surface > 0.0
        return surface >= 0.0


@dataclass
class Switching:
    """The held relations of a system and its assignments with them held (``Var("mode:K")``)."""

    relations: list[Relation]
    assignments: dict[str, Node]
    #: The assignments each relation's surface reads (so the compiled surfaces compute only those).
    reads: set[str] = field(default_factory=set)


def mode_key(index: int) -> str:
    return f"mode:{index}"


def find_switching(system: EquationSystem) -> Switching | None:
    """The system's held relations and its assignments rewritten over them; None without any."""
    relations: list[Relation] = []
    seen: dict[tuple[str, str, str], int] = {}

    def dynamic(node: Node) -> bool:
        return any(not v.startswith("par:") for v in ex.variables(node))

    def held(op: str, lhs: Node, rhs: Node, key: str) -> Node:
        """``m(lhs op rhs)``: the same relation met twice (``abs(v)`` in two laws) is one mode."""
        ident = (op, ex.to_python(lhs, str), ex.to_python(rhs, str))
        index = seen.get(ident)
        if index is None:
            index = seen[ident] = len(relations)
            relations.append(Relation(index, op, lhs, rhs, system.origins.get(key), key))
        return Var(mode_key(index))

    def rewrite(node: Node, key: str) -> Node:
        if not isinstance(node, Op):
            return node
        args = tuple(rewrite(a, key) for a in node.args)
        op = node.op
        if not dynamic(Op(op, args)):
            return node if args == node.args else ex.make(op, *args)
        zero = ex.ZERO
        if op in HELD:
            return held(op, args[0], args[1], key)
        if op == "abs":
            return Op("where", (held(">=", args[0], zero, key), args[0], ex.neg(args[0])))
        if op == "sign":
            return ex.sub(held(">", args[0], zero, key), held("<", args[0], zero, key))
        if op == "step":
            return held(">=", args[0], zero, key)
        if op == "ramp":
            return Op("where", (held(">", args[0], zero, key), args[0], zero))
        if op == "pulse":
            return ex.mul(held(">=", args[0], zero, key), held("<", args[0], args[1], key))
        if op in ("max", "min"):
            best = args[0]
            for other in args[1:]:
                best = Op("where", (held(">=" if op == "max" else "<=", best, other, key), best, other))
            return best
        if op == "clip":
            x, lo, hi = args
            return Op("where", (held("<", x, lo, key), lo, Op("where", (held(">", x, hi, key), hi, x))))
        return Op(op, args) if args != node.args else node

    assignments = {k: rewrite(tree, k) for k, tree in system.assignments.items()}
    if not relations:
        return None
    reads = {v for r in relations for side in (r.lhs, r.rhs) for v in ex.variables(side)}
    return Switching(relations, assignments, {v for v in reads if v in system.assignments})


def describe(relation: Relation, name_of: Callable[[str], str]) -> str:
    """The relation as a reader would write it (``name_of(key)`` names a variable; whole numbers
    lose their ``.0``: ``b2.e > 0``)."""
    text = ex.to_python(Op(relation.op, (relation.lhs, relation.rhs)), name_of, functions="")
    return _WHOLE.sub(r"\1", text)


__all__ = ["HELD", "Relation", "Switching", "describe", "find_switching", "mode_key"]
