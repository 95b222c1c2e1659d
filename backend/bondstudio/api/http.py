"""Request plumbing shared by the routers: strict JSON bodies and a limit on their size, the
security headers of every answer, the allowed host names, and which sockets may open."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

from fastapi import Request, Response, WebSocket
from fastapi.routing import APIRoute
from starlette.exceptions import HTTPException
from starlette.types import ASGIApp, Message, Receive, Scope, Send

from bondstudio.api.errors import loads_strict
from bondstudio.services.origins import origin_allowed


class StrictJSONRequest(Request):
    """A request whose JSON body may not hold NaN or Infinity (they cannot be answered in JSON)."""

    async def json(self) -> Any:
        if not hasattr(self, "_json"):
            self._json = loads_strict(await self.body())
        return self._json


class StrictJSONRoute(APIRoute):
    """The route class of every API router: bodies are parsed with :class:`StrictJSONRequest`."""

    def get_route_handler(self) -> Callable[[Request], Any]:
        handler = super().get_route_handler()

        async def strict_handler(request: Request) -> Response:
            return await handler(StrictJSONRequest(request.scope, request.receive))

        return strict_handler


class BodyLimit:
    """ASGI middleware: refuse request bodies larger than ``max_bytes`` with 413.

    Checks ``Content-Length`` up front and counts the bytes of bodies sent without one.
    """

    def __init__(self, app: ASGIApp, max_bytes: int):
        self.app = app
        self.max_bytes = max_bytes

    def _too_large(self) -> HTTPException:
        return HTTPException(
            413,
            f"the request body is larger than the limit of {self.max_bytes} bytes (BONDSTUDIO_MAX_DOCUMENT_BYTES)",
        )

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        if scope["type"] != "http":
            await self.app(scope, receive, send)
            return
        for name, value in scope.get("headers", ()):
            if name == b"content-length":
                try:
                    too_large = int(value) > self.max_bytes
                except ValueError:
                    too_large = False
                if too_large:
                    await _send_error(send, 413, self.max_bytes)
                    return
        seen = 0

        async def counting_receive() -> Message:
            nonlocal seen
            message = await receive()
            if message["type"] == "http.request":
                seen += len(message.get("body", b""))
                if seen > self.max_bytes:
                    raise self._too_large()
            return message

        await self.app(scope, counting_receive, send)


async def _send_error(send: Send, status: int, max_bytes: int) -> None:
    import json

    body = json.dumps(
        {
            "detail": [
                {
                    "code": "too-large",
                    "field": "body",
                    "elements": [],
                    "bonds": [],
                    "severity": "error",
                    "message": f"the request body is larger than the limit of {max_bytes} bytes",
                    "hint": "send a smaller model, or raise BONDSTUDIO_MAX_DOCUMENT_BYTES",
                }
            ]
        }
    ).encode()
    await send(
        {
            "type": "http.response.start",
            "status": status,
            "headers": [
                (b"content-type", b"application/json"),
                (b"content-length", str(len(body)).encode()),
                (b"connection", b"close"),
            ],
        }
    )
    await send({"type": "http.response.body", "body": body})


# -- headers on every answer -------------------------------------------------------------------

#: The policy of the editor and the API. The built editor (``frontend/dist``) loads one module
#: script and one style sheet from ``/assets``, opens its sockets to its own origin and frames
#: the 3D view (``/viser/``) from it. No inline script anywhere: a user's text that slips into
#: HTML cannot run. Inline style *attributes* are allowed (``style-src-attr``): KaTeX writes its
#: layout as ``style=""`` in the HTML it renders (``height``, ``vertical-align`` of each row);
#: with ``style-src 'self'`` alone Chromium blocked 633 of them on the string-tube model and the
#: equations lost their layout; with this policy it reports no violation (editor, plots, 3D
#: view). ``<style>`` elements stay limited to the app's own sheets (``style-src-elem``); a
#: browser without the two CSP3 directives falls back to ``style-src``.
EDITOR_POLICY = "; ".join(
    [
        "default-src 'self'",
        "script-src 'self'",
        "style-src 'self' 'unsafe-inline'",
        "style-src-elem 'self'",
        "style-src-attr 'unsafe-inline'",
        "img-src 'self' data: blob:",
        "font-src 'self' data:",
        "connect-src 'self'",
        "frame-src 'self'",
        "worker-src 'self' blob:",
        "object-src 'none'",
        "base-uri 'none'",
        "form-action 'self'",
        "frame-ancestors 'self'",
    ]
)

#: ``/docs`` (Swagger UI) and ``/redoc`` are FastAPI's pages: an inline script that starts the
#: viewer and its bundle and styles from jsDelivr (Redoc: its fonts from Google, a blob worker).
#: They show only the generated OpenAPI schema, never a user's text, so inline script there
#: cannot carry a user's payload; every other path keeps :data:`EDITOR_POLICY`.
DOCS_POLICY = "; ".join(
    [
        "default-src 'self'",
        "script-src 'self' 'unsafe-inline' https://cdn.jsdelivr.net",
        "style-src 'self' 'unsafe-inline' https://cdn.jsdelivr.net https://fonts.googleapis.com",
        "img-src 'self' data: https://fastapi.tiangolo.com https://cdn.redoc.ly",
        "font-src 'self' data: https://fonts.gstatic.com",
        "connect-src 'self'",
        "worker-src 'self' blob:",
        "object-src 'none'",
        "base-uri 'none'",
        "frame-ancestors 'self'",
    ]
)

DOCS_PATHS = ("/docs", "/docs/oauth2-redirect", "/redoc")

#: Headers set on every answer that does not set them itself (the ``/viser`` proxy sends its own
#: Content-Security-Policy: it is kept).
COMMON_HEADERS: tuple[tuple[bytes, bytes], ...] = (
    (b"x-content-type-options", b"nosniff"),
    (b"x-frame-options", b"SAMEORIGIN"),
    (b"referrer-policy", b"same-origin"),
)


def policy_for(path: str) -> str:
    """The Content-Security-Policy of an answer at ``path``."""
    return DOCS_POLICY if path in DOCS_PATHS else EDITOR_POLICY


class SecurityHeaders:
    """ASGI middleware: Content-Security-Policy, nosniff, a frame policy and a referrer policy on
    every HTTP answer, each only when the route did not set it (a header set costs ~2 µs)."""

    def __init__(self, app: ASGIApp):
        self.app = app

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        if scope["type"] != "http":
            await self.app(scope, receive, send)
            return
        extra = COMMON_HEADERS + ((b"content-security-policy", policy_for(scope.get("path", "")).encode()),)

        async def send_with_headers(message: Message) -> None:
            if message["type"] == "http.response.start":
                headers = list(message.get("headers", ()))
                present = {name.lower() for name, _ in headers}
                headers += [(k, v) for k, v in extra if k not in present]
                message = {**message, "headers": headers}
            await send(message)

        await self.app(scope, receive, send_with_headers)


# -- which host names are answered ---------------------------------------------------------------


class HostGuard:
    """ASGI middleware: refuse a request or socket whose ``Host`` is not an allowed name.

    The guard against DNS rebinding (see ``bondstudio.services.origins``): an HTTP request gets a 400
    in the error shape, a WebSocket is closed before it opens (the handshake answers 403).
    """

    def __init__(self, app: ASGIApp, allowed_hosts: tuple[str, ...]):
        self.app = app
        self.allowed_hosts = allowed_hosts

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        if scope["type"] not in ("http", "websocket"):
            await self.app(scope, receive, send)
            return
        from bondstudio.services.origins import host_allowed

        host = next((v.decode("latin-1") for k, v in scope.get("headers", ()) if k == b"host"), None)
        if host_allowed(host, self.allowed_hosts):
            await self.app(scope, receive, send)
        elif scope["type"] == "websocket":
            await send({"type": "websocket.close", "code": 1008, "reason": "host name not allowed"})
        else:
            await _send_problem(
                send,
                400,
                {
                    "code": "host-not-allowed",
                    "field": "host",
                    "message": f"this server does not answer to the host name {(host or '')[:100]!r}",
                    "hint": "open it by an allowed name, or add this name to BONDSTUDIO_ALLOWED_HOSTS",
                },
            )


async def _send_problem(send: Send, status: int, problem: dict[str, Any]) -> None:
    import json

    body = json.dumps({"detail": [{"elements": [], "bonds": [], "severity": "error", **problem}]}).encode()
    await send(
        {
            "type": "http.response.start",
            "status": status,
            "headers": [(b"content-type", b"application/json"), (b"content-length", str(len(body)).encode())],
        }
    )
    await send({"type": "http.response.body", "body": body})


def same_origin(ws: WebSocket) -> bool:
    """Whether the socket was sent to an allowed host name and, when a browser opened it, from a
    page of that host (scripts send no Origin).

    Browsers let any page open a WebSocket to 127.0.0.1; this keeps other sites' pages out, and
    the allowed names (``BONDSTUDIO_ALLOWED_HOSTS``) keep out a page whose name was rebound to
    this server's address (see ``bondstudio.services.origins``).
    """
    allowed = ws.app.state.services.settings.allowed_hosts
    return origin_allowed(ws.headers.get("origin"), ws.headers.get("host"), allowed)
