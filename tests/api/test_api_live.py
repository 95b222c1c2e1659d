"""WS /api/live: parameter changes in, results out, stale requests dropped."""

from __future__ import annotations

import json

from api_helpers import fixture_model


def slow_model() -> dict:
    doc = fixture_model()
    doc["simulation"].update(t_end=200.0, points=4001)  # some tens of ms per run
    return doc


def receive_until(ws, last_id):
    answers = []
    while True:
        m = ws.receive_json()
        answers.append(m)
        if m.get("id") == last_id:
            return answers


def test_first_message_brings_the_model_later_ones_only_parameters(client):
    with client.websocket_connect("/api/live") as ws:
        ws.send_json({"type": "simulate", "id": 1, "model": fixture_model(), "points": 11, "series": ["K.q"]})
        first = ws.receive_json()
        assert first["type"] == "result" and first["id"] == 1 and first["skipped"] == []
        assert list(first["series"]) == ["K.q"] and len(first["t"]) == 11
        ws.send_json({"type": "simulate", "id": "two", "parameters": {"k": 900}, "points": 11, "series": ["K.q"]})
        second = ws.receive_json()
        assert second["id"] == "two" and second["series"]["K.q"] != first["series"]["K.q"]


def test_fast_drag_drops_stale_requests_and_answers_the_last(client):
    with client.websocket_connect("/api/live") as ws:
        ws.send_json({"type": "simulate", "id": 0, "model": slow_model()})
        for i in range(1, 21):
            ws.send_json({"type": "simulate", "id": i, "parameters": {"k": 100 + i}})
        answers = receive_until(ws, 20)
    ran = [a["id"] for a in answers]
    skipped = [s for a in answers for s in a["skipped"]]
    assert all(a["type"] == "result" for a in answers)
    assert ran[0] == 0 and ran[-1] == 20
    assert len(ran) < 10, ran  # most of the drag was dropped, not queued
    assert sorted(ran + skipped) == list(range(21))  # every request is either answered or reported skipped


def test_a_new_model_replaces_the_old_even_when_its_request_is_skipped(client):
    other = fixture_model()
    other["elements"][2]["initial"] = 5.0  # a different start: M.p(0) = 5
    with client.websocket_connect("/api/live") as ws:
        ws.send_json({"type": "simulate", "id": 0, "model": slow_model()})
        ws.send_json({"type": "simulate", "id": 1, "model": other, "points": 3})
        ws.send_json({"type": "simulate", "id": 2, "parameters": {"k": 150}, "points": 3})
        answers = receive_until(ws, 2)
    assert answers[-1]["series"]["M.p"][0] == 5.0


def test_errors_are_answered_and_the_channel_stays_open(client):
    with client.websocket_connect("/api/live") as ws:
        ws.send_json({"type": "simulate", "id": 1, "parameters": {"k": 1}})
        e = ws.receive_json()
        assert e["type"] == "error" and e["id"] == 1 and e["detail"][0]["field"] == "model"
        ws.send_text("{not json")
        e = ws.receive_json()
        assert e["type"] == "error" and e["detail"][0]["code"] == "invalid-json"
        ws.send_json({"type": "simulate", "id": 2, "model": fixture_model(), "points": 0})
        e = ws.receive_json()
        assert e["type"] == "error" and e["id"] == 2 and e["detail"][0]["field"] == "points"
        ws.send_json({"type": "simulate", "id": 3, "model": fixture_model(), "parameters": {"nope": 1}})
        e = ws.receive_json()
        assert e["type"] == "error" and e["detail"][0]["field"] == "parameters.nope"
        bad = fixture_model()
        bad["elements"][0]["type"] = "Foo"
        ws.send_json({"type": "simulate", "id": 4, "model": bad})
        e = ws.receive_json()
        assert e["detail"][0]["field"] == "model.elements[0].type" and e["detail"][0]["elements"] == ["F"]
        ws.send_json({"type": "ping"})
        assert ws.receive_json()["type"] == "pong"
        ws.send_json({"type": "simulate", "id": 5, "model": fixture_model(), "points": 3})
        assert ws.receive_json()["type"] == "result"


def test_oversized_message_is_refused(settings):
    from fastapi.testclient import TestClient

    from bondstudio.api import create_app

    with TestClient(create_app(settings.with_(max_document_bytes=1000))) as c:
        with c.websocket_connect("/api/live") as ws:
            ws.send_text(json.dumps({"type": "simulate", "id": 1, "model": fixture_model()}))
            assert ws.receive_json()["detail"][0]["code"] == "too-large"


def test_pages_of_other_sites_cannot_open_the_channel(client):
    import pytest
    from starlette.websockets import WebSocketDisconnect

    with pytest.raises(WebSocketDisconnect) as err:
        with client.websocket_connect("/api/live", headers={"origin": "http://evil.example"}) as ws:
            ws.receive_json()
    assert err.value.code == 1008
    with client.websocket_connect("/api/live", headers={"origin": "http://testserver"}) as ws:
        ws.send_json({"type": "ping"})
        assert ws.receive_json()["type"] == "pong"
