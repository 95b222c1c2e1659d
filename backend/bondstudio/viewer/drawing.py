"""Drawing a scene with viser: nodes made once, then moved frame by frame.

:class:`Drawing` works on any viser ``SceneApi``: a client's own (``client.scene``, the live
view of one editor session) or a throw-away server's (an exported recording). Scene-tree names:

- ``/bs/links/<id>``: one frame per link, posed in the ground frame each tick; its shapes,
  its pulleys (``pulley_<id>``) and the axes of the joints of its child links (``axis_<id>``)
  are children, so they move with it and need no messages of their own;
- ``/bs/tubes/<id>``: each tube's route (static);
- ``/bs/strings/<id>``: each string's polyline, coloured by its tension (moved each tick);
- ``/bs/tension/<id>``: a label with the tension beside each tube;
- ``stop_<id>`` under its link's frame (``/bs/stops`` for the ground): the allowed range as a
  faint arc (static), and ``hit``, a red ring round the joint with a translucent red ball and a
  label, made once and shown only while the joint is at or beyond a limit (viser 1.1.1 has no
  colour setter on meshes, and toggling ``visible`` is one small message).
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np

from bondstudio.model.scene import Box, Cylinder, JointStop, Link, Scene, Sphere
from bondstudio.viewer.kinematics import (
    Motion,
    quaternion_wxyz,
    rotation_between,
    sagged,
    smooth_route,
    tension_color,
    unit,
)

if TYPE_CHECKING:  # viser is imported where a server starts, not with this module
    from viser import FrameHandle, LabelHandle, LineSegmentsHandle, SplineCatmullRomHandle

ROOT = "/bs"
AXIS_COLOR = (40, 90, 220)
STRING_THICKNESS = 0.0009
#: How much of a taut string's colour shows through its tube.
TUBE_TINT = 0.7
#: How far a slack string's free stretches sag, as a fraction of the pulley radius.
SLACK_SAG = 0.6
STOP_COLOR = (220, 30, 30)
RANGE_COLOR = (225, 160, 160)
#: Points on a stop's ring.
RING_POINTS = 40


def _rgb(color: str) -> tuple[int, int, int]:
    return int(color[1:3], 16), int(color[3:5], 16), int(color[5:7], 16)


def _segments(polyline: np.ndarray) -> np.ndarray:
    """An (M, 3) polyline as viser line segments (M-1, 2, 3)."""
    return np.stack([polyline[:-1], polyline[1:]], axis=1).astype(np.float32)


class Drawing:
    """The nodes of one scene in one viser scene API, and :meth:`show` to pose them."""

    def __init__(self, api, scene: Scene, motion: Motion, frame: int = 0):
        self.api = api
        self.scene = scene
        self.motion = motion
        self.frame = -1
        self.links: dict[str, FrameHandle] = {}
        self.strings: dict[str, LineSegmentsHandle] = {}
        self.tubes: dict[str, SplineCatmullRomHandle] = {}
        self.labels: dict[str, LabelHandle] = {}
        self._colors: dict[str, tuple[int, int, int]] = {}
        self._label_text: dict[str, str] = {}
        self.stops: dict[str, FrameHandle] = {}
        self._stop_labels: dict[str, LabelHandle] = {}
        self._stop_side: dict[str, int] = {}
        self._build(frame)

    # -- building ------------------------------------------------------------------------------

    def _build(self, frame: int) -> None:
        api, scene, m = self.api, self.scene, self.motion
        api.set_up_direction("+z")
        self.root = api.add_frame(ROOT, show_axes=False)
        for link in scene.link_order():
            wxyz, pos = m.link_pose(link.id, frame)
            self.links[link.id] = api.add_frame(f"{ROOT}/links/{link.id}", show_axes=False, wxyz=wxyz, position=pos)
            for k, shape in enumerate(link.shapes):
                self._shape(f"{ROOT}/links/{link.id}/shape{k}", shape)
        for link in scene.links:
            if link.joint is not None:
                self._joint_axis(link)
        for p in scene.pulleys:
            self._pulley(p, m.pulley_radius[p.id])
        for stop in scene.stops:
            self._stop(stop)
        for s in scene.strings:
            route = smooth_route(s.route)
            self.tubes[s.id] = api.add_spline_catmull_rom(
                f"{ROOT}/tubes/{s.id}", points=route, thickness=2 * s.tube_radius, color=_rgb(s.tube_color)
            )
            for j, end in enumerate((route[0], route[-1])):  # the tube's end fittings
                api.add_icosphere(
                    f"{ROOT}/tubes/{s.id}/end{j}", radius=s.tube_radius * 1.3, color=_rgb(s.tube_color), position=end
                )
            self.strings[s.id] = api.add_line_segments(
                f"{ROOT}/strings/{s.id}",
                points=_segments(m.strings[s.id].points[frame]),
                colors=(150, 150, 150),
                thickness=STRING_THICKNESS,
            )
            mid = route[len(route) // 2]
            self.labels[s.id] = api.add_label(
                f"{ROOT}/tension/{s.id}",
                text=s.label or s.id,
                position=mid,
                font_screen_scale=0.8,
                anchor="center-left",
            )
        self.show(frame)

    def _shape(self, name: str, shape) -> None:
        api = self.api
        if isinstance(shape, Cylinder):
            a, b = np.asarray(shape.start, float), np.asarray(shape.end, float)
            wxyz = quaternion_wxyz(rotation_between([0, 0, 1.0], b - a))
            api.add_cylinder(
                name,
                radius=shape.radius,
                height=float(np.linalg.norm(b - a)),
                color=_rgb(shape.color),
                opacity=shape.opacity,
                wxyz=wxyz,
                position=(a + b) / 2,
            )
        elif isinstance(shape, Sphere):
            api.add_icosphere(
                name, radius=shape.radius, color=_rgb(shape.color), opacity=shape.opacity, position=shape.center
            )
        elif isinstance(shape, Box):
            api.add_box(
                name, dimensions=shape.size, color=_rgb(shape.color), opacity=shape.opacity, position=shape.center
            )

    def _joint_axis(self, link: Link) -> None:
        """The joint axis as a thin blue rod through the joint, fixed to the parent, with its name."""
        j = link.joint
        assert j is not None
        base = f"{ROOT}/links/{link.parent}" if link.parent else f"{ROOT}/axes"
        axis = unit(j.axis)
        origin = np.asarray(j.origin, float)
        half = 0.03
        wxyz = quaternion_wxyz(rotation_between([0, 0, 1.0], axis))
        self.api.add_cylinder(
            f"{base}/axis_{link.id}", radius=0.0009, height=2 * half, color=AXIS_COLOR, wxyz=wxyz, position=origin
        )
        self.api.add_icosphere(
            f"{base}/axis_{link.id}/tip", radius=0.0018, color=AXIS_COLOR, position=(0.0, 0.0, half)
        )  # marks the positive sense
        if j.label:
            self.api.add_label(
                f"{base}/axis_{link.id}/label",
                text=j.label,
                position=(0.0, 0.0, half + 0.003),
                font_screen_scale=0.9,
                anchor="bottom-center",
            )

    def _pulley(self, p, radius: float) -> None:
        base = f"{ROOT}/links/{p.link}" if p.link else f"{ROOT}/ground"
        axis = unit(p.axis)
        wxyz = quaternion_wxyz(rotation_between([0, 0, 1.0], axis))
        name = f"{base}/pulley_{p.id}"
        self.api.add_cylinder(
            name, radius=radius, height=p.width, color=_rgb(p.color), wxyz=wxyz, position=p.center, radial_segments=48
        )
        # A spoke shows the pulley turning; the cylinder's own z is the pulley axis.
        self.api.add_box(
            f"{name}/spoke",
            dimensions=(radius * 1.6, radius * 0.18, p.width * 1.15),
            color=(70, 75, 85),
            position=(0.0, 0.0, 0.0),
        )

    def _stop(self, stop: JointStop) -> None:
        """The stop's faint range arc (if any) and its hidden marker: a red ring about the joint
        axis, a translucent red ball on the joint and a label."""
        base = f"{ROOT}/links/{stop.link}/stop_{stop.id}" if stop.link else f"{ROOT}/stops/stop_{stop.id}"
        api, frames = self.api, self.motion.stops[stop.id]
        center, axis, r = np.asarray(stop.center, float), unit(stop.axis), stop.radius
        api.add_frame(base, show_axes=False)
        if frames.arc is not None:  # the range, with a short tick across each end
            ends = [frames.arc[0], frames.arc[-1]]
            ticks = [np.stack([center + 0.85 * (e - center), center + 1.15 * (e - center)]) for e in ends]
            api.add_line_segments(
                f"{base}/range",
                points=np.concatenate([_segments(frames.arc), *(_segments(t) for t in ticks)]),
                colors=RANGE_COLOR,
                thickness=0.0006,
            )
        u = np.cross(axis, [1.0, 0, 0])
        if np.linalg.norm(u) < 1e-6:
            u = np.cross(axis, [0, 1.0, 0])
        u = unit(u)
        v = np.cross(axis, u)
        phi = np.linspace(0.0, 2 * math.pi, RING_POINTS + 1)
        ring = center + 1.05 * r * (np.cos(phi)[:, None] * u + np.sin(phi)[:, None] * v)
        side = int(frames.side[max(self.frame, 0)])
        hit = api.add_frame(f"{base}/hit", show_axes=False, visible=side != 0)
        api.add_line_segments(f"{base}/hit/ring", points=_segments(ring), colors=STOP_COLOR, thickness=0.0018)
        api.add_icosphere(f"{base}/hit/ball", radius=0.85 * r, color=STOP_COLOR, opacity=0.35, position=center)
        self._stop_labels[stop.id] = api.add_label(
            f"{base}/hit/label",
            text=_stop_text(stop, side),
            position=center + 1.3 * r * v,
            font_screen_scale=0.8,
            anchor="bottom-center",
        )
        self.stops[stop.id] = hit
        self._stop_side[stop.id] = side

    def remove(self) -> None:
        """Remove every node of the drawing (removing the root removes its descendants)."""
        self.root.remove()

    # -- moving --------------------------------------------------------------------------------

    def show(self, i: int, force: bool = False) -> bool:
        """Pose everything as at frame ``i``; False when it already was."""
        if i == self.frame and not force:
            return False
        m = self.motion
        for link_id, handle in self.links.items():
            wxyz, pos = m.link_pose(link_id, i)
            handle.wxyz = wxyz
            handle.position = pos
        for s in self.scene.strings:
            sf = m.strings[s.id]
            tension = float(sf.tension[i])
            slack = tension <= sf.slack_below
            pts = sagged(sf, i, SLACK_SAG * m.pulley_radius[s.start.pulley]) if slack else sf.points[i]
            handle = self.strings[s.id]
            handle.points = _segments(pts)
            color = tension_color(tension, m.tension_max, sf.slack_below)
            if color != self._colors.get(s.id):
                handle.colors = np.tile(np.asarray(color, np.uint8), (len(pts) - 1, 2, 1))
                # The tube hides the string inside it: tint the tube with the string's colour.
                grey = np.asarray(_rgb(s.tube_color), float)
                tint = grey if slack else TUBE_TINT * np.asarray(color, float) + (1 - TUBE_TINT) * grey
                red, green, blue = (int(c) for c in tint)
                self.tubes[s.id].color = (red, green, blue)
                self._colors[s.id] = color
            text = f"{s.label or s.id}: {s.tension} = {tension:.4g} N" + (" (slack)" if slack else "")
            if text != self._label_text.get(s.id):
                self.labels[s.id].text = text
                self._label_text[s.id] = text
        for stop in self.scene.stops:
            side = int(m.stops[stop.id].side[i])
            if side != self._stop_side.get(stop.id):
                self.stops[stop.id].visible = side != 0
                if side != 0:
                    self._stop_labels[stop.id].text = _stop_text(stop, side)
                self._stop_side[stop.id] = side
        self.frame = i
        return True


def _stop_text(stop: JointStop, side: int) -> str:
    """The marker's label: which stop the joint is on (its name is user text, shown as text)."""
    return f"{stop.label or stop.id}: at its {'lower' if side < 0 else 'upper'} limit"


def frame_count(t_end: float, speed: float, fps: float) -> int:
    """Frames of a playback of ``t_end`` simulated seconds at ``speed`` and ``fps`` (at least 2)."""
    n = t_end / speed * fps
    return max(2, int(math.ceil(n)) + 1) if math.isfinite(n) else 2**62


def frame_times(t_end: float, speed: float, fps: float) -> np.ndarray:
    """Simulated times of the frames of a playback at ``speed`` and ``fps`` frames per second."""
    return np.linspace(0.0, t_end, frame_count(t_end, speed, fps))
