"""The middleware that closes an ended session's sockets (``api/session_sockets.py``), driven
directly as ASGI with a handler like the progress sockets' (it only sends, never reads its
socket): the close reaches the browser with 1008 and the broker's reason, nothing the handler
sends after it goes out, and the handler is cancelled; a session revoked in the database only
(the CLI) is found by the next check; another session's end closes nothing."""

from __future__ import annotations

import asyncio
from types import SimpleNamespace

import pytest

from bondstudio.accounts import sessions as S
from bondstudio.accounts import users as U
from bondstudio.api.session_sockets import SessionSockets
from bondstudio.services.broker import Broker
from bondstudio.store import open_store


@pytest.fixture
def world(tmp_path):
    store = open_store(f"sqlite:///{tmp_path}/data/store.sqlite")
    U.migrate_accounts(store.tables)
    ann = U.create_user(store.tables, "ann@example.org", "Ann", "correct horse battery", "teacher")
    services = SimpleNamespace(
        store=store, broker=Broker(), settings=SimpleNamespace(session_idle_hours=12, session_days=14)
    )
    yield services, ann
    store.close()


def run_socket(services, token: str, act, recheck_s: float = 0.2):
    """Runs a sending-only handler behind the middleware; ``act(session_id)`` runs once the
    handler has sent three messages. The messages sent to the browser, and whether the handler
    was cancelled."""
    sent: list[dict] = []
    state = {"cancelled": False, "ticks": 0}

    async def handler(scope, receive, send):
        assert (await receive())["type"] == "websocket.connect"
        await send({"type": "websocket.accept"})
        try:
            while True:
                await asyncio.sleep(0.02)
                state["ticks"] += 1
                await send({"type": "websocket.send", "text": f"tick {state['ticks']}"})
                if state["ticks"] >= 400:  # (the end of a job: the handler closes its socket)
                    await send({"type": "websocket.close", "code": 1000, "reason": "done"})
                    return
        except asyncio.CancelledError:
            state["cancelled"] = True
            raise

    async def main():
        connected = asyncio.Event()
        never = asyncio.Event()

        async def receive():
            if not connected.is_set():
                connected.set()
                return {"type": "websocket.connect"}
            await never.wait()
            return {"type": "websocket.disconnect", "code": 1000}

        async def send(message):
            sent.append(message)

        app = SimpleNamespace(state=SimpleNamespace(services=services))
        scope = {
            "type": "websocket",
            "path": "/api/studies/x/progress",
            "headers": [(b"cookie", f"{S.SESSION_COOKIE}={token}".encode())],
            "app": app,
            "state": {},
        }
        guard = SessionSockets(handler, services, recheck_s=recheck_s)  # type: ignore[arg-type]
        task = asyncio.ensure_future(guard(scope, receive, send))
        while state["ticks"] < 3:
            await asyncio.sleep(0.01)
        session = scope["state"]["bondstudio_session"]  # (the gate's look-up, done by the middleware)
        await asyncio.to_thread(act, session.id)
        await asyncio.wait_for(task, 60)

    asyncio.run(main())
    return sent, state["cancelled"]


def test_a_broker_message_closes_the_socket_and_stops_its_handler(world):
    services, ann = world
    token, _ = S.start_session(services.store.tables, ann)

    def revoke(session_id):
        S.revoke_session(services.store.tables, session_id)
        S.announce_ended(services.broker, "signed out", session_ids=[session_id])

    sent, cancelled = run_socket(services, token, revoke, recheck_s=3600)  # (no periodic check)
    assert sent[-1] == {"type": "websocket.close", "code": 1008, "reason": "signed out"}
    assert [m["type"] for m in sent].count("websocket.close") == 1
    assert cancelled


def test_a_revocation_in_the_database_only_is_found_by_the_next_check(world):
    services, ann = world
    token, _ = S.start_session(services.store.tables, ann)
    sent, cancelled = run_socket(services, token, lambda sid: S.revoke_user_sessions(services.store.tables, ann.id))
    assert sent[-1]["type"] == "websocket.close" and sent[-1]["code"] == 1008
    assert "ended" in sent[-1]["reason"]
    assert cancelled


def test_another_sessions_end_closes_nothing(world):
    services, ann = world
    token, _ = S.start_session(services.store.tables, ann)
    bob = U.create_user(services.store.tables, "bob@example.org", "Bob", "correct horse battery", "student")

    def others_end(_session_id):
        S.announce_ended(services.broker, "signed out", session_ids=["s_someone_else"])
        S.announce_ended(services.broker, "the account was disabled", user_id=bob.id)

    sent, cancelled = run_socket(services, token, others_end)
    assert sent[-1] == {"type": "websocket.close", "code": 1000, "reason": "done"}  # the handler's own end
    assert not cancelled and sum(m["type"] == "websocket.send" for m in sent) == 400
