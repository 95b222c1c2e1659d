"""POST /api/analyze and /api/simulate against the real engine."""

from __future__ import annotations

import csv
import io
import json
import time

import numpy as np
import pytest
from api_helpers import assert_problem
from fastapi.testclient import TestClient

from bondstudio.api import create_app
from bondstudio.model import parse_document
from bondstudio.settings import REPO_ROOT
from bondstudio.solving.simulate import simulate

LIBRARY = sorted(p.stem for p in (REPO_ROOT / "models").glob("*.json"))


def library_model(name: str) -> dict:
    return json.loads((REPO_ROOT / "models" / f"{name}.json").read_text())


# -- analyze --------------------------------------------------------------------------------


def test_analyze_gives_strokes_steps_states_and_equations(client, oscillator):
    r = client.post("/api/analyze", json={"model": oscillator})
    assert r.status_code == 200, r.text
    a = r.json()
    assert a["ok"] is True
    assert set(a["causality"]) == {"b1", "b2", "b3", "b4"}
    assert a["causality"]["b1"] == "to"  # a bond from Se has its stroke at the far end
    assert a["causality"]["b2"] == "to"  # an I in integral causality has the stroke at its own end
    assert a["causality"]["b3"] == "from"  # a C in integral causality has it at the far end
    assert [s["index"] for s in a["steps"]] == list(range(len(a["steps"])))
    assert all(s["reason"] for s in a["steps"])
    assert {s["name"] for s in a["states"]} == {"M.p", "K.q"}
    assert {e["state"] for e in a["equations"]} == {"M.p", "K.q"}
    assert all("\\" in e["latex"] or "=" in e["latex"] for e in a["equations"])


@pytest.mark.parametrize("name", LIBRARY)
def test_every_library_model_analyses_through_the_api(client, name):
    r = client.post("/api/analyze", json={"model": library_model(name)})
    assert r.status_code == 200 and r.json()["ok"], r.text


def test_causal_conflict_is_200_with_partial_strokes_and_diagnostics(client, oscillator):
    # two effort sources on one 0-junction: the second imposes an effort the first already set
    oscillator["elements"] = [
        {"id": "E1", "type": "Se", "parameters": {"effort": "1"}},
        {"id": "E2", "type": "Se", "parameters": {"effort": "2"}},
        {"id": "J0", "type": "0"},
        {"id": "D", "type": "R", "parameters": {"resistance": "b"}},
    ]
    oscillator["bonds"] = [
        {"id": "b1", "from": "E1", "to": "J0"},
        {"id": "b2", "from": "E2", "to": "J0"},
        {"id": "b3", "from": "J0", "to": "D"},
    ]
    r = client.post("/api/analyze", json={"model": oscillator})
    assert r.status_code == 200, r.text
    a = r.json()
    assert a["ok"] is False
    conflict = next(d for d in a["diagnostics"] if d["code"] == "causal-conflict")
    assert {"E1", "E2"} & set(conflict["elements"]) and conflict["bonds"] and conflict["hint"]
    assert a["causality"]  # the strokes that could be placed are still there
    # and simulating it is refused, naming the junction
    assert_problem(client.post("/api/simulate", json={"model": oscillator}), 422, code="causal-conflict", element="E2")


def test_malformed_graph_is_422_naming_element_bond_and_field(client, oscillator):
    oscillator["elements"][0]["type"] = "Foo"
    oscillator["bonds"][1]["to"] = "nowhere"
    oscillator["elements"][4]["parameters"]["resistance"] = "b*("
    r = client.post("/api/analyze", json={"model": oscillator})
    assert_problem(r, 422, code="unknown-element-type", element="F", field="model.elements[0].type")
    assert_problem(r, 422, code="missing-element", bond="b2", field="model.bonds[1].to")
    assert_problem(r, 422, code="bad-expression", element="D", field="model.elements[4].parameters.resistance")


