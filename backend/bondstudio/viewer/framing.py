"""Framing a scene: where the 3D view's camera goes so the whole mechanism is in view.

Pure functions, no viser. :func:`scene_points` gathers, for every frame of a :class:`Motion`,
points whose convex hull holds everything the drawing shows (each shape's circumscribing box,
each pulley's rim, the joint axes, the tubes and the strings), so a camera that sees those
points sees the whole mechanism at every instant of the run. :func:`fit_camera` then places a
perspective camera looking along a given direction (the scene's own ``camera``, else a
three-quarter view from the front right) at the smallest distance, and with its look-at point
shifted across the view, such that every point falls inside the view frustum with the mechanism
spanning at most :data:`FILL` of the view's width and height. The fit is exact for a pinhole
camera: with the camera's right, up and forward axes ``r``, ``u``, ``f`` and a point at
``(x, y, z)`` in them (relative to the look-at point), the point is in view when
``|x - a| <= tx (d + z)`` and ``|y - b| <= ty (d + z)`` for the camera at distance ``d`` and
shifted by ``(a, b)``; the least ``d`` and its ``(a, b)`` have closed forms.

Lengths are metres, angles radians, the ground frame right-handed with z up (as in
:mod:`bondstudio.model.scene`); ``fov`` is the *vertical* field of view, as in viser and
three.js, and ``aspect`` the view's width over its height.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from bondstudio.model.scene import Box, Cylinder, Scene, Sphere
from bondstudio.viewer.kinematics import Motion, smooth_route, unit

#: The mechanism spans at most this share of the view's width and of its height.
FILL = 0.82
#: The vertical field of view the 3D view is given (viser's default, 75 degrees, distorts a
#: mechanism seen from close by).
FOV = math.radians(45.0)
#: From the mechanism towards the camera when the scene names no camera: front right, above.
DEFAULT_DIRECTION = (1.0, -1.6, 0.9)
DEFAULT_UP = (0.0, 0.0, 1.0)
#: At most this many frames of a run are gathered (evenly spread, first and last included).
MAX_FRAMES = 240
#: Half the length of a drawn joint axis (see ``drawing.Drawing._joint_axis``).
AXIS_HALF = 0.03


@dataclass(frozen=True)
class CameraPose:
    """A camera for viser: ``position``, ``look_at``, ``up`` in the ground frame, vertical
    ``fov`` (rad) and the clipping planes ``near``, ``far`` (m)."""

    position: tuple[float, float, float]
    look_at: tuple[float, float, float]
    up: tuple[float, float, float]
    fov: float
    near: float
    far: float

    @property
    def distance(self) -> float:
        """From the camera to its look-at point."""
        return math.dist(self.position, self.look_at)


def _box_corners(center, half) -> np.ndarray:
    signs = np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)], float)
    return np.asarray(center, float) + signs * np.asarray(half, float)


def _disc_square(center: np.ndarray, axis: np.ndarray, radius: float) -> np.ndarray:
    """The 4 corners of the square that circumscribes a disc of ``radius`` about ``axis``."""
    a = unit(axis)
    helper = np.array([1.0, 0, 0]) if abs(a[0]) < 0.9 else np.array([0, 1.0, 0])
    e1 = unit(np.cross(a, helper))
    e2 = np.cross(a, e1)
    return np.array([center + radius * (s1 * e1 + s2 * e2) for s1 in (-1, 1) for s2 in (-1, 1)])


def shape_points(shape) -> np.ndarray:
    """Points (K, 3) in the link's frame whose convex hull holds the shape."""
    if isinstance(shape, Cylinder):
        a, b = np.asarray(shape.start, float), np.asarray(shape.end, float)
        return np.vstack([_disc_square(a, b - a, shape.radius), _disc_square(b, b - a, shape.radius)])
    if isinstance(shape, Sphere):
        return _box_corners(shape.center, (shape.radius,) * 3)
    if isinstance(shape, Box):
        return _box_corners(shape.center, np.asarray(shape.size, float) / 2)
    raise TypeError(f"unknown shape {type(shape).__name__}")


def _link_local_points(scene: Scene, motion: Motion) -> dict[str, list[np.ndarray]]:
    """Per link (or "" for the ground), the points fixed to it: shapes, pulleys, joint axes."""
    local: dict[str, list[np.ndarray]] = {}
    for link in scene.links:
        local.setdefault(link.id, []).extend(shape_points(s) for s in link.shapes)
        if link.joint is not None:
            origin, axis = np.asarray(link.joint.origin, float), unit(link.joint.axis)
            local.setdefault(link.parent or "", []).append(
                np.stack([origin - AXIS_HALF * axis, origin + AXIS_HALF * axis])
            )
    for p in scene.pulleys:
        c, axis, r = np.asarray(p.center, float), unit(p.axis), motion.pulley_radius[p.id]
        rim = [_disc_square(c + k * p.width / 2 * axis, axis, r) for k in (-1, 1)]
        local.setdefault(p.link or "", []).extend(rim)
    return local


