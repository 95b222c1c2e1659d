"""Per-client limits: a token bucket per client address, for saves (``BONDSTUDIO_SAVES_PER_MINUTE``)
and share-link reads, kept in this process's memory. (Sign-in attempts and wrong join codes are
counted in the store instead, so that they hold for every worker: ``shared_limits.py``.)

Unlimited, one client saved 8,000 models (800 MB) in a minute. Each client address has a bucket
of ``per_minute`` tokens that refills at ``per_minute`` a minute; a save takes one, and a save
that finds the bucket empty is refused with 429 and ``Retry-After`` (the seconds until a token
is back). A class behind one NAT shares one address: 60 a minute is one save a second between
them, far more than people clicking Save.
"""

from __future__ import annotations

import math
import threading
import time
from collections import OrderedDict
from collections.abc import Callable
from typing import Protocol

from bondstudio.services.problems import ApiError

#: Buckets kept at most; the longest unused goes first (a full bucket is the same as none).
MAX_CLIENTS = 10_000


class ClientRate:
    """Token buckets per client address: ``take(client)`` or 429."""

    def __init__(
        self,
        per_minute: int,
        what: str,
        setting: str,
        clock: Callable[[], float] = time.monotonic,
        *,
        code: str = "too-many-requests",
        source: str = "from this address",
    ):
        self.capacity = float(per_minute)
        self.rate = per_minute / 60.0  # tokens a second
        self.what = what
        self.setting = setting
        self.clock = clock
        #: The refusal's code, and what a bucket is of in its message ("from this address", "for this e-mail").
        self.code = code
        self.source = source
        self.field: str = "body"
        self.hint: str | None = None
        self._buckets: OrderedDict[str, tuple[float, float]] = OrderedDict()  # client -> (tokens, at)
        self._lock = threading.Lock()

    def take(self, client: str) -> None:
        """Spend one token of ``client``'s bucket; raise a 429 ApiError when it is empty."""
        with self._lock:
            now = self.clock()
            tokens, at = self._buckets.pop(client, (self.capacity, now))
            tokens = min(self.capacity, tokens + (now - at) * self.rate)
            if tokens >= 1:
                self._buckets[client] = (tokens - 1, now)
                self._forget_oldest()
                return
            self._buckets[client] = (tokens, now)
        wait = max(1, math.ceil((1 - tokens) / self.rate))
        raise ApiError(429, [refusal(self, wait)], headers={"Retry-After": str(wait)})

    def _forget_oldest(self) -> None:
        while len(self._buckets) > MAX_CLIENTS:
            self._buckets.popitem(last=False)


class Rate(Protocol):
    """What a refusal names of a limit (``ClientRate``, ``shared_limits.SharedRate``)."""

    capacity: float
    what: str
    setting: str
    code: str
    source: str
    field: str
    hint: str | None


def refusal(rate: Rate, wait: int) -> dict:
    """The 429's problem: what is limited, at most how many a minute, and how long to wait (a
    limit may name its own ``field`` and ``hint``)."""
    hint = rate.hint or "wait {wait} s and try again (whoever runs the server can raise {setting})"
    return {
        "code": rate.code,
        "field": rate.field,
        "message": f"too many {rate.what} {rate.source}: at most {int(rate.capacity)} a minute",
        "hint": hint.format(wait=wait, setting=rate.setting),
    }


__all__ = ["ClientRate", "Rate", "refusal"]
