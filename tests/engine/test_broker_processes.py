"""The broker across processes (``services/broker_postgres.py``, ``services/broker_relay.py``):
a message published in this process reaches a subscriber in a child process, in order, long
messages too; the drop policy (the oldest lost, never the newest) holds there; and a server that
restarts (PostgreSQL, or the relay) does not end the subscription: messages flow again after."""

from __future__ import annotations

import asyncio
import json
import os
import queue
import subprocess
import sys
import threading
import time

import pytest

from bondstudio.services.broker import Broker, RemoteBroker, broker_at, open_broker
from bondstudio.services.broker_postgres import PostgresBroker
from bondstudio.services.broker_relay import RelayBroker, start_relay
from bondstudio.settings import Settings

#: A subscriber in its own process: ``follow`` prints each message's number until the one
#: marked last; ``hold`` reads nothing until ``n`` messages came in, then prints its inbox.
CHILD = r"""
import asyncio, json, sys
from bondstudio.services.broker import broker_at

url, topic, mode, size, n = sys.argv[1], sys.argv[2], sys.argv[3], int(sys.argv[4]), int(sys.argv[5])

async def main():
    broker = broker_at(url, inbox_size=size)
    async with broker.subscribe(topic) as inbox:
        print("ready", flush=True)
        if mode == "hold":
            while broker.received < n:
                await asyncio.sleep(0.01)
            await asyncio.sleep(0.1)  # the deliveries scheduled on this loop
            got = []
            while not inbox._queue.empty():
                got.append(inbox._queue.get_nowait()["i"])
            print("held", json.dumps(got, separators=(",", ":")), inbox.dropped, flush=True)
        else:
            async for message in inbox:
                print("got", message["i"], len(message.get("pad", "")), flush=True)
                if message.get("last"):
                    break
    broker.close()

asyncio.run(main())
"""

#: Seconds a child may take to answer (a budget, not a measured speed).
BUDGET = 60


class Child:
    """A subscriber process and the lines it printed."""

    def __init__(self, url: str, topic: str, mode: str = "follow", size: int = 1024, n: int = 0):
        self.proc = subprocess.Popen(
            [sys.executable, "-c", CHILD, url, topic, mode, str(size), str(n)],
            stdout=subprocess.PIPE,
            stderr=subprocess.PIPE,
            text=True,
            env={**os.environ, "PYTHONUNBUFFERED": "1"},
        )
        self.lines: queue.Queue[list[str]] = queue.Queue()
        threading.Thread(target=self._read, daemon=True).start()

    def _read(self) -> None:
        assert self.proc.stdout is not None
        for line in self.proc.stdout:
            self.lines.put(line.split(" "))

    def next(self, timeout: float = BUDGET) -> list[str]:
        try:
            return self.lines.get(timeout=timeout)
        except queue.Empty:
            self.proc.kill()
            raise AssertionError(
                f"the child said nothing in {timeout} s: {self.proc.communicate()[1][-3000:]}"
            ) from None

    def wait(self) -> None:
        assert self.proc.wait(timeout=BUDGET) == 0, self.proc.communicate()[1][-3000:]

    def kill(self) -> None:
        if self.proc.poll() is None:
            self.proc.kill()
            self.proc.wait()


@pytest.fixture(params=["relay", "postgres"])
def kind(request):
    return request.param


@pytest.fixture
def broker_url(kind, request):
    """A broker URL of each kind, and (for the restart test) how to restart its server."""
    if kind == "relay":
        relay = start_relay()
        request.node.restart_server = relay.restart
        yield relay.url
        relay.stop()
    else:
        cluster = request.getfixturevalue("pg_cluster")
        request.node.restart_server = cluster.restart
        yield request.getfixturevalue("postgres_url")


def test_messages_reach_another_process_in_order_long_ones_too(broker_url, kind):
    publisher = broker_at(broker_url)
    assert isinstance(publisher, RemoteBroker)
    child = Child(broker_url, "follow:class 1 <b>")  # any text is a topic
    try:
        assert child.next() == ["ready\n"]
        n = 300
        for i in range(n):
            # every 50th is longer than a NOTIFY holds (8000 bytes): it goes by reference
            pad = "é" * 6000 if i % 50 == 7 else ""
            assert publisher.publish("follow:class 1 <b>", {"i": i, "pad": pad, "last": i == n - 1}) == 0
            publisher.publish("follow:class 2", {"i": -1})  # a topic the child does not follow
        got = [child.next() for _ in range(n)]
        child.wait()
    finally:
        child.kill()
        publisher.close()
    assert [int(g[1]) for g in got] == list(range(n))
    assert [int(g[2]) for g in got] == [6000 if i % 50 == 7 else 0 for i in range(n)]
    assert publisher.lost == 0
    if isinstance(publisher, PostgresBroker):
        assert publisher.by_reference == 6


