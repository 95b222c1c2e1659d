"""A joint's stop in the 3D view (issue #15): a red ring at the joint while the joint is at or
beyond a limit, hidden otherwise, and the allowed range as a faint arc.

The string-tube thumb (T3) under the tau0 slider's top swings onto its lower stop at the instant
the engine lists as stopP's event; the ring is shown from that frame on while thetaP stays past
the limit and hidden before. The range arc's ends are where the thumb is drawn with thetaP at
each limit, worked out from the links' poses alone. The drawing is checked on a recording stand-in
for viser's scene API (the nodes made and the visibility of the marker frame by frame).
"""

from __future__ import annotations

import copy
import json

import numpy as np
import pytest
from pydantic import ValidationError
from viewer_helpers import MODELS

import bondstudio as bs
from bondstudio.model.scene import Scene
from bondstudio.solving.simulate import parameter_values
from bondstudio.viewer.drawing import Drawing
from bondstudio.viewer.kinematics import SceneError, motion

STRONG = {"tau0": 0.002}  # N m, the tau0 slider's top: the thumb reaches its stop at t = 0.44 s


def _run(name: str, overrides: dict | None = None, points: int | None = None):
    doc = bs.load_document(MODELS / f"{name}.json")
    r = bs.simulate(doc, parameters=overrides, points=points)
    m = motion(doc.scene, r.t, r.series, parameter_values(doc, list(doc.parameters), overrides))
    return doc, r, m


class _Handle:
    def __init__(self, name: str, **props):
        self.name = name
        self.visible = props.pop("visible", True)
        self.__dict__.update(props)

    def remove(self) -> None:
        pass


class _Api:
    """Records the nodes a Drawing makes (viser's SceneApi calls), each a handle whose
    attributes the drawing sets as it would a viser handle's."""

    def __init__(self):
        self.nodes: dict[str, _Handle] = {}

    def set_up_direction(self, direction: str) -> None:
        pass

    def __getattr__(self, method: str):
        if not method.startswith("add_"):
            raise AttributeError(method)

        def add(name: str, **props) -> _Handle:
            self.nodes[name] = _Handle(name, kind=method[4:], **props)
            return self.nodes[name]

        return add

    def shown(self, name: str) -> bool:
        """A node is seen when it and every node above it is visible (as in three.js)."""
        parts = name.split("/")
        return all(self.nodes[p].visible for k in range(2, len(parts) + 1) if (p := "/".join(parts[:k])) in self.nodes)


@pytest.fixture(scope="module")
def strong():
    return _run("string_tube_unlike", STRONG, points=801)


def test_the_marker_is_on_exactly_while_the_thumb_is_at_or_past_a_limit(strong):
    doc, r, m = strong
    sf = m.stops["stopP"]
    lo, hi = doc.parameters["thetaP_min"].value, doc.parameters["thetaP_max"].value
    assert (sf.lo, sf.hi) == (lo, hi)
    np.testing.assert_array_equal(sf.side, np.where(r["thetaP"] <= lo, -1, np.where(r["thetaP"] >= hi, 1, 0)))
    # the first frame shown at the stop is the first output at or after the engine's event
    (hit, *_) = [e for e in r.stats["events"] if e["element"] == "stopP" and e["now"]]
    first = int(np.argmax(sf.hit))
    assert r.t[first - 1] < hit["t"] <= r.t[first] and not sf.hit[:first].any()
    # resting on the stop from 0.6 s to the drive's turn at 1 s: shown all along, on the lower limit
    rest = (r.t > 0.6) & (r.t < 0.95)
    assert np.all(sf.side[rest] == -1)
    # and on the upper stop when the turned drive swings the thumb back past thetaP_max
    assert np.any(sf.side[r.t > 1.4] == 1)


def test_the_paper_run_never_shows_the_marker():
    _, r, m = _run("string_tube_unlike")
    assert not m.stops["stopP"].hit.any()


def test_the_range_arc_ends_where_the_thumb_is_drawn_at_its_limits():
    for name, sx in (("string_tube_unlike", 1.0), ("string_tube_like", -1.0)):
        doc = bs.load_document(MODELS / f"{name}.json")
        lo, hi = doc.parameters["thetaP_min"].value, doc.parameters["thetaP_max"].value
        t = np.array([0.0, 1.0])
        series = {"thetaA": np.array([1.0, 1.0]), "thetaP": np.array([lo, hi]), "F1": np.zeros(2), "F2": np.zeros(2)}
        m = motion(doc.scene, t, series, parameter_values(doc, list(doc.parameters), None))
        arc = m.stops["stopP"].arc
        assert arc is not None
        # the thumb's direction (sx along its own x) in its proximal phalanx's frame, at each limit
        rp, _ = m.links["thumb_proximal"]
        rt, _ = m.links["thumb"]
        drawn = np.einsum("nji,njk->nik", rp, rt) @ np.array([sx, 0.0, 0.0])
        for end, d in ((arc[0], drawn[0]), (arc[-1], drawn[1])):
            np.testing.assert_allclose(end / np.linalg.norm(end), d, atol=1e-9, err_msg=name)
        # the arc turns through the range, 100 degrees, at one radius about the joint
        np.testing.assert_allclose(np.linalg.norm(arc, axis=1), doc.scene.stops[0].range_radius, rtol=1e-12)
        assert np.degrees(np.arccos(np.dot(arc[0], arc[-1]) / np.dot(arc[0], arc[0]))) == pytest.approx(100.0)


