"""The in-process broker (``services/broker.py``): order, fan-out, a slow subscriber, threads."""

from __future__ import annotations

import asyncio
import threading

from bondstudio.services.broker import Broker


def test_every_subscriber_gets_every_message_in_order():
    async def main():
        broker = Broker()
        async with broker.subscribe("t") as a, broker.subscribe("t") as b, broker.subscribe("other") as c:
            assert broker.subscribers("t") == 2
            for i in range(5):
                assert broker.publish("t", {"i": i}) == 2
            got_a = [(await a.get())["i"] for _ in range(5)]
            got_b = [(await b.get())["i"] for _ in range(5)]
            assert c._queue.empty()
        assert broker.subscribers("t") == 0
        assert broker.publish("t", {"i": 9}) == 0
        return got_a, got_b

    assert asyncio.run(main()) == ([0, 1, 2, 3, 4], [0, 1, 2, 3, 4])


def test_a_subscriber_that_falls_behind_loses_the_oldest_not_the_newest():
    async def main():
        broker = Broker(inbox_size=4)
        async with broker.subscribe("t") as inbox:
            for i in range(10):
                broker.publish("t", {"i": i})
            return [(await inbox.get())["i"] for _ in range(4)], inbox.dropped

    assert asyncio.run(main()) == ([6, 7, 8, 9], 6)


def test_publishing_from_another_thread_reaches_the_loop():
    async def main():
        broker = Broker()
        async with broker.subscribe("t") as inbox:
            thread = threading.Thread(target=lambda: [broker.publish("t", {"i": i}) for i in range(3)])
            thread.start()
            got = [(await asyncio.wait_for(inbox.get(), 5))["i"] for _ in range(3)]
            thread.join()
            return got

    assert asyncio.run(main()) == [0, 1, 2]
