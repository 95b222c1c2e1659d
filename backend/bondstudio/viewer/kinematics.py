"""Poses of a scene over a simulation result: pure functions, no viser.

``motion(scene, result_series, parameters)`` evaluates every expression of the scene at every
output time once, and returns a :class:`Motion`: each link's pose in the ground frame, each
pulley's radius and each string's polyline, tension and length, frame by frame. The animation
then only picks frames; nothing is computed per tick.

A string's drawn path is: its fastening point on the start pulley, the arc it is wound on,
the point where it leaves the rim (the tangent towards the tube), the tube's route, and the
same at the end pulley. Its length therefore changes with the joint angles exactly as the
wound arcs do; for a scene that matches its bond graph the change equals the string stretch
the engine computes (tested in ``tests/viewer/test_kinematics.py``).

A stop is at its limit, frame by frame, where its angle is at or beyond ``min`` or ``max``;
its range arc (when the scene gives the direction of angle 0) is fixed in its link's frame.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field

import numpy as np

from bondstudio.core import expressions as ex
from bondstudio.model.scene import JointStop, Link, Pulley, Scene, StringEnd, StringTube

#: Points on each wound arc of a drawn string.
ARC_POINTS = 24


class SceneError(ValueError):
    """A scene that cannot be drawn from a result; ``field`` names the place in the scene."""

    def __init__(self, field: str, message: str, hint: str | None = None):
        self.field = field
        self.message = message
        self.hint = hint
        super().__init__(f"{field}: {message}")


@dataclass
class StringFrames:
    points: np.ndarray  # (N, M, 3) polyline in the ground frame
    tension: np.ndarray  # (N,)
    length: np.ndarray  # (N,) drawn length of the polyline
    wound: np.ndarray  # (N, 2) arc angles (rad) wound on the start and end pulleys
    slack_below: float
    free_mid: tuple[int, int] = (0, 0)  # indices of the free stretches' midpoints in ``points``


@dataclass
class StopFrames:
    angle: np.ndarray  # (N,) the joint coordinate the limits bound
    lo: float | None
    hi: float | None
    #: (N,) -1 at or beyond the lower limit, +1 at or beyond the upper one, 0 inside the range
    side: np.ndarray
    #: (M, 3) the allowed range as an arc in the stop's link frame (None without a zero direction)
    arc: np.ndarray | None = None

    @property
    def hit(self) -> np.ndarray:
        """(N,) True where the joint is at or beyond a limit."""
        return self.side != 0


@dataclass
class Motion:
    """A scene's poses at every output time of a result."""

    t: np.ndarray
    #: link id -> (rotation (N, 3, 3), position (N, 3)) in the ground frame
    links: dict[str, tuple[np.ndarray, np.ndarray]]
    pulley_radius: dict[str, float]
    strings: dict[str, StringFrames]
    tension_max: float
    #: the result series the scene reads, by name (for the read-outs)
    values: dict[str, np.ndarray] = field(default_factory=dict)
    stops: dict[str, StopFrames] = field(default_factory=dict)

    def __len__(self) -> int:
        return len(self.t)

    def index(self, time: float) -> int:
        """The frame at or just before ``time`` (clamped to the result's span)."""
        i = int(np.searchsorted(self.t, time, side="right")) - 1
        return min(max(i, 0), len(self.t) - 1)

    def link_pose(self, link: str, i: int) -> tuple[np.ndarray, np.ndarray]:
        """(wxyz, position) of a link at frame ``i``."""
        rot, pos = self.links[link]
        return quaternion_wxyz(rot[i]), pos[i]


# -- expressions over a result ------------------------------------------------------------------


