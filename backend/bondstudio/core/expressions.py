"""The safe expression language of model documents.

Inputs (``0.0005*sin(pi*t)``), nonlinear laws (``max(-Ks1.e, Rs1*f)``) and derived parameters are
written in a small language: numbers, names, ``ID.e`` / ``ID.f`` / ``ID.p`` / ``ID.q`` references,
``NAME.COLUMN`` of a measured data set (read at the current time),
arithmetic (``+ - * / ** %``), comparisons, ``and or not``, ``a if c else b`` and a whitelist of
functions. Text is parsed with Python's parser into a syntax tree (nothing is executed), every
node is checked against the whitelist and turned into this module's own tree.

That tree is what the engine works with: it is rewritten (names resolved to variables,
differentiated, simplified), printed as LaTeX, and emitted as Python source for the compiled
right-hand side. The emitted source is built only from this tree -- numbers re-printed with
``repr(float)``, variable slots and helper names chosen by the engine, whitelisted operators -- so
no character of a user's text ever reaches ``eval`` or ``exec``.
"""

from __future__ import annotations

import ast
import math
import operator
import re
import sys
from collections.abc import Callable, Iterator, Mapping
from dataclasses import dataclass
from functools import lru_cache
from typing import cast

import numpy as np

#: Attributes an expression may read of an element or bond: effort, flow, momentum, displacement.
ATTRIBUTES = frozenset({"e", "f", "p", "q"})
#: A data set's column as ``NAME.COLUMN`` reads it (``torque.tau``).
_COLUMN = re.compile(r"[A-Za-z][A-Za-z0-9_]{0,63}")
CONSTANTS = {"pi": math.pi}


class ExpressionError(ValueError):
    """A refused expression: what is wrong and where (1-based character position in the whole
    text, counting every line and the line breaks)."""

    def __init__(self, message: str, text: str, position: int | None = None):
        self.reason = message
        self.text = text
        self.position = position
        where = f" at position {position}" if position is not None else ""
        super().__init__(f"{message}{where} in {text!r}")


# --------------------------------------------------------------------------------------------
# The tree. Nodes are small immutable objects; equality is structural.


class Node:
    __slots__ = ()

    def children(self) -> tuple[Node, ...]:
        return ()


@dataclass(frozen=True, slots=True)
class Num(Node):
    value: float


@dataclass(frozen=True, slots=True)
class Name(Node):
    """A bare name as written: a parameter, observer, output, ``t`` or an element's own variable."""

    name: str
    position: int = 0


@dataclass(frozen=True, slots=True)
class Ref(Node):
    """``owner.attr`` as written, e.g. ``JA.f`` or ``b3.e``."""

    owner: str
    attr: str
    position: int = 0


@dataclass(frozen=True, slots=True)
class Var(Node):
    """A resolved variable, named by a key the engine chose (e.g. ``e:b3``, ``x:JA``, ``par:JA``)."""

    key: str


@dataclass(frozen=True, slots=True)
class Op(Node):
    """An operator or function applied to arguments. ``op`` is one of OPERATORS or FUNCTIONS."""

    op: str
    args: tuple[Node, ...]

    def children(self) -> tuple[Node, ...]:
        return self.args


@dataclass(frozen=True)
class Function:
    """A whitelisted function: its arity, scalar and array implementations and LaTeX form."""

    name: str
    arity: tuple[int, int | None]  # min, max (None: any)
    scalar: Callable[..., float]
    array: Callable[..., np.ndarray]
    latex: str | None = None  # e.g. r"\sin" ; None: \operatorname{name}


def _step(x):
    return 1.0 if x >= 0 else 0.0


def _pulse(x, width):
    return 1.0 if 0 <= x < width else 0.0


def _sign(x):
    return (x > 0) - (x < 0) + 0.0


def _where(c, a, b):
    return a if c else b


def _clip(x, lo, hi):
    return lo if x < lo else hi if x > hi else x


FUNCTIONS: dict[str, Function] = {
    f.name: f
    for f in [
        Function("sin", (1, 1), math.sin, np.sin, r"\sin"),
        Function("cos", (1, 1), math.cos, np.cos, r"\cos"),
        Function("tan", (1, 1), math.tan, np.tan, r"\tan"),
        Function("asin", (1, 1), math.asin, np.arcsin, r"\arcsin"),
        Function("acos", (1, 1), math.acos, np.arccos, r"\arccos"),
        Function("atan", (1, 1), math.atan, np.arctan, r"\arctan"),
        Function("atan2", (2, 2), math.atan2, np.arctan2),
        Function("sinh", (1, 1), math.sinh, np.sinh, r"\sinh"),
        Function("cosh", (1, 1), math.cosh, np.cosh, r"\cosh"),
        Function("tanh", (1, 1), math.tanh, np.tanh, r"\tanh"),
        Function("exp", (1, 1), math.exp, np.exp, r"\exp"),
        Function("log", (1, 1), math.log, np.log, r"\ln"),
        Function("log10", (1, 1), math.log10, np.log10, r"\log_{10}"),
        Function("sqrt", (1, 1), math.sqrt, np.sqrt),
        # abs is generic (SupportsAbs[T] -> T), which pyright does not solve against a float callable
        Function("abs", (1, 1), cast(Callable[..., float], abs), np.abs),
        Function("sign", (1, 1), _sign, np.sign, r"\operatorname{sgn}"),
        Function("min", (2, None), min, lambda *a: np.minimum.reduce(np.broadcast_arrays(*a)), r"\min"),
        Function("max", (2, None), max, lambda *a: np.maximum.reduce(np.broadcast_arrays(*a)), r"\max"),
        Function("step", (1, 1), _step, lambda x: np.where(x >= 0, 1.0, 0.0)),
        Function("ramp", (1, 1), lambda x: x if x > 0 else 0.0, lambda x: np.maximum(x, 0.0)),
        Function("pulse", (2, 2), _pulse, lambda x, w: np.where((x >= 0) & (x < w), 1.0, 0.0)),
        Function("clip", (3, 3), _clip, np.clip),
        Function("where", (3, 3), _where, lambda c, a, b: np.where(c, a, b)),
    ]
}

