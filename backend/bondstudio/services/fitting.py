"""Parameter fits of the API: checked up front, then run in the background, one thread each.

A fit is sequential (each step of the optimiser needs the runs before it), so unlike a study it
needs no process pool: a :class:`FitJob` runs :func:`bondstudio.analyses.fitting.fit` in a thread
of its own, on the analysis the request was checked with (every evaluation a re-integration).
The :class:`FitManager` of an app (made on first use, kept with its services like the run
registry, closed with the app) holds the fits: at most ``BONDSTUDIO_MAX_FITS`` run at once and
one more is refused (429 with ``Retry-After``), each within ``BONDSTUDIO_FIT_BUDGET`` seconds in
all and its runs each within the simulation time budget. A cancelled fit stops within one run
(the compiled right-hand side reads its cancel flag) and keeps the best values it had found, as
does one stopped by its budget. Finished fits are kept in memory (the last
:data:`~bondstudio.services.background.KEPT`).
"""

from __future__ import annotations

import logging
import threading
from collections import OrderedDict
from typing import Any

from bondstudio.analyses.fitting import Fit, FitStopped, fit
from bondstudio.core.diagnostics import ModelError
from bondstudio.pipeline.analysis import Analysis
from bondstudio.services.background import FINISHED, BackgroundJob, forget_old
from bondstudio.services.problems import ApiError, Problem, problems_from_diagnostics
from bondstudio.services.shared_jobs import JobRecords, RemoteJob
from bondstudio.services.stopping import StopFlag
from bondstudio.settings import Settings

log = logging.getLogger("bondstudio.services.fitting")


class FitJob(BackgroundJob):
    """One fit: its iteration, cost and evaluations so far, its cancel flag and its best values."""

    def __init__(self, spec: Fit, analysis: Analysis, progress_url: str, client: str | None = None):
        super().__init__(progress_url, client)
        self.spec = spec
        self.analysis = analysis
        self.iteration = 0
        self.cost: float | None = None
        self.evaluations = 0
        #: The best values found by a fit that was stopped (cancelled, or past its budget).
        self.best: dict[str, float] | None = None
        self.cancel = StopFlag()

    def fields(self) -> dict[str, Any]:
        return {"iteration": self.iteration, "cost": self.cost, "evaluations": self.evaluations, "best": self.best}