class _Values:
    """Names an expression of the scene may read: result series, parameters, ``t``."""

    def __init__(self, t: np.ndarray, series: Mapping[str, np.ndarray], parameters: Mapping[str, float]):
        self.t = t
        self.series = series
        self.parameters = parameters
        self.read: list[str] = []

    def resolve(self, text: str | float, where: str, *, constant: bool = False) -> ex.Node:
        try:
            tree = ex.parse(text)
        except ex.ExpressionError as exc:
            raise SceneError(where, f"{exc.reason} in {text!r}") from None

        def rep(n: ex.Node) -> ex.Node | None:
            if isinstance(n, ex.Name):
                key = n.name
            elif isinstance(n, ex.Ref):
                key = f"{n.owner}.{n.attr}"
            else:
                return None
            if key in self.parameters:
                return ex.Var("par:" + key)
            if constant:
                raise SceneError(
                    where, f"{key!r} is not a parameter of the model", "sizes may use numbers and parameters only"
                )
            if key == "t":
                return ex.Var("t")
            if key in self.series:
                if key not in self.read:
                    self.read.append(key)
                return ex.Var("s:" + key)
            known = ", ".join(list(self.series)[:12])
            raise SceneError(
                where,
                f"{key!r} is neither a parameter nor a series of the result",
                f"use an observer, output or state, e.g. one of: {known}",
            )

        return ex.substitute(tree, rep)

    def array(self, text: str | float, where: str) -> np.ndarray:
        node = self.resolve(text, where)
        with np.errstate(all="ignore"):
            out = np.broadcast_to(np.asarray(_eval(node, self._lookup), dtype=float), self.t.shape).copy()
        if not np.all(np.isfinite(out)):
            raise SceneError(where, f"{text!r} is not finite everywhere in the result")
        return out

    def constant(self, text: str | float, where: str) -> float:
        node = self.resolve(text, where, constant=True)
        try:
            v = float(ex.evaluate(node, lambda k: self.parameters[k[4:]]))
        except (ArithmeticError, ValueError) as exc:
            raise SceneError(where, f"{text!r}: {exc}") from None
        if not math.isfinite(v):
            raise SceneError(where, f"{text!r} is not a finite number")
        return v

    def _lookup(self, key: str):
        if key == "t":
            return self.t
        if key.startswith("par:"):
            return self.parameters[key[4:]]
        return np.asarray(self.series[key[2:]], dtype=float)


def _eval(node: ex.Node, values):
    """Evaluate a resolved tree over numpy arrays (the array forms of the whitelisted functions)."""
    if isinstance(node, ex.Num):
        return node.value
    if isinstance(node, ex.Var):
        return values(node.key)
    assert isinstance(node, ex.Op), node
    op = node.op
    args = [_eval(a, values) for a in node.args]
    if op == "sum":
        return sum(args[1:], args[0])
    if op == "neg":
        return -args[0]
    if op in ex.BINARY:
        a, b = args
        return {"+": np.add, "-": np.subtract, "*": np.multiply, "/": np.divide, "**": np.power, "%": np.mod}[op](a, b)
    if op in ex.COMPARE:
        a, b = args
        return {
            "<": np.less,
            "<=": np.less_equal,
            ">": np.greater,
            ">=": np.greater_equal,
            "==": np.equal,
            "!=": np.not_equal,
        }[op](a, b).astype(float)
    if op == "and":
        return np.logical_and.reduce(np.broadcast_arrays(*args)).astype(float)
    if op == "or":
        return np.logical_or.reduce(np.broadcast_arrays(*args)).astype(float)
    if op == "not":
        return np.logical_not(args[0]).astype(float)
    return ex.FUNCTIONS[op].array(*args)


# -- rotations ----------------------------------------------------------------------------------


def unit(v) -> np.ndarray:
    v = np.asarray(v, dtype=float)
    return v / np.linalg.norm(v, axis=-1, keepdims=True)


def axis_angle(axis, angle: np.ndarray) -> np.ndarray:
    """Rotation matrices (N, 3, 3) about a fixed unit ``axis`` by ``angle`` (N,) (Rodrigues)."""
    x, y, z = unit(axis)
    k = np.array([[0, -z, y], [z, 0, -x], [-y, x, 0]])
    s, c = np.sin(angle)[:, None, None], np.cos(angle)[:, None, None]
    return np.eye(3) + s * k + (1 - c) * (k @ k)


def quaternion_wxyz(r: np.ndarray) -> np.ndarray:
    """The unit quaternion (w, x, y, z) of one rotation matrix."""
    m = r
    tr = m[0, 0] + m[1, 1] + m[2, 2]
    if tr > 0:
        s = math.sqrt(tr + 1.0) * 2
        q = [0.25 * s, (m[2, 1] - m[1, 2]) / s, (m[0, 2] - m[2, 0]) / s, (m[1, 0] - m[0, 1]) / s]
    elif m[0, 0] > m[1, 1] and m[0, 0] > m[2, 2]:
        s = math.sqrt(1.0 + m[0, 0] - m[1, 1] - m[2, 2]) * 2
        q = [(m[2, 1] - m[1, 2]) / s, 0.25 * s, (m[0, 1] + m[1, 0]) / s, (m[0, 2] + m[2, 0]) / s]
    elif m[1, 1] > m[2, 2]:
        s = math.sqrt(1.0 + m[1, 1] - m[0, 0] - m[2, 2]) * 2
        q = [(m[0, 2] - m[2, 0]) / s, (m[0, 1] + m[1, 0]) / s, 0.25 * s, (m[1, 2] + m[2, 1]) / s]
    else:
        s = math.sqrt(1.0 + m[2, 2] - m[0, 0] - m[1, 1]) * 2
        q = [(m[1, 0] - m[0, 1]) / s, (m[0, 2] + m[2, 0]) / s, (m[1, 2] + m[2, 1]) / s, 0.25 * s]
    q = np.array(q)
    return q / np.linalg.norm(q)


