"""End stops as impacts (issue #15): a Stop's limit reached is an impulse with restitution.

Checked against closed forms: a ball dropped on a Stop bounces at ``t1 = sqrt(2 h0 / g)``,
``t_{n+1} = t_n + 2 e^n v1 / g`` to apexes ``e^(2n) h0`` and comes to rest as its rebound falls
below what the tolerances resolve, short of its Zeno point ``t1 + 2 e v1 / (g (1 - e))`` by the
tail of bounces it cannot see, resting there on the contact effort ``m g``; with e = 1 it keeps
its energy, with e = 0 it sticks at once. Two masses meeting through a stop on their relative
velocity share the impulse so their momentum is conserved and their relative velocity reversed
times e; a CompliantJoint with ``stop_model: "impulse"`` rebounds from its stop at the free
rotor's closed-form times; every integrator lands the impact; bad stops are refused naming the
element and the field.
"""

from __future__ import annotations

import math
import threading

import numpy as np
import pytest
from fastapi.testclient import TestClient

import bondstudio as bs
from bondstudio.analyses import linearize, power
from bondstudio.api import create_app
from bondstudio.core import budget
from bondstudio.core.diagnostics import ModelError
from bondstudio.settings import Settings
from bondstudio.solving import impacts
from tests.engine.engine_helpers import bond, el, model
from tests.models.test_joint_stops import ANGLE_MAX, IZ, TAU, rotor

M, G, H0 = 2.0, 9.81, 1.0
V1 = math.sqrt(2 * G * H0)  # the speed at the first impact
T1 = math.sqrt(2 * H0 / G)
TIGHT = {"rtol": 1e-10, "atol": 1e-12}


def ball(restitution: float = 0.5, t_end: float = 3.0, points: int = 3001, **stop):
    """Gravity (Se) on a ball (I) at the 1-junction of its upward velocity, whose height is the
    displacement of a Stop with its floor at 0."""
    return model(
        [
            el("g", "Se", effort="-m*g0"),
            el("v", "1"),
            el("ball", "I", inertance="m", initial=0.0),
            el("floor", "Stop", initial="h0", **{"lower": 0, "restitution": restitution, **stop}),
        ],
        [bond("b1", "g", "v"), bond("b2", "v", "ball"), bond("b3", "v", "floor")],
        parameters={"m": M, "g0": G, "h0": H0},
        simulation={"t_end": t_end, "points": points},
    )


def impact_times(e: float, n: int) -> np.ndarray:
    """t1 = sqrt(2 h0/g), then each flight lasts 2 e^k v1 / g."""
    return T1 + np.concatenate([[0.0], np.cumsum([2 * e**k * V1 / G for k in range(1, n)])])


def height(t: np.ndarray, e: float, times: np.ndarray) -> np.ndarray:
    """The ball's height: a parabola from h0, then one per flight from the floor at e^k v1."""
    out = H0 - G * t**2 / 2
    for k, tk in enumerate(times):
        s = t - tk
        flight = s >= 0
        out = np.where(flight, e ** (k + 1) * V1 * s - G * s**2 / 2, out)
    return out


def kinds(r: bs.Result) -> list[str]:
    return [e["kind"] for e in r.stats["events"]]


# -- the bouncing ball ---------------------------------------------------------------------------


