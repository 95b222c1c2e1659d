"""The sign-in gate and CSRF against a real server with accounts on: every route of the app
(walked from ``app.routes``, so a new router is covered the day it lands) but the open few is
401 without a session, every socket is refused, and every state-changing route with a session
is 403 ``csrf`` without the header or with a wrong one, and passes the check with the right one."""

from __future__ import annotations

import httpx
import pytest
from auth_helpers import OPEN_ROUTES, PASSWORD, Browser, auth_server, cli_users, filled
from fastapi.routing import APIRoute, APIWebSocketRoute, iter_route_contexts
from websockets.exceptions import ConnectionClosed, InvalidStatus
from websockets.sync.client import connect

from bondstudio.api import create_app
from bondstudio.settings import Settings

UNSAFE = ("POST", "PUT", "PATCH", "DELETE")


def app_routes(tmp_path_factory) -> tuple[list[tuple[str, str]], list[str]]:
    """(method, path) of every HTTP route and the path of every socket, as the app has them."""
    tmp = tmp_path_factory.mktemp("routes")
    app = create_app(Settings(data_dir=tmp, frontend_dir=tmp / "none", auth="on"))
    http, sockets = [], []
    for context in iter_route_contexts(app.routes):  # (included routers' routes, with their prefixes)
        route = context.original_route
        if isinstance(route, APIRoute):
            http += [(m, context.path) for m in sorted(context.methods or ()) if m != "HEAD"]
        elif isinstance(route, APIWebSocketRoute):
            sockets.append(context.path)
    app.state.services.store.close()
    return http, sockets


@pytest.fixture(scope="module")
def routes(tmp_path_factory):
    http, sockets = app_routes(tmp_path_factory)
    gated = [(m, p) for m, p in http if (m, p) not in OPEN_ROUTES and p != "/"]
    assert len(gated) > 40 and ("POST", "/api/models") in gated and ("GET", "/viser/{path:path}") in gated
    assert "/api/live" in sockets and "/viser" in sockets
    return gated, sockets


@pytest.fixture(scope="module")
def server(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("csrf")
    assert cli_users(tmp / "data", "add", "--role", "admin", "root@example.org", password=PASSWORD).returncode == 0
    with auth_server(tmp, BONDSTUDIO_VIEWER="0") as s:
        yield s


def test_every_gated_route_needs_a_session(server, routes):
    gated, _ = routes
    wrong = []
    with httpx.Client(base_url=server.url, timeout=30) as anonymous:
        for method, path in gated:
            r = anonymous.request(method, filled(path), json={} if method in UNSAFE else None)
            codes = (
                [p.get("code") for p in r.json().get("detail", [])]
                if r.headers.get("content-type", "").startswith("application/json")
                else []
            )
            if r.status_code != 401 or codes != ["not-signed-in"]:
                wrong.append((method, path, r.status_code, codes))
        # a cookie naming no session is nobody too
        anonymous.cookies.set("bondstudio_session", "forged-token")
        r = anonymous.get("/api/models")
        assert r.status_code == 401
    assert not wrong, wrong


def test_every_socket_needs_a_session(server, routes):
    _, sockets = routes
    host = server.url.removeprefix("http://")
    for path in sockets:
        with pytest.raises((InvalidStatus, ConnectionClosed)) as refused:
            with connect(f"ws://{host}{filled(path)}", origin=f"http://{host}", open_timeout=10) as ws:
                ws.recv(timeout=10)
        if isinstance(refused.value, InvalidStatus):
            assert refused.value.response.status_code == 403, path
        else:
            assert refused.value.rcvd is not None and refused.value.rcvd.code == 1008, path


def test_the_open_routes_are_open(server):
    assert httpx.get(server.url + "/api/health").status_code == 200
    assert httpx.get(server.url + "/api/auth/me").json()["user"] is None
    assert httpx.get(server.url + "/openapi.json").status_code == 200


def test_csrf_on_every_state_changing_route(server, routes):
    gated, _ = routes
    unsafe = [(m, p) for m, p in gated if m in UNSAFE and p != "/api/auth/logout"]
    assert len(unsafe) > 15
    b = Browser(server.url)
    assert b.login("root@example.org").status_code == 200
    good = b.csrf
    assert good
    wrong = []
    try:
        for method, path in unsafe:
            url = filled(path)
            for header in ({}, {"X-CSRF-Token": "not-the-token"}, {"X-CSRF-Token": good[:-1]}, {"X-CSRF-Token": ""}):
                r = b.http.request(method, url, json={}, headers=header)
                codes = [p["code"] for p in r.json()["detail"]] if r.status_code >= 400 else []
                if r.status_code != 403 or codes != ["csrf"]:
                    wrong.append((method, path, header, r.status_code, codes))
            r = b.http.request(method, url, json={}, headers={"X-CSRF-Token": good})
            codes = [p["code"] for p in r.json().get("detail", [])] if r.status_code >= 400 and r.content else []
            if r.status_code in (401, 500) or "csrf" in codes:
                wrong.append((method, path, "right token", r.status_code, codes))
        # the session is still the same one (nothing above signed it out)
        assert b.http.get("/api/auth/me").json()["csrf"] == good
        # logout itself needs the token
        assert b.http.post("/api/auth/logout").status_code == 403
        assert b.http.post("/api/auth/logout", headers={"X-CSRF-Token": good}).status_code == 204
    finally:
        b.close()
    assert not wrong, wrong
