"""Property-based fuzzing of the expression language (Hypothesis, deterministic and bounded).

1. Any text at all, and any string of the language's tokens and of Python's, goes through
   parse / evaluate / LaTeX / source emission raising nothing but ExpressionError, and without
   calling ``eval`` or ``exec``.
2. Random syntax trees, printed as text: the value of the parsed (and so simplified) tree is
   the value of the text as written, computed here by an independent evaluator of Python's own
   syntax tree, wherever that value is defined (no division by zero, domain error or overflow).
   The compiled form (``to_python``) and the round trip through ``unparse`` agree with it too.
"""

from __future__ import annotations

import ast
import builtins
import math

import pytest
from hypothesis import HealthCheck, assume, given
from hypothesis import settings as hsettings
from hypothesis import strategies as st

from bondstudio.core import expressions as ex

FUZZ = hsettings(
    max_examples=200,
    deadline=None,
    derandomize=True,
    database=None,
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.filter_too_much],
)

VALUES = {"t": 0.7, "a": -1.3, "b": 2.5}
TOKENS = [
    "t",
    "a",
    "b",
    "0",
    "1",
    "2.5",
    "1e308",
    "1e400",
    "9" * 320,
    "0x1f",
    "(",
    ")",
    "+",
    "-",
    "*",
    "/",
    "**",
    "%",
    "<",
    ">=",
    "==",
    " and ",
    " or ",
    "not ",
    " if ",
    " else ",
    ",",
    "sin(",
    "max(",
    "where(",
    "log(",
    "sqrt(",
    "F.e",
    "b3.f",
    ".x",
    "__class__",
    "__import__('os')",
    "lambda x: x",
    "[",
    "]",
    "{",
    "}",
    "'s'",
    '"',
    "@",
    "^",
    "~",
    ":=",
    "\n",
    "\\",
    "é",
    "\x00",
    "\ud800",
    "inf",
    "nan",
    "pi",
]


class _NoEval:
    """Fails the test if eval or exec is called while it is active."""

    def __enter__(self):
        self.saved = builtins.eval, builtins.exec

        def refuse(*args, **kwargs):
            raise AssertionError("eval/exec called on an expression")

        builtins.eval = builtins.exec = refuse
        return self

    def __exit__(self, *exc):
        builtins.eval, builtins.exec = self.saved
        return False


def _resolved(tree: ex.Node) -> ex.Node:
    return ex.substitute(
        tree,
        lambda n: (
            ex.Var(n.name if isinstance(n, ex.Name) else f"{n.owner}.{n.attr}")
            if isinstance(n, (ex.Name, ex.Ref))
            else None
        ),
    )


def _exercise(text) -> None:
    """Everything the engine does with a parsed expression, short of compiling it."""
    try:
        tree = ex.parse(text)
    except ex.ExpressionError as exc:
        assert exc.reason and isinstance(str(exc), str)
        return
    resolved = _resolved(tree)
    ex.to_latex(resolved, lambda key: key)
    ex.to_python(resolved, lambda key: "x")
    ex.unparse(tree)
    try:
        ex.evaluate(resolved, lambda key: VALUES.get(key, 1.0))
    except (ArithmeticError, ValueError):  # a domain error of the values, as a simulation would meet
        pass
    for key in ex.variables(resolved):
        ex.diff(resolved, key)


@FUZZ
@given(st.text(max_size=300))
def test_any_text_raises_only_expression_errors(text):
    with _NoEval():
        _exercise(text)


@FUZZ
@given(st.lists(st.sampled_from(TOKENS), max_size=40).map("".join))
def test_any_string_of_tokens_raises_only_expression_errors(text):
    with _NoEval():
        _exercise(text)


@FUZZ
@given(st.one_of(st.floats(), st.integers(min_value=-(10**400), max_value=10**400), st.booleans(), st.none()))
def test_any_number_raises_only_expression_errors(value):
    with _NoEval():
        _exercise(value)


# -- random syntax trees --------------------------------------------------------------------------

NUMBERS = st.sampled_from(["0", "1", "2", "0.5", "3", "10", "1e-3", "0.0"])
LEAVES = st.one_of(NUMBERS, st.sampled_from(list(VALUES)))
UNARY = ["sin", "cos", "exp", "log", "sqrt", "abs", "tanh", "atan", "step", "sign"]
BINARY_FUNCTIONS = ["min", "max", "atan2"]


def _chain(parts) -> str:
    """``(x0 + x1 - x2 ...)``: a flat run of terms, which the simplifier gathers into one sum."""
    first, rest = parts[0], parts[1:]
    return "(" + first + "".join(f" {sign} {term}" for sign, term in rest) + ")"


def _tree(children):
    arithmetic = st.tuples(st.sampled_from(["+", "-", "*", "/"]), children, children).map(
        lambda x: f"({x[1]} {x[0]} {x[2]})"
    )
    chains = st.tuples(
        children, st.lists(st.tuples(st.sampled_from(["+", "-"]), children), min_size=1, max_size=4)
    ).map(lambda x: _chain([x[0], *x[1]]))
    return st.one_of(
        arithmetic,
        chains,
        arithmetic,
        chains,
        children.map(lambda x: f"-{x}"),
        st.tuples(st.sampled_from(["**", "%"]), children, children).map(lambda x: f"({x[1]} {x[0]} {x[2]})"),
        st.tuples(st.sampled_from(["<", "<=", ">", ">=", "==", "!="]), children, children).map(
            lambda x: f"({x[1]} {x[0]} {x[2]})"
        ),
        st.tuples(st.sampled_from(["and", "or"]), children, children).map(lambda x: f"({x[1]} {x[0]} {x[2]})"),
        children.map(lambda x: f"(-{x})"),
        children.map(lambda x: f"(not {x})"),
        st.tuples(st.sampled_from(UNARY), children).map(lambda x: f"{x[0]}({x[1]})"),
        st.tuples(st.sampled_from(BINARY_FUNCTIONS), children, children).map(lambda x: f"{x[0]}({x[1]}, {x[2]})"),
        st.tuples(children, children, children).map(lambda x: f"({x[0]} if {x[1]} else {x[2]})"),
        st.tuples(children, children, children).map(lambda x: f"where({x[0]}, {x[1]}, {x[2]})"),
    )


