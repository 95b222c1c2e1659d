"""The 3D view served by one process for every worker (``bondstudio serve --workers N``).

A 3D view session lives in the memory of the process whose viser server shows it, and a
browser's requests land on any worker: the editor's ``POST /api/viewer/{session}/result`` on
one, the ``/viser`` socket of its iframe on another. So with several workers the 3D view runs
in one process of its own, the *viewer process* (a whole app, with its viser server, listening
on a Unix socket in a folder only this user can enter), and every worker hands it each request
under ``/viser`` and ``/api/viewer/`` (:class:`ViewerForward`), HTTP and WebSocket alike, with
the headers the browser sent (Host, Origin, cookies: the viewer process makes every check the
one-process app makes) and the client's address in ``X-BondStudio-Client``, which only the
viewer process reads (:class:`ForwardedClient`; nothing else can reach its socket). The caps
on 3D sessions and ``/viser`` sockets per client and in all are then counted in one place, as
with one worker. Why not a viser per worker: a socket and the result it must show would meet
only by chance (see ``bondstudio.services.workers``).
"""

from __future__ import annotations

import asyncio
import logging
from typing import Any

import httpx
from starlette.types import ASGIApp, Message, Receive, Scope, Send

from bondstudio.api.workers import WORKER_HEADER

log = logging.getLogger("bondstudio.viewer")

#: The header carrying the browser's address from a worker to the viewer process.
CLIENT_HEADER = b"x-bondstudio-client"
#: Headers that belong to one connection, not to the request (RFC 9110 7.6.1), and never forwarded.
HOP_BY_HOP = frozenset(
    {
        b"connection",
        b"keep-alive",
        b"proxy-connection",
        b"te",
        b"trailer",
        b"transfer-encoding",
        b"upgrade",
        CLIENT_HEADER,
    }
)
#: The paths the viewer process answers.
VIEWER_PREFIXES = ("/viser/", "/api/viewer/")


def viewer_path(path: str) -> bool:
    return path == "/viser" or path.startswith(VIEWER_PREFIXES)


def _client_host(scope: Scope) -> str:
    client = scope.get("client")
    return client[0] if client else "unknown"


def _headers(scope: Scope) -> list[tuple[bytes, bytes]]:
    """The request's headers to forward, and the client's address."""
    kept = [(k, v) for k, v in scope.get("headers", ()) if k.lower() not in HOP_BY_HOP]
    return [*kept, (CLIENT_HEADER, _client_host(scope).encode())]


