"""Rigid-body modules of vector bond graphs (paper Section IV.B, Figs. 5-7).

Each module type is a function from an instance element to a Submodel: a bond graph in its own
right, written with vector bonds (dimension 3) and expanded by ``model.flatten``.

RigidBody (Fig. 5), body frame at the centre of mass C, principal axes:

- translation: a 1-junction of v_C carrying I: [m] (momentum m v_C);
- rotation: a 1-junction of w (frame 0) carrying the inertia field h = [0I_C] w, with
  [0I_C] = R [I_C] R^T, so w = R [I_C]^-1 R^T h (eq. 21);
- orientation R = [u1 u2 u3], integrated column by column, du_i/dt = [w x] u_i (eqs. 22, 23);
- each point P where a force acts: a 0-junction that adds v_C and, through an MTF of modulus
  -[r_CP x] (r_CP = R r_P, which turns with the body), w x r_CP, giving the 1-junction of v_P,
  which is the port: every bond there has the flow v_P, whichever way it is drawn, and the
  forces on it add. Ports: one per point (dimension 3), ``omega`` (w) and ``com`` (v_C).

CompliantJoint (Figs. 6, 7): between two coincident points a and b, a stiffness [K] and a damping
[R] on the 1-junction of the relative velocity v_a - v_b (soft tissue and fluid in a real
finger, and no derivative causality), and a torque source about the joint axis, frame 0's z,
acting on body b and, reacted, on body a through the projections [0 0 1] of their angular
velocities. The joint angle is the integral of the relative angular velocity about the axis.

End stops (issue #15): a joint may carry a range ``[angle_min, angle_max]`` (either side may be left
out: no stop there). A limit adds a second torque source on the relative angular velocity's
1-junction, beside the joint torque: zero inside the range, beyond it a stiff contact of stiffness
``stop_stiffness`` and damping ``stop_damping`` pushing the angle back, written as a ``where`` law
of the joint angle and its rate. Every relation of a law is an event of the integrator
(``bondstudio.pipeline.switching``), so the instant a stop is hit is located exactly and listed
in the result's events under the joint's stop element (``j1__stop``): one relation per side, so
a hit and a release are one event each. (As a Kelvin-Voigt contact, the damping also acts while
the angle leaves the stop: a pull of at most ``stop_damping`` times the rate, 10 mN m at 1 rad/s
by default; clipping it at zero would add a relation, and an event, that flips inside the range.)
A joint without limits has no stop element: its equations are those it had before stops existed.

With ``stop_model: "impulse"`` the stops are instead an end stop element (``Stop``, see
``bondstudio.solving.impacts``) on the same 1-junction, its displacement the joint angle: reaching
a limit is an impact that reverses the joint's rate times ``restitution`` (the momenta of both
bodies change as the junctions pass the impulse on), and a rebound too small to resolve rests on
the limit until the torque pulls it away. "contact" (the default) is what most users draw and
shows the contact torque in time; "impulse" conserves what it should and needs no stiffness.

The types' ports, parameters (units, defaults, meanings) and default points are data
(``RIGID_BODY``, ``COMPLIANT_JOINT`` in ``MODULE_TYPES``): the builders check an instance against
them and ``GET /api/elements`` serves them, so the palette and the inspector read the same table.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

from bondstudio.core import expressions as ex
from bondstudio.core.diagnostics import Diagnostic, ModelError
from bondstudio.elements.types import STOP_RESTITUTION, ElementType, ParameterSpec, PointsSpec, PortSpec
from bondstudio.model.document import Submodel

AXES = ("x", "y", "z")

_MODULE_CAUSALITY = (
    "Decided inside: the elements of its inner bond graph take causality as in any graph "
    "(all integral when every body is held by compliant joints)."
)

RIGID_BODY = ElementType(
    "RigidBody",
    "Rigid body",
    "module",
    "module",
    _MODULE_CAUSALITY,
    "A rigid body in space (paper Fig. 5) as a vector bond graph: translational inertia [m] on the velocity "
    "of its centre of mass, the inertia tensor on its angular velocity, its orientation integrated; each "
    "point where a force acts is a port. All ports are vector bonds of dimension 3.",
    ports=("omega", "com"),
    parameters=(
        ParameterSpec("mass", "Mass of the body.", "kg", 1.0, required=True),
        ParameterSpec(
            "inertia",
            "Principal moments of inertia about the body axes x, y, z, at the centre of mass.",
            "kg m^2",
            [0.001, 0.001, 0.001],
            dimension=3,
            required=True,
        ),
        ParameterSpec(
            "position", "Initial position of the centre of mass (frame 0).", "m", [0.0, 0.0, 0.0], dimension=3
        ),
        ParameterSpec("angle", "Initial rotation of the body about the z axis.", "rad", 0.0),
        ParameterSpec(
            "velocity", "Initial velocity of the centre of mass (frame 0).", "m/s", [0.0, 0.0, 0.0], dimension=3
        ),
        ParameterSpec("angular_velocity", "Initial angular velocity (frame 0).", "rad/s", [0.0, 0.0, 0.0], dimension=3),
        ParameterSpec(
            "gravity",
            "Acceleration of gravity, e.g. [0, -9.81, 0]; leave it out for none "
            "(the weight m g acts at the centre of mass).",
            "m/s^2",
            dimension=3,
        ),
    ),
    min_bonds=0,
    max_bonds=None,
    module_ports=(
        PortSpec("omega", 3, "Angular velocity w of the body (frame 0); the torques on it add here."),
        PortSpec("com", 3, "Velocity of the centre of mass v_C; a force applied at the centre of mass."),
    ),
    points=PointsSpec(
        3,
        "m",
        "Points of the body (body frame, from the centre of mass) where forces act: each is a port of "
        "dimension 3 named as the point, with the point's velocity v_P = v_C + w x r and the forces on it.",
        {"P1": [-0.05, 0.0, 0.0], "P2": [0.05, 0.0, 0.0]},
    ),
)

#: Default stiffness of a joint's end stops, N m/rad. A finger's joint torques are of the order of
#: 1-100 mN m in the library's models and up to about 1 N m at full grip: at 10 N m/rad a stop gives
#: way 0.1-10 mrad (well under a degree) to the first and 0.1 rad to the second, like the stiffening
#: capsule and ligaments at the end of a finger joint's range; the contact's frequency sqrt(k/J), with
#: J about 3e-5 kg m^2 for a whole finger about its MCP joint, is about 580 rad/s, below the
#: compliant joints' own 1400 rad/s, so a stop does not make a finger model stiffer to integrate.
STOP_STIFFNESS = 10.0
#: Default damping of the end stops, N m s/rad: a damping ratio d / (2 sqrt(k J)) of 0.3 for a whole
#: finger (J = 3e-5 kg m^2) to 0.7 for a distal link alone (J = 5e-6 kg m^2) at the default
#: stiffness, so a link that hits its stop comes to rest in a bounce or two.
STOP_DAMPING = 0.01

COMPLIANT_JOINT = ElementType(
    "CompliantJoint",
    "Compliant joint",
    "module",
    "module",
    _MODULE_CAUSALITY,
    "A revolute joint about frame 0's z axis between two coincident points a and b of two bodies (paper "
    "Figs. 6, 7): a stiffness and a damping on their relative velocity instead of a rigid constraint, and a "
    "torque about the axis on body b, reacted on body a. All ports are vector bonds of dimension 3.",
    ports=("a", "b", "wa", "wb"),
    parameters=(
        ParameterSpec(
            "stiffness",
            "Stiffness between the coincident points (one value for x, y, z, or a vector).",
            "N/m",
            1e4,
            dimension=3,
        ),
        ParameterSpec(
            "damping",
            "Damping between the coincident points (one value for x, y, z, or a vector).",
            "N s/m",
            0.0,
            dimension=3,
        ),
        ParameterSpec("rotational_damping", "Viscous damping about the joint axis.", "N m s/rad", 0.0),
        ParameterSpec(
            "torque",
            "Torque about the joint axis on body b (reacted on a): an expression of t and of "
            "any model variable, e.g. 0.002*sin(pi*t).",
            "N m",
            0.0,
            kind="law",
        ),
        ParameterSpec("angle", "Initial joint angle.", "rad", 0.0),
        ParameterSpec(
            "angle_min",
            "Lower end stop of the joint angle (a number or a parameter expression, e.g. -pi/4); "
            "leave it out for no stop on that side.",
            "rad",
        ),
        ParameterSpec(
            "angle_max",
            "Upper end stop of the joint angle (a number or a parameter expression, e.g. pi/2); "
            "leave it out for no stop on that side.",
            "rad",
        ),
        ParameterSpec(
            "stop_stiffness",
            "Stiffness of the end stops (torque per radian beyond a limit); used only with a limit.",
            "N m/rad",
            STOP_STIFFNESS,
        ),
        ParameterSpec(
            "stop_damping",
            "Damping of the end stops while the angle is beyond a limit; used only with a limit.",
            "N m s/rad",
            STOP_DAMPING,
        ),
        ParameterSpec(
            "stop_model",
            'How a limit stops the joint: "contact" (a stiff, damped contact torque beyond it, with '
            'stop_stiffness and stop_damping) or "impulse" (an impact reversing the joint\'s rate '
            "times restitution, then a rest on the limit).",
            "-",
            "contact",
        ),
        ParameterSpec(
            "restitution",
            "Coefficient of restitution of the end stops, from 0 (no rebound) to 1 (no loss); used only "
            'with stop_model "impulse".',
            "-",
            STOP_RESTITUTION,
        ),
    ),
    min_bonds=0,
    max_bonds=None,
    module_ports=(
        PortSpec("a", 3, "The point on body a: its velocity, and the joint force on it."),
        PortSpec("b", 3, "The point on body b, coincident with a: the joint force passes on to it."),
        PortSpec("wa", 3, "Angular velocity of body a: the reaction of the joint torque acts on it."),
        PortSpec("wb", 3, "Angular velocity of body b: the joint torque acts on it."),
    ),
)


@dataclass(frozen=True)
class ModuleType:
    """A module type of the library: its description and the function building an instance's
    submodel."""

    spec: ElementType
    build: Callable[[dict[str, Any]], Submodel]


def _check_parameters(el: dict[str, Any], spec: ElementType) -> dict[str, Any]:
    """The instance's parameters, refused when one is unknown or a required one is missing."""
    eid = el["id"]
    p = el.get("parameters", {})
    names = [s.name for s in spec.parameters]
    unknown = sorted(set(p) - set(names))
    if unknown:
        raise ModelError(
            [
                Diagnostic(
                    "unknown-parameter",
                    f"element {eid}: {spec.type} has no parameter {unknown[0]!r} (it has: {', '.join(names)})",
                    elements=(eid,),
                    field=f"parameters.{unknown[0]}",
                    hint=f"remove {unknown[0]}, or use one of {', '.join(names)}",
                )
            ]
        )
    missing = [s.name for s in spec.parameters if s.required and s.name not in p]
    if missing:
        raise ModelError(
            [
                Diagnostic(
                    "missing-parameter",
                    f"element {eid}: a {spec.type} needs {' and '.join(missing)}",
                    elements=(eid,),
                    field="parameters",
                    hint=f"give {', '.join(missing)} (units: "
                    + ", ".join(spec.known_parameter(m).unit for m in missing)
                    + ")",
                )
            ]
        )
    return p