def rotation_between(a, b) -> np.ndarray:
    """A rotation matrix taking unit vector ``a`` to unit vector ``b``."""
    a, b = unit(a), unit(b)
    v = np.cross(a, b)
    c = float(np.dot(a, b))
    if c < -1 + 1e-12:  # opposite: turn half a turn about any normal
        n = np.cross(a, [1.0, 0, 0])
        if np.linalg.norm(n) < 1e-6:
            n = np.cross(a, [0, 1.0, 0])
        return axis_angle(unit(n), np.array([math.pi]))[0]
    k = np.array([[0, -v[2], v[1]], [v[2], 0, -v[0]], [-v[1], v[0], 0]])
    return np.eye(3) + k + k @ k / (1 + c)


def reference_direction(axis) -> np.ndarray:
    """The pulley's reference direction: the part of x (else z) normal to ``axis``."""
    a = unit(axis)
    for d in (np.array([1.0, 0, 0]), np.array([0, 0, 1.0])):
        r = d - np.dot(d, a) * a
        if np.linalg.norm(r) > 1e-6:
            return unit(r)
    raise AssertionError("unreachable")


# -- the motion ---------------------------------------------------------------------------------


def motion(scene: Scene, t: np.ndarray, series: Mapping[str, np.ndarray], parameters: Mapping[str, float]) -> Motion:
    """Every frame of ``scene`` over a result (time ``t`` and its series by name)."""
    t = np.asarray(t, dtype=float)
    n = len(t)
    values = _Values(t, series, parameters)
    index = {link.id: i for i, link in enumerate(scene.links)}
    links: dict[str, tuple[np.ndarray, np.ndarray]] = {}
    for link in scene.link_order():
        where = f"scene.links[{index[link.id]}]"
        rot_local, pos_local = _local(link, values, where, n)
        if link.parent is None:
            links[link.id] = (rot_local, pos_local)
        else:
            rp, pp = links[link.parent]
            links[link.id] = (rp @ rot_local, pp + np.einsum("nij,nj->ni", rp, pos_local))

    radius = {}
    for i, p in enumerate(scene.pulleys):
        r = values.constant(p.radius, f"scene.pulleys[{i}].radius")
        if r <= 0:
            raise SceneError(f"scene.pulleys[{i}].radius", f"the radius must be positive, got {r:g} m")
        radius[p.id] = r
    pulleys = {p.id: p for p in scene.pulleys}

    strings = {}
    for i, s in enumerate(scene.strings):
        tension = values.array(s.tension, f"scene.strings[{i}].tension")
        strings[s.id] = _string_frames(s, pulleys, radius, links, tension, n)

    stops = {stop.id: _stop_frames(stop, values, f"scene.stops[{i}]") for i, stop in enumerate(scene.stops)}

    for i, name in enumerate(scene.readouts or ()):
        values.array(name, f"scene.readouts[{i}]")  # checks the name and marks it read
    if scene.tension_max is not None:
        tmax = values.constant(scene.tension_max, "scene.tension_max")
    else:
        tmax = max((float(np.max(sf.tension)) for sf in strings.values()), default=0.0)
    return Motion(
        t=t,
        links=links,
        pulley_radius=radius,
        strings=strings,
        tension_max=tmax if tmax > 0 else 1.0,
        values={k: np.asarray(series[k], dtype=float) for k in values.read},
        stops=stops,
    )


#: Points on a stop's range arc.
RANGE_POINTS = 48


