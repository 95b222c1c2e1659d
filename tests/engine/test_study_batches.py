"""Studies and Monte Carlo in batches (analyses/batches.py) against the plain runs.

Every executor must give the same values, to the float, as ``simulate()`` run point by point in
this process: the in-process serial executor, a pool of two processes and a Dask cluster of two
worker processes. Batches coming back out of order still put each value at its own point; a batch
cut short by its time slice is sent again until every point ran; a stopped study keeps the points
that ran (and does not call the others failures); a run that fails on a worker is that run's own
failure, with its own problem, while the rest of its batch succeeds; a worker parses the document
once, not once per run.
"""

from __future__ import annotations

import multiprocessing
import threading
import time
from concurrent.futures import Executor, Future, ProcessPoolExecutor
from pathlib import Path

import numpy as np
import pytest

import bondstudio as bs
from bondstudio.analyses import batches
from bondstudio.analyses.montecarlo import Distribution, MonteCarlo, run_montecarlo
from bondstudio.analyses.study import Axis, Measure, SerialExecutor, Study, run_study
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
    ctx = multiprocessing.get_context("forkserver")
    ctx.set_forkserver_preload(["bondstudio.analyses.study"])
    with ProcessPoolExecutor(max_workers=2, mp_context=ctx) as executor:
        yield executor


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
    # 12 points, 2 a batch (every 6th point: 0 and 6, 1 and 7 ...), 4 in flight: reversed
    assert executor.finished_first[:4] == [3, 2, 1, 0]
    assert np.array_equal(values, one_by_one(doc))
    assert seen[-1] == (12, 12) and [d for d, _ in seen] == sorted(d for d, _ in seen)


def test_a_batch_cut_by_its_time_slice_is_sent_again_until_every_point_ran(doc, monkeypatch):
    monkeypatch.setattr(batches, "SLICE", 0.0)  # every batch hands back after its first run
    seen = []
    values = run_study(study_of(doc), SerialExecutor(), lambda done, total: seen.append(done)).values
    assert seen == list(range(1, 13))  # one run a batch: progress after each
    assert np.array_equal(values, one_by_one(doc))


def test_a_stopped_study_keeps_the_points_that_ran_and_no_others_fail(doc):
    class FourAtOnce(SerialExecutor):
        workers = 3  # 12 points: batches of 2, 4 in flight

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
    assert handed == [[0, 4, 8], [1, 5, 9], [2, 6, 10], [3, 7, 11]]  # 12 points, 3 a batch (2 workers)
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