def _scalar(params: dict[str, Any], spec: ElementType, name: str, element: str) -> Any:
    """One value of the instance (the table's default when it is not given)."""
    value = params.get(name, spec.known_parameter(name).default)
    if isinstance(value, list):
        raise ModelError(
            [
                Diagnostic(
                    "bad-dimension",
                    f"element {element}: {name} must be one value, not a vector",
                    elements=(element,),
                    field=f"parameters.{name}",
                )
            ]
        )
    return value


def _vector(params: dict[str, Any], name: str, element: str, default: Any = 0.0) -> list[Any]:
    value = params.get(name, default)
    if not isinstance(value, list):
        value = [value] * 3
    if len(value) != 3 or any(isinstance(v, list) for v in value):
        raise ModelError(
            [
                Diagnostic(
                    "bad-dimension",
                    f"element {element}: {name} must be a vector of 3 values",
                    elements=(element,),
                    field=f"parameters.{name}",
                )
            ]
        )
    return value


def _par(value: Any, unit: str, description: str) -> dict[str, Any]:
    return {"value": value, "unit": unit, "description": description}


def _default(spec: ElementType, name: str) -> Any:
    return spec.known_parameter(name).default


def rigid_body(el: dict[str, Any]) -> Submodel:
    """The submodel of a RigidBody element (see the module docstring)."""
    eid = el["id"]
    spec = RIGID_BODY
    p = _check_parameters(el, spec)
    inertia = _vector(p, "inertia", eid)

    def vec(name: str) -> list[Any]:
        return _vector(p, name, eid, _default(spec, name))

    parameters = {
        "m": _par(p["mass"], "kg", "mass"),
        **{
            f"I{a}": _par(v, "kg m^2", f"principal moment of inertia about body axis {a}")
            for a, v in zip(AXES, inertia)
        },
        **{
            f"{a}0": _par(v, "m", f"initial position of the centre of mass, {a}") for a, v in zip(AXES, vec("position"))
        },
        "angle0": _par(_scalar(p, spec, "angle", eid), "rad", "initial rotation about z"),
        **{f"v{a}0": _par(v, "m/s", f"initial velocity, {a}") for a, v in zip(AXES, vec("velocity"))},
        **{f"w{a}0": _par(v, "rad/s", f"initial angular velocity, {a}") for a, v in zip(AXES, vec("angular_velocity"))},
    }
    # R0 = Rz(angle0)
    c, s = "cos(angle0)", "sin(angle0)"
    r0 = [[c, f"-{s}", "0"], [s, c, "0"], ["0", "0", "1"]]
    R = [[f"R{i + 1}{j + 1}" for j in range(3)] for i in range(3)]
    w = [f"w_{a}.f" for a in AXES]
    W = [["0", f"-{w[2]}", w[1]], [w[2], "0", f"-{w[0]}"], [f"-{w[1]}", w[0], "0"]]

    elements: list[dict[str, Any]] = [
        {"id": "vC", "type": "1", "label": "v_C", "description": "velocity of the centre of mass (frame 0)"},
        {
            "id": "M",
            "type": "I",
            "parameters": {"inertance": "m"},
            "initial": [f"m*v{a}0" for a in AXES],
            "description": "translational inertia [m]",
        },
        {"id": "w", "type": "1", "label": "omega", "description": "angular velocity (frame 0)"},
    ]
    bonds: list[dict[str, Any]] = [
        {"id": "bM", "from": "vC", "to": "M", "dimension": 3},
    ]
    # rotational inertia field: w_i = sum_k A_ik h_k, A = R diag(1/I) R^T
    for i, a in enumerate(AXES):
        terms = [f"{R[i][j]}*{R[k][j]}*J{AXES[k]}.p/I{AXES[j]}" for k in range(3) for j in range(3)]
        h0 = " + ".join(
            f"({r0[i][j]})*I{AXES[j]}*({r0[k][j]})*w{AXES[k]}0"
            for k in range(3)
            for j in range(3)
            if r0[i][j] != "0" and r0[k][j] != "0"
        )
        elements.append(
            {
                "id": f"J{a}",
                "type": "I",
                "parameters": {"flow_law": " + ".join(terms)},
                "initial": h0,
                "description": f"angular momentum about frame-0 axis {a}; w = R [I_C]^-1 R^T h (eq. 21)",
            }
        )
        bonds.append({"id": f"bJ{a}", "from": f"w_{a}", "to": f"J{a}"})
    observers = []
    for i in range(3):
        for j in range(3):
            integrand = " + ".join(f"{W[i][k]}*{R[k][j]}" for k in range(3) if W[i][k] != "0")
            observers.append(
                {
                    "name": R[i][j],
                    "integrand": integrand,
                    "initial": r0[i][j],
                    "description": f"orientation matrix entry ({i + 1},{j + 1}): dR/dt = [w x] R (eq. 22)",
                }
            )
    for a in AXES:
        observers.append(
            {
                "name": a,
                "integrand": f"vC_{a}.f",
                "initial": f"{a}0",
                "unit": "m",
                "description": f"position of the centre of mass, {a}",
            }
        )
    ports: dict[str, Any] = {}  # the points' ports first, then omega and com (the order the editor shows)
    parameters_points = {}
    for name, r in (el.get("points") or {}).items():
        if len(r) != 3:
            raise ModelError(
                [
                    Diagnostic(
                        "bad-dimension",
                        f"element {eid}: point {name} needs 3 coordinates",
                        elements=(eid,),
                        field=f"points.{name}",
                    )
                ]
            )
        for a, v in zip(AXES, r):
            parameters_points[f"{name}_{a}"] = _par(v, "m", f"point {name} in the body frame, {a}")
        r0n = [" + ".join(f"{R[i][j]}*{name}_{AXES[j]}" for j in range(3)) for i in range(3)]
        rx, ry, rz = (f"({t})" for t in r0n)
        modulus = [[0, rz, f"-{ry}"], [f"-{rz}", 0, rx], [ry, f"-{rx}", 0]]
        elements += [
            {
                "id": f"S_{name}",
                "type": "0",
                "label": f"F_{name}",
                "description": f"v_{name} = v_C + w x r: force at point {name}",
            },
            {
                "id": f"rot_{name}",
                "type": "MTF",
                "parameters": {"modulus": modulus},
                "description": f"-[r x] of point {name}: w x r from w, torque r x F back",
            },
            {
                "id": f"P_{name}",
                "type": "1",
                "label": f"v_{name}",
                "description": f"velocity of point {name}: the port",
            },
        ]
        bonds += [
            {"id": f"bv_{name}", "from": "vC", "to": f"S_{name}", "dimension": 3},
            {"id": f"bw_{name}", "from": "w", "to": f"rot_{name}", "to_port": "p1", "dimension": 3},
            {"id": f"br_{name}", "from": f"rot_{name}", "from_port": "p2", "to": f"S_{name}", "dimension": 3},
            {"id": f"bp_{name}", "from": f"S_{name}", "to": f"P_{name}", "dimension": 3},
        ]
        ports[name] = {"element": f"P_{name}", "dimension": 3}
    for name in ("omega", "com"):
        if name in ports:
            raise ModelError(
                [
                    Diagnostic(
                        "bad-port",
                        f"element {eid}: a point cannot be named {name!r}, the name of a port of every RigidBody",
                        elements=(eid,),
                        field=f"points.{name}",
                    )
                ]
            )
    ports.update({"omega": {"element": "w", "dimension": 3}, "com": {"element": "vC", "dimension": 3}})
    parameters.update(parameters_points)
    if "gravity" in p:
        g = _vector(p, "gravity", eid)
        for a, v in zip(AXES, g):
            parameters[f"g{a}"] = _par(v, "m/s^2", f"gravity, {a}")
        elements.append({"id": "weight", "type": "Se", "parameters": {"effort": [f"m*g{a}" for a in AXES]}})
        bonds.append({"id": "bg", "from": "weight", "to": "vC", "dimension": 3})
    v2 = " + ".join(f"vC_{a}.f**2" for a in AXES)
    outputs = {
        "KE": {
            "expression": f"0.5*m*({v2}) + 0.5*(" + " + ".join(f"w_{a}.f*J{a}.p" for a in AXES) + ")",
            "unit": "J",
            "description": "kinetic energy",
        },
        "angle": {"expression": "atan2(R21, R11)", "unit": "rad", "description": "rotation about z (planar motion)"},
        "R_error": {
            "expression": "sqrt("
            + " + ".join(
                f"({' + '.join(f'{R[k][i]}*{R[k][j]}' for k in range(3))} - {1 if i == j else 0})**2"
                for i in range(3)
                for j in range(3)
            )
            + ")",
            "unit": "-",
            "description": "|R^T R - I|: drift from orthonormality",
        },
        **{f"p{a}": {"expression": f"M_{a}.p", "unit": "kg m/s", "description": f"linear momentum, {a}"} for a in AXES},
        **{
            f"L{a}": {
                "expression": f"{['y', 'z', 'x'][i]}*M_{['z', 'x', 'y'][i]}.p - {['z', 'x', 'y'][i]}*M_{['y', 'z', 'x'][i]}.p + J{a}.p",
                "unit": "kg m^2/s",
                "description": f"angular momentum about the origin, {a}",
            }
            for i, a in enumerate(AXES)
        },
    }
    return Submodel.model_validate(
        {
            "description": f"rigid body {eid}",
            "parameters": parameters,
            "elements": elements,
            "bonds": bonds,
            "observers": observers,
            "outputs": outputs,
            "ports": ports,
        }
    )


