"""Background jobs of the API (parameter studies, Monte Carlo studies, fits): their state and watchers.

A job runs in a thread of its own and changes its state from there (:meth:`BackgroundJob.update`);
``GET`` reads a snapshot of it and the progress WebSockets watch it (:meth:`BackgroundJob.changes`),
each woken in its own event loop when the state changes. What differs between kinds of job is
what their snapshot carries besides the common fields (runs done of total for a study, iteration
and cost for a fit): :meth:`BackgroundJob.fields`. Finished jobs are kept in memory for a while
(:func:`forget_old`), not in the store: a job is a computation, not a document.
"""

from __future__ import annotations

import asyncio
import threading
import time
import uuid
from collections import OrderedDict
from collections.abc import AsyncIterator, Callable
from datetime import UTC, datetime
from typing import Any

from bondstudio.services.problems import Problem

#: The states a job ends in.
FINISHED = frozenset({"done", "failed", "cancelled"})
#: Finished jobs of one kind kept for ``GET``; older ones are forgotten.
KEPT = 64


def now() -> str:
    """The time as ISO 8601 in UTC, to the millisecond (``2026-12-21T20:34:18.123Z``)."""
    return datetime.now(UTC).isoformat(timespec="milliseconds").replace("+00:00", "Z")


class BackgroundJob:
    """One job: its status, when it started and finished, its result or why it failed, and the
    watchers of its progress. Subclasses add their own state and say what of it a snapshot shows."""

    def __init__(self, progress_url: str, client: str | None = None, id_length: int = 32):
        self.id = uuid.uuid4().hex[:id_length]
        #: The client address that started it (for the per-client limits).
        self.client = client
        self.status = "queued"
        self.result: dict[str, Any] | None = None
        self.problems: list[Problem] | None = None
        self.created_at = now()
        self.started_at: str | None = None
        self.finished_at: str | None = None
        self.progress_url = progress_url.format(id=self.id)
        #: Called once as the job finishes, before anyone can see it finished.
        self.on_finish: Callable[[], None] | None = None
        #: Called after every change, from the thread that made it (the job's records for the
        #: other workers: ``services/shared_jobs.py``).
        self.on_change: Callable[[BackgroundJob], None] | None = None
        self._t0: float | None = None
        self._t1: float | None = None
        self._lock = threading.Lock()
        self._watchers: set[tuple[asyncio.AbstractEventLoop, asyncio.Event]] = set()

    @property
    def finished(self) -> bool:
        return self.status in FINISHED

    def fields(self) -> dict[str, Any]:
        """What the snapshot shows of this kind of job's own state (read under the job's lock)."""
        return {}

    def snapshot(self, result: bool = True) -> dict[str, Any]:
        """The job as JSON data; the result only with ``result``."""
        with self._lock:
            seconds = None if self._t0 is None else (self._t1 or time.perf_counter()) - self._t0
            return {
                "id": self.id,
                "status": self.status,
                **self.fields(),
                "created_at": self.created_at,
                "started_at": self.started_at,
                "finished_at": self.finished_at,
                "seconds": seconds,
                "progress": self.progress_url,
                "result": self.result if result else None,
                "detail": [p.model_dump() for p in self.problems] if self.problems else None,
            }

    def update(self, **changes: Any) -> None:
        """Change the state (from any thread) and wake every watcher."""
        if changes.get("status") in FINISHED and self.on_finish is not None:
            self.on_finish()
            self.on_finish = None
        with self._lock:
            for k, v in changes.items():
                setattr(self, k, v)
            if changes.get("status") == "running":
                self._t0 = time.perf_counter()
                self.started_at = now()
            if changes.get("status") in FINISHED:
                self._t1 = time.perf_counter()
                self.finished_at = now()
            watchers = list(self._watchers)
        for loop, event in watchers:
            try:
                loop.call_soon_threadsafe(event.set)
            except RuntimeError:  # that watcher's loop has closed
                pass
        if self.on_change is not None:
            self.on_change(self)

    async def changes(self, min_interval: float = 0.05) -> AsyncIterator[dict[str, Any]]:
        """Snapshots as the job progresses, at most one per ``min_interval`` seconds (later ones
        replace earlier ones), ending with the finished job, result included."""
        loop = asyncio.get_running_loop()
        event = asyncio.Event()
        watcher = (loop, event)
        with self._lock:
            self._watchers.add(watcher)
        try:
            while True:
                event.clear()
                snap = self.snapshot(result=False)
                if snap["status"] in FINISHED:
                    yield self.snapshot()
                    return
                yield snap
                await asyncio.sleep(min_interval)
                await event.wait()
        finally:
            with self._lock:
                self._watchers.discard(watcher)


def forget_old(jobs: OrderedDict[str, Any], kept: int = KEPT) -> None:
    """Forget the oldest finished jobs beyond the last ``kept`` (call it under the owner's lock)."""
    finished = [k for k, j in jobs.items() if j.finished]
    for key in finished[: max(0, len(finished) - kept)]:
        del jobs[key]


__all__ = ["FINISHED", "KEPT", "BackgroundJob", "forget_old", "now"]
