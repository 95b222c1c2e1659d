"""Bounds on the 3D view's sockets and on repeated log lines.

Each ``/viser`` WebSocket holds three file descriptors: the browser's socket to the app, the
relay's socket to viser and viser's end of it. Measured before these caps: 336 idle sockets
from one client used up a 1024-descriptor limit, after which the whole app stopped answering
(no descriptor left to accept ``/api/health``) and the accept loops logged every failed
``accept()`` (1.1 GB of log in a minute). :class:`SocketCap` bounds the sockets per client
address and in all, so the descriptors stay bounded whatever a client opens;
:class:`RepeatFilter` keeps any one log line from repeating more than a few times a minute.
"""

from __future__ import annotations

import logging
import threading
from time import monotonic


class SocketCap:
    """Counts open sockets per client address and in all; :meth:`acquire` refuses past a cap."""

    def __init__(self, per_client: int, total: int):
        self.per_client = per_client
        self.total = total
        self._open: dict[str, int] = {}
        self._lock = threading.Lock()

    def acquire(self, client: str) -> str | None:
        """Count one more socket of ``client``; None if allowed, else why it is refused."""
        with self._lock:
            if sum(self._open.values()) >= self.total:
                return f"the 3D view has {self.total} sockets open, its limit"
            if self._open.get(client, 0) >= self.per_client:
                return f"this client has {self.per_client} 3D view sockets open, its limit"
            self._open[client] = self._open.get(client, 0) + 1
            return None

    def release(self, client: str) -> None:
        with self._lock:
            n = self._open.get(client, 0) - 1
            if n > 0:
                self._open[client] = n
            else:
                self._open.pop(client, None)

    def count(self, client: str | None = None) -> int:
        """Open sockets of ``client`` (None: of everyone)."""
        with self._lock:
            return sum(self._open.values()) if client is None else self._open.get(client, 0)


class RepeatFilter(logging.Filter):
    """Lets one log line (same logger, level and message template) through at most ``burst``
    times per ``window`` seconds; the first line after a quiet spell says how many were dropped."""

    def __init__(self, burst: int = 5, window: float = 60.0):
        super().__init__()
        self.burst = burst
        self.window = window
        self._seen: dict[tuple[str, int, str], list[float]] = {}  # key -> [window start, count, dropped]
        self._lock = threading.Lock()

    def filter(self, record: logging.LogRecord) -> bool:
        key = (record.name, record.levelno, str(record.msg)[:200])
        now = monotonic()
        with self._lock:
            seen = self._seen.get(key)
            if seen is None or now - seen[0] > self.window:
                dropped = int(seen[2]) if seen is not None else 0
                if len(self._seen) > 1000:  # many distinct lines: start over rather than grow
                    self._seen.clear()
                self._seen[key] = [now, 1, 0]
                if dropped:
                    record.msg = f"{record.msg} (and {dropped} more like it in the last minute, not logged)"
                return True
            seen[1] += 1
            if seen[1] <= self.burst:
                return True
            seen[2] += 1
            return False


#: The loggers a flood of sockets makes write: asyncio's accept loop (``socket.accept() out of
#: system resource``), the websockets servers (viser's and uvicorn's), uvicorn's, and ours.
FLOOD_LOGGERS = (
    "asyncio",
    "websockets",
    "websockets.server",
    "websockets.client",
    "uvicorn.error",
    "bondstudio.viewer",
)

_installed = RepeatFilter()


def quiet_repeats(names: tuple[str, ...] = FLOOD_LOGGERS) -> RepeatFilter:
    """Put one :class:`RepeatFilter` on each of the named loggers (once)."""
    for name in names:
        logger = logging.getLogger(name)
        if _installed not in logger.filters:
            logger.addFilter(_installed)
    return _installed


__all__ = ["FLOOD_LOGGERS", "RepeatFilter", "SocketCap", "quiet_repeats"]
