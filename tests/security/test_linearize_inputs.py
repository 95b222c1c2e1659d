"""POST /api/linearize played by a hostile or careless user: every bad input is a 422 in the one
error shape naming the field (never a 500, never NaN in a matrix), and the work stays bounded."""

from __future__ import annotations

import copy
import dataclasses
import json

import pytest
from api_helpers import assert_problem
from fastapi.testclient import TestClient

from bondstudio.api import create_app

ROUTE = "/api/linearize"


def ask(client, model: dict, **more):
    return client.post(ROUTE, json={"model": model, **more})


@pytest.mark.parametrize("name", ["__proto__", "constructor", "<script>alert(1)</script>", "x" * 200, "é\u202e"])
def test_hostile_input_and_output_names_are_named_as_text(client, oscillator, name):
    bad_input = assert_problem(ask(client, oscillator, inputs=[name]), 422, field="inputs[0]", code="unknown-input")
    assert repr(name) in bad_input["message"]  # the name quoted as data, never looked up as a key
    bad_output = assert_problem(ask(client, oscillator, outputs=[name]), 422, field="outputs[0]", code="unknown-output")
    assert repr(name) in bad_output["message"]


def test_every_fault_of_a_request_is_listed(client, oscillator):
    r = ask(client, oscillator, inputs=["F", "J", "F"])
    assert_problem(r, 422, field="inputs[1]", code="not-a-source", element="J")
    assert_problem(r, 422, field="inputs[2]", code="duplicate-input")


def test_names_too_long_or_too_many_are_refused_before_any_work(client, oscillator):
    assert_problem(ask(client, oscillator, outputs=["K.q" * 100]), 422, field="outputs")
    assert_problem(ask(client, oscillator, inputs=["F"] * 51), 422, field="inputs")


@pytest.mark.parametrize(
    "at, field",
    [({"t": -1.0}, "at"), ({"t": 1e300}, "at.t"), ({"t": "soon"}, "at"), ("steady", "at"), ({"t": 1, "x": 2}, "at")],
)
def test_bad_operating_points_are_named(client, oscillator, at, field):
    assert_problem(ask(client, oscillator, at=at), 422, field=field)


def test_nan_and_infinity_are_not_json_numbers_here(client, oscillator):
    body = '{"model": %s, "at": {"t": NaN}}'
    r = client.post(ROUTE, content=body % json.dumps(oscillator), headers={"content-type": "application/json"})
    assert r.status_code == 422 and r.json()["detail"]


@pytest.mark.parametrize(
    "frequencies, field",
    [
        ({"count": 10**9}, "frequencies.count"),
        ({"count": 1}, "frequencies.count"),
        ({"start": -1.0}, "frequencies.start"),
        ({"start": 0.0}, "frequencies.start"),
        ({"start": 10.0, "stop": 1.0}, "frequencies.stop"),
        ({"stop": 1e-300}, "frequencies.stop"),
    ],
)
def test_bad_frequency_grids_are_named(client, oscillator, frequencies, field):
    assert_problem(ask(client, oscillator, inputs=["F"], outputs=["K.q"], frequencies=frequencies), 422, field=field)


def test_a_model_without_states_is_a_422(client, oscillator):
    model = copy.deepcopy(oscillator)
    model["elements"] = [e for e in model["elements"] if e["id"] not in ("M", "K")]
    model["bonds"] = [b for b in model["bonds"] if b["to"] not in ("M", "K")]
    assert_problem(ask(client, model, inputs=["F"]), 422, field="model", code="no-states")


def test_a_free_body_has_no_equilibrium_and_the_answer_says_so(client, oscillator):
    model = copy.deepcopy(oscillator)
    model["elements"] = [e for e in model["elements"] if e["id"] not in ("K", "D")]
    model["bonds"] = [b for b in model["bonds"] if b["to"] not in ("K", "D")]
    model["elements"][0]["parameters"]["effort"] = "F0"  # a constant push: no rest anywhere
    problem = assert_problem(ask(client, model, at="equilibrium"), 422, field="at", code="no-equilibrium")
    assert "singular along M.p" in problem["message"]


def test_a_law_with_no_derivative_at_the_point_is_a_422_not_nan(client, oscillator):
    model = copy.deepcopy(oscillator)
    spring = next(e for e in model["elements"] if e["id"] == "K")
    spring["parameters"] = {"effort_law": "k*sqrt(q)"}  # d/dq is infinite at q = 0, sqrt(q < 0) undefined
    r = ask(client, model, inputs=["F"], outputs=["K.q"])
    assert r.status_code == 422, r.text
    assert_problem(r, 422, field="model", code="no-derivative")
    assert "NaN" not in r.text


def test_a_linearisation_past_the_analysis_budget_is_stopped(settings, oscillator):
    with TestClient(create_app(dataclasses.replace(settings, analysis_budget=1e-9))) as client:
        r = ask(client, oscillator, inputs=["F"], outputs=["K.q"])
    assert_problem(r, 422, field="model", code="analysis-budget")
