"""The scene section and its poses over a result, without viser."""

from __future__ import annotations

import math

import numpy as np
import pytest
from pydantic import ValidationError
from viewer_helpers import MODELS

import bondstudio as bs
from bondstudio.model.scene import Scene
from bondstudio.solving.simulate import parameter_values
from bondstudio.viewer.kinematics import (
    SceneError,
    axis_angle,
    motion,
    quaternion_wxyz,
    rotation_between,
    tension_color,
)


def _motion(name: str, **overrides):
    doc = bs.load_document(MODELS / f"{name}.json")
    result = bs.simulate(doc, parameters=overrides or None)
    pars = parameter_values(doc, list(doc.parameters), overrides)
    return doc, result, motion(doc.scene, result.t, result.series, pars)


@pytest.mark.parametrize("name", ["string_tube_unlike", "string_tube_like", "string_tube_unlike_pretensioned"])
def test_drawn_strings_stretch_as_the_bond_graph_says(name):
    """Each drawn string's length changes as its wound arcs do; for the paper's scenes that change
    is the string stretch the engine integrates (Ks1.q, Ks2.q): the drawing and the bond graph
    agree on which way every string is wound, in both configurations."""
    doc, r, m = _motion(name)
    for sid, state in (("s1", "Ks1.q"), ("s2", "Ks2.q")):
        sf = m.strings[sid]
        drawn = sf.length - sf.length[0]
        stretch = r[state] - r[state][0]
        assert np.max(np.abs(stretch)) > 1e-8  # the strings do stretch a little
        np.testing.assert_allclose(drawn, stretch, atol=1e-12)
        # a string stays wound on every pulley (never unwound, never a full turn)
        assert sf.wound.min() > 0.5 and sf.wound.max() < 2 * math.pi - 0.5


def test_the_wound_arc_follows_the_joint_angle():
    """Turning the active joint by d(thetaA) winds r1A d(thetaA) of string 1 onto its pulley."""
    doc, r, m = _motion("string_tube_unlike")
    r1A = doc.parameters["r1A"].value
    wound = m.strings["s1"].wound[:, 0] * r1A
    np.testing.assert_allclose(wound - wound[0], (r["thetaA"] - r["thetaA"][0]) * r1A, atol=1e-12)


@pytest.mark.parametrize("name,sense", [("string_tube_unlike", -1), ("string_tube_like", 1)])
def test_links_turn_about_their_joint_axes(name, sense):
    """The index link turns by pi - thetaA about +y at I3; the thumb link about its own axis at T3,
    in the opposite sense to the index in the unlike configuration and the same in the like one."""
    doc, r, m = _motion(name)
    rot, pos = m.links["index"]
    np.testing.assert_allclose(rot, axis_angle([0, 1, 0], math.pi - r["thetaA"]), atol=1e-12)
    np.testing.assert_allclose(pos, 0.0, atol=1e-15)  # the joint stays put
    rot_t, pos_t = m.links["thumb"]
    np.testing.assert_allclose(pos_t, np.tile([0.0, -0.028, -0.07], (len(r.t), 1)), atol=1e-12)

    # rotation angle about world +y, from the x-z components of the rotated x axis
    def about_y(rots):
        x = rots[:, :, 0]
        return np.unwrap(np.arctan2(-x[:, 2], x[:, 0]))

    d_index = np.diff(about_y(rot))
    d_thumb = np.diff(about_y(rot_t))
    moving = np.abs(d_index) > 1e-4
    assert moving.sum() > 50
    assert np.all(np.sign(d_thumb[moving]) == sense * np.sign(d_index[moving]))


def test_pulley_radius_follows_its_parameter():
    _, _, m = _motion("string_tube_unlike", r1A=0.02)
    assert m.pulley_radius == {"pA1": 0.02, "pA2": 0.01, "pP1": 0.01, "pP2": 0.01}