#: Operators of the tree (besides functions) and their Python spelling.
BINARY = {"+": "+", "-": "-", "*": "*", "/": "/", "**": "**", "%": "%"}
#: The binary operators on Python floats, as ``evaluate`` applies them.
_SCALAR_BINARY: dict[str, Callable[[float, float], float]] = {
    "+": operator.add,
    "-": operator.sub,
    "*": operator.mul,
    "/": operator.truediv,
    "**": math.pow,
    "%": operator.mod,
}
COMPARE = {"<": "<", "<=": "<=", ">": ">", ">=": ">=", "==": "==", "!=": "!="}
LOGIC = {"and", "or", "not"}

_AST_BINARY = {ast.Add: "+", ast.Sub: "-", ast.Mult: "*", ast.Div: "/", ast.Pow: "**", ast.Mod: "%"}
_AST_COMPARE = {ast.Lt: "<", ast.LtE: "<=", ast.Gt: ">", ast.GtE: ">=", ast.Eq: "==", ast.NotEq: "!="}

MAX_LENGTH = 2000
MAX_DEPTH = 60
#: The largest magnitude a number may have: a float's (about 1.8e308). A literal beyond it (an
#: integer of 309 digits, ``1e400``) is refused when parsed, not met as infinity mid-integration.
LARGEST = sys.float_info.max


# --------------------------------------------------------------------------------------------
# Parsing


def parse(text: str | float | int) -> Node:
    """Parse and check an expression; numbers pass straight through.

    Trees are immutable, so the parse of each distinct text is cached.

    Raises ExpressionError naming the fault and its position for anything outside the language:
    unknown functions, attribute access other than ``ID.e/.f/.p/.q``, strings, subscripts,
    lambdas, keyword arguments, ``__dunder__`` names, ...
    """
    if isinstance(text, bool):
        raise ExpressionError("a truth value is not a number", str(text))
    if isinstance(text, (int, float)):
        return Num(_literal(text, _number_text(text), None))
    if not isinstance(text, str):
        raise ExpressionError("an expression must be a number or text", repr(text))
    return _parse_text(text)


@lru_cache(maxsize=4096)
def _parse_text(text: str) -> Node:
    if not text.strip():
        raise ExpressionError("the expression is empty", text)
    if len(text) > MAX_LENGTH:
        raise ExpressionError(f"the expression is longer than {MAX_LENGTH} characters", text[:40] + "...")
    stripped = text.strip()
    source = _Source(stripped, lead=len(text) - len(text.lstrip()))
    try:
        tree = ast.parse(stripped, mode="eval")
    except (RecursionError, MemoryError):  # (Python's parser has a stack of its own)
        raise ExpressionError("the expression is nested too deeply", text) from None
    except UnicodeError:
        raise ExpressionError(
            "the expression holds a character that is not valid text (a lone surrogate)", text
        ) from None
    except SyntaxError as exc:
        # Python reports no offset when the text ends too early: the fault is at its end
        if exc.offset and exc.lineno:
            position = source.position(exc.lineno, exc.offset - 1)
        else:
            position = source.lead + len(stripped) + 1
        raise ExpressionError(f"syntax error: {exc.msg}", text, position) from None
    return _convert(tree.body, text, 0, source)


class _Source:
    """Positions in an expression's text as its user wrote it: 1-based character counts from the
    start of the whole text, across lines, whatever the characters (Python's parser gives a
    line and, in its tree, a UTF-8 byte column)."""

    def __init__(self, stripped: str, lead: int):
        self.lead = lead
        self.lines = stripped.split("\n")
        self.starts = [0]
        for line in self.lines[:-1]:
            self.starts.append(self.starts[-1] + len(line) + 1)

    def position(self, lineno: int, column: int) -> int:
        """The position of a (1-based line, 0-based character column) of the stripped text."""
        line = min(max(lineno, 1), len(self.lines)) - 1
        return self.lead + self.starts[line] + column + 1

    def of(self, node: ast.AST) -> int:
        """The position where a parsed node starts."""
        lineno = getattr(node, "lineno", 1)
        line = self.lines[min(max(lineno, 1), len(self.lines)) - 1]
        column = len(line.encode("utf-8")[: getattr(node, "col_offset", 0)].decode("utf-8", errors="ignore"))
        return self.position(lineno, column)


def _literal(value: int | float, text: str, position: int | None) -> float:
    """A number as written, as a float; refused when it is not finite or past a float's range."""
    if isinstance(value, int) and abs(value) > LARGEST or isinstance(value, float) and math.isinf(value):
        raise ExpressionError(
            "the number is too large (beyond 1.8e308, a float's range): write a smaller one", text, position
        )
    if isinstance(value, float) and math.isnan(value):
        raise ExpressionError("the number is not a number (NaN)", text, position)
    return float(value)


def _number_text(value: int | float) -> str:
    """A number for a message (an integer past a float's range is not printed whole)."""
    if isinstance(value, int) and abs(value) > LARGEST:
        return f"an integer of {len(format(value, 'x')) * 1.2:.0f} digits or so"
    return repr(value)


def _constant(node: Node, text: str, position: int) -> Node:
    """A part of an expression without variables must have a finite value: ``0/0``,
    ``10**10000``, ``log(0)`` or ``1e308*10`` are refused where they are written (they would
    fail, or give infinity, at every instant of a simulation)."""
    if isinstance(node, Num):
        value = node.value
    elif isinstance(node, Op) and node.args and all(isinstance(a, Num) for a in node.args):
        try:
            value = evaluate(node, lambda key: math.nan)
        except ZeroDivisionError:
            raise ExpressionError("division by zero", text, position) from None
        except OverflowError:
            value = math.inf
        except (ArithmeticError, ValueError) as exc:
            raise ExpressionError(
                f"this constant is undefined ({node.op} of these numbers: {exc})", text, position
            ) from None
    else:
        return node
    if not math.isfinite(value):
        raise ExpressionError(
            "this constant overflows (its value is beyond 1.8e308, a float's range): make it smaller", text, position
        )
    return node


