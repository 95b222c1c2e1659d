"""The 3D view on a share link's pass (``api/share_pass.py``), against a real server with accounts
and the 3D view on: a holder who is not signed in shows the shared model's scene in the pane
(the editor's requests carry ``X-BondStudio-Share``; the iframe's page, its files and its viser
socket the cookie ``bondstudio_share``, which a change never takes), within the same per-client
socket cap as everyone; a revoked link closes the open socket and refuses the next request."""

from __future__ import annotations

import json
import sys
import time
import uuid

import httpx
import pytest
from auth_helpers import API_TESTS, PASSWORD, auth_server, cli_users, new_link, teacher_with_model

from bondstudio.api.share_pass import SHARE_COOKIE, SHARE_HEADER
from bondstudio.settings import REPO_ROOT

VIEWER_TESTS = REPO_ROOT / "tests" / "viewer"
for folder in (API_TESTS, VIEWER_TESTS):  # the viewer tests' viser client
    if str(folder) not in sys.path:
        sys.path.insert(0, str(folder))

from viser_client import ViserTestClient  # noqa: E402

MODEL = REPO_ROOT / "models" / "string_tube_unlike.json"
#: The links of the string tube's scene (as tests/viewer/test_viewer_live.py draws them).
LINKS = {"/bs/links/index_proximal", "/bs/links/index", "/bs/links/thumb_proximal"}
#: Sockets one client address may hold here (the server's cap, as for everyone).
SOCKETS = 3
#: Long enough for a socket's close on a loaded machine (revocation is published at once).
WAIT_S = 30


@pytest.fixture(scope="module")
def server(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("share-pass-viewer")
    assert cli_users(tmp / "data", "add", "--role", "teacher", "tess@example.org", password=PASSWORD).returncode == 0
    with auth_server(tmp, BONDSTUDIO_VIEWER="1", BONDSTUDIO_MAX_VIEWER_SOCKETS_PER_CLIENT=str(SOCKETS)) as running:
        yield running


@pytest.fixture(scope="module")
def teacher(server):
    browser = teacher_with_model(server.url, "tess@example.org", json.loads(MODEL.read_text()), "string tube")
    yield browser
    browser.close()


def codes(r: httpx.Response) -> list[str]:
    detail = r.json().get("detail", []) if r.headers.get("content-type", "").startswith("application/json") else []
    return [p.get("code") for p in detail] if isinstance(detail, list) else []


def session() -> str:
    return "tab-" + uuid.uuid4().hex


def socket(server, tab: str, cookie: str | None) -> ViserTestClient:
    headers = {"Origin": server.url} | ({"Cookie": f"{SHARE_COOKIE}={cookie}"} if cookie else {})
    return ViserTestClient(server.url.replace("http://", "ws://") + "/viser", tab, headers=headers)


def wait_closed(client: ViserTestClient) -> int | None:
    deadline = time.monotonic() + WAIT_S
    while client.close_code is None and time.monotonic() < deadline:
        time.sleep(0.05)
    return client.close_code


def test_a_link_holder_signed_out_sees_the_scene_and_a_revoke_closes_it(server, teacher):
    link = new_link(teacher)
    token, tab = link["token"], session()
    with httpx.Client(base_url=server.url, timeout=60) as holder:
        assert holder.get("/api/auth/me").json()["user"] is None  # nobody signed in
        model = holder.get(f"/api/shared/{token}").json()["document"]
        assert model["scene"], "the shared model has a scene"
        # the pane's page and its files, on the cookie (an iframe sends no header)
        holder.cookies.set(SHARE_COOKIE, token)
        page = holder.get(f"/viser/?session={tab}&panel=minimized")
        assert page.status_code == 200 and "_bs/session.js" in page.text, page.text[:300]
        for name in ("session.js", "boot.js", "client.css"):
            assert holder.get(f"/viser/_bs/{name}").status_code == 200, name
        with socket(server, tab, token) as viewer:
            viewer.wait_for(lambda c: c.storage_requests, what="the session question")
            # the editor shows its result: the header (the cookie alone changes nothing)
            r = holder.post(f"/api/viewer/{tab}/result", json={"model": model})
            assert r.status_code == 401 and codes(r) == ["not-signed-in"], r.text
            r = holder.post(f"/api/viewer/{tab}/result", json={"model": model}, headers={SHARE_HEADER: token})
            assert r.status_code == 200, r.text
            state = r.json()
            assert state["frames"] == 401 and state["clients"] == 1
            assert set(state["series"]) == {"thetaA", "thetaP", "F1", "F2"}
            viewer.wait_for(lambda c: LINKS <= set(c.nodes), what="the scene's links")
            # the playback's state and its event stream (an EventSource sends no header either)
            assert holder.get(f"/api/viewer/{tab}").json()["frames"] == 401
            scrub = holder.post(f"/api/viewer/{tab}/time", json={"time": 1.0}, headers={SHARE_HEADER: token})
            assert scrub.status_code == 200 and scrub.json()["time"] == pytest.approx(1.0)
            # the cookie opens the 3D view's paths and no other
            assert holder.get("/api/elements").status_code == 401
            assert holder.get("/api/models").status_code == 401
            # revoked: the open socket is closed at once, the next request refused
            r = teacher.send("DELETE", f"/api/models/{teacher.model_id}/shares/{link['id']}")  # type: ignore[attr-defined]
            assert r.status_code == 200 and r.json()["state"] == "revoked"
            assert wait_closed(viewer) == 1008
        for r in (
            holder.get(f"/viser/?session={tab}"),
            holder.get("/viser/_bs/session.js"),
            holder.get(f"/api/viewer/{tab}"),
            holder.post(f"/api/viewer/{tab}/time", json={"time": 0.5}, headers={SHARE_HEADER: token}),
        ):
            assert r.status_code == 404 and codes(r) == ["share-link-gone"], (r.request.url, r.text)
    with socket(server, session(), token) as refused:
        assert wait_closed(refused) == 403  # (refused before it opened)


def test_without_a_pass_the_3d_view_is_closed(server):
    with httpx.Client(base_url=server.url, timeout=60) as anonymous:
        for path in ("/viser/", "/viser/_bs/session.js", f"/api/viewer/{session()}"):
            r = anonymous.get(path)
            assert r.status_code == 401 and codes(r) == ["not-signed-in"], path
    with httpx.Client(base_url=server.url, timeout=60, cookies={SHARE_COOKIE: "A" * 43}) as guesser:
        r = guesser.get("/viser/")
        assert r.status_code == 404 and codes(r) == ["not-found"]
    with socket(server, session(), None) as refused:
        assert wait_closed(refused) == 403


def test_a_holder_has_the_per_client_socket_cap_of_everyone(server, teacher):
    token = new_link(teacher)["token"]
    clients = [socket(server, session(), token) for _ in range(SOCKETS + 1)]
    for c in clients[:SOCKETS]:
        c.__enter__()
    try:
        for c in clients[:SOCKETS]:
            c.wait_for(lambda c: c.storage_requests, what="an open socket")
        with clients[SOCKETS] as over:
            assert wait_closed(over) == 1013  # try again later, as for a signed-in user past the cap
    finally:
        for c in clients[:SOCKETS]:
            c.__exit__(None, None, None)
