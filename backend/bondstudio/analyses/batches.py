"""The runs of a study in batches on workers (a process pool, a Dask cluster, or this process).

A parameter study or a Monte Carlo study is many runs of one document that differ only in some
parameters. Sent to the workers one run at a time, each run carried the document, parsed it again,
looked up its analysis by hashing it and came back alone through the pool: on the string tube the
busiest of two workers used 0.6-0.7x the CPU of all the runs one after another, where 0.5x is
the most two can share. Here a worker gets the document once per batch with a key (its hash),
keeps the parsed document per key and looks up its analysis (the compiled system, cached per
topology) once per batch, not once per run, and is otherwise sent only the batch's parameter
vectors; it sends back one :class:`BatchOutcome`: the indices it ran, their values as one numpy
array (only what the study keeps: a measure's number, Monte Carlo's output series) and each
failed run's own problem.

A batch is about ``n / workers`` runs (at most :data:`MAX_BATCH`): one batch per worker, every so
many points of the grid rather than neighbouring ones, so that the workers' batches cost about the
same where the runs' cost changes along the grid. Each batch more is a round trip through the
pool, and on a machine whose cores the workers keep busy the caller's part of it (reading a result,
sending the next batch) takes its time from a worker: two batches per worker made a 40-run
string-tube study 0.65x the runs one after another, one per worker 0.56x. A batch hands back what
it ran after :data:`SLICE` seconds: the rest is sent again, so progress still moves, a stopped
study stops within about that time plus one run, and a run past the time budget does not make the
batch's other runs wait behind it. At most ``workers + 1`` batches are in flight, so a stop finds
the others not yet started. On a :class:`WorkerPool` the workers do not keep fixed
shares: each is sent the whole study once and claims its runs one at a time
(:mod:`bondstudio.analyses.claims`), so a fast worker does not wait for a slow one; a stop closes
the claims and the workers stop after the run they are on. Results are placed by index: the values
are the same, to the float, whichever executor ran them and in whatever order.
"""

from __future__ import annotations

import hashlib
import json
import math
import multiprocessing
import time
from collections import OrderedDict, deque
from collections.abc import Callable, Sequence
from concurrent.futures import FIRST_COMPLETED, CancelledError, Executor, Future, ProcessPoolExecutor, wait
from dataclasses import dataclass, field
from typing import Any, Protocol

import numpy as np

from bondstudio.analyses import claims
from bondstudio.analyses.claims import Claims, Ticket
from bondstudio.model.document import ModelDocument
from bondstudio.pipeline import native
from bondstudio.pipeline.analysis import Analysis, analyze, topology_key

#: Seconds a batch runs before it hands back what it ran (the rest is sent again).
SLICE = 0.5
#: Runs in one batch at most.
MAX_BATCH = 64
#: Seconds between looks at the batches in flight when none has come back (a cancelled one).
WAKE = 0.25
#: The same on a claiming pool, where a look also finds a stopped study (whose claims it closes).
CLAIMS_WAKE = 0.05
#: Documents a worker keeps parsed, the most recent ones.
KEPT_DOCUMENTS = 8
#: What the fork server of a pool (:class:`WorkerPool`) imports once, so that each worker starts
#: with it: the engine, and numba, which compiles each topology's native code. Imported in each
#: worker during its first batch instead, numba's import (about half a second) held the GIL beside
#: the batch's runs. A module that is not installed is skipped.
WORKER_PRELOAD = ("bondstudio.analyses.study", "bondstudio.analyses.montecarlo", "numba")


class RunKind(Protocol):
    """What each run of a batch does (picklable: it goes to the workers).

    ``run`` answers the run's value (an array of the same shape for every run) and its output
    times (or None when the study does not keep them); ``problem`` turns a run's failure into
    its diagnostics (dicts, as the study reports them)."""

    @property
    def energy(self) -> bool: ...

    def run(
        self, doc: ModelDocument, analysis: Analysis, parameters: dict[str, float]
    ) -> tuple[np.ndarray, np.ndarray | None]: ...

    def problem(self, exc: Exception) -> list[dict[str, Any]]: ...


