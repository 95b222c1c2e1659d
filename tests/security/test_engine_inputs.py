"""Hostile and careless inputs to the engine: numbers past float range, constants that cannot be
computed, documents nested without end, time spans too short to hold their points.

Each must be a 422 in the one error shape naming the field at fault, at parse or analysis time
(not a 500, not a result full of nulls or zeros, not a run that burns the whole time budget).
"""

from __future__ import annotations

import json

import pytest
from api_helpers import assert_problem

from bondstudio import analyze, parse_document, simulate
from bondstudio.core import expressions as ex
from bondstudio.core.diagnostics import ModelError

HUGE_INTEGER = "1" + "0" * 400  # 1e400: past a float's range (1.8e308)


def _with_effort(model: dict, effort) -> dict:
    model["elements"][0]["parameters"]["effort"] = effort  # element F, an Se
    return model


def _sim(client, model: dict, **settings):
    return client.post("/api/simulate", json={"model": model, "t_end": 0.1, "points": 11, **settings})


# -- 1. numbers past float range ---------------------------------------------------------------


@pytest.mark.parametrize("route", ["/api/analyze", "/api/simulate", "/api/validate"])
def test_huge_integer_parameter_is_a_422_naming_it(client, oscillator, route):
    oscillator["parameters"]["k"]["value"] = HUGE_INTEGER
    r = client.post(
        route,
        json={"model": oscillator, "t_end": 0.1, "points": 11} if route.endswith("simulate") else {"model": oscillator},
    )
    if route.endswith("validate"):  # 200 with ok false, every problem listed
        body = r.json()
        assert r.status_code == 200 and body["ok"] is False, body
        assert any(d["code"] == "bad-expression" and d["field"] == "parameters.k.value" for d in body["diagnostics"]), (
            body
        )
        return
    p = assert_problem(r, 422, field="model.parameters.k.value", code="bad-expression")
    assert "too large" in p["message"]


@pytest.mark.parametrize(
    "effort",
    [
        HUGE_INTEGER + "*sin(t)",
        "1e400*sin(t)",
        "-1e400",
        "10**10000*sin(t)",
        "1e308*10 + t",
        "exp(1000)*t",
        "0x" + "f" * 300,
    ],
)
def test_law_beyond_float_range_is_a_422_at_analysis(client, oscillator, effort):
    r = client.post("/api/analyze", json={"model": _with_effort(oscillator, effort)})
    p = assert_problem(r, 422, field="model.elements[0].parameters.effort", code="bad-expression", element="F")
    assert "1.8e308" in p["message"]


def test_infinite_law_fails_at_once_not_after_the_time_budget(client, oscillator):
    """1e400 used to integrate to nulls (or spin until the budget); now no integration starts."""
    r = _sim(client, _with_effort(oscillator, "1e400*sin(t)"), t_end=1000, points=20001, method="RK45")
    assert_problem(r, 422, field="model.elements[0].parameters.effort", code="bad-expression")


def test_derived_parameter_that_overflows_names_it(client, oscillator):
    oscillator["parameters"]["big"] = {"value": 1e300}
    oscillator["parameters"]["k"]["value"] = "big*big"
    r = _sim(client, oscillator)
    p = assert_problem(r, 422, field="model.parameters.k.value", code="bad-value")
    assert "finite" in p["message"]


@pytest.mark.parametrize(
    "text",
    [
        "-" * 1500 + "1",
        "not " * 400 + "t",
        "(" * 300 + "t" + ")" * 300,
        "sin(" * 150 + "t" + ")" * 150,
        "2**" * 500 + "2",
        "1 if t else " * 150 + "0",
    ],
)
def test_deep_expressions_are_refused_not_a_recursion_error(client, oscillator, text):
    r = client.post("/api/analyze", json={"model": _with_effort(oscillator, text)})
    assert_problem(r, 422, field="model.elements[0].parameters.effort", code="bad-expression")


def test_number_values_of_a_cli_document_must_be_finite():
    """The CLI reads JSON with Python's parser, which would take Infinity, NaN and 400-digit
    integers: the first two are not JSON, the third is past a float's range."""

    def document(raw: str) -> str:
        return json.dumps(
            {"format": "bondstudio-model", "version": 2, "name": "x", "parameters": {"k": {"value": 1}}}
        ).replace('{"value": 1}', '{"value": %s}' % raw)

    for raw in ["Infinity", "-Infinity", "NaN"]:
        with pytest.raises(ModelError) as info:
            parse_document(document(raw))
        assert info.value.diagnostics[0].code == "invalid-json" and raw in info.value.diagnostics[0].message
    with pytest.raises(ModelError) as info:
        analyze(parse_document(document(HUGE_INTEGER))).raise_for_errors()
    assert info.value.diagnostics and all(d.field.startswith("parameters.k.value") for d in info.value.diagnostics)


# -- 2. division by zero is never a silent 0 ----------------------------------------------------


