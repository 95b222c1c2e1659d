"""The brokers' classes (what ``services/broker.py`` gives the rest of the program): the
in-process :class:`Broker` and its :class:`Inbox`, and :class:`RemoteBroker`, the base of the
brokers across processes (``broker_postgres.py``, ``broker_relay.py``). Read
``services/broker.py`` first."""

from __future__ import annotations

import asyncio
import concurrent.futures
import itertools
import json
import logging
import threading
import uuid
from collections import defaultdict, deque
from collections.abc import AsyncIterator
from contextlib import asynccontextmanager
from typing import Any

log = logging.getLogger("bondstudio.services.broker")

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


def envelope(topic: str, message: dict[str, Any], origin: str, seq: int) -> str:
    """A message as it travels between processes (see :class:`RemoteBroker`)."""
    return json.dumps({"t": topic, "o": origin, "s": seq, "m": message}, separators=(",", ":"))


#: Messages a remote broker keeps while its server is away; past it the oldest are dropped.
OUTBOX_SIZE = 10_000
#: Seconds ``subscribe`` waits for the server to confirm it listens (then it goes on, listening
#: as soon as the server is back).
SUBSCRIBE_WAIT = 5.0


class RemoteBroker(Broker):
    """A broker across processes: :class:`Broker`'s interface and local delivery, plus a
    transport (a thread with its own event loop, started on first use) that sends each message
    to the other processes and delivers theirs here.

    A message travels as ``{"t": topic, "o": origin, "s": seq, "m": message}`` (JSON); a process
    skips its own (``origin``), which it delivered at once. Subclasses write :meth:`_session`:
    connect, listen to :meth:`wanted` topics, send the outbox, deliver what comes in with
    :meth:`_received`, until the connection fails (an exception: the loop reconnects with a
    back-off) or the broker closes.
    """

    def __init__(self, inbox_size: int = INBOX_SIZE, outbox_size: int = OUTBOX_SIZE):
        super().__init__(inbox_size)
        self.origin = uuid.uuid4().hex
        self._seq = itertools.count(1)
        self._outbox_size = outbox_size
        #: Messages not sent: the outbox overflowed while the server was away, or it failed mid-send.
        self.lost = 0
        #: Messages received from other processes.
        self.received = 0
        #: Set while connected to the server (tests and health checks).
        self.connected = threading.Event()
        self._closed = False
        self._ever_connected = False
        self._start_lock = threading.Lock()
        self._thread: threading.Thread | None = None
        self._loop: asyncio.AbstractEventLoop | None = None
        # on the transport's loop only:
        self._outbox: deque[tuple[str, str]] = deque()
        self._wakeup: asyncio.Event | None = None
        self._stop: asyncio.Event | None = None
        self._sync_wanted = False
        # subscribe() waits for the transport to listen: (generation, future), under self._lock
        self._generation = 0
        self._waiters: list[tuple[int, concurrent.futures.Future[None]]] = []

    # -- the interface -------------------------------------------------------------------------

    def publish(self, topic: str, message: dict[str, Any]) -> int:
        """Send ``message`` to ``topic``'s subscribers here (at once) and in the other processes;
        how many there were in this process (the others' are not counted)."""
        payload = envelope(topic, message, self.origin, next(self._seq))
        count = super().publish(topic, message)
        loop = self._start()
        try:
            if loop is None:  # closed (the app stopping): this process's subscribers had it
                raise RuntimeError("closed")
            loop.call_soon_threadsafe(self._enqueue, topic, payload)
        except RuntimeError:  # closed meanwhile
            self.lost += 1
        return count

    @asynccontextmanager
    async def subscribe(self, topic: str) -> AsyncIterator[Inbox]:
        self._start()
        try:
            async with super().subscribe(topic) as inbox:
                await self._listening()  # the server listens before the first message is awaited
                yield inbox
        finally:
            self._request_sync()  # no one left on the topic here: stop listening to it

    def close(self) -> None:
        """Stop the transport (its connections closed); publishing afterwards counts as lost."""
        with self._start_lock:
            self._closed = True
            loop, thread = self._loop, self._thread
        if loop is not None and thread is not None:
            try:
                loop.call_soon_threadsafe(self._set_stop)
            except RuntimeError:
                pass
            thread.join(timeout=5)

    # -- for the transports ----------------------------------------------------------------------

    def wanted(self) -> set[str]:
        """The topics someone in this process subscribes to (to listen to on the server)."""
        with self._lock:
            return set(self._topics)

    def _received(self, payload: str) -> None:
        """A message from the server: delivered here unless this process sent it."""
        try:
            envelope = json.loads(payload)
            topic, origin, message = envelope["t"], envelope["o"], envelope["m"]
        except (ValueError, KeyError, TypeError):
            log.warning("broker: a message that is not one of ours was ignored (%d characters)", len(payload))
            return
        if origin == self.origin or not isinstance(topic, str):
            return
        Broker.publish(self, topic, message)
        self.received += 1

    def _sync_generation(self) -> int:
        """Call before reading :meth:`wanted` to listen to; pass it to :meth:`_listened` after."""
        with self._lock:
            return self._generation

    def _listened(self, generation: int) -> None:
        """The server listens to what :meth:`wanted` gave at ``generation``: wake the subscribers."""
        with self._lock:
            ready = [f for g, f in self._waiters if g <= generation]
            self._waiters = [(g, f) for g, f in self._waiters if g > generation]
        for future in ready:
            _resolve(future)

    def _take_sync(self) -> bool:
        """Whether a change of the listened topics is waiting (and take it)."""
        wanted, self._sync_wanted = self._sync_wanted, False
        return wanted

    def _take_outbox(self, limit: int) -> list[tuple[str, str]]:
        return [self._outbox.popleft() for _ in range(min(limit, len(self._outbox)))]

    async def _session(self, stop: asyncio.Event, wakeup: asyncio.Event) -> None:
        raise NotImplementedError

    # -- the transport's thread ------------------------------------------------------------------

    def _start(self) -> asyncio.AbstractEventLoop | None:
        """The transport's loop, started on first use; None once closed."""
        loop = self._loop
        if loop is not None:
            return loop
        with self._start_lock:
            if self._loop is not None:
                return self._loop
            if self._closed:
                return None
            loop = asyncio.new_event_loop()
            ready = threading.Event()

            def main() -> None:
                asyncio.set_event_loop(loop)
                self._wakeup, self._stop = asyncio.Event(), asyncio.Event()
                ready.set()
                try:
                    loop.run_until_complete(self._supervise())
                finally:
                    loop.close()

            thread = threading.Thread(target=main, name=f"{type(self).__name__}", daemon=True)
            thread.start()
            ready.wait()
            self._thread, self._loop = thread, loop
            return loop

    def _set_stop(self) -> None:
        assert self._stop is not None and self._wakeup is not None
        self._stop.set()
        self._wakeup.set()

    def _enqueue(self, topic: str, payload: str) -> None:  # on the transport's loop
        while len(self._outbox) >= self._outbox_size:
            self._outbox.popleft()
            self.lost += 1
        self._outbox.append((topic, payload))
        assert self._wakeup is not None
        self._wakeup.set()

    def _request_sync(self) -> concurrent.futures.Future[None]:
        future: concurrent.futures.Future[None] = concurrent.futures.Future()
        with self._lock:
            self._generation += 1
            self._waiters.append((self._generation, future))
        loop = self._loop
        if loop is None or self._closed:
            future.set_result(None)
            return future

        def wake() -> None:
            assert self._wakeup is not None
            self._sync_wanted = True
            self._wakeup.set()

        try:
            loop.call_soon_threadsafe(wake)
        except RuntimeError:
            future.set_result(None)
        return future

    def _mark_connected(self) -> None:
        """Subclasses: connected (and listening to :meth:`wanted`)."""
        self._ever_connected = True
        self.connected.set()

    async def _listening(self) -> None:
        future = self._request_sync()
        # the first connection is being made: wait for it; the server away: do not hold this up long
        wait = SUBSCRIBE_WAIT if self.connected.is_set() or not self._ever_connected else 0.5
        try:
            await asyncio.wait_for(asyncio.wrap_future(future), wait)
        except TimeoutError:
            log.warning("broker: the server did not confirm a subscription; listening when it is back")

    async def _supervise(self) -> None:
        assert self._stop is not None and self._wakeup is not None
        stop, delay, failing = self._stop, 0.05, False
        while not stop.is_set():
            try:
                await self._session(stop, self._wakeup)
            except Exception as exc:  # the server went away or refused: reconnect after a pause
                if self.connected.is_set() or not failing:
                    log.warning("broker: connection lost (%s: %s); reconnecting", type(exc).__name__, exc)
                if self.connected.is_set():
                    delay = 0.05
                failing = True
            self.connected.clear()
            if stop.is_set():
                break
            try:
                await asyncio.wait_for(stop.wait(), delay)
            except TimeoutError:
                pass
            delay = min(delay * 2, 2.0)
        with self._lock:  # nobody waits on a closed broker
            waiters, self._waiters = self._waiters, []
        for _, future in waiters:
            _resolve(future)


def _resolve(future: concurrent.futures.Future[None]) -> None:
    try:
        future.set_result(None)
    except concurrent.futures.InvalidStateError:  # its subscriber stopped waiting
        pass


__all__ = ["INBOX_SIZE", "OUTBOX_SIZE", "Broker", "Inbox", "RemoteBroker", "envelope", "log"]
