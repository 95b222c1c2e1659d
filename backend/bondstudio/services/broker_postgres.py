"""The broker across processes on PostgreSQL: LISTEN/NOTIFY (see ``services/broker.py``).

Each topic is a channel, ``bondstudio_`` and 32 hex digits of the topic's SHA-256 (a topic may
hold any text; a channel name is an identifier of at most 63 bytes), so a process hears only the
topics someone in it follows. Two connections per process, both psycopg 3 async on the broker's
own event loop: one listens (``notifies()``, woken by a NOTIFY on its own channel when the topics
to listen to change), one sends, the waiting messages of one turn in one transaction (their
NOTIFYs delivered in that order, at the commit). A NOTIFY payload holds at most 8000 bytes: a
longer message is written to the table ``bondstudio_broker_messages`` in the same transaction
and its NOTIFY carries the row's id, which the listeners read (rows older than ten minutes are
deleted). When the server restarts both connections fail; the broker reconnects, listens again
and sends what waited.
"""

from __future__ import annotations

import asyncio
import hashlib
import json
import time
import uuid
from contextlib import aclosing
from typing import Any

import psycopg
from psycopg import sql

from bondstudio.services.broker_base import INBOX_SIZE, OUTBOX_SIZE, RemoteBroker, envelope, log

#: Bytes of a NOTIFY payload PostgreSQL takes (8000) less a margin: longer ones go by reference.
PAYLOAD_LIMIT = 7_900
#: Messages sent in one transaction at most.
BATCH = 200
#: Seconds without traffic after which the listening connection is checked (a server that
#: vanished without closing the socket).
IDLE_CHECK = 10.0
TABLE = "bondstudio_broker_messages"
#: An advisory lock key for creating the table (processes starting at once).
LOCK_KEY = 0x626F6E6462726B  # "bondbrk"

CREATE = f"""
CREATE TABLE IF NOT EXISTS {TABLE} (
    id BIGSERIAL PRIMARY KEY,
    body TEXT NOT NULL,
    created TIMESTAMPTZ NOT NULL DEFAULT now()
)
"""


def channel_of(topic: str) -> str:
    """The NOTIFY channel of a topic (an identifier whatever the topic's text)."""
    return "bondstudio_" + hashlib.sha256(topic.encode()).hexdigest()[:32]