@dataclass
class BatchOutcome:
    """What a worker sends back for one batch."""

    #: The indices of the runs it ran, in the order it ran them, and each one's first problem code
    #: (None for a run that succeeded).
    ran: list[int] = field(default_factory=list)
    codes: list[str | None] = field(default_factory=list)
    #: The runs that succeeded and their values, stacked (shape ``(len(ok), *value shape)``).
    ok: list[int] = field(default_factory=list)
    values: np.ndarray | None = None
    #: The runs that failed, each with its own diagnostics.
    failures: list[tuple[int, list[dict[str, Any]]]] = field(default_factory=list)
    #: The runs it did not reach within its slice (sent again).
    rest: list[int] = field(default_factory=list)
    #: A batch of claims that ended with its slice while runs were left to claim (sent again).
    more: bool = False
    #: The output times of the first run that kept them.
    t: np.ndarray | None = None


@dataclass
class Collected:
    """Every run's value or problem, by index."""

    values: dict[int, np.ndarray] = field(default_factory=dict)
    failures: dict[int, list[dict[str, Any]]] = field(default_factory=dict)
    t: np.ndarray | None = None


def document_text(doc_json: dict[str, Any]) -> tuple[str, str]:
    """The document as a batch carries it: the key a worker keeps it under (the hash of its text)
    and its JSON text. A string costs next to nothing to pickle, where the document's dict took
    a quarter of a millisecond for every batch, on the way to the workers' first runs."""
    text = json.dumps(doc_json, separators=(",", ":"), allow_nan=False)
    return hashlib.sha256(text.encode()).hexdigest(), text


# -- on the worker -----------------------------------------------------------------------------

#: key -> the parsed document and its topology key (this process's own; its analysis is in the
#: analysis cache, which bounds what it keeps: a batch looks it up once for all its runs).
_KEPT: OrderedDict[str, tuple[ModelDocument, str]] = OrderedDict()


def _prepared(key: str, doc_text: str, energy: bool) -> tuple[ModelDocument, Analysis]:
    """The document of this key, parsed once per process, and its (cached) analysis."""
    from bondstudio.model.load import parse_document

    kept = _KEPT.get(key)
    if kept is None:
        doc = parse_document(json.loads(doc_text))
        kept = _KEPT[key] = (doc, topology_key(doc))
        while len(_KEPT) > KEPT_DOCUMENTS:
            _KEPT.popitem(last=False)
    _KEPT.move_to_end(key)
    doc, topology = kept
    return doc, analyze(doc, energy=energy, topology=topology)


def run_batch(
    kind: RunKind,
    key: str,
    doc_text: str,
    names: list[str],
    rows: np.ndarray,
    indices: list[int],
    slice_seconds: float | None = None,
    ticket: Ticket | None = None,
) -> BatchOutcome:
    """Run the batch's runs (row ``k`` of ``rows`` gives run ``indices[k]`` its parameters
    ``names``) until all ran or ``slice_seconds`` (:data:`SLICE`) have passed (top-level, for
    pools and Dask). With a ``ticket`` the rows are the whole study's and the batch runs the
    positions it claims, one at a time, until none is left (on a :class:`WorkerPool`)."""
    slice_seconds = SLICE if slice_seconds is None else slice_seconds
    out = BatchOutcome()

    def next_position(k: int) -> int | None:
        if ticket is not None:
            return claims.take(ticket)
        return k if k < len(indices) else None

    try:
        doc, analysis = _prepared(key, doc_text, kind.energy)
    except Exception as exc:  # every run would fail alike: each is reported so
        problem = kind.problem(exc)
        while (position := next_position(len(out.ran))) is not None:
            out.ran.append(indices[position])
        out.codes = [_code(problem)] * len(out.ran)
        out.failures = [(i, problem) for i in out.ran]
        return out
    if len(indices) > 1 and analysis.compiled is not None:
        # a batch is many runs of one topology: its native code is compiled (in the background)
        # from the first run on, not from its third as for a slider's runs
        native.start(analysis.compiled)
    start = time.perf_counter()
    values: list[np.ndarray] = []
    while True:
        if out.ran and time.perf_counter() - start > slice_seconds:
            if ticket is None:
                out.rest = list(indices[len(out.ran) :])
            else:
                out.more = claims.remaining(ticket)
            break
        k = next_position(len(out.ran))
        if k is None:
            break
        i = indices[k]
        parameters = dict(zip(names, rows[k].tolist(), strict=True))
        try:
            value, t = kind.run(doc, analysis, parameters)
        except Exception as exc:  # the run's own problem, not the batch's
            problem = kind.problem(exc)
            out.failures.append((i, problem))
            out.codes.append(_code(problem))
        else:
            values.append(np.asarray(value, dtype=float))
            out.ok.append(i)
            out.codes.append(None)
            if out.t is None and t is not None:
                out.t = np.asarray(t, dtype=float)
        out.ran.append(i)
    if values:
        out.values = np.stack(values)
    return out