def compliant_joint(el: dict[str, Any]) -> Submodel:
    """The submodel of a CompliantJoint element (see the module docstring)."""
    eid = el["id"]
    spec = COMPLIANT_JOINT
    p = _check_parameters(el, spec)
    k = _vector(p, "stiffness", eid, _default(spec, "stiffness"))
    d = _vector(p, "damping", eid, _default(spec, "damping"))
    parameters = {
        **{f"K{a}": _par(v, "N/m", f"joint stiffness between the coincident points, {a}") for a, v in zip(AXES, k)},
        **{f"D{a}": _par(v, "N s/m", f"joint damping between the coincident points, {a}") for a, v in zip(AXES, d)},
        "angle0": _par(_scalar(p, spec, "angle", eid), "rad", "initial joint angle"),
        "b": _par(_scalar(p, spec, "rotational_damping", eid), "N m s/rad", "viscous damping about the joint axis"),
    }
    stop = _end_stops(p, spec, eid, parameters)
    return Submodel.model_validate(
        {
            "description": f"compliant revolute joint {eid}",
            "parameters": parameters,
            "elements": [
                {"id": "X", "type": "0", "label": "F", "description": "force between the coincident points"},
                {"id": "S", "type": "1", "label": "v_rel", "description": "relative velocity v_a - v_b"},
                {"id": "K", "type": "C", "parameters": {"stiffness": ["Kx", "Ky", "Kz"]}, "initial": [0, 0, 0]},
                {"id": "D", "type": "R", "parameters": {"resistance": ["Dx", "Dy", "Dz"]}},
                {
                    "id": "projA",
                    "type": "MTF",
                    "parameters": {"modulus": [[0, 0, 1]]},
                    "description": "[0 0 1]: w_a about the axis",
                },
                {
                    "id": "projB",
                    "type": "MTF",
                    "parameters": {"modulus": [[0, 0, 1]]},
                    "description": "[0 0 1]: w_b about the axis",
                },
                {"id": "T", "type": "0", "label": "tau", "description": "joint torque (on b, reacted on a)"},
                {"id": "U", "type": "1", "label": "w_rel", "description": "relative angular velocity about the axis"},
                {"id": "tau", "type": "Se", "parameters": {"effort": _scalar(p, spec, "torque", eid)}},
                {"id": "Rrot", "type": "R", "parameters": {"resistance": "b"}},
                *stop["elements"],
            ],
            "bonds": [
                {"id": "bS", "from": "X", "to": "S", "dimension": 3},
                {"id": "bK", "from": "S", "to": "K", "dimension": 3},
                {"id": "bD", "from": "S", "to": "D", "dimension": 3},
                {"id": "bT", "from": "tau", "to": "U"},
                {"id": "bR", "from": "U", "to": "Rrot"},
                {"id": "bU", "from": "U", "to": "T"},
                {"id": "bA", "from": "projA", "from_port": "p2", "to": "T"},
                {"id": "bB", "from": "T", "to": "projB", "to_port": "p2"},
                *stop["bonds"],
            ],
            "observers": [
                {
                    "name": "angle",
                    "integrand": "bB.f - bA.f",
                    "initial": "angle0",
                    "unit": "rad",
                    "description": "joint angle: integral of the relative angular velocity about z",
                }
            ],
            "outputs": {
                "torque": {"expression": "T.e", "unit": "N m", "description": "joint torque"},
                **{f"F{a}": {"expression": f"X_{a}.e", "unit": "N", "description": f"joint force, {a}"} for a in AXES},
                **stop["outputs"],
            },
            "ports": {
                "a": {"element": "X", "dimension": 3},
                "b": {"element": "X", "dimension": 3},
                "wa": {"element": "projA", "port": "p1", "dimension": 3},
                "wb": {"element": "projB", "port": "p1", "dimension": 3},
            },
        }
    )