def test_a_subscriber_behind_loses_the_oldest_in_the_other_process_too(broker_url):
    publisher = broker_at(broker_url)
    child = Child(broker_url, "t", mode="hold", size=8, n=100)
    try:
        assert child.next() == ["ready\n"]
        for i in range(100):
            publisher.publish("t", {"i": i})
        word, got, dropped = child.next()
        child.wait()
    finally:
        child.kill()
        publisher.close()
    assert word == "held"
    assert json.loads(got) == list(range(92, 100))  # the newest eight
    assert int(dropped) == 92


def test_subscribers_outlive_a_server_restart(broker_url, request):
    publisher = broker_at(broker_url)
    child = Child(broker_url, "live")
    try:
        assert child.next() == ["ready\n"]
        publisher.publish("live", {"i": 0})
        assert child.next()[1] == "0"
        request.node.restart_server()
        # both ends reconnect on their own; until they have, messages may be lost, never reordered
        deadline = time.monotonic() + BUDGET
        seen = None
        while seen is None:
            assert time.monotonic() < deadline, "no message got through after the restart"
            publisher.publish("live", {"i": 1})
            try:
                seen = child.lines.get(timeout=0.2)
            except queue.Empty:
                pass
        assert seen[1] == "1"
        while not child.lines.empty():  # other copies of 1 that got through
            assert child.next()[1] == "1"
        for i in range(2, 50):
            publisher.publish("live", {"i": i, "last": i == 49})
        got = []
        while not got or got[-1] != 49:
            number = int(child.next()[1])
            if number != 1:
                got.append(number)
        child.wait()
        assert got == list(range(2, 50))
        assert publisher.connected.is_set()
    finally:
        child.kill()
        publisher.close()


def test_this_process_subscribers_get_their_messages_at_once_and_only_once(broker_url):
    async def main():
        broker = broker_at(broker_url)
        try:
            async with broker.subscribe("t") as inbox:
                assert broker.publish("t", {"i": 1}) == 1
                assert (await asyncio.wait_for(inbox.get(), 5)) == {"i": 1}
                await asyncio.sleep(0.3)  # its own copy from the server is not delivered again
                assert inbox._queue.empty()
        finally:
            broker.close()

    asyncio.run(main())


def test_the_settings_choose_the_broker(tmp_path):
    assert type(open_broker(Settings(data_dir=tmp_path))) is Broker
    pg = open_broker(Settings(data_dir=tmp_path, database_url="postgresql://u@127.0.0.1:1/db"))
    assert isinstance(pg, PostgresBroker) and pg.url == "postgresql://u@127.0.0.1:1/db"
    relay = open_broker(Settings(data_dir=tmp_path, broker_url="unix:/tmp/x.sock"))
    assert isinstance(relay, RelayBroker) and relay.path == "/tmp/x.sock"
    assert type(open_broker(Settings(database_url="postgresql://u@h/db", broker_url="local"))) is Broker
    with pytest.raises(ValueError, match="BONDSTUDIO_BROKER='redis://x'"):
        open_broker(Settings(broker_url="redis://x"))
    assert Settings.from_env({"BONDSTUDIO_BROKER": "unix:/run/b.sock"}).broker_url == "unix:/run/b.sock"


def test_serve_starts_a_relay_for_several_workers_on_sqlite_only(tmp_path):
    from bondstudio.services.broker import relay_for_workers

    assert relay_for_workers(Settings(data_dir=tmp_path, workers=1)) is None
    assert relay_for_workers(Settings(data_dir=tmp_path, workers=2, database_url="postgresql://u@h/db")) is None
    assert relay_for_workers(Settings(data_dir=tmp_path, workers=2, broker_url="local")) is None
    relay = relay_for_workers(Settings(data_dir=tmp_path, workers=2))
    assert relay is not None
    try:
        assert relay.url.startswith("unix:") and oct(os.stat(os.path.dirname(relay.relay.path)).st_mode)[-3:] == "700"
        # the workers' settings name it, and their brokers reach each other through it
        env = Settings.from_env({"BONDSTUDIO_BROKER": relay.url, "BONDSTUDIO_WORKERS": "2"})
        assert isinstance(open_broker(env), RelayBroker)
        child = Child(relay.url, "t")
        publisher = open_broker(env)
        try:
            assert child.next() == ["ready\n"]
            publisher.publish("t", {"i": 5, "last": True})
            assert child.next()[:2] == ["got", "5"]
            child.wait()
        finally:
            child.kill()
            publisher.close()
    finally:
        relay.stop()
    assert not os.path.exists(relay.relay.path)


def test_a_closed_broker_still_serves_this_process_and_counts_what_it_did_not_send(tmp_path):
    async def main():
        broker = broker_at(f"unix:{tmp_path}/nobody-listens.sock")  # never connects
        broker.publish("t", {"i": 0})  # waits in the outbox while it tries
        broker.close()
        async with broker.subscribe("t") as inbox:  # the app stopping: no error, no transport
            assert broker.publish("t", {"i": 1}) == 1
            assert (await asyncio.wait_for(inbox.get(), 5)) == {"i": 1}
        assert isinstance(broker, RemoteBroker) and broker.lost >= 1 and not broker.connected.is_set()

    asyncio.run(main())