def test_tension_colours_and_slack():
    _, r, m = _motion("string_tube_unlike")
    sf = m.strings["s1"]
    i_taut = int(np.argmax(sf.tension))
    assert tension_color(sf.tension[i_taut], m.tension_max, sf.slack_below) == (215, 25, 30)
    assert tension_color(0.0, m.tension_max, sf.slack_below) == (150, 150, 150)
    # string 1 pulls while the hand opens (first second), string 2 while it closes (Fig. 9)
    first = r.t < 0.9
    assert np.all(r["F1"][first][5:] > 0) and np.all(r["F2"][first][5:] <= 1e-9)


def test_rotation_helpers():
    q = quaternion_wxyz(axis_angle([0, 0, 1], np.array([math.pi / 2]))[0])
    np.testing.assert_allclose(q, [math.cos(math.pi / 4), 0, 0, math.sin(math.pi / 4)], atol=1e-12)
    for b in ([1, 0, 0], [0, 0, -1], [0.3, -0.2, 0.9]):
        r = rotation_between([0, 0, 1], b)
        np.testing.assert_allclose(r @ [0, 0, 1], np.asarray(b) / np.linalg.norm(b), atol=1e-12)
        np.testing.assert_allclose(r @ r.T, np.eye(3), atol=1e-12)


def _scene(**changes) -> dict:
    scene = {
        "links": [
            {"id": "base", "shapes": [{"kind": "box", "size": [0.01, 0.01, 0.01]}]},
            {
                "id": "arm",
                "parent": "base",
                "joint": {"axis": [0, 0, 1], "angle": "theta"},
                "shapes": [{"kind": "cylinder", "start": [0, 0, 0], "end": [0.05, 0, 0], "radius": 0.005}],
            },
        ],
    }
    scene.update(changes)
    return scene


def test_scene_structure_is_checked():
    Scene.model_validate(_scene())
    with pytest.raises(ValidationError, match="parent 'nowhere' is not a link"):
        Scene.model_validate(_scene(links=[{"id": "a", "parent": "nowhere"}]))
    with pytest.raises(ValidationError, match="already used"):
        Scene.model_validate(_scene(pulleys=[{"id": "arm", "axis": [0, 0, 1], "radius": 0.01}]))
    with pytest.raises(ValidationError, match="a joint or a pose, not both"):
        Scene.model_validate(
            {"links": [{"id": "a", "joint": {"axis": [0, 0, 1], "angle": "x"}, "pose": {"position": ["0", "0", "0"]}}]}
        )
    with pytest.raises(ValidationError, match="cycle"):
        Scene.model_validate({"links": [{"id": "a", "parent": "b"}, {"id": "b", "parent": "a"}]})
    with pytest.raises(ValidationError, match="non-zero"):
        Scene.model_validate(_scene(links=[{"id": "a", "joint": {"axis": [0, 0, 0], "angle": "x"}}]))
    with pytest.raises(ValidationError, match="start pulley 'p9'"):
        Scene.model_validate(
            _scene(
                strings=[
                    {
                        "id": "s",
                        "tension": "F",
                        "route": [[0, 0, 0], [1, 0, 0]],
                        "start": {"pulley": "p9"},
                        "end": {"pulley": "p9"},
                    }
                ]
            )
        )
    with pytest.raises(ValidationError, match="Extra inputs"):
        Scene.model_validate(_scene(lights=[]))


def test_expressions_name_the_field_at_fault():
    scene = Scene.model_validate(_scene())
    t = np.linspace(0, 1, 5)
    m = motion(scene, t, {"theta": t}, {})
    assert m.values.keys() == {"theta"}
    with pytest.raises(SceneError) as err:
        motion(scene, t, {"phi": t}, {})
    assert err.value.field == "scene.links[1].joint.angle" and "'theta'" in err.value.message
    bad = Scene.model_validate(_scene(pulleys=[{"id": "p", "link": "arm", "axis": [0, 0, 1], "radius": "rr * 2"}]))
    with pytest.raises(SceneError) as err:
        motion(bad, t, {"theta": t}, {})
    assert err.value.field == "scene.pulleys[0].radius" and "not a parameter" in err.value.message