def test_unknown_name_in_a_law_keeps_the_strokes_and_refuses_the_run(client, oscillator):
    # causality does not depend on values: the strokes are given, the name is a field diagnostic
    oscillator["elements"][2]["parameters"]["inertance"] = "mass_that_does_not_exist"
    r = client.post("/api/analyze", json={"model": oscillator})
    assert r.status_code == 200, r.text
    a = r.json()
    assert a["ok"] is False and set(a["causality"]) == {"b1", "b2", "b3", "b4"}
    [d] = [d for d in a["diagnostics"] if d["code"] == "unknown-name"]
    assert d["elements"] == ["M"] and d["field"] == "elements[2].parameters.inertance"
    assert_problem(
        client.post("/api/simulate", json={"model": oscillator}),
        422,
        element="M",
        field="model.elements[2].parameters.inertance",
    )


# -- simulate -------------------------------------------------------------------------------


def test_simulate_matches_the_engine_and_the_csv_columns(client, oscillator):
    r = client.post("/api/simulate", json={"model": oscillator, "parameters": {"k": 400}, "t_end": 1, "points": 101})
    assert r.status_code == 200, r.text
    body = r.json()
    assert len(body["t"]) == 101 and body["t"][-1] == pytest.approx(1.0)
    direct = simulate(parse_document(oscillator), parameters={"k": 400}, t_end=1, points=101)
    assert body["columns"] == direct.columns
    for name in direct.series:
        np.testing.assert_allclose(
            np.array(body["series"][name], dtype=float), direct.series[name], rtol=1e-9, atol=1e-12
        )
    assert body["stats"]["method"] == "LSODA"

    r = client.post(
        "/api/simulate?format=csv", json={"model": oscillator, "parameters": {"k": 400}, "t_end": 1, "points": 101}
    )
    assert r.headers["content-type"].startswith("text/csv")
    rows = list(csv.reader(io.StringIO(r.text)))
    assert [h.split(" [")[0] for h in rows[0]] == ["t", *direct.columns] and len(rows) == 102
    assert rows[0][0] == "t [s]" and "K.q [m]" in rows[0]  # each header with its unit


def test_a_changed_parameter_changes_the_result(client, oscillator):
    def final_q(k):
        r = client.post("/api/simulate", json={"model": oscillator, "parameters": {"k": k}, "series": ["K.q"]})
        assert r.status_code == 200, r.text
        assert list(r.json()["series"]) == ["K.q"]
        return r.json()["series"]["K.q"]

    assert final_q(100) != final_q(1000)


def test_static_spring_deflection_is_right(client, oscillator):
    # constant force F0 on a damped spring settles at q = F0 / k
    oscillator["elements"][0]["parameters"]["effort"] = "F0*min(1, 1 + t)"
    r = client.post(
        "/api/simulate",
        json={
            "model": oscillator,
            "parameters": {"F0": 5, "b": 20, "k": 100},
            "t_end": 10,
            "points": 11,
            "series": ["K.q"],
        },
    )
    assert r.json()["series"]["K.q"][-1] == pytest.approx(0.05, rel=1e-4)


def test_source_law_that_is_a_bare_parameter(client, oscillator):
    oscillator["elements"][0]["parameters"]["effort"] = "F0"
    assert client.post("/api/simulate", json={"model": oscillator, "points": 3}).status_code == 200


@pytest.mark.parametrize("name", LIBRARY)
def test_every_library_model_simulates_through_the_api(client, name):
    r = client.post("/api/simulate", json={"model": library_model(name), "points": 51})
    assert r.status_code == 200, r.text
    assert all(len(v) == 51 for v in r.json()["series"].values())


