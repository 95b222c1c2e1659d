"""Parameter studies of the API: checked up front, then run in the background on a process pool.

A :class:`StudyManager` (one per app, made by the study router's lifespan) owns the process pool
(``BONDSTUDIO_STUDY_WORKERS`` processes, started on the first study, kept warm so that each
worker's analysis cache makes later runs re-integrations only) and the studies, each a
:class:`StudyJob` run by :func:`bondstudio.analyses.study.run_study` in a thread of its own.

With ``BONDSTUDIO_DASK_SCHEDULER`` the runs go to that Dask cluster instead (same contract).

Limits: ``BONDSTUDIO_MAX_STUDIES`` studies run at once, as many more wait (``queued``), and a
study beyond that is refused (429, with ``Retry-After``), as is one more from a client address
that has ``BONDSTUDIO_CLIENT_STUDIES`` running or waiting; a grid may have at most
``BONDSTUDIO_MAX_STUDY_RUNS`` points; each run has the simulation time budget and the study
``BONDSTUDIO_STUDY_BUDGET`` seconds in all. A study is stopped (``failed``, the reason in
``detail``) when its first runs all fail, when its first runs all run past the time budget,
when it has used its budget, or when its pace says it would. Finished studies are kept in memory (the last
:data:`~bondstudio.services.background.KEPT`), not in the store: a study is a computation, not a document.
"""

from __future__ import annotations

import logging
import threading
import time
from collections import OrderedDict
from collections.abc import Callable
from concurrent.futures import Executor, Future, ProcessPoolExecutor
from concurrent.futures.process import BrokenProcessPool
from typing import Any, Protocol

from bondstudio.analyses.batches import WorkerPool, first_problem, outcomes, workers_of
from bondstudio.analyses.claims import Claims
from bondstudio.analyses.study import dask_executor, run_study
from bondstudio.services.background import BackgroundJob, forget_old
from bondstudio.services.problems import ApiError, Problem
from bondstudio.services.shared_jobs import JobRecords, RemoteJob
from bondstudio.settings import Settings

log = logging.getLogger("bondstudio.services.jobs")

#: The kinds of study that share the pool and its limits.
STUDY_KINDS = ("grid", "montecarlo")

#: A study whose first this many runs all fail is stopped (every run would fail the same way).
FAIL_FAST = 4

#: A study whose first this many runs all ran past the time budget is stopped: each such run
#: holds a worker for the whole budget (16 runaways held both workers for 89 s; 1,000 would
#: have held them for over an hour).
TIMEOUT_FAIL_FAST = 2


class _Tracked(Executor):
    """The shared pool as one study sees it: keeps the study's futures (each a batch of runs,
    see :mod:`bondstudio.analyses.batches`) so it can cancel them and judge the runs so far."""

    def __init__(self, pool: Executor):
        self.pool = pool
        self.futures: list[Future] = []
        self.cancelled = False
        #: Why the study was given up (it then ends ``failed`` with this problem).
        self.gave_up: Problem | None = None
        self._lock = threading.Lock()

    @property
    def workers(self) -> int:
        """How many runs the pool runs at once (the batches are sized by it)."""
        return workers_of(self.pool)

    @property
    def claims(self) -> Claims | None:
        """The pool's claims (:mod:`bondstudio.analyses.claims`), where its workers claim runs."""
        return getattr(self.pool, "claims", None)

    def submit(self, fn, /, *args, **kwargs) -> Future:
        with self._lock:
            if self.cancelled:  # not even handed to the pool (it may be shutting down)
                future: Future = Future()
                future.cancel()
                future.set_running_or_notify_cancel()  # (so that wait() sees it done)
                return future
        future = self.pool.submit(fn, *args, **kwargs)
        with self._lock:
            self.futures.append(future)
            if self.cancelled:
                future.cancel()
        return future

    def cancel(self) -> None:
        """Cancel the runs that have not started; the running ones finish (each within its budget)."""
        with self._lock:
            self.cancelled = True
            for f in self.futures:
                f.cancel()

    def shutdown(self, wait: bool = True, *, cancel_futures: bool = False) -> None:  # the pool is shared
        pass

    def codes(self) -> list[str | None]:
        """Each run that has finished: its first problem's code, None when it succeeded."""
        with self._lock:
            futures = list(self.futures)
        return outcomes(futures)

    def first_problem(self) -> dict[str, Any] | None:
        with self._lock:
            futures = list(self.futures)
        return first_problem(futures)

    def all_failing(self) -> bool:
        """The first :data:`FAIL_FAST` runs to finish have all failed (and none has succeeded)."""
        if self.cancelled:
            return False
        codes = self.codes()
        return len(codes) >= FAIL_FAST and all(c is not None for c in codes)

    def all_timing_out(self) -> bool:
        """The first :data:`TIMEOUT_FAIL_FAST` runs to finish all ran past the time budget."""
        codes = self.codes()
        return len(codes) >= TIMEOUT_FAIL_FAST and all(c == "time-budget" for c in codes)

    def give_up(self, problem: Problem) -> None:
        if self.gave_up is None:
            self.gave_up = problem
        self.cancel()

    def broken(self) -> bool:
        return any(
            f.done() and not f.cancelled() and isinstance(f.exception(), BrokenProcessPool) for f in self.futures
        )


