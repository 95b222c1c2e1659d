"""POST /api/sensitivity: the answer's shape, the oscillator's sensitivities against its own
forward sensitivity equations, and every bad field named."""

from __future__ import annotations

import math

import numpy as np
from api_helpers import assert_problem, fixture_model
from scipy.integrate import solve_ivp

# the fixture oscillator: m = 1, k = 100, b = 2, F = F0 sin(10 t), 2 s
M, K, B, F0 = 1.0, 100.0, 2.0, 1.0


def body(**more) -> dict:
    return {"model": fixture_model(), "outputs": ["K.q"], "vary": ["k", "b", "F0"], **more}


def test_the_oscillator_sensitivities_match_its_forward_sensitivity_equations(client):
    r = client.post("/api/sensitivity", json=body())
    assert r.status_code == 200, r.text
    data = r.json()
    assert data["outputs"] == ["K.q"] and data["parameters"] == ["k", "b", "F0"]
    assert data["values"] == {"k": K, "b": B, "F0": F0} and data["runs"] == 7
    t = np.array(data["t"])

    def rhs(s, z):  # x'' = (F0 sin 10s - b x' - k x) / m, and its derivatives in k and b
        x, v, xk, vk, xb, vb = z
        return [
            v,
            (F0 * math.sin(10 * s) - B * v - K * x) / M,
            vk,
            (-B * vk - K * xk - x) / M,
            vb,
            (-B * vb - K * xb - v) / M,
        ]

    ref = solve_ivp(rhs, (0, t[-1]), [0.0] * 6, t_eval=t, rtol=1e-11, atol=1e-14, method="DOP853").y
    dk = np.array(data["derivative"]["K.q"]["k"], dtype=float)
    np.testing.assert_allclose(dk, ref[2], atol=1e-5 * np.abs(ref[2]).max())
    db = np.array(data["derivative"]["K.q"]["b"], dtype=float)
    np.testing.assert_allclose(db, ref[4], atol=1e-5 * np.abs(ref[4]).max())
    # the response is linear in the force: (F0 / x) dx/dF0 = 1 wherever it is given
    s_f = [v for v in data["normalised"]["K.q"]["F0"] if v is not None]
    assert len(s_f) > 150 and np.allclose(s_f, 1.0, atol=1e-4)
    assert data["normalised"]["K.q"]["k"][0] is None  # x(0) = 0: not given there
    assert {r["parameter"] for r in data["ranking"]["K.q"]} == {"k", "b", "F0"}


def test_bad_fields_are_named(client):
    assert_problem(client.post("/api/sensitivity", json=body(vary=["nope"])), 422, field="vary[0]")
    assert_problem(client.post("/api/sensitivity", json=body(outputs=["K.q", "<img src=x>"])), 422, field="outputs[1]")
    assert_problem(client.post("/api/sensitivity", json=body(outputs=[])), 422, field="outputs")
    assert_problem(client.post("/api/sensitivity", json=body(step=0.5)), 422, field="step")
    assert_problem(client.post("/api/sensitivity", json=body(parameters={"zz": 1.0})), 422, field="parameters.zz")
    assert_problem(client.post("/api/sensitivity", json=body(points=10**7)), 422, field="points")
    broken = fixture_model()
    broken["elements"][2]["type"] = "Nope"
    assert_problem(client.post("/api/sensitivity", json=body(model=broken)), 422, element="M")


def test_the_default_varies_the_parameters_given_as_numbers(client):
    r = client.post("/api/sensitivity", json={"model": fixture_model(), "outputs": ["K.q"], "points": 51})
    assert r.status_code == 200, r.text
    assert r.json()["parameters"] == ["m", "k", "b", "F0"]


def test_the_whole_request_has_the_time_budget(client, monkeypatch):
    """Each run is within the simulation time budget, and so are all of them together: past it
    no further run starts, and the answer is a 422 naming what to vary less (a clock that moves
    a long way between runs stands for slow runs)."""
    from itertools import count

    from bondstudio.services import sensitivities

    ticks = count(0.0, 1e6)
    monkeypatch.setattr(sensitivities, "perf_counter", lambda: next(ticks))
    r = client.post("/api/sensitivity", json=body())
    assert_problem(r, 422, field="vary", code="time-budget")
    assert "after 1 runs" in r.json()["detail"][0]["message"]
