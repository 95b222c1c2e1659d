"""Studies and Monte Carlo in batches (analyses/batches.py) against the plain runs.

Every executor must give the same values, to the float, as ``simulate()`` run point by point in
this process: the in-process serial executor, the server's pool of two processes (whose workers
claim the runs one at a time, analyses/claims.py), a plain process pool (fixed shares) and a Dask
cluster of two worker processes. Batches coming back out of order still put each value at its own
point; a batch cut short by its time slice is sent again until every point ran; a stopped study
keeps the points that ran (and does not call the others failures), on a claiming pool too; two
workers claiming at once get every position exactly once, and a closed or reopened slot gives an
old ticket nothing; a run that fails on a worker is that run's own failure, with its own problem,
while the rest of its batch succeeds; a worker parses the document once, not once per run.
"""

from __future__ import annotations

import multiprocessing
import threading
import time
from concurrent.futures import Executor, Future, ProcessPoolExecutor
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pytest

import bondstudio as bs
from bondstudio.analyses import batches, claims
from bondstudio.analyses.montecarlo import Distribution, MonteCarlo, run_montecarlo
from bondstudio.analyses.study import Axis, Measure, SerialExecutor, Study, StudyRun, run_study
from bondstudio.services.jobs import _Tracked

MODELS = Path(__file__).resolve().parents[2] / "models"
KS = tuple(float(v) for v in np.linspace(3e4, 3e5, 12))


@pytest.fixture(scope="module")
def doc():
    return bs.load_document(MODELS / "string_tube_unlike.json")


def study_of(doc, values=KS, measure=Measure("peak", "F1"), parameter="Ks1") -> Study:
    return Study(doc, [Axis(parameter, tuple(values))], measure, {"points": 101})


def one_by_one(doc, values=KS) -> np.ndarray:
    return np.array([bs.simulate(doc, parameters={"Ks1": v}, points=101)["F1"].max() for v in values])


@pytest.fixture(scope="module")
def pool():
    """The server's pool of two workers (they claim the runs)."""
    with batches.WorkerPool(2) as executor:
        yield executor


@dataclass(frozen=True)
class SlowRun(StudyRun):
    """A study's run that first notes its start in the file ``log`` and waits 10 ms."""

    log: str = ""

    def run(self, doc, analysis, parameters):
        with open(self.log, "a") as f:
            f.write(".")
        time.sleep(0.01)
        return super().run(doc, analysis, parameters)


def claim_all(ticket: claims.Ticket) -> list[int]:
    """Every position this worker claims on the ticket (on a pool's worker)."""
    got = []
    while (position := claims.take(ticket)) is not None:
        got.append(position)
        time.sleep(0.001)  # (the other worker claims meanwhile)
    return got


class Shuffling(Executor):
    """Holds the batches handed to it and, once none has come for a moment, finishes them in the
    reverse of the order they came in (on a thread of its own)."""

    workers = 3

    def __init__(self):
        self.held: list[tuple[Future, object, tuple]] = []
        self.finished_first: list[int] = []  # each finished batch's first point, in order
        self.lock = threading.Lock()
        self.last = time.monotonic()
        self.running = True
        self.thread = threading.Thread(target=self._finish, daemon=True)
        self.thread.start()

    def submit(self, fn, /, *args, **kwargs):
        future: Future = Future()
        with self.lock:
            self.held.append((future, fn, args))
            self.last = time.monotonic()
        return future

    def _finish(self):
        while self.running:
            time.sleep(0.01)
            with self.lock:
                if not self.held or time.monotonic() - self.last < 0.05:
                    continue
                held, self.held = self.held, []
            for future, fn, args in reversed(held):
                self.finished_first.append(args[5][0])  # run_batch's indices
                future.set_result(fn(*args))  # type: ignore[operator]

    def shutdown(self, wait=True, *, cancel_futures=False):
        self.running = False


def test_the_serial_executor_and_a_pool_of_two_give_the_plain_runs_to_the_float(doc, pool):
    expected = one_by_one(doc)
    serial = run_study(study_of(doc), SerialExecutor()).values
    on_pool = run_study(study_of(doc), pool).values
    assert np.array_equal(serial, expected) and np.array_equal(on_pool, expected)