class ViewerForward:
    """ASGI middleware of a worker: requests and sockets of the 3D view go to the viewer process
    listening on the Unix socket ``socket_path``; everything else to the app."""

    def __init__(self, app: ASGIApp, socket_path: str):
        self.app = app
        self.socket_path = socket_path
        self._http: httpx.AsyncClient | None = None

    def _client(self) -> httpx.AsyncClient:
        if self._http is None:
            self._http = httpx.AsyncClient(
                transport=httpx.AsyncHTTPTransport(uds=self.socket_path),
                # a result posted without one is simulated there (within the time budget); the
                # event stream never ends by itself
                timeout=httpx.Timeout(connect=10.0, read=None, write=60.0, pool=60.0),
            )
        return self._http

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        if scope["type"] == "http" and viewer_path(scope["path"]):
            await self._http_request(scope, receive, send)
        elif scope["type"] == "websocket" and viewer_path(scope["path"]):
            await self._socket(scope, receive, send)
        else:
            await self.app(scope, receive, send)

    # -- HTTP ------------------------------------------------------------------------------

    async def _http_request(self, scope: Scope, receive: Receive, send: Send) -> None:
        body = bytearray()
        while True:
            message = await receive()
            if message["type"] == "http.disconnect":
                return
            body += message.get("body", b"")
            if not message.get("more_body"):
                break
        target = scope.get("raw_path") or scope["path"].encode()
        if scope.get("query_string"):
            target += b"?" + scope["query_string"]
        request = self._client().build_request(
            scope["method"], "http://viewer" + target.decode("latin-1"), headers=_headers(scope), content=bytes(body)
        )
        try:
            response = await self._client().send(request, stream=True)
        except httpx.HTTPError as exc:
            log.warning("3D view: the viewer process did not answer: %s", exc)
            await _unavailable(send)
            return
        # the answer streams (an event stream never ends): stop it when the browser leaves
        gone = asyncio.create_task(_disconnected(receive))
        try:
            # (the worker names itself: with several workers every answer says which one answered)
            headers = [
                (k, v) for k, v in response.headers.raw if k.lower() not in HOP_BY_HOP and k.lower() != WORKER_HEADER
            ]
            await send({"type": "http.response.start", "status": response.status_code, "headers": headers})
            chunks = response.aiter_raw().__aiter__()
            while True:
                step = asyncio.ensure_future(chunks.__anext__())
                await asyncio.wait({step, gone}, return_when=asyncio.FIRST_COMPLETED)
                if not step.done():  # the browser left
                    step.cancel()
                    return
                try:
                    chunk = step.result()
                except StopAsyncIteration:
                    break
                await send({"type": "http.response.body", "body": chunk, "more_body": True})
            await send({"type": "http.response.body", "body": b"", "more_body": False})
        except httpx.HTTPError as exc:
            log.warning("3D view: the viewer process's answer broke off: %s", exc)
        finally:
            gone.cancel()
            await response.aclose()

    # -- WebSocket -------------------------------------------------------------------------

    async def _socket(self, scope: Scope, receive: Receive, send: Send) -> None:
        import websockets
        from websockets.typing import Origin, Subprotocol

        first = await receive()
        if first["type"] != "websocket.connect":
            return
        headers = dict(_headers(scope))
        host = headers.get(b"host", b"localhost").decode("latin-1")
        origin = headers.get(b"origin")
        target = scope.get("raw_path") or scope["path"].encode()
        if scope.get("query_string"):
            target += b"?" + scope["query_string"]
        passed = [
            (k.decode("latin-1"), v.decode("latin-1"))
            for k, v in headers.items()
            if k in (b"cookie", b"user-agent", CLIENT_HEADER)
        ]
        try:
            upstream = await websockets.unix_connect(
                self.socket_path,
                f"ws://{host}{target.decode('latin-1')}",
                origin=Origin(origin.decode("latin-1")) if origin else None,
                subprotocols=[Subprotocol(p) for p in scope.get("subprotocols") or []] or None,
                additional_headers=passed,
                max_size=None,
                compression=None,
                open_timeout=10,
                ping_interval=None,
            )
        except websockets.InvalidStatus as exc:  # refused before it opened (Host, Origin): the same here
            log.debug("3D view: the viewer process refused a socket: %s", exc)
            await send({"type": "websocket.close", "code": 1008})
            return
        except Exception as exc:
            log.warning("3D view: cannot reach the viewer process: %s", exc)
            await send({"type": "websocket.close", "code": 1011})
            return
        await send({"type": "websocket.accept", "subprotocol": upstream.subprotocol})

        async def browser_to_viewer() -> None:
            while True:
                message: Message = await receive()
                if message["type"] == "websocket.disconnect":
                    return
                data = message.get("bytes")
                await upstream.send(data if data is not None else message.get("text", ""))

        async def viewer_to_browser() -> None:
            async for data in upstream:
                if isinstance(data, bytes):
                    await send({"type": "websocket.send", "bytes": data})
                else:
                    await send({"type": "websocket.send", "text": data})

        tasks = [asyncio.create_task(browser_to_viewer()), asyncio.create_task(viewer_to_browser())]
        try:
            await asyncio.wait(tasks, return_when=asyncio.FIRST_COMPLETED)
        finally:
            for task in tasks:
                task.cancel()
            code, reason = upstream.close_code, upstream.close_reason
            await upstream.close()
            try:
                closing = code if code and code not in (1005, 1006) else 1000
                await send({"type": "websocket.close", "code": closing, "reason": reason or ""})
            except Exception:  # the browser already closed
                pass


async def _disconnected(receive: Receive) -> None:
    while True:
        message = await receive()
        if message["type"] == "http.disconnect":
            return


async def _unavailable(send: Send) -> None:
    import json

    body = json.dumps(
        {
            "detail": [
                {
                    "code": "viewer-off",
                    "message": "the 3D view's process does not answer",
                    "field": None,
                    "elements": [],
                    "bonds": [],
                    "hint": "try again in a moment; if it persists, restart the server",
                    "severity": "error",
                }
            ]
        }
    ).encode()
    headers = [(b"content-type", b"application/json"), (b"content-length", str(len(body)).encode())]
    await send({"type": "http.response.start", "status": 503, "headers": headers})
    await send({"type": "http.response.body", "body": body})


class ForwardedClient:
    """ASGI middleware of the viewer process: the client address a worker forwarded
    (``X-BondStudio-Client``) becomes the request's, so per-client caps count browsers, not
    workers. Only in the viewer process, whose socket only the workers can reach."""

    def __init__(self, app: ASGIApp):
        self.app = app

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        if scope["type"] in ("http", "websocket"):
            forwarded: Any = None
            for k, v in scope.get("headers", ()):
                if k.lower() == CLIENT_HEADER:
                    forwarded = v.decode("latin-1")[:100]
            if forwarded is not None:
                scope = {**scope, "client": (forwarded, 0)}
        await self.app(scope, receive, send)


__all__ = ["CLIENT_HEADER", "ForwardedClient", "ViewerForward", "viewer_path"]
