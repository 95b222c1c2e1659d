"""The share pass (``api/share_pass.py``) against a real server with accounts on: a holder of a
share link who is not signed in analyses and simulates with the link's token in
``X-BondStudio-Share`` (and on the live channel, as its subprotocol), and nothing else: every
other route is still 401 with a valid pass, a write included; without a pass it is 401, with an
unknown token 404 ``not-found``, with a revoked one 404 ``share-link-gone``; a live channel
opened with a link closes when the link is revoked; a session's CSRF rules are unchanged by a
pass beside it; requests on a pass are limited per address."""

from __future__ import annotations

import asyncio
import json
import sys

import httpx
import numpy as np
import pytest
import websockets
from auth_helpers import (
    API_TESTS,
    OPEN_ROUTES,
    PASSWORD,
    Browser,
    auth_server,
    cli_users,
    filled,
    new_link,
    teacher_with_model,
)
from fastapi.routing import APIRoute, iter_route_contexts
from scipy.integrate import solve_ivp

if str(API_TESTS) not in sys.path:  # the API tests' helpers (auth_helpers has put them there)
    sys.path.insert(0, str(API_TESTS))

from api_helpers import fixture_model  # noqa: E402

from bondstudio.api import create_app
from bondstudio.api.share_pass import SHARE_HEADER, SHARE_PROTOCOL
from bondstudio.services.container import SHARED_RUNS_PER_MINUTE
from bondstudio.settings import Settings

UNSAFE = ("POST", "PUT", "PATCH", "DELETE")
#: The routes a pass lets through: what the editor needs to show a shared model and run it.
COMPUTE_ROUTES = {
    ("GET", "/api/elements"),
    ("POST", "/api/analyze"),
    ("POST", "/api/validate"),
    ("POST", "/api/simulate"),
    ("POST", "/api/power"),
    ("POST", "/api/linearize"),
    ("POST", "/api/modules/inner"),
    ("POST", "/api/runs/{run}/stop"),
}
#: The 3D view's routes, which a pass opens too (here the 3D view is off: 503 ``viewer-off``, or
#: the page's redirect); tests/accounts/test_share_pass_viewer.py runs them with it on.
VIEWER_ROUTES = {
    ("GET", "/viser"),
    ("GET", "/viser/{path:path}"),
    ("POST", "/api/viewer/{session}/result"),
    ("POST", "/api/viewer/{session}/mode"),
    ("POST", "/api/viewer/{session}/time"),
    ("POST", "/api/viewer/{session}/playback"),
    ("GET", "/api/viewer/{session}"),
    ("GET", "/api/viewer/{session}/events"),
    ("GET", "/api/viewer/{session}/export"),
}
#: Long enough for a socket's close on a loaded machine (revocation is published at once).
WAIT_S = 30