def _convert(node: ast.AST, text: str, depth: int, source: _Source) -> Node:
    pos = source.of(node)
    if depth > MAX_DEPTH:
        raise ExpressionError("the expression is nested too deeply", text, pos)
    return _constant(_convert_node(node, text, depth, source, pos), text, pos)


def _convert_node(node: ast.AST, text: str, depth: int, source: _Source, pos: int) -> Node:
    def sub(n: ast.AST) -> Node:
        return _convert(n, text, depth + 1, source)

    if isinstance(node, ast.Constant):
        if isinstance(node.value, bool) or not isinstance(node.value, (int, float)):
            raise ExpressionError(f"only numbers are allowed, not {type(node.value).__name__}", text, pos)
        return Num(_literal(node.value, text, pos))
    if isinstance(node, ast.Name):
        if node.id.startswith("__"):
            raise ExpressionError(f"name {node.id!r} is not allowed", text, pos)
        if node.id in CONSTANTS:
            return Num(CONSTANTS[node.id])
        if node.id in FUNCTIONS:
            raise ExpressionError(f"{node.id} is a function: call it, e.g. {node.id}(x)", text, pos)
        return Name(node.id, pos)
    if isinstance(node, ast.Attribute):
        # ID.e/.f/.p/.q of an element or bond, or NAME.COLUMN of a data set (a column is an
        # identifier without a leading _, so no dunder of any kind): which one is resolved later
        if (
            not isinstance(node.value, ast.Name)
            or not (node.attr in ATTRIBUTES or _COLUMN.fullmatch(node.attr))
            or node.value.id.startswith("__")
        ):
            raise ExpressionError(
                "attribute access is not allowed, except ID.e, ID.f, ID.p, ID.q of an element or bond "
                "and NAME.COLUMN of a data set",
                text,
                pos,
            )
        return Ref(node.value.id, node.attr, pos)
    if isinstance(node, ast.BinOp):
        if isinstance(node.op, ast.BitXor):
            raise ExpressionError("'^' is not a power here: write a**b", text, pos)
        op = _AST_BINARY.get(type(node.op))
        if op is None:
            raise ExpressionError(f"operator {type(node.op).__name__} is not allowed", text, pos)
        left, right = sub(node.left), sub(node.right)
        if op in ("/", "%") and right == ZERO:
            raise ExpressionError("division by zero", text, pos)
        return make(op, left, right)  # + and - become sums, numbers fold
    if isinstance(node, ast.UnaryOp):
        if isinstance(node.op, ast.USub):
            a = sub(node.operand)
            return Num(-a.value) if isinstance(a, Num) else Op("neg", (a,))
        if isinstance(node.op, ast.UAdd):
            return sub(node.operand)
        if isinstance(node.op, ast.Not):
            return Op("not", (sub(node.operand),))
        raise ExpressionError(f"operator {type(node.op).__name__} is not allowed", text, pos)
    if isinstance(node, ast.Compare):
        parts = []
        left = node.left
        for op_node, right in zip(node.ops, node.comparators, strict=True):
            op = _AST_COMPARE.get(type(op_node))
            if op is None:
                raise ExpressionError(f"comparison {type(op_node).__name__} is not allowed", text, pos)
            parts.append(Op(op, (sub(left), sub(right))))
            left = right
        return parts[0] if len(parts) == 1 else Op("and", tuple(parts))
    if isinstance(node, ast.BoolOp):
        return Op("and" if isinstance(node.op, ast.And) else "or", tuple(sub(v) for v in node.values))
    if isinstance(node, ast.IfExp):
        return Op("where", (sub(node.test), sub(node.body), sub(node.orelse)))
    if isinstance(node, ast.Call):
        if not isinstance(node.func, ast.Name) or node.func.id not in FUNCTIONS:
            name = node.func.id if isinstance(node.func, ast.Name) else ast.unparse(node.func)
            allowed = ", ".join(sorted(FUNCTIONS))
            raise ExpressionError(f"unknown function {name!r} (allowed: {allowed})", text, pos)
        if node.keywords or any(isinstance(a, ast.Starred) for a in node.args):
            raise ExpressionError(f"{node.func.id}() takes plain positional arguments only", text, pos)
        fn = FUNCTIONS[node.func.id]
        lo, hi = fn.arity
        n = len(node.args)
        if n < lo or (hi is not None and n > hi):
            want = f"{lo}" if lo == hi else f"at least {lo}" if hi is None else f"{lo} to {hi}"
            raise ExpressionError(f"{fn.name}() takes {want} argument(s), got {n}", text, pos)
        return Op(fn.name, tuple(sub(a) for a in node.args))
    kind = type(node).__name__
    raise ExpressionError(f"{kind} is not allowed in an expression", text, pos)


# --------------------------------------------------------------------------------------------
# Walking and rewriting


def walk(node: Node) -> Iterator[Node]:
    """Every node of the tree, parents first."""
    stack = [node]
    while stack:
        n = stack.pop()
        yield n
        stack.extend(n.children())


def names(node: Node) -> list[Name | Ref]:
    """The Names and Refs of an unresolved tree, in order of appearance."""
    out = [n for n in walk(node) if isinstance(n, (Name, Ref))]
    out.sort(key=lambda n: n.position)
    return out


def variables(node: Node) -> set[str]:
    """Keys of the resolved variables a tree reads.

    Walked by hand rather than through ``walk``: the analysis of a 10,000-bond chain asks
    66,000 times, and the generator and ``children`` calls were 2.5x the cost of this loop
    (``tests/engine/test_analysis_fast_paths.py`` compares the two)."""
    out: set[str] = set()
    stack = [node]
    while stack:
        n = stack.pop()
        kind = type(n)
        if kind is Var:
            out.add(n.key)  # pyright: ignore[reportAttributeAccessIssue]  (a Var by its type)
        elif kind is Op:
            stack.extend(n.args)  # pyright: ignore[reportAttributeAccessIssue]  (an Op by its type)
        elif kind is not Num and kind is not Name and kind is not Ref:  # (a kind of node added later)
            stack.extend(n.children())
            if isinstance(n, Var):
                out.add(n.key)
    return out


