"""Stopping work in flight: the runs a client named, and the flag that tells the work why it stops.

A heavy request (``/api/simulate``, ``/api/power``, ``/api/linearize``) may carry ``run``, an id
the client chose (8-64 characters of ``[A-Za-z0-9_-]``; the editor makes a random 128-bit token,
so an id is a capability: whoever knows it may stop the work, and nobody can guess it). While the
work is in flight the id is in the app's :class:`RunRegistry`; ``POST /api/runs/{run}/stop`` calls
the stop it was registered with. An unknown id and one whose work has ended answer the same 404,
whoever asks, so the registry tells nothing about other clients' work.

What "stop" does is the work's own business: a simulation's :class:`StopFlag` is its cancel flag
(the compiled right-hand side and the analysis checkpoints read it), and the run then answers
what it computed so far, marked partial. A later kind of job (a fit) registers its own stop the
same way. The registry is bounded (:data:`MAX_RUNS`) and an entry leaves it when its work ends,
however it ends.
"""

from __future__ import annotations

import re
import threading
from collections.abc import Callable, Iterator
from contextlib import contextmanager

from bondstudio.core import budget
from bondstudio.services.problems import ApiError, Problem

#: What a run id may be: long enough to be unguessable when random, short enough for a path.
RUN_ID_PATTERN = r"^[A-Za-z0-9_-]{8,64}$"
_RUN_ID = re.compile(RUN_ID_PATTERN)

#: Runs in flight the registry holds at most. Heavy HTTP work is bounded by its pool and queue
#: already (tens of requests); this bounds what a client could make the server remember.
MAX_RUNS = 1024

#: The code of work stopped because its client asked (``POST /api/runs/{run}/stop``, a live
#: channel's stop message), beside ``budget.CLIENT_GONE`` and ``budget.ANALYSIS_BUDGET``.
STOPPED = "stopped"


def valid_run_id(run: str) -> bool:
    return bool(_RUN_ID.match(run))


class StopFlag(threading.Event):
    """A work's cancel flag that also says why it was set: ``stopped`` (the client asked) or
    ``client-gone`` (the client left; the default, as a bare ``set()`` says)."""

    def __init__(self) -> None:
        super().__init__()
        self.reason = budget.CLIENT_GONE

    def stop(self) -> None:
        """Set the flag because the client asked the work to stop."""
        if not self.is_set():
            self.reason = STOPPED
        self.set()


def stopped_by_client(flag: threading.Event | None) -> bool:
    """The flag was set by a stop the client asked for (not by the client leaving)."""
    return flag is not None and flag.is_set() and getattr(flag, "reason", None) == STOPPED


def stopped_problem(what: str = "the work") -> Problem:
    """The problem answered when a stop came before anything could be shown (no partial result)."""
    return Problem(
        code=STOPPED,
        field="run",
        message=f"{what} was stopped before it computed anything",
        hint="run it again",
    )


class RunRegistry:
    """The runs in flight by id, each with its stop: thread-safe, bounded, emptied as work ends."""

    def __init__(self, capacity: int = MAX_RUNS):
        self.capacity = capacity
        self._runs: dict[str, Callable[[], None]] = {}
        self._lock = threading.Lock()

    def __len__(self) -> int:
        with self._lock:
            return len(self._runs)

    def __contains__(self, run: object) -> bool:
        with self._lock:
            return run in self._runs

    def add(self, run: str, stop: Callable[[], None]) -> None:
        """Register a run (409 when that id is in flight already, 503 when the registry is full)."""
        with self._lock:
            if run in self._runs:
                raise ApiError(
                    409,
                    [
                        Problem(
                            code="run-in-flight",
                            field="run",
                            message="a run of this id is in flight already",
                            hint="give every run an id of its own (a random token)",
                        )
                    ],
                )
            if len(self._runs) >= self.capacity:
                raise ApiError(
                    503,
                    [
                        Problem(
                            code="busy",
                            message=f"{len(self._runs)} runs are in flight, the most this server tracks",
                            hint="try again in a moment",
                        )
                    ],
                    headers={"Retry-After": "1"},
                )
            self._runs[run] = stop

    def remove(self, run: str, stop: Callable[[], None] | None = None) -> None:
        """Forget a run whose work has ended (only its own entry, when ``stop`` is given)."""
        with self._lock:
            if stop is None or self._runs.get(run) == stop:
                self._runs.pop(run, None)

    @contextmanager
    def tracking(self, run: str | None, stop: Callable[[], None]) -> Iterator[None]:
        """Register ``run`` (nothing when None) for the block's duration."""
        if run is None:
            yield
            return
        self.add(run, stop)
        try:
            yield
        finally:
            self.remove(run, stop)

    def stop(self, run: str) -> bool:
        """Stop the run of this id; False when no such run is in flight."""
        with self._lock:
            stop = self._runs.get(run)
        if stop is None:
            return False
        stop()
        return True


_REGISTRY_LOCK = threading.Lock()


def run_registry(services: object) -> RunRegistry:
    """The app's registry of runs in flight (made on first use, kept with its services)."""
    with _REGISTRY_LOCK:
        registry = services.__dict__.get("runs")
        if registry is None:
            registry = services.__dict__["runs"] = RunRegistry()
        return registry


__all__ = [
    "MAX_RUNS",
    "RUN_ID_PATTERN",
    "STOPPED",
    "RunRegistry",
    "StopFlag",
    "run_registry",
    "stopped_by_client",
    "stopped_problem",
    "valid_run_id",
]
