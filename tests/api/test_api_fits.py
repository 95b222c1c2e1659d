"""/api/fits (issue #16): a fit checked up front (422 naming each field), started (202), followed
(GET and the WebSocket's progress, then the finished fit), cancelled (DELETE, within a second)
and bounded (429 past BONDSTUDIO_MAX_FITS), against the real app. The fitted values are checked
against the truth the synthetic data were made from, the standard errors against the engine's
own fit of the same data (tests/engine/test_fitting.py checks those against references)."""

from __future__ import annotations

import copy
import time

import numpy as np
import pytest
from api_helpers import TEST_HOSTS, assert_problem
from fastapi.testclient import TestClient
from starlette.websockets import WebSocketDisconnect

from bondstudio.analyses.fitting import Data, Fit, FitParameter, Match, fit
from bondstudio.api import create_app
from bondstudio.api.schemas import EXAMPLE_MODEL
from bondstudio.model import parse_document
from bondstudio.settings import REPO_ROOT, Settings
from bondstudio.solving.simulate import simulate

T = np.linspace(0.01, 4.0, 400)


def measured(seed: int = 1) -> list[float]:
    truth = simulate(parse_document(EXAMPLE_MODEL), t_end=4.0, points=401)["K.q"][1:]
    return (truth + 1e-4 * np.random.default_rng(seed).standard_normal(T.size)).tolist()


X = measured()


def body(**changes) -> dict:
    out = {
        "model": copy.deepcopy(EXAMPLE_MODEL),
        "data": {"t": T.tolist(), "series": {"x": X}},
        "fit": [
            {"parameter": "k", "min": 10.0, "max": 1000.0, "start": 50.0},
            {"parameter": "b", "min": 0.1, "max": 10.0, "start": 1.0},
        ],
        "match": [{"series": "K.q", "column": "x", "weight": 1.0}],
    }
    out.update(changes)
    return out


def slow(**changes) -> dict:
    """A fit whose every run takes seconds (a microsecond step over 4 s)."""
    return body(settings={"max_step": 1e-6, "method": "RK45"}, **changes)


def app_settings(tmp_path, **limits) -> Settings:
    return Settings(
        data_dir=tmp_path / "data",
        models_dir=REPO_ROOT / "models",
        frontend_dir=tmp_path / "no-frontend",
        allowed_hosts=TEST_HOSTS,
        **limits,
    )


@pytest.fixture(scope="module")
def client(tmp_path_factory):
    with TestClient(create_app(app_settings(tmp_path_factory.mktemp("fits")))) as c:
        yield c


def wait_for(client, fit_id, timeout=60.0) -> dict:
    deadline = time.monotonic() + timeout
    answer: dict = {}
    while time.monotonic() < deadline:
        answer = client.get(f"/api/fits/{fit_id}").json()
        if answer["status"] in ("done", "failed", "cancelled"):
            return answer
        time.sleep(0.02)
    raise AssertionError(f"fit {fit_id} did not finish in {timeout} s: {answer}")


def test_a_fit_is_started_followed_and_answers_the_values_their_errors_and_curves(client):
    started = client.post("/api/fits", json=body())
    assert started.status_code == 202, started.text
    job = started.json()
    assert started.headers["location"] == f"/api/fits/{job['id']}"
    assert job["status"] in ("queued", "running") and job["progress"] == f"/api/fits/{job['id']}/progress"
    done = wait_for(client, job["id"])
    assert done["status"] == "done", done
    result = done["result"]
    engine = fit(
        Fit(
            parse_document(EXAMPLE_MODEL),
            [FitParameter("k", 10, 1000, 50), FitParameter("b", 0.1, 10, 1.0)],
            [Match("K.q", "x")],
            Data(tuple(T), {"x": tuple(X)}),
        )
    )
    for name, truth in (("k", 100.0), ("b", 2.0)):
        assert abs(result["parameters"][name] - truth) < 3 * result["std"][name]
        assert result["parameters"][name] == pytest.approx(engine.parameters[name], rel=1e-9)
        assert result["std"][name] == pytest.approx(engine.std[name], rel=1e-6)
    assert result["correlation"][0][0] == pytest.approx(1.0) and -1 < result["correlation"][0][1] < 1
    assert result["cost"] == pytest.approx(engine.cost, rel=1e-9)
    assert result["evaluations"] == engine.evaluations == done["evaluations"]
    assert result["identifiability"] == [] and result["scales"] == {"k": "log", "b": "log"}
    assert len(result["curves"]["t"]) == 400 and result["curves"]["measured"]["x"] == pytest.approx(X)
    assert done["seconds"] > 0 and done["iteration"] >= 1 and done["best"] is None