class FitManager:
    """The fits of one app."""

    def __init__(
        self, settings: Settings, progress_url: str = "/api/fits/{id}/progress", records: JobRecords | None = None
    ):
        self.settings = settings
        self.progress_url = progress_url
        #: With several workers: every worker's fits (``services/shared_jobs.py``); None: this process's only.
        self.records = records
        self.jobs: OrderedDict[str, FitJob] = OrderedDict()
        self._lock = threading.Lock()
        self._closed = False

    def submit(
        self, spec: Fit, analysis: Analysis, client: str | None = None, run: str | None = None, runs: Any = None
    ) -> FitJob:
        """Start a fit in a thread of its own (429 when ``max_fits`` are running already). With
        ``run`` (an id of the client's choosing) the fit is also registered in ``runs``, the app's
        :class:`~bondstudio.services.stopping.RunRegistry`, while it runs, so that ``POST
        /api/runs/{run}/stop`` stops it as ``DELETE /api/fits/{id}`` does (409 when that id is in
        flight already)."""
        with self._lock:
            if self._closed:
                raise ApiError.one(503, "busy", "the server is shutting down", hint="try again in a moment")
            running = sum(not j.finished for j in self.jobs.values())
            if self.records is not None:  # every worker's
                running = self.records.unfinished(["fit"])
            if running >= self.settings.max_fits:
                raise ApiError(
                    429,
                    [
                        Problem(
                            code="busy",
                            message=f"{running} fits are running, the most this server takes at once",
                            hint="wait for one to finish (or cancel one with DELETE /api/fits/{id}), "
                            "or raise BONDSTUDIO_MAX_FITS",
                        )
                    ],
                    headers={"Retry-After": "5"},
                )
            job = FitJob(spec, analysis, self.progress_url, client)
            if run is not None and runs is not None:
                runs.add(run, job.cancel.stop)
                job.on_finish = lambda: runs.remove(run, job.cancel.stop)
            self.jobs[job.id] = job
            forget_old(self.jobs)
        if self.records is not None:  # before the 202: a GET on another worker must find it
            self.records.add(job, "fit", job.cancel.stop)
        threading.Thread(target=self._run, args=(job,), name=f"fit-{job.id}", daemon=True).start()
        return job

    def get(self, fit_id: str) -> FitJob | RemoteJob:
        """The fit of this id; with several workers, another worker's from its record."""
        job = self.jobs.get(fit_id)
        if job is None and self.records is not None:
            remote = self.records.find(fit_id, "fit")
            if remote is not None:
                return remote
        if job is None:
            raise ApiError.one(
                404,
                "not-found",
                f"no fit {fit_id!r} (finished fits are kept for a while only)",
                field="path.id",
                hint="start it again with POST /api/fits",
            )
        return job

    def cancel(self, fit_id: str) -> FitJob | RemoteJob:
        """Stop a fit within one run (it ends ``cancelled`` with the best values it had found)."""
        job = self.get(fit_id)
        if isinstance(job, RemoteJob):  # its worker reads the request within a fraction of a second
            if not job.finished and self.records is not None:
                self.records.request_cancel(fit_id, "fit")
            return job
        job.cancel.stop()
        return job

    def close(self) -> None:
        """Cancel every fit (the app is shutting down)."""
        with self._lock:
            self._closed = True
            jobs = list(self.jobs.values())
        for job in jobs:
            job.cancel.stop()

    def _run(self, job: FitJob) -> None:
        if job.cancel.is_set():
            job.update(status="cancelled")
            return
        job.update(status="running")

        def progress(iteration: int, cost: float, evaluations: int) -> None:
            job.update(iteration=iteration, cost=cost, evaluations=evaluations)

        try:
            result = fit(
                job.spec,
                progress=progress,
                cancel=job.cancel,
                time_budget=self.settings.fit_budget,
                run_budget=self.settings.time_budget,
                analysis=job.analysis,
            )
        except FitStopped as exc:
            if exc.code == "cancelled":
                job.update(status="cancelled", best=exc.best)
            else:
                job.update(status="failed", best=exc.best, problems=[_over(exc, self.settings.fit_budget)])
        except ModelError as exc:  # a run failed (an integrator, a run's time budget) at some values
            job.update(status="failed", problems=problems_from_diagnostics(exc.diagnostics))
        except Exception as exc:  # reported in the fit's status, never lost in a thread
            log.exception("fit %s failed", job.id)
            job.update(
                status="failed",
                problems=[
                    Problem(
                        code="fit-failed", message=f"the fit failed: {exc}", hint="please report it with the request"
                    )
                ],
            )
        else:
            data = result.to_dict()
            job.update(status="done", result=data, cost=data["cost"], evaluations=data["evaluations"])


def _over(exc: FitStopped, budget: float) -> Problem:
    return Problem(
        code=exc.code,
        message=f"{exc}, so it was stopped (the best values it had found are in best)",
        hint="start nearer the answer, fit fewer parameters or fewer points, "
        f"or raise BONDSTUDIO_FIT_BUDGET ({budget:g} s)",
    )


_MANAGER_LOCK = threading.Lock()


def fit_manager(services: Any) -> FitManager:
    """The app's fit manager (made on first use, kept with its services)."""
    with _MANAGER_LOCK:
        manager = services.__dict__.get("fits")
        if manager is None:
            records = getattr(services, "job_records", None)
            manager = services.__dict__["fits"] = FitManager(services.settings, records=records)
        return manager


def close_fits(services: Any) -> None:
    """Cancel the app's fits, if it made any (its lifespan ends)."""
    manager = services.__dict__.pop("fits", None)
    if manager is not None:
        manager.close()


__all__ = ["FINISHED", "FitJob", "FitManager", "close_fits", "fit_manager"]
