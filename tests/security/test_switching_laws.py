"""Silently wrong results: a switching law that an integrator steps over, and counts that hide work.

A diode (an R whose flow law is ``e/R_on if e > 0 else 0``) in series with a capacitor, driven by
``2*sin(3*t)``, the capacitor starting at a charge of 0.05: at t = 0 the diode is off, the
right-hand side is zero, and LSODA with no step limit stepped over the whole span, returning 0.05
at every output time (the right answer charges to about 0.19 by t = 0.5). Every method is
checked here against an independent solution: the same circuit written by hand for scipy, with
the switching instants located as events and each piece integrated at tight tolerances.
"""

from __future__ import annotations

import copy
import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

import bondstudio as bs
import bondstudio.solving.integrators as integrators
import bondstudio.solving.simulate as stepping

R_ON, C0, Q0 = 4.0, 1.0, 0.05
T_END, POINTS = 4.0, 201  # two half-waves of conduction, one switch off and one back on

DIODE = {
    "format": "bondstudio-model",
    "version": 2,
    "name": "half-wave rectifier charging a capacitor",
    "parameters": {"R_on": {"value": R_ON}, "C0": {"value": C0}},
    "elements": [
        {"id": "V", "type": "Se", "parameters": {"effort": "2*sin(3*t)"}},
        {"id": "J", "type": "1"},
        {"id": "D", "type": "R", "parameters": {"flow_law": "e/R_on if e > 0 else 0"}},
        {"id": "Cap", "type": "C", "parameters": {"compliance": "C0"}, "initial": Q0},
    ],
    "bonds": [
        {"id": "b1", "from": "V", "to": "J"},
        {"id": "b2", "from": "J", "to": "D"},
        {"id": "b3", "from": "J", "to": "Cap"},
    ],
    "simulation": {"t_end": T_END, "points": POINTS},
}


def reference_charge(t_out: np.ndarray) -> np.ndarray:
    """The capacitor's charge, by hand: off, q stays; on, dq/dt = (2 sin 3t - q/C)/R_on; the
    diode switches where its effort 2 sin 3t - q/C crosses 0 (events, then a restart). Steps
    are capped at 1 ms: an event is seen only where its sign changes between two steps."""

    def diode_effort(t, q):
        return 2.0 * math.sin(3.0 * t) - q[0] / C0

    def on(t, q):
        return [diode_effort(t, q) / R_ON]

    def off(t, q):
        return [0.0]

    diode_effort.terminal = True
    t, q, conducting = 0.0, Q0, diode_effort(0.0, [Q0]) > 0
    pieces = []
    while t < t_out[-1]:
        diode_effort.direction = -1.0 if conducting else 1.0
        sol = solve_ivp(
            on if conducting else off,
            (t, t_out[-1]),
            [q],
            method="DOP853",
            rtol=1e-12,
            atol=1e-14,
            events=diode_effort,
            dense_output=True,
            max_step=1e-3,
        )
        assert sol.success
        pieces.append((t, sol.t[-1], sol.sol))
        # step past the event so that the next piece does not stop at once where it starts
        t, q, conducting = sol.t[-1] + 1e-12, float(sol.y[0, -1]), not conducting
    out = np.empty_like(t_out)
    for i, ti in enumerate(t_out):
        start, end, dense = next(p for p in pieces if p[0] <= ti <= p[1] + 1e-9)
        out[i] = dense(min(ti, end))[0]
    return out


@pytest.fixture(scope="module")
def diode():
    return bs.parse_document(copy.deepcopy(DIODE))


@pytest.fixture(scope="module")
def reference():
    return reference_charge(np.linspace(0.0, T_END, POINTS))


def test_reference_switches_and_charges_as_the_issue_says(reference):
    t = np.linspace(0.0, T_END, POINTS)
    assert reference[0] == Q0
    assert reference[np.searchsorted(t, 0.5)] == pytest.approx(0.19, abs=0.01)
    # the diode turns off before the source's half-wave ends, the charge then stays put
    flat = np.abs(np.diff(reference)) < 1e-12
    assert flat.any() and not flat.all()