def test_the_drawing_shows_the_ring_at_the_stop_and_hides_it_before(strong):
    doc, r, m = strong
    api = _Api()
    drawing = Drawing(api, doc.scene, m, frame=0)
    base = "/bs/links/thumb_proximal/stop_stopP"
    ring, ball, label = f"{base}/hit/ring", f"{base}/hit/ball", f"{base}/hit/label"
    assert api.nodes[ring].kind == "line_segments" and api.nodes[ball].kind == "icosphere"
    assert api.nodes[ring].colors == api.nodes[ball].color == (220, 30, 30)
    assert api.shown(f"{base}/range")  # the allowed range is always there, faint
    sf = m.stops["stopP"]
    first = int(np.argmax(sf.hit))
    for i in (0, first - 1):  # before the stop: hidden
        drawing.show(i)
        assert not api.shown(ring) and not api.shown(ball), r.t[i]
    at = int(np.searchsorted(r.t, 0.8))
    for i in (first, at):  # at the stop: shown, and its label says which limit
        drawing.show(i)
        assert api.shown(ring) and api.shown(ball), r.t[i]
        assert api.nodes[label].text == "T3 stop: at its lower limit"
    upper = int(np.argmax(sf.side == 1))
    drawing.show(upper)
    assert api.shown(ring) and api.nodes[label].text == "T3 stop: at its upper limit"
    drawing.show(int(np.searchsorted(r.t, 1.2)))  # swinging between its stops again
    assert not api.shown(ring)


def test_the_finger_shows_its_mcp_stop_when_driven_onto_it():
    doc, r, m = _run("two_link_finger", {"tau1_0": 0.01})
    mcp, pip = m.stops["stop_mcp"], m.stops["stop_pip"]
    q1_max = doc.parameters["q1_max"].value
    np.testing.assert_array_equal(mcp.hit, r["q1"] >= q1_max)
    assert mcp.hit.any() and not pip.hit.any()
    api = _Api()
    drawing = Drawing(api, doc.scene, m, frame=0)
    ring = "/bs/links/palm/stop_stop_mcp/hit/ring"  # O1 on the ground: in the palm's frame
    assert not api.shown(ring)
    drawing.show(int(np.argmax(mcp.hit)))
    assert api.shown(ring) and not api.shown("/bs/links/link1/stop_stop_pip/hit/ring")


def _stop_scene(**stop) -> dict:
    base = {"id": "s", "link": "arm", "axis": [0, 0, 1], "angle": "theta", "min": -1.0, "max": 1.0}
    return {
        "links": [{"id": "arm", "joint": {"axis": [0, 0, 1], "angle": "theta"}}],
        "stops": [{**base, **stop}],
    }


def test_old_scenes_load_without_stops_and_bad_stops_name_the_field():
    data = json.loads((MODELS / "string_tube_unlike.json").read_text())
    old = copy.deepcopy(data["scene"])
    del old["stops"]
    assert Scene.model_validate(old).stops == []
    with pytest.raises(ValidationError, match="give min, max or both"):
        Scene.model_validate(_stop_scene(min=None, max=None))
    with pytest.raises(ValidationError, match="link 'nowhere' is not a link"):
        Scene.model_validate(_stop_scene(link="nowhere"))
    with pytest.raises(ValidationError, match="already used"):
        Scene.model_validate(_stop_scene(id="arm"))
    t = np.linspace(0, 1, 5)
    for stop, field, words in (
        ({"min": 1.0, "max": 0.5}, "scene.stops[0].min", "below max"),
        ({"min": "lim * 2"}, "scene.stops[0].min", "not a parameter"),
        ({"angle": "phi"}, "scene.stops[0].angle", "'phi'"),
        ({"zero": [0, 0, 2]}, "scene.stops[0].zero", "along the axis"),
    ):
        with pytest.raises(SceneError) as err:
            motion(Scene.model_validate(_stop_scene(**stop)), t, {"theta": t}, {})
        assert err.value.field == field and words in err.value.message, (stop, err.value)
