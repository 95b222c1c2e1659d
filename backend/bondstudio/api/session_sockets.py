"""Open WebSockets of a session that ends are closed (code 1008, with a reason), with accounts on;
so are those a share link's holder opened signed out (``api/share_pass.py``) when the link ends.

A socket's session is checked when it connects (the gate); this middleware keeps checking it
while the socket is open, for every socket of the app in one place (``/api/live``, the class
sockets, study/fit/Monte Carlo progress, ``/viser``): a session that ends closes its sockets

- at once when its end is published on ``services.broker`` topic :data:`SESSIONS_ENDED`
  (sign-out, Revoke in the Sessions dialog, an admin disabling the account: the API publishes
  with :func:`~bondstudio.accounts.sessions.announce_ended`; with the cross-process broker
  every worker's sockets hear it);
- else within ``recheck_s`` seconds (``BONDSTUDIO_SESSION_RECHECK_S``, 5), by looking the
  session up again (one read-only query per open socket every few seconds): the CLI (``bondstudio users revoke/disable/passwd``, in
  another process, perhaps without the broker), idle or absolute expiry.

The close goes to the browser first; the route's handler then sees its socket closed (its
sends are dropped, its next receive is the disconnect) and is cancelled if it has not returned
within :data:`GRACE_S` seconds (a handler waiting on something else than its socket).

A socket a share link's holder opened signed out (the subprotocol ``bondstudio.share.<token>``,
or on ``/viser`` the 3D view's cookie ``bondstudio_share``) is watched the same way: closed at once when the link is revoked (published on
:data:`~bondstudio.accounts.shares.SHARES_ENDED`), else at the next look-up of the link
(expired, its model deleted).
"""

from __future__ import annotations

import asyncio
import contextlib
import logging
from collections.abc import Coroutine
from typing import Any

from starlette.requests import HTTPConnection
from starlette.types import ASGIApp, Message, Receive, Scope, Send

from bondstudio.accounts.sessions import SESSION_COOKIE, SESSIONS_ENDED, Lifetimes, Session, session_for_token
from bondstudio.accounts.shares import SHARES_ENDED
from bondstudio.api.auth_guard import current_session
from bondstudio.api.share_pass import open_shared_model, share_token
from bondstudio.services.container import Services
from bondstudio.services.problems import ApiError

log = logging.getLogger(__name__)

#: Seconds a route's handler has, after its socket was closed, to return before it is cancelled.
GRACE_S = 1.0


def _names(message: dict[str, Any], session: Session) -> bool:
    """Does a :data:`SESSIONS_ENDED` message end ``session``?"""
    sessions = message.get("sessions")
    return (isinstance(sessions, list) and session.id in sessions) or message.get("user") == session.user.id


class SessionSockets:
    """ASGI middleware: closes the open WebSockets of ended sessions (see the module)."""

    def __init__(self, app: ASGIApp, services: Services, recheck_s: float):
        self.app = app
        self.services = services
        self.recheck_s = recheck_s

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        if scope["type"] != "websocket":
            await self.app(scope, receive, send)
            return
        conn = HTTPConnection(scope)
        token = conn.cookies.get(SESSION_COOKIE)
        # the gate's own look-up, done here once (kept on the connection's state for the gate)
        session = await asyncio.to_thread(current_session, conn) if token else None
        if token is not None and session is not None:
            await self._guarded(scope, receive, send, self._watch(token, session))
            return
        shared = share_token(conn)
        if shared is not None:  # a share link's holder, signed out: the gate checks the link
            await self._guarded(scope, receive, send, self._watch_share(shared))
            return
        await self.app(scope, receive, send)  # nobody signed in: the gate refuses it, or a public socket

    async def _guarded(self, scope: Scope, receive: Receive, send: Send, watch: Coroutine[Any, Any, str]) -> None:
        """Run the socket's handler until it returns, or until ``watch`` returns (the close's reason)."""
        state = {"closed_by_app": False, "closed_by_us": False}

        async def guarded_send(message: Message) -> None:
            if state["closed_by_us"]:
                return  # the socket is closed: what the handler still sends goes nowhere
            if message["type"] == "websocket.close":
                state["closed_by_app"] = True
            await send(message)

        app_task = asyncio.ensure_future(self.app(scope, receive, guarded_send))
        watch_task = asyncio.ensure_future(watch)
        try:
            await asyncio.wait({app_task, watch_task}, return_when=asyncio.FIRST_COMPLETED)
            if not app_task.done() and watch_task.exception() is not None:  # (the store did not answer)
                log.warning("cannot keep checking a socket's session: %s", watch_task.exception())
            elif not app_task.done():
                reason = watch_task.result()
                if not state["closed_by_app"]:
                    state["closed_by_us"] = True
                    with contextlib.suppress(Exception):  # the browser may be gone already
                        await send({"type": "websocket.close", "code": 1008, "reason": reason})
                with contextlib.suppress(TimeoutError, asyncio.CancelledError, Exception):
                    await asyncio.wait_for(asyncio.shield(app_task), GRACE_S)
                return
            await app_task  # the handler's own end (its exception, if any, as without this guard)
        finally:
            for task in (watch_task, app_task):
                if not task.done():
                    task.cancel()
                    with contextlib.suppress(asyncio.CancelledError, Exception):
                        await task

    async def _watch(self, token: str, session: Session) -> str:
        """Returns (the close's reason) when ``session`` has ended."""
        services = self.services
        lifetimes = Lifetimes.of(services.settings)
        loop = asyncio.get_running_loop()
        async with services.broker.subscribe(SESSIONS_ENDED) as inbox:
            next_check = loop.time() + self.recheck_s
            while True:
                try:
                    message = await asyncio.wait_for(inbox.get(), max(0.0, next_check - loop.time()))
                except TimeoutError:
                    message = None
                if message is not None:
                    if _names(message, session):
                        return str(message.get("reason") or "the session ended")[:100]
                    continue  # another session's end
                next_check = loop.time() + self.recheck_s
                alive = await asyncio.to_thread(session_for_token, services.store.tables, token, lifetimes=lifetimes)
                if alive is None:
                    return "the session ended (signed out, revoked or expired)"

    async def _watch_share(self, token: str) -> str:
        """Returns (the close's reason) when the share link ``token`` opens nothing any more:
        at once when its revocation is published on :data:`~bondstudio.accounts.shares.SHARES_ENDED`,
        else at the next look-up (expired, its model deleted)."""
        services = self.services
        loop = asyncio.get_running_loop()
        async with services.broker.subscribe(SHARES_ENDED) as inbox:
            share_id = None
            next_check = loop.time()  # (the first look-up at once: it finds the link's id)
            while True:
                try:
                    message = await asyncio.wait_for(inbox.get(), max(0.0, next_check - loop.time()))
                except TimeoutError:
                    message = None
                if message is not None and message.get("share") != share_id:
                    continue  # another link's end
                next_check = loop.time() + self.recheck_s
                try:
                    share, _ = await asyncio.to_thread(open_shared_model, services.store, token)
                except ApiError as exc:
                    return f"{exc.problems[0].code}: {exc.problems[0].message}"[:120]
                share_id = share.id


__all__ = ["GRACE_S", "SessionSockets"]
