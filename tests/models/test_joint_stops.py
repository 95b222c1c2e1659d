"""End stops on the CompliantJoint module (issue #15): a limit of the joint angle is a where-law
whose relation is an event, so the instant a stop is hit is located exactly, the joint then rests
where the stop's spring balances the torque, a joint without limits is the joint it was, and bad
limits are refused naming the field.

The smallest model: a RigidBody held at its centre of mass C by a CompliantJoint to the ground
(Sf: 0 on the joint's a and wa). The joint's points coincide with C, so a torque about z turns
the body without moving C: the joint force at C is zero, the translational springs stay relaxed
and the body is a free rotor of inertia Iz about the axis. From rest at angle 0 under a constant
torque tau, Iz d2q/dt2 = tau: q = tau t^2 / (2 Iz), which reaches angle_max at
t = sqrt(2 Iz angle_max / tau). Beyond it the stop adds k (angle_max - q) - d dq/dt, so at rest
tau + k (angle_max - q) = 0: q = angle_max + tau / k.
"""

from __future__ import annotations

import copy
import json
import math
from pathlib import Path

import numpy as np
import pytest
from fastapi.testclient import TestClient

import bondstudio as bs
from bondstudio.api import create_app
from bondstudio.core.diagnostics import ModelError
from bondstudio.elements import modules as mechanics
from bondstudio.settings import Settings
from bondstudio.solving.simulate import parameter_values
from bondstudio.viewer.kinematics import motion

MODELS = Path(__file__).resolve().parents[2] / "models"
IZ = 2e-4  # kg m^2, about the joint axis
TAU = 1e-3  # N m
ANGLE_MAX = 0.5  # rad


def rotor(joint: dict, t_end: float = 1.0, points: int = 201) -> dict:
    """A body turned about its centre of mass by a joint to the ground (see the module docstring)."""
    return {
        "format": "bondstudio-model",
        "version": 2,
        "name": "rotor on a compliant joint",
        "elements": [
            {"id": "ground_v", "type": "Sf", "parameters": {"flow": [0, 0, 0]}},
            {"id": "ground_w", "type": "Sf", "parameters": {"flow": [0, 0, 0]}},
            {"id": "j", "type": "CompliantJoint", "parameters": {"torque": TAU, **joint}},
            {
                "id": "body",
                "type": "RigidBody",
                "points": {"C": [0, 0, 0]},
                "parameters": {"mass": 0.01, "inertia": [1e-4, 1e-4, IZ]},
            },
        ],
        "bonds": [
            {"id": "g1", "from": "ground_v", "to": "j", "to_port": "a", "dimension": 3},
            {"id": "g2", "from": "ground_w", "to": "j", "to_port": "wa", "dimension": 3},
            {"id": "c1", "from": "j", "from_port": "b", "to": "body", "to_port": "C", "dimension": 3},
            {"id": "c2", "from": "j", "from_port": "wb", "to": "body", "to_port": "omega", "dimension": 3},
        ],
        "simulation": {"t_end": t_end, "points": points, "method": "Radau", "rtol": 1e-10, "atol": 1e-13},
    }


def run(joint: dict, **kw) -> bs.Result:
    return bs.simulate(bs.parse_document(rotor(joint, **kw)))


def test_a_positive_torque_on_b_raises_the_joint_angle_as_a_free_rotor():
    r = run({}, t_end=0.4, points=41)
    np.testing.assert_allclose(r["j__angle"], TAU * r.t**2 / (2 * IZ), rtol=1e-7, atol=1e-12)
    np.testing.assert_allclose(r["body__angle"], r["j__angle"], atol=1e-9)  # the body turns as the joint says