@pytest.fixture(scope="module")
def server(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("share-pass")
    assert cli_users(tmp / "data", "add", "--role", "teacher", "tess@example.org", password=PASSWORD).returncode == 0
    with auth_server(tmp, BONDSTUDIO_VIEWER="0") as running:
        yield running


@pytest.fixture(scope="module")
def teacher(server):
    browser = teacher_with_model(server.url, "tess@example.org", fixture_model(), "oscillator")
    yield browser
    browser.close()


def revoke(teacher: Browser, link: dict) -> None:
    r = teacher.send("DELETE", f"/api/models/{teacher.model_id}/shares/{link['id']}")  # type: ignore[attr-defined]
    assert r.status_code == 200 and r.json()["state"] == "revoked", r.text


def codes(r: httpx.Response) -> list[str]:
    if not r.headers.get("content-type", "").startswith("application/json"):
        return []
    detail = r.json().get("detail", [])
    return [p.get("code") for p in detail] if isinstance(detail, list) else []


def reference_displacement(t: np.ndarray) -> np.ndarray:
    """K.q of the oscillator fixture, m x'' + b x' + k x = F0 sin(10 t) from rest, by scipy."""
    m, k, b, f0 = 1.0, 100.0, 2.0, 1.0

    def rates(time, y):
        return [y[1], (f0 * np.sin(10 * time) - b * y[1] - k * y[0]) / m]

    return solve_ivp(rates, (0, float(t[-1])), [0.0, 0.0], t_eval=t, rtol=1e-10, atol=1e-12).y[0]


def test_a_link_holder_signed_out_analyses_and_simulates(server, teacher):
    link = new_link(teacher)
    with httpx.Client(base_url=server.url, timeout=60, headers={SHARE_HEADER: link["token"]}) as holder:
        assert holder.get("/api/auth/me").json()["user"] is None  # nobody signed in
        model = holder.get(f"/api/shared/{link['token']}").json()["document"]
        assert holder.get("/api/elements").status_code == 200
        analysis = holder.post("/api/analyze", json={"model": model})
        assert analysis.status_code == 200, analysis.text
        assert analysis.json()["ok"] and set(analysis.json()["causality"]) == {"b1", "b2", "b3", "b4"}
        assert analysis.json()["equations"], "the state equations"
        run = holder.post("/api/simulate", json={"model": model, "parameters": {"k": 100.0}})
        assert run.status_code == 200, run.text
        t = np.array(run.json()["t"])
        assert len(t) == 201
        np.testing.assert_allclose(run.json()["series"]["K.q"], reference_displacement(t), atol=1e-6)
        # a slider's value: a stiffer spring moves less (the same run as the teacher's)
        stiff = holder.post("/api/simulate", json={"model": model, "parameters": {"k": 400.0}}).json()
        mine = teacher.send("POST", "/api/simulate", json={"model": model, "parameters": {"k": 400.0}}).json()
        np.testing.assert_allclose(stiff["series"]["K.q"], mine["series"]["K.q"], rtol=1e-9, atol=1e-12)
        assert max(map(abs, stiff["series"]["K.q"])) < max(map(abs, run.json()["series"]["K.q"]))


def test_no_pass_is_401_an_unknown_one_404_a_revoked_one_gone(server, teacher):
    model = fixture_model()
    with httpx.Client(base_url=server.url, timeout=60) as anonymous:
        r = anonymous.post("/api/analyze", json={"model": model})
        assert r.status_code == 401 and codes(r) == ["not-signed-in"]
        r = anonymous.post("/api/simulate", json={"model": model}, headers={SHARE_HEADER: "A" * 43})
        assert r.status_code == 404 and codes(r) == ["not-found"]
        r = anonymous.post("/api/simulate", json={"model": model}, headers={SHARE_HEADER: "x" * 5000})
        assert r.status_code == 404 and codes(r) == ["not-found"]
        link = new_link(teacher)
        assert anonymous.post("/api/analyze", json={"model": model}, headers={SHARE_HEADER: link["token"]}).is_success
        revoke(teacher, link)
        for path in ("/api/analyze", "/api/simulate"):  # at once: the next request
            r = anonymous.post(path, json={"model": model}, headers={SHARE_HEADER: link["token"]})
            assert r.status_code == 404 and codes(r) == ["share-link-gone"], r.text
            assert "revoked" in r.json()["detail"][0]["message"]
            assert teacher.model_id not in r.text  # type: ignore[attr-defined]  # (never naming the model)


def test_a_deleted_models_link_passes_nothing(server, teacher):
    made = teacher.send("POST", "/api/models", json={"model": fixture_model(), "name": "to delete"}).json()
    r = teacher.send("POST", f"/api/models/{made['id']}/shares", json={})
    token = r.json()["token"]
    headers = {SHARE_HEADER: token}
    assert httpx.post(server.url + "/api/analyze", json={"model": fixture_model()}, headers=headers).is_success
    assert teacher.send("DELETE", f"/api/models/{made['id']}").status_code == 200
    r = httpx.post(server.url + "/api/analyze", json={"model": fixture_model()}, headers=headers)
    assert r.status_code == 404 and codes(r) == ["share-link-gone"]


@pytest.fixture(scope="module")
def gated_routes(tmp_path_factory) -> list[tuple[str, str]]:
    tmp = tmp_path_factory.mktemp("routes")
    app = create_app(Settings(data_dir=tmp, frontend_dir=tmp / "none", auth="on"))
    http = []
    for context in iter_route_contexts(app.routes):
        if isinstance(context.original_route, APIRoute):
            http += [(m, context.path) for m in sorted(context.methods or ()) if m != "HEAD"]
    app.state.services.store.close()
    return [(m, p) for m, p in http if (m, p) not in OPEN_ROUTES and p != "/"]


def test_a_pass_opens_the_compute_routes_only_and_never_writes(server, teacher, gated_routes):
    assert COMPUTE_ROUTES | VIEWER_ROUTES <= set(gated_routes) and ("POST", "/api/models") in gated_routes
    link = new_link(teacher)
    passed, wrong = set(), []
    with httpx.Client(base_url=server.url, timeout=60, headers={SHARE_HEADER: link["token"]}) as holder:
        for method, path in gated_routes:
            r = holder.request(method, filled(path), json={} if method in UNSAFE else None)
            if r.status_code == 401 and codes(r) == ["not-signed-in"]:
                continue
            passed.add((method, path))
            if (method, path) in VIEWER_ROUTES and (r.status_code < 500 or codes(r) == ["viewer-off"]):
                continue
            if (method, path) not in COMPUTE_ROUTES or r.status_code >= 500:
                wrong.append((method, path, r.status_code, codes(r)))
        # a write with the pass: refused, nothing saved
        r = holder.post("/api/models", json={"model": fixture_model(), "name": "by a link"})
        assert r.status_code == 401 and codes(r) == ["not-signed-in"]
        r = holder.put(f"/api/models/{teacher.model_id}", json={"model": fixture_model()})  # type: ignore[attr-defined]
        assert r.status_code == 401
    assert not wrong, wrong
    assert passed == COMPUTE_ROUTES | VIEWER_ROUTES
    mine = teacher.send("GET", "/api/models").json()
    assert [m["name"] for m in mine if m["name"] == "by a link"] == []
    assert teacher.send("GET", f"/api/models/{teacher.model_id}").json()["revision"] == 1  # type: ignore[attr-defined]


def test_csrf_rules_are_unchanged_by_a_pass(server, teacher):
    link = new_link(teacher)
    headers = {SHARE_HEADER: link["token"]}
    model = fixture_model()
    # signed in, a pass beside the session: the session's CSRF token is still needed
    r = teacher.http.post("/api/analyze", json={"model": model}, headers=headers)
    assert r.status_code == 403 and codes(r) == ["csrf"]
    r = teacher.http.post("/api/analyze", json={"model": model}, headers={**headers, "X-CSRF-Token": "wrong"})
    assert r.status_code == 403 and codes(r) == ["csrf"]
    assert teacher.send("POST", "/api/analyze", json={"model": model}, headers=headers).status_code == 200
    # a pass with a forged session cookie is the pass alone (the cookie names no session)
    with httpx.Client(base_url=server.url, timeout=60, cookies={"bondstudio_session": "forged"}) as forged:
        assert forged.post("/api/analyze", json={"model": model}, headers=headers).status_code == 200
        assert forged.post("/api/models", json={"model": model}, headers=headers).status_code == 401


def live_url(server) -> str:
    return server.url.replace("http://", "ws://") + "/api/live"


def test_the_live_channel_on_a_pass_runs_and_closes_when_the_link_is_revoked(server, teacher):
    link = new_link(teacher)
    model = fixture_model()

    async def scenario() -> tuple[int | None, str]:
        async with websockets.connect(
            live_url(server), origin=server.url, subprotocols=[SHARE_PROTOCOL, f"{SHARE_PROTOCOL}.{link['token']}"]
        ) as ws:
            assert ws.subprotocol == SHARE_PROTOCOL  # (the token is never echoed)
            await ws.send(json.dumps({"type": "simulate", "id": 1, "model": model, "parameters": {"k": 400.0}}))
            answer = json.loads(await asyncio.wait_for(ws.recv(), WAIT_S))
            assert answer["type"] == "result" and answer["id"] == 1, answer
            assert len(answer["t"]) == 201
            await asyncio.to_thread(revoke, teacher, link)
            with pytest.raises(websockets.ConnectionClosed):
                while True:
                    await asyncio.wait_for(ws.recv(), WAIT_S)
            return ws.close_code, ws.close_reason or ""

    code, reason = asyncio.run(scenario())
    assert code == 1008 and "share-link-gone" in reason, (code, reason)

    async def refused(protocols: list[str]) -> int | None:
        try:
            async with websockets.connect(live_url(server), origin=server.url, subprotocols=protocols) as ws:
                await asyncio.wait_for(ws.recv(), WAIT_S)
        except websockets.ConnectionClosed as closed:
            return closed.rcvd.code if closed.rcvd else None
        except websockets.InvalidStatus as status:
            return status.response.status_code
        return None

    async def signed_in_offering_the_pass() -> str | None:
        cookie = "; ".join(f"{k}={v}" for k, v in teacher.http.cookies.items())
        protocols = [SHARE_PROTOCOL, f"{SHARE_PROTOCOL}.{new_link(teacher)['token']}"]
        async with websockets.connect(
            live_url(server), origin=server.url, subprotocols=protocols, additional_headers={"Cookie": cookie}
        ) as ws:
            await ws.send(json.dumps({"type": "ping"}))
            assert json.loads(await asyncio.wait_for(ws.recv(), WAIT_S))["type"] == "pong"
            return ws.subprotocol

    # a signed-in editor that opened a link offers it too: its session lets it in, the accept names it
    assert asyncio.run(signed_in_offering_the_pass()) == SHARE_PROTOCOL
    # a revoked link, and no link at all, open no channel
    assert asyncio.run(refused([SHARE_PROTOCOL, f"{SHARE_PROTOCOL}.{link['token']}"])) in (403, 1008)
    assert asyncio.run(refused([SHARE_PROTOCOL])) in (403, 1008)


def test_requests_on_a_pass_are_limited_per_address(server):
    # (last: it empties this address's bucket) an unknown token takes a token too, so guessing is bounded
    headers = {SHARE_HEADER: "B" * 43}
    with httpx.Client(base_url=server.url, timeout=60, headers=headers) as guesser:
        answers = [guesser.get("/api/elements") for _ in range(SHARED_RUNS_PER_MINUTE + 5)]
    seen = [r.status_code for r in answers]
    assert 429 in seen, seen  # (the tests above took some of the bucket: the first refusal comes sooner)
    first = seen.index(429)
    assert set(seen[:first]) == {404}
    refused = answers[first]
    assert codes(refused) == ["too-many-requests"] and int(refused.headers["Retry-After"]) >= 1