def test_the_ball_bounces_at_the_closed_form_times_and_heights_and_rests_on_its_weight():
    e = 0.5
    r = bs.simulate(ball(e), **TIGHT)
    # it rests after the first rebound whose rise v^2 / 2g is below atol (rtol |floor| is 0 here)
    n = next(k for k in range(1, 100) if (e**k * V1) ** 2 / (2 * G) <= TIGHT["atol"])
    assert kinds(r) == ["impact"] * n + ["rest"]
    got = np.array([x["t"] for x in r.stats["events"] if x["kind"] == "impact"])
    expected = impact_times(e, n)
    np.testing.assert_allclose(got, expected, rtol=1e-9)
    assert all(x["element"] == "floor" and x["relation"] == "floor.q <= 0" for x in r.stats["events"])
    # the apex of each flight, from its duration: (g dt / 2)^2 / 2g = e^(2k) h0
    apex = (G * np.diff(got[:8]) / 2) ** 2 / (2 * G)
    np.testing.assert_allclose(apex, H0 * e ** (2 * np.arange(1, 8)), rtol=1e-9)
    flying = r.t < got[-1]
    np.testing.assert_allclose(r["floor.q"][flying], height(r.t[flying], e, got), atol=1e-9)
    # the rest: at the last impact, short of the Zeno point by the tail the tolerance cannot see
    t_rest = r.stats["events"][-1]["t"]
    zeno = T1 + 2 * e * V1 / (G * (1 - e))
    assert t_rest == got[-1]
    assert zeno - t_rest == pytest.approx(2 * e**n * V1 / (G * (1 - e)), rel=1e-3)
    assert 0 < zeno - t_rest < 2e-6
    resting = r.t > t_rest
    np.testing.assert_allclose(r["b3.e"][resting], -M * G, rtol=1e-12)  # the floor holds its weight
    assert np.max(np.abs(r["b3.e"][~resting])) == 0.0  # free, the stop's effort is 0
    np.testing.assert_allclose(r["b2.e"][resting], 0.0, atol=1e-12)  # no net force on the ball
    assert np.max(np.abs(r["ball.p"][resting])) < 1e-12
    assert np.max(np.abs(r["floor.q"][resting])) < 1e-12
    (note,) = [w for w in r.stats["warnings"] if w["code"] == "resting"]
    assert note["severity"] == "info" and note["elements"] == ["floor"] and f"after {n} impacts" in note["message"]


def test_the_energy_the_impacts_take_closes_the_energy_balance():
    """Each impact takes (1 - e^2) of the ball's kinetic energy, so after the n-th the stop has
    taken m g h0 (1 - e^(2n)); with it the power view's balance closes (to the solver's tolerance:
    the sources' work is integrated with energy=True)."""
    e = 0.5
    r = bs.simulate(ball(e), energy=True, **TIGHT)
    impacts_at = np.array([x["t"] for x in r.stats["events"] if x["kind"] == "impact"])
    taken = np.array([np.count_nonzero(impacts_at < ti) for ti in r.t])
    np.testing.assert_allclose(r["floor.W"], M * G * H0 * (1 - e ** (2 * taken)), rtol=1e-9, atol=1e-9)
    balance = power.energy_balance(r)
    assert np.max(np.abs(balance["error"])) < 1e-8 * M * G * H0
    assert balance["dissipated"][-1] == pytest.approx(M * G * H0, rel=1e-9)  # all of it, at rest on the floor
    (row,) = [row for row in power.power_view(r)["table"] if row["element"] == "floor"]
    assert row["role"] == "dissipated"