class PostgresBroker(RemoteBroker):
    """A broker across every process connected to one PostgreSQL database."""

    def __init__(self, url: str, inbox_size: int = INBOX_SIZE, outbox_size: int = OUTBOX_SIZE):
        super().__init__(inbox_size, outbox_size)
        self.url = url
        #: Messages sent by reference (longer than a NOTIFY holds).
        self.by_reference = 0
        self._wake_channel = "bondstudio_wake_" + self.origin[:32]

    async def _connect(self) -> psycopg.AsyncConnection[Any]:
        return await psycopg.AsyncConnection.connect(self.url, autocommit=True, connect_timeout=5)

    async def _session(self, stop: asyncio.Event, wakeup: asyncio.Event) -> None:
        listen = await self._connect()
        try:
            send = await self._connect()
            try:
                async with send.transaction():
                    await send.execute("SELECT pg_advisory_xact_lock(%s)", (LOCK_KEY,))
                    await send.execute(CREATE)
                    await send.execute(f"DELETE FROM {TABLE} WHERE created < now() - interval '10 minutes'")
                await listen.execute(sql.SQL("LISTEN {}").format(sql.Identifier(self._wake_channel)))
                await self._run(listen, send, stop, wakeup)
            finally:
                await send.close()
        finally:
            await listen.close()

    async def _run(
        self,
        listen: psycopg.AsyncConnection[Any],
        send: psycopg.AsyncConnection[Any],
        stop: asyncio.Event,
        wakeup: asyncio.Event,
    ) -> None:
        listened: set[str] = set()
        wakeup.set()  # listen to the topics of now, send what waited while away
        self._sync_wanted = True
        tasks = [
            asyncio.create_task(self._listen_loop(listen, send, listened)),
            asyncio.create_task(self._send_loop(send, stop, wakeup)),
        ]
        try:
            done, _ = await asyncio.wait(tasks, return_when=asyncio.FIRST_COMPLETED)
            for task in done:
                task.result()  # a failed connection: raise, and the broker reconnects
        finally:
            for task in tasks:
                task.cancel()
            await asyncio.gather(*tasks, return_exceptions=True)

    async def _sync(self, listen: psycopg.AsyncConnection[Any], listened: set[str]) -> None:
        generation = self._sync_generation()
        wanted = {channel_of(t) for t in self.wanted()}
        for channel in sorted(wanted - listened):
            await listen.execute(sql.SQL("LISTEN {}").format(sql.Identifier(channel)))
        for channel in sorted(listened - wanted):
            await listen.execute(sql.SQL("UNLISTEN {}").format(sql.Identifier(channel)))
        listened.clear()
        listened.update(wanted)
        self._mark_connected()
        self._listened(generation)

    async def _listen_loop(
        self, listen: psycopg.AsyncConnection[Any], send: psycopg.AsyncConnection[Any], listened: set[str]
    ) -> None:
        last = time.monotonic()
        while True:
            await self._sync(listen, listened)
            woken = False
            async with aclosing(listen.notifies(timeout=1.0)) as notes:
                async for note in notes:
                    last = time.monotonic()
                    if note.channel == self._wake_channel:
                        woken = True
                        break
                    await self._note(note.payload, send)
            if not woken and time.monotonic() - last > IDLE_CHECK:
                await listen.execute("SELECT 1")  # raises if the server is gone
                last = time.monotonic()

    async def _note(self, payload: str, send: psycopg.AsyncConnection[Any]) -> None:
        if payload.startswith('{"r":'):  # by reference: {"r": id, "o": origin}
            try:
                ref = json.loads(payload)
                if ref["o"] == self.origin:
                    return
                row = await (await send.execute(f"SELECT body FROM {TABLE} WHERE id = %s", (int(ref["r"]),))).fetchone()
            except (ValueError, KeyError, TypeError):
                log.warning("broker: a reference that is not one of ours was ignored")
                return
            if row is None:  # deleted (older than ten minutes): nothing to deliver
                self.lost += 1
                return
            payload = row[0]
        self._received(payload)

    async def _send_loop(self, send: psycopg.AsyncConnection[Any], stop: asyncio.Event, wakeup: asyncio.Event) -> None:
        while not stop.is_set():
            await wakeup.wait()
            wakeup.clear()
            if stop.is_set():
                return
            if self._take_sync():  # the listener applies it when woken
                await send.execute("SELECT pg_notify(%s, '')", (self._wake_channel,))
            while self._outbox:
                batch = self._take_outbox(BATCH)
                try:
                    await self._send(send, batch)
                except BaseException:
                    self.lost += len(batch)
                    raise

    async def _send(self, send: psycopg.AsyncConnection[Any], batch: list[tuple[str, str]]) -> None:
        notes: list[tuple[str, str]] = []
        async with send.transaction():
            for topic, payload in batch:
                if len(payload) > PAYLOAD_LIMIT // 4 and len(payload.encode()) > PAYLOAD_LIMIT:
                    cur = await send.execute(f"INSERT INTO {TABLE} (body) VALUES (%s) RETURNING id", (payload,))
                    row = await cur.fetchone()
                    assert row is not None
                    payload = json.dumps({"r": row[0], "o": self.origin})
                    self.by_reference += 1
                notes.append((channel_of(topic), payload))
            async with send.cursor() as cur:
                await cur.executemany("SELECT pg_notify(%s, %s)", notes)


def notify_once(url: str, topic: str, message: dict[str, Any], timeout: float = 5.0) -> None:
    """Publish one message to every process listening on ``url``'s database, from a process
    that is not one of them (the CLI): one connection, one NOTIFY, closed. Raises when the
    server does not answer (ConnectionError); a message longer than a NOTIFY holds is refused (ValueError)."""
    payload = envelope(topic, message, uuid.uuid4().hex, 1)
    if len(payload.encode()) > PAYLOAD_LIMIT:
        raise ValueError(f"a message of {len(payload.encode())} bytes is longer than one NOTIFY")
    try:
        with psycopg.connect(url, autocommit=True, connect_timeout=max(1, round(timeout))) as conn:
            conn.execute("SELECT pg_notify(%s, %s)", (channel_of(topic), payload))
    except psycopg.Error as exc:
        raise ConnectionError(f"PostgreSQL: {exc}") from exc


__all__ = ["PAYLOAD_LIMIT", "PostgresBroker", "channel_of", "notify_once"]
