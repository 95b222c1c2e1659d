"""The ``scene`` section of a model document: what the 3D view shows and what moves it.

A scene is a tree of rigid *links*. Each link hangs from its ``parent`` (another link, or the
ground when ``parent`` is null) by one of

- a revolute ``joint``: the link turns by ``angle`` about ``axis`` through ``origin`` (both in the
  parent's frame); ``angle`` is an expression of the result (``thetaA``, ``pi - thetaA``);
- a free ``pose``: ``position`` (three expressions) and optionally ``rotation`` given as the
  columns ``u1``, ``u2`` (and ``u3``, else ``u1 x u2``) of the rotation matrix, for the rigid
  bodies of a vector bond graph;
- neither: the link is fixed to its parent (e.g. the proximal phalanx of a finger).

*Stops* mark a joint's limits: while the joint's ``angle`` (an expression of the result, the
coordinate the limits bound) is at or beyond ``min`` or ``max``, a red ring shows at the joint;
with a ``zero`` direction the allowed range is drawn faintly as an arc. *Pulleys* are fixed to
a link and turn with it. *Strings* (string-tube pairs) run from a
pulley through a tube, a fixed route in the ground frame, to another pulley; each string is
coloured by its ``tension`` expression (grey and sagging when slack).

All lengths are metres, angles radians, in a right-handed frame with z up. Expressions use the
model's expression language; they may name the model's parameters, ``t`` and any series of a
simulation result (states such as ``JA.p``, observers, outputs, bond variables ``b3.e``).
Geometry sizes (pulley radii) may be parameter expressions such as ``r1A``, so a slider that
changes a radius changes the drawing too. Expressions are checked against a result when the
viewer receives one; this module checks only the structure.
"""

from __future__ import annotations

import math
from typing import Annotated, Literal

from pydantic import BaseModel, ConfigDict, Field, field_validator, model_validator

Identifier = Annotated[str, Field(min_length=1, max_length=64, pattern=r"^[A-Za-z_][A-Za-z0-9_]*$")]
Vec3 = tuple[float, float, float]
#: A number, or an expression (of parameters for sizes; of the result for motion).
Scalar = float | str
Expression = Annotated[str, Field(min_length=1, max_length=2000)]
Color = Annotated[str, Field(pattern=r"^#[0-9a-fA-F]{6}$", description="'#rrggbb'")]


class _Strict(BaseModel):
    model_config = ConfigDict(extra="forbid")


def _nonzero(v: Vec3) -> Vec3:
    if not all(math.isfinite(c) for c in v) or math.sqrt(sum(c * c for c in v)) < 1e-12:
        raise ValueError("must be a non-zero vector of finite numbers")
    return v


class Box(_Strict):
    """A box of ``size`` (x, y, z) centred at ``center`` of its link's frame."""

    kind: Literal["box"] = "box"
    center: Vec3 = (0.0, 0.0, 0.0)
    size: Vec3
    color: Color = "#e0bfa0"
    opacity: float | None = Field(default=None, ge=0, le=1)


class Cylinder(_Strict):
    """A cylinder (a phalanx, a pin) from ``start`` to ``end`` in its link's frame."""

    kind: Literal["cylinder"] = "cylinder"
    start: Vec3
    end: Vec3
    radius: float = Field(gt=0)
    color: Color = "#e0bfa0"
    opacity: float | None = Field(default=None, ge=0, le=1)

    @model_validator(mode="after")
    def _length(self) -> Cylinder:
        if math.dist(self.start, self.end) < 1e-12:
            raise ValueError("start and end must differ")
        return self


class Sphere(_Strict):
    """A sphere (a knuckle, a fingertip) centred at ``center`` of its link's frame."""

    kind: Literal["sphere"] = "sphere"
    center: Vec3 = (0.0, 0.0, 0.0)
    radius: float = Field(gt=0)
    color: Color = "#e0bfa0"
    opacity: float | None = Field(default=None, ge=0, le=1)


Shape = Annotated[Box | Cylinder | Sphere, Field(discriminator="kind")]


class Joint(_Strict):
    """A revolute joint: the link turns by ``angle`` (rad) about ``axis`` through ``origin``.

    ``origin`` and ``axis`` are in the parent's frame; the link's own frame has its origin at the
    joint, and its shapes are drawn as at angle 0."""

    origin: Vec3 = (0.0, 0.0, 0.0)
    axis: Vec3 = Field(description="Direction of the joint axis (right-hand rule for positive angles).")
    angle: Expression = Field(description="Joint angle in rad, e.g. 'thetaA' or 'pi - thetaA'.")
    label: str | None = Field(default=None, description="Name of the joint shown by its axis, e.g. 'I3'.")

    @field_validator("axis")
    @classmethod
    def _axis_nonzero(cls, v: Vec3) -> Vec3:
        return _nonzero(v)