class Batch(Protocol):
    """What a study job runs: a set of independent runs (a grid's points, Monte Carlo's samples)."""

    def points(self) -> list[dict[str, float]]: ...


#: ``runner(batch, executor, progress)``: runs every point on the executor; its result has ``to_dict()``.
Runner = Callable[[Any, Executor, Callable[[int, int], None]], Any]


class StudyJob(BackgroundJob):
    """One study (a grid, or Monte Carlo's samples): its runs done of total, and what runs it."""

    def __init__(
        self,
        study: Batch,
        progress_url: str,
        client: str | None = None,
        runner: Runner | None = None,
        kind: str = "grid",
    ):
        super().__init__(progress_url, client, id_length=16)
        self.study = study
        #: What runs it (``run_study`` for a grid, ``run_montecarlo`` for drawn samples), and its kind.
        self.runner: Runner = runner or run_study  # type: ignore[assignment]
        self.kind = kind
        self.done = 0
        self.total = len(study.points())
        self.executor: _Tracked | None = None
        self.cancel_requested = False

    def fields(self) -> dict[str, Any]:
        return {"done": self.done, "total": self.total}


class StudyManager:
    """The studies of one app and the process pool they run on."""

    def __init__(
        self, settings: Settings, progress_url: str = "/api/studies/{id}/progress", records: JobRecords | None = None
    ):
        self.settings = settings
        self.progress_url = progress_url
        #: With several workers: every worker's studies (``services/shared_jobs.py``); None: this process's only.
        self.records = records
        self.jobs: OrderedDict[str, StudyJob] = OrderedDict()
        self._lock = threading.Lock()
        self._slots = threading.BoundedSemaphore(settings.max_studies)
        self._pool: Executor | None = None
        self._closed = False

    # -- the pool --------------------------------------------------------------------------

    def pool(self) -> Executor:
        """The executor of every study: the process pool, or the Dask cluster when one is set."""
        with self._lock:
            if self._pool is None and self.settings.dask_scheduler:
                try:
                    self._pool = dask_executor(self.settings.dask_scheduler)
                except ImportError:
                    raise RuntimeError(
                        "BONDSTUDIO_DASK_SCHEDULER is set but dask[distributed] is not installed"
                    ) from None
            elif self._pool is None:
                self._pool = WorkerPool(self.settings.study_workers)
            return self._pool

    def _reset_pool(self, broken: Executor) -> None:
        with self._lock:
            if self._pool is broken:
                self._pool = None
        broken.shutdown(wait=False, cancel_futures=True)

    # -- studies ---------------------------------------------------------------------------

    def submit(
        self,
        study: Batch,
        client: str | None = None,
        runner: Runner | None = None,
        kind: str = "grid",
        progress_url: str | None = None,
    ) -> StudyJob:
        """Start a study in the background (429 when as many as may wait are waiting, or when the
        client address has as many running or waiting as one client may). A grid by default;
        Monte Carlo passes its ``runner``, ``kind`` and progress address: every kind shares the
        pool, the limits and the budget."""
        with self._lock:
            if self._closed:
                raise ApiError.one(503, "busy", "the server is shutting down", hint="try again in a moment")
            unfinished = sum(not j.finished for j in self.jobs.values())
            if self.records is not None:  # every worker's (this one's are among them)
                unfinished = self.records.unfinished(STUDY_KINDS)
            if unfinished >= 2 * self.settings.max_studies:
                raise ApiError(
                    429,
                    [
                        Problem(
                            code="busy",
                            message=f"{unfinished} studies are running or waiting, the most this server takes",
                            hint="wait for one to finish (or cancel one), or raise BONDSTUDIO_MAX_STUDIES",
                        )
                    ],
                    headers={"Retry-After": "5"},
                )
            mine = sum(not j.finished and j.client == client for j in self.jobs.values())
            if self.records is not None and client is not None:
                mine = self.records.unfinished(STUDY_KINDS, client)
            if client is not None and mine >= self.settings.client_studies:
                raise ApiError(
                    429,
                    [
                        Problem(
                            code="client-limit",
                            message=f"you have {mine} studies running or waiting, the most one client may",
                            hint="wait for one to finish (or cancel one with DELETE /api/studies/{id}), "
                            "or raise BONDSTUDIO_CLIENT_STUDIES",
                        )
                    ],
                    headers={"Retry-After": "5"},
                )
            job = StudyJob(study, progress_url or self.progress_url, client, runner, kind)
            self.jobs[job.id] = job
            forget_old(self.jobs)
        if self.records is not None:  # before the 202: a GET on another worker must find it
            self.records.add(job, kind, lambda: self._cancel_own(job))
        threading.Thread(target=self._run, args=(job,), name=f"study-{job.id}", daemon=True).start()
        return job

    def get(self, study_id: str, kind: str = "grid") -> StudyJob | RemoteJob:
        """The study of this id and kind (404 otherwise: a Monte Carlo id is not a grid's); with
        several workers, another worker's from its record."""
        job = self.jobs.get(study_id)
        if (job is None or job.kind != kind) and self.records is not None:
            remote = self.records.find(study_id, kind)
            if remote is not None:
                return remote
        if job is None or job.kind != kind:
            raise ApiError.one(
                404,
                "not-found",
                f"no study {study_id!r} (finished studies are kept for a while only)",
                field="path.id",
                hint="start it again (POST /api/studies, or /api/montecarlo for a Monte Carlo study)",
            )
        return job

    def cancel(self, study_id: str, kind: str = "grid") -> StudyJob | RemoteJob:
        job = self.get(study_id, kind)
        if isinstance(job, RemoteJob):  # its worker reads the request within a fraction of a second
            if not job.finished and self.records is not None:
                self.records.request_cancel(study_id, kind)
            return job
        self._cancel_own(job)
        return job

    def _cancel_own(self, job: StudyJob) -> None:
        with job._lock:
            job.cancel_requested = True
            executor = job.executor
        if executor is not None:
            executor.cancel()
        if job.status == "queued":
            job.update(status="cancelled")

    def close(self) -> None:
        """Cancel every study and stop the pool (the app is shutting down)."""
        with self._lock:
            self._closed = True
            jobs = list(self.jobs.values())
            pool, self._pool = self._pool, None
        for job in jobs:
            if not job.finished:
                self._cancel_own(job)
        if isinstance(pool, ProcessPoolExecutor):
            pool.shutdown(wait=True, cancel_futures=True)
        elif pool is not None:  # a Dask cluster's executor: drop our runs, leave the cluster
            pool.shutdown(wait=False)
            client = getattr(pool, "_client", None)  # distributed's ClientExecutor keeps its Client there
            if client is not None:
                client.close()

    def _run(self, job: StudyJob) -> None:
        while not self._slots.acquire(timeout=0.5):
            if job.cancel_requested or self._closed:
                if not job.finished:
                    job.update(status="cancelled")
                return
        try:
            if job.cancel_requested or job.finished:
                if not job.finished:
                    job.update(status="cancelled")
                return
            pool = self.pool()
            executor = _Tracked(pool)
            with job._lock:
                job.executor = executor
                executor.cancelled = job.cancel_requested  # a cancel that came just now
            job.update(status="running")

            pace = _Pace(self.settings.study_budget, executor.workers)

            def progress(done: int, total: int) -> None:
                job.update(done=done)
                if executor.cancelled:
                    return
                if executor.all_timing_out():
                    executor.give_up(_timing_out(self.settings.time_budget))
                elif executor.all_failing():
                    executor.give_up(_failing(executor))
                else:
                    over = pace.verdict(done, total)
                    if over is not None:
                        executor.give_up(over)

            try:
                result = job.runner(job.study, executor, progress)
            except BrokenProcessPool:
                self._reset_pool(pool)
                job.update(status="failed", problems=[_lost()])
                return
            if executor.broken():
                self._reset_pool(pool)
                job.update(status="failed", problems=[_lost()])
                return
            data = result.to_dict()
            if executor.gave_up is not None:
                job.update(status="failed", result=data, problems=[executor.gave_up])
            elif executor.cancelled:
                job.update(status="cancelled", result=data)
            else:
                job.update(status="done", result=data)
        except Exception as exc:  # reported in the study's status, never lost in a thread
            log.exception("study %s failed", job.id)
            job.update(
                status="failed",
                problems=[
                    Problem(
                        code="study-failed",
                        message=f"the study failed: {exc}",
                        hint="please report it with the request",
                    )
                ],
            )
        finally:
            self._slots.release()