def renamed(node: Node, names: Mapping[str, str]) -> Node:
    """``substitute`` of each Var whose key ``names`` maps by a Var of the new key (the same
    tree, rebuilt through the same constructors), without a call per leaf: 3x faster on the
    28,000 assignments of a 10,000-bond chain, whose aliases are followed this way."""
    kind = type(node)
    if kind is Var:
        new = names.get(node.key)  # pyright: ignore[reportAttributeAccessIssue]  (a Var by its type)
        return node if new is None else Var(new)
    if kind is Op:
        old_args: tuple[Node, ...] = node.args  # pyright: ignore[reportAttributeAccessIssue]  (an Op by its type)
        args = tuple([renamed(a, names) for a in old_args])
        if args == old_args:
            return node
        return make(node.op, *args)  # pyright: ignore[reportAttributeAccessIssue]
    if kind is Num or kind is Name or kind is Ref:
        return node
    return substitute(node, lambda n: Var(names[n.key]) if isinstance(n, Var) and n.key in names else None)


class _Folded(Exception):
    """A rebuilt operator folded (or a kind of node ``renamed_reading`` does not walk)."""


def renamed_reading(node: Node, names: Mapping[str, str]) -> tuple[Node, set[str]]:
    """``renamed(node, names)`` and the keys of the variables it reads (``variables`` of it), in
    one walk: the equations rename and then read the 14,000 assignments of a 10,000-bond chain.
    Where a rebuilt operator folds (it could drop a variable), the result is read again."""
    reads: set[str] = set()
    try:
        return _renamed_reading(node, names, reads), reads
    except _Folded:
        out = renamed(node, names)
        return out, variables(out)


def _renamed_reading(node: Node, names: Mapping[str, str], reads: set[str]) -> Node:
    kind = type(node)
    if kind is Var:
        key: str = node.key  # pyright: ignore[reportAttributeAccessIssue]  (a Var by its type)
        new = names.get(key)
        if new is None:
            reads.add(key)
            return node
        reads.add(new)
        return Var(new)
    if kind is Op:
        old_args: tuple[Node, ...] = node.args  # pyright: ignore[reportAttributeAccessIssue]  (an Op by its type)
        new_args: list[Node] = []
        changed = False  # (an argument not the one it was: renamed, so unequal to it too)
        for a in old_args:
            if type(a) is Var:  # (most arguments: read here rather than in a call of their own)
                key = a.key  # pyright: ignore[reportAttributeAccessIssue]
                new = names.get(key)
                if new is None:
                    reads.add(key)
                else:
                    reads.add(new)
                    a = Var(new)
                    changed = True
            else:
                b = _renamed_reading(a, names, reads)
                if b is not a:
                    a, changed = b, True
            new_args.append(a)
        if not changed:
            return node
        args = tuple(new_args)
        out = make(node.op, *args)  # pyright: ignore[reportAttributeAccessIssue]
        if type(out) is not Op or out.args != args:  # pyright: ignore[reportAttributeAccessIssue]
            raise _Folded
        return out
    if kind is Num or kind is Name or kind is Ref:
        return node
    raise _Folded


def substitute(node: Node, replace: Callable[[Node], Node | None]) -> Node:
    """Rebuild the tree bottom-up, with ``replace(leaf)`` standing for each leaf it maps (not None).

    Operators are rebuilt through the simplifying constructors, so substituted constants fold.
    """
    if isinstance(node, Op):
        args = tuple(substitute(a, replace) for a in node.args)
        if args == node.args:
            return node
        return make(node.op, *args)
    new = replace(node)
    return node if new is None else new


# --------------------------------------------------------------------------------------------
# Simplifying constructors (what the equation generator builds trees with)

ZERO = Num(0.0)
ONE = Num(1.0)


def num(value: float) -> Num:
    return Num(float(value))


def add(*terms: Node) -> Node:
    """A sum with numbers folded, zeros dropped and nested sums flattened."""
    flat: list[Node] = []
    const = 0.0
    for t in terms:
        for u in t.args if isinstance(t, Op) and t.op == "sum" else (t,):
            if isinstance(u, Num):
                const += u.value
            else:
                flat.append(u)
    if const != 0.0 or not flat:
        flat.append(Num(const))
    return flat[0] if len(flat) == 1 else Op("sum", tuple(flat))


def neg(a: Node) -> Node:
    if isinstance(a, Num):
        return Num(-a.value)
    if isinstance(a, Op) and a.op == "neg":
        return a.args[0]
    if isinstance(a, Op) and a.op == "sum":
        return add(*(neg(t) for t in a.args))
    if isinstance(a, Op) and a.op == "*" and isinstance(a.args[0], Num):
        return mul(Num(-a.args[0].value), a.args[1])
    return Op("neg", (a,))


def sub(a: Node, b: Node) -> Node:
    return add(a, neg(b))


def mul(a: Node, b: Node) -> Node:
    if isinstance(a, Num) and isinstance(b, Num):
        return Num(a.value * b.value)
    if isinstance(b, Num):
        a, b = b, a
    if isinstance(a, Num):
        if a.value == 0.0:
            return ZERO
        if a.value == 1.0:
            return b
        if a.value == -1.0:
            return neg(b)
    if isinstance(b, Op) and b.op == "neg":
        return neg(mul(a, b.args[0]))
    if isinstance(a, Op) and a.op == "neg":
        return neg(mul(a.args[0], b))
    if isinstance(b, Op) and b.op == "/" and b.args[0] == ONE:  # a * (1/c) -> a/c
        return div(a, b.args[1])
    if isinstance(a, Op) and a.op == "/" and a.args[0] == ONE:
        return div(b, a.args[1])
    return Op("*", (a, b))


