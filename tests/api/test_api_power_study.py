"""POST /api/power (the power view) and /api/studies (parameter studies on the process pool,
progress over a WebSocket), against the real app and, for the stream, the real server."""

from __future__ import annotations

import asyncio
import copy
import json
import time

import numpy as np
import pytest
from api_helpers import TEST_HOSTS, ServerProcess, assert_problem
from fastapi.testclient import TestClient

from bondstudio.api import create_app
from bondstudio.settings import REPO_ROOT, Settings

ACTIVE = json.loads((REPO_ROOT / "models" / "active_prosthesis.json").read_text())
TRACKING = {"kind": "max_abs_difference", "signal": "thetaA", "other": "thetaP"}


def active() -> dict:
    return copy.deepcopy(ACTIVE)


def study_body(axes=None, measure=None, points=51, **more) -> dict:
    return {
        "model": active(),
        "axes": axes or [{"parameter": "KP", "values": [2.0, 8.0]}],
        "measure": measure or TRACKING,
        "settings": {"points": points},
        **more,
    }


def app_settings(tmp_path, **limits) -> Settings:
    return Settings(
        data_dir=tmp_path / "data",
        models_dir=REPO_ROOT / "models",
        frontend_dir=tmp_path / "no-frontend",
        allowed_hosts=TEST_HOSTS,
        **{"study_workers": 2, "max_study_runs": 16, **limits},
    )


@pytest.fixture(scope="module")
def client(tmp_path_factory):
    # one app (one warm process pool) for the tests of this module that need no special limits
    with TestClient(create_app(app_settings(tmp_path_factory.mktemp("studies")))) as c:
        yield c


def wait_for(client, study_id, timeout=60.0) -> dict:
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        body = client.get(f"/api/studies/{study_id}").json()
        if body["status"] in ("done", "failed", "cancelled"):
            return body
        time.sleep(0.05)
    raise AssertionError(f"study {study_id} did not finish in {timeout} s: {body}")


# -- the power view --------------------------------------------------------------------------


def test_power_view_of_the_active_prosthesis_shows_the_external_power_and_balances(client):
    r = client.post("/api/power", json={"model": active(), "parameters": {"alpha": 0.2}, "points": 201})
    assert r.status_code == 200, r.text
    view = r.json()
    totals = view["totals"]
    assert totals["external"] > 0.1 * totals["input"]  # alpha < 1: an outside supply does work
    assert totals["relative_error"] < 1e-6
    assert totals["supplied"] == pytest.approx(totals["input"] + totals["external"], rel=1e-12)
    assert set(view["series"]) == {"input", "external", "stored", "dissipated", "residual"}
    assert len(view["t"]) == 201 and view["stats"]["points"] == 201
    roles = {row["element"]: row["role"] for row in view["table"]}
    assert roles["tauA"] == "input" and roles["NCA"] == "external"
    assert roles["JA"] == roles["JP"] == roles["KPA"] == "stored" and roles["RjA"] == "dissipated"
    # the NCTF's power over time is the model's own P_ext output, from /api/simulate (the solver
    # steps differ a little with the energy states, hence the tolerance)
    sim = client.post(
        "/api/simulate", json={"model": active(), "parameters": {"alpha": 0.2}, "points": 201, "series": ["P_ext"]}
    ).json()
    p_ext = np.array(sim["series"]["P_ext"])
    np.testing.assert_allclose(view["elements"]["NCA"], p_ext, rtol=0, atol=1e-6 * np.abs(p_ext).max())


def test_power_view_with_alpha_one_has_no_external_power(client):
    view = client.post("/api/power", json={"model": active(), "parameters": {"alpha": 1.0}, "points": 101}).json()
    assert abs(view["totals"]["external"]) < 1e-9 * view["totals"]["input"]
    assert view["totals"]["relative_error"] < 1e-6