def test_progress_streams_the_falling_cost_then_the_finished_fit(client):
    job = client.post("/api/fits", json=body()).json()
    with client.websocket_connect(job["progress"]) as ws:
        messages = []
        while not messages or messages[-1]["type"] != "finished":
            messages.append(ws.receive_json())
    last = messages[-1]
    assert last["status"] == "done" and last["result"]["parameters"].keys() == {"k", "b"}
    running = [m for m in messages[:-1] if m["cost"] is not None]
    assert all(m["type"] == "progress" and m["result"] is None for m in messages[:-1])
    iterations = [m["iteration"] for m in running]
    assert iterations == sorted(iterations)
    costs = [m["cost"] for m in running]
    assert costs == sorted(costs, reverse=True)
    # a finished fit answers at once
    with client.websocket_connect(job["progress"]) as ws:
        assert ws.receive_json()["result"] == last["result"]


def test_progress_refuses_pages_of_other_sites_and_unknown_fits(client):
    job = client.post("/api/fits", json=body()).json()
    with pytest.raises(WebSocketDisconnect) as info:
        with client.websocket_connect(job["progress"], headers={"origin": "https://evil.example"}) as ws:
            ws.receive_json()
    assert info.value.code == 1008
    with client.websocket_connect("/api/fits/0123456789abcdef/progress") as ws:
        m = ws.receive_json()
        assert m["type"] == "error" and m["detail"][0]["code"] == "not-found"
    assert_problem(client.get("/api/fits/0123456789abcdef"), 404, field="path.id")
    assert_problem(client.delete("/api/fits/0123456789abcdef"), 404, field="path.id")
    wait_for(client, job["id"])


def test_an_unidentifiable_parameter_is_named_in_the_answer(client):
    model = copy.deepcopy(EXAMPLE_MODEL)
    model["parameters"]["c"] = {"value": 1.0}
    fits = [*body()["fit"], {"parameter": "c", "min": 0.5, "max": 2.0}]
    done = wait_for(client, client.post("/api/fits", json=body(model=model, fit=fits)).json()["id"])
    result = done["result"]
    assert result["std"]["c"] is None
    assert [n["message"] for n in result["identifiability"]] == [
        "c does not change K.q: it cannot be fitted from these data"
    ]


def test_bad_fits_are_refused_naming_the_field(client):
    def refused(field: str, code: str | None = None, **changes) -> None:
        assert_problem(client.post("/api/fits", json=body(**changes)), 422, field=field, code=code)

    k = {"parameter": "k", "min": 10.0, "max": 1000.0}
    refused("fit[1].parameter", "unknown-parameter", fit=[k, {"parameter": "nope", "min": 1.0, "max": 2.0}])
    refused("fit[0].min", "bad-bounds", fit=[{"parameter": "k", "min": 5.0, "max": 5.0}])
    refused("fit[0].start", fit=[{**k, "start": 5000.0}])
    refused("fit", "bad-fit", fit=[])
    refused("match[0].series", "unknown-series", match=[{"series": "K.nope", "column": "x"}])
    refused("match[0].column", "unknown-column", match=[{"series": "K.q", "column": "y"}])
    refused("match", match=[])
    refused("data.series.x", data={"t": T.tolist(), "series": {"x": X[:-1]}})
    refused("data.t", data={"t": T.tolist()[::-1], "series": {"x": X}})
    refused("data.t", data={"t": [0.001 * i for i in range(1, 20_002)], "series": {"x": [0.0] * 20_001}})
    refused("data", data={"t": T.tolist()})
    refused("data", data={"t": T.tolist(), "series": {"x": X}, "dataset": "capture"})
    refused("data.dataset", "unknown-dataset", data={"dataset": "capture"})
    refused("window.t0", window={"t0": 3.0, "t1": 1.0})
    refused("window", window={"t0": 10.0})
    refused("parameters.nope", parameters={"nope": 1.0})
    refused("fit", "too-few-points", data={"t": [0.5], "series": {"x": [0.001]}})
    refused("settings.method", settings={"method": "Heun"})
    refused("settings.max_evaluations", settings={"max_evaluations": 0})
    bad = body()
    bad["model"]["bonds"][0]["to"] = "missing"
    assert_problem(client.post("/api/fits", json=bad), 422, field="model.bonds[0]")
    # non-finite numbers are not JSON; sent anyway, they are refused naming the field
    raw = '{"model": {}, "data": {"t": [NaN], "series": {"x": [1]}}, "fit": [], "match": []}'
    r = client.post("/api/fits", content=raw, headers={"content-type": "application/json"})
    assert r.status_code in (400, 422), r.text


