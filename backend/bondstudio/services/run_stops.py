"""Stopping a run in flight on another worker (``POST /api/runs/{run}/stop`` with several workers).

A run's stop is registered in the process that runs it (``services/stopping.py``), and the stop
request may land on any worker. With several workers each one listens on the broker's topic
:data:`TOPIC` (:func:`serve_stops`, for the app's lifespan); a worker that does not hold the
run publishes ``{"run", "reply"}`` there and waits up to :data:`REPLY_SECONDS` for the worker
that stopped it to answer on ``reply`` (:func:`stop_anywhere`). No answer: no worker has that
run in flight, the same 404 as with one worker (it comes after that wait).
"""

from __future__ import annotations

import asyncio
import logging
import uuid

from bondstudio.services.broker import Broker
from bondstudio.services.stopping import RunRegistry, valid_run_id

log = logging.getLogger("bondstudio.services.run_stops")

#: The broker topic every worker listens on for stops of runs it may hold.
TOPIC = "runs:stop"
#: Seconds a worker waits for the run's worker to say it stopped it.
REPLY_SECONDS = 1.0


async def serve_stops(registry: RunRegistry, broker: Broker) -> None:
    """Stop this process's runs that other workers were asked to stop (until cancelled)."""
    async with broker.subscribe(TOPIC) as inbox:
        async for message in inbox:
            run, reply = message.get("run"), message.get("reply")
            if not isinstance(run, str) or not isinstance(reply, str) or not valid_run_id(run):
                continue
            if registry.stop(run):
                broker.publish(reply, {"run": run, "stopped": True})


async def stop_anywhere(run: str, registry: RunRegistry, broker: Broker) -> bool:
    """Stop ``run`` here, or in whichever worker holds it; whether one did."""
    if registry.stop(run):
        return True
    reply = f"runs:stopped:{uuid.uuid4().hex}"
    async with broker.subscribe(reply) as inbox:
        broker.publish(TOPIC, {"run": run, "reply": reply})
        try:
            await asyncio.wait_for(inbox.get(), REPLY_SECONDS)
        except TimeoutError:
            return False
    return True


__all__ = ["REPLY_SECONDS", "TOPIC", "serve_stops", "stop_anywhere"]