def test_power_errors_name_the_field(client):
    assert_problem(
        client.post("/api/power", json={"model": active(), "parameters": {"nope": 1.0}}),
        422,
        field="parameters.nope",
        code="unknown-parameter",
    )
    assert_problem(client.post("/api/power", json={"model": active(), "points": 10**7}), 422, field="points")
    assert_problem(client.post("/api/power", json={"model": active(), "series": ["x"]}), 422, field="series")
    bad = active()
    bad["elements"][0]["type"] = "Foo"
    assert_problem(client.post("/api/power", json={"model": bad}), 422, field="model.elements[0].type", element="tauA")


# -- studies ---------------------------------------------------------------------------------


def test_measures_are_listed_with_the_fields_they_need(client):
    measures = {m["kind"]: m for m in client.get("/api/studies/measures").json()}
    assert measures["peak"]["needs"] == ["signal"]
    assert measures["max_abs_difference"]["needs"] == ["signal", "other"]
    assert measures["energy_dissipated"]["needs"] == [] and measures["energy_dissipated"]["description"]


def test_a_2x2_study_gives_the_grid_of_single_simulations(client):
    axes = [{"parameter": "KP", "values": [2.0, 8.0]}, {"parameter": "KD", "start": 0.005, "stop": 0.02, "count": 2}]
    r = client.post("/api/studies", json=study_body(axes))
    assert r.status_code == 202, r.text
    started = r.json()
    assert started["total"] == 4 and started["status"] in ("queued", "running")
    assert r.headers["location"] == f"/api/studies/{started['id']}"
    body = wait_for(client, started["id"])
    assert body["status"] == "done" and body["done"] == 4, body
    result = body["result"]
    assert result["shape"] == [2, 2] and result["failures"] == []
    assert result["axes"][1] == {"parameter": "KD", "values": [0.005, 0.02]}
    for i, kp in enumerate([2.0, 8.0]):
        for j, kd in enumerate([0.005, 0.02]):
            sim = client.post(
                "/api/simulate",
                json={
                    "model": active(),
                    "parameters": {"KP": kp, "KD": kd},
                    "points": 51,
                    "series": ["thetaA", "thetaP"],
                },
            ).json()
            expected = np.max(np.abs(np.array(sim["series"]["thetaA"]) - np.array(sim["series"]["thetaP"])))
            assert result["values"][2 * i + j] == pytest.approx(expected, rel=1e-9)
    assert result["values"][2] < result["values"][0]  # tracking error falls as KP grows


def test_progress_streams_over_the_websocket_and_reaches_the_total(client):
    axes = [{"parameter": "KP", "start": 1.0, "stop": 100.0, "count": 8, "spacing": "log"}]
    study = client.post("/api/studies", json=study_body(axes, {"kind": "energy_dissipated"})).json()
    with client.websocket_connect(study["progress"]) as ws:
        messages = []
        while not messages or messages[-1]["type"] != "finished":
            messages.append(ws.receive_json())
    done = [m["done"] for m in messages]
    assert done == sorted(done) and all(m["total"] == 8 for m in messages)
    last = messages[-1]
    assert last["status"] == "done" and last["done"] == 8 and len(last["result"]["values"]) == 8
    assert all(m["type"] == "progress" and m["result"] is None for m in messages[:-1])
    np.testing.assert_allclose(last["result"]["axes"][0]["values"], np.logspace(0, 2, 8), rtol=1e-12)
    # a study that is already finished answers at once with its result
    with client.websocket_connect(study["progress"]) as ws:
        assert ws.receive_json()["result"] == last["result"]


def test_progress_refuses_pages_of_other_sites(client):
    from starlette.websockets import WebSocketDisconnect

    study = client.post("/api/studies", json=study_body()).json()
    with pytest.raises(WebSocketDisconnect) as info:
        with client.websocket_connect(study["progress"], headers={"origin": "https://evil.example"}) as ws:
            ws.receive_json()
    assert info.value.code == 1008
    with client.websocket_connect(study["progress"], headers={"origin": "http://testserver"}) as ws:
        assert ws.receive_json()["id"] == study["id"]