@pytest.mark.parametrize(
    "body,field,code",
    [
        ({"parameters": {"nope": 1}}, "parameters.nope", "unknown-parameter"),
        ({"parameters": {"k": "soft"}}, "parameters.k", None),
        ({"t_end": -1}, "t_end", None),
        ({"t_end": 0}, "t_end", None),
        ({"points": 1}, "points", None),
        ({"points": 10**9}, "points", "out-of-range"),
        ({"t_end": 1e9}, "t_end", "out-of-range"),
        ({"method": "Heun"}, "method", "bad-setting"),
        ({"rtol": 2}, "rtol", None),
        ({"series": ["nope"]}, "series[0]", "unknown-series"),
        ({"colour": "red"}, "colour", None),
    ],
)
def test_bad_simulation_requests_name_the_field(client, oscillator, body, field, code):
    assert_problem(client.post("/api/simulate", json={"model": oscillator, **body}), 422, field=field, code=code)


def test_document_defaults_beyond_the_limits_name_the_document_field(settings, oscillator):
    oscillator["simulation"]["points"] = 5000
    with TestClient(create_app(settings.with_(max_points=1000))) as c:
        assert_problem(
            c.post("/api/simulate", json={"model": oscillator}),
            422,
            field="model.simulation.points",
            code="out-of-range",
        )


def test_bad_parameter_expression_in_the_document_is_placed_in_the_model(client, oscillator):
    oscillator["parameters"]["k"]["value"] = "m*"
    assert_problem(
        client.post("/api/simulate", json={"model": oscillator}),
        422,
        field="model.parameters.k.value",
        code="bad-expression",
    )


def test_runaway_simulation_is_stopped_at_the_time_budget(settings, oscillator):
    # very stiff spring, explicit integrator, tight tolerances, a long span: it would run for ages
    with TestClient(create_app(settings.with_(time_budget=0.5))) as c:
        start = time.monotonic()
        r = c.post(
            "/api/simulate",
            json={
                "model": oscillator,
                "parameters": {"k": 1e9, "b": 0},
                "method": "RK45",
                "rtol": 1e-12,
                "atol": 1e-14,
                "t_end": 1000,
                "points": 11,
            },
        )
        assert time.monotonic() - start < 5
        p = assert_problem(r, 422, code="time-budget", field="model")
        assert p["hint"]
        assert c.post("/api/simulate", json={"model": oscillator}).status_code == 200  # the next one runs


def test_only_parameters_changed_reuses_the_analysis(client, oscillator):
    from bondstudio.pipeline import analysis as engine

    client.post("/api/simulate", json={"model": oscillator})
    calls = []
    original = engine._analyze
    engine._analyze = lambda *a, **k: calls.append(1) or original(*a, **k)
    try:
        for k in (10, 20, 30):
            assert client.post("/api/simulate", json={"model": oscillator, "parameters": {"k": k}}).status_code == 200
        oscillator["parameters"]["m"]["value"] = 3.0
        assert client.post("/api/simulate", json={"model": oscillator}).status_code == 200
    finally:
        engine._analyze = original
    assert calls == []


# -- validate -------------------------------------------------------------------------------


def test_validate_reports_every_problem_with_200(client, oscillator):
    r = client.post("/api/validate", json={"model": oscillator})
    assert r.status_code == 200 and r.json() == {"ok": True, "diagnostics": []}

    oscillator["elements"][0]["type"] = "Foo"
    oscillator["bonds"][1]["to"] = "nowhere"
    r = client.post("/api/validate", json={"model": oscillator})
    assert r.status_code == 200 and r.json()["ok"] is False
    by_code = {d["code"]: d for d in r.json()["diagnostics"]}
    assert by_code["unknown-element-type"]["field"] == "elements[0].type"
    assert by_code["missing-element"]["bonds"] == ["b2"]

    del oscillator["name"]
    r = client.post("/api/validate", json={"model": oscillator})
    assert r.status_code == 200 and r.json()["ok"] is False
    assert any(d["field"] == "name" for d in r.json()["diagnostics"])


def test_validate_still_refuses_a_malformed_request(client):
    assert_problem(client.post("/api/validate", json={"model": "text"}), 422, field="model")
    assert_problem(
        client.post("/api/validate", content=b"{", headers={"content-type": "application/json"}),
        422,
        code="invalid-json",
    )