def test_a_perfectly_elastic_ball_keeps_its_energy_over_many_bounces():
    r = bs.simulate(ball(1.0, t_end=10.0, points=10001), **TIGHT)
    n = int((10.0 - T1) // (2 * T1)) + 1
    assert kinds(r) == ["impact"] * n
    np.testing.assert_allclose([x["t"] for x in r.stats["events"]], T1 * (1 + 2 * np.arange(n)), rtol=1e-10)
    energy = r["ball.p"] ** 2 / (2 * M) + M * G * r["floor.q"]
    np.testing.assert_allclose(energy, M * G * H0, rtol=1e-8)
    assert np.min(r["floor.q"]) >= -1e-12


def test_a_ball_without_restitution_sticks_at_its_first_impact():
    r = bs.simulate(ball(0.0), **TIGHT)
    assert kinds(r) == ["impact", "rest"]
    assert [x["t"] for x in r.stats["events"]] == pytest.approx([T1, T1], abs=1e-12)
    after = r.t > T1
    assert np.max(np.abs(r["floor.q"][after])) < 1e-12 and np.max(np.abs(r["ball.p"][after])) < 1e-12
    np.testing.assert_allclose(r["b3.e"][after], -M * G, rtol=1e-12)


def test_a_ball_starting_on_the_floor_rests_there_from_the_start():
    doc = ball(0.5)
    doc.elements[3].initial = 0.0
    r = bs.simulate(doc, **TIGHT)
    assert kinds(r) == ["rest"] and r.stats["events"][0]["t"] == 0.0
    assert np.max(np.abs(r["floor.q"])) < 1e-12 and np.max(np.abs(r["ball.p"])) < 1e-12
    np.testing.assert_allclose(r["b3.e"][1:], -M * G, rtol=1e-12)


def test_a_resting_body_leaves_when_the_force_on_it_turns_round():
    """Gravity and a lift that grows past the weight: the ball rests from its first impact (e = 0)
    until the lift exceeds m g at t = 2 s, then rises with the net force (t - 2) m g / 2."""
    doc = ball(0.0, t_end=3.0)
    doc.elements[0].parameters["effort"] = "-m*g0 + m*g0*t/2"
    r = bs.simulate(doc, **TIGHT)
    assert kinds(r) == ["impact", "rest", "leave"]
    t_hit = r.stats["events"][0]["t"]
    # falling: m q'' = -m g (1 - t/2) from h0: q = h0 - g t^2 / 2 + g t^3 / 12
    assert H0 - G * t_hit**2 / 2 + G * t_hit**3 / 12 == pytest.approx(0.0, abs=1e-9)
    assert r.stats["events"][2]["t"] == pytest.approx(2.0, abs=1e-9)
    resting = (r.t > t_hit) & (r.t < 2.0)
    np.testing.assert_allclose(r["b3.e"][resting], -M * G * (1 - r.t[resting] / 2), rtol=1e-9, atol=1e-9)
    s = r.t[r.t > 2.0] - 2.0
    np.testing.assert_allclose(r["floor.q"][r.t > 2.0], G * s**3 / 12, atol=1e-9)  # q''' = g/2 from rest


def test_a_linearisation_sees_the_stop_free_and_the_equations_name_its_effort():
    """A limit is an event, not a linear law: about the start the ball is in free fall,
    d(p)/dt = -m g + 0 p, d(q)/dt = p / m; the state equations read the stop's effort e_floor."""
    lin = linearize.linearize(ball())
    assert lin.states == ["ball.p", "floor.q"]
    np.testing.assert_allclose(lin.A, [[0.0, 0.0], [1 / M, 0.0]], atol=1e-12)
    (momentum, _) = bs.analyze(ball()).system.latex[0]
    assert momentum["latex"] == r"\dot{p}_{ball} = -m g_{0} - e_{floor}"


# -- momentum shared through a stop on a relative velocity -----------------------------------------


def test_two_masses_meeting_at_a_stop_conserve_momentum_and_reverse_their_relative_velocity():
    """A pushed mass (m1, v1) catches up a slower one (m2, v2) a gap d ahead: the Stop limits
    q = x1 - x2 (from -d) at 0 on the 1-junction of v1 - v2 (a 0-junction forms it). The hit is
    where -d + (v1 - v2) t + F t^2 / (2 m1) = 0; the impulse J = (1 + e) vr m1 m2 / (m1 + m2)
    takes J from the first and gives it to the second."""
    m1, m2, v1, v2, d, f, e = 1.0, 3.0, 2.0, 0.5, 0.3, 0.4, 0.6
    doc = model(
        [
            el("push", "Se", effort="F"),
            el("J1", "1"),
            el("mass1", "I", inertance="m1", initial="m1*v1"),
            el("J2", "1"),
            el("mass2", "I", inertance="m2", initial="m2*v2"),
            el("Z", "0"),
            el("rel", "1"),
            el("contact", "Stop", initial="-d", upper=0, restitution="e_c"),
        ],
        [
            bond("b1", "push", "J1"),
            bond("b2", "J1", "mass1"),
            bond("b3", "J1", "Z"),
            bond("b4", "Z", "J2"),
            bond("b5", "J2", "mass2"),
            bond("b6", "Z", "rel"),
            bond("b7", "rel", "contact"),
        ],
        parameters={"m1": m1, "m2": m2, "v1": v1, "v2": v2, "d": d, "F": f, "e_c": e},
        simulation={"t_end": 0.5, "points": 501},
    )
    r = bs.simulate(doc, **TIGHT)
    a = f / (2 * m1)
    t_hit = (-(v1 - v2) + math.sqrt((v1 - v2) ** 2 + 4 * a * d)) / (2 * a)
    assert kinds(r)[0] == "impact" and r.stats["events"][0]["element"] == "contact"
    assert r.stats["events"][0]["relation"] == "contact.q >= 0"
    assert r.stats["events"][0]["t"] == pytest.approx(t_hit, abs=1e-12)
    p_total = m1 * v1 + m2 * v2 + f * r.t
    np.testing.assert_allclose(r["mass1.p"] + r["mass2.p"], p_total, rtol=1e-10)  # through the impact too
    vr = (v1 - v2) + f * t_hit / m1
    impulse = (1 + e) * vr * m1 * m2 / (m1 + m2)
    after = (r.t > t_hit) & (r.t < (r.stats["events"][1]["t"] if len(r.stats["events"]) > 1 else 1.0))
    s = r.t[after] - t_hit
    np.testing.assert_allclose(r["mass1.p"][after], m1 * v1 + f * t_hit - impulse + f * s, rtol=1e-10)
    np.testing.assert_allclose(r["mass2.p"][after], m2 * v2 + impulse, rtol=1e-10)
    relative = r["mass1.p"][after] / m1 - r["mass2.p"][after] / m2
    np.testing.assert_allclose(relative, -e * vr + f * s / m1, rtol=1e-9, atol=1e-12)


# -- the CompliantJoint's impulse stops ------------------------------------------------------------


def test_a_joint_with_impulse_stops_rebounds_at_the_free_rotors_times_and_rests_on_the_torque():
    """The free rotor of tests/models/test_joint_stops.py: Iz q'' = tau reaches angle_max at
    t1 = sqrt(2 Iz angle_max / tau) at w1 = tau t1 / Iz; it leaves at -e w1 and returns after
    2 e t1, and so on: it rests at the Zeno point t1 (1 + 2 e / (1 - e)), the stop then holding
    the torque (stop_torque = -tau)."""
    e = 0.3
    joint = {"angle_max": ANGLE_MAX, "angle_min": -0.2, "stop_model": "impulse", "restitution": e}
    r = bs.simulate(bs.parse_document(rotor(joint, t_end=1.2, points=1201)))
    t1 = math.sqrt(2 * IZ * ANGLE_MAX / TAU)
    hits = [x for x in r.stats["events"] if x["kind"] == "impact"]
    assert hits[0]["element"] == "j__stop" and hits[0]["relation"] == "j__stop.q >= j__angle_hi"
    times = t1 * (1 + np.concatenate([[0.0], np.cumsum([2 * e**k for k in range(1, len(hits))])]))
    np.testing.assert_allclose([x["t"] for x in hits], times, rtol=1e-8)
    assert kinds(r)[-1] == "rest" and r.stats["events"][-1]["t"] < t1 * (1 + 2 * e / (1 - e))
    w1 = TAU * t1 / IZ
    between = (r.t > t1) & (r.t < hits[1]["t"])
    s = r.t[between] - t1
    np.testing.assert_allclose(r["j__angle"][between], ANGLE_MAX - e * w1 * s + TAU * s**2 / (2 * IZ), atol=1e-9)
    assert np.all(r["j__stop_torque"][r.t < r.stats["events"][-1]["t"]] == 0.0)
    resting = r.t > r.stats["events"][-1]["t"]
    np.testing.assert_allclose(r["j__stop_torque"][resting], -TAU, rtol=1e-9)
    np.testing.assert_allclose(r["j__angle"][resting], ANGLE_MAX, atol=1e-9)


@pytest.mark.parametrize(
    "joint,field",
    [
        ({"stop_model": "bouncy"}, "parameters.stop_model"),
        ({"stop_model": "impulse", "restitution": 1.5}, "parameters.restitution"),
        ({"stop_model": "impulse", "restitution": [0.5, 0.5]}, "parameters.restitution"),
    ],
)
def test_bad_impulse_stops_of_a_joint_are_refused_naming_the_field(joint, field):
    with pytest.raises(ModelError) as exc:
        bs.simulate(bs.parse_document(rotor({"angle_max": ANGLE_MAX, **joint})))
    assert any(d.field == field and "j" in d.elements for d in exc.value.diagnostics), exc.value.diagnostics


# -- every integrator --------------------------------------------------------------------------------

#: The fixed-step methods' step and the error of their order at it (on the impact time).
FIXED = {"Euler": (1e-4, 2e-4), "SymplecticEuler": (1e-4, 2e-4), "RK4": (1e-3, 1e-9)}


@pytest.mark.parametrize("method", sorted(bs.INTEGRATORS))
def test_every_integrator_lands_the_impact_and_rebounds_with_e(method):
    e = 0.5
    step, error = FIXED.get(method, (None, 1e-8))
    r = bs.simulate(ball(e, t_end=1.0, points=1001), method=method, max_step=step, **TIGHT)
    times = [x["t"] for x in r.stats["events"]]
    assert kinds(r) == ["impact", "impact"]
    np.testing.assert_allclose(times, impact_times(e, 2), atol=error * 10)
    # the rebound at e v1: the first flight is the parabola to the apex e^2 h0 and back
    np.testing.assert_allclose(r["floor.q"], height(r.t, e, impact_times(e, 2)), atol=error * 100)
    assert np.all(r["floor.q"] >= -error)


# -- the partial result ------------------------------------------------------------------------------


def test_a_run_stopped_after_an_impact_keeps_it_and_its_series_so_far(monkeypatch):
    """The work is stopped (its cancel flag set) by the first impact itself, so where it stops
    does not depend on the machine: the result is partial, with that impact listed."""
    cancel = threading.Event()
    impact = impacts.Stops._impact

    def impact_then_stop(self, hit, out):
        after = impact(self, hit, out)
        cancel.set()
        return after

    monkeypatch.setattr(impacts.Stops, "_impact", impact_then_stop)
    with budget.working_within(budget.Deadline(cancel=cancel)):
        r = bs.simulate(ball(0.5), **TIGHT)
    assert r.stats["partial"] is True and r.stats["stopped_at"] == pytest.approx(T1, abs=1e-12)
    assert kinds(r) == ["impact"] and r.t[-1] <= T1
    np.testing.assert_allclose(r["floor.q"], H0 - G * r.t**2 / 2, atol=1e-9)


# -- bad stops ---------------------------------------------------------------------------------------


@pytest.mark.parametrize(
    "stop,field,code",
    [
        ({"restitution": 1.5}, "elements[3].parameters.restitution", "bad-parameter"),
        ({"restitution": -0.1}, "elements[3].parameters.restitution", "bad-parameter"),
        ({"upper": -1.0}, "elements[3].parameters.lower", "bad-parameter"),
        ({"upper": 0.0}, "elements[3].parameters.lower", "bad-parameter"),
        ({"lower": "h0 - 2", "upper": "h0 - 3"}, "elements[3].parameters.lower", "bad-parameter"),
        ({"lower": "1/0*0 + sqrt(-1)"}, None, None),
    ],
)
def test_bad_limits_or_restitution_are_refused_naming_the_element_and_field(stop, field, code):
    with pytest.raises(ModelError) as exc:
        bs.simulate(ball(**stop))
    problems = exc.value.diagnostics
    assert all(d.severity == "error" for d in problems)
    if field is not None:
        assert any(d.field == field and d.code == code and d.elements == ("floor",) for d in problems), problems


def test_a_stop_without_a_limit_or_off_a_1_junction_is_refused_naming_it():
    doc = ball()
    del doc.elements[3].parameters["lower"]
    with pytest.raises(ModelError) as exc:
        bs.simulate(doc)
    assert [(d.code, d.elements) for d in exc.value.diagnostics] == [("stop-without-limit", ("floor",))]
    on_zero = model(
        [
            el("q", "Sf", flow=1.0),
            el("z", "0"),
            el("tank", "C", compliance=1.0),
            el("lid", "Stop", upper=1.0),
        ],
        [bond("b1", "q", "z"), bond("b2", "z", "tank"), bond("b3", "z", "lid")],
    )
    with pytest.raises(ModelError) as exc:
        bs.simulate(on_zero)
    assert any(d.code == "stop-not-on-1-junction" and d.elements == ("lid",) for d in exc.value.diagnostics)


def test_a_body_starting_beyond_its_limit_is_refused():
    doc = ball()
    doc.elements[3].initial = "-h0"
    with pytest.raises(ModelError) as exc:
        bs.simulate(doc)
    assert [(d.code, d.elements) for d in exc.value.diagnostics] == [("stop-initial-beyond", ("floor",))]


def test_the_api_answers_a_bad_restitution_with_a_422_naming_it(tmp_path):
    doc = model(
        [
            el("g", "Se", effort="-9.81"),
            el("v", "1"),
            el("ball", "I", inertance=1.0),
            el("floor", "Stop", initial=1.0, lower=0, restitution=3),
        ],
        [bond("b1", "g", "v"), bond("b2", "v", "ball"), bond("b3", "v", "floor")],
        raw=True,
    )
    settings = Settings(
        data_dir=tmp_path / "data",
        models_dir=tmp_path / "models",
        frontend_dir=tmp_path / "no-frontend",
        allowed_hosts=("testserver",),
    )
    (tmp_path / "models").mkdir()
    with TestClient(create_app(settings)) as client:
        response = client.post("/api/simulate", json={"model": doc, "points": 11})
    assert response.status_code == 422, response.text
    (problem,) = [p for p in response.json()["detail"] if p["code"] == "bad-parameter"]
    assert problem["elements"] == ["floor"] and problem["field"].endswith("elements[3].parameters.restitution")
    assert "restitution is 3" in problem["message"]
