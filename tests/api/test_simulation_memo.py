"""Each distinct simulation computed once (``services/simulation_memo.py``): identical runs in
flight share one computation, recent results are answered again, and nothing is confused.

Counts are of the memo's real computations (``running._simulate`` wrapped); results are
compared with the plain path (the same run with the memo off) to tolerance.
"""

from __future__ import annotations

import copy
import threading
import time

import numpy as np
import pytest
from api_helpers import fixture_model
from test_api_datasets import sampled_force

from bondstudio.core import budget
from bondstudio.core.budget import Deadline
from bondstudio.model import ModelDocument, parse_document
from bondstudio.services import running
from bondstudio.services.problems import ApiError
from bondstudio.services.running import SimulationOptions, run_simulation
from bondstudio.services.simulation_memo import SimulationMemo, run_key, simulation_memo
from bondstudio.services.stopping import StopFlag
from bondstudio.solving.result import Result


def doc_of(raw: dict) -> ModelDocument:
    return parse_document(raw)  # (an older version is upgraded, as the API reads it)


def opts(**fields) -> SimulationOptions:
    return SimulationOptions.model_construct(**fields)


@pytest.fixture
def counted(monkeypatch):
    """The number of real computations, by run_simulation's inner call (``calls``), and a gate
    that holds each computation until it is opened (``gate``)."""
    calls: list[float] = []
    gate = threading.Event()
    gate.set()
    real = running._simulate

    def counting(services, doc, o):
        calls.append(o.parameters.get("F0", float("nan")))
        gate.wait(30)
        return real(services, doc, o)

    monkeypatch.setattr(running, "_simulate", counting)
    return calls, gate


def services_of(client):
    return client.app.state.services


PLAIN = running._simulate  # the run without the memo (before the fixture wraps it)


def plain(client, doc: ModelDocument, o: SimulationOptions) -> Result:
    return PLAIN(services_of(client), doc, o)


def in_threads(n: int, fn) -> list:
    out: list = [None] * n

    def one(i: int) -> None:
        try:
            out[i] = fn()
        except BaseException as exc:  # (collected: the test asserts on it)
            out[i] = exc

    threads = [threading.Thread(target=one, args=(i,)) for i in range(n)]
    for t in threads:
        t.start()
    return [threads, out]


def wait_waiters(memo: SimulationMemo, n: int) -> None:
    deadline = time.perf_counter() + 20
    while True:
        flights = list(memo._flights.values())
        if flights and len(flights[0].flag.waiters) >= n:
            return
        assert time.perf_counter() < deadline, "the requests never met in one flight"
        time.sleep(0.01)


def test_concurrent_identical_requests_are_one_simulation_with_the_plain_paths_result(client, counted):
    calls, gate = counted
    services = services_of(client)
    doc = doc_of(fixture_model())
    gate.clear()  # the first computation waits until all eight requests are in its flight
    threads, out = in_threads(8, lambda: run_simulation(services, doc, opts(parameters={"F0": 2.0})))
    wait_waiters(simulation_memo(services), 8)
    gate.set()
    for t in threads:
        t.join(60)
    assert len(calls) == 1
    assert all(isinstance(r, Result) for r in out), out
    reference = plain(client, doc, opts(parameters={"F0": 2.0}))
    for r in out:
        np.testing.assert_allclose(r.t, reference.t)
        assert set(r.series) == set(reference.series)
        for name, values in reference.series.items():
            np.testing.assert_allclose(r.series[name], values, rtol=1e-9, atol=1e-12)
    # asked again later: answered from the kept results, not computed
    again = run_simulation(services, doc, opts(parameters={"F0": 2.0}))
    assert len(calls) == 1 and again is out[0]


