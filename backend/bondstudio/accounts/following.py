"""Following the teacher live: a class's live session, relayed from its teacher to its students.

The teacher's editor sends what it shows (``bondstudio.api.routers.follow`` validates each
message first): ``open`` (the model opened), ``parameters`` (every tuned value), ``step`` (the
step player's step), ``time`` (the 3D view's time) and ``end``. The session's **latest state**
is the newest message of each kind since the last ``open`` (an ``open`` makes the older
parameters, step and time the old model's, so they go). A student who joins, or rejoins, gets
that state first, then each change.

Everything goes through the broker (``services.broker``) on topic ``follow:<class_id>``, using
only ``publish`` and ``subscribe``, so that it works the same when the broker spans several
server processes:

- the teacher's connection (:class:`Lead`) keeps the latest state, publishes each message with
  a sequence number ``seq`` (increasing within a class, across a takeover too) and answers a
  joining student's ``sync`` with the state, on the reply topic the student named;
- a second teacher connection publishes ``takeover``: the first hears it and stops (the
  ``taken_over`` event), so one connection leads at a time;
- a student's connection (:class:`Follow`) subscribes, asks for the state, and hands its socket
  the messages **latest-wins per kind** (:class:`Latest`): a slow student's waiting slider
  moves are replaced by the newest, never queued, so nobody lags behind and the order of the
  kinds is kept (an ``open`` and then its parameters stay in that order).

Only the class's teacher leads (:class:`NotTeacher` for its students, :class:`NotInClass` for
anyone else, who may not follow either). A lead has a budget, :data:`MESSAGES_PER_SECOND`
(a token bucket: :class:`Budget`); the editor sends at most 20 a second of each of parameters,
time and step, and 4 models: 64 at most while a slider is dragged as the 3D view plays.
"""

from __future__ import annotations

import asyncio
import contextlib
import secrets
import threading
import time
from collections import OrderedDict
from collections.abc import AsyncIterator, Callable
from contextlib import asynccontextmanager
from typing import Any

from bondstudio.accounts.classes import ClassRole, role_in_class
from bondstudio.accounts.identity import User
from bondstudio.services.broker import Broker
from bondstudio.store.tables import Tables

#: The kinds of the state, in the order a snapshot replays them.
KINDS = ("live", "open", "parameters", "step", "time")
#: The kinds an ``open`` makes stale (they belong to the model before it).
OF_THE_MODEL = ("parameters", "step", "time")
#: What a teacher's connection may send in a second, on average, and at once.
MESSAGES_PER_SECOND = 80.0
BURST = 160
#: Seconds a student's connection waits for the leading connection's snapshot before it sends
#: what it has (with nobody leading, no snapshot ever comes).
SYNC_GRACE = 1.0


class FollowRefused(Exception):
    """This user may not lead or follow this class's live session; ``code`` says why."""

    code = "not-in-class"


class NotInClass(FollowRefused):
    code = "not-in-class"


class NotTeacher(FollowRefused):
    code = "teachers-only"


class OverBudget(Exception):
    """The teacher's connection sent more than :data:`MESSAGES_PER_SECOND`."""


def topic(class_id: str) -> str:
    return "follow:" + class_id


RoleOf = Callable[[str, User], ClassRole | None]


class Budget:
    """A token bucket: ``rate`` a second on average, ``burst`` at once."""

    def __init__(
        self, rate: float = MESSAGES_PER_SECOND, burst: int = BURST, clock: Callable[[], float] = time.monotonic
    ):
        self.rate, self.burst, self._clock = rate, float(burst), clock
        self._tokens, self._at = float(burst), clock()

    def take(self) -> bool:
        now = self._clock()
        self._tokens = min(self.burst, self._tokens + (now - self._at) * self.rate)
        self._at = now
        if self._tokens < 1:
            return False
        self._tokens -= 1
        return True