def test_free_bodies_take_position_and_rotation_columns():
    """A vector-bond-graph body: position and the columns u1, u2 of its rotation, as series."""
    t = np.linspace(0, 1, 11)
    a = t * 0.5
    series = {"x": t, "u1x": np.cos(a), "u1y": np.sin(a), "u2x": -np.sin(a) * 1.01, "u2y": np.cos(a)}
    scene = Scene.model_validate(
        {
            "links": [
                {
                    "id": "body",
                    "pose": {
                        "position": ["x", "0", "2*x"],
                        "rotation": {"u1": ["u1x", "u1y", "0"], "u2": ["u2x", "u2y", "0"]},
                    },
                }
            ]
        }
    )
    m = motion(scene, t, series, {})
    rot, pos = m.links["body"]
    np.testing.assert_allclose(pos[:, 2], 2 * t)
    np.testing.assert_allclose(rot, axis_angle([0, 0, 1], a), atol=1e-4)
    np.testing.assert_allclose(rot @ np.transpose(rot, (0, 2, 1)), np.tile(np.eye(3), (11, 1, 1)), atol=1e-12)


def test_the_rigid_string_keeps_its_length():
    """With an inextensible string (derivative causality on JP) the drawn string keeps its length."""
    doc, r, m = _motion("string_tube_unlike_rigid")
    assert list(m.strings) == ["s1"] and np.ptp(r["thetaA"]) > 1.0
    assert np.ptp(m.strings["s1"].length) < 1e-12


def test_a_vector_bond_graph_body_is_drawn_where_the_engine_puts_it():
    """The two-link finger of the vector bond graph (rigid bodies with compliant joints): links
    posed from their centre of mass position and rotation columns land the fingertip where the
    model's own tip_x, tip_y outputs say."""
    path = MODELS / "two_link_finger.json"
    if not path.is_file():
        pytest.skip("no two-link finger model yet")
    doc = bs.load_document(path)
    r = bs.simulate(doc, t_end=0.3, points=61)

    def body(n: str, length: float) -> dict:
        return {
            "id": n,
            "pose": {
                "position": [f"{n}__x", f"{n}__y", f"{n}__z"],
                "rotation": {
                    "u1": [f"{n}__R11", f"{n}__R21", f"{n}__R31"],
                    "u2": [f"{n}__R12", f"{n}__R22", f"{n}__R32"],
                },
            },
            "shapes": [{"kind": "cylinder", "start": [-length / 2, 0, 0], "end": [length / 2, 0, 0], "radius": 0.008}],
        }

    pars = parameter_values(doc, list(doc.parameters))
    scene = Scene.model_validate({"links": [body("link1", pars["L1"]), body("link2", pars["L2"])]})
    m = motion(scene, r.t, r.series, pars)
    rot, pos = m.links["link2"]
    tip = pos + rot[:, :, 0] * pars["L2"] / 2
    np.testing.assert_allclose(tip[:, 0], r["tip_x"], atol=1e-9)
    np.testing.assert_allclose(tip[:, 1], r["tip_y"], atol=1e-9)


def test_the_finger_scene_reads_out_the_joint_angles_it_names():
    doc = bs.load_document(MODELS / "two_link_finger.json")
    assert doc.scene.readouts == ["q1", "q2", "tip_x", "tip_y", "stop1", "stop2"]  # stop1, stop2: the end stops
    r = bs.simulate(doc, t_end=0.1, points=11)
    m = motion(doc.scene, r.t, r.series, parameter_values(doc, list(doc.parameters)))
    for name in doc.scene.readouts:
        np.testing.assert_array_equal(m.values[name], r[name])
    bad = Scene.model_validate({"links": [], "readouts": ["no_such_series"]})
    with pytest.raises(Exception) as info:
        motion(bad, r.t, r.series, {})
    assert "readouts[0]" in str(info.value)