#: The joint angle's rate, the integrand of its ``angle`` observer (w_b - w_a about the axis).
_ANGLE_RATE = "(bB.f - bA.f)"


def _limit(p: dict[str, Any], spec: ElementType, name: str, element: str) -> tuple[Any, float | None]:
    """A limit as given (None when left out) and its value when it is a constant (else None).

    A limit is one value, a number or an expression; text that is not an expression is refused
    here, naming the field, rather than later as a parameter of the inner graph."""
    value = _scalar(p, spec, name, element)
    if value is None:
        return None, None
    if isinstance(value, bool) or not isinstance(value, int | float | str):
        raise ModelError(
            [
                Diagnostic(
                    "bad-parameter",
                    f"element {element}: {name} must be a number or an expression, not {type(value).__name__}",
                    elements=(element,),
                    field=f"parameters.{name}",
                )
            ]
        )
    try:
        node = ex.parse(value)
    except ex.ExpressionError as exc:
        raise ModelError(
            [
                Diagnostic(
                    "bad-expression",
                    f"element {element}: {name}: {exc}",
                    elements=(element,),
                    field=f"parameters.{name}",
                    hint=f"give {name} in rad as a number or an expression of parameters, e.g. pi/2, "
                    "or leave it out for no stop on that side",
                )
            ]
        ) from None
    return value, node.value if isinstance(node, ex.Num) else None