class Latest:
    """The newest message of each kind, in the order they came (a kind sent again moves to the
    end), with the rules of the state: an ``open`` drops the older parameters, step and time;
    ``live`` and ``end`` start afresh. A message older (``seq``) than what it knows of its kind
    is ignored, so a snapshot and the live messages may arrive in any order.

    The teacher's connection keeps one as the session's state; a student's connection keeps one
    as what it has still to send (:meth:`take` empties it)."""

    def __init__(self) -> None:
        self._waiting: OrderedDict[str, dict[str, Any]] = OrderedDict()
        self._seen: dict[str, int] = {}
        self._floor = 0  # messages at or below it are older than the last open/live/end

    def add(self, message: dict[str, Any]) -> bool:
        """Take ``message`` in; False when it is older than what is known (and so ignored)."""
        kind, seq = message.get("type"), message.get("seq", 0)
        if not isinstance(kind, str) or not isinstance(seq, int):
            return False
        if seq <= self._floor or seq <= self._seen.get(kind, 0):
            return False
        if kind in ("live", "end"):  # a fresh start: forget what is older (not what is newer,
            # which a student's connection may have heard before the snapshot carrying this)
            for stale in [k for k, m in self._waiting.items() if m.get("seq", 0) < seq]:
                del self._waiting[stale]
            self._seen = {k: v for k, v in self._seen.items() if v >= seq}
            self._floor = max(self._floor, seq - 1)
        elif kind == "open":
            for stale in OF_THE_MODEL:
                self._waiting.pop(stale, None)
                if self._seen.get(stale, 0) < seq:
                    self._seen[stale] = seq
        self._seen[kind] = seq
        self._waiting.pop(kind, None)
        self._waiting[kind] = message
        return True

    def messages(self) -> list[dict[str, Any]]:
        """What it holds, oldest (lowest ``seq``) first."""
        return sorted(self._waiting.values(), key=lambda m: m.get("seq", 0))

    def take(self) -> list[dict[str, Any]]:
        """What it holds, oldest first, and forget it (what was seen still counts)."""
        out = self.messages()
        self._waiting.clear()
        return out

    def __bool__(self) -> bool:
        return bool(self._waiting)


