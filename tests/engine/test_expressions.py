"""The safe expression language: parsing against a whitelist, the engine's own tree, evaluation,
Python and LaTeX printing, differentiation and the affine test."""

from __future__ import annotations

import math
import zlib

import numpy as np
import pytest

from bondstudio.core import expressions as ex
from bondstudio.core.expressions import ExpressionError, Name, Num, Ref, Var


def resolve(text: str) -> ex.Node:
    """Parse and turn every bare name into a variable of the same key (as the engine would)."""
    return ex.substitute(ex.parse(text), lambda n: Var(n.name) if isinstance(n, Name) else None)


def value(text: str, **env: float) -> float:
    return ex.evaluate(resolve(text), lambda k: env[k])


def compiled(node: ex.Node, array: bool = False):
    """Compile the tree's Python source into a function of the variables it reads."""
    keys = sorted(ex.variables(node))
    slots = {k: f"a{i}" for i, k in enumerate(keys)}
    src = f"def _f({', '.join(slots.values())}):\n    return {ex.to_python(node, slots.__getitem__, array)}\n"
    ns = ex.namespace(array)
    exec(compile(src, "<test>", "exec"), ns)
    return lambda env: ns["_f"](*(env[k] for k in keys))


# --------------------------------------------------------------------------------------------
# Parsing into the engine's tree


def test_numbers_pass_through_and_text_numbers_parse():
    assert ex.parse(3) == Num(3.0)
    assert ex.parse(2.5) == Num(2.5)
    assert ex.parse("1e-5") == Num(1e-5)
    assert ex.parse("-4") == Num(-4.0)


def test_pi_is_a_constant_and_names_and_refs_keep_their_position():
    assert ex.parse("pi") == Num(math.pi)
    tree = ex.parse("Ks1*q + Rs1.e")
    found = ex.names(tree)
    assert [type(n) for n in found] == [Name, Name, Ref]
    assert [(getattr(n, "name", None) or f"{n.owner}.{n.attr}", n.position) for n in found] == [
        ("Ks1", 1),
        ("q", 5),
        ("Rs1.e", 9),
    ]


@pytest.mark.parametrize(
    "text, env, expected",
    [
        ("1 + 2*3", {}, 7.0),
        ("(1 + 2)*3", {}, 9.0),
        ("2**3**2", {}, 2.0**9),
        ("-x**2", {"x": 3.0}, -9.0),
        ("(-x)**2", {"x": 3.0}, 9.0),
        ("2**-1", {}, 0.5),
        ("a - (b - c)", {"a": 1.0, "b": 2.0, "c": 3.0}, 2.0),
        ("a - b - c", {"a": 1.0, "b": 2.0, "c": 3.0}, -4.0),
        ("a/b/c", {"a": 8.0, "b": 2.0, "c": 4.0}, 1.0),
        ("a/(b*c)", {"a": 8.0, "b": 2.0, "c": 4.0}, 1.0),
        ("7 % 3", {}, 1.0),
        ("0.0005*sin(pi*t)", {"t": 0.5}, 0.0005),
        ("max(-K, R*f)", {"K": 2.0, "R": 3.0, "f": -1.0}, -2.0),
        ("min(3, 1, 2)", {}, 1.0),
        ("max(3, 1, 2)", {}, 3.0),
        ("atan2(1, -1)", {}, 3 * math.pi / 4),
        ("sqrt(16) + abs(-2) + exp(0) + log(e)", {"e": math.e}, 8.0),
        ("tanh(0) + sign(-3) + sign(0) + sign(2)", {}, 0.0),
        ("step(t - 1)", {"t": 0.5}, 0.0),
        ("step(t - 1)", {"t": 1.0}, 1.0),
        ("ramp(t - 1)", {"t": 3.0}, 2.0),
        ("ramp(t - 1)", {"t": 0.0}, 0.0),
        ("pulse(t - 1, 0.5)", {"t": 1.2}, 1.0),
        ("pulse(t - 1, 0.5)", {"t": 1.5}, 0.0),
        ("clip(x, 0, 1)", {"x": 5.0}, 1.0),
        ("clip(x, 0, 1)", {"x": -5.0}, 0.0),
        ("x if x > 0 else -2*x", {"x": -3.0}, 6.0),
        ("1 < x < 3", {"x": 2.0}, 1.0),
        ("1 < x < 3", {"x": 4.0}, 0.0),
        ("x > 0 and not (x > 2)", {"x": 1.0}, 1.0),
        ("x < 0 or x > 2", {"x": 1.0}, 0.0),
        ("where(x >= 1, 10, 20)", {"x": 1.0}, 10.0),
        ("log10(1000) + cosh(0) + sinh(0)", {}, 4.0),
    ],
)
def test_evaluation_matches_hand_computed_values(text, env, expected):
    assert value(text, **env) == pytest.approx(expected, rel=1e-15, abs=1e-15)