def test_the_stop_is_hit_when_the_closed_form_says_and_the_event_names_the_joint():
    r = run({"angle_max": ANGLE_MAX, "angle_min": -0.2})
    hits = [e for e in r.stats["events"] if e["now"] and e["kind"] == "switch"]
    assert hits, r.stats["events"]
    first = hits[0]
    assert first["element"] == "j__stop"
    assert "j__angle" in first["relation"] and "j__angle_hi" in first["relation"]
    assert abs(first["t"] - math.sqrt(2 * IZ * ANGLE_MAX / TAU)) < 1e-4
    # no angle_min event: the rotor never turns back below 0
    assert all("angle_lo" not in e["relation"] for e in r.stats["events"])
    # the stop does nothing before the hit: the angle is the free rotor's up to it
    before = r.t < first["t"]
    np.testing.assert_allclose(r["j__angle"][before], TAU * r.t[before] ** 2 / (2 * IZ), rtol=1e-7, atol=1e-12)
    assert np.all(r["j__stop_torque"][before] == 0.0)


def test_the_joint_then_rests_where_the_stop_balances_the_torque():
    k, d = 10.0, 0.2  # d above critical (2 sqrt(k Iz) = 0.089): no bounce, rest within a second
    r = run({"angle_max": ANGLE_MAX, "stop_stiffness": k, "stop_damping": d}, t_end=3.0)
    rest = r.t > 2.0
    np.testing.assert_allclose(r["j__angle"][rest], ANGLE_MAX + TAU / k, atol=1e-7)
    np.testing.assert_allclose(r["j__stop_torque"][rest], -TAU, atol=1e-7)
    # overdamped: once in, the angle overshoots its rest at most once and never leaves the stop
    assert [e["now"] for e in r.stats["events"]] == [True]
    # and it goes no deeper than the energy allows: k x^2 / 2 <= Iz v0^2 / 2 + tau x, v0 = tau t_hit / Iz
    v0 = TAU * r.stats["events"][0]["t"] / IZ
    assert np.max(r["j__angle"]) - ANGLE_MAX <= (TAU + math.sqrt(TAU**2 + k * IZ * v0**2)) / k


def test_the_lower_stop_mirrors_the_upper_one():
    r = run({"torque": -TAU, "angle_min": -ANGLE_MAX, "angle_max": 2.0})
    (hit, *_) = [e for e in r.stats["events"] if e["now"]]
    assert "angle_lo" in hit["relation"] and hit["element"] == "j__stop"
    assert abs(hit["t"] - math.sqrt(2 * IZ * ANGLE_MAX / TAU)) < 1e-4


def test_without_limits_the_joint_is_the_joint_it_was():
    plain = mechanics.compliant_joint({"id": "j", "type": "CompliantJoint", "parameters": {"torque": TAU}})
    stopped = mechanics.compliant_joint(
        {"id": "j", "type": "CompliantJoint", "parameters": {"torque": TAU, "angle_max": ANGLE_MAX}}
    )
    assert "stop" not in {e.id for e in plain.elements} and "stop" in {e.id for e in stopped.elements}
    # stop parameters without a limit change nothing: no stop element, the same series
    r0 = run({})
    r1 = run({"stop_stiffness": 50.0, "stop_damping": 1.0})
    assert r0.stats.get("events", []) == [] and r1.stats.get("events", []) == []
    assert set(r0.series) == set(r1.series)
    for name in r0.series:
        np.testing.assert_array_equal(r0[name], r1[name], err_msg=name)
    # a limit never reached leaves the series as they were (the relation is watched, never flips)
    r2 = run({"angle_max": 10.0})
    assert r2.stats["events"] == []
    np.testing.assert_allclose(r2["j__angle"], r0["j__angle"], rtol=1e-8, atol=1e-12)


def finger() -> dict:
    return json.loads((MODELS / "two_link_finger.json").read_text())


def test_the_finger_carries_the_anatomical_ranges_and_the_paper_motion_stays_inside():
    data = finger()
    joints = {e["id"]: e["parameters"] for e in data["elements"] if e["type"] == "CompliantJoint"}
    values = {k: v["value"] for k, v in data["parameters"].items()}
    # AAOS 1965: MCP -45..90 degrees, PIP 0..100 degrees, flexion positive
    assert [values[joints["j1"][s]] for s in ("angle_min", "angle_max")] == pytest.approx(np.radians([-45, 90]))
    assert [values[joints["j2"][s]] for s in ("angle_min", "angle_max")] == pytest.approx(np.radians([0, 100]))
    assert "Joint Motion: Method of Measuring and Recording" in data["description"]
    r = bs.simulate(bs.parse_document(data))
    assert r.stats["events"] == []
    assert np.all(r["stop1"] == 0.0) and np.all(r["stop2"] == 0.0)
    # the same series as the finger without stops
    free = copy.deepcopy(data)
    for e in free["elements"]:
        if e["type"] == "CompliantJoint":
            del e["parameters"]["angle_min"], e["parameters"]["angle_max"]
    free["outputs"] = {k: v for k, v in free["outputs"].items() if not k.startswith("stop")}
    r0 = bs.simulate(bs.parse_document(free))
    for name in ("q1", "q2", "tip_x", "tip_y", "gap1", "KE"):
        np.testing.assert_array_equal(r[name], r0[name], err_msg=name)