def div(a: Node, b: Node) -> Node:
    """A quotient with numbers folded. ``0/b`` folds to 0 only when ``b`` is a non-zero number:
    where ``b`` may vanish, the quotient stays, so that 0/0 fails where it happens instead of
    silently reading 0."""
    if isinstance(b, Num):
        if b.value == 1.0:
            return a
        if isinstance(a, Num) and b.value != 0.0:
            return Num(a.value / b.value)
    if isinstance(a, Op) and a.op == "neg":
        return neg(div(a.args[0], b))
    if isinstance(b, Op) and b.op == "neg":
        return neg(div(a, b.args[0]))
    return Op("/", (a, b))


def make(op: str, *args: Node) -> Node:
    """Build an operator node, folding constants where that is exact."""
    if op == "sum":
        return add(*args)
    if op == "+":
        return add(*args)
    if op == "-":
        return sub(*args)
    if op == "neg":
        return neg(*args)
    if op == "*":
        return mul(*args)
    if op == "/":
        return div(*args)
    numbers = [a.value for a in args if isinstance(a, Num)]
    if len(numbers) == len(args) and op in FUNCTIONS:
        try:
            return Num(float(FUNCTIONS[op].scalar(*numbers)))
        except (ValueError, OverflowError, ZeroDivisionError):
            pass
    if op == "**" and isinstance(args[1], Num) and args[1].value == 1.0:
        return args[0]
    return Op(op, tuple(args))


# --------------------------------------------------------------------------------------------
# Analysis of trees


def is_affine(node: Node, unknowns: set[str]) -> bool:
    """True if the tree is affine (linear plus a constant) in the variables ``unknowns``."""

    def depends(n: Node) -> bool:
        return any(isinstance(m, Var) and m.key in unknowns for m in walk(n))

    def affine(n: Node) -> bool:
        if not depends(n):
            return True
        if isinstance(n, Var):
            return True
        if isinstance(n, Op):
            if n.op in ("sum", "neg", "+", "-"):
                return all(affine(a) for a in n.args)
            if n.op == "*":
                a, b = n.args
                return (not depends(a) and affine(b)) or (not depends(b) and affine(a))
            if n.op == "/":
                return not depends(n.args[1]) and affine(n.args[0])
        return False

    return affine(node)


def _quotient(derivative: Node, b: Node) -> Node:
    """A term of a derivative: zero when its numerator is a derivative that vanishes
    identically (the term is absent, not a 0/b that could be read at b = 0)."""
    return ZERO if derivative == ZERO else div(derivative, b)


def diff(node: Node, key: str) -> Node:
    """The partial derivative of a resolved tree with respect to variable ``key``.

    Piecewise functions (min, max, abs, sign, step, clip, where) are differentiated piecewise;
    comparisons and pulses have zero derivative almost everywhere.
    """
    if isinstance(node, Num):
        return ZERO
    if isinstance(node, Var):
        return ONE if node.key == key else ZERO
    if not isinstance(node, Op):
        raise TypeError(f"cannot differentiate unresolved {node!r}")
    if key not in variables(node):
        return ZERO
    a = node.args
    d = [diff(x, key) for x in a]
    op = node.op
    if op == "sum":
        return add(*d)
    if op == "neg":
        return neg(d[0])
    if op == "*":
        return add(mul(d[0], a[1]), mul(a[0], d[1]))
    if op == "/":
        return sub(_quotient(d[0], a[1]), _quotient(mul(a[0], d[1]), make("**", a[1], Num(2.0))))
    if op == "**":
        base, expo = a
        if isinstance(expo, Num):
            return mul(mul(expo, make("**", base, Num(expo.value - 1.0))), d[0])
        return mul(node, add(mul(d[1], make("log", base)), _quotient(mul(expo, d[0]), base)))
    chain = {
        "sin": lambda x: make("cos", x),
        "cos": lambda x: neg(make("sin", x)),
        "tan": lambda x: div(ONE, make("**", make("cos", x), Num(2.0))),
        "exp": lambda x: make("exp", x),
        "log": lambda x: div(ONE, x),
        "log10": lambda x: div(ONE, mul(Num(math.log(10.0)), x)),
        "sqrt": lambda x: div(Num(0.5), make("sqrt", x)),
        "sinh": lambda x: make("cosh", x),
        "cosh": lambda x: make("sinh", x),
        "tanh": lambda x: sub(ONE, make("**", make("tanh", x), Num(2.0))),
        "asin": lambda x: div(ONE, make("sqrt", sub(ONE, make("**", x, Num(2.0))))),
        "acos": lambda x: neg(div(ONE, make("sqrt", sub(ONE, make("**", x, Num(2.0)))))),
        "atan": lambda x: div(ONE, add(ONE, make("**", x, Num(2.0)))),
        "abs": lambda x: make("sign", x),
        "ramp": lambda x: make("step", x),
    }
    if op in chain:
        return mul(chain[op](a[0]), d[0])
    if op in ("sign", "step", "pulse") or op in COMPARE or op in LOGIC:
        return ZERO
    if op == "%":
        return d[0]
    if op == "atan2":
        y, x = a
        r2 = add(make("**", x, Num(2.0)), make("**", y, Num(2.0)))
        return _quotient(sub(mul(x, d[0]), mul(y, d[1])), r2)
    if op in ("min", "max"):
        best, dbest = a[0], d[0]
        cmp = "<" if op == "min" else ">"
        for x, dx in zip(a[1:], d[1:], strict=True):
            dbest = make("where", make(cmp, x, best), dx, dbest)
            best = make(op, best, x)
        return dbest
    if op == "where":
        return make("where", a[0], d[1], d[2])
    if op == "clip":
        x, lo, hi = a
        return make("where", make("<", x, lo), d[1], make("where", make(">", x, hi), d[2], d[0]))
    raise ValueError(f"no derivative known for {op}")