def _code(problem: list[dict[str, Any]]) -> str:
    return str(problem[0].get("code", "run-failed")) if problem else "run-failed"


# -- on the caller -----------------------------------------------------------------------------


class WorkerPool(ProcessPoolExecutor):
    """A pool of ``workers`` processes for batches, whose workers claim a study's runs one at a
    time (:attr:`claims`; ``initializer``: run in each as it starts). They start from a fork
    server, a clean process with :data:`WORKER_PRELOAD` imported, not from a fork of the caller
    (a threaded server)."""

    def __init__(self, workers: int, initializer: Callable[[], object] | None = None):
        ctx = multiprocessing.get_context("forkserver")
        ctx.set_forkserver_preload(list(WORKER_PRELOAD))
        self.claims = Claims(ctx)
        super().__init__(
            max_workers=workers,
            mp_context=ctx,
            initializer=claims.attach,
            initargs=(self.claims.lock, self.claims.cells, initializer),
        )


def workers_of(executor: Executor) -> int:
    """How many runs the executor runs at once (a study's ``workers``, a process pool's
    processes, a Dask cluster's threads; 1 when it does not say)."""
    n = getattr(executor, "workers", None)
    if n is None:
        n = getattr(executor, "_max_workers", None)  # ProcessPoolExecutor
    if n is None:
        client = getattr(executor, "_client", None)  # distributed's ClientExecutor
        try:
            n = sum(client.nthreads().values()) if client is not None else None
        except Exception:  # a cluster that does not answer: batches as for one worker
            n = None
    return max(1, int(n or 1))


def batch_size(runs: int, workers: int) -> int:
    """Runs per batch: one batch per worker, at most :data:`MAX_BATCH`."""
    return max(1, min(MAX_BATCH, math.ceil(runs / workers)))


def run_batches(
    kind: RunKind,
    doc_json: dict[str, Any],
    points: Sequence[dict[str, float]],
    executor: Executor,
    progress: Callable[[int, int], None] | None = None,
) -> Collected:
    """Run every point on the executor in batches; ``progress(done, total)`` after each batch.

    A batch that comes back cancelled (the study was stopped) ends the sending: the runs not yet
    run are neither values nor failures. A batch that failed as a whole (a worker lost) has each
    of its runs fail with that problem."""
    got = Collected()
    total = len(points)
    if not total:
        return got
    names = list(points[0])
    if any(list(p) != names for p in points):
        raise ValueError("every point of a study sets the same parameters")
    matrix = np.array([[float(p[n]) for n in names] for p in points], dtype=float).reshape(total, len(names))
    key, text = document_text(doc_json)
    workers = workers_of(executor)
    pool_claims = getattr(executor, "claims", None)
    if isinstance(pool_claims, Claims) and (ticket := pool_claims.open(total)) is not None:
        try:
            return _run_claimed(kind, (key, text, names, matrix), executor, workers, (pool_claims, ticket), progress)
        finally:
            pool_claims.close(ticket)  # (already, after a stop)
    count = math.ceil(total / batch_size(total, workers))
    # batch k holds the points k, k + count, k + 2 count ...: along a grid a run's cost changes (a
    # stiffer spring takes more steps), and batches of neighbouring points left the worker with
    # the dear end of it running alone at the end
    pending: deque[list[int]] = deque(list(range(k, total, count)) for k in range(count))
    inflight: dict[Future, list[int]] = {}
    done = 0
    stopped = False
    while pending or inflight:
        while pending and not stopped and len(inflight) < workers + 1:
            indices = pending.popleft()
            future = executor.submit(run_batch, kind, key, text, names, matrix[indices], indices)
            inflight[future] = indices
        if not inflight:
            break
        finished, _ = wait(list(inflight), timeout=WAKE, return_when=FIRST_COMPLETED)
        # (a future cancelled before its pool took it counts as done only once the pool drops it)
        finished |= {f for f in inflight if f.cancelled()}
        for future in sorted(finished, key=lambda f: inflight[f][0]):
            indices = inflight.pop(future)
            if future.cancelled():
                stopped = True
                continue
            try:
                outcome: BatchOutcome = future.result()
            except CancelledError:
                stopped = True
                continue
            except Exception as exc:  # the batch as a whole (a worker lost): each of its runs failed
                problem = kind.problem(exc)
                got.failures.update((i, problem) for i in indices)
                done += len(indices)
            else:
                done += _merge(got, outcome)
                if outcome.rest and not stopped:
                    pending.appendleft(outcome.rest)
            if progress:
                progress(done, total)
    return got


