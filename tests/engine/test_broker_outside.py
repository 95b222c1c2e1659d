"""``services.broker.publish_from_outside``: one message from a process that is not a server (the
CLI) reaches the servers' subscribers, through PostgreSQL's NOTIFY and through the relay whose
address ``serve`` writes beside the SQLite file; with nothing to reach it says so (None)."""

from __future__ import annotations

import asyncio
import os

from bondstudio.services.broker import publish_from_outside, relay_for_workers, relay_pointer
from bondstudio.services.broker_postgres import PostgresBroker
from bondstudio.services.broker_relay import RelayBroker, start_relay
from bondstudio.settings import Settings


async def _received_from_outside(broker, publish) -> tuple[dict, str | None]:
    async with broker.subscribe("sessions-ended") as inbox:
        reached = await asyncio.to_thread(publish)
        message = await asyncio.wait_for(inbox.get(), 30)
    return message, reached


def test_through_the_relay_serve_advertises_beside_the_database(tmp_path):
    settings = Settings(data_dir=tmp_path / "data", workers=2)
    (tmp_path / "data").mkdir()
    relay = relay_for_workers(settings)
    assert relay is not None
    pointer = relay_pointer(settings.store_url)
    assert pointer == tmp_path / "data" / "bondstudio.sqlite.broker"
    assert pointer.read_text().strip() == relay.url and (os.stat(pointer).st_mode & 0o777) == 0o600
    broker = RelayBroker(relay.url.removeprefix("unix:"))
    try:
        message = {"sessions": [], "user": "u1", "reason": "the account was disabled"}
        got, reached = asyncio.run(
            _received_from_outside(
                broker, lambda: publish_from_outside(Settings(data_dir=tmp_path / "data"), "sessions-ended", message)
            )
        )
        assert got == message and reached == "the relay"
    finally:
        broker.close()
        relay.stop()
    assert not pointer.exists()  # stopped: removed
    assert publish_from_outside(Settings(data_dir=tmp_path / "data"), "sessions-ended", {}) is None


def test_a_stale_address_or_none_reaches_nothing(tmp_path):
    settings = Settings(data_dir=tmp_path)
    assert publish_from_outside(settings, "sessions-ended", {}) is None  # no file: no server with workers
    pointer = relay_pointer(settings.store_url)
    assert pointer is not None
    pointer.write_text("unix:" + str(tmp_path / "nobody.sock") + "\n")  # its server was killed
    assert publish_from_outside(settings, "sessions-ended", {}) is None


def test_a_relay_does_not_remove_another_servers_address(tmp_path):
    first, second = start_relay(), start_relay()
    pointer = tmp_path / "store.sqlite.broker"
    try:
        first.advertise(pointer)
        second.advertise(pointer)  # a server started later on the same database
    finally:
        first.stop()
    assert pointer.read_text().strip() == second.url
    second.stop()
    assert not pointer.exists()


def test_through_postgresql(postgres_url, tmp_path):
    broker = PostgresBroker(postgres_url)
    settings = Settings(data_dir=tmp_path, database_url=postgres_url)
    try:
        message = {"sessions": ["s1"], "user": None, "reason": "signed out"}
        got, reached = asyncio.run(
            _received_from_outside(broker, lambda: publish_from_outside(settings, "sessions-ended", message))
        )
        assert got == message and reached == "PostgreSQL"
    finally:
        broker.close()