# --------------------------------------------------------------------------------------------
# Emitting Python source (for the compiled right-hand side) and LaTeX (for display)

_PRECEDENCE = {
    "or": 1,
    "and": 2,
    "not": 3,
    "cmp": 4,
    "sum": 5,
    "+": 5,
    "-": 5,
    "*": 6,
    "/": 6,
    "%": 6,
    "neg": 7,
    "**": 8,
}


def _sum_text(args: tuple[Node, ...], emit: Callable[[Node, int], str], p: int, number: Callable[[float], str]) -> str:
    """A sum printed with subtractions for negated terms, negative numbers and negative products
    (shared by the code and the LaTeX printers; ``number`` prints a positive number)."""
    parts = [emit(args[0], p)]
    for a in args[1:]:
        if isinstance(a, Op) and a.op == "neg":
            parts.append(" - " + emit(a.args[0], p + 1))
        elif isinstance(a, Num) and a.value < 0:
            parts.append(" - " + number(-a.value))
        elif (product := _negative_product(a)) is not None:
            lead, rest = product
            parts.append(" - " + emit(mul(Num(-lead.value), rest), p + 1))
        else:
            parts.append(" + " + emit(a, p))
    return "".join(parts)


def _negative_product(node: Node) -> tuple[Num, Node] | None:
    """A product with a negative number in front, printed as a subtraction inside sums: that
    number and the other factor (None for any other node)."""
    if isinstance(node, Op) and node.op == "*" and isinstance(node.args[0], Num) and node.args[0].value < 0:
        return node.args[0], node.args[1]
    return None


def _prec(node: Node) -> int:
    if isinstance(node, Op):
        if node.op in COMPARE:
            return _PRECEDENCE["cmp"]
        if node.op == "neg" and isinstance(node.args[0], Op) and node.args[0].op in ("*", "/", "%"):
            return _PRECEDENCE["*"]  # printed -a*b: binds like a product
        return _PRECEDENCE.get(node.op, 10)
    if isinstance(node, Num) and node.value < 0:
        return _PRECEDENCE["neg"]
    return 10


def to_python(node: Node, slot: Callable[[str], str], array: bool = False, functions: str = "_fn_") -> str:
    """Python source for a resolved tree.

    ``slot(key)`` gives the source for a variable (chosen by the engine, e.g. ``x[3]``); functions
    are called as ``_fn_<name>`` helpers from ``namespace(array)``. With ``array`` the code works
    on numpy arrays element-wise (comparisons and logic through numpy).
    """

    def emit(n: Node, parent: int = 0) -> str:
        if isinstance(n, Num):
            text = repr(float(n.value))
            if text in ("inf", "-inf", "nan"):
                text = f"_float({text!r})"
            return f"({text})" if n.value < 0 and parent >= _PRECEDENCE["neg"] else text
        if isinstance(n, Var):
            return slot(n.key)
        if not isinstance(n, Op):
            raise TypeError(f"unresolved name in tree: {n!r}")
        op, args = n.op, n.args
        p = _prec(n)
        if op == "sum":
            text = _sum_text(args, emit, p, repr)
        elif op == "neg":  # -a*b reads as -(a*b): the same value, no parentheses needed
            text = "-" + emit(args[0], _PRECEDENCE["*"])
        elif op == "**" and functions:  # real powers: a negative base to a fractional power is a
            # domain error (math.pow raises, numpy gives nan), never a complex number
            return f"{functions}pow({emit(args[0])}, {emit(args[1])})"
        elif op in BINARY:
            right_p = p if op == "**" else p + 1
            left_p = p + 1 if op == "**" else p
            text = f"{emit(args[0], left_p)} {BINARY[op]} {emit(args[1], right_p)}"
        elif op in COMPARE:
            text = f"{emit(args[0], p + 1)} {op} {emit(args[1], p + 1)}"
            if array:  # a float array, as in scalar code (numpy bools add as 'or' and cannot subtract)
                return f"(({text}) + 0.0)"
        elif op in ("and", "or"):
            if array:
                fn = "_np_and" if op == "and" else "_np_or"
                return f"{fn}({', '.join(emit(a) for a in args)})"
            return f"(1.0 if {f' {op} '.join(emit(a, p + 1) for a in args)} else 0.0)"
        elif op == "not":
            return f"_np_not({emit(args[0])})" if array else f"(0.0 if {emit(args[0])} else 1.0)"
        elif op == "where" and not array:
            return f"({emit(args[1], 1)} if {emit(args[0], 1)} else {emit(args[2], 1)})"
        else:
            return f"{functions}{op}({', '.join(emit(a) for a in args)})"
        return f"({text})" if p < parent else text

    return emit(node)


def unparse(node: Node, rename: Callable[[Name | Ref], str] | None = None) -> str:
    """Expression text (in this language) for an unresolved tree, with names optionally renamed.

    ``parse(unparse(tree))`` gives back an equivalent tree; modules use it to give the names
    inside an instance the instance's prefix.
    """
    rename = rename or (lambda n: n.name if isinstance(n, Name) else f"{n.owner}.{n.attr}")
    marked = substitute(node, lambda n: Var(rename(n)) if isinstance(n, (Name, Ref)) else None)
    return to_python(marked, lambda key: key, functions="")


def namespace(array: bool = False) -> dict[str, object]:
    """The only names compiled code can see: the whitelisted functions and nothing else."""
    ns: dict[str, object] = {"__builtins__": {}, "_float": float}
    for f in FUNCTIONS.values():
        ns[f"_fn_{f.name}"] = f.array if array else f.scalar
    ns["_fn_pow"] = np.power if array else math.pow
    ns["_np_and"] = lambda *a: np.logical_and.reduce(a).astype(float)
    ns["_np_or"] = lambda *a: np.logical_or.reduce(a).astype(float)
    ns["_np_not"] = lambda a: np.logical_not(a).astype(float)
    return ns


