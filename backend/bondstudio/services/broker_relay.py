"""The broker across processes without PostgreSQL: a relay on a Unix socket (see
``services/broker.py``).

``bondstudio serve --workers N`` on a SQLite store starts :func:`start_relay` in its own
process before the workers and hands them ``BONDSTUDIO_BROKER=unix:<socket>``; each worker's
:class:`RelayBroker` connects to it. Chosen over a table the workers poll: a poll costs its
interval in latency and a write to the one SQLite file (whose single writer the saves need) per
message, where the relay pushes each message at once and touches no disk. The socket lives in
a folder only this user can enter (``mkdtemp``, mode 0700), so no other account can listen or
publish.

Frames are lines of JSON (JSON escapes newlines): a client sends ``["s", topic, n]`` (subscribe;
the relay answers ``["ok", n]`` once it has), ``["k", "", n]`` (answered ``["ok", n]`` too: the
relay has read every frame before it), ``["u", topic]`` (unsubscribe) and
``["p", topic, payload]`` (publish); the relay sends ``["m", payload]`` to every other client
subscribed to the topic, in the order it read them. A client whose socket is full (more than
``CLIENT_BUFFER`` bytes not yet read) loses the message, as a slow inbox loses its oldest.
"""

from __future__ import annotations

import asyncio
import contextlib
import json
import os
import shutil
import socket
import tempfile
import threading
import uuid
from collections import defaultdict
from pathlib import Path
from typing import Any

from bondstudio.services.broker_base import INBOX_SIZE, OUTBOX_SIZE, RemoteBroker, envelope, log

#: Longest frame (a message with a whole model document in it fits).
FRAME_LIMIT = 64 * 1024 * 1024
#: Bytes waiting for one client past which the relay drops its messages.
CLIENT_BUFFER = 8 * 1024 * 1024


def _frame(*items: Any) -> bytes:
    return (json.dumps(items, separators=(",", ":")) + "\n").encode()


class Relay:
    """The relay's server: topics and the clients subscribed to them (one event loop)."""

    def __init__(self, path: str | Path):
        self.path = str(path)
        self.dropped = 0
        self._topics: defaultdict[str, set[asyncio.StreamWriter]] = defaultdict(set)
        self._server: asyncio.Server | None = None

    async def start(self) -> None:
        self._server = await asyncio.start_unix_server(self._client, path=self.path, limit=FRAME_LIMIT)
        os.chmod(self.path, 0o600)

    async def stop(self) -> None:
        if self._server is not None:
            self._server.close()
            for writers in list(self._topics.values()):
                for writer in list(writers):
                    writer.close()
            await self._server.wait_closed()

    async def _client(self, reader: asyncio.StreamReader, writer: asyncio.StreamWriter) -> None:
        mine: set[str] = set()
        try:
            while line := await reader.readline():
                try:
                    frame = json.loads(line)
                    kind, topic = frame[0], frame[1]
                    if not isinstance(topic, str):
                        raise TypeError(topic)
                except (ValueError, IndexError, TypeError, KeyError):
                    log.warning("relay: a frame that is not one of ours closed its connection")
                    return
                if kind == "p":
                    out = _frame("m", frame[2])
                    for other in self._topics.get(topic, ()):
                        if other is writer:
                            continue
                        transport = other.transport
                        if transport.is_closing() or transport.get_write_buffer_size() > CLIENT_BUFFER:
                            self.dropped += 1
                            continue
                        other.write(out)
                elif kind == "s":
                    self._topics[topic].add(writer)
                    mine.add(topic)
                    writer.write(_frame("ok", frame[2]))
                elif kind == "k":
                    writer.write(_frame("ok", frame[2]))
                elif kind == "u":
                    self._leave(topic, writer)
                    mine.discard(topic)
        except (ConnectionError, asyncio.IncompleteReadError, ValueError):  # ValueError: a line past the limit
            pass
        finally:
            for topic in mine:
                self._leave(topic, writer)
            writer.close()

    def _leave(self, topic: str, writer: asyncio.StreamWriter) -> None:
        writers = self._topics.get(topic)
        if writers is not None:
            writers.discard(writer)
            if not writers:
                del self._topics[topic]


class RunningRelay:
    """A relay running in a thread of this process; ``url`` is what the workers are given."""

    def __init__(self, folder: Path, relay: Relay, loop: asyncio.AbstractEventLoop, thread: threading.Thread):
        self.folder, self.relay, self._loop, self._thread = folder, relay, loop, thread
        #: The file :meth:`advertise` wrote (removed by :meth:`stop`).
        self.pointer: Path | None = None

    def advertise(self, pointer: Path) -> None:
        """Write :attr:`url` to ``pointer`` (mode 0600), so that a process of the same user that
        is not a worker (the CLI) can publish through this relay (:func:`publish_once`)."""
        tmp = pointer.with_name(pointer.name + f".{os.getpid()}.tmp")
        fd = os.open(tmp, os.O_WRONLY | os.O_CREAT | os.O_TRUNC, 0o600)
        with os.fdopen(fd, "w") as f:
            f.write(self.url + "\n")
        os.replace(tmp, pointer)
        self.pointer = pointer

    @property
    def url(self) -> str:
        return "unix:" + self.relay.path

    def restart(self) -> None:
        """Stop the relay's server and start it again on the same socket (its clients reconnect)."""
        asyncio.run_coroutine_threadsafe(self.relay.stop(), self._loop).result(timeout=5)
        Path(self.relay.path).unlink(missing_ok=True)
        asyncio.run_coroutine_threadsafe(self.relay.start(), self._loop).result(timeout=5)

    def stop(self) -> None:
        if self.pointer is not None:  # (unless another server has written its own since)
            with contextlib.suppress(OSError):
                if self.pointer.read_text().strip() == self.url:
                    self.pointer.unlink()
        if self._thread.is_alive():
            asyncio.run_coroutine_threadsafe(self.relay.stop(), self._loop).result(timeout=5)
            self._loop.call_soon_threadsafe(self._loop.stop)
            self._thread.join(timeout=5)
        shutil.rmtree(self.folder, ignore_errors=True)