def test_bad_studies_are_refused_naming_the_field(client):
    assert_problem(
        client.post("/api/studies", json=study_body([{"parameter": "nope", "values": [1.0]}])),
        422,
        field="axes[0].parameter",
        code="unknown-parameter",
    )
    too_big = [{"parameter": "KP", "start": 1, "stop": 2, "count": 5}, {"parameter": "KD", "values": [0.01] * 4}]
    p = assert_problem(client.post("/api/studies", json=study_body(too_big)), 422, field="axes", code="too-many-runs")
    assert "20" in p["message"] and "16" in p["message"]
    assert_problem(
        client.post("/api/studies", json=study_body([{"parameter": "KP", "values": [1.0], "count": 2}])),
        422,
        field="axes[0]",
    )
    assert_problem(
        client.post("/api/studies", json=study_body([{"parameter": "KP", "start": 1.0}])), 422, field="axes[0]"
    )
    assert_problem(
        client.post("/api/studies", json=study_body(measure={"kind": "peak", "signal": "zz"})),
        422,
        field="measure.signal",
        code="unknown-series",
    )
    assert_problem(
        client.post("/api/studies", json=study_body(measure={"kind": "max_abs_difference", "signal": "thetaA"})),
        422,
        field="measure.other",
    )
    assert_problem(client.post("/api/studies", json=study_body(measure={"kind": "loudest"})), 422, field="measure.kind")
    assert_problem(client.post("/api/studies", json=study_body(points=10**7)), 422, field="settings.points")
    body = study_body()
    body["settings"]["method"] = "Heun"
    assert_problem(client.post("/api/studies", json=body), 422, field="settings.method")
    assert_problem(client.post("/api/studies", json=study_body(parameters={"nope": 1.0})), 422, field="parameters.nope")
    bad = study_body()
    bad["model"]["bonds"][0]["to"] = "missing"
    assert_problem(client.post("/api/studies", json=bad), 422, field="model.bonds[0]")
    assert_problem(client.get("/api/studies/0123456789abcdef"), 404, field="path.id")
    with client.websocket_connect("/api/studies/0123456789abcdef/progress") as ws:
        m = ws.receive_json()
        assert m["type"] == "error" and m["detail"][0]["code"] == "not-found"


def test_overrides_apply_to_every_run(client):
    axes = [{"parameter": "KP", "values": [8.0]}]
    plain = wait_for(client, client.post("/api/studies", json=study_body(axes)).json()["id"])
    stiff = wait_for(client, client.post("/api/studies", json=study_body(axes, parameters={"KD": 0.2})).json()["id"])
    sim = client.post(
        "/api/simulate",
        json={"model": active(), "parameters": {"KP": 8.0, "KD": 0.2}, "points": 51, "series": ["thetaA", "thetaP"]},
    ).json()
    expected = np.max(np.abs(np.array(sim["series"]["thetaA"]) - np.array(sim["series"]["thetaP"])))
    assert stiff["result"]["values"][0] == pytest.approx(expected, rel=1e-9)
    assert stiff["result"]["values"][0] != plain["result"]["values"][0]


def test_a_study_whose_runs_all_fail_is_stopped(client):
    axes = [{"parameter": "JA", "values": [0.0] * 12}]  # no inertia: every run fails the same way
    body = wait_for(client, client.post("/api/studies", json=study_body(axes)).json()["id"])
    assert body["status"] == "failed" and body["detail"][0]["code"] == "runs-failing", body
    assert body["result"]["failures"] and all(v is None for v in body["result"]["values"])