def test_the_python_source_of_a_tree_computes_what_evaluate_computes():
    """to_python is what the compiled right-hand side is printed with: precedence must survive."""
    texts = [
        "-x**2 + y",
        "(-x)**2",
        "x - (y - z)",
        "x - y - z",
        "x/(y*z)",
        "x/y/z",
        "-(x + y)*z",
        "x**-1",
        "2**x**2",
        "abs(y)**2**x",
        "-x*y - -z",
        "max(x, y, z) - min(x, -y)",
        "x % 3 - y",
        "x if x > y else y - z",
        "(x > y) + (y <= z)",
        "x > 0 and y > 0",
        "not x > y",
        "-x/y**2",
        "sin(x)*cos(y) / (1 + z**2)",
        "abs(x - y) * sign(z)",
    ]
    rng = np.random.default_rng(7)
    for text in texts:
        tree = resolve(text)
        fn = compiled(tree)
        fa = compiled(tree, array=True)
        for _ in range(20):
            env = {k: float(v) for k, v in zip("xyz", rng.uniform(-3, 3, 3))}
            expected = ex.evaluate(tree, env.__getitem__)
            assert fn(env) == pytest.approx(expected, rel=1e-12, abs=1e-12), text
        arrays = {k: rng.uniform(-3, 3, 50) for k in "xyz"}
        got = np.broadcast_to(np.asarray(fa(arrays), dtype=float), (50,))
        want = [ex.evaluate(tree, lambda k, i=i: float(arrays[k][i])) for i in range(50)]
        np.testing.assert_allclose(got, want, rtol=1e-12, atol=1e-12, err_msg=text)


def test_powers_are_real_a_negative_base_to_a_fractional_power_is_a_domain_error():
    tree = resolve("x**1.5")
    with pytest.raises(ValueError):
        ex.evaluate(tree, {"x": -4.0}.__getitem__)
    with pytest.raises(ValueError):
        compiled(tree)({"x": -4.0})
    with np.errstate(invalid="ignore"):
        assert np.isnan(compiled(tree, array=True)({"x": np.array([-4.0])})[0])
    assert value("x**3", x=-2.0) == -8.0 and compiled(resolve("x**2"))({"x": -3.0}) == 9.0
    text = "a**2**b - (-a)**0.5"
    assert resolve(ex.unparse(ex.parse(text))) == resolve(text), "unparse still writes powers in the language"


def test_emitted_python_names_only_engine_slots_and_helpers():
    """No character of the user's names reaches the compiled source: slots are chosen by the engine."""
    tree = resolve("evil_name * sin(other) + 1e-3")
    src = ex.to_python(tree, {"evil_name": "x0", "other": "x1"}.__getitem__)
    assert "evil_name" not in src and "other" not in src
    assert "x0" in src and "_fn_sin(x1)" in src
    ns = ex.namespace()
    assert ns["__builtins__"] == {}
    assert all(k.startswith("_") for k in ns)


def test_constants_fold_in_the_simplifying_constructors():
    assert ex.add(ex.num(1), ex.num(2)) == Num(3.0)
    x = Var("x")
    assert ex.mul(ex.ONE, x) == x
    assert ex.mul(ex.ZERO, x) == ex.ZERO
    assert ex.neg(ex.neg(x)) == x
    assert ex.add(x, ex.ZERO) == x
    assert ex.div(x, ex.ONE) == x
    assert ex.make("sin", ex.num(0.0)) == Num(0.0)


# --------------------------------------------------------------------------------------------
# Refused expressions: each names the fault and where it is


