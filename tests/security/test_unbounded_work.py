"""Unbounded work: nested modules that fan out, an analysis past its budget, a runaway whose
client has gone.

A few kB of modules instantiating each other (8 instances of a module of 8 instances of ...)
once expanded to 8,192 elements in 9 s, or to 93,312 while holding a core for 15 minutes. The
expansion is now counted before anything is expanded and refused naming the module; analysis
has a budget of its own; a simulation whose client disconnects stops.
"""

from __future__ import annotations

import copy
import json
import socket
import threading
import time

import pytest
import uvicorn
from api_helpers import assert_problem, free_port

from bondstudio.api import create_app
from bondstudio.model import parse_document
from bondstudio.pipeline import analysis as engine
from bondstudio.pipeline.flatten import expansion, flatten
from bondstudio.services import running
from bondstudio.settings import REPO_ROOT


def fan_out(levels: int, width: int) -> dict:
    """A model whose module m0 holds ``width`` instances of m1, ... down to m<levels>, a
    mass-spring cell: width**levels cells of 3 elements, from a document of a few kB."""
    leaf = {
        "elements": [
            {"id": "J", "type": "1"},
            {"id": "M", "type": "I", "parameters": {"inertance": 1}, "initial": 0},
            {"id": "K", "type": "C", "parameters": {"stiffness": 1}, "initial": 0},
        ],
        "bonds": [{"id": "a", "from": "J", "to": "M"}, {"id": "b", "from": "J", "to": "K"}],
        "ports": {"p": {"element": "J"}},
    }
    modules = {f"m{levels}": leaf}
    for level in range(levels - 1, -1, -1):
        inner = [{"id": f"c{i}", "type": "module", "module": f"m{level + 1}"} for i in range(width)]
        modules[f"m{level}"] = {
            "elements": [{"id": "J", "type": "0"}, *inner],
            "bonds": [{"id": f"b{i}", "from": "J", "to": f"c{i}", "to_port": "p"} for i in range(width)],
            "ports": {"p": {"element": "J"}},
        }
    return {
        "format": "bondstudio-model",
        "version": 2,
        "name": "fan-out",
        "elements": [
            {"id": "S", "type": "Se", "parameters": {"effort": 1}},
            {"id": "top", "type": "module", "module": "m0"},
        ],
        "bonds": [{"id": "in", "from": "S", "to": "top", "to_port": "p"}],
        "modules": modules,
    }


@pytest.fixture
def no_expansion(monkeypatch):
    """Fail the test if anything tries to expand the modules (the refusal must come first)."""
    calls = []

    def refuse(doc):
        calls.append(doc)
        raise AssertionError("the modules were expanded before the size was checked")

    monkeypatch.setattr(engine, "flatten", refuse)
    engine.clear_cache()
    return calls


def test_the_fan_out_documents_are_small():
    assert len(json.dumps(fan_out(4, 8))) < 5_000
    assert expansion(parse_document(fan_out(4, 8))).elements > 12_000


@pytest.mark.parametrize("route", ["/api/analyze", "/api/simulate", "/api/validate", "/api/power"])
def test_nested_modules_past_the_limit_are_refused_naming_the_module(client, no_expansion, route):
    start = time.perf_counter()
    r = client.post(route, json={"model": fan_out(4, 8)})
    elapsed = time.perf_counter() - start
    p = assert_problem(r, 422, code="too-large-expansion", field="model.modules.m0", element="top")
    assert "module m0 (instance top)" in p["message"] and "5000" in p["message"]
    assert not no_expansion
    assert elapsed < 5  # generous: expanding it took 9 s; counting it takes microseconds


def test_a_deep_fan_out_names_the_innermost_module_past_the_limit(client, no_expansion):
    # 8 levels of 8: 50 million elements. m4 alone (8**4 cells) is past the limit, m5 is not.
    r = client.post("/api/analyze", json={"model": fan_out(8, 8)})
    p = assert_problem(r, 422, code="too-large-expansion", field="model.modules.m4", element="top")
    assert "instance top/c0/c0/c0/c0" in p["message"]
    assert not no_expansion


def test_saving_such_a_model_is_refused_too(client, no_expansion):
    r = client.post("/api/models", json={"model": fan_out(5, 8)})
    assert_problem(r, 422, code="too-large-expansion")


def test_a_module_that_contains_itself_is_named(client, no_expansion):
    doc = fan_out(2, 2)
    doc["modules"]["m2"]["elements"].append({"id": "again", "type": "module", "module": "m1"})
    doc["modules"]["m2"]["bonds"].append({"id": "loop", "from": "J", "to": "again", "to_port": "p"})
    p = assert_problem(client.post("/api/analyze", json={"model": doc}), 422, code="module-cycle")
    assert "m1 > m2 > m1" in p["message"]


def test_the_count_is_what_flatten_makes():
    for levels, width in ((1, 5), (2, 4), (3, 3)):
        doc = parse_document(fan_out(levels, width))
        counted, flat = expansion(doc), flatten(doc).document
        assert (counted.elements, counted.bonds) == (len(flat.elements), len(flat.bonds))


