"""Bad input gets a 4xx whose JSON body names the field or element at fault; limits hold."""

from __future__ import annotations

from api_helpers import assert_problem
from fastapi.testclient import TestClient

from bondstudio.api import create_app


def post_raw(client, path, raw: bytes, content_type="application/json"):
    return client.post(path, content=raw, headers={"content-type": content_type})


def test_invalid_json(client):
    assert_problem(post_raw(client, "/api/models", b'{"model": {'), 422, field="body", code="invalid-json")


def test_nan_and_infinity_are_refused(client):
    for raw in (
        b'{"model": {"name": "x", "parameters": {"k": {"value": NaN}}}}',
        b'{"model": {"name": "x", "parameters": {"k": {"value": Infinity}}}}',
        b'{"model": {"name": "x", "parameters": {"k": {"value": 1e999}}}}',
    ):
        assert_problem(post_raw(client, "/api/models", raw), 422, field="body", code="invalid-json")


def test_body_that_is_not_an_object(client):
    assert_problem(client.post("/api/models", json=[1, 2]), 422)
    assert_problem(client.post("/api/models", json={"model": [1]}), 422, field="model")
    assert_problem(client.post("/api/models", json={"model": "text"}), 422, field="model")


def test_missing_and_extra_fields(client, oscillator):
    assert_problem(client.post("/api/models", json={}), 422, field="model", code="missing-field")
    assert_problem(client.post("/api/models", json={"model": oscillator, "colour": 1}), 422, field="colour")
    del oscillator["name"]
    assert_problem(client.post("/api/models", json={"model": oscillator}), 422, field="model.name")


def test_bad_element_id_names_the_element_path(client, oscillator):
    oscillator["elements"][0]["id"] = "not an identifier"
    assert_problem(client.post("/api/models", json={"model": oscillator}), 422, field="model.elements[0].id")


def test_wrong_format_and_newer_version(client, oscillator):
    assert_problem(
        client.post("/api/models", json={"model": {**oscillator, "format": "other"}}), 422, field="model.format"
    )
    assert_problem(
        client.post("/api/models", json={"model": {**oscillator, "version": 99}}), 422, field="model.version"
    )


def test_unknown_route_and_method(client):
    assert_problem(client.get("/api/nothing"), 404, field="path")
    p = assert_problem(client.delete("/api/elements"), 405, field="path")
    assert "GET" in p["hint"]


def test_body_size_limit(settings, oscillator):
    with TestClient(create_app(settings.with_(max_document_bytes=2000))) as c:
        oscillator["description"] = "x" * 3000
        assert_problem(c.post("/api/models", json={"model": oscillator}), 413, field="body", code="too-large")

        def chunks():  # no Content-Length: the bytes are counted as they come
            yield b'{"model": {"name": "' + b"y" * 1500
            yield b"y" * 1500 + b'"}}'

        r = c.post("/api/models", content=chunks(), headers={"content-type": "application/json"})
        assert_problem(r, 413, code="too-large")
        assert c.get("/api/health").status_code == 200


def test_element_and_bond_count_limits(settings, oscillator):
    with TestClient(create_app(settings.with_(max_elements=3, max_bonds=2))) as c:
        r = c.post("/api/models", json={"model": oscillator})
        assert_problem(r, 422, field="model.elements", code="too-many-elements")
        assert_problem(r, 422, field="model.bonds", code="too-many-bonds")


def test_every_error_body_is_json_with_the_one_shape(client):
    for r in (
        client.get("/api/models/x/revisions/1"),
        client.post("/api/models", content=b"x"),
        client.put("/api/models/x", json={}),
    ):
        assert r.headers["content-type"] == "application/json"
        assert_problem(r, r.status_code)
        assert "Traceback" not in r.text


def test_union_branches_are_reported_as_one_problem_at_the_field(client, oscillator):
    oscillator["elements"][2]["initial"] = {"not": "a number"}
    r = client.post("/api/models", json={"model": oscillator})
    assert r.status_code == 422
    (p,) = r.json()["detail"]
    assert p["field"] == "model.elements[2].initial" and p["elements"] == ["M"]
    assert "number" in p["message"] and "string" in p["message"]