def frame_indices(count: int, most: int = MAX_FRAMES) -> np.ndarray:
    """At most ``most`` frame indices of ``count``, evenly spread, the first and last included."""
    if count <= most:
        return np.arange(count)
    return np.unique(np.linspace(0, count - 1, most).round().astype(int))


def scene_points(scene: Scene, motion: Motion, frames: np.ndarray | None = None) -> np.ndarray:
    """Points (K, 3) in the ground frame whose convex hull holds the whole drawing at each of
    ``frames`` (default: :func:`frame_indices` of the run)."""
    idx = frame_indices(len(motion)) if frames is None else np.asarray(frames, int)
    out: list[np.ndarray] = []
    for link_id, parts in _link_local_points(scene, motion).items():
        if not parts:
            continue
        pts = np.vstack(parts)
        if link_id == "":
            out.append(pts)
            continue
        rot, pos = motion.links[link_id]
        out.append((pos[idx, None, :] + np.einsum("nij,kj->nki", rot[idx], pts)).reshape(-1, 3))
    for s in scene.strings:
        out.append(smooth_route(s.route))
        out.append(np.asarray(motion.strings[s.id].points[idx], float).reshape(-1, 3))
    if not out:
        return np.zeros((1, 3))
    points = np.vstack(out)
    points = points[np.all(np.isfinite(points), axis=1)]  # a gap in the result draws nothing there
    return points if len(points) else np.zeros((1, 3))


def bounds(points: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The axis-aligned bounding box (lowest corner, highest corner) of ``points``."""
    p = np.asarray(points, float).reshape(-1, 3)
    return p.min(axis=0), p.max(axis=0)


def _basis(direction, up) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The camera's right, up and forward axes for a camera looking along ``-direction``."""
    f = -unit(np.asarray(direction, float))
    up_v = np.asarray(up, float)
    r = np.cross(f, up_v)
    if np.linalg.norm(r) < 1e-9:  # up along the view: any up normal to it
        helper = np.array([0.0, 1.0, 0.0]) if abs(f[1]) < 0.9 else np.array([1.0, 0.0, 0.0])
        r = np.cross(f, helper)
    r = unit(r)
    return r, np.cross(r, f), f


def fit_camera(
    points: np.ndarray,
    direction=DEFAULT_DIRECTION,
    up=DEFAULT_UP,
    fov: float = FOV,
    aspect: float = 4 / 3,
    fill: float = FILL,
) -> CameraPose:
    """The nearest camera looking along ``-direction`` (``direction`` points from the mechanism
    to the camera) that sees every one of ``points`` within ``fill`` of its view, for a view
    ``aspect`` times as wide as high and a vertical field of view ``fov``."""
    p = np.asarray(points, float).reshape(-1, 3)
    lo, hi = bounds(p)
    centre = (lo + hi) / 2
    size = float(np.linalg.norm(hi - lo)) or 0.05  # a single point: frame 5 cm round it
    r, u, f = _basis(direction, up)
    rel = p - centre
    x, y, z = rel @ r, rel @ u, rel @ f
    ty = math.tan(fov / 2) * fill
    tx = ty * max(aspect, 1e-3)
    need_x = (np.max(x - tx * z) - np.min(x + tx * z)) / (2 * tx)
    need_y = (np.max(y - ty * z) - np.min(y + ty * z)) / (2 * ty)
    near_gap = 0.05 * size  # the nearest point stays this far in front of the camera
    d = max(float(need_x), float(need_y), float(-np.min(z)) + near_gap)
    a = (np.max(x - tx * z) + np.min(x + tx * z)) / 2
    b = (np.max(y - ty * z) + np.min(y + ty * z)) / 2
    look_at = centre + a * r + b * u
    position = look_at - d * f
    nearest = d + float(np.min(z))
    farthest = d + float(np.max(z))
    return CameraPose(
        position=_vec(position),
        look_at=_vec(look_at),
        up=_vec(u),
        fov=float(fov),
        near=float(max(min(0.01, 0.2 * nearest), 1e-5)),
        far=float(max(1000.0, 4 * farthest)),
    )


def frame_scene(scene: Scene, motion: Motion, aspect: float = 4 / 3, fov: float = FOV) -> CameraPose:
    """The camera that shows the whole mechanism of ``scene`` over ``motion``, seen from the
    direction of the scene's own ``camera`` (its position minus its look-at point, and its up)
    or, without one, from :data:`DEFAULT_DIRECTION`."""
    cam = scene.camera
    direction, up = DEFAULT_DIRECTION, DEFAULT_UP
    if cam is not None and math.dist(cam.position, cam.look_at) > 1e-12:
        direction = tuple(np.subtract(cam.position, cam.look_at))
        up = cam.up
    return fit_camera(scene_points(scene, motion), direction, up, fov=fov, aspect=aspect)


def _vec(v) -> tuple[float, float, float]:
    return (float(v[0]), float(v[1]), float(v[2]))


__all__ = [
    "FILL",
    "FOV",
    "CameraPose",
    "bounds",
    "fit_camera",
    "frame_indices",
    "frame_scene",
    "scene_points",
    "shape_points",
]