class _Clock:
    """Sequence numbers: increasing in this process, and from the wall clock (nanoseconds) so
    that a lead taking over in another process continues above the one before; microseconds,
    so a browser reads them exactly (below 2**53)."""

    def __init__(self) -> None:
        self._lock = threading.Lock()
        self._last = 0

    def next(self, floor: int = 0) -> int:
        with self._lock:
            self._last = max(self._last + 1, time.time_ns() // 1000, floor + 1)
            return self._last


_SEQ = _Clock()


class Lead:
    """The teacher's connection: see :meth:`Relay.lead`."""

    def __init__(self, relay: Relay, class_id: str, user: User):
        self.relay, self.class_id, self.user = relay, class_id, user
        self.id = secrets.token_hex(8)
        self.state = Latest()
        self.budget = Budget(relay.rate, relay.burst)
        #: Set when another connection of the teacher took over (this one should close).
        self.taken_over = asyncio.Event()
        self.ended = False

    def send(self, message: dict[str, Any]) -> dict[str, Any]:
        """Relay one validated message of the teacher (``open``/``parameters``/``step``/
        ``time``/``end``) to the class: :class:`OverBudget` past the budget. Returns it as sent
        (with its ``seq``)."""
        if self.taken_over.is_set():
            raise FollowRefused("another connection leads this class's live session now")
        if not self.budget.take():
            raise OverBudget(f"more than {self.relay.rate:g} messages a second")
        return self._publish(message)

    def _publish(self, message: dict[str, Any]) -> dict[str, Any]:
        sent = {**message, "seq": _SEQ.next()}
        self.state.add(sent)
        if sent["type"] == "end":
            self.ended = True
        self.relay.broker.publish(topic(self.class_id), sent)
        return sent

    def _heard(self, message: dict[str, Any]) -> None:
        kind = message.get("type")
        if kind == "takeover" and message.get("lead") != self.id:
            self.taken_over.set()
        elif kind == "sync" and not self.taken_over.is_set() and not self.ended:
            reply = message.get("reply")
            if isinstance(reply, str) and reply.startswith(topic(self.class_id) + ":"):
                self.relay.broker.publish(reply, {"type": "snapshot", "messages": self.state.messages()})


class Follow:
    """A student's connection: see :meth:`Relay.follow`. Iterate with ``async for`` to get the
    messages to send, latest-wins per kind (each batch is what came since the last one)."""

    def __init__(self, sync_grace: float | None = None) -> None:
        self.pending = Latest()
        self._wake = asyncio.Event()
        #: Set when the leading connection's snapshot came (or there is none to wait for).
        self._synced = asyncio.Event()
        self._sync_grace = SYNC_GRACE if sync_grace is None else sync_grace

    def _heard(self, message: dict[str, Any]) -> None:
        kind = message.get("type")
        if kind == "snapshot":
            self._synced.set()
            for m in message.get("messages", ()):
                if isinstance(m, dict):
                    self.pending.add(m)
        elif kind in KINDS or kind == "end":
            self.pending.add(message)
        else:
            return  # (sync, takeover: between connections)
        if self.pending:
            self._wake.set()

    async def batch(self) -> list[dict[str, Any]]:
        """The messages waiting, oldest first (waits until there is one). The first batch waits
        for the snapshot (at most ``SYNC_GRACE`` seconds: with no teacher live none comes): a
        change heard before it, on the session's own topic, must not reach the student ahead
        of the ``live`` it follows (the two topics' messages may come in either order)."""
        if not self._synced.is_set():
            with contextlib.suppress(TimeoutError):
                await asyncio.wait_for(self._synced.wait(), self._sync_grace)
            self._synced.set()
        while not self.pending:
            self._wake.clear()
            await self._wake.wait()
        return self.pending.take()

    def __aiter__(self) -> AsyncIterator[dict[str, Any]]:
        return self._iterate()

    async def _iterate(self) -> AsyncIterator[dict[str, Any]]:
        while True:
            for m in await self.batch():
                yield m


class Relay:
    """The live sessions of one app: who may lead and follow (``role_of``, by default the class
    membership in ``tables``) and the broker they go through."""

    def __init__(
        self,
        broker: Broker,
        tables: Tables | None = None,
        role_of: RoleOf | None = None,
        rate: float = MESSAGES_PER_SECOND,
        burst: int = BURST,
    ):
        if role_of is None:
            if tables is None:
                raise ValueError("a relay needs the tables or a role_of")
            role_of = lambda class_id, user: role_in_class(tables, class_id, user)  # noqa: E731
        self.broker, self.role_of, self.rate, self.burst = broker, role_of, rate, burst

    def check(self, class_id: str, user: User, lead: bool) -> ClassRole:
        """The user's role in the class, or :class:`NotInClass` / :class:`NotTeacher`."""
        role = self.role_of(class_id, user)
        if role is None:
            raise NotInClass(f"you are not in class {class_id}")
        if lead and role != "teacher":
            raise NotTeacher(f"only the teacher of class {class_id} leads its live session; its students follow it")
        return role

    @asynccontextmanager
    async def lead(self, class_id: str, user: User) -> AsyncIterator[Lead]:
        """Lead ``class_id``'s live session as its teacher: any other connection leading it is
        told to stop, the students get ``live`` (who leads), and leaving the block ends the
        session (``end``) unless another connection took over meanwhile."""
        await asyncio.to_thread(self.check, class_id, user, True)
        lead = Lead(self, class_id, user)
        async with self.broker.subscribe(topic(class_id)) as inbox:
            listener = asyncio.create_task(_listen(inbox, lead._heard))
            try:
                self.broker.publish(topic(class_id), {"type": "takeover", "lead": lead.id})
                lead._publish({"type": "live", "teacher": {"id": user.id, "name": user.name}})
                yield lead
            finally:
                listener.cancel()
                if not lead.taken_over.is_set() and not lead.ended:
                    lead._publish({"type": "end"})

    @asynccontextmanager
    async def follow(self, class_id: str, user: User) -> AsyncIterator[Follow]:
        """Follow ``class_id``'s live session (a student, or its teacher watching): the latest
        state first, once the leading connection answers, then each change. Before the teacher
        goes live nothing comes; after an ``end`` the next ``live`` starts again."""
        await asyncio.to_thread(self.check, class_id, user, False)
        follow = Follow()
        reply = f"{topic(class_id)}:{secrets.token_hex(8)}"
        async with self.broker.subscribe(topic(class_id)) as inbox, self.broker.subscribe(reply) as answers:
            tasks = [
                asyncio.create_task(_listen(inbox, follow._heard)),
                asyncio.create_task(_listen(answers, follow._heard)),
            ]
            try:
                self.broker.publish(topic(class_id), {"type": "sync", "reply": reply})
                yield follow
            finally:
                for task in tasks:
                    task.cancel()


async def _listen(inbox: Any, heard: Callable[[dict[str, Any]], None]) -> None:
    async for message in inbox:
        heard(message)


__all__ = [
    "BURST",
    "KINDS",
    "MESSAGES_PER_SECOND",
    "Budget",
    "Follow",
    "FollowRefused",
    "Latest",
    "Lead",
    "NotInClass",
    "NotTeacher",
    "OverBudget",
    "Relay",
    "topic",
]
