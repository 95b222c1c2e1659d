"""POST /api/linearize and the live channel's linearisation: shapes, closed forms, errors."""

from __future__ import annotations

import math

import numpy as np
from api_helpers import assert_problem, fixture_model

# the fixture oscillator: m = 1, k = 100, b = 2, F = F0 sin(10 t)
M, K, B = 1.0, 100.0, 2.0


def body(**more) -> dict:
    return {"model": fixture_model(), "inputs": ["F"], "outputs": ["K.q"], **more}


def test_the_answer_has_every_documented_part(client):
    r = client.post("/api/linearize", json=body(at="equilibrium", frequencies={"start": 1, "stop": 100, "count": 50}))
    assert r.status_code == 200, r.text
    data = r.json()
    assert data["states"] == ["M.p", "K.q"] and data["jacobian"] == "exact"
    assert np.allclose(data["A"], [[-B / M, -K], [1 / M, 0]])
    assert data["B"] == [[1.0], [0.0]] and data["C"] == [[0.0, 1.0]] and data["D"] == [[0.0]]
    wn, zeta = math.sqrt(K / M), B / (2 * math.sqrt(K * M))
    (mode,) = data["modes"]
    assert math.isclose(mode["frequency"], wn) and math.isclose(mode["damping"], zeta)
    assert set(mode["shape"]) == set(mode["participation"]) == {"M.p", "K.q"}
    assert math.isclose(sum(mode["participation"].values()), 1.0)
    (resp,) = data["responses"]
    w = np.array(data["frequency"])
    assert len(w) == 50 and math.isclose(w[0], 1) and math.isclose(w[-1], 100)
    assert np.allclose(resp["magnitude"], 1 / np.sqrt((K - M * w**2) ** 2 + (B * w) ** 2))
    assert resp["phase"][0] > -5 and resp["phase"][-1] < -170  # -180 degrees past resonance
    assert resp["zeros"] == [] and math.isclose(resp["gain"], 1 / M)
    assert math.isclose(data["time_scales"]["slowest"], 2 * math.pi / (wn * math.sqrt(1 - zeta**2)))


def test_inputs_and_outputs_may_be_empty(client):
    r = client.post("/api/linearize", json={"model": fixture_model()})
    assert r.status_code == 200, r.text
    data = r.json()
    assert data["B"] == [[], []] and data["C"] == [] and data["responses"] == [] and len(data["modes"]) == 1


def test_at_a_time_simulates_there_first(client):
    r = client.post("/api/linearize", json=body(at={"t": 0.5}))
    assert r.status_code == 200, r.text
    sim = client.post("/api/simulate", json={"model": fixture_model(), "t_end": 0.5, "series": ["K.q"]}).json()
    assert math.isclose(r.json()["at"]["state"]["K.q"], sim["series"]["K.q"][-1], rel_tol=1e-9)


def test_unknown_input_output_and_bad_points_are_named(client):
    assert_problem(
        client.post("/api/linearize", json=body(inputs=["nope"])), 422, field="inputs[0]", code="unknown-input"
    )
    assert_problem(client.post("/api/linearize", json=body(inputs=["K"])), 422, field="inputs[0]", code="not-a-source")
    assert_problem(
        client.post("/api/linearize", json=body(outputs=["x.y"])), 422, field="outputs[0]", code="unknown-output"
    )
    assert_problem(client.post("/api/linearize", json=body(at={"t": -1})), 422, field="at")
    assert_problem(client.post("/api/linearize", json=body(at={"t": 1e30})), 422, field="at.t")
    assert_problem(
        client.post("/api/linearize", json=body(frequencies={"count": 10**7})), 422, field="frequencies.count"
    )
    assert_problem(client.post("/api/linearize", json=body(parameters={"nope": 1})), 422, field="parameters.nope")


# -- the live channel ---------------------------------------------------------------------------


def test_the_live_channel_linearises_beside_a_run(client):
    ask = {
        "inputs": ["F"],
        "outputs": ["K.q"],
        "at": "equilibrium",
        "frequencies": {"start": 1, "stop": 100, "count": 20},
    }
    with client.websocket_connect("/api/live") as ws:
        ws.send_json(
            {"type": "simulate", "id": 1, "model": fixture_model(), "points": 11, "series": ["K.q"], "linearize": ask}
        )
        first = ws.receive_json()
        assert first["type"] == "result" and len(first["series"]["K.q"]) == 11
        (mode,) = first["linearization"]["modes"]
        assert math.isclose(mode["frequency"], math.sqrt(K / M))
        # a slider pull: the same linearisation with the new stiffness
        ws.send_json({"type": "simulate", "id": 2, "parameters": {"k": 400}, "points": 11, "linearize": ask})
        second = ws.receive_json()
        assert math.isclose(second["linearization"]["modes"][0]["frequency"], 20.0)
        # an old message, without linearize, is answered as before
        ws.send_json({"type": "simulate", "id": 3, "points": 11, "series": ["K.q"]})
        third = ws.receive_json()
        assert third["type"] == "result" and "linearization" not in third


def test_a_failed_linearisation_keeps_the_run_and_names_the_fault(client):
    with client.websocket_connect("/api/live") as ws:
        ws.send_json(
            {"type": "simulate", "id": 1, "model": fixture_model(), "points": 11, "linearize": {"inputs": ["K"]}}
        )
        answer = ws.receive_json()
    assert answer["type"] == "result" and answer["linearization"] is None and answer["series"]
    (problem,) = answer["linearization_detail"]
    assert problem["code"] == "not-a-source" and problem["field"] == "inputs[0]"


def test_a_malformed_linearize_field_is_an_error_naming_it(client):
    with client.websocket_connect("/api/live") as ws:
        ws.send_json(
            {"type": "simulate", "id": 1, "model": fixture_model(), "linearize": {"frequencies": {"count": 10**6}}}
        )
        answer = ws.receive_json()
    assert answer["type"] == "error" and any("frequencies.count" in (p["field"] or "") for p in answer["detail"]), (
        answer
    )
