"""A study's run positions handed to a pool's workers one at a time, as each asks for its next.

Batches of fixed shares (:mod:`bondstudio.analyses.batches`) end when the slowest worker ends its
share. Where the cores do not run at one speed (a laptop's performance and efficiency cores, a
shared server whose cores run slower while others are busy) a fast worker then waits for a slow
one: on this project's 2-core host the two halves of a 200-run string-tube study took from the same
time to 1.7 times as long as each other, one round to the next. More, smaller batches balance the
load but each costs a round trip through the caller, which has to take its turn on the cores the
workers keep busy.

With claims each worker of the pool is sent the whole study once and takes its next run position
from a counter in shared memory, under one lock of the pool's: the workers finish within a run of
each other, and nothing goes through the caller until they do.

A pool (:class:`bondstudio.analyses.batches.WorkerPool`) has :data:`SLOTS` counters. A study opens
one (:meth:`Claims.open`: a :class:`Ticket` of the slot and its generation) and its batches claim
from it; closing the ticket (the study done or stopped) makes every claim on it fail at once, so a
worker on a batch of a stopped study stops after the run it is on, and one still on a batch of a
slot opened again for another study (a new generation) takes nothing of that study's.
"""

from __future__ import annotations

import threading
from collections import deque
from collections.abc import Callable
from dataclasses import dataclass
from multiprocessing.context import BaseContext
from typing import Any

#: Studies that can claim on one pool at once (one more runs in fixed batches).
SLOTS = 64


@dataclass(frozen=True)
class Ticket:
    """One study's claims: its slot, the slot's generation when it was opened, and how many run
    positions there are (0 .. total - 1)."""

    slot: int
    generation: int
    total: int


class Claims:
    """The counters of a pool (made before its workers: they get the lock and the counters as
    they start, see :func:`attach`)."""

    def __init__(self, ctx: BaseContext):
        self.lock = ctx.Lock()
        #: Per slot: the next position to hand out, and the generation of the study it serves
        #: (0: closed).
        self.cells = ctx.RawArray("q", 2 * SLOTS)
        self._free = deque(range(SLOTS))
        self._generation = 0
        self._guard = threading.Lock()

    def open(self, total: int) -> Ticket | None:
        """A ticket for a study of ``total`` runs (None: every slot is taken)."""
        with self._guard:
            if not self._free:
                return None
            slot = self._free.popleft()
            self._generation += 1
            ticket = Ticket(slot, self._generation, total)
        with self.lock:
            self.cells[2 * slot] = 0
            self.cells[2 * slot + 1] = ticket.generation
        return ticket

    def close(self, ticket: Ticket) -> None:
        """No more claims on this ticket; its slot is free again (twice is once)."""
        with self.lock:
            if self.cells[2 * ticket.slot + 1] != ticket.generation:
                return
            self.cells[2 * ticket.slot + 1] = 0
        with self._guard:
            self._free.append(ticket.slot)


# -- on the worker -----------------------------------------------------------------------------

#: This worker's view of its pool's claims: the lock and the counters (None: not in such a pool).
_ATTACHED: list[Any] = []


def attach(lock: Any, cells: Any, then: Callable[[], object] | None = None) -> None:
    """A worker's initializer: keep the pool's lock and counters, then run ``then`` (the pool's
    own initializer, if any)."""
    _ATTACHED[:] = [lock, cells]
    if then is not None:
        then()


def take(ticket: Ticket) -> int | None:
    """The next run position of the ticket's study (None: all are handed out, or the study was
    closed)."""
    lock, cells = _ATTACHED
    with lock:
        position = cells[2 * ticket.slot]
        if cells[2 * ticket.slot + 1] != ticket.generation or position >= ticket.total:
            return None
        cells[2 * ticket.slot] = position + 1
    return position


def remaining(ticket: Ticket) -> bool:
    """Whether the ticket's study has positions not yet handed out (and is open)."""
    lock, cells = _ATTACHED
    with lock:
        return cells[2 * ticket.slot + 1] == ticket.generation and cells[2 * ticket.slot] < ticket.total


__all__ = ["SLOTS", "Claims", "Ticket", "attach", "remaining", "take"]