def test_a_plain_process_pool_runs_fixed_shares_to_the_same_float(doc):
    ctx = multiprocessing.get_context("forkserver")
    with ProcessPoolExecutor(max_workers=2, mp_context=ctx) as plain:
        assert not hasattr(plain, "claims")
        assert np.array_equal(run_study(study_of(doc), plain).values, one_by_one(doc))


def test_two_workers_claiming_at_once_get_every_position_exactly_once(pool):
    ticket = pool.claims.open(300)
    try:
        shares = [f.result() for f in [pool.submit(claim_all, ticket) for _ in range(2)]]
    finally:
        pool.claims.close(ticket)
    assert sorted(shares[0] + shares[1]) == list(range(300))
    assert all(shares)  # both workers claimed


def test_a_closed_or_reopened_slot_gives_an_old_ticket_nothing(monkeypatch):
    own = claims.Claims(multiprocessing.get_context("forkserver"))
    monkeypatch.setattr(claims, "_ATTACHED", [])
    claims.attach(own.lock, own.cells)  # this process as a worker of that pool
    first = own.open(3)
    assert first is not None and [claims.take(first), claims.take(first)] == [0, 1] and claims.remaining(first)
    own.close(first)
    assert claims.take(first) is None and not claims.remaining(first)
    tickets = [own.open(2) for _ in range(claims.SLOTS)]  # every slot again, first's among them
    assert all(tickets) and own.open(2) is None  # (none left: that study runs in fixed shares)
    assert any(t.slot == first.slot for t in tickets) and claims.take(first) is None
    assert [claims.take(tickets[0]), claims.take(tickets[0]), claims.take(tickets[0])] == [0, 1, None]
    own.close(tickets[0])
    own.close(tickets[0])  # (twice is once: the slot is free once)
    assert own.open(2) is not None and own.open(2) is None


def test_a_stopped_study_on_a_claiming_pool_stops_after_the_runs_under_way(doc, pool, tmp_path):
    values = tuple(float(v) for v in np.linspace(3e4, 3e5, 200))  # 10 ms each at least: 1 s on two
    log = tmp_path / "started"
    log.touch()
    executor = _Tracked(pool)
    started: list[int] = []

    def stop_after_ten_runs() -> None:
        while len(log.read_text()) < 10:
            time.sleep(0.001)
        started.append(len(log.read_text()))
        executor.cancel()

    threading.Thread(target=stop_after_ten_runs, daemon=True).start()
    study = study_of(doc, values)
    kind = SlowRun(study.measure, study.settings, str(log))
    got = batches.run_batches(kind, doc.to_json_dict(), study.points(), executor)
    ran = sorted(got.values)
    # stopped within a look (CLAIMS_WAKE) and a run of each worker: about 10 more, where the
    # batches' time slice (0.5 s) alone would have let them run about 80 more
    assert started and started[0] <= len(ran) <= started[0] + 30 and not got.failures
    expected = one_by_one(doc, [values[i] for i in ran])
    assert np.array_equal([got.values[i] for i in ran], expected)


def test_every_study_gives_its_slot_back(doc, pool):
    for _ in range(claims.SLOTS + 1):
        run_study(study_of(doc, KS[:2]), pool)
    ticket = pool.claims.open(1)
    assert ticket is not None  # (not one of the studies kept its slot)
    pool.claims.close(ticket)


def test_a_dask_cluster_of_two_processes_gives_the_plain_runs_to_the_float(doc):
    distributed = pytest.importorskip("distributed")
    with (
        distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=":0") as cluster,
        distributed.Client(cluster) as client,
    ):
        executor = client.get_executor()
        assert batches.workers_of(executor) == 2
        values = run_study(study_of(doc), executor).values
    assert np.array_equal(values, one_by_one(doc))


def test_batches_finished_out_of_order_put_each_value_at_its_point(doc):
    executor = Shuffling()
    seen = []
    try:
        values = run_study(study_of(doc), executor, lambda done, total: seen.append((done, total))).values
    finally:
        executor.shutdown()
    # 12 points, 3 workers: a batch each of 4 (every 3rd point: 0, 3, 6, 9; 1, 4 ...), reversed
    assert executor.finished_first == [2, 1, 0]
    assert np.array_equal(values, one_by_one(doc))
    assert seen[-1] == (12, 12) and [d for d, _ in seen] == sorted(d for d, _ in seen)


