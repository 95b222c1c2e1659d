"""Messages to whoever listens on a topic: the teacher's live session to the students following
it, a submission to the teacher's dashboard, a study's progress to its WebSocket.

:class:`Broker` is what the rest of the program uses: ``publish(topic, message)`` from any
thread, and ``subscribe(topic)`` in an async block, whose messages come in order. A subscriber
that falls behind loses the oldest of its waiting messages, never the newest (a slider's last
position always arrives), and ``dropped`` counts them. ``Broker`` itself is in-process (one
server process). Across processes (``bondstudio serve --workers N``, or several machines on one
database) the same interface is a :class:`RemoteBroker`: this process's subscribers get a
message at once, as here, and the message goes to the other processes through

- PostgreSQL's LISTEN/NOTIFY (``services/broker_postgres.py``), when the store is PostgreSQL:
  nothing more to run;
- a relay on a Unix socket (``services/broker_relay.py``), which ``bondstudio serve`` starts
  before its workers when the store is SQLite.

:func:`open_broker` picks one from the settings (``BONDSTUDIO_BROKER``). Each publisher's
messages reach every process's subscribers in the order it published them; a remote broker
whose server goes away keeps its subscribers and reconnects (messages published meanwhile wait,
the oldest dropped past ``OUTBOX_SIZE``; ``lost`` counts them).

A process that is not a server (``bondstudio users revoke``) reaches the servers' broker with
:func:`publish_from_outside`: PostgreSQL's when the store is PostgreSQL, else the relay of a
running ``serve --workers N``, whose address ``serve`` writes beside the SQLite file
(:func:`relay_pointer`). A single ``serve`` on SQLite has no broker across processes: then
nothing is reachable, and the servers notice what changed in the database at their next check.

    async with broker.subscribe("follow:" + class_id) as inbox:
        async for message in inbox:
            ...
"""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING, Any

from bondstudio.services.broker_base import INBOX_SIZE, OUTBOX_SIZE, Broker, Inbox, RemoteBroker, log

if TYPE_CHECKING:
    from bondstudio.services.broker_relay import RunningRelay
    from bondstudio.settings import Settings


def open_broker(settings: Settings) -> Broker:
    """The broker the settings name (``BONDSTUDIO_BROKER``): ``local`` (this process only), a
    PostgreSQL URL (LISTEN/NOTIFY) or ``unix:/path/to/socket`` (a relay, see
    ``broker_relay.py``). Unset: PostgreSQL's when the store is PostgreSQL (any number of
    processes may share it), else this process's."""
    url = settings.broker_url or ""
    if not url:
        store = settings.store_url
        if store.startswith(("postgresql://", "postgres://")):
            url = store
        else:
            if getattr(settings, "workers", 1) > 1:
                log.warning(
                    "several workers on a SQLite store without BONDSTUDIO_BROKER: live messages stay in "
                    "each process (bondstudio serve starts a relay and sets it)"
                )
            url = "local"
    return broker_at(url)


def relay_for_workers(settings: Settings) -> RunningRelay | None:
    """For ``bondstudio serve --workers N``: a relay started in this (the supervising) process
    when its workers need one (several of them, a SQLite store, ``BONDSTUDIO_BROKER`` unset);
    ``serve`` gives the workers its ``url``. None when they do not."""
    if settings.broker_url or getattr(settings, "workers", 1) < 2:
        return None
    if settings.store_url.startswith(("postgresql://", "postgres://")):
        return None  # the workers use the store's LISTEN/NOTIFY
    from bondstudio.services.broker_relay import start_relay

    relay = start_relay()
    pointer = relay_pointer(settings.store_url)
    if pointer is not None:
        try:
            relay.advertise(pointer)
        except OSError as exc:  # a read-only folder: the CLI's messages wait for the next check
            log.warning("could not write the relay's address to %s (%s)", pointer, exc)
    return relay


def relay_pointer(store_url: str) -> Path | None:
    """Where ``serve`` writes its relay's address for other processes of its user: beside the
    SQLite file (``<file>.broker``); None for another store."""
    if not store_url.startswith("sqlite:///"):
        return None
    from bondstudio.store.sqlite import path_from_url

    path = path_from_url(store_url)
    return path.with_name(path.name + ".broker")


def publish_from_outside(settings: Settings, topic: str, message: dict[str, Any], timeout: float = 3.0) -> str | None:
    """Publish one message to the running servers' broker from a process that is not one of
    them (the CLI): ``BONDSTUDIO_BROKER`` when set, else PostgreSQL's when the store is
    PostgreSQL, else the relay :func:`relay_pointer` names. Which one it reached (for a
    message), or None when none answered within ``timeout`` seconds."""
    url = settings.broker_url or ""
    if not url and settings.store_url.startswith(("postgresql://", "postgres://")):
        url = settings.store_url
    if not url:
        pointer = relay_pointer(settings.store_url)
        try:
            url = pointer.read_text().strip() if pointer is not None else ""
        except OSError:  # no server with several workers runs on this database
            return None
    try:
        if url.startswith(("postgresql://", "postgres://")):
            from bondstudio.services.broker_postgres import notify_once

            notify_once(url, topic, message, timeout)
            return "PostgreSQL"
        if url.startswith("unix:"):
            from bondstudio.services.broker_relay import publish_once

            publish_once(url.removeprefix("unix:"), topic, message, timeout)
            return "the relay"
    except (OSError, ValueError) as exc:  # a relay gone (its server killed), a database away
        log.info("could not publish %s from outside the servers: %s", topic, exc)
        return None
    return None


def broker_at(url: str, inbox_size: int = INBOX_SIZE) -> Broker:
    """The broker of a ``BONDSTUDIO_BROKER`` value (see :func:`open_broker`)."""
    if url == "local":
        return Broker(inbox_size)
    if url.startswith(("postgresql://", "postgres://")):
        from bondstudio.services.broker_postgres import PostgresBroker

        return PostgresBroker(url, inbox_size)
    if url.startswith("unix:"):
        from bondstudio.services.broker_relay import RelayBroker

        return RelayBroker(url.removeprefix("unix:"), inbox_size)
    raise ValueError(f"BONDSTUDIO_BROKER={url!r}: write local, postgresql://... or unix:/path/to/socket")


__all__ = [
    "INBOX_SIZE",
    "OUTBOX_SIZE",
    "Broker",
    "Inbox",
    "RemoteBroker",
    "broker_at",
    "open_broker",
    "publish_from_outside",
    "relay_for_workers",
    "relay_pointer",
]