class _Pace:
    """Whether a running study is within its budget, or on a pace to go past it."""

    def __init__(self, budget: float, workers: int):
        self.budget = budget
        self.workers = max(1, workers)
        self.start = time.perf_counter()
        self.first: float | None = None  # when the first batch came back (the pool is warm)
        self.first_done = 0  # and the runs it brought

    def verdict(self, done: int, total: int) -> Problem | None:
        """A ``study-budget`` problem when the study has used its budget, or when (a round of
        runs after the pool warmed up) its pace projects it past the budget; else None."""
        now = time.perf_counter()
        elapsed = now - self.start
        if self.first is None:
            self.first, self.first_done = now, done
        if elapsed > self.budget:
            return _over(f"the study used its budget of {self.budget:g} s after {done} of {total} runs")
        if done - self.first_done >= self.workers and done < total:  # runs come back in batches
            per_run = (now - self.first) / (done - self.first_done)
            projected = elapsed + per_run * (total - done)
            if projected > self.budget:
                return _over(
                    f"at its pace ({done} of {total} runs in {elapsed:.1f} s) the study would take "
                    f"about {projected:.0f} s, more than its budget of {self.budget:g} s"
                )
        return None


def _over(message: str) -> Problem:
    return Problem(
        code="study-budget",
        message=f"{message}, so it was stopped",
        hint="use fewer points, a shorter t_end or fewer output points, or raise BONDSTUDIO_STUDY_BUDGET",
    )


def _timing_out(time_budget: float) -> Problem:
    return Problem(
        code="runs-over-budget",
        message=f"the first {TIMEOUT_FAIL_FAST} runs each ran past the time budget of {time_budget:g} s, "
        "so the study was stopped (every run would hold a worker as long)",
        hint="try one run with POST /api/simulate: shorten t_end, loosen the tolerances or choose a "
        "stiff method (LSODA, Radau, BDF)",
    )


def _failing(executor: _Tracked) -> Problem:
    first = executor.first_problem() or {}
    message = first.get("message") or "see result.failures"
    hint = first.get("hint")
    return Problem(
        code="runs-failing",
        message=f"the first {FAIL_FAST} runs all failed, so the study was stopped: {message}",
        hint=hint or "try one run with POST /api/simulate at those parameters",
    )


def _lost() -> Problem:
    return Problem(
        code="workers-lost",
        message="a worker process of the study pool died (out of memory?)",
        hint="run a smaller study, or fewer points per run; the pool has been restarted",
    )