GREEK = (
    "alpha beta gamma delta epsilon zeta eta theta iota kappa lambda mu nu xi pi rho sigma tau "
    "upsilon phi chi psi omega"
).split()
_GREEK_UPPER = {"Gamma", "Delta", "Theta", "Lambda", "Xi", "Pi", "Sigma", "Phi", "Psi", "Omega"}


def latex_name(name: str) -> str:
    """A name as a LaTeX symbol: ``r1A`` -> ``r_{1A}``, ``thetaA`` -> ``\\theta_{A}``,
    ``tau1_0`` -> ``\\tau_{1,0}``; a module's prefix goes up: ``link1__R31`` ->
    ``R_{31}^{\\mathrm{link1}}``. Always valid LaTeX, whatever the identifier; any other text
    (a junction's label) is set upright as plain text, see :func:`latex_text`."""
    if not _IDENTIFIER.fullmatch(name):
        return latex_text(name)
    if "__" in name.strip("_"):
        inst, rest = name.strip("_").split("__", 1)
        return f"{latex_name(rest)}^{{\\mathrm{{{_latex_escape(inst)}}}}}"
    name = name.strip("_") or "_"
    base, rest = name[0], name[1:]
    for g in sorted(GREEK + list(_GREEK_UPPER), key=len, reverse=True):
        if name.startswith(g) and (len(name) == len(g) or not name[len(g)].islower()):
            base, rest = "\\" + g, name[len(g) :]
            break
    rest = ",".join(part for part in rest.split("_") if part)
    return f"{base}_{{{_latex_escape(rest)}}}" if rest else base


def latex_subscripted(letter: str, name: str) -> str:
    """``letter`` with an element or bond id as its subscript (``p_{JA}``); a module's prefix
    goes up as a superscript: ``p``, ``link1__Jx`` -> ``p_{Jx}^{\\mathrm{link1}}``."""
    inst, sep, inner = name.rpartition("__")
    text = f"{letter}_{{{_latex_escape(inner)}}}"
    return f"{text}^{{\\mathrm{{{_latex_escape(inst)}}}}}" if sep and inst else text


def _latex_escape(s: str) -> str:
    return s.replace("_", r"\_")


_IDENTIFIER = re.compile(r"[A-Za-z_][A-Za-z0-9_]*")
#: Text-mode spellings of the characters that LaTeX reads as commands or groups.
_TEXT_ESCAPES = {
    "\\": r"\textbackslash{}",
    "{": r"\{",
    "}": r"\}",
    "$": r"\$",
    "&": r"\&",
    "#": r"\#",
    "%": r"\%",
    "_": r"\_",
    "^": r"\textasciicircum{}",
    "~": r"\textasciitilde{}",
}
#: Longest user text set in an equation; a label is a short name (``JA``, ``junction A``).
MAX_LATEX_TEXT = 64


def latex_text(text: str) -> str:
    """User text (a label) as LaTeX that only prints it: ``\\text{...}`` with every character
    LaTeX would act on escaped, control characters dropped and the length capped, so a label such
    as ``\\href{javascript:...}{x}`` or ``\\def\\a{\\a\\a}`` shows as those characters."""
    shown = "".join(ch for ch in text[:MAX_LATEX_TEXT] if ch.isprintable())
    return r"\text{" + "".join(_TEXT_ESCAPES.get(ch, ch) for ch in shown) + "}"


# --------------------------------------------------------------------------------------------
# Reading forms (for the equations shown, never for the compiled code)


def solved_for(tree: Node, key: str) -> Node | None:
    """``key`` from the equation ``key = tree`` when ``tree`` is affine in it, as a reader would
    write it: ``key = c D / N`` with ``1 - d tree/d key = N / D`` over one denominator (the fluid
    piston's ``I_f (P - ...) / (I_f + A^2 m)``). None when the tree is not affine in ``key`` or
    the coefficient vanishes identically (a singular loop)."""
    if not is_affine(tree, {key}):
        return None
    slope = diff(tree, key)
    if key in variables(slope):
        return None
    rest = _without_zero_quotients(substitute(tree, lambda n: ZERO if isinstance(n, Var) and n.key == key else None))
    minus = neg(slope)
    numerator, denominator = _fraction(
        Op("sum", (ONE, *(minus.args if isinstance(minus, Op) and minus.op == "sum" else (minus,))))
    )
    numerator, denominator = tidy(numerator), tidy(denominator)
    if numerator == ZERO:
        return None
    top, bottom = _fraction(rest)
    if bottom == denominator:  # (c / D) D / N: the D's cancel
        top, denominator = tidy(top), ONE
    else:
        top = rest
    top = tidy(mul(denominator, top))
    return top if numerator == ONE else div(top, numerator)


def _without_zero_quotients(node: Node) -> Node:
    """The tree with each ``0 / b`` read as 0 (for display: the compiled code keeps them)."""
    if not isinstance(node, Op):
        return node
    args = tuple(_without_zero_quotients(a) for a in node.args)
    if node.op == "/" and args[0] == ZERO:
        return ZERO
    return node if args == node.args else make(node.op, *args)


def _fraction(node: Node) -> tuple[Node, Node]:
    """A tree as numerator and denominator (products and sums of quotients over one denominator)."""
    if not isinstance(node, Op):
        return node, ONE
    if node.op == "neg":
        n, d = _fraction(node.args[0])
        return neg(n), d
    if node.op == "*":
        (n1, d1), (n2, d2) = _fraction(node.args[0]), _fraction(node.args[1])
        return mul(n1, n2), mul(d1, d2)
    if node.op == "/":
        (n1, d1), (n2, d2) = _fraction(node.args[0]), _fraction(node.args[1])
        return mul(n1, d2), mul(d1, n2)
    if node.op == "sum":
        parts = [_fraction(a) for a in node.args]
        dens = list(dict.fromkeys(d for _, d in parts if d != ONE))
        if not dens:
            return node, ONE
        terms = []
        for n, d in parts:
            others = [x for x in dens if x != d]
            factor = others[0] if others else ONE
            for x in others[1:]:
                factor = mul(factor, x)
            terms.append(mul(n, factor))
        common = dens[0]
        for x in dens[1:]:
            common = mul(common, x)
        return add(*terms), common
    return node, ONE