def test_the_limits_follow_the_settings(settings):
    from fastapi.testclient import TestClient

    with TestClient(create_app(settings.with_(max_elements=100))) as small:
        assert_problem(small.post("/api/analyze", json={"model": fan_out(2, 6)}), 422, code="too-large-expansion")
    with TestClient(create_app(settings)) as default:
        assert default.post("/api/analyze", json={"model": fan_out(2, 6)}).status_code == 200


def test_an_analysis_past_its_budget_is_stopped_and_not_cached(settings):
    from fastapi.testclient import TestClient

    engine.clear_cache()
    doc = fan_out(3, 8)  # 1,610 elements: well under the limit, but some tenths of a second to analyse
    with TestClient(create_app(settings.with_(analysis_budget=0.01))) as hurried:
        assert_problem(hurried.post("/api/analyze", json={"model": doc}), 422, code="analysis-budget", field="model")
    with TestClient(create_app(settings)) as patient:
        r = patient.post("/api/analyze", json={"model": doc})
        assert r.status_code == 200, r.text
        assert r.json()["ok"] is True


# -- a runaway whose client has gone ---------------------------------------------------------


def runaway(oscillator: dict) -> dict:
    """A stiff oscillator under an explicit method: RK45 needs about 10**9 steps for it."""
    doc = copy.deepcopy(oscillator)
    doc["parameters"]["k"]["value"] = 1e12
    doc["simulation"].update({"method": "RK45", "t_end": 1000.0, "points": 11})
    return doc


class InProcessServer:
    """The app under uvicorn in a thread of this process (so the test can count its work)."""

    def __init__(self, app):
        self.port = free_port()
        self.server = uvicorn.Server(uvicorn.Config(app, host="127.0.0.1", port=self.port, log_level="warning"))
        self.thread = threading.Thread(target=self.server.run, daemon=True)

    def __enter__(self) -> InProcessServer:
        self.thread.start()
        deadline = time.monotonic() + 30
        while not self.server.started:
            assert time.monotonic() < deadline, "the server did not start"
            time.sleep(0.02)
        return self

    def __exit__(self, *exc) -> None:
        self.server.should_exit = True
        self.thread.join(30)


@pytest.fixture
def rhs_calls(monkeypatch):
    """Count the right-hand-side calls of every simulation run through the API."""
    calls = [0]
    make = running._CancellableSystem.make

    def counting_make(self, parameters, deadline=float("inf"), **options):
        rhs, point = make(self, parameters, deadline, **options)

        def counted(t, x):
            calls[0] += 1
            return rhs(t, x)

        return counted, point

    monkeypatch.setattr(running._CancellableSystem, "make", counting_make)
    return calls


def _post_raw(port: int, path: str, body: dict) -> socket.socket:
    data = json.dumps(body).encode()
    sock = socket.create_connection(("127.0.0.1", port), timeout=10)
    sock.sendall(
        b"POST " + path.encode() + b" HTTP/1.1\r\nHost: 127.0.0.1\r\nContent-Type: application/json\r\n"
        b"Content-Length: " + str(len(data)).encode() + b"\r\n\r\n" + data
    )
    return sock


def _settles(calls: list[int], within: float) -> bool:
    """The count stops growing for a whole second, within ``within`` seconds."""
    deadline = time.monotonic() + within
    while time.monotonic() < deadline:
        before = calls[0]
        time.sleep(1.0)
        if calls[0] == before:
            return True
    return False


def test_a_runaway_simulation_stops_when_its_client_disconnects(settings, oscillator, rhs_calls):
    app = create_app(settings.with_(time_budget=120.0))
    with InProcessServer(app) as server:
        sock = _post_raw(server.port, "/api/simulate", {"model": runaway(oscillator)})
        deadline = time.monotonic() + 30
        while rhs_calls[0] < 1000:  # it is integrating
            assert time.monotonic() < deadline, "the runaway did not start"
            time.sleep(0.05)
        assert not _settles(rhs_calls, 1.5), "the runaway should keep running while its client waits"
        sock.close()
        # Its budget would let it run for two minutes; it stops within a poll and a step.
        assert _settles(rhs_calls, 15), "the simulation went on after its client had gone"
        stopped_at = rhs_calls[0]
        time.sleep(1.0)
        assert rhs_calls[0] == stopped_at


def test_a_runaway_with_its_client_still_there_stops_at_the_time_budget(settings, oscillator):
    from fastapi.testclient import TestClient

    with TestClient(create_app(settings.with_(time_budget=0.5))) as c:
        assert_problem(c.post("/api/simulate", json={"model": runaway(oscillator)}), 422, code="time-budget")


def test_the_analysis_caches_hold_hashes_not_documents():
    """Keys of the analysis and flattening caches are fixed-size hashes: at the size limit, 128
    cached documents as their full JSON would have held 640 MB of keys."""
    finger = parse_document((REPO_ROOT / "models" / "two_link_finger.json").read_text())
    engine.clear_cache()
    engine.analyze(finger)
    assert engine._FLAT and engine._CACHE
    for key in [*engine._FLAT, *engine._CACHE]:
        assert len(key) == 64 and all(c in "0123456789abcdef" for c in key), key[:80]