class Rotation(_Strict):
    """A rotation matrix by its columns (the body axes in the parent's frame), as expressions."""

    u1: tuple[Expression, Expression, Expression]
    u2: tuple[Expression, Expression, Expression]
    u3: tuple[Expression, Expression, Expression] | None = Field(default=None, description="Default: u1 x u2.")


class Pose(_Strict):
    """A free body: its position and orientation in the parent's frame, as expressions."""

    position: tuple[Expression, Expression, Expression]
    rotation: Rotation | None = Field(default=None, description="Default: the parent's orientation.")


class Link(_Strict):
    """A rigid link of the mechanism, drawn by its shapes."""

    id: Identifier
    label: str | None = None
    parent: Identifier | None = Field(default=None, description="Link this one hangs from; null: the ground.")
    joint: Joint | None = None
    pose: Pose | None = None
    offset: Vec3 = Field(default=(0.0, 0.0, 0.0), description="Origin of a fixed link in its parent's frame.")
    shapes: list[Shape] = Field(default_factory=list)

    @model_validator(mode="after")
    def _one_way_to_move(self) -> Link:
        if self.joint is not None and self.pose is not None:
            raise ValueError(f"link {self.id}: give a joint or a pose, not both")
        return self


class Pulley(_Strict):
    """A pulley fixed to a link (it turns with it), centred on ``center`` with its ``axis``."""

    id: Identifier
    label: str | None = None
    link: Identifier | None = Field(default=None, description="Link it is fixed to; null: the ground.")
    center: Vec3 = (0.0, 0.0, 0.0)
    axis: Vec3 = Field(description="Axis of the pulley in its link's frame (usually the joint axis).")
    radius: Scalar = Field(description="Radius in m, a number or a parameter expression such as 'r1A'.")
    width: float = Field(default=0.003, gt=0)
    color: Color = "#8a95a5"

    @field_validator("axis")
    @classmethod
    def _axis_nonzero(cls, v: Vec3) -> Vec3:
        return _nonzero(v)


class StringEnd(_Strict):
    """Where a string is fastened on a pulley, and which way it is wound there.

    ``attach`` is the angle (rad) of the fastening point on the rim, measured in the pulley's
    plane about its axis from the pulley's reference direction (the part of the link's x axis,
    else z axis, normal to the pulley axis). From the point where the string leaves the rim
    towards the tube, it is wound about the axis in the sense ``wind`` (+1 right-handed, -1
    left-handed) up to the fastening point."""

    pulley: Identifier
    attach: float = 0.0
    wind: Literal[1, -1] = 1


class StringTube(_Strict):
    """A string in its tube, from the ``start`` pulley along ``route`` to the ``end`` pulley."""

    id: Identifier
    label: str | None = None
    tension: Expression = Field(description="Tension in N, e.g. 'F1'; at or below slack_below the string is slack.")
    start: StringEnd
    end: StringEnd
    route: list[Vec3] = Field(
        min_length=2,
        description="The tube's centre line in the ground frame, from the end nearer the start pulley "
        "to the end nearer the end pulley; the string runs straight from each tube end "
        "to its pulley.",
    )
    tube_radius: float = Field(default=0.0015, gt=0)
    tube_color: Color = "#5a6270"
    slack_below: float = Field(default=1e-6, ge=0, description="Tension (N) at or below which the string is slack.")


