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
"""

from __future__ import annotations

from typing import Any

from bondstudio.diagnostics import Diagnostic, ModelError
from bondstudio.model.document import Submodel

AXES = ("x", "y", "z")


def _vector(params: dict[str, Any], name: str, element: str, default: Any = 0.0) -> list[Any]:
    value = params.get(name, [default] * 3)
    if not isinstance(value, list):
        value = [value] * 3
    if len(value) != 3 or any(isinstance(v, list) for v in value):
        raise ModelError([Diagnostic("bad-dimension", f"element {element}: {name} must be a vector of 3 values",
                                     elements=(element,), field=f"parameters.{name}")])
    return value


def _par(value: Any, unit: str, description: str) -> dict[str, Any]:
    return {"value": value, "unit": unit, "description": description}


def rigid_body(el: dict[str, Any]) -> Submodel:
    """The submodel of a RigidBody element (see the module docstring)."""
    eid = el["id"]
    p = el.get("parameters", {})
    unknown = set(p) - {"mass", "inertia", "position", "angle", "velocity", "angular_velocity", "gravity"}
    if unknown:
        raise ModelError([Diagnostic("unknown-parameter", f"element {eid}: RigidBody has no parameter {sorted(unknown)[0]!r} "
                                     "(it has: mass, inertia, position, angle, velocity, angular_velocity, gravity)",
                                     elements=(eid,), field=f"parameters.{sorted(unknown)[0]}")])
    if "mass" not in p or "inertia" not in p:
        raise ModelError([Diagnostic("missing-parameter", f"element {eid}: a RigidBody needs mass and inertia",
                                     elements=(eid,), field="parameters")])
    inertia = _vector(p, "inertia", eid)
    parameters = {
        "m": _par(p["mass"], "kg", "mass"),
        **{f"I{a}": _par(v, "kg m^2", f"principal moment of inertia about body axis {a}") for a, v in zip(AXES, inertia)},
        **{f"{a}0": _par(v, "m", f"initial position of the centre of mass, {a}") for a, v in zip(AXES, _vector(p, "position", eid))},
        "angle0": _par(p.get("angle", 0.0), "rad", "initial rotation about z"),
        **{f"v{a}0": _par(v, "m/s", f"initial velocity, {a}") for a, v in zip(AXES, _vector(p, "velocity", eid))},
        **{f"w{a}0": _par(v, "rad/s", f"initial angular velocity, {a}") for a, v in zip(AXES, _vector(p, "angular_velocity", eid))},
    }
    # R0 = Rz(angle0)
    c, s = "cos(angle0)", "sin(angle0)"
    r0 = [[c, f"-{s}", "0"], [s, c, "0"], ["0", "0", "1"]]
    R = [[f"R{i + 1}{j + 1}" for j in range(3)] for i in range(3)]
    w = [f"w_{a}.f" for a in AXES]
    W = [["0", f"-{w[2]}", w[1]], [w[2], "0", f"-{w[0]}"], [f"-{w[1]}", w[0], "0"]]

    elements: list[dict[str, Any]] = [
        {"id": "vC", "type": "1", "label": "v_C", "description": "velocity of the centre of mass (frame 0)"},
        {"id": "M", "type": "I", "parameters": {"inertance": "m"}, "initial": [f"m*v{a}0" for a in AXES],
         "description": "translational inertia [m]"},
        {"id": "w", "type": "1", "label": "omega", "description": "angular velocity (frame 0)"},
    ]
    bonds: list[dict[str, Any]] = [
        {"id": "bM", "from": "vC", "to": "M", "dimension": 3},
    ]
    # rotational inertia field: w_i = sum_k A_ik h_k, A = R diag(1/I) R^T
    for i, a in enumerate(AXES):
        terms = [
            f"{R[i][j]}*{R[k][j]}*J{AXES[k]}.p/I{AXES[j]}" for k in range(3) for j in range(3)
        ]
        h0 = " + ".join(
            f"({r0[i][j]})*I{AXES[j]}*({r0[k][j]})*w{AXES[k]}0" for k in range(3) for j in range(3)
            if r0[i][j] != "0" and r0[k][j] != "0"
        )
        elements.append({"id": f"J{a}", "type": "I", "parameters": {"flow_law": " + ".join(terms)}, "initial": h0,
                         "description": f"angular momentum about frame-0 axis {a}; w = R [I_C]^-1 R^T h (eq. 21)"})
        bonds.append({"id": f"bJ{a}", "from": f"w_{a}", "to": f"J{a}"})
    observers = []
    for i in range(3):
        for j in range(3):
            integrand = " + ".join(f"{W[i][k]}*{R[k][j]}" for k in range(3) if W[i][k] != "0")
            observers.append({"name": R[i][j], "integrand": integrand, "initial": r0[i][j],
                              "description": f"orientation matrix entry ({i + 1},{j + 1}): dR/dt = [w x] R (eq. 22)"})
    for a in AXES:
        observers.append({"name": a, "integrand": f"vC_{a}.f", "initial": f"{a}0", "unit": "m",
                          "description": f"position of the centre of mass, {a}"})
    ports = {"omega": {"element": "w", "dimension": 3}, "com": {"element": "vC", "dimension": 3}}
    parameters_points = {}
    for name, r in (el.get("points") or {}).items():
        if len(r) != 3:
            raise ModelError([Diagnostic("bad-dimension", f"element {eid}: point {name} needs 3 coordinates",
                                         elements=(eid,), field=f"points.{name}")])
        for a, v in zip(AXES, r):
            parameters_points[f"{name}_{a}"] = _par(v, "m", f"point {name} in the body frame, {a}")
        r0n = [" + ".join(f"{R[i][j]}*{name}_{AXES[j]}" for j in range(3)) for i in range(3)]
        rx, ry, rz = (f"({t})" for t in r0n)
        modulus = [[0, rz, f"-{ry}"], [f"-{rz}", 0, rx], [ry, f"-{rx}", 0]]
        elements += [
            {"id": f"S_{name}", "type": "0", "label": f"F_{name}", "description": f"v_{name} = v_C + w x r: force at point {name}"},
            {"id": f"rot_{name}", "type": "MTF", "parameters": {"modulus": modulus},
             "description": f"-[r x] of point {name}: w x r from w, torque r x F back"},
            {"id": f"P_{name}", "type": "1", "label": f"v_{name}", "description": f"velocity of point {name}: the port"},
        ]
        bonds += [
            {"id": f"bv_{name}", "from": "vC", "to": f"S_{name}", "dimension": 3},
            {"id": f"bw_{name}", "from": "w", "to": f"rot_{name}", "to_port": "p1", "dimension": 3},
            {"id": f"br_{name}", "from": f"rot_{name}", "from_port": "p2", "to": f"S_{name}", "dimension": 3},
            {"id": f"bp_{name}", "from": f"S_{name}", "to": f"P_{name}", "dimension": 3},
        ]
        ports[name] = {"element": f"P_{name}", "dimension": 3}
    parameters.update(parameters_points)
    if "gravity" in p:
        g = _vector(p, "gravity", eid)
        for a, v in zip(AXES, g):
            parameters[f"g{a}"] = _par(v, "m/s^2", f"gravity, {a}")
        elements.append({"id": "weight", "type": "Se", "parameters": {"effort": [f"m*g{a}" for a in AXES]}})
        bonds.append({"id": "bg", "from": "weight", "to": "vC", "dimension": 3})
    v2 = " + ".join(f"vC_{a}.f**2" for a in AXES)
    outputs = {
        "KE": {"expression": f"0.5*m*({v2}) + 0.5*(" + " + ".join(f"w_{a}.f*J{a}.p" for a in AXES) + ")",
               "unit": "J", "description": "kinetic energy"},
        "angle": {"expression": "atan2(R21, R11)", "unit": "rad", "description": "rotation about z (planar motion)"},
        "R_error": {"expression": "sqrt(" + " + ".join(
            f"({' + '.join(f'{R[k][i]}*{R[k][j]}' for k in range(3))} - {1 if i == j else 0})**2"
            for i in range(3) for j in range(3)) + ")", "unit": "-", "description": "|R^T R - I|: drift from orthonormality"},
        **{f"p{a}": {"expression": f"M_{a}.p", "unit": "kg m/s", "description": f"linear momentum, {a}"} for a in AXES},
        **{f"L{a}": {"expression": f"{['y', 'z', 'x'][i]}*M_{['z', 'x', 'y'][i]}.p - {['z', 'x', 'y'][i]}*M_{['y', 'z', 'x'][i]}.p + J{a}.p",
                     "unit": "kg m^2/s", "description": f"angular momentum about the origin, {a}"}
           for i, a in enumerate(AXES)},
    }
    return Submodel.model_validate({
        "description": f"rigid body {eid}", "parameters": parameters, "elements": elements, "bonds": bonds,
        "observers": observers, "outputs": outputs, "ports": ports,
    })


def compliant_joint(el: dict[str, Any]) -> Submodel:
    """The submodel of a CompliantJoint element (see the module docstring)."""
    eid = el["id"]
    p = el.get("parameters", {})
    unknown = set(p) - {"stiffness", "damping", "torque", "angle", "rotational_damping"}
    if unknown:
        raise ModelError([Diagnostic("unknown-parameter", f"element {eid}: CompliantJoint has no parameter {sorted(unknown)[0]!r} "
                                     "(it has: stiffness, damping, torque, angle, rotational_damping)", elements=(eid,),
                                     field=f"parameters.{sorted(unknown)[0]}")])
    k = _vector(p, "stiffness", eid, 1e4)
    d = _vector(p, "damping", eid, 0.0)
    parameters = {
        **{f"K{a}": _par(v, "N/m", f"joint stiffness between the coincident points, {a}") for a, v in zip(AXES, k)},
        **{f"D{a}": _par(v, "N s/m", f"joint damping between the coincident points, {a}") for a, v in zip(AXES, d)},
        "angle0": _par(p.get("angle", 0.0), "rad", "initial joint angle"),
        "b": _par(p.get("rotational_damping", 0.0), "N m s/rad", "viscous damping about the joint axis"),
    }
    return Submodel.model_validate({
        "description": f"compliant revolute joint {eid}",
        "parameters": parameters,
        "elements": [
            {"id": "X", "type": "0", "label": "F", "description": "force between the coincident points"},
            {"id": "S", "type": "1", "label": "v_rel", "description": "relative velocity v_a - v_b"},
            {"id": "K", "type": "C", "parameters": {"stiffness": ["Kx", "Ky", "Kz"]}, "initial": [0, 0, 0]},
            {"id": "D", "type": "R", "parameters": {"resistance": ["Dx", "Dy", "Dz"]}},
            {"id": "projA", "type": "MTF", "parameters": {"modulus": [[0, 0, 1]]}, "description": "[0 0 1]: w_a about the axis"},
            {"id": "projB", "type": "MTF", "parameters": {"modulus": [[0, 0, 1]]}, "description": "[0 0 1]: w_b about the axis"},
            {"id": "T", "type": "0", "label": "tau", "description": "joint torque (on b, reacted on a)"},
            {"id": "U", "type": "1", "label": "w_rel", "description": "relative angular velocity about the axis"},
            {"id": "tau", "type": "Se", "parameters": {"effort": p.get("torque", 0.0)}},
            {"id": "Rrot", "type": "R", "parameters": {"resistance": "b"}},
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
        ],
        "observers": [{"name": "angle", "integrand": "bB.f - bA.f", "initial": "angle0", "unit": "rad",
                       "description": "joint angle: integral of the relative angular velocity about z"}],
        "outputs": {
            "torque": {"expression": "T.e", "unit": "N m", "description": "joint torque"},
            **{f"F{a}": {"expression": f"X_{a}.e", "unit": "N", "description": f"joint force, {a}"} for a in AXES},
        },
        "ports": {
            "a": {"element": "X", "dimension": 3},
            "b": {"element": "X", "dimension": 3},
            "wa": {"element": "projA", "port": "p1", "dimension": 3},
            "wb": {"element": "projB", "port": "p1", "dimension": 3},
        },
    })