def _run_claimed(
    kind: RunKind,
    study: tuple[str, str, list[str], np.ndarray],
    executor: Executor,
    workers: int,
    claimed: tuple[Claims, Ticket],
    progress: Callable[[int, int], None] | None,
) -> Collected:
    """``run_batches`` on a pool whose workers claim the runs: a batch of the whole study per
    worker, each sent again while its slice ends with runs left to claim. An executor that says it
    was ``cancelled`` (a stopped study's) has the claims closed: the workers stop after their run."""
    got = Collected()
    pool_claims, ticket = claimed
    indices = list(range(ticket.total))
    inflight: set[Future] = set()
    done = 0
    stopped = False
    lost: list[dict[str, Any]] | None = None

    def send() -> None:
        inflight.add(executor.submit(run_batch, kind, *study, indices, None, ticket))

    def stop() -> None:
        nonlocal stopped
        stopped = True
        pool_claims.close(ticket)

    for _ in range(workers):
        send()
    while inflight:
        finished, _ = wait(list(inflight), timeout=CLAIMS_WAKE, return_when=FIRST_COMPLETED)
        finished |= {f for f in inflight if f.cancelled()}
        if not stopped and getattr(executor, "cancelled", False) is True:
            stop()
        for future in finished:
            inflight.discard(future)
            if future.cancelled():
                stop()
                continue
            try:
                outcome: BatchOutcome = future.result()
            except CancelledError:
                stop()
                continue
            except Exception as exc:  # a worker lost: the runs it had claimed fail (below)
                lost = kind.problem(exc)
            else:
                done += _merge(got, outcome)
                if outcome.more and not stopped:
                    send()
            if progress:
                progress(done, ticket.total)
    if lost is not None:  # the runs claimed by the batch that was lost: neither value nor failure
        missing = [i for i in indices if i not in got.values and i not in got.failures]
        got.failures.update((i, lost) for i in missing)
        if missing and progress:
            progress(done + len(missing), ticket.total)
    return got


def _merge(got: Collected, outcome: BatchOutcome) -> int:
    if outcome.values is not None:
        got.values.update(zip(outcome.ok, outcome.values, strict=True))
    got.failures.update(outcome.failures)
    if got.t is None and outcome.t is not None:
        got.t = outcome.t
    return len(outcome.ran)


def outcomes(futures: Sequence[Future]) -> list[str | None]:
    """Each finished run's first problem code (None for one that succeeded), from the batches
    that have come back; a batch that failed as a whole counts as one failed run."""
    codes: list[str | None] = []
    for f in futures:
        if not f.done() or f.cancelled():
            continue
        if f.exception() is not None:
            codes.append("run-failed")
            continue
        result = f.result()
        codes += result.codes if isinstance(result, BatchOutcome) else [None]
    return codes


def first_problem(futures: Sequence[Future]) -> dict[str, Any] | None:
    """The first diagnostic of the first failed run among the batches that have come back."""
    for f in futures:
        if not f.done() or f.cancelled():
            continue
        exc = f.exception()
        if exc is not None:
            return {"code": "run-failed", "message": str(exc)}
        result = f.result()
        if isinstance(result, BatchOutcome):
            for _, problem in result.failures:
                if problem:
                    return problem[0]
    return None


__all__ = [
    "BatchOutcome",
    "Collected",
    "RunKind",
    "batch_size",
    "document_text",
    "first_problem",
    "outcomes",
    "run_batch",
    "run_batches",
    "WorkerPool",
    "workers_of",
]
