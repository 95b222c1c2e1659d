"""/api/montecarlo: drawn runs on the study pool, the band against the runs themselves, progress
over the WebSocket, cancelling, and every bad field named."""

from __future__ import annotations

import time

import numpy as np
import pytest
from api_helpers import TEST_HOSTS, assert_problem, fixture_model
from fastapi.testclient import TestClient

from bondstudio.api import create_app
from bondstudio.settings import REPO_ROOT, Settings


@pytest.fixture(scope="module")
def client(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("montecarlo")
    settings = Settings(
        data_dir=tmp / "data",
        models_dir=REPO_ROOT / "models",
        frontend_dir=tmp / "no-frontend",
        allowed_hosts=TEST_HOSTS,
        study_workers=2,
        max_study_runs=64,
    )
    with TestClient(create_app(settings)) as c:
        yield c


def body(**more) -> dict:
    return {
        "model": fixture_model(),
        "distributions": [{"parameter": "F0", "kind": "uniform", "min": 0.5, "max": 1.5}],
        "outputs": ["K.q"],
        "samples": 12,
        "seed": 4,
        "settings": {"points": 41},
        **more,
    }


def wait_for(client, study_id: str, timeout: float = 60.0) -> dict:
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        status = client.get(f"/api/montecarlo/{study_id}").json()
        if status["status"] in ("done", "failed", "cancelled"):
            return status
        time.sleep(0.05)
    raise AssertionError(f"Monte Carlo {study_id} did not finish in {timeout} s")


def test_the_band_is_that_of_the_drawn_runs(client):
    r = client.post("/api/montecarlo", json=body())
    assert r.status_code == 202, r.text
    assert r.headers["location"] == f"/api/montecarlo/{r.json()['id']}"
    done = wait_for(client, r.json()["id"])
    assert done["status"] == "done" and done["done"] == done["total"] == 12
    result = done["result"]
    assert result["runs"] == 12 and not result["failures"]
    # the oscillator's response is linear in F0: every run is F0 times the run at F0 = 1
    unit = client.post("/api/simulate", json={"model": fixture_model(), "points": 41, "series": ["K.q"]}).json()
    x1 = np.array(unit["series"]["K.q"])
    f0 = np.array([s["F0"] for s in result["samples"]])
    assert f0.min() >= 0.5 and f0.max() <= 1.5
    scale = np.abs(x1).max()
    np.testing.assert_allclose(result["mean"]["K.q"], x1 * f0.mean(), atol=1e-6 * scale)
    upper = np.where(x1 >= 0, np.percentile(f0, 95), np.percentile(f0, 5)) * x1
    np.testing.assert_allclose(result["quantiles"]["K.q"]["p95"], upper, atol=1e-6 * scale)
    # the same seed draws the same samples
    again = wait_for(client, client.post("/api/montecarlo", json=body()).json()["id"])
    assert again["result"]["samples"] == result["samples"]
    # a Monte Carlo id is not a grid study's, and the reverse
    assert client.get(f"/api/studies/{r.json()['id']}").status_code == 404


def test_progress_streams_to_the_finished_band(client):
    started = client.post("/api/montecarlo", json=body(samples=8)).json()
    assert started["progress"] == f"/api/montecarlo/{started['id']}/progress"
    with client.websocket_connect(started["progress"]) as ws:
        messages = []
        while not messages or messages[-1]["type"] != "finished":
            messages.append(ws.receive_json())
    assert messages[-1]["status"] == "done" and messages[-1]["result"]["runs"] == 8
    assert [m["done"] for m in messages] == sorted(m["done"] for m in messages)


def test_a_cancelled_study_ends_cancelled(client):
    slow = body(samples=60, settings={"points": 41, "t_end": 200.0})
    started = client.post("/api/montecarlo", json=slow).json()
    cancelled = client.delete(f"/api/montecarlo/{started['id']}")
    assert cancelled.status_code == 200
    assert wait_for(client, started["id"])["status"] == "cancelled"


@pytest.mark.parametrize(
    ("change", "field"),
    [
        (
            {"distributions": [{"parameter": "nope", "kind": "uniform", "min": 0, "max": 1}]},
            "distributions[0].parameter",
        ),
        ({"distributions": [{"parameter": "k", "kind": "normal"}]}, "distributions[0].std"),
        ({"distributions": [{"parameter": "k", "kind": "uniform", "min": 3, "max": 1}]}, "distributions[0].max"),
        ({"outputs": ["K.q", "<script>"]}, "outputs[1]"),
        ({"samples": 65}, "samples"),
        ({"samples": 0}, "samples"),
        ({"settings": {"points": 10**8}}, "settings.points"),
        ({"parameters": {"zz": 1.0}}, "parameters.zz"),
    ],
)
def test_bad_requests_are_refused_naming_the_field(client, change, field):
    assert_problem(client.post("/api/montecarlo", json=body(**change)), 422, field=field)


def test_an_unknown_id_is_404(client):
    assert client.get("/api/montecarlo/0123456789abcdef").status_code == 404
    assert client.delete("/api/montecarlo/0123456789abcdef").status_code == 404
