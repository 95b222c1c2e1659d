"""Background jobs seen from every worker: their records in the database, their progress on the broker.

With several workers (``bondstudio serve --workers N``) a study, a Monte Carlo study or a fit
runs in the process that took its ``POST``, but its ``GET``, ``DELETE`` and progress socket may
reach any other. :class:`JobRecords` keeps one row per job in the store's database
(``bondstudio_jobs``: kind, owner, client, status, the snapshot ``GET`` answers, the result once
finished, a cancel request) and :class:`RemoteJob` is a job of another process as the routes see
one of their own (``snapshot()``, ``changes()``):

- The owner writes the row when the job is made (before its ``202``), then its snapshot at most
  every :data:`WRITE_INTERVAL` seconds while it runs, and at once when it finishes (result
  included); every change is also published on the broker (topic ``job:ID``, the snapshot without
  the result), at most every :data:`PUBLISH_INTERVAL` seconds.
- Another worker answers ``GET`` from the row, and follows a progress socket from the broker's
  messages, reading the row again every :data:`POLL_INTERVAL` seconds in case a message was lost
  (a broker drops a slow subscriber's oldest messages; without a broker across processes the
  row alone carries the progress), and the finished job, result included, from the row.
- ``DELETE`` on another worker sets the row's cancel request; the owner reads its jobs' requests
  every :data:`POLL_INTERVAL` seconds and cancels them as its own ``DELETE`` would.
- The owner stamps its unfinished jobs' rows every :data:`BEAT_INTERVAL` seconds; a row not
  stamped for :data:`STALE_SECONDS` belongs to a process that died (kill -9, out of memory): it
  is answered ``failed`` (``worker-lost``) and no longer counted against the limits.
- The limits on jobs waiting or running (per server and per client address) count the rows, so
  they hold across the workers; each worker still runs at most ``BONDSTUDIO_MAX_STUDIES`` studies
  (and ``BONDSTUDIO_MAX_FITS`` fits) of its own at once, on its own pool.
- Finished rows are deleted :data:`KEEP_SECONDS` after they finished (the owner, as it adds a row).
"""

from __future__ import annotations

import asyncio
import json
import logging
import os
import socket
import threading
import time
import uuid
from collections.abc import AsyncIterator, Callable, Iterable
from datetime import UTC, datetime, timedelta
from typing import Any

from bondstudio.services.background import FINISHED, BackgroundJob
from bondstudio.services.broker import Broker
from bondstudio.services.problems import Problem
from bondstudio.store.base import Tables, now_text
from bondstudio.store.tables import migrate

log = logging.getLogger("bondstudio.services.shared_jobs")

#: Seconds between writes of a running job's snapshot (its finish is written at once).
WRITE_INTERVAL = 0.5
#: Seconds between progress messages of one job on the broker.
PUBLISH_INTERVAL = 0.1
#: Seconds between an owner's looks at its jobs' cancel requests, and a follower's at the row.
POLL_INTERVAL = 0.25
#: Seconds between an owner's stamps on its unfinished jobs' rows.
BEAT_INTERVAL = 2.0
#: A row of an unfinished job not stamped for this long belongs to a process that is gone.
STALE_SECONDS = 30.0
#: Seconds a finished job's row is kept.
KEEP_SECONDS = 3600.0

TABLE_STEPS = [
    [
        """CREATE TABLE IF NOT EXISTS bondstudio_jobs (
            id          TEXT PRIMARY KEY,
            kind        TEXT NOT NULL,
            owner       TEXT NOT NULL,
            client      TEXT,
            status      TEXT NOT NULL,
            snapshot    TEXT NOT NULL,
            result      TEXT,
            cancel      BIGINT NOT NULL DEFAULT 0,
            beat        TEXT NOT NULL,
            created_at  TEXT NOT NULL
        )""",
        "CREATE INDEX IF NOT EXISTS bondstudio_jobs_owner ON bondstudio_jobs (owner, status)",
        "CREATE INDEX IF NOT EXISTS bondstudio_jobs_beat ON bondstudio_jobs (beat)",
    ]
]

_UNFINISHED = "status NOT IN ('done', 'failed', 'cancelled')"


def topic(job_id: str) -> str:
    """The broker topic of one job's progress."""
    return "job:" + job_id


def _ago(seconds: float) -> str:
    return (datetime.now(UTC) - timedelta(seconds=seconds)).strftime("%Y-%m-%dT%H:%M:%S.%fZ")