class JointStop(_Strict):
    """A joint's limits in the 3D view: a red ring at the joint while it is at or beyond one.

    The ring lies at ``center`` of ``link``'s frame (the joint's parent, whose frame does not
    turn with the joint), about ``axis``. ``angle`` is the joint coordinate the limits bound
    (``thetaP``, a CompliantJoint's ``j1__angle`` or an observer of it), ``min`` and ``max`` the
    limits in rad, numbers or parameter expressions (``thetaP_min``); one may be left out. With
    ``zero``, the direction in ``link``'s frame in which the moving link points at angle 0 (and
    turning about ``axis`` by the angle), the allowed range is drawn as a faint arc."""

    id: Identifier
    label: str | None = None
    link: Identifier | None = Field(default=None, description="Link whose frame holds the joint; null: the ground.")
    center: Vec3 = (0.0, 0.0, 0.0)
    axis: Vec3 = Field(description="The joint axis in the link's frame: the ring's normal, the range's sense.")
    angle: Expression = Field(description="The joint coordinate the limits bound, e.g. 'thetaP'.")
    min: Scalar | None = Field(default=None, description="Lower limit (rad), a number or a parameter expression.")
    max: Scalar | None = Field(default=None, description="Upper limit (rad), a number or a parameter expression.")
    zero: Vec3 | None = Field(
        default=None,
        description="Direction of the moving link at angle 0 in the link's frame; given, the range is drawn.",
    )
    radius: float = Field(default=0.012, gt=0, description="Radius of the ring (m).")
    range_radius: float | None = Field(
        default=None, gt=0, description="Radius of the range arc (m), beyond the link's width; default 3 radius."
    )

    @field_validator("axis")
    @classmethod
    def _axis_nonzero(cls, v: Vec3) -> Vec3:
        return _nonzero(v)

    @field_validator("zero")
    @classmethod
    def _zero_nonzero(cls, v: Vec3 | None) -> Vec3 | None:
        return None if v is None else _nonzero(v)

    @model_validator(mode="after")
    def _a_limit(self) -> JointStop:
        if self.min is None and self.max is None:
            raise ValueError(f"stop {self.id}: give min, max or both")
        return self


class Camera(_Strict):
    """Where the 3D view looks from at first."""

    position: Vec3
    look_at: Vec3 = (0.0, 0.0, 0.0)
    up: Vec3 = (0.0, 0.0, 1.0)


class Scene(_Strict):
    """What the 3D view of a model shows: links, pulleys and string-tubes, and what moves them."""

    links: list[Link] = Field(default_factory=list)
    pulleys: list[Pulley] = Field(default_factory=list)
    strings: list[StringTube] = Field(default_factory=list)
    stops: list[JointStop] = Field(default_factory=list, description="Joint limits shown at their joints.")
    tension_max: Scalar | None = Field(
        default=None, description="Tension (N) drawn fully red; default: the largest tension of the result."
    )
    camera: Camera | None = None
    readouts: list[Expression] | None = Field(
        default=None,
        description="Series shown as numbers beside the view, e.g. ['q1', 'q2']; default: every series the scene reads.",
    )

    @model_validator(mode="after")
    def _references(self) -> Scene:
        problems = []
        ids: dict[str, str] = {}
        for kind, items in (
            ("link", self.links),
            ("pulley", self.pulleys),
            ("string", self.strings),
            ("stop", self.stops),
        ):
            for item in items:
                if item.id in ids:
                    problems.append(f"{kind} {item.id}: the id is already used by a {ids[item.id]}")
                ids[item.id] = kind
        links = {link.id: link for link in self.links}
        for link in self.links:
            if link.parent is not None and link.parent not in links:
                problems.append(f"link {link.id}: parent {link.parent!r} is not a link of the scene")
        for link in self.links:  # cycles: follow parents at most len(links) steps
            seen, cur = set(), link
            while cur is not None and cur.parent in links:
                if cur.id in seen:
                    problems.append(f"link {link.id}: its parents form a cycle")
                    break
                seen.add(cur.id)
                cur = links[cur.parent]
        for stop in self.stops:
            if stop.link is not None and stop.link not in links:
                problems.append(f"stop {stop.id}: link {stop.link!r} is not a link of the scene")
        pulleys = {p.id for p in self.pulleys}
        for p in self.pulleys:
            if p.link is not None and p.link not in links:
                problems.append(f"pulley {p.id}: link {p.link!r} is not a link of the scene")
        for s in self.strings:
            for end in ("start", "end"):
                pid = getattr(s, end).pulley
                if pid not in pulleys:
                    problems.append(f"string {s.id}: {end} pulley {pid!r} is not a pulley of the scene")
        if problems:
            raise ValueError("; ".join(dict.fromkeys(problems)))
        return self

    def link_order(self) -> list[Link]:
        """Links with every parent before its children."""
        by_id = {link.id: link for link in self.links}
        out: list[Link] = []
        done: set[str] = set()

        def visit(link: Link) -> None:
            if link.id in done:
                return
            if link.parent is not None:
                visit(by_id[link.parent])
            done.add(link.id)
            out.append(link)

        for link in self.links:
            visit(link)
        return out


__all__ = [
    "Box",
    "Camera",
    "Cylinder",
    "Joint",
    "Link",
    "Pose",
    "Pulley",
    "Rotation",
    "Scene",
    "Shape",
    "Sphere",
    "JointStop",
    "StringEnd",
    "StringTube",
]