def start_relay(path: str | Path | None = None) -> RunningRelay:
    """Start a relay in a daemon thread, on ``path`` or a socket in a new private folder."""
    folder = Path(tempfile.mkdtemp(prefix="bondstudio-broker-"))  # mode 0700
    relay = Relay(path or folder / "broker.sock")
    loop = asyncio.new_event_loop()
    ready = threading.Event()
    failure: list[BaseException] = []

    def main() -> None:
        asyncio.set_event_loop(loop)
        try:
            loop.run_until_complete(relay.start())
        except BaseException as exc:
            failure.append(exc)
            ready.set()
            return
        ready.set()
        loop.run_forever()
        loop.close()

    thread = threading.Thread(target=main, name="bondstudio-relay", daemon=True)
    thread.start()
    ready.wait()
    if failure:
        shutil.rmtree(folder, ignore_errors=True)
        raise failure[0]
    return RunningRelay(folder, relay, loop, thread)


class RelayBroker(RemoteBroker):
    """A broker across the processes connected to one relay (:func:`start_relay`)."""

    def __init__(self, path: str, inbox_size: int = INBOX_SIZE, outbox_size: int = OUTBOX_SIZE):
        super().__init__(inbox_size, outbox_size)
        self.path = path

    async def _session(self, stop: asyncio.Event, wakeup: asyncio.Event) -> None:
        reader, writer = await asyncio.open_unix_connection(self.path, limit=FRAME_LIMIT)
        listened: set[str] = set()
        pending: dict[int, int] = {}  # subscribe frame number -> the generation it completes
        self._sync_wanted = True
        wakeup.set()
        tasks = [
            asyncio.create_task(self._read_loop(reader, pending)),
            asyncio.create_task(self._write_loop(writer, listened, pending, stop, wakeup)),
        ]
        try:
            done, _ = await asyncio.wait(tasks, return_when=asyncio.FIRST_COMPLETED)
            for task in done:
                task.result()
            if not stop.is_set():
                raise ConnectionError("the relay closed the connection")
        finally:
            for task in tasks:
                task.cancel()
            await asyncio.gather(*tasks, return_exceptions=True)
            writer.close()

    async def _read_loop(self, reader: asyncio.StreamReader, pending: dict[int, int]) -> None:
        while line := await reader.readline():
            frame = json.loads(line)
            if frame[0] == "m":
                self._received(frame[1])
            elif frame[0] == "ok":
                generation = pending.pop(frame[1], None)
                if generation is not None:
                    self._listened(generation)

    async def _write_loop(
        self,
        writer: asyncio.StreamWriter,
        listened: set[str],
        pending: dict[int, int],
        stop: asyncio.Event,
        wakeup: asyncio.Event,
    ) -> None:
        number = 0
        while not stop.is_set():
            await wakeup.wait()
            wakeup.clear()
            if stop.is_set():
                return
            if self._take_sync():
                generation = self._sync_generation()
                wanted = self.wanted()
                for topic in sorted(listened - wanted):
                    writer.write(_frame("u", topic))
                for topic in sorted(wanted - listened):
                    number += 1
                    writer.write(_frame("s", topic, number))
                listened.clear()
                listened.update(wanted)
                number += 1  # answered once the relay has read all the above
                writer.write(_frame("k", "", number))
                pending[number] = generation
                self._mark_connected()
            while self._outbox:
                for topic, payload in self._take_outbox(500):
                    writer.write(_frame("p", topic, payload))
                await writer.drain()
            await writer.drain()


def publish_once(path: str, topic: str, message: dict[str, Any], timeout: float = 5.0) -> None:
    """Publish one message through the relay on ``path`` from a process that is not one of its
    clients (the CLI): connect, send it, wait until the relay has passed it on (its answer to a
    ``k`` frame), close. Raises OSError when no relay answers within ``timeout`` seconds."""
    payload = envelope(topic, message, uuid.uuid4().hex, 1)
    with socket.socket(socket.AF_UNIX, socket.SOCK_STREAM) as s:
        s.settimeout(timeout)
        s.connect(path)
        s.sendall(_frame("p", topic, payload) + _frame("k", "", 1))
        answer = b""
        while b"\n" not in answer:
            chunk = s.recv(4096)
            if not chunk:
                raise ConnectionError("the relay closed the connection")
            answer += chunk
    if json.loads(answer.split(b"\n", 1)[0]) != ["ok", 1]:
        raise ConnectionError("the relay did not confirm the message")


__all__ = ["Relay", "RelayBroker", "RunningRelay", "publish_once", "start_relay"]
