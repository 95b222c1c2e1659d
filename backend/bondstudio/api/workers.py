"""What the API adds when it runs as several worker processes (``bondstudio serve --workers N``).

``WorkerHeader`` names the process that answered each HTTP request and accepted each WebSocket
(``X-BondStudio-Worker``), so a test or a load bench can see requests spread over the workers
and pin a connection to one. The name is :data:`WORKER_ID`, 64 random bits drawn when the
process starts, not its process id: a pid tells a client how busy the machine is and which
process to aim at. The worker logs its id with its pid once, at start, for whoever runs the
server. Which state lives where with several workers: ``bondstudio.services.workers``.
"""

from __future__ import annotations

import logging
import os
import secrets

from starlette.types import ASGIApp, Message, Receive, Scope, Send

log = logging.getLogger("bondstudio.api")

#: The header naming the worker process that answered.
WORKER_HEADER = b"x-bondstudio-worker"
#: This process's name in :data:`WORKER_HEADER`: random, drawn once per process.
WORKER_ID = secrets.token_hex(8)


class WorkerHeader:
    """ASGI middleware: ``X-BondStudio-Worker: <this process's id>`` on every HTTP answer and
    WebSocket handshake."""

    def __init__(self, app: ASGIApp):
        self.app = app
        self.header = (WORKER_HEADER, WORKER_ID.encode())
        log.info("worker %s is process %d", WORKER_ID, os.getpid())

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        if scope["type"] not in ("http", "websocket"):
            await self.app(scope, receive, send)
            return

        async def send_with_worker(message: Message) -> None:
            if message["type"] in ("http.response.start", "websocket.accept"):
                message = {**message, "headers": [*message.get("headers", ()), self.header]}
            await send(message)

        await self.app(scope, receive, send_with_worker)