def test_different_parameters_are_separate_runs_with_different_results(client, counted):
    calls, _ = counted
    services = services_of(client)
    doc = doc_of(fixture_model())
    a = run_simulation(services, doc, opts(parameters={"F0": 1.0}))
    b = run_simulation(services, doc, opts(parameters={"F0": 3.0}))
    assert calls == [1.0, 3.0]
    state = next(iter(a.series))
    assert not np.allclose(a.series[state], b.series[state])
    # a model parameter's own number changed in the document (not as an override): a run of its own
    raw = fixture_model()
    raw["parameters"]["F0"]["value"] = 3.0
    c = run_simulation(services, doc_of(raw), opts())
    assert len(calls) == 3
    np.testing.assert_allclose(c.series[state], b.series[state], rtol=1e-9, atol=1e-12)


def test_a_different_t_end_or_data_set_is_not_confused(client, counted):
    calls, _ = counted
    services = services_of(client)
    doc = doc_of(fixture_model())
    short = run_simulation(services, doc, opts(t_end=1.0))
    long = run_simulation(services, doc, opts(t_end=2.0))
    assert len(calls) == 2 and short.t[-1] == pytest.approx(1.0) and long.t[-1] == pytest.approx(2.0)
    with_data = sampled_force(copy.deepcopy(fixture_model()))
    doubled = copy.deepcopy(with_data)
    doubled["datasets"]["force"]["columns"]["F"]["values"] = [
        2 * v for v in with_data["datasets"]["force"]["columns"]["F"]["values"]
    ]
    assert run_key(doc_of(with_data), {}) != run_key(doc_of(doubled), {})
    one = run_simulation(services, doc_of(with_data), opts(t_end=1.0))
    two = run_simulation(services, doc_of(doubled), opts(t_end=1.0))
    assert len(calls) == 4
    state = next(iter(one.series))
    assert not np.allclose(one.series[state], two.series[state])
    np.testing.assert_allclose(two.series[state], plain(client, doc_of(doubled), opts(t_end=1.0)).series[state])


def fake(stats: dict | None = None) -> Result:
    return Result(t=np.array([0.0, 1.0]), series={"x": np.array([0.0, 1.0])}, columns=["x"], stats=stats or {})


def test_a_stopped_partial_result_is_not_kept():
    memo = SimulationMemo(10_000_000)
    computed: list[int] = []

    def partial() -> Result:
        computed.append(1)
        return fake({"partial": True, "stopped_at": 0.5})

    assert memo.run("k", partial).stats["partial"] is True
    assert memo.run("k", partial).stats["partial"] is True
    assert len(computed) == 2  # computed again: a stopped run says nothing about the whole run
    memo.run("k", lambda: fake())
    assert memo.run("k", partial).stats == {}  # the whole run is kept and answered


def test_an_errored_run_is_not_kept():
    memo = SimulationMemo(10_000_000)

    def failing() -> Result:
        raise RuntimeError("boom")

    for _ in range(2):
        with pytest.raises(RuntimeError):
            memo.run("k", failing)
    assert memo.run("k", lambda: fake()).stats == {}


def test_one_waiters_stop_does_not_stop_the_run_the_others_wait_for():
    memo = SimulationMemo(10_000_000)
    flags = [StopFlag(), StopFlag(), StopFlag()]
    release = threading.Event()
    seen: dict = {}

    def compute() -> Result:
        flag = budget.current().cancel  # the run's flag, as the right-hand side reads it
        seen["flag"] = flag
        while not release.is_set() and not flag.is_set():
            time.sleep(0.01)
        return fake({"partial": True} if flag.is_set() else {})

    def waiter(i: int):
        with budget.working_within(Deadline(float("inf"), flags[i])):
            return memo.run("k", compute)

    leader, out = in_threads(1, lambda: waiter(0))
    wait_waiters(memo, 1)
    first, out_first = in_threads(1, lambda: waiter(1))
    second, out_second = in_threads(1, lambda: waiter(2))
    wait_waiters(memo, 3)
    flags[0].stop()  # the leader's client stops: the others still wait, the run goes on
    flags[1].stop()  # a follower stops: it leaves at once with 422 stopped
    first[0].join(10)
    assert not first[0].is_alive()
    assert isinstance(out_first[0], ApiError) and out_first[0].problems[0].code == "stopped"
    assert not seen["flag"].is_set()
    release.set()
    for t in (*leader, *second):
        t.join(10)
    assert out[0].stats == {} and out_second[0] is out[0]  # the whole run, for both still there
    assert memo.computed == 1


