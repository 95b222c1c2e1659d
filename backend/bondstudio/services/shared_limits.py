"""Per-client limits counted in the store, so that they hold for every worker together: sign-in
attempts (per e-mail and per address) and wrong join codes (per address). Which limits are
counted here and which per process, and why: ``services/workers.py``.

A limit kept in each process's memory (``limits.ClientRate``) gives ``bondstudio serve
--workers N`` N times the limit: an attacker's connections land on every worker, and each
worker's bucket is full. :class:`SharedRate` keeps the same token bucket (``per_minute`` at
once, back at ``per_minute`` a minute; the same 429, message and ``Retry-After``) as one row of
``bondstudio_rates`` in the store's database, which every worker (and every server on one
PostgreSQL) reads:

- The bucket is one number, ``due``: the time (seconds since the epoch) at which it is full
  again (the generic cell rate algorithm). An attempt at ``now`` is let through when ``due <=
  now + 60 - T`` (T = 60 / ``per_minute``, the seconds one attempt costs), and then moves
  ``due`` to ``max(due, now) + T``; a missing row is a full bucket. This is the token bucket
  with ``(now + 60 - due) / T`` tokens.
- An attempt is one statement: ``INSERT ... ON CONFLICT (rate_key) DO UPDATE ... RETURNING``,
  which decides and spends together. Two workers counting at once cannot both take the last
  token: PostgreSQL locks the row for the upsert and evaluates its ``SET`` on the newest row
  version; SQLite's ``BEGIN IMMEDIATE`` lets one writer in at a time.
- The rows prune themselves: a row whose ``due`` has passed is a full bucket, the same as no
  row, so each process deletes them (one more statement) at most once a minute, in an
  attempt's transaction. The table holds the keys used in the last minute or so.
- Keys are ``kind:`` and 128 bits of the SHA-256 of the e-mail or address: bounded whatever
  was typed, and no e-mail sits in the table.
- The clock is the wall clock (``time.time``), the one clock processes on one machine (and
  machines kept by NTP) share; a clock set back makes a bucket slower to refill by as much.

Wrong join codes are counted by reservation: :meth:`SharedRate.take` before the code is looked
up (so that a thousand guesses sent at once cannot all pass a check before any is counted) and
:meth:`SharedRate.give_back` when it was right (a class joining together is not held up).
"""

from __future__ import annotations

import hashlib
import math
import threading
import time
from collections.abc import Callable

from bondstudio.services.limits import refusal
from bondstudio.services.problems import ApiError
from bondstudio.store.base import Tables
from bondstudio.store.tables import migrate

#: Seconds between two deletions of full buckets' rows, per process.
PRUNE_SECONDS = 60.0

TABLE_STEPS = [
    [
        """CREATE TABLE IF NOT EXISTS bondstudio_rates (
            rate_key    TEXT PRIMARY KEY,
            due         DOUBLE PRECISION NOT NULL,
            refused     BIGINT NOT NULL DEFAULT 0
        )""",
    ]
]

# (rate_key, now + T) for a new row; else (limit, limit, now, T, now + T, limit) with limit = now + 60 - T.
# Every SET reads the row as it was before this statement (both databases).
_TAKE = """INSERT INTO bondstudio_rates (rate_key, due, refused) VALUES (?, ?, 0)
ON CONFLICT (rate_key) DO UPDATE SET
    due = CASE WHEN bondstudio_rates.due > ? THEN bondstudio_rates.due
               WHEN bondstudio_rates.due > ? THEN bondstudio_rates.due + ?
               ELSE ? END,
    refused = CASE WHEN bondstudio_rates.due > ? THEN 1 ELSE 0 END
RETURNING due, refused"""

_prune_lock = threading.Lock()
_pruned_at: dict[int, float] = {}  # id(tables) -> monotonic time of the last prune


def migrate_rates(tables: Tables) -> int:
    """Create ``bondstudio_rates`` (every worker calls it at start; it runs once)."""
    return migrate(tables, "rates", TABLE_STEPS)


def rate_key(kind: str, value: str) -> str:
    """The row's key: ``kind`` and 128 bits of ``value``'s SHA-256."""
    return kind + ":" + hashlib.sha256(value.encode("utf-8", "surrogatepass")).hexdigest()[:32]


def _prune_due(tables: Tables) -> bool:
    now = time.monotonic()
    with _prune_lock:
        if now - _pruned_at.get(id(tables), -math.inf) < PRUNE_SECONDS:
            return False
        _pruned_at[id(tables)] = now
        return True


class SharedRate:
    """A token bucket per key (an e-mail, a client address) of ``per_minute`` attempts, kept in
    ``bondstudio_rates`` for every worker: ``take(key)`` or 429. The answer is
    ``limits.ClientRate``'s (code, message naming ``what`` and ``source``, ``Retry-After``)."""

    def __init__(
        self,
        tables: Tables,
        kind: str,
        per_minute: int,
        what: str,
        setting: str,
        clock: Callable[[], float] = time.time,
        *,
        code: str = "too-many-requests",
        source: str = "from this address",
        field: str = "body",
        hint: str | None = None,
    ):
        if per_minute < 1:
            raise ValueError(f"{setting}: at least 1 a minute")
        self.tables = tables
        self.kind = kind
        self.capacity = float(per_minute)
        self.interval = 60.0 / per_minute  # seconds one attempt costs
        self.what, self.setting, self.clock = what, setting, clock
        self.code, self.source, self.field, self.hint = code, source, field, hint

    def take(self, client: str) -> None:
        """Spend one attempt of ``client``'s bucket; raise a 429 ApiError when it is empty."""
        now = self.clock()
        t = self.interval
        limit = now + self.capacity * t - t
        with self.tables.transaction() as tx:
            row = tx.one(_TAKE, (rate_key(self.kind, client), now + t, limit, now, t, now + t, limit))
            if _prune_due(self.tables):
                tx.execute("DELETE FROM bondstudio_rates WHERE due < ?", (now,))
        assert row is not None
        if not row["refused"]:
            return
        wait = max(1, math.ceil(float(row["due"]) - limit))
        raise ApiError(429, [refusal(self, wait)], headers={"Retry-After": str(wait)})

    def give_back(self, client: str) -> None:
        """Return the attempt a :meth:`take` spent (a join code that was right)."""
        with self.tables.transaction() as tx:
            tx.execute(
                "UPDATE bondstudio_rates SET due = due - ? WHERE rate_key = ?",
                (self.interval, rate_key(self.kind, client)),
            )


__all__ = ["PRUNE_SECONDS", "SharedRate", "migrate_rates", "rate_key"]