def test_a_strong_flexion_torque_stops_the_finger_at_the_mcp_limit_in_the_3d_view():
    doc = bs.load_document(MODELS / "two_link_finger.json")
    over = {"tau1_0": 0.01}
    r = bs.simulate(doc, parameters=over)
    q1_max = doc.parameters["q1_max"].value
    hits = [e for e in r.stats["events"] if e["now"] and e["element"] == "j1__stop"]
    assert hits and "j1__angle_hi" in hits[0]["relation"]
    assert 0.5 < hits[0]["t"] < 1.0
    # the stop holds it: a few mrad past the limit at most (k = 10 N m/rad against about 10 mN m)
    assert q1_max < np.max(r["q1"]) < q1_max + 0.01
    assert np.min(r["stop1"]) < -1e-3
    # the 3D view poses link 1 from the simulated orientation: it stops where the joint does
    m = motion(doc.scene, r.t, r.series, parameter_values(doc, list(doc.parameters), over))
    rot, _ = m.links["link1"]
    drawn = np.arctan2(rot[:, 1, 0], rot[:, 0, 0])
    np.testing.assert_allclose(drawn, r["q1"], atol=1e-5)
    assert np.max(drawn) < q1_max + 0.01
    assert "stop1" in m.values  # its read-out shows the stop torque


@pytest.mark.parametrize(
    ("joint", "field", "words"),
    [
        ({"angle_min": "ninety degrees"}, "parameters.angle_min", "syntax"),
        ({"angle_max": "<script>alert(1)</script>"}, "parameters.angle_max", "angle_max"),
        ({"angle_min": True}, "parameters.angle_min", "number"),
        ({"angle_min": [0, 1, 2]}, "parameters.angle_min", "one value"),
        ({"angle_min": 1.0, "angle_max": 0.5}, "parameters.angle_min", "below angle_max"),
        ({"angle_min": "pi/2", "angle_max": "-pi/4"}, "parameters.angle_min", "below angle_max"),
    ],
)
def test_bad_limits_are_refused_naming_the_field(joint, field, words):
    with pytest.raises(ModelError) as info:
        mechanics.compliant_joint({"id": "j", "type": "CompliantJoint", "parameters": joint})
    (d,) = info.value.diagnostics
    assert d.field == field and d.elements == ("j",) and words in d.message


@pytest.fixture
def client(tmp_path):
    settings = Settings(
        data_dir=tmp_path / "data",
        models_dir=tmp_path / "models",
        frontend_dir=tmp_path / "no-frontend",
        allowed_hosts=("testserver",),
    )
    (tmp_path / "models").mkdir()
    with TestClient(create_app(settings)) as c:
        yield c


def test_the_api_answers_bad_limits_with_a_4xx_naming_the_field(client):
    for joint, field in (
        ({"angle_min": "'); drop table models; --"}, "parameters.angle_min"),
        ({"angle_min": 2.0, "angle_max": 1.0}, "parameters.angle_min"),
    ):
        response = client.post("/api/simulate", json={"model": rotor(joint)})
        assert response.status_code == 422, response.text
        problems = response.json()["detail"]
        # the API names the field inside the request: model.parameters.angle_min, on element j
        assert any(p["field"] == f"model.{field}" and p["elements"] == ["j"] for p in problems), problems
    good = client.post("/api/simulate", json={"model": rotor({"angle_max": ANGLE_MAX})})
    assert good.status_code == 200, good.text