def _stop_frames(stop: JointStop, values: _Values, where: str) -> StopFrames:
    angle = values.array(stop.angle, f"{where}.angle")
    lo = None if stop.min is None else values.constant(stop.min, f"{where}.min")
    hi = None if stop.max is None else values.constant(stop.max, f"{where}.max")
    if lo is not None and hi is not None and lo >= hi:
        raise SceneError(f"{where}.min", f"min ({lo:g} rad) must be below max ({hi:g} rad)")
    side = np.zeros(len(angle), dtype=np.int8)
    if lo is not None:
        side[angle <= lo] = -1
    if hi is not None:
        side[angle >= hi] = 1
    arc = None
    if stop.zero is not None:
        a0 = lo if lo is not None else float(np.min(angle))
        a1 = hi if hi is not None else float(np.max(angle))
        off = np.asarray(stop.zero, float) - np.dot(stop.zero, unit(stop.axis)) * unit(stop.axis)
        if np.linalg.norm(off) < 1e-9:
            raise SceneError(
                f"{where}.zero", "must not lie along the axis", "give the moving link's direction at angle 0"
            )
        zero = unit(off)
        turns = axis_angle(stop.axis, np.linspace(a0, a1, RANGE_POINTS))
        reach = stop.range_radius if stop.range_radius is not None else 3 * stop.radius
        arc = np.asarray(stop.center, float) + reach * (turns @ zero)
    return StopFrames(angle=angle, lo=lo, hi=hi, side=side, arc=arc)


def _local(link: Link, values: _Values, where: str, n: int) -> tuple[np.ndarray, np.ndarray]:
    if link.joint is not None:
        angle = values.array(link.joint.angle, f"{where}.joint.angle")
        return axis_angle(link.joint.axis, angle), np.tile(np.asarray(link.joint.origin, float), (n, 1))
    if link.pose is not None:
        pos = np.stack([values.array(e, f"{where}.pose.position[{k}]") for k, e in enumerate(link.pose.position)], -1)
        rot = np.tile(np.eye(3), (n, 1, 1))
        if link.pose.rotation is not None:
            r = link.pose.rotation
            u1 = np.stack([values.array(e, f"{where}.pose.rotation.u1[{k}]") for k, e in enumerate(r.u1)], -1)
            u2 = np.stack([values.array(e, f"{where}.pose.rotation.u2[{k}]") for k, e in enumerate(r.u2)], -1)
            # Integrated columns drift from orthonormal: Gram-Schmidt them for drawing.
            c1 = unit(u1)
            c2 = unit(u2 - np.sum(u2 * c1, -1, keepdims=True) * c1)
            c3 = np.cross(c1, c2)
            if r.u3 is not None:
                u3 = np.stack([values.array(e, f"{where}.pose.rotation.u3[{k}]") for k, e in enumerate(r.u3)], -1)
                c3 = np.where(np.sum(u3 * c3, -1, keepdims=True) < 0, -c3, c3)
            rot = np.stack([c1, c2, c3], -1)
        return rot, pos
    return np.tile(np.eye(3), (n, 1, 1)), np.tile(np.asarray(link.offset, float), (n, 1))


def pulley_frame(p: Pulley, links: Mapping[str, tuple[np.ndarray, np.ndarray]], n: int):
    """Centre (N,3), axis (N,3) and reference direction (N,3) of a pulley in the ground frame."""
    c, a, r = np.asarray(p.center, float), unit(p.axis), reference_direction(p.axis)
    if p.link is None:
        return np.tile(c, (n, 1)), np.tile(a, (n, 1)), np.tile(r, (n, 1))
    rot, pos = links[p.link]
    return pos + rot @ c, rot @ a, rot @ r


def _wrap(end: StringEnd, p: Pulley, radius: float, links, toward: np.ndarray, n: int):
    """Arc points (N, ARC_POINTS, 3) from the fastening point to the leaving point, and the
    wound angle (N,), for a string end whose free part runs to ``toward`` (N, 3)."""
    c, a, u = pulley_frame(p, links, n)
    v = np.cross(a, u)
    d = toward - c
    dx, dy = np.sum(d * u, -1), np.sum(d * v, -1)
    rho = np.hypot(dx, dy)
    alpha = np.arctan2(dy, dx)
    beta = np.arccos(np.clip(radius / np.maximum(rho, 1e-12), -1.0, 1.0))
    s = float(end.wind)

    # Of the two tangent points, the one where the free part leaves against the winding sense.
    def leaves_against(phi: np.ndarray) -> np.ndarray:
        ex_, ey_ = np.cos(phi), np.sin(phi)
        return (dx - radius * ex_) * (-ey_ * s) + (dy - radius * ey_) * (ex_ * s) < 0

    phi_leave = np.where(leaves_against(alpha + beta), alpha + beta, alpha - beta)
    phi_attach = end.attach
    wound = np.mod(s * (phi_attach - phi_leave), 2 * math.pi)
    k = np.linspace(1.0, 0.0, ARC_POINTS)  # from the fastening point to the leaving point
    phis = phi_leave[:, None] + s * wound[:, None] * k[None, :]
    pts = c[:, None, :] + radius * (np.cos(phis)[..., None] * u[:, None, :] + np.sin(phis)[..., None] * v[:, None, :])
    return pts, wound


