"""``bondstudio users revoke`` and ``disable``, in a process of their own, publish the end of the
account's sessions to the running servers (``services.broker.publish_from_outside``), so its open
sockets close on the broker's message, not at their next look-up of the session: a real
``serve --workers 2`` with accounts on, on SQLite (through the relay, whose address ``serve``
writes beside the database) and on PostgreSQL (LISTEN/NOTIFY), with one socket on each worker.
The close's reason tells the two paths apart: the message's reason is the CLI's, the look-up's
is "the session ended (signed out, revoked or expired)"."""

from __future__ import annotations

import asyncio
import json
import os
import subprocess
import sys
from pathlib import Path

import pytest
import websockets
from auth_helpers import PASSWORD, Browser, ServerProcess

#: Seconds to wait for a socket to close (a budget on a loaded machine, not a measured speed).
WAIT_S = 30


def _cli(data: Path, env: dict, *args: str, password: str | None = None) -> subprocess.CompletedProcess:
    exe = Path(sys.executable).with_name("bondstudio")
    return subprocess.run(
        [str(exe), "users", "--data", str(data), *args, *(["--password-stdin"] if password is not None else [])],
        input=(password + "\n") if password is not None else None,
        capture_output=True,
        text=True,
        env={**os.environ, **env},
        timeout=60,
    )


@pytest.fixture(params=["sqlite", "postgres"])
def server(request, tmp_path):
    env = {"BONDSTUDIO_DATABASE_URL": ""}
    if request.param == "postgres":
        cluster = request.getfixturevalue("pg_cluster")
        env["BONDSTUDIO_DATABASE_URL"] = cluster.new_database()
    data = tmp_path / "data"
    for email in ("ann@example.org", "bob@example.org", "cy@example.org"):
        assert _cli(data, env, "add", email, password=PASSWORD).returncode == 0
    srv = ServerProcess(
        data,
        env={
            **env,
            "BONDSTUDIO_AUTH": "on",
            "BONDSTUDIO_WORKERS": "2",
            "BONDSTUDIO_VIEWER": "0",
            # (no look at the session within the wait: only the broker's message can close the
            # sockets in time; at the default 5 s a look falling between the CLI's write and its
            # message closed one with the look's reason on a loaded machine)
            "BONDSTUDIO_SESSION_RECHECK_S": str(10 * WAIT_S),
        },
    ).start(timeout=180)
    srv.env_for_cli, srv.kind = env, request.param
    yield srv
    srv.stop()
    if request.param == "postgres":
        cluster.drop_database(env["BONDSTUDIO_DATABASE_URL"])


def _signed_in(server, email: str) -> Browser:
    b = Browser(server.url)
    assert b.login(email).status_code == 200
    return b


async def _socket_on_each_worker(browser: Browser) -> list:
    cookie = "; ".join(f"{k}={v}" for k, v in browser.http.cookies.items())
    url = str(browser.http.base_url).rstrip("/").replace("http://", "ws://") + "/api/live"
    found: dict[str, object] = {}
    for _ in range(60):
        ws = await websockets.connect(url, additional_headers={"Cookie": cookie})
        worker = ws.response.headers["x-bondstudio-worker"]
        if worker in found:
            await ws.close()
        else:
            found[worker] = ws
        if len(found) == 2:
            return list(found.values())
    raise AssertionError("every socket reached one worker")


async def _still_answers(ws) -> None:
    await ws.send(json.dumps({"type": "ping"}))
    await asyncio.wait_for(ws.recv(), WAIT_S)


async def _closed(ws) -> tuple[int, str]:
    with pytest.raises(websockets.ConnectionClosed):
        while True:
            await asyncio.wait_for(ws.recv(), WAIT_S)
    assert ws.close_code is not None
    return ws.close_code, ws.close_reason or ""


def test_the_cli_ending_sessions_closes_their_sockets_through_the_broker(server):
    data, env = server.data_dir, server.env_for_cli
    if server.kind == "sqlite":  # serve wrote its relay's address beside the database
        pointer = data / "bondstudio.sqlite.broker"
        assert pointer.read_text().startswith("unix:") and (pointer.stat().st_mode & 0o777) == 0o600
    bob, ann, cy = (_signed_in(server, e) for e in ("bob@example.org", "ann@example.org", "cy@example.org"))
    told = "through the relay" if server.kind == "sqlite" else "through PostgreSQL"

    async def main():
        bobs, anns, cys = [await _socket_on_each_worker(b) for b in (bob, ann, cy)]
        for ws in bobs + anns + cys:
            await _still_answers(ws)
        done = await asyncio.to_thread(_cli, data, env, "revoke", "bob@example.org")
        assert done.returncode == 0, done.stderr
        assert "1 session(s) ended" in done.stdout and told in done.stdout
        for ws in bobs:  # on both workers, by the CLI's message (the look-up gives another reason)
            assert await _closed(ws) == (1008, "the account's sessions were ended on the server")
        done = await asyncio.to_thread(_cli, data, env, "disable", "cy@example.org")
        assert done.returncode == 0 and told in done.stdout, done.stderr
        for ws in cys:
            assert await _closed(ws) == (1008, "the account was disabled")
        for ws in anns:  # another account's sockets stay open
            await _still_answers(ws)
            await ws.close()

    asyncio.run(main())
    assert bob.send("GET", "/api/models").status_code == 401


def test_without_a_running_server_the_cli_says_the_check_will_do(tmp_path):
    env = {"BONDSTUDIO_DATABASE_URL": ""}
    data = tmp_path / "data"
    assert _cli(data, env, "add", "dee@example.org", password=PASSWORD).returncode == 0
    (data / "bondstudio.sqlite.broker").write_text("unix:" + str(tmp_path / "gone.sock") + "\n")  # a server killed
    done = _cli(data, env, "revoke", "dee@example.org")
    assert done.returncode == 0, done.stderr
    assert "0 session(s) ended; its open sockets close within 5 s (no broker to reach)" in done.stdout