def _end_stops(p: dict[str, Any], spec: ElementType, element: str, parameters: dict[str, Any]) -> dict[str, Any]:
    """The inner elements, bonds and outputs of a joint's end stops (none without a limit), and
    their parameters added to ``parameters``.

    The stop torque acts on the 1-junction U of the relative angular velocity, as the joint
    torque does: beyond ``angle_max`` it is k (angle_max - angle) - d rate, beyond ``angle_min``
    k (angle_min - angle) - d rate, and 0 in between."""
    lo, lo_value = _limit(p, spec, "angle_min", element)
    hi, hi_value = _limit(p, spec, "angle_max", element)
    if lo is None and hi is None:
        return {"elements": [], "bonds": [], "outputs": {}}
    if lo_value is not None and hi_value is not None and lo_value >= hi_value:
        raise ModelError(
            [
                Diagnostic(
                    "bad-parameter",
                    f"element {element}: angle_min ({lo_value:g} rad) must be below angle_max ({hi_value:g} rad)",
                    elements=(element,),
                    field="parameters.angle_min",
                    hint="swap them, or leave one out for a stop on one side only",
                )
            ]
        )
    if _stop_model(p, spec, element) == "impulse":
        return _impulse_stops(p, spec, element, parameters, lo, hi)
    parameters["k_stop"] = _par(_scalar(p, spec, "stop_stiffness", element), "N m/rad", "stiffness of the end stops")
    parameters["d_stop"] = _par(_scalar(p, spec, "stop_damping", element), "N m s/rad", "damping of the end stops")
    law = "0"
    if lo is not None:
        parameters["angle_lo"] = _par(lo, "rad", "lower end stop of the joint angle")
        law = f"where(angle < angle_lo, k_stop*(angle_lo - angle) - d_stop*{_ANGLE_RATE}, {law})"
    if hi is not None:
        parameters["angle_hi"] = _par(hi, "rad", "upper end stop of the joint angle")
        law = f"where(angle > angle_hi, k_stop*(angle_hi - angle) - d_stop*{_ANGLE_RATE}, {law})"
    return {
        "elements": [
            {
                "id": "stop",
                "type": "Se",
                "parameters": {"effort": law},
                "description": "end stops: a stiff, damped contact torque beyond a limit of the joint angle",
            }
        ],
        "bonds": [{"id": "bStop", "from": "stop", "to": "U"}],
        "outputs": {
            "stop_torque": {
                "expression": "bStop.e",
                "unit": "N m",
                "description": "torque of the end stops (0 inside the range)",
            }
        },
    }