@pytest.mark.parametrize(
    "text, fault, position",
    [
        ("__import__('os')", "__import__", 1),
        ("__import__('os').system('true')", "__import__", 1),
        ("x.__class__", "attribute", 1),
        ("1 + Ks.__class__.__mro__", "attribute", 5),
        ("lambda: 1", "Lambda", 1),
        ("(lambda: 1)()", "lambda", 1),
        ("a[0]", "Subscript", 1),
        ("2 * x[1:2]", "Subscript", 5),
        ("'abc'", "str", 1),
        ("1 + 'abc'", "str", 5),
        ("b'x'", "bytes", 1),
        ("open('f')", "open", 1),
        ("eval('1')", "eval", 1),
        ("sin(x=1)", "positional", 1),
        ("max(*xs)", "positional", 1),
        ("x ^ 2", "'^'", 1),
        ("__builtins__", "__builtins__", 1),
        ("[1, 2]", "List", 1),
        ("{1: 2}", "Dict", 1),
        ("f'{x}'", "JoinedStr", 1),
        ("(t for t in x)", "GeneratorExp", 1),
        ("True", "bool", 1),
        ("1 + None", "NoneType", 5),
        ("sin", "is a function", 1),
        ("sin(1, 2)", "1 argument", 1),
        ("pulse(t)", "2 argument", 1),
        ("x << 2", "LShift", 1),
        ("~x", "Invert", 1),
        ("x is None", "Is", 1),
    ],
)
def test_refused_expressions_name_the_fault_and_its_position(text, fault, position):
    with pytest.raises(ExpressionError) as info:
        ex.parse(text)
    err = info.value
    assert fault in err.reason
    assert err.position == position
    assert err.text == text
    assert f"at position {position}" in str(err)


@pytest.mark.parametrize(
    "text, position",
    [
        ("x*(", 3),
        ("2 +* 3", 4),
        ("x = 3", 3),
        ("x; y", 2),
        ("1 +", 4),
        ("sin(x", 4),
        ("x if x else ", 12),
        ("  1 +* 2", 6),
    ],
)
def test_syntax_errors_report_a_position_at_or_near_the_fault(text, position):
    with pytest.raises(ExpressionError) as info:
        ex.parse(text)
    assert info.value.reason.startswith("syntax error")
    assert info.value.position is not None
    assert abs(info.value.position - position) <= 1, (text, info.value.position)


def test_positions_count_from_the_start_of_the_text_as_written():
    for text, position in (("  x.__class__", 3), ("\t 1 + a[0]", 7), ("   2 +* 3", 7)):
        with pytest.raises(ExpressionError) as info:
            ex.parse(text)
        assert info.value.position == position, text
    assert ex.names(ex.parse("  a + b"))[1].position == 7


@pytest.mark.parametrize(
    "text, fault",
    [
        ("(a +\n __b)", "__b"),  # a second line
        ("(a +\n  b +\n    x.__class__)", "x.__class__"),
        ("µ0 * 2 + __x", "__x"),  # a two-byte character before the fault
        ("(π +\n é[0])", "é[0]"),
        ("  (1 +\n 'abc')", "'abc'"),
    ],
)
def test_positions_count_characters_over_every_line(text, fault):
    with pytest.raises(ExpressionError) as info:
        ex.parse(text)
    position = info.value.position
    assert text[position - 1 :].startswith(fault), (text, position)


@pytest.mark.parametrize("text, at", [("(a +\n * b)", "* b"), ("(µ + é +* 2)", "* 2"), ("(1 +\n 2", "(1")])
def test_syntax_error_positions_count_characters_over_every_line(text, at):
    with pytest.raises(ExpressionError) as info:
        ex.parse(text)
    position = info.value.position
    assert text[position - 1 :].startswith(at), (text, position)  # the unclosed '(' for the last


def test_names_on_later_lines_keep_their_position():
    assert ex.names(ex.parse("(a +\n b)"))[1].position == 7


def test_empty_overlong_overdeep_and_non_text_expressions_are_refused():
    for bad in ("", "   "):
        with pytest.raises(ExpressionError, match="empty"):
            ex.parse(bad)
    with pytest.raises(ExpressionError, match="longer than"):
        ex.parse("1+" * 1500 + "1")
    with pytest.raises(ExpressionError, match="nested too deeply"):
        ex.parse("(" * 100 + "x" + ")" * 100 + "+" + "-(" * 80 + "x" + ")" * 80)
    with pytest.raises(ExpressionError, match="truth value"):
        ex.parse(True)
    with pytest.raises(ExpressionError):
        ex.parse(["x"])  # type: ignore[arg-type]


