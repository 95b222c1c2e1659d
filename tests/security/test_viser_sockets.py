"""``/viser`` sockets from a hostile page or a flood: refused by Origin and Host, capped per client
address and in all, with the app still answering and its file descriptors and log bounded.

The app runs in uvicorn on 127.0.0.1 with small caps (3 sockets per client, 5 in all); other
client addresses are 127.0.0.2 and 127.0.0.3 (any 127.x address is loopback on Linux).
"""

from __future__ import annotations

import asyncio
import logging
import os
import sys
import time
from pathlib import Path

import httpx
import pytest
import websockets

from bondstudio.settings import Settings
from bondstudio.viewer.limits import RepeatFilter, SocketCap

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "viewer"))

from viewer_helpers import MODELS, LiveServer  # noqa: E402
from viser_client import SUBPROTOCOL  # noqa: E402

PER_CLIENT, TOTAL = 3, 5


@pytest.fixture(scope="module")
def live(tmp_path_factory):
    mp = pytest.MonkeyPatch()
    mp.delenv("BONDSTUDIO_VIEWER", raising=False)
    tmp = tmp_path_factory.mktemp("viser-sockets")
    settings = Settings(
        data_dir=tmp / "data",
        models_dir=MODELS,
        frontend_dir=tmp / "no-frontend",
        allowed_hosts=("127.0.0.1",),
        max_viewer_sockets_per_client=PER_CLIENT,
        max_viewer_sockets_total=TOTAL,
    )
    with LiveServer(settings) as server:
        yield server
    mp.undo()


def fds() -> int:
    """File descriptors open in this process (the server runs in it too)."""
    return len(os.listdir("/proc/self/fd"))


async def _open(live, source: str = "127.0.0.1", **kw):
    return await websockets.connect(
        f"{live.ws_url}/viser", subprotocols=[SUBPROTOCOL], open_timeout=10, local_addr=(source, 0), max_size=None, **kw
    )


async def _close_code(ws) -> int | None:
    """The code the server closes ``ws`` with (None: it stays open for a second)."""
    try:
        while True:
            await asyncio.wait_for(ws.recv(), 1.0)
    except TimeoutError:
        return None
    except websockets.ConnectionClosed as exc:
        return exc.rcvd.code if exc.rcvd else None


def _wait_for_count(live, n: int) -> None:
    deadline = time.monotonic() + 10
    while live.app.state.services.viewer_sockets.count() != n and time.monotonic() < deadline:
        time.sleep(0.05)
    assert live.app.state.services.viewer_sockets.count() == n


def test_a_foreign_origin_or_host_is_refused_before_the_socket_opens(live):
    async def main():
        with pytest.raises(websockets.InvalidStatus) as err:
            await _open(live, origin="http://evil.example")
        assert err.value.response.status_code == 403
        with pytest.raises(websockets.InvalidStatus) as err:  # a DNS-rebound name, Origin to match
            await websockets.connect(
                f"ws://localhost:{live.port}/viser",
                subprotocols=[SUBPROTOCOL],
                origin=f"http://localhost:{live.port}",
                open_timeout=10,
            )
        assert err.value.response.status_code == 403
        ws = await _open(live, origin=live.url)  # the app's own page
        assert await _close_code(ws) is None
        await ws.close()

    asyncio.run(main())
    _wait_for_count(live, 0)


def test_sockets_past_the_caps_are_refused_and_the_app_answers(live, caplog):
    caplog.set_level(logging.WARNING, logger="bondstudio.viewer")

    async def main():
        start = fds()
        mine = [await _open(live) for _ in range(PER_CLIENT)]
        for ws in mine:
            assert await _close_code(ws) is None  # open, and viser asks its session
        over = await _open(live)
        assert await _close_code(over) == 1013  # per client
        others = [await _open(live, "127.0.0.2") for _ in range(TOTAL - PER_CLIENT)]
        assert live.app.state.services.viewer_sockets.count() == TOTAL
        third = await _open(live, "127.0.0.3")
        assert await _close_code(third) == 1013  # in all
        held = fds()
        assert held - start <= 4 * TOTAL + 8  # 3 in the app and 1 here per open socket
        for _ in range(40):  # a flood of refused sockets leaves no descriptor behind
            ws = await _open(live)
            assert await _close_code(ws) == 1013
        assert fds() <= held + 4
        async with httpx.AsyncClient(base_url=live.url, timeout=10) as http:
            assert (await http.get("/api/health")).status_code == 200
            assert (await http.get("/viser/")).status_code == 200
        for ws in mine + others:
            await ws.close()

    asyncio.run(main())
    _wait_for_count(live, 0)
    refusals = [r for r in caplog.records if "refused a socket" in r.getMessage()]
    assert 1 <= len(refusals) <= 5  # 42 refusals, a few lines of log

    async def again():  # with the sockets closed, a new one is accepted
        ws = await _open(live)
        assert await _close_code(ws) is None
        await ws.close()

    asyncio.run(again())


def test_a_mismatched_version_is_closed_here_with_1002(live, capsys):
    async def main():
        ws = await websockets.connect(f"{live.ws_url}/viser", subprotocols=["viser-v0.0.1"], open_timeout=10)
        assert await _close_code(ws) == 1002

    asyncio.run(main())
    assert "Version mismatch" not in capsys.readouterr().out  # viser prints one line per socket


def test_socket_cap_counts():
    cap = SocketCap(per_client=2, total=3)
    assert cap.acquire("a") is None and cap.acquire("a") is None
    assert "this client" in cap.acquire("a")
    assert cap.acquire("b") is None
    assert "the 3D view has 3 sockets" in cap.acquire("c") and cap.count() == 3
    cap.release("a")
    assert cap.acquire("c") is None and cap.count("a") == 1


def test_a_repeated_log_line_is_logged_a_few_times_a_minute():
    log = logging.getLogger("bondstudio.test-repeats")
    seen = []
    handler = logging.Handler()
    handler.emit = seen.append
    log.addHandler(handler)
    log.addFilter(RepeatFilter(burst=5, window=60.0))
    log.propagate = False
    try:
        for _ in range(10_000):
            log.error("socket.accept() out of system resource")
        log.error("another line")
    finally:
        log.removeHandler(handler)
    assert len(seen) == 6