def lost(snapshot: dict[str, Any]) -> dict[str, Any]:
    """The snapshot of a job whose process is gone."""
    problem = Problem(
        code="worker-lost",
        message="the server process running this job stopped (it was killed, or ran out of memory)",
        hint="start it again",
    )
    return {**snapshot, "status": "failed", "result": None, "detail": [problem.model_dump()]}


class JobRecords:
    """The ``bondstudio_jobs`` rows of one app, and the thread that keeps its own jobs' rows
    up to date (see the module docstring)."""

    def __init__(self, tables: Tables, broker: Broker):
        self.tables = tables
        self.broker = broker
        #: This process, as the rows name it (a pid alone repeats across machines and restarts).
        self.owner = f"{socket.gethostname()}:{os.getpid()}:{uuid.uuid4().hex[:8]}"
        migrate(tables, "jobs", TABLE_STEPS)
        self._lock = threading.Lock()
        #: This process's unfinished jobs: id -> (job, cancel function)
        self._mine: dict[str, tuple[BackgroundJob, Callable[[], None]]] = {}
        self._dirty: set[str] = set()
        self._written: dict[str, float] = {}
        self._cancelled: set[str] = set()
        self._closed = threading.Event()
        self._thread = threading.Thread(target=self._keep, name="job-records", daemon=True)
        self._thread.start()

    # -- the owner's side ------------------------------------------------------------------

    def add(self, job: BackgroundJob, kind: str, cancel: Callable[[], None]) -> None:
        """Record a new job of this process (before its ``POST`` answers), and follow its changes."""
        with self.tables.transaction() as tx:
            # finished an hour ago (a live owner stamps its unfinished rows), or of a process long gone
            tx.execute("DELETE FROM bondstudio_jobs WHERE beat < ?", (_ago(KEEP_SECONDS),))
            tx.execute(
                "INSERT INTO bondstudio_jobs (id, kind, owner, client, status, snapshot, result, cancel, beat, "
                "created_at) VALUES (?, ?, ?, ?, ?, ?, NULL, 0, ?, ?)",
                (
                    job.id,
                    kind,
                    self.owner,
                    job.client,
                    job.status,
                    json.dumps(job.snapshot(result=False)),
                    now_text(),
                    now_text(),
                ),
            )
        with self._lock:
            self._mine[job.id] = (job, cancel)
        job.on_change = self._changed

    def _changed(self, job: BackgroundJob) -> None:
        with self._lock:
            self._dirty.add(job.id)
        if job.finished:  # written at once: a GET on another worker must not see it running
            self._flush(job.id)

    def _flush(self, job_id: str) -> None:
        with self._lock:
            entry = self._mine.get(job_id)
            self._dirty.discard(job_id)
        if entry is None:
            return
        job = entry[0]
        snap = job.snapshot(result=True)
        result = snap.pop("result")
        snap["result"] = None
        now = time.monotonic()
        if job.finished or now - self._written.get(job_id, 0.0) >= WRITE_INTERVAL:
            try:
                with self.tables.transaction() as tx:
                    tx.execute(
                        "UPDATE bondstudio_jobs SET status = ?, snapshot = ?, result = ?, beat = ? WHERE id = ?",
                        (
                            snap["status"],
                            json.dumps(snap),
                            json.dumps(result) if result is not None else None,
                            now_text(),
                            job_id,
                        ),
                    )
            except Exception:  # the store away for a moment: written again at the next change
                log.exception("could not write job %s", job_id)
                with self._lock:
                    self._dirty.add(job_id)
                return
            self._written[job_id] = now
            if job.finished:
                with self._lock:
                    self._mine.pop(job_id, None)
                    self._cancelled.discard(job_id)
                self._written.pop(job_id, None)
        elif not job.finished:
            with self._lock:
                self._dirty.add(job_id)  # its snapshot is written at the next turn
        self.broker.publish(topic(job_id), snap)

    def _keep(self) -> None:
        """The owner's thread: publish and write changes, stamp rows, read cancel requests."""
        last_beat = last_poll = 0.0
        while not self._closed.wait(PUBLISH_INTERVAL):
            with self._lock:
                dirty = list(self._dirty)
                mine = list(self._mine)
            for job_id in dirty:
                self._flush(job_id)
            now = time.monotonic()
            if not mine:
                continue
            try:
                if now - last_beat >= BEAT_INTERVAL:
                    last_beat = now
                    self._stamp(mine)
                if now - last_poll >= POLL_INTERVAL:
                    last_poll = now
                    self._cancel_requested(mine)
            except Exception:
                log.exception("could not read or stamp this process's jobs")

    def _stamp(self, ids: list[str]) -> None:
        with self.tables.transaction() as tx:
            tx.execute(
                f"UPDATE bondstudio_jobs SET beat = ? WHERE owner = ? AND {_UNFINISHED}",
                (now_text(), self.owner),
            )

    def _cancel_requested(self, ids: list[str]) -> None:
        with self.tables.transaction() as tx:
            rows = tx.all(
                f"SELECT id FROM bondstudio_jobs WHERE owner = ? AND cancel = 1 AND {_UNFINISHED}", (self.owner,)
            )
        for row in rows:
            with self._lock:
                entry = self._mine.get(row["id"])
                first = row["id"] not in self._cancelled
                self._cancelled.add(row["id"])
            if entry is not None and first:
                entry[1]()

    def close(self) -> None:
        self._closed.set()
        self._thread.join(timeout=5)

    # -- any worker's side -----------------------------------------------------------------

    def row(self, job_id: str, kind: str) -> dict[str, Any] | None:
        with self.tables.transaction() as tx:
            return tx.one(
                "SELECT id, kind, owner, client, status, snapshot, result, cancel, beat FROM bondstudio_jobs "
                "WHERE id = ? AND kind = ?",
                (job_id, kind),
            )

    def find(self, job_id: str, kind: str) -> RemoteJob | None:
        """The job of another process, by id and kind; None when there is no row of it."""
        row = self.row(job_id, kind)
        return None if row is None else RemoteJob(self, job_id, kind, row)

    def request_cancel(self, job_id: str, kind: str) -> None:
        with self.tables.transaction() as tx:
            tx.execute("UPDATE bondstudio_jobs SET cancel = 1 WHERE id = ? AND kind = ?", (job_id, kind))

    def unfinished(self, kinds: Iterable[str], client: str | None = None) -> int:
        """Jobs of these kinds waiting or running in any live process (of one client address)."""
        kinds = list(kinds)
        marks = ", ".join("?" for _ in kinds)
        sql = f"SELECT COUNT(*) AS n FROM bondstudio_jobs WHERE kind IN ({marks}) AND {_UNFINISHED} AND beat >= ?"
        params: list[Any] = [*kinds, _ago(STALE_SECONDS)]
        if client is not None:
            sql += " AND client = ?"
            params.append(client)
        with self.tables.transaction() as tx:
            row = tx.one(sql, tuple(params))
        return int(row["n"]) if row else 0