@pytest.mark.parametrize("effort", ["0/0", "t/0", "t % 0", "sin(t)/(1 - 1)", "(0*t)/0"])
def test_constant_division_by_zero_is_named(client, oscillator, effort):
    r = client.post("/api/analyze", json={"model": _with_effort(oscillator, effort)})
    p = assert_problem(r, 422, field="model.elements[0].parameters.effort", code="bad-expression", element="F")
    assert "division by zero" in p["message"]


def test_zero_over_parameter_is_an_error_when_the_parameter_is_zero(client, oscillator):
    """0/x folds to 0 only for a non-zero number x: with x a parameter set to 0, the run fails."""
    oscillator["parameters"]["z"] = {"value": 1.0}
    _with_effort(oscillator, "0/z + sin(t)")
    assert _sim(client, oscillator).status_code == 200
    r = _sim(client, oscillator, parameters={"z": 0.0})
    assert_problem(r, 422, code="arithmetic")


def test_runtime_zero_over_zero_is_not_silently_zero(client, oscillator):
    r = _sim(client, _with_effort(oscillator, "0/(t - t)"))
    p = assert_problem(r, 422, code="arithmetic")
    assert "division by zero" in p["message"]


def test_simplifier_folds_zero_over_nonzero_constants_only():
    assert ex.div(ex.ZERO, ex.num(2.0)) == ex.ZERO
    assert ex.div(ex.ZERO, ex.Var("par:x")) == ex.Op("/", (ex.ZERO, ex.Var("par:x")))
    assert ex.div(ex.ZERO, ex.ZERO) == ex.Op("/", (ex.ZERO, ex.ZERO))
    # derivatives: a numerator that vanishes identically leaves no 0/x term behind
    tree = ex.div(ex.Var("a"), ex.Var("b"))
    assert ex.diff(tree, "c") == ex.ZERO
    assert ex.diff(tree, "a") == ex.div(ex.ONE, ex.Var("b"))


# -- 3. documents nested without end -----------------------------------------------------------


def _nested(depth: int) -> str:
    return '{"a":' * depth + "1" + "}" * depth


@pytest.mark.parametrize("depth", [65, 300, 1000])
@pytest.mark.parametrize("route", ["/api/simulate", "/api/analyze", "/api/models"])
def test_layout_nested_too_deep_is_a_422_naming_it(client, oscillator, route, depth):
    text = json.dumps(oscillator).replace('"format"', f'"layout": {_nested(depth)}, "format"', 1)
    r = client.post(route, content='{"model": %s}' % text, headers={"content-type": "application/json"})
    p = assert_problem(r, 422, field="model.layout", code="too-deep")
    assert "64" in p["message"]


def test_nesting_within_the_limit_is_kept(client, oscillator):
    oscillator["layout"] = json.loads(_nested(60))
    assert client.post("/api/analyze", json={"model": oscillator}).status_code == 200


def test_validate_lists_the_nesting_problem(client, oscillator):
    oscillator["plots"] = [{"title": "x", "signals": json.loads("[" * 100 + "]" * 100)}]
    body = client.post("/api/validate", json={"model": oscillator}).json()
    assert body["ok"] is False
    assert [d["field"] for d in body["diagnostics"] if d["code"] == "too-deep"] == ["plots[0]"]


def test_body_nested_past_the_json_parser_limit_is_a_422(client, oscillator):
    text = json.dumps(oscillator).replace('"format"', f'"layout": {_nested(5000)}, "format"', 1)
    r = client.post("/api/validate", content='{"model": %s}' % text, headers={"content-type": "application/json"})
    assert_problem(r, 422, field="body", code="invalid-json")


def test_cli_document_nested_too_deep_is_a_model_error(oscillator):
    """The CLI and the store read documents with Python's JSON parser, which recurses per level."""
    for depth in (100, 5000):
        text = json.dumps(oscillator).replace('"format"', f'"layout": {_nested(depth)}, "format"', 1)
        with pytest.raises(ModelError) as info:
            parse_document(text)
        assert info.value.diagnostics[0].code == "too-deep"


# -- 4. time spans too short for their output points --------------------------------------------


@pytest.mark.parametrize("t_end", [5e-324, 1e-300, 1e-200, 1e-17])
def test_tiny_t_end_is_a_422_naming_t_end_at_once(client, oscillator, t_end):
    r = _sim(client, oscillator, t_end=t_end)
    p = assert_problem(r, 422, field="t_end", code="bad-setting")
    assert "too short" in p["message"]


def test_shortest_span_allowed_still_integrates(oscillator):
    doc = parse_document(oscillator)
    r = simulate(doc, t_end=1e-15 * 10, points=11)
    assert list(r.t) == sorted(set(r.t)) and len(r.t) == 11
    with pytest.raises(ModelError) as info:
        simulate(doc, t_end=1e-15 * 10, points=12)
    assert info.value.diagnostics[0].field == "t_end"