def tidy(node: Node) -> Node:
    """A product with its numbers gathered in front and a factor met twice written as a power
    (``-(3 (x^2 y))`` for ``(-3 x^2) y``, ``A^2 m`` for ``A (m A)``), through sums; other nodes
    as they are."""
    if not isinstance(node, Op):
        return node
    if node.op == "sum":
        return add(*(tidy(a) for a in node.args))
    if node.op not in ("*", "neg"):
        return node
    coefficient = 1.0
    factors: dict[Node, float] = {}

    def gather(n: Node) -> None:
        nonlocal coefficient
        if isinstance(n, Num):
            coefficient *= n.value
        elif isinstance(n, Op) and n.op == "neg":
            coefficient = -coefficient
            gather(n.args[0])
        elif isinstance(n, Op) and n.op == "*":
            gather(n.args[0])
            gather(n.args[1])
        elif isinstance(n, Op) and n.op == "**" and isinstance(n.args[1], Num):
            factors[n.args[0]] = factors.get(n.args[0], 0.0) + n.args[1].value
        else:
            n = tidy(n)
            factors[n] = factors.get(n, 0.0) + 1.0

    gather(node)
    out: Node | None = None
    for base, power in factors.items():
        term = base if power == 1.0 else make("**", base, Num(power))
        out = term if out is None else Op("*", (out, term))
    if out is None:
        return Num(coefficient)
    if coefficient == 0.0:
        return ZERO
    if coefficient == -1.0:
        return neg(out)
    if coefficient < 0:
        return neg(mul(Num(-coefficient), out))
    return mul(Num(coefficient), out)


def to_latex(node: Node, symbol: Callable[[str], str]) -> str:
    """LaTeX for a resolved tree; ``symbol(key)`` gives each variable's symbol."""

    def emit(n: Node, parent: int = 0) -> str:
        if isinstance(n, Num):
            text = _latex_number(n.value)
            return f"\\left({text}\\right)" if n.value < 0 and parent >= _PRECEDENCE["neg"] else text
        if isinstance(n, Var):
            return symbol(n.key)
        assert isinstance(n, Op)
        op, args = n.op, n.args
        p = _prec(n)
        if op == "sum":
            text = _sum_text(args, emit, p, _latex_number)
        elif op == "neg":
            text = "-" + emit(args[0], _PRECEDENCE["*"])
        elif op == "*":
            left, right = emit(args[0], p), emit(args[1], p)
            sep = r" \cdot " if isinstance(args[1], Num) or (isinstance(args[0], Num) and right[:1].isdigit()) else " "
            text = f"{left}{sep}{right}"
        elif op == "/" and isinstance(args[1], Op) and args[1].op == "/" and args[1].args[0] == ONE:
            return emit(mul(args[1].args[1], args[0]), parent)  # q / (1/k) reads k q
        elif op == "/":
            return rf"\frac{{{emit(args[0])}}}{{{emit(args[1])}}}"
        elif op == "**":
            text = f"{emit(args[0], p + 1)}^{{{emit(args[1])}}}"
        elif op == "%":
            text = rf"{emit(args[0], p + 1)} \bmod {emit(args[1], p + 1)}"
        elif op in COMPARE:
            sym = {"<": "<", "<=": r"\le", ">": ">", ">=": r"\ge", "==": "=", "!=": r"\ne"}[op]
            text = f"{emit(args[0], p + 1)} {sym} {emit(args[1], p + 1)}"
        elif op in ("and", "or"):
            text = (r" \land " if op == "and" else r" \lor ").join(emit(a, p + 1) for a in args)
        elif op == "not":
            text = r"\lnot " + emit(args[0], p)
        elif op == "abs":
            return rf"\left|{emit(args[0])}\right|"
        elif op == "sqrt":
            return rf"\sqrt{{{emit(args[0])}}}"
        elif op == "where":
            return (
                rf"\begin{{cases}} {emit(args[1])} & {emit(args[0])} \\ "
                rf"{emit(args[2])} & \text{{otherwise}} \end{{cases}}"
            )
        else:
            fn = FUNCTIONS[op]
            head = fn.latex or rf"\operatorname{{{op}}}"
            return rf"{head}\left({', '.join(emit(a) for a in args)}\right)"
        return rf"\left({text}\right)" if p < parent else text

    return emit(node)


def _latex_number(v: float) -> str:
    if not math.isfinite(v):
        return r"\infty" if v > 0 else r"-\infty" if v < 0 else r"\mathrm{NaN}"
    if v == int(v) and abs(v) < 1e6:
        return str(int(v))
    if v == math.pi:
        return r"\pi"
    text = f"{v:.6g}"
    if "e" in text:
        mant, exp = text.split("e")
        return rf"{mant} \times 10^{{{int(exp)}}}"
    return text


def evaluate(node: Node, values: Callable[[str], float]) -> float:
    """Evaluate a resolved tree with Python floats (for parameters and initial values, not hot paths)."""
    if isinstance(node, Num):
        return node.value
    if isinstance(node, Var):
        return values(node.key)
    if not isinstance(node, Op):
        raise TypeError(f"unresolved name in tree: {node!r}")
    op = node.op
    if op == "where":
        c = evaluate(node.args[0], values)
        return evaluate(node.args[1] if c else node.args[2], values)
    args = [evaluate(a, values) for a in node.args]
    if op == "sum":
        return math.fsum(args)
    if op == "neg":
        return -args[0]
    if op in BINARY:
        a, b = args
        return _SCALAR_BINARY[op](a, b)
    if op in COMPARE:
        a, b = args
        return float({"<": a < b, "<=": a <= b, ">": a > b, ">=": a >= b, "==": a == b, "!=": a != b}[op])
    if op == "and":
        return float(all(args))
    if op == "or":
        return float(any(args))
    if op == "not":
        return float(not args[0])
    return float(FUNCTIONS[op].scalar(*args))
