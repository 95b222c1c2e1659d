"""Messages to whoever listens on a topic: the teacher's live session to the students following
it, a submission to the teacher's dashboard, a study's progress to its WebSocket.

:class:`Broker` is what the rest of the program uses: ``publish(topic, message)`` from any
thread, and ``subscribe(topic)`` in an async block, whose messages come in order. A subscriber
that falls behind loses the oldest of its waiting messages, never the newest (a slider's last
position always arrives), and ``dropped`` counts them. This one is in-process (one server
process); a broker across processes keeps the same interface.

    async with broker.subscribe("follow:" + class_id) as inbox:
        async for message in inbox:
            ...
"""

from __future__ import annotations

import asyncio
import threading
from collections import defaultdict
from collections.abc import AsyncIterator
from contextlib import asynccontextmanager
from typing import Any

#: Messages one subscriber may have waiting before its oldest are dropped.
INBOX_SIZE = 256


class Inbox:
    """One subscriber's messages, in order; iterate with ``async for``."""

    def __init__(self, loop: asyncio.AbstractEventLoop, size: int):
        self._loop = loop
        self._queue: asyncio.Queue[dict[str, Any]] = asyncio.Queue(size)
        self.dropped = 0

    def _put(self, message: dict[str, Any]) -> None:  # on the subscriber's loop
        while self._queue.full():
            self._queue.get_nowait()
            self.dropped += 1
        self._queue.put_nowait(message)

    def deliver(self, message: dict[str, Any]) -> None:
        """Hand ``message`` over from any thread."""
        try:
            running = asyncio.get_running_loop()
        except RuntimeError:
            running = None
        if running is self._loop:
            self._put(message)
        elif not self._loop.is_closed():
            self._loop.call_soon_threadsafe(self._put, message)

    async def get(self) -> dict[str, Any]:
        return await self._queue.get()

    def __aiter__(self) -> AsyncIterator[dict[str, Any]]:
        return self._iterate()

    async def _iterate(self) -> AsyncIterator[dict[str, Any]]:
        while True:
            yield await self._queue.get()


class Broker:
    """Topics and their subscribers, in this process (see the module docstring)."""

    def __init__(self, inbox_size: int = INBOX_SIZE):
        self._inbox_size = inbox_size
        self._lock = threading.Lock()
        self._topics: defaultdict[str, set[Inbox]] = defaultdict(set)

    def publish(self, topic: str, message: dict[str, Any]) -> int:
        """Send ``message`` (JSON data) to every subscriber of ``topic``; how many there were."""
        with self._lock:
            inboxes = list(self._topics.get(topic, ()))
        for inbox in inboxes:
            inbox.deliver(message)
        return len(inboxes)

    def subscribers(self, topic: str) -> int:
        with self._lock:
            return len(self._topics.get(topic, ()))

    @asynccontextmanager
    async def subscribe(self, topic: str) -> AsyncIterator[Inbox]:
        inbox = Inbox(asyncio.get_running_loop(), self._inbox_size)
        with self._lock:
            self._topics[topic].add(inbox)
        try:
            yield inbox
        finally:
            with self._lock:
                subscribers = self._topics.get(topic)
                if subscribers is not None:
                    subscribers.discard(inbox)
                    if not subscribers:
                        del self._topics[topic]

    def close(self) -> None:
        """Nothing to release in one process (a broker across processes closes its connection)."""


__all__ = ["INBOX_SIZE", "Broker", "Inbox"]
