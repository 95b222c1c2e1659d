"""Network edges of the API: security headers on every answer, the allowed host names (the DNS
rebinding guard), bounded path numbers and a cheap health check."""

from __future__ import annotations

import pytest
from api_helpers import assert_problem
from fastapi.responses import PlainTextResponse
from fastapi.testclient import TestClient

from bondstudio.api import create_app
from bondstudio.api.http import DOCS_POLICY, EDITOR_POLICY
from bondstudio.api.server import hosts_notice, served_hosts
from bondstudio.settings import Settings


def _directives(policy: str) -> dict[str, list[str]]:
    out = {}
    for part in policy.split(";"):
        name, *values = part.split()
        out[name] = values
    return out


# -- security headers ----------------------------------------------------------------------------


@pytest.mark.parametrize(
    "method, path, body",
    [
        ("GET", "/api/health", None),
        ("GET", "/api/elements", None),
        ("GET", "/api/no-such-thing", None),  # 404
        ("POST", "/api/simulate", {"model": "not a model"}),  # 422
        ("GET", "/", None),  # the plain index page
    ],
)
def test_every_answer_has_the_security_headers(client, method, path, body):
    r = client.request(method, path, json=body)
    assert r.headers["x-content-type-options"] == "nosniff"
    assert r.headers["x-frame-options"] == "SAMEORIGIN"
    assert r.headers["referrer-policy"] == "same-origin"
    assert r.headers["content-security-policy"] == EDITOR_POLICY


def test_the_editor_policy_allows_no_inline_script_plugins_or_foreign_frames():
    d = _directives(EDITOR_POLICY)
    assert d["script-src"] == ["'self'"] and d["style-src-elem"] == ["'self'"]
    assert d["object-src"] == ["'none'"] and d["base-uri"] == ["'none'"]
    assert d["frame-ancestors"] == ["'self'"]
    assert not any("unsafe-eval" in v for vs in d.values() for v in vs)


def test_a_refusal_by_the_body_limit_also_has_the_headers(settings):
    with TestClient(create_app(settings.with_(max_document_bytes=100))) as c:
        r = c.post("/api/simulate", content=b"x" * 500, headers={"content-type": "application/json"})
        assert r.status_code == 413 and r.headers["x-content-type-options"] == "nosniff"


def test_the_api_pages_get_their_own_policy_and_still_load(client):
    """Swagger UI and Redoc start from an inline script and load their bundles from jsDelivr."""
    for path in ("/docs", "/redoc"):
        r = client.get(path)
        assert r.status_code == 200 and r.headers["content-security-policy"] == DOCS_POLICY
        d = _directives(DOCS_POLICY)
        assert "'unsafe-inline'" in d["script-src"] and "https://cdn.jsdelivr.net" in d["script-src"]
        assert 'src="https://cdn.jsdelivr.net/' in r.text  # the viewer's bundle, allowed above
        assert d["frame-ancestors"] == ["'self'"] and d["object-src"] == ["'none'"]
    assert "<script>" in client.get("/docs").text  # Swagger UI's inline start, allowed above


def test_a_policy_a_route_sets_itself_is_kept(settings):
    app = create_app(settings)

    @app.get("/own-policy")
    def own_policy() -> PlainTextResponse:
        return PlainTextResponse(
            "x", headers={"Content-Security-Policy": "default-src 'none'", "X-Frame-Options": "DENY"}
        )

    with TestClient(app) as c:
        r = c.get("/own-policy")
    assert r.headers["content-security-policy"] == "default-src 'none'"
    assert r.headers["x-frame-options"] == "DENY" and r.headers["x-content-type-options"] == "nosniff"
    assert len(r.headers.get_list("content-security-policy")) == 1


# -- allowed host names --------------------------------------------------------------------------


@pytest.mark.parametrize("path", ["/api/health", "/api/models", "/", "/api/no-such-thing"])
def test_a_host_name_that_is_not_allowed_is_refused(client, path):
    r = client.get(path, headers={"host": "evil.example:8000"})
    problem = assert_problem(r, 400, field="host", code="host-not-allowed")
    assert "BONDSTUDIO_ALLOWED_HOSTS" in problem["hint"]
    assert r.headers["x-content-type-options"] == "nosniff"


def test_a_post_to_a_rebound_name_saves_nothing(client, oscillator):
    r = client.post("/api/models", json={"model": oscillator}, headers={"host": "evil.example"})
    assert r.status_code == 400
    assert client.get("/api/models").json() == []


def test_by_default_only_the_loopback_names_are_answered(tmp_path, models_dir):
    app = create_app(Settings(data_dir=tmp_path / "data", models_dir=models_dir, frontend_dir=tmp_path / "none"))
    with TestClient(app, base_url="http://127.0.0.1:8000") as c:
        assert c.get("/api/health").status_code == 200
        assert c.get("/api/health", headers={"host": "localhost:8000"}).status_code == 200
        assert c.get("/api/health", headers={"host": "[::1]:8000"}).status_code == 200
        assert c.get("/api/health", headers={"host": "192.168.1.20:8000"}).status_code == 400
        assert c.get("/api/health", headers={"host": "localhost.evil.example"}).status_code == 400


def test_allowed_hosts_from_the_environment(tmp_path, models_dir):
    settings = Settings.from_env(
        {"BONDSTUDIO_ALLOWED_HOSTS": "bondstudio.lan, .school.example"},
        data_dir=tmp_path / "data",
        models_dir=models_dir,
        frontend_dir=tmp_path / "none",
    )
    with TestClient(create_app(settings), base_url="http://bondstudio.lan") as c:
        assert c.get("/api/health").status_code == 200
        assert c.get("/api/health", headers={"host": "room4.school.example"}).status_code == 200
        assert c.get("/api/health", headers={"host": "127.0.0.1"}).status_code == 400


def test_serve_answers_the_one_address_it_binds():
    assert served_hosts(Settings(host="192.168.1.20")) == ("127.0.0.1", "localhost", "::1", "192.168.1.20")
    assert served_hosts(Settings(host="127.0.0.1")) == ("127.0.0.1", "localhost", "::1")
    assert served_hosts(Settings(host="0.0.0.0")) == ("127.0.0.1", "localhost", "::1")


def test_serve_on_every_interface_says_how_to_allow_names():
    notice = hosts_notice(Settings(host="0.0.0.0"), {})
    assert "BONDSTUDIO_ALLOWED_HOSTS" in notice and "127.0.0.1, localhost, ::1" in notice
    configured = Settings(host="0.0.0.0", allowed_hosts=("bondstudio.lan",))
    assert "bondstudio.lan" in hosts_notice(configured, {"BONDSTUDIO_ALLOWED_HOSTS": "bondstudio.lan"})
