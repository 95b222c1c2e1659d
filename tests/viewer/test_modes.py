"""A mode played in the 3D view (bondstudio.viewer.modes, issue #14): the synthetic frames follow
the mode's shape about the operating point, against a Jacobian and eigenvector computed here
by central differences of the compiled right-hand side (independent of the linearisation)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from viewer_helpers import MODELS, model

import bondstudio as bs
from bondstudio.core import expressions as ex
from bondstudio.core.diagnostics import ModelError
from bondstudio.pipeline.analysis import analyze, flattened
from bondstudio.solving.simulate import parameter_values
from bondstudio.viewer.kinematics import motion
from bondstudio.viewer.modes import FRAMES_PER_PERIOD, mode_result, operating_state

NAME = "string_tube_unlike_pretensioned"


@pytest.fixture(scope="module")
def tube():
    """The pretensioned string tube at its initial state, its four storage states' Jacobian and
    the oscillating mode (largest imaginary part) of it."""
    doc = bs.load_document(MODELS / f"{NAME}.json")
    _, system, compiled = analyze(doc).simulable()
    values = parameter_values(flattened(doc).document, system.parameters, {})
    rhs, _ = compiled.make(tuple(values[n] for n in system.parameters))
    names = [st.name for st in system.states]
    x0 = np.array([ex.evaluate(st.initial, lambda k: values[k[4:]]) for st in system.states], dtype=float)
    storage = [i for i, n in enumerate(names) if n.endswith((".p", ".q"))]
    a = np.zeros((len(storage), len(storage)))
    for col, j in enumerate(storage):
        h = 1e-7 * max(1.0, abs(x0[j]))
        e = np.zeros_like(x0)
        e[j] = h
        diff = (np.asarray(rhs(0.0, x0 + e)) - np.asarray(rhs(0.0, x0 - e))) / (2 * h)
        a[:, col] = diff[storage]
    w, vectors = np.linalg.eig(a)
    k = int(np.argmax(w.imag))
    v = vectors[:, k]
    shape = {names[i]: [float(v[c].real), float(v[c].imag)] for c, i in enumerate(storage)}
    return doc, names, x0, values, w[k], shape


def _played(tube, amplitude=0.2):
    doc, names, x0, values, lam, shape = tube
    t, series = mode_result(doc, {}, dict(zip(names, x0)), [lam.real, lam.imag], shape, amplitude)
    return t, series


def test_the_states_of_the_shape_follow_it(tube):
    """Each state of the shape is x0 + s Re(v e^{2 pi i t}) with one scale s for all of them."""
    _, names, x0, _, _, shape = tube
    t, series = _played(tube)
    assert len(t) == 3 * FRAMES_PER_PERIOD + 1 and t[-1] == pytest.approx(3.0)
    v = np.array([complex(*shape[n]) for n in shape])
    v = v / np.max(np.abs(v))
    wave = np.real(v[:, None] * np.exp(2j * math.pi * t)[None, :])
    moved = np.array([series[n] - x0[names.index(n)] for n in shape])
    s = float(np.sum(moved * wave) / np.sum(wave * wave))
    assert s > 0
    assert np.max(np.abs(moved - s * wave)) <= 1e-9 * np.max(np.abs(moved))
    # the string stretches swing: not a mode of the links alone
    assert np.ptp(series["Ks1.q"]) > 0 and np.ptp(series["JA.p"]) > 0


def test_an_observer_swings_as_its_integrand_says(tube):
    """thetaA (an observer, not in the shape) is the integral of wA.f = JA.p / JA over the real
    time of the motion: theta - theta0 = s / JA * Re(v_p (e^{i w tau} - 1) / (i w))."""
    _, names, x0, values, lam, shape = tube
    t, series = _played(tube)
    omega = abs(lam)
    tau = t * 2 * math.pi / omega
    p = series["JA.p"]
    theta0 = x0[names.index("thetaA")]
    expected = theta0 + np.concatenate([[0.0], np.cumsum((p[1:] + p[:-1]) / 2 * np.diff(tau))]) / values["JA"]
    assert np.max(np.abs(series["thetaA"] - expected)) < 1e-9
    # and, closed form: the swing of the momentum's phasor integrated
    v = np.array([complex(*shape[n]) for n in shape])
    top = np.max(np.abs(v))
    vp = complex(*shape["JA.p"]) / top
    s = (p[0] - x0[names.index("JA.p")]) / vp.real
    closed = theta0 + s / values["JA"] * np.real(vp * (np.exp(1j * omega * tau) - 1) / (1j * omega))
    assert np.max(np.abs(series["thetaA"] - closed)) < 2e-3 * np.ptp(closed)


@pytest.mark.parametrize("amplitude", [0.05, 0.3])
def test_the_amplitude_is_the_largest_turn_of_a_link(tube, amplitude):
    doc, *_, values, _, _ = tube
    t, series = _played(tube, amplitude)
    m = motion(doc.scene, t, series, values)
    turns = []
    for rotation, _ in m.links.values():
        rel = np.einsum("nij,kj->nik", rotation, rotation[0])
        turns.append(np.max(np.arccos(np.clip((np.trace(rel, axis1=1, axis2=2) - 1) / 2, -1, 1))))
    assert max(turns) == pytest.approx(amplitude, rel=1e-4)


def test_bad_shapes_and_amplitudes_name_the_field(tube):
    doc, names, x0, _, lam, shape = tube
    at = dict(zip(names, x0))
    with pytest.raises(ModelError) as err:
        mode_result(doc, {}, at, [lam.real, lam.imag], {"__proto__": [1.0, 0.0]}, 0.2)
    assert err.value.diagnostics[0].field == "shape.__proto__"
    with pytest.raises(ModelError) as err:
        mode_result(doc, {}, at, [lam.real, lam.imag], {n: [0.0, 0.0] for n in shape}, 0.2)
    assert err.value.diagnostics[0].field == "shape"
    with pytest.raises(ModelError) as err:
        mode_result(doc, {}, at, [lam.real, lam.imag], shape, 5.0)
    assert err.value.diagnostics[0].field == "amplitude"


def test_the_operating_point_at_a_time_is_the_run_there(tube):
    doc, names, x0, *_ = tube
    assert operating_state(doc, {}, 0.0) == pytest.approx(dict(zip(names, x0)))
    r = bs.simulate(doc, t_end=0.5, points=2)
    assert operating_state(doc, {}, 0.5) == pytest.approx({n: r.series[n][-1] for n in names})


def test_the_route_plays_the_mode(http, tube):
    _, names, _, _, lam, shape = tube
    body = {"model": model(NAME), "at": {"t": 0}, "eigenvalue": [lam.real, lam.imag], "shape": shape, "amplitude": 0.2}
    r = http.post("/api/viewer/tab-modes/mode", json=body)
    assert r.status_code == 200, r.text
    state = r.json()
    assert state["playing"] and state["loop"] and state["frames"] == 3 * FRAMES_PER_PERIOD + 1
    assert state["t_end"] == pytest.approx(3.0)
    assert "Hz" in state["name"]
    bad = http.post("/api/viewer/tab-modes/mode", json=body | {"shape": {"nope.q": [1, 0]}})
    assert bad.status_code == 422
    assert bad.json()["detail"][0]["field"] == "shape.nope.q"
    eq = http.post("/api/viewer/tab-modes/mode", json=body | {"at": "equilibrium"})
    assert eq.status_code == 422 and eq.json()["detail"][0]["field"] == "at"
    # the linearisation's own operating point (an equilibrium's, say) is used as sent
    x0 = {n: 0.0 for n in names} | {"thetaA": 0.5, "thetaP": 2.0}
    given = http.post("/api/viewer/tab-modes/mode", json=body | {"at": "equilibrium", "state": x0})
    assert given.status_code == 200, given.text
    short = http.post("/api/viewer/tab-modes/mode", json=body | {"state": {"thetaA": 0.5}})
    assert short.status_code == 422 and short.json()["detail"][0]["field"] == "state"
