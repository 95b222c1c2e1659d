"""``WS /api/classes/{id}/live`` with accounts off (everyone is LOCAL, who teaches every class):
the teacher's messages are validated (a refusal names the field and is not relayed), a second
connection takes over, another origin is refused."""

from __future__ import annotations

import copy
import json
import sys
from pathlib import Path

import pytest
from fastapi.testclient import TestClient
from starlette.websockets import WebSocketDisconnect

API_TESTS = Path(__file__).resolve().parents[1] / "api"
if str(API_TESTS) not in sys.path:  # the API tests' helpers and fixtures
    sys.path.insert(0, str(API_TESTS))

from api_helpers import TEST_HOSTS, fixture_model  # noqa: E402

from bondstudio.accounts import following  # noqa: E402
from bondstudio.api import create_app  # noqa: E402
from bondstudio.settings import Settings  # noqa: E402


@pytest.fixture
def client(tmp_path, monkeypatch):
    # LOCAL teaches class c1 (whatever the classes' tables say: this tests the route, not them)
    monkeypatch.setattr(following, "role_in_class", lambda tables, class_id, user: "teacher" if user.local else None)
    settings = Settings(data_dir=tmp_path / "data", frontend_dir=tmp_path / "none", allowed_hosts=TEST_HOSTS)
    with TestClient(create_app(settings)) as c:
        yield c


def error_of(ws) -> dict:
    answer = ws.receive_json()
    assert answer["type"] == "error", answer
    return answer["detail"][0]


@pytest.mark.parametrize(
    ("message", "code", "field"),
    [
        ({"type": "step", "step": 10**9}, None, "step"),
        ({"type": "step", "step": 1.5}, None, "step"),
        ({"type": "time", "t": "soon"}, None, "t"),
        ({"type": "parameters", "values": {"k": "1e400"}}, None, "values.k"),
        ({"type": "parameters", "values": {"k": 1}, "extra": "<script>"}, None, "extra"),
        ({"type": "open", "model": {"format": "bondstudio-model", "elements": "x"}}, None, "model"),
        ({"type": "shout", "text": "hi"}, None, "body"),
    ],
)
def test_a_bad_message_is_refused_naming_its_field(client, message, code, field):
    with client.websocket_connect("/api/classes/c1/live") as ws:
        ws.send_text(json.dumps(message))
        problem = error_of(ws)
        assert problem["field"].startswith(field), problem
        if code:
            assert problem["code"] == code, problem
        ws.send_text('{"type": "ping"}')
        assert ws.receive_json() == {"type": "pong"}  # the connection goes on


def test_infinite_time_and_a_huge_message_are_refused(client):
    with client.websocket_connect("/api/classes/c1/live") as ws:
        ws.send_text('{"type": "time", "t": Infinity}')
        assert error_of(ws)["code"] == "invalid-json"
        ws.send_text(
            json.dumps(
                {"type": "open", "model": {"pad": "x" * (client.app.state.services.settings.max_document_bytes + 1)}}
            )
        )
        assert error_of(ws)["code"] == "too-large"


def test_a_model_is_checked_within_the_limits_simulate_has(tmp_path, monkeypatch):
    monkeypatch.setattr(following, "role_in_class", lambda tables, class_id, user: "teacher")
    settings = Settings(
        data_dir=tmp_path / "d", frontend_dir=tmp_path / "none", allowed_hosts=TEST_HOSTS, max_elements=3
    )
    doc = copy.deepcopy(fixture_model())
    assert len(doc["elements"]) > 3
    with TestClient(create_app(settings)) as client, client.websocket_connect("/api/classes/c1/live") as ws:
        ws.send_text(json.dumps({"type": "open", "model": doc}))
        problem = error_of(ws)
    assert (problem["code"], problem["field"]) == ("too-many-elements", "model.elements"), problem


def test_a_second_connection_takes_over_and_the_first_is_told(client):
    with client.websocket_connect("/api/classes/c1/live") as first:
        first.send_text(json.dumps({"type": "open", "model": fixture_model(), "name": "oscillator"}))
        first.send_text('{"type": "ping"}')
        assert first.receive_json() == {"type": "pong"}  # (the open was taken: no error before it)
        with client.websocket_connect("/api/classes/c1/live") as second:
            second.send_text('{"type": "ping"}')
            assert second.receive_json() == {"type": "pong"}
            assert first.receive_json() == {"type": "taken-over"}
            with pytest.raises(WebSocketDisconnect):
                first.receive_json()


def test_another_origin_is_refused(client):
    with pytest.raises(WebSocketDisconnect) as refused:
        with client.websocket_connect("/api/classes/c1/live", headers={"origin": "http://evil.example"}) as ws:
            ws.receive_json()
    assert refused.value.code == 1008


def test_a_class_id_past_any_length_is_refused(client):
    with pytest.raises(WebSocketDisconnect) as refused:
        with client.websocket_connect("/api/classes/" + "c" * 300 + "/live") as ws:
            ws.receive_json()
    assert refused.value.code == 1008 and refused.value.reason.startswith("not-in-class")