def test_a_batch_cut_by_its_time_slice_is_sent_again_until_every_point_ran(doc, monkeypatch):
    monkeypatch.setattr(batches, "SLICE", 0.0)  # every batch hands back after its first run
    seen = []
    values = run_study(study_of(doc), SerialExecutor(), lambda done, total: seen.append(done)).values
    assert seen == list(range(1, 13))  # one run a batch: progress after each
    assert np.array_equal(values, one_by_one(doc))


def test_a_stopped_study_keeps_the_points_that_ran_and_no_others_fail(doc, monkeypatch):
    monkeypatch.setattr(batches, "MAX_BATCH", 2)  # 12 points: 6 batches of 2 (0 and 6, 1 and 7 ...)

    class FourAtOnce(SerialExecutor):
        workers = 3  # 4 batches in flight

    executor = _Tracked(FourAtOnce())
    result = run_study(study_of(doc), executor, lambda done, total: executor.cancel())
    expected = one_by_one(doc)
    ran = [0, 1, 2, 3, 6, 7, 8, 9]  # the 4 batches handed out before the stop: 0 and 6, 1 and 7 ...
    assert np.array_equal(result.values[ran], expected[ran])
    assert np.isnan(np.delete(result.values, ran)).all() and result.failures == []


def test_each_batch_takes_every_so_many_points_of_the_grid(doc):
    """Batches of points spread over the grid (not neighbours), each point in exactly one."""
    handed: list[list[int]] = []

    class Recording(SerialExecutor):
        workers = 2

        def submit(self, fn, /, *args, **kwargs):
            handed.append(list(args[5]))  # run_batch's indices
            return super().submit(fn, *args, **kwargs)

    values = run_study(study_of(doc), Recording()).values
    assert handed == [[0, 2, 4, 6, 8, 10], [1, 3, 5, 7, 9, 11]]  # 12 points, 2 workers: a batch each
    assert np.array_equal(values, one_by_one(doc))


def test_a_run_that_fails_on_a_worker_is_that_runs_failure_not_its_batchs(doc, pool):
    values = (1e-5, 2e-5, 0.0, 3e-5, 4e-5, 5e-5)  # JA = 0: no inertia, that run alone fails
    result = run_study(study_of(doc, values, parameter="JA"), pool)
    assert np.isnan(result.values[2]) and np.isfinite(np.delete(result.values, 2)).all()
    assert [f["parameters"] for f in result.failures] == [{"JA": 0.0}]
    serial = run_study(study_of(doc, values, parameter="JA"), SerialExecutor())
    assert result.failures == serial.failures and result.failures[0]["diagnostics"][0]["code"] != "run-failed"
    np.testing.assert_array_equal(result.values, serial.values)


def test_a_worker_parses_the_document_once_not_once_per_run(doc, monkeypatch):
    import bondstudio.model.load as load

    batches._KEPT.clear()
    calls = []
    parse = load.parse_document
    monkeypatch.setattr(load, "parse_document", lambda data: calls.append(1) or parse(data))
    monkeypatch.setattr(batches, "SLICE", 0.0)  # twelve batches of one run
    run_study(study_of(doc), SerialExecutor())
    assert len(calls) == 1


def test_monte_carlo_bands_are_the_same_on_a_pool_as_in_this_process(doc, pool):
    mc = MonteCarlo(
        doc,
        [Distribution("Ks1", "normal", mean=1e5, std=1e4), Distribution("RjointA", "uniform", min=5e-5, max=2e-4)],
        ["thetaP", "F1"],
        samples=10,
        seed=3,
        settings={"points": 101},
    )
    here, there = run_montecarlo(mc), run_montecarlo(mc, pool)
    assert here.runs == there.runs == 10 and not here.failures
    for y in mc.outputs:
        assert np.array_equal(here.mean[y], there.mean[y]) and np.array_equal(here.std[y], there.std[y])
        for q in ("p5", "p50", "p95"):
            assert np.array_equal(here.quantiles[y][q], there.quantiles[y][q])
    np.testing.assert_array_equal(here.t, there.t)
    nominal = bs.simulate(doc, parameters=here.samples[0], points=101)["thetaP"]
    assert np.array_equal(here.curves["thetaP"][0], nominal)  # the band's curves are the plain runs
