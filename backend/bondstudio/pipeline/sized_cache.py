"""A least-recently-used cache bounded by the bytes its entries hold, shared by threads.

The analysis cache held its last 128 analyses whatever their size: one of a 5,000-element
model holds about 21 MB, so 136 distinct large models took the process to 2.9 GB. Here each
entry comes with an estimate of its bytes (the caller's: see ``analysis.entry_bytes``), and
putting one in drops the least recently used entries until the total is within the bound. An
entry larger than the whole bound is not kept (the caller still has it).
"""

from __future__ import annotations

import threading
from collections import OrderedDict
from collections.abc import Iterator
from typing import Generic, TypeVar

V = TypeVar("V")


class SizedCache(Generic[V]):
    """Key -> value, least recently used first out, at most ``max_bytes`` of estimated size."""

    def __init__(self, max_bytes: int):
        self._lock = threading.Lock()
        self._entries: OrderedDict[str, tuple[V, int]] = OrderedDict()
        self._bytes = 0
        self._max_bytes = max(0, int(max_bytes))

    @property
    def max_bytes(self) -> int:
        return self._max_bytes

    @max_bytes.setter
    def max_bytes(self, value: int) -> None:
        with self._lock:
            self._max_bytes = max(0, int(value))
            self._shrink()

    @property
    def bytes(self) -> int:
        """The estimated bytes of every entry together."""
        with self._lock:
            return self._bytes

    def get(self, key: str) -> V | None:
        """The value under ``key`` (now the most recently used), or None."""
        with self._lock:
            hit = self._entries.get(key)
            if hit is None:
                return None
            self._entries.move_to_end(key)
            return hit[0]

    def put(self, key: str, value: V, size: int) -> bool:
        """Keep ``value`` under ``key`` as the most recently used entry, dropping the least
        recently used ones past the bound; False when it alone is past the bound (not kept)."""
        size = max(1, int(size))
        with self._lock:
            old = self._entries.pop(key, None)
            if old is not None:
                self._bytes -= old[1]
            if size > self._max_bytes:
                return False
            self._entries[key] = (value, size)
            self._bytes += size
            self._shrink()
            return True

    def _shrink(self) -> None:
        while self._bytes > self._max_bytes and self._entries:
            _, (_, size) = self._entries.popitem(last=False)
            self._bytes -= size

    def clear(self) -> None:
        with self._lock:
            self._entries.clear()
            self._bytes = 0

    def keys(self) -> list[str]:
        """The keys, least recently used first."""
        with self._lock:
            return list(self._entries)

    def size_of(self, key: str) -> int | None:
        """The estimated bytes of one entry (None when it is not kept)."""
        with self._lock:
            hit = self._entries.get(key)
            return None if hit is None else hit[1]

    def __len__(self) -> int:
        with self._lock:
            return len(self._entries)

    def __iter__(self) -> Iterator[str]:
        return iter(self.keys())

    def __contains__(self, key: object) -> bool:
        with self._lock:
            return key in self._entries
