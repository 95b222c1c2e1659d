"""A session that ends closes its open WebSockets (``api/session_sockets.py``), on a real server
with accounts on: revoked from another browser (the broker's message), signed out, or revoked
by ``bondstudio users revoke`` in another process (the next check of the session); each closed
with 1008 and a reason, while another session's socket stays open and answers."""

from __future__ import annotations

import asyncio
import json

import pytest
import websockets
from auth_helpers import PASSWORD, Browser, auth_server, cli_users

#: Long enough for the slowest path (the periodic check, every 5 s) on a loaded machine.
WAIT_S = 30


@pytest.fixture(scope="module")
def server(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("sockets")
    for email in ("ann@example.org", "bob@example.org"):
        assert cli_users(tmp / "data", "add", "--role", "teacher", email, password=PASSWORD).returncode == 0
    with auth_server(tmp, BONDSTUDIO_VIEWER="0") as running:
        running.tmp = tmp
        yield running


def signed_in(server, email: str) -> Browser:
    browser = Browser(server.url)
    assert browser.login(email).status_code == 200
    return browser


def live(browser: Browser):
    cookie = "; ".join(f"{k}={v}" for k, v in browser.http.cookies.items())
    url = str(browser.http.base_url).rstrip("/").replace("http://", "ws://") + "/api/live"
    return websockets.connect(url, additional_headers={"Cookie": cookie})


def current_session_id(browser: Browser) -> str:
    listed = browser.send("GET", "/api/auth/sessions").json()
    return next(s["id"] for s in listed if s["current"])


async def closed(ws) -> tuple[int | None, str]:
    """The close code and reason, once the server closes the socket."""
    with pytest.raises(websockets.ConnectionClosed):
        while True:  # (nothing is sent to this socket: the first thing read is the close)
            await asyncio.wait_for(ws.recv(), WAIT_S)
    return ws.close_code, ws.close_reason or ""


async def still_answers(ws) -> None:
    """The socket is open: a request of the live protocol gets its answer."""
    await ws.send(json.dumps({"id": "ping", "model": {"nonsense": True}}))
    answer = json.loads(await asyncio.wait_for(ws.recv(), WAIT_S))
    assert answer["id"] == "ping"


def test_revoking_a_session_from_another_browser_closes_its_socket(server):
    ann_laptop, ann_phone = signed_in(server, "ann@example.org"), signed_in(server, "ann@example.org")
    bob = signed_in(server, "bob@example.org")
    laptop_session = current_session_id(ann_laptop)

    async def main():
        async with live(ann_laptop) as laptop, live(ann_phone) as phone, live(bob) as bobs:
            await still_answers(laptop)  # open and served before the revocation
            revoked = await asyncio.to_thread(ann_phone.send, "DELETE", f"/api/auth/sessions/{laptop_session}")
            assert revoked.status_code == 204
            code, reason = await closed(laptop)
            assert code == 1008 and "ended" in reason
            await still_answers(phone)  # Ann's other session and Bob's are untouched
            await still_answers(bobs)

    asyncio.run(main())
    assert ann_laptop.send("GET", "/api/models").status_code == 401
    assert ann_phone.send("GET", "/api/models").status_code == 200


def test_signing_out_closes_the_sockets_of_that_session(server):
    ann = signed_in(server, "ann@example.org")

    async def main():
        async with live(ann) as first, live(ann) as second:
            await still_answers(first)
            assert (await asyncio.to_thread(ann.send, "POST", "/api/auth/logout")).status_code == 204
            for ws in (first, second):
                code, reason = await closed(ws)
                assert (code, reason) == (1008, "signed out")

    asyncio.run(main())


def test_the_cli_revoking_an_account_closes_its_sockets(server):
    """``bondstudio users revoke`` runs in another process, with no broker: the socket's next
    look-up of its session (every few seconds) finds it ended."""
    bob = signed_in(server, "bob@example.org")
    ann = signed_in(server, "ann@example.org")

    async def main():
        async with live(bob) as bobs, live(ann) as anns:
            await still_answers(bobs)
            done = await asyncio.to_thread(cli_users, server.tmp / "data", "revoke", "bob@example.org")
            assert done.returncode == 0, done.stderr
            code, reason = await closed(bobs)
            assert code == 1008 and "ended" in reason
            await still_answers(anns)

    asyncio.run(main())
    assert bob.send("GET", "/api/models").status_code == 401
