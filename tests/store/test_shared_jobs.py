"""The job records of several workers (services/shared_jobs.py), two "workers" in one test: two
JobRecords on one store (SQLite, then PostgreSQL), each with its own in-process broker, so
everything the other sees comes from the database."""

from __future__ import annotations

import time

import pytest

from bondstudio.services import shared_jobs
from bondstudio.services.background import BackgroundJob
from bondstudio.services.broker import Broker
from bondstudio.services.shared_jobs import JobRecords
from bondstudio.store import open_store


class CountJob(BackgroundJob):
    def __init__(self, client: str | None = None):
        super().__init__("/api/x/{id}/progress", client)
        self.done = 0

    def fields(self) -> dict:
        return {"done": self.done}


@pytest.fixture
def two(store_url):
    store = open_store(store_url)
    owner, other = JobRecords(store.tables, Broker()), JobRecords(store.tables, Broker())
    yield owner, other
    owner.close()
    other.close()
    store.close()


def _until(what, timeout: float = 10.0):
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        value = what()
        if value:
            return value
        time.sleep(0.02)
    raise AssertionError("not within the time")


def test_the_other_worker_reads_the_job_its_progress_and_its_result(two):
    owner, other = two
    job = CountJob("10.0.0.1")
    owner.add(job, "grid", lambda: None)
    seen = other.find(job.id, "grid")
    assert seen is not None and seen.snapshot()["status"] == "queued"
    assert other.find(job.id, "montecarlo") is None  # by kind
    job.update(status="running", done=3)
    _until(lambda: other.find(job.id, "grid").snapshot()["done"] == 3)  # type: ignore[union-attr]
    assert other.unfinished(["grid"]) == 1 and other.unfinished(["grid"], "10.0.0.1") == 1
    assert other.unfinished(["grid"], "10.0.0.2") == 0 and other.unfinished(["fit"]) == 0
    job.update(status="done", done=5, result={"values": [1.0, 2.0]})
    # written at once on finishing: no waiting for the next turn
    snap = other.find(job.id, "grid").snapshot()  # type: ignore[union-attr]
    assert snap["status"] == "done" and snap["result"] == {"values": [1.0, 2.0]} and snap["done"] == 5
    assert other.find(job.id, "grid").snapshot(result=False)["result"] is None  # type: ignore[union-attr]
    assert other.unfinished(["grid"]) == 0


def test_a_cancel_asked_on_the_other_worker_reaches_the_owner_once(two):
    owner, other = two
    job = CountJob()
    calls = []
    owner.add(job, "fit", lambda: calls.append(1))
    job.update(status="running")
    other.request_cancel(job.id, "fit")
    _until(lambda: calls)
    time.sleep(3 * shared_jobs.POLL_INTERVAL)
    assert calls == [1]
    job.update(status="cancelled")


def test_a_job_whose_owner_stopped_stamping_is_lost(two, monkeypatch):
    owner, other = two
    job = CountJob("10.0.0.1")
    owner.add(job, "grid", lambda: None)
    job.update(status="running")
    owner.close()  # the owner's thread stops: no more stamps, as when its process is killed
    monkeypatch.setattr(shared_jobs, "STALE_SECONDS", 0.5)
    time.sleep(0.7)
    snap = other.find(job.id, "grid").snapshot()  # type: ignore[union-attr]
    assert snap["status"] == "failed" and snap["detail"][0]["code"] == "worker-lost"
    assert other.unfinished(["grid"]) == 0 and other.unfinished(["grid"], "10.0.0.1") == 0


def test_a_live_owner_keeps_its_running_job_fresh(two, monkeypatch):
    owner, other = two
    monkeypatch.setattr(shared_jobs, "BEAT_INTERVAL", 0.1)
    monkeypatch.setattr(shared_jobs, "STALE_SECONDS", 1.0)
    job = CountJob()
    owner.add(job, "grid", lambda: None)
    job.update(status="running")
    time.sleep(1.5)  # no change of the job itself for longer than STALE_SECONDS
    assert other.find(job.id, "grid").snapshot()["status"] == "running"  # type: ignore[union-attr]
    job.update(status="done")
