"""Each distinct simulation computed once: identical runs in flight share one, recent ones are kept.

Thirty students following a teacher ask for the same run at every slider move: the same model,
the same parameter values, the same settings. Without this memo each asked the server to simulate
(30 students at 10 moves a second: 300 runs a second where one process holds about 64). Here a
run's :func:`run_key` names what its answer depends on (the model's topology key, its parameter
numbers and simulation settings, the request's overrides and settings, energy or not); the first
request of a key computes it (the *leader*), requests of the same key arriving meanwhile wait for
it (*followers*), and the finished result is kept in a byte-bounded LRU
(:class:`~bondstudio.pipeline.sized_cache.SizedCache`, ``BONDSTUDIO_SIMULATION_MEMO_MB``; 0 turns
the memo off). The series a request answers are not in the key: the memo keeps the whole
``Result`` and each request picks its series afterwards (``result_data``).

Stopping: the run's cancel flag is set only when *every* waiter's own flag is set (its client
left or asked to stop), so one student's Stop does not stop the run the others wait for. A
follower whose flag is set leaves at once (422 ``stopped`` / ``client-gone``); the leader's thread
is the one computing, so the leader's client gets the whole result when others still wait. A
stopped (partial) result is never kept, nor handed to a waiter whose own flag is not set: that
waiter runs it again. Errors are handed to the waiters of that flight (same request, same
answer) and never kept.

Per process: with ``bondstudio serve --workers N`` each process computes a run once.
"""

from __future__ import annotations

import hashlib
import threading
from collections.abc import Callable
from typing import Any

import orjson

from bondstudio.core import budget
from bondstudio.core.budget import Deadline
from bondstudio.model import ModelDocument
from bondstudio.pipeline.analysis import topology_key
from bondstudio.pipeline.sized_cache import SizedCache
from bondstudio.services.container import Services
from bondstudio.services.problems import ApiError, Problem
from bondstudio.services.stopping import STOPPED, stopped_by_client, stopped_problem
from bondstudio.solving.result import Result

#: How often a follower looks at its own flag while it waits (seconds).
FOLLOWER_POLL = 0.05


def run_key(doc: ModelDocument, options: dict[str, Any]) -> str:
    """What a run's result depends on: the topology key (elements, bonds, expressions, data
    sets' digests), the model's parameter numbers and simulation settings, and ``options`` (the
    request's parameter overrides, settings and energy flag, as JSON)."""
    numbers = {n: p.value for n, p in doc.parameters.items() if not isinstance(p.value, str)}
    data = {
        "topology": topology_key(doc),
        "numbers": numbers,
        "simulation": doc.simulation.model_dump(mode="json"),
        "options": options,
    }
    return hashlib.sha256(
        orjson.dumps(data, option=orjson.OPT_SORT_KEYS | orjson.OPT_NON_STR_KEYS, default=repr)
    ).hexdigest()


def result_bytes(result: Result) -> int:
    """An estimate of the bytes a result holds (its arrays, plus a little per series)."""
    return int(result.t.nbytes) + sum(int(v.nbytes) + 200 for v in result.series.values()) + 2_000


def _partial(result: Result) -> bool:
    return bool(result.stats.get("partial", False))


class _RunFlag(threading.Event):
    """The flight's cancel flag: set once every waiter's own flag is set (read by the run's
    deadline at each right-hand-side call: ``all`` stops at the first waiter still there)."""

    def __init__(self) -> None:
        super().__init__()
        self.waiters: list[threading.Event] = []

    def is_set(self) -> bool:
        return super().is_set() or (bool(self.waiters) and all(w.is_set() for w in self.waiters))

    @property
    def reason(self) -> str:
        """``stopped`` when a waiter asked to stop (the run answers partial), else client-gone."""
        return STOPPED if any(stopped_by_client(w) for w in self.waiters) else budget.CLIENT_GONE


class _Flight:
    def __init__(self) -> None:
        self.done = threading.Event()
        self.flag = _RunFlag()
        self.result: Result | None = None
        self.error: BaseException | None = None


class SimulationMemo:
    """Single-flight runs by key and the recent results (``max_bytes``; 0: off, every call runs)."""

    def __init__(self, max_bytes: int):
        self.results: SizedCache[Result] = SizedCache(max_bytes)
        self._flights: dict[str, _Flight] = {}
        self._lock = threading.Lock()
        #: Runs computed (not answered from the memo or a flight), for tests and the benchmark.
        self.computed = 0
        self.shared = 0

    @property
    def enabled(self) -> bool:
        return self.results.max_bytes > 0

    def run(self, key: str, compute: Callable[[], Result]) -> Result:
        """The result of ``key``: kept, from the identical run in flight, or ``compute()``d here
        (within the flight's deadline, whose cancel flag is set only once every waiter's is)."""
        if not self.enabled:
            self.computed += 1
            return compute()
        mine = budget.current()
        own = mine.cancel if mine is not None else threading.Event()
        while True:
            kept = self.results.get(key)
            if kept is not None:
                self.shared += 1
                return kept
            with self._lock:
                flight = self._flights.get(key)
                leader = flight is None
                if flight is None:
                    flight = self._flights[key] = _Flight()
                flight.flag.waiters.append(own)
            if leader:
                return self._lead(key, flight, compute)
            outcome = self._follow(flight, own)
            if outcome is not None:
                self.shared += 1
                return outcome

    def _lead(self, key: str, flight: _Flight, compute: Callable[[], Result]) -> Result:
        try:
            with budget.working_within(Deadline(float("inf"), flight.flag)):
                self.computed += 1
                result = flight.result = compute()
            if not _partial(result):
                self.results.put(key, result, result_bytes(result))
            return result
        except BaseException as exc:
            flight.error = exc
            raise
        finally:
            with self._lock:
                self._flights.pop(key, None)
            flight.done.set()

    def _follow(self, flight: _Flight, own: threading.Event) -> Result | None:
        """The flight's result, or None when it ended partial (run it again); raises its error,
        or 422 when this waiter's own flag is set first."""
        while not flight.done.wait(FOLLOWER_POLL):
            if own.is_set():
                if stopped_by_client(own):
                    raise ApiError(422, [stopped_problem("the simulation")])
                raise ApiError(
                    422, [Problem(code=budget.CLIENT_GONE, message="the client has gone; the work was stopped")]
                )
        if flight.error is not None:
            raise flight.error
        result = flight.result
        if result is None or _partial(result):
            if own.is_set():  # (this waiter stopped too: the partial result is its answer)
                return result
            return None
        return result


_MEMO_LOCK = threading.Lock()


def simulation_memo(services: Services) -> SimulationMemo:
    """The app's memo (made on first use, sized by ``settings.simulation_memo_mb``)."""
    with _MEMO_LOCK:
        memo = services.__dict__.get("simulation_memo")
        if memo is None:
            megabytes = services.settings.simulation_memo_mb
            memo = services.__dict__["simulation_memo"] = SimulationMemo(int(megabytes * 1e6))
        return memo
