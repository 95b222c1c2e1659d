"""What the API adds when it runs as several worker processes (``bondstudio serve --workers N``).

``WorkerHeader`` names the process that answered each HTTP request and accepted each WebSocket
(``X-BondStudio-Worker``, its process id), so a test or a load bench can see requests spread over the workers and pin a
connection to one. Which state lives where with several workers: ``bondstudio.services.workers``.
"""

from __future__ import annotations

import os

from starlette.types import ASGIApp, Message, Receive, Scope, Send

#: The header naming the worker process that answered.
WORKER_HEADER = b"x-bondstudio-worker"


class WorkerHeader:
    """ASGI middleware: ``X-BondStudio-Worker: <pid>`` on every HTTP answer and WebSocket handshake."""

    def __init__(self, app: ASGIApp):
        self.app = app
        self.header = (WORKER_HEADER, str(os.getpid()).encode())

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        if scope["type"] not in ("http", "websocket"):
            await self.app(scope, receive, send)
            return

        async def send_with_worker(message: Message) -> None:
            if message["type"] in ("http.response.start", "websocket.accept"):
                message = {**message, "headers": [*message.get("headers", ()), self.header]}
            await send(message)

        await self.app(scope, receive, send_with_worker)
