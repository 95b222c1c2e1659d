"""Request plumbing shared by the routers: strict JSON bodies and a limit on their size."""

from __future__ import annotations

from typing import Any, Callable

from fastapi import Request, Response
from fastapi.routing import APIRoute
from starlette.exceptions import HTTPException
from starlette.types import ASGIApp, Message, Receive, Scope, Send

from bondstudio.api.errors import loads_strict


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
            413, f"the request body is larger than the limit of {self.max_bytes} bytes "
                 "(BONDSTUDIO_MAX_DOCUMENT_BYTES)",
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

    body = json.dumps({"detail": [{
        "code": "too-large", "field": "body", "elements": [], "bonds": [], "severity": "error",
        "message": f"the request body is larger than the limit of {max_bytes} bytes",
        "hint": "send a smaller model, or raise BONDSTUDIO_MAX_DOCUMENT_BYTES",
    }]}).encode()
    await send({"type": "http.response.start", "status": status,
                "headers": [(b"content-type", b"application/json"), (b"content-length", str(len(body)).encode()),
                            (b"connection", b"close")]})
    await send({"type": "http.response.body", "body": body})