#: The error each method may make on the diode at the default step (the output interval, 0.02 s):
#: the adaptive ones their tolerance's, the fixed-step teaching methods their order's.
DIODE_ERROR = {"Euler": 5e-3, "SymplecticEuler": 5e-3, "RK4": 1e-5}


@pytest.mark.parametrize("method", sorted(bs.INTEGRATORS))
def test_every_method_follows_the_switching_diode(diode, reference, method):
    r = bs.simulate(diode, method=method)
    error = np.max(np.abs(r["Cap.q"] - reference))
    assert error < DIODE_ERROR.get(method, 1e-5), (method, error)
    assert r.stats["max_step"] == pytest.approx(T_END / (POINTS - 1))
    assert r.stats["warnings"] == []


def test_uncapped_lsoda_steps_over_the_diode_and_is_warned_about(diode, reference):
    """What the default step limit prevents: no limit, LSODA sees the zero right-hand side at
    t = 0 only, and its result is the initial charge throughout. The run says so."""
    r = bs.simulate(diode, method="LSODA", max_step=math.inf)
    assert np.max(np.abs(r["Cap.q"] - reference)) > 0.1  # silently wrong without the limit...
    (warning,) = r.stats["warnings"]  # ...but no longer silent
    assert warning["code"] == "few-steps" and warning["severity"] == "warning"
    assert warning["field"] == "max_step" and r.stats["nfev"] < POINTS - 1


def test_the_api_returns_the_warning_and_the_right_answer(client):
    doc = copy.deepcopy(DIODE)
    right = client.post("/api/simulate", json={"model": doc, "t_end": 2.0, "points": 201})
    assert right.status_code == 200, right.text
    assert right.json()["series"]["Cap.q"][50] == pytest.approx(0.19, abs=0.01)  # t = 0.5
    assert right.json()["stats"]["warnings"] == []
    stepped_over = client.post("/api/simulate", json={"model": doc, "t_end": 2.0, "points": 201, "max_step": 1e9})
    assert stepped_over.status_code == 200
    assert [w["code"] for w in stepped_over.json()["stats"]["warnings"]] == ["few-steps"]


def test_an_explicit_max_step_is_kept(diode):
    r = bs.simulate(diode, max_step=1e-3, t_end=0.5, points=11)
    assert r.stats["max_step"] == 1e-3 and r.stats["warnings"] == []


def test_lsoda_losing_a_decayed_state_is_repeated_with_bdf_and_said(monkeypatch):
    """A joint stopped by tanh friction decays through the smallest floats; LSODA, its step
    capped and its Jacobian estimated by differences, turns that into NaN while reporting
    success. The run is repeated with BDF. (With the analytic Jacobian LSODA keeps it finite.)"""
    doc = bs.parse_document(
        {
            "name": "coasting joint",
            "parameters": {"J": {"value": 1e-5}, "Tc": {"value": 1e-4}, "w_s": {"value": 1e-4}, "w0": {"value": 2.0}},
            "elements": [
                {"id": "w", "type": "1"},
                {"id": "J", "type": "I", "parameters": {"inertance": "J"}, "initial": "J*w0"},
                {"id": "B", "type": "R", "parameters": {"effort_law": "Tc*tanh(f/w_s)"}},
            ],
            "bonds": [{"id": "b2", "from": "w", "to": "J"}, {"id": "b3", "from": "w", "to": "B"}],
        }
    )
    exact = bs.simulate(doc, t_end=0.5, points=1001, rtol=1e-8, atol=1e-12, method="LSODA")
    assert np.all(np.isfinite(exact["J.p"])) and exact.stats["solved_by"] == "LSODA"
    monkeypatch.setattr(integrators, "ANALYTIC_JACOBIAN", False)
    r = bs.simulate(doc, t_end=0.5, points=1001, rtol=1e-8, atol=1e-12, method="LSODA")
    assert np.all(np.isfinite(r["J.p"]))
    assert r.stats["solved_by"] == "BDF"
    assert [w["code"] for w in r.stats["warnings"]] == ["integrator-fallback"]
    np.testing.assert_allclose(exact["J.p"], r["J.p"], rtol=1e-5, atol=1e-10)