def smooth_route(points, per_segment: int = 10) -> np.ndarray:
    """A tube's route through its points as a centripetal Catmull-Rom curve, sampled densely.

    The tube is drawn along this curve and the string runs along the same one, so the string
    stays inside its tube round the bends."""
    p = np.asarray(points, float)
    if len(p) < 3:
        return p
    ext = np.vstack([2 * p[0] - p[1], p, 2 * p[-1] - p[-2]])
    out = [p[0]]
    for i in range(1, len(ext) - 2):
        p0, p1, p2, p3 = ext[i - 1], ext[i], ext[i + 1], ext[i + 2]
        t0 = 0.0
        t1 = t0 + max(np.linalg.norm(p1 - p0) ** 0.5, 1e-9)
        t2 = t1 + max(np.linalg.norm(p2 - p1) ** 0.5, 1e-9)
        t3 = t2 + max(np.linalg.norm(p3 - p2) ** 0.5, 1e-9)
        for u in np.linspace(t1, t2, per_segment + 1)[1:]:
            a1 = (t1 - u) / (t1 - t0) * p0 + (u - t0) / (t1 - t0) * p1
            a2 = (t2 - u) / (t2 - t1) * p1 + (u - t1) / (t2 - t1) * p2
            a3 = (t3 - u) / (t3 - t2) * p2 + (u - t2) / (t3 - t2) * p3
            b1 = (t2 - u) / (t2 - t0) * a1 + (u - t0) / (t2 - t0) * a2
            b2 = (t3 - u) / (t3 - t1) * a2 + (u - t1) / (t3 - t1) * a3
            out.append((t2 - u) / (t2 - t1) * b1 + (u - t1) / (t2 - t1) * b2)
    return np.asarray(out)


def _string_frames(s: StringTube, pulleys, radius, links, tension: np.ndarray, n: int) -> StringFrames:
    route = smooth_route(s.route)
    first, last = np.tile(route[0], (n, 1)), np.tile(route[-1], (n, 1))
    ps, pe = pulleys[s.start.pulley], pulleys[s.end.pulley]
    arc_s, wound_s = _wrap(s.start, ps, radius[ps.id], links, first, n)
    arc_e, wound_e = _wrap(s.end, pe, radius[pe.id], links, last, n)
    mid_s = 0.5 * (arc_s[:, -1] + first)[:, None, :]  # the free stretches' midpoints, sagged when slack
    mid_e = 0.5 * (arc_e[:, -1] + last)[:, None, :]
    pts = np.concatenate([arc_s, mid_s, np.tile(route, (n, 1, 1)), mid_e, arc_e[:, ::-1, :]], axis=1)
    free_mid = (ARC_POINTS, ARC_POINTS + 1 + len(route))
    length = np.sum(np.linalg.norm(np.diff(pts, axis=1), axis=-1), axis=1)
    # The polyline's chords fall short of the arcs; use the exact arc lengths for the length.
    chord = lambda arc: np.sum(np.linalg.norm(np.diff(arc, axis=1), axis=-1), axis=1)  # noqa: E731
    length = length - chord(arc_s) - chord(arc_e) + radius[ps.id] * wound_s + radius[pe.id] * wound_e
    return StringFrames(
        points=pts.astype(np.float32),
        tension=tension,
        length=length,
        wound=np.stack([wound_s, wound_e], -1),
        slack_below=s.slack_below,
        free_mid=free_mid,
    )


def tension_color(tension: float, tension_max: float, slack_below: float) -> tuple[int, int, int]:
    """Colour of a string: grey when slack, then from amber (low) to red (``tension_max``)."""
    if tension <= slack_below:
        return (150, 150, 150)
    x = min(max(tension / tension_max, 0.0), 1.0)
    lo, hi = np.array([240, 190, 40]), np.array([215, 25, 30])
    c = lo + (hi - lo) * x
    return (int(c[0]), int(c[1]), int(c[2]))


def sagged(frames: StringFrames, i: int, amount: float, down=(0.0, 0.0, -1.0)) -> np.ndarray:
    """The polyline of frame ``i``, its free stretches bowed down by ``amount`` m (a slack string)."""
    pts = frames.points[i].copy()
    for k in frames.free_mid:
        pts[k] = pts[k] + amount * np.asarray(down)
    return pts