def _snapshot(row: dict[str, Any], result: bool) -> dict[str, Any]:
    snap = json.loads(row["snapshot"])
    if result and row.get("result") is not None:
        snap["result"] = json.loads(row["result"])
    if snap["status"] not in FINISHED and row["beat"] < _ago(STALE_SECONDS):
        return lost(snap)
    return snap


class RemoteJob:
    """A job another process runs, as the routes use their own: ``snapshot()``, ``changes()``."""

    def __init__(self, records: JobRecords, job_id: str, kind: str, row: dict[str, Any]):
        self.records = records
        self.id = job_id
        self.kind = kind
        self._row = row

    @property
    def status(self) -> str:
        return _snapshot(self._row, False)["status"]

    @property
    def finished(self) -> bool:
        return self.status in FINISHED

    def snapshot(self, result: bool = True) -> dict[str, Any]:
        return _snapshot(self._row, result)

    def refresh(self) -> RemoteJob:
        row = self.records.row(self.id, self.kind)
        if row is not None:
            self._row = row
        return self

    async def changes(self, min_interval: float = 0.05) -> AsyncIterator[dict[str, Any]]:
        """Snapshots as the job progresses (from the broker, and from the row when no message
        came for :data:`POLL_INTERVAL` seconds), ending with the finished job from its row,
        result included."""
        async with self.records.broker.subscribe(topic(self.id)) as inbox:
            last: dict[str, Any] | None = None
            read_row = True
            while True:
                if read_row:
                    await asyncio.to_thread(self.refresh)
                    read_row = False
                    snap = self.snapshot(result=False)
                    if snap["status"] in FINISHED:
                        yield self.snapshot()
                        return
                    if snap != last:
                        yield snap
                        last = snap
                try:
                    message = await asyncio.wait_for(inbox.get(), POLL_INTERVAL)
                except TimeoutError:
                    read_row = True
                    continue
                if message.get("status") in FINISHED:  # the row has it, with the result
                    read_row = True
                    continue
                if message != last:
                    yield message
                    last = message
                await asyncio.sleep(min_interval)


__all__ = ["JobRecords", "RemoteJob", "lost", "topic"]