def test_a_state_that_goes_to_infinity_is_an_error_not_nulls(oscillator):
    """Blow-up within the span (dx/dt = x**2 from 1 reaches infinity at t = 1)."""
    doc = bs.parse_document(
        {
            "name": "blow-up",
            "elements": [
                {"id": "z", "type": "0"},
                {"id": "K", "type": "C", "parameters": {"compliance": 1.0}, "initial": 1.0},
                {"id": "S", "type": "Sf", "parameters": {"flow": "K.q**2"}},
            ],
            "bonds": [{"id": "a", "from": "S", "to": "z"}, {"id": "b", "from": "z", "to": "K"}],
        }
    )
    with pytest.raises(bs.SimulationError) as info:
        bs.simulate(doc, t_end=2.0, points=21, method="RK45")
    assert info.value.diagnostics[0].code in ("not-finite", "integration-failed", "arithmetic")


# -- the true count of right-hand-side calls ----------------------------------------------------


@pytest.mark.parametrize("method", sorted(bs.INTEGRATORS))
def test_nfev_counts_every_call_of_the_right_hand_side(monkeypatch, oscillator, method):
    """A wrapper around the right-hand side the integrator is given counts its calls, by itself;
    simulate's ``nfev`` must be that count (scipy's figure is kept as ``nfev_scipy``)."""
    counted = {"calls": 0}
    real = stepping.solver_maker

    def counting_maker(*args, **kwargs):
        new = real(*args, **kwargs)

        def counted_new(fun, t, x):
            def counted_fun(t, x):
                counted["calls"] += 1
                return fun(t, x)

            return new(counted_fun, t, x)

        return counted_new

    monkeypatch.setattr(stepping, "solver_maker", counting_maker)
    doc = bs.parse_document(oscillator)
    r = bs.simulate(doc, method=method, t_end=2.0, points=201)
    assert r.stats["nfev"] == counted["calls"] > 0
    if method in ("Radau", "BDF"):  # their finite-difference Jacobians call it outside scipy's count
        assert r.stats["nfev"] > r.stats["nfev_scipy"]
        assert r.stats["njev"] >= 1
    else:
        assert r.stats["nfev"] >= r.stats["nfev_scipy"]


def test_nfev_of_the_finger_includes_the_jacobian_calls(monkeypatch):
    """The two-link finger (44 states) with Radau and no step limit: with finite-difference
    Jacobians scipy counted 2,699 calls where the model was evaluated 6,659 times, the estimated
    Jacobians making up the difference (``nfev_jacobian``); with the analytic Jacobian every call
    is one of scipy's and none is a Jacobian's."""
    doc = bs.load_document(bs_models() / "two_link_finger.json")
    monkeypatch.setattr(integrators, "ANALYTIC_JACOBIAN", False)
    r = bs.simulate(doc, method="Radau", max_step=math.inf)
    assert r.stats["jacobian"] == "finite-differences"
    assert r.stats["nfev"] >= r.stats["nfev_scipy"] + r.stats["njev"] * 44
    assert r.stats["nfev_jacobian"] == r.stats["nfev"] - r.stats["nfev_scipy"]
    monkeypatch.setattr(integrators, "ANALYTIC_JACOBIAN", True)
    fast = bs.simulate(doc, method="Radau", max_step=math.inf)
    assert fast.stats["jacobian"] == "analytic" and fast.stats["nfev_jacobian"] == 0
    assert fast.stats["nfev"] == fast.stats["nfev_scipy"]
    assert fast.stats["jacobian_evaluations"] == fast.stats["njev"] > 0


def bs_models():
    from pathlib import Path

    return Path(__file__).resolve().parents[2] / "models"
