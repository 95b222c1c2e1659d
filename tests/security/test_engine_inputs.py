"""Hostile and careless inputs to the engine: numbers past float range, constants that cannot be
computed, documents nested without end, time spans too short to hold their points.

Each must be a 422 in the one error shape naming the field at fault, at parse or analysis time
(not a 500, not a result full of nulls or zeros, not a run that burns the whole time budget).
"""

from __future__ import annotations

import json

import pytest

from api_helpers import assert_problem
from bondstudio import expressions as ex
from bondstudio import parse_document, simulate
from bondstudio.diagnostics import ModelError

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
    r = client.post(route, json={"model": oscillator, "t_end": 0.1, "points": 11} if route.endswith("simulate") else {"model": oscillator})
    if route.endswith("validate"):  # 200 with ok false, every problem listed
        body = r.json()
        assert r.status_code == 200 and body["ok"] is False, body
        assert any(d["code"] == "bad-expression" and d["field"] == "parameters.k.value" for d in body["diagnostics"]), body
        return
    p = assert_problem(r, 422, field="model.parameters.k.value", code="bad-expression")
    assert "too large" in p["message"]


@pytest.mark.parametrize("effort", [HUGE_INTEGER + "*sin(t)", "1e400*sin(t)", "-1e400", "10**10000*sin(t)",
                                    "1e308*10 + t", "exp(1000)*t", "0x" + "f" * 300])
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


@pytest.mark.parametrize("text", ["-" * 1500 + "1", "not " * 400 + "t", "(" * 300 + "t" + ")" * 300,
                                  "sin(" * 150 + "t" + ")" * 150, "2**" * 500 + "2", "1 if t else " * 150 + "0"])
def test_deep_expressions_are_refused_not_a_recursion_error(client, oscillator, text):
    r = client.post("/api/analyze", json={"model": _with_effort(oscillator, text)})
    assert_problem(r, 422, field="model.elements[0].parameters.effort", code="bad-expression")


def test_number_values_of_a_cli_document_must_be_finite():
    """The CLI reads JSON with Python's parser, which takes Infinity, NaN and 400-digit integers."""
    for raw in ["Infinity", "NaN", HUGE_INTEGER]:
        text = json.dumps({"format": "bondstudio-model", "version": 2, "name": "x",
                           "parameters": {"k": {"value": 1}}}).replace('{"value": 1}', '{"value": %s}' % raw)
        with pytest.raises(ModelError) as info:
            doc = parse_document(text)
            from bondstudio import analyze
            analyze(doc).raise_for_errors()
        assert any(d.field and "parameters.k" in d.field for d in info.value.diagnostics), info.value.diagnostics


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