EXPRESSIONS = st.recursive(LEAVES, _tree, max_leaves=16)


class Undefined(Exception):
    """The text as written has no value here (the oracle met a division by zero, a domain error
    or an overflow)."""


def _check(v: float) -> float:
    if not math.isfinite(v):
        raise Undefined
    return v


def oracle(text: str, values: dict[str, float]) -> tuple[float, float]:
    """The value of an expression of the language, read straight from Python's syntax tree with
    the language's documented meaning (``**`` is a real power, ``and``/``or`` give 1 or 0,
    ``a if c else b`` and ``where`` evaluate only the branch taken); also the largest magnitude
    met on the way (for the rounding tolerance)."""
    largest = [0.0]

    def ev(n: ast.AST) -> float:
        v = _check(node(n))
        largest[0] = max(largest[0], abs(v))
        return v

    def node(n: ast.AST) -> float:
        try:
            return plain(n)
        except (ZeroDivisionError, ValueError, OverflowError):
            raise Undefined from None

    def plain(n: ast.AST) -> float:
        if isinstance(n, ast.Constant):
            return float(n.value)
        if isinstance(n, ast.Name):
            return values[n.id]
        if isinstance(n, ast.UnaryOp):
            x = ev(n.operand)
            return -x if isinstance(n.op, ast.USub) else float(not x)
        if isinstance(n, ast.BinOp):
            x, y = ev(n.left), ev(n.right)
            op = type(n.op)
            return {
                ast.Add: lambda: x + y,
                ast.Sub: lambda: x - y,
                ast.Mult: lambda: x * y,
                ast.Div: lambda: x / y,
                ast.Pow: lambda: math.pow(x, y),
                ast.Mod: lambda: x % y,
            }[op]()
        if isinstance(n, ast.Compare):
            x, y = ev(n.left), ev(n.comparators[0])
            return float(
                {ast.Lt: x < y, ast.LtE: x <= y, ast.Gt: x > y, ast.GtE: x >= y, ast.Eq: x == y, ast.NotEq: x != y}[
                    type(n.ops[0])
                ]
            )
        if isinstance(n, ast.BoolOp):
            args = [ev(v) for v in n.values]
            return float(all(args) if isinstance(n.op, ast.And) else any(args))
        if isinstance(n, ast.IfExp):
            return ev(n.body) if ev(n.test) else ev(n.orelse)
        if isinstance(n, ast.Call):
            name = n.func.id
            if name == "where":
                return ev(n.args[1]) if ev(n.args[0]) else ev(n.args[2])
            args = [ev(a) for a in n.args]
            table = {
                "sin": math.sin,
                "cos": math.cos,
                "exp": math.exp,
                "log": math.log,
                "sqrt": math.sqrt,
                "abs": abs,
                "tanh": math.tanh,
                "atan": math.atan,
                "min": min,
                "max": max,
                "atan2": math.atan2,
                "step": lambda x: 1.0 if x >= 0 else 0.0,
                "sign": lambda x: math.copysign(1.0, x) if x else 0.0,
            }
            return float(table[name](*args))
        raise AssertionError(f"the generator wrote {ast.dump(n)}")

    value = ev(ast.parse(text, mode="eval").body)
    return value, largest[0]


def _close(got: float, want: float, scale: float) -> bool:
    return math.isclose(got, want, rel_tol=1e-9, abs_tol=1e-9 * (1.0 + scale))


@FUZZ
@given(EXPRESSIONS, st.sampled_from([0.7, -1.3, 0.0, 2.0]))
def test_simplified_tree_keeps_the_value_of_the_text(text, t):
    values = {**VALUES, "t": t}
    try:
        want, scale = oracle(text, values)
    except Undefined:
        want = None
    with _NoEval():
        try:
            tree = _resolved(ex.parse(text))
        except ex.ExpressionError as exc:
            # only a part without variables that has no value may be refused
            assert want is None or "nested too deeply" in exc.reason, (text, exc)
            return
        if want is None:
            return
        got = ex.evaluate(tree, lambda key: values[key])
    assert _close(got, want, scale), (text, got, want)


@FUZZ
@given(EXPRESSIONS)
def test_compiled_and_unparsed_forms_agree_with_the_tree(text):
    try:
        want, scale = oracle(text, VALUES)
        parsed = ex.parse(text)
    except (Undefined, ex.ExpressionError):
        assume(False)
        return
    tree = _resolved(parsed)
    # the engine's own compilation step: source printed from the tree, run with the whitelist only
    code = compile(ex.to_python(tree, lambda key: f"_v[{key!r}]"), "<fuzz>", "eval")
    compiled = builtins.eval(code, {**ex.namespace(), "_v": VALUES})
    assert _close(compiled, want, scale), (text, compiled, want)
    again = ex.evaluate(_resolved(ex.parse(ex.unparse(parsed))), lambda key: VALUES[key])
    assert _close(again, want, scale), (text, ex.unparse(parsed), again, want)


@pytest.mark.parametrize("text, value", [("0*t + 1", 1.0), ("(t - t)/1", 0.0), ("2**0.5 * 2**0.5", 2.0)])
def test_oracle_itself_reads_the_language(text, value):
    assert oracle(text, VALUES)[0] == pytest.approx(value)