def test_the_last_waiters_stop_stops_the_run():
    memo = SimulationMemo(10_000_000)
    flags = [StopFlag(), StopFlag()]
    seen: dict = {}

    def compute() -> Result:
        flag = budget.current().cancel
        seen["flag"] = flag
        deadline = time.perf_counter() + 20
        while not flag.is_set():
            assert time.perf_counter() < deadline
            time.sleep(0.01)
        return fake({"partial": True, "stopped_at": 0.5})

    def waiter(i: int):
        with budget.working_within(Deadline(float("inf"), flags[i])):
            return memo.run("k", compute)

    threads, out = in_threads(1, lambda: waiter(0))
    wait_waiters(memo, 1)
    follower, out_f = in_threads(1, lambda: waiter(1))
    wait_waiters(memo, 2)
    flags[1].stop()
    follower[0].join(10)
    assert not seen["flag"].is_set()
    flags[0].stop()  # the last one there: the run stops, answering what it computed (partial)
    threads[0].join(10)
    assert out[0].stats["partial"] is True
    assert getattr(seen["flag"], "reason", None) == "stopped"
    assert memo.results.get("k") is None


def test_the_memo_off_runs_every_request(client, counted, monkeypatch):
    calls, _ = counted
    services = services_of(client)
    monkeypatch.setitem(services.__dict__, "simulation_memo", SimulationMemo(0))
    doc = doc_of(fixture_model())
    run_simulation(services, doc, opts())
    run_simulation(services, doc, opts())
    assert len(calls) == 2


def test_the_memo_is_sized_by_its_setting_and_0_turns_it_off():
    from bondstudio.settings import Settings

    assert Settings.from_env({"BONDSTUDIO_SIMULATION_MEMO_MB": "0"}).simulation_memo_mb == 0
    assert Settings.from_env({}).simulation_memo_mb == 64.0
    with pytest.raises(ValueError, match="SIMULATION_MEMO_MB"):
        Settings.from_env({"BONDSTUDIO_SIMULATION_MEMO_MB": "-1"})
    assert not SimulationMemo(0).enabled and SimulationMemo(64_000_000).enabled


def test_students_live_channels_asking_the_same_move_are_one_computation(client, counted):
    """As thirty students' editors do after a teacher's move: each live channel sends the model,
    then the teacher's values; each distinct move is computed once, whatever the channels."""
    calls, gate = counted
    gate.clear()  # the first computation waits until the three requests are in its flight
    memo = simulation_memo(services_of(client))
    ask = {"type": "simulate", "model": fixture_model(), "parameters": {"F0": 2.5}, "series": ["K.q"]}
    with (
        client.websocket_connect("/api/live") as a,
        client.websocket_connect("/api/live") as b,
        client.websocket_connect("/api/live") as c,
    ):
        for i, ws in enumerate((a, b, c)):
            ws.send_json({**ask, "id": i})
        wait_waiters(memo, 3)
        gate.set()
        answers = [ws.receive_json() for ws in (a, b, c)]
        assert [m["type"] for m in answers] == ["result"] * 3, answers
        assert answers[0]["series"] == answers[1]["series"] == answers[2]["series"]
        assert len(calls) == 1
        b.send_json({"type": "simulate", "id": 9, "parameters": {"F0": 4.0}, "series": ["K.q"]})
        other = b.receive_json()
        assert other["type"] == "result" and other["series"]["K.q"] != answers[0]["series"]["K.q"]
        assert len(calls) == 2
    reference = plain(client, doc_of(fixture_model()), opts(parameters={"F0": 2.5}))
    np.testing.assert_allclose(answers[0]["series"]["K.q"], reference.series["K.q"], rtol=1e-9, atol=1e-12)
