"""The live channel (``WS /api/live``) under bad input and hostile pages.

Every request gets an answer, a failure of the engine is logged once and the socket keeps
serving; a socket sent to a name that is not allowed, or opened by another site's page, is
refused before it opens.
"""

from __future__ import annotations

import logging

import pytest
from api_helpers import fixture_model
from starlette.websockets import WebSocketDisconnect

from bondstudio.api.routers import live


def _simulate(request_id, **fields) -> dict:
    return {"type": "simulate", "id": request_id, "points": 11, "series": ["K.q"], **fields}


def test_a_bad_model_and_an_engine_failure_are_answered_and_the_socket_keeps_serving(client, monkeypatch, caplog):
    real = live.run_simulation

    def flaky(services, doc, opts):
        if opts.parameters.get("k") == 13:  # the request that makes "the engine" fail
            raise RuntimeError("engine bug")
        return real(services, doc, opts)

    monkeypatch.setattr(live, "run_simulation", flaky)
    broken = fixture_model()
    broken["bonds"] = "not a list of bonds"
    with caplog.at_level(logging.ERROR, logger="bondstudio.api.live"):
        with client.websocket_connect("/api/live") as ws:
            ws.send_json(_simulate(1, model=broken))
            first = ws.receive_json()
            ws.send_json(_simulate(2, model=fixture_model()))
            second = ws.receive_json()
            ws.send_json(_simulate(3, parameters={"k": 13}))
            third = ws.receive_json()
            ws.send_json(_simulate(4, parameters={"k": 900}))
            fourth = ws.receive_json()
    assert first["type"] == "error" and first["id"] == 1
    assert first["detail"][0]["field"].startswith("model")
    assert second["type"] == "result" and second["id"] == 2 and len(second["t"]) == 11
    assert third["type"] == "error" and third["id"] == 3
    assert third["detail"][0]["code"] == "internal-error" and "engine bug" not in str(third)
    assert fourth["type"] == "result" and fourth["id"] == 4
    failures = [r for r in caplog.records if "failed unexpectedly" in r.getMessage()]
    assert len(failures) == 1 and failures[0].exc_info is not None  # logged once, with its trace


def test_every_kind_of_bad_message_is_answered(client):
    with client.websocket_connect("/api/live") as ws:
        ws.send_text("{not json")
        assert ws.receive_json()["detail"][0]["code"] == "invalid-json"
        ws.send_json({"type": "simulate", "id": 5, "points": "many"})
        answer = ws.receive_json()
        assert answer["id"] == 5 and answer["detail"][0]["field"] == "points"
        ws.send_json(_simulate(6))  # no model on this connection yet
        answer = ws.receive_json()
        assert answer["id"] == 6 and answer["detail"][0]["field"] == "model"
        ws.send_json({"type": "ping", "id": 7})
        assert ws.receive_json() == {"type": "pong", "id": 7}


@pytest.mark.parametrize(
    "headers",
    [
        {"host": "evil.example"},  # a DNS-rebound page: its Host and Origin match, the name is not allowed
        {"host": "evil.example", "origin": "http://evil.example"},
        {"origin": "http://evil.example"},  # another site's page
        {"origin": "http://127.0.0.1:9999"},  # a page of another port on this machine
    ],
)
def test_a_socket_from_a_foreign_name_or_page_is_refused(client, headers):
    with pytest.raises(WebSocketDisconnect) as refused:
        with client.websocket_connect("/api/live", headers=headers) as ws:
            ws.receive_json()
    assert refused.value.code == 1008


def test_a_page_of_this_server_may_connect(client):
    with client.websocket_connect("/api/live", headers={"origin": "http://testserver"}) as ws:
        ws.send_json({"type": "ping", "id": 1})
        assert ws.receive_json()["type"] == "pong"