def test_a_study_can_be_cancelled_and_a_full_server_refuses_more(tmp_path):
    settings = app_settings(tmp_path, study_workers=1, max_studies=1, max_study_runs=400)
    with TestClient(create_app(settings)) as client:
        axes = [{"parameter": "KP", "start": 1.0, "stop": 50.0, "count": 200}]
        first = client.post("/api/studies", json=study_body(axes, points=201)).json()
        second = client.post("/api/studies", json=study_body(axes, points=201)).json()
        assert_problem(client.post("/api/studies", json=study_body(axes)), 429, code="busy")
        assert client.get(f"/api/studies/{second['id']}").json()["status"] == "queued"
        for study in (second, first):
            assert client.delete(f"/api/studies/{study['id']}").status_code == 200
        a, b = wait_for(client, first["id"]), wait_for(client, second["id"])
        assert a["status"] == b["status"] == "cancelled"
        assert a["result"] is not None and a["result"]["failures"] == []
        # the runs sent to the worker before the cancel finish (at most two batches of 64: the
        # worker plus one waiting); the rest never start, and they are not counted as done
        never = sum(v is None for v in a["result"]["values"])
        assert never >= 200 - 2 * 64
        assert a["done"] == a["total"] - never < a["total"]
        assert client.post("/api/studies", json=study_body()).status_code == 202  # room again


def test_progress_over_the_real_server(tmp_path):
    import httpx
    import websockets

    env = {"BONDSTUDIO_STUDY_WORKERS": "2", "BONDSTUDIO_VIEWER": "0"}
    with ServerProcess(tmp_path / "data", models_dir=REPO_ROOT / "models", env=env) as server:
        axes = [{"parameter": "KP", "values": [2.0, 4.0, 8.0]}, {"parameter": "alpha", "values": [0.2, 1.0]}]
        r = httpx.post(server.url + "/api/studies", json=study_body(axes, {"kind": "energy_supplied"}), timeout=30)
        assert r.status_code == 202, r.text
        url = server.url.replace("http", "ws") + r.json()["progress"]

        async def follow() -> list[dict]:
            async with websockets.connect(url) as ws:
                return [json.loads(m) async for m in ws]  # the server closes after the finished message

        messages = asyncio.run(asyncio.wait_for(follow(), 60))
    last = messages[-1]
    assert messages[0]["type"] == "progress" and messages[0]["done"] < 6  # the pool starts cold: a bar to draw
    assert last["type"] == "finished" and last["status"] == "done" and last["done"] == last["total"] == 6
    values = np.array(last["result"]["values"]).reshape(3, 2)
    assert np.all(values[:, 0] > values[:, 1])  # alpha 0.2: the outside supply adds energy


def test_studies_run_on_a_dask_cluster_when_one_is_set(tmp_path, client):
    distributed = pytest.importorskip("distributed")
    axes = [{"parameter": "KP", "values": [2.0, 8.0]}]
    on_pool = wait_for(client, client.post("/api/studies", json=study_body(axes)).json()["id"])
    with distributed.LocalCluster(n_workers=1, threads_per_worker=1, processes=True, dashboard_address=None) as cluster:
        settings = app_settings(tmp_path, dask_scheduler=cluster.scheduler_address)
        with TestClient(create_app(settings)) as dask_client:
            on_dask = wait_for(dask_client, dask_client.post("/api/studies", json=study_body(axes)).json()["id"])
    assert on_dask["status"] == "done", on_dask
    np.testing.assert_allclose(on_dask["result"]["values"], on_pool["result"]["values"], rtol=1e-12)


def test_study_limits_are_read_from_the_environment():
    s = Settings.from_env(
        {
            "BONDSTUDIO_MAX_STUDY_RUNS": "50",
            "BONDSTUDIO_MAX_STUDIES": "3",
            "BONDSTUDIO_STUDY_WORKERS": "4",
            "BONDSTUDIO_DASK_SCHEDULER": "tcp://10.0.0.5:8786",
        }
    )
    assert (s.max_study_runs, s.max_studies, s.study_workers, s.dask_scheduler) == (50, 3, 4, "tcp://10.0.0.5:8786")
    with pytest.raises(ValueError, match="BONDSTUDIO_MAX_STUDY_RUNS"):
        Settings.from_env({"BONDSTUDIO_MAX_STUDY_RUNS": "0"})
