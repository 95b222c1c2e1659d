"""Framing the 3D view: the camera that fits a scene, checked with a projection of our own.

The reference camera here is a pinhole written out in full (view axes from the look-at point and
up, x and y over depth against tan(fov/2)), independent of ``framing.fit_camera``'s closed form;
the points it checks are sampled on every link's surfaces, pulleys and strings at *every* frame of
a run, not the circumscribing boxes and the sampled frames the framing uses."""

from __future__ import annotations

import json
import math
import time

import numpy as np
import pytest
from viewer_helpers import MODELS
from viser_client import ViserTestClient

import bondstudio as bs
from bondstudio.model.scene import Box, Cylinder, Sphere
from bondstudio.solving.simulate import parameter_values
from bondstudio.viewer.framing import DEFAULT_DIRECTION, FILL, FOV, fit_camera, frame_scene
from bondstudio.viewer.kinematics import motion, unit

SCENE_MODELS = sorted(p.stem for p in MODELS.glob("*.json") if json.loads(p.read_text()).get("scene"))


def ndc(pose, aspect: float, points: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Normalised view coordinates (x, y in -1..1 inside the view) and depths of ``points``."""
    position, look_at = np.asarray(pose.position), np.asarray(pose.look_at)
    forward = unit(look_at - position)
    right = unit(np.cross(forward, np.asarray(pose.up)))
    up = np.cross(right, forward)
    v = np.asarray(points, float) - position
    depth = v @ forward
    half_h = math.tan(pose.fov / 2)
    return (v @ right) / (depth * half_h * aspect), (v @ up) / (depth * half_h), depth


def _circle(centre, axis, radius, n=24) -> np.ndarray:
    a = unit(np.asarray(axis, float))
    e1 = unit(np.cross(a, [1.0, 0, 0] if abs(a[0]) < 0.9 else [0, 1.0, 0]))
    e2 = np.cross(a, e1)
    phi = np.linspace(0, 2 * math.pi, n, endpoint=False)
    return np.asarray(centre, float) + radius * (np.cos(phi)[:, None] * e1 + np.sin(phi)[:, None] * e2)


def surface_points(shape) -> np.ndarray:
    """Points on a shape's surface, in its link's frame."""
    if isinstance(shape, Cylinder):
        a, b = np.asarray(shape.start, float), np.asarray(shape.end, float)
        return np.vstack([_circle(a + k * (b - a), b - a, shape.radius) for k in np.linspace(0, 1, 5)])
    if isinstance(shape, Sphere):
        k = np.arange(60) + 0.5  # a Fibonacci sphere
        polar, azimuth = np.arccos(1 - 2 * k / 60), math.pi * (1 + 5**0.5) * k
        unit_points = np.stack([np.cos(azimuth) * np.sin(polar), np.sin(azimuth) * np.sin(polar), np.cos(polar)], -1)
        return np.asarray(shape.center, float) + shape.radius * unit_points
    assert isinstance(shape, Box)
    corners = np.array([[x, y, z] for x in (-0.5, 0.5) for y in (-0.5, 0.5) for z in (-0.5, 0.5)])
    return np.asarray(shape.center, float) + corners * np.asarray(shape.size, float)


def drawn_points(scene, m) -> np.ndarray:
    """Every link's surface points, pulley rims and string points at every frame, ground frame."""
    out = []
    for link in scene.links:
        local = [surface_points(s) for s in link.shapes]
        local += [_circle(p.center, p.axis, m.pulley_radius[p.id]) for p in scene.pulleys if p.link == link.id]
        if not local:
            continue
        pts = np.vstack(local)
        rot, pos = m.links[link.id]
        out.append((pos[:, None, :] + np.einsum("nij,kj->nki", rot, pts)).reshape(-1, 3))
    for s in scene.strings:
        out.append(np.asarray(m.strings[s.id].points, float).reshape(-1, 3))
    return np.vstack(out)


@pytest.fixture(scope="module", params=SCENE_MODELS)
def run(request):
    doc = bs.load_document(MODELS / f"{request.param}.json")
    result = bs.simulate(doc)
    m = motion(doc.scene, result.t, result.series, parameter_values(doc, list(doc.parameters), {}))
    return request.param, doc.scene, m


def test_every_library_model_with_a_scene_is_checked():
    assert {"two_link_finger", "string_tube_unlike", "rigid_body"} <= set(SCENE_MODELS)


@pytest.mark.parametrize("aspect", [0.6, 1.0, 16 / 9, 2.6])
def test_the_whole_mechanism_is_in_view_at_every_frame(run, aspect):
    """Every point drawn, at every frame of the run, is in front of the camera and inside the
    view with a margin; and the mechanism is not tiny: it fills most of the view one way."""
    name, scene, m = run
    pose = frame_scene(scene, m, aspect=aspect)
    x, y, depth = ndc(pose, aspect, drawn_points(scene, m))
    assert depth.min() > pose.near, name
    reach = max(np.abs(x).max(), np.abs(y).max())
    assert reach <= FILL + 0.04, f"{name}: a point at {reach:.3f} of the half-view (fill {FILL})"
    assert reach >= 0.6, f"{name}: the mechanism spans only {reach:.2f} of the half-view"
    assert pose.far > depth.max()


def test_the_view_keeps_the_scenes_own_direction(run):
    """The camera looks from where the model's author put it (only nearer or farther, shifted)."""
    name, scene, m = run
    pose = frame_scene(scene, m, aspect=1.5)
    view = unit(np.subtract(pose.position, pose.look_at))
    cam = scene.camera
    authored = unit(np.subtract(cam.position, cam.look_at) if cam is not None else DEFAULT_DIRECTION)
    np.testing.assert_allclose(view, authored, atol=1e-9, err_msg=name)
    assert abs(np.dot(pose.up, view)) < 1e-9  # up is square to the view


def test_a_square_face_on_fills_the_view_as_the_pinhole_says():
    """A square of half-width w seen face-on from +z, aspect 1, fill 1: the camera stands at
    w / tan(fov/2) from its plane, over its centre (the nearest points are its corners' plane)."""
    w, centre = 0.03, np.array([0.2, -0.1, 0.05])
    square = centre + np.array([[sx * w, sy * w, 0.0] for sx in (-1, 1) for sy in (-1, 1)])
    pose = fit_camera(square, direction=(0, 0, 1), up=(0, 1, 0), fov=FOV, aspect=1.0, fill=1.0)
    np.testing.assert_allclose(pose.look_at, centre, atol=1e-12)
    np.testing.assert_allclose(pose.position, centre + [0, 0, w / math.tan(FOV / 2)], atol=1e-12)
    np.testing.assert_allclose(pose.up, (0, 1, 0), atol=1e-12)


def test_an_off_centre_mechanism_is_centred_in_the_view():
    """A lopsided point cloud seen obliquely: the look-at point is shifted across the view so the
    extreme points of the tighter way touch the fill on both sides, the other way stays inside."""
    rng = np.random.default_rng(7)
    pts = rng.normal(size=(400, 3)) * [0.05, 0.01, 0.02] + [0.3, 0.0, -0.1]
    pts[:40] += [0.12, 0.05, 0.0]  # a long arm to one side
    for aspect in (0.7, 1.8):
        pose = fit_camera(pts, direction=(1, -2, 1), aspect=aspect, fill=0.8)
        x, y, _ = ndc(pose, aspect, pts)
        tight, other = (x, y) if np.ptp(x) > np.ptp(y) else (y, x)
        assert tight.max() == pytest.approx(0.8, abs=1e-9) and tight.min() == pytest.approx(-0.8, abs=1e-9)
        assert np.abs(other).max() <= 0.8 + 1e-9


def test_a_narrower_view_stands_farther_back_from_a_wide_mechanism():
    wide = np.array([[-0.1, 0, 0], [0.1, 0, 0], [0, 0.01, 0], [0, -0.01, 0]])
    near = fit_camera(wide, direction=(0, 0, 1), up=(0, 1, 0), aspect=2.0).distance
    far = fit_camera(wide, direction=(0, 0, 1), up=(0, 1, 0), aspect=0.5).distance
    assert far == pytest.approx(4 * near, rel=1e-9)  # width-bound: distance goes as 1/aspect


def _camera_message(pose, width: int, height: int, position=None) -> dict:
    """A browser's camera report, as viser's page sends it."""
    return {
        "type": "ViewerCameraMessage",
        "wxyz": [1.0, 0, 0, 0],
        "position": [float(v) for v in (position if position is not None else pose.position)],
        "fov": pose.fov,
        "near": pose.near,
        "far": pose.far,
        "image_height": height,
        "image_width": width,
        "look_at": list(pose.look_at),
        "up_direction": list(pose.up),
    }


def _last(c, kind: str, initial: bool = False):
    found = [v for k, v, i in c.camera if k == kind and i == initial]
    return np.asarray(found[-1]) if found else None


def _at(c, pose, initial: bool = False) -> bool:
    look_at, position = _last(c, "SetCameraLookAtMessage", initial), _last(c, "SetCameraPositionMessage", initial)
    return (
        look_at is not None
        and position is not None
        and np.allclose(look_at, pose.look_at, atol=1e-9)
        and np.allclose(position, pose.position, atol=1e-9)
    )


def test_each_browser_is_framed_for_its_view_and_again_when_the_view_changes_shape(live, http):
    """The viewer frames a client's camera for its own width/height when the scene comes (and
    makes that its Reset View target); a wider view is framed again while the camera is where the
    framing put it; a camera the user moved is left alone."""
    session = "tab-" + "5" * 32
    with ViserTestClient(f"{live.ws_url}/viser", session) as c:  # reports a 640 x 480 view
        c.wait_for(lambda c: c.storage_requests, what="the session question")
        r = http.post(
            f"/api/viewer/{session}/result", json={"model": json.loads((MODELS / "two_link_finger.json").read_text())}
        )
        assert r.status_code == 200, r.text
        s = live.viewer.sessions[session]
        first = frame_scene(s.scene, s.motion, aspect=640 / 480)
        c.wait_for(lambda c: _at(c, first), what="the camera framed for 640 x 480")
        c.wait_for(lambda c: _at(c, first, initial=True), what="the Reset View target")
        assert ("SetCameraFovMessage", pytest.approx(FOV), False) in c.camera

        c.send(_camera_message(first, 1600, 480))  # the editor's Enlarge: same camera, wider view
        wide = frame_scene(s.scene, s.motion, aspect=1600 / 480)
        assert wide.distance < first.distance
        c.wait_for(lambda c: _at(c, wide), what="the camera framed again for 1600 x 480")

        seen = len(c.camera)
        moved = np.asarray(wide.position) + [0.02, 0.0, 0.0]
        c.send(_camera_message(wide, 480, 480, position=moved))  # turned by the user, then narrowed
        time.sleep(0.5)
        assert len(c.camera) == seen