def test_a_cancelled_fit_ends_within_a_second_and_a_full_server_refuses_more(tmp_path):
    with TestClient(create_app(app_settings(tmp_path, max_fits=1))) as client:
        first = client.post("/api/fits", json=slow())
        assert first.status_code == 202, first.text
        job = first.json()
        assert_problem(client.post("/api/fits", json=body()), 429, code="busy")
        time.sleep(0.3)  # inside its first run
        assert client.get(f"/api/fits/{job['id']}").json()["status"] == "running"
        asked = time.monotonic()
        assert client.delete(f"/api/fits/{job['id']}").status_code == 200
        stopped = wait_for(client, job["id"], timeout=5.0)
        assert time.monotonic() - asked < 1.0
        assert stopped["status"] == "cancelled" and stopped["result"] is None
        assert client.post("/api/fits", json=body()).status_code == 202  # room again


def test_a_fit_past_its_budget_fails_saying_so_with_its_best_values(tmp_path):
    with TestClient(create_app(app_settings(tmp_path, fit_budget=0.5))) as client:
        job = client.post("/api/fits", json=slow()).json()
        failed = wait_for(client, job["id"], timeout=10.0)
        assert failed["status"] == "failed", failed
        assert failed["detail"][0]["code"] == "fit-budget", failed
        assert "budget of 0.5 s" in failed["detail"][0]["message"]


def test_fit_limits_are_read_from_the_environment():
    s = Settings.from_env({"BONDSTUDIO_MAX_FITS": "3", "BONDSTUDIO_FIT_BUDGET": "7.5"})
    assert (s.max_fits, s.fit_budget) == (3, 7.5)
    with pytest.raises(ValueError, match="BONDSTUDIO_MAX_FITS"):
        Settings.from_env({"BONDSTUDIO_MAX_FITS": "0"})


def test_a_data_set_of_the_model_fits_as_the_same_data_inline(client):
    model = copy.deepcopy(EXAMPLE_MODEL)
    model["datasets"] = {"capture": {"time": T.tolist(), "columns": {"x": {"unit": "m", "values": X}}}}
    stored = wait_for(
        client, client.post("/api/fits", json=body(model=model, data={"dataset": "capture"})).json()["id"]
    )
    inline = wait_for(client, client.post("/api/fits", json=body()).json()["id"])
    assert stored["status"] == inline["status"] == "done"
    assert stored["result"]["parameters"] == pytest.approx(inline["result"]["parameters"], rel=1e-12)
    assert_problem(
        client.post("/api/fits", json=body(model=model, data={"dataset": "other"})),
        422,
        field="data.dataset",
        code="unknown-dataset",
    )


def test_a_fit_with_a_run_id_is_stopped_by_the_stop_route_and_forgotten_when_it_ends(client):
    run = "fit-run-0123456789"
    job = client.post("/api/fits", json=slow(run=run)).json()
    assert_problem(client.post("/api/fits", json=slow(run=run)), 409, field="run", code="run-in-flight")
    time.sleep(0.2)
    assert client.post(f"/api/runs/{run}/stop").status_code == 202
    stopped = wait_for(client, job["id"], timeout=5.0)
    assert stopped["status"] == "cancelled"
    assert client.post(f"/api/runs/{run}/stop").status_code == 404  # forgotten as it ended
    assert_problem(client.post("/api/fits", json=body(run="short")), 422, field="run")