STOP_MODELS = ("contact", "impulse")


def _stop_model(p: dict[str, Any], spec: ElementType, element: str) -> str:
    model = _scalar(p, spec, "stop_model", element)
    if model not in STOP_MODELS:
        raise ModelError(
            [
                Diagnostic(
                    "bad-parameter",
                    f"element {element}: stop_model must be one of {', '.join(STOP_MODELS)}, not {model!r}",
                    elements=(element,),
                    field="parameters.stop_model",
                    hint='"contact": a stiff, damped contact torque; "impulse": an impact with restitution',
                )
            ]
        )
    return model


def _impulse_stops(
    p: dict[str, Any], spec: ElementType, element: str, parameters: dict[str, Any], lo: Any, hi: Any
) -> dict[str, Any]:
    """The joint's stops as one end stop element (``Stop``) on the relative angular velocity's
    1-junction U, its displacement the joint angle (from ``angle0``): its effort is the torque U
    gives it, so the torque of the stops on the joint is its negative."""
    e = _scalar(p, spec, "restitution", element)
    if isinstance(e, bool) or not isinstance(e, int | float | str):
        raise ModelError(
            [
                Diagnostic(
                    "bad-parameter",
                    f"element {element}: restitution must be a number or an expression, not {type(e).__name__}",
                    elements=(element,),
                    field="parameters.restitution",
                )
            ]
        )
    if isinstance(e, int | float) and not 0.0 <= e <= 1.0:
        raise ModelError(
            [
                Diagnostic(
                    "bad-parameter",
                    f"element {element}: restitution is {e:g}; it must be from 0 (no rebound) to 1 (no loss)",
                    elements=(element,),
                    field="parameters.restitution",
                )
            ]
        )
    parameters["e_stop"] = _par(e, "-", "coefficient of restitution of the end stops")
    limits: dict[str, Any] = {"restitution": "e_stop"}
    if lo is not None:
        parameters["angle_lo"] = _par(lo, "rad", "lower end stop of the joint angle")
        limits["lower"] = "angle_lo"
    if hi is not None:
        parameters["angle_hi"] = _par(hi, "rad", "upper end stop of the joint angle")
        limits["upper"] = "angle_hi"
    return {
        "elements": [
            {
                "id": "stop",
                "type": "Stop",
                "parameters": limits,
                "initial": "angle0",
                "description": "end stops: an impact with restitution at a limit of the joint angle",
            }
        ],
        "bonds": [{"id": "bStop", "from": "U", "to": "stop"}],
        "outputs": {
            "stop_torque": {
                "expression": "-bStop.e",
                "unit": "N m",
                "description": "torque of the end stops (0 but while the joint rests on one)",
            }
        },
    }


MODULE_TYPES: dict[str, ModuleType] = {
    m.spec.type: m for m in (ModuleType(RIGID_BODY, rigid_body), ModuleType(COMPLIANT_JOINT, compliant_joint))
}


def module_type(name: str) -> ElementType | None:
    """The library module type of that name (RigidBody, CompliantJoint), or None."""
    m = MODULE_TYPES.get(name)
    return m.spec if m else None


def element_types() -> list[dict[str, Any]]:
    """The module types as element types of the library, JSON data in palette order (after the
    primitive ones, ``bondstudio.elements.types.element_types``)."""
    return [m.spec.to_dict() for m in MODULE_TYPES.values()]
