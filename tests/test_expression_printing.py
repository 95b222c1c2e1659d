"""Printing trees back to code and text keeps their meaning: the compiled right-hand side and the
tree interpreter agree on random expressions, and re-parsing printed text gives the same value."""

import math
import random

import pytest

from bondstudio.core import expressions as ex

NAMES = {"a": 1.5, "b": 0.7, "c": -2.3, "d": 0.4}


def random_expression(rng: random.Random, depth: int) -> str:
    if depth == 0 or rng.random() < 0.25:
        return rng.choice([*NAMES, "2", "0.5", "3", "(-1.5)"])
    kind = rng.random()
    a, b = random_expression(rng, depth - 1), random_expression(rng, depth - 1)
    if kind < 0.55:
        return (
            f"({a} {rng.choice(['+', '-', '*', '/'])} {b})"
            if rng.random() < 0.5
            else f"{a} {rng.choice(['+', '-', '*'])} {b}"
        )
    if kind < 0.65:
        return f"-{a}" if not a.startswith("-") else f"-({a})"
    if kind < 0.8:
        return f"{rng.choice(['sin', 'cos', 'tanh', 'atan'])}({a})"
    if kind < 0.9:
        return f"{rng.choice(['max', 'min'])}({a}, {b})"
    return f"({a} if {b} > 0 else {a} * 2)"


def resolved(text: str) -> ex.Node:
    return ex.substitute(ex.parse(text), lambda n: ex.Var(n.name) if isinstance(n, ex.Name) else None)


def compiled_value(tree: ex.Node) -> float:
    source = f"def _f({', '.join(NAMES)}):\n    return {ex.to_python(tree, lambda k: k)}\n"
    namespace = ex.namespace()
    exec(compile(source, "<test>", "exec"), namespace)  # code printed from a checked tree, as the engine does
    return namespace["_f"](**NAMES)


@pytest.mark.parametrize("seed", range(1000))
def test_compiled_code_and_interpreter_agree(seed):
    rng = random.Random(seed)
    while True:  # draw again when a random expression divides by zero
        text = random_expression(rng, 4)
        tree = resolved(text)
        try:
            expected = ex.evaluate(tree, NAMES.__getitem__)
            break
        except ZeroDivisionError:
            continue
    got = compiled_value(tree)
    assert math.isclose(got, expected, rel_tol=1e-12, abs_tol=1e-12), (text, ex.to_python(tree, lambda k: k))
    # and the printed text reads back to the same value
    again = ex.evaluate(resolved(ex.unparse(ex.parse(text))), NAMES.__getitem__)
    assert math.isclose(again, expected, rel_tol=1e-12, abs_tol=1e-12)


@pytest.mark.parametrize(
    "text, value",
    [
        ("(2 - 1)/3", 1 / 3),
        ("(a - 1)/(b + 2)", 0.5 / 2.7),
        ("a - (b - c)", 1.5 - (0.7 + 2.3)),
        ("2**3**2", 512.0),
        ("-2**2", -4.0),
        ("(-2)**2", 4.0),
        ("a/(b*c)", 1.5 / (0.7 * -2.3)),
        ("-(a - b)*c", -(0.8) * -2.3),
        ("(1.0*0.5 - 0.1*0.1)/(2*(1*0.5))", 0.49),
        ("a / -(b*c) * d", 1.5 / -(0.7 * -2.3) * 0.4),
        ("a / (-b * c)", 1.5 / (-0.7 * -2.3)),
    ],
)
def test_precedence_is_kept_when_printing(text, value):
    tree = resolved(text)
    assert compiled_value(tree) == pytest.approx(value, rel=1e-12)
    assert ex.evaluate(tree, NAMES.__getitem__) == pytest.approx(value, rel=1e-12)