def test_dunder_owner_of_a_reference_is_refused():
    with pytest.raises(ExpressionError, match="attribute"):
        ex.parse("__class__.e")


def test_only_e_f_p_q_references_and_data_columns_are_accepted():
    for attr in "efpq":
        assert ex.parse(f"JA.{attr}") == Ref("JA", attr, 1)
    # NAME.COLUMN of a data set parses the same way; what it names is resolved with the model
    assert ex.parse("torque.tau") == Ref("torque", "tau", 1)
    for bad in ("JA._x", "JA.__class__", "JA.e.f", "f(1).e"):
        with pytest.raises(ExpressionError, match="attribute|function"):
            ex.parse(bad)


# --------------------------------------------------------------------------------------------
# Differentiation and the affine test


@pytest.mark.parametrize(
    "text",
    [
        "x**3 - 2*x*y",
        "sin(x)*cos(y)",
        "tan(x/2)",
        "exp(2*x)/y",
        "log(x) + log10(x)",
        "sqrt(x)*y",
        "sinh(x) - cosh(y*x)",
        "tanh(x*y)",
        "asin(x/4)",
        "acos(x/4)",
        "atan(x*y)",
        "atan2(y, x)",
        "abs(x - 1)",
        "ramp(x - 0.5)",
        "max(x, y, 1)",
        "min(x, 2*y)",
        "clip(x, 0, 3)",
        "x**y",
        "x if x > y else y*x",
        "x % 1.5",
        "-x/y",
        "sign(x)*x",
    ],
)
def test_symbolic_derivatives_agree_with_finite_differences(text):
    tree = resolve(text)
    dtree = ex.diff(tree, "x")
    rng = np.random.default_rng(zlib.crc32(text.encode()))
    for _ in range(10):
        x, y = rng.uniform(0.3, 2.7), rng.uniform(0.3, 2.7)
        h = 1e-6
        f = lambda xv: ex.evaluate(tree, {"x": xv, "y": y}.__getitem__)  # noqa: E731
        numeric = (f(x + h) - f(x - h)) / (2 * h)
        symbolic = ex.evaluate(dtree, {"x": x, "y": y}.__getitem__)
        assert symbolic == pytest.approx(numeric, rel=1e-6, abs=1e-6), (text, x, y)


def test_derivative_of_a_tree_without_the_variable_is_zero():
    assert ex.diff(resolve("sin(y)*3"), "x") == ex.ZERO
    assert ex.diff(resolve("x"), "x") == ex.ONE


@pytest.mark.parametrize(
    "text, affine",
    [
        ("a*x + b*y + c", True),
        ("x/a - 3*y", True),
        ("-(x + y)*k", True),
        ("sin(a)*x", True),
        ("x*y", False),
        ("x**2", False),
        ("sin(x)", False),
        ("a/x", False),
        ("max(x, 0)", False),
        ("c", True),
    ],
)
def test_is_affine_in_the_chosen_unknowns(text, affine):
    assert ex.is_affine(resolve(text), {"x", "y"}) is affine


# --------------------------------------------------------------------------------------------
# LaTeX


@pytest.mark.parametrize(
    "name, latex",
    [
        ("r1A", "r_{1A}"),
        ("thetaA", r"\theta_{A}"),
        ("tau0", r"\tau_{0}"),
        ("x", "x"),
        ("Ks1", "K_{s1}"),
        ("omega", r"\omega"),
        ("Delta_s", r"\Delta_{s}"),
    ],
)
def test_names_print_as_latex_symbols(name, latex):
    assert ex.latex_name(name) == latex


def test_latex_of_a_law_reads_like_the_paper():
    tree = resolve("tau0*sin(pi*t) - RjointA*w/JA")
    text = ex.to_latex(tree, ex.latex_name)
    assert r"\sin\left(\pi t\right)" in text
    assert r"\frac{R_{jointA} w}{J_{A}}" in text
    assert text.index(r"\tau_{0}") < text.index(" - ")
    assert ex.to_latex(resolve("abs(x)"), ex.latex_name) == r"\left|x\right|"
    assert ex.to_latex(resolve("sqrt(x)"), ex.latex_name) == r"\sqrt{x}"
    assert ex.to_latex(resolve("(a + b)*c"), ex.latex_name) == r"\left(a + b\right) c"
