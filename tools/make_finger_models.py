"""Writes the vector-bond-graph models of the paper's Section IV.B (Figs. 4-7) into models/.

- rigid_body.json: one free rigid body (Fig. 5), tumbling: its momentum, angular momentum and
  kinetic energy stay constant, its orientation matrix orthonormal;
- two_link_finger.json: the two-link finger of Figs. 6-7 with compliant joints.

Sizes: an adult index finger (hand length about 0.19 m): proximal phalanx 0.045 m; middle and
distal phalanges taken as one link of 0.045 m (Buchholz, Armstrong & Goldstein, 'Anthropometric
data for describing the kinematics of the human hand', Ergonomics 35(3), 1992: segment lengths as
fractions of hand length). Segments as solid cylinders of radius 9 and 8 mm with the density of
soft tissue and bone (about 1.1 g/cm^3): 0.011 kg and 0.008 kg.

End stops (issue #15): the joints' anatomical ranges of motion from the American Academy of
Orthopaedic Surgeons, 'Joint Motion: Method of Measuring and Recording' (AAOS, Chicago, 1965):
metacarpophalangeal (MCP) joint 0-90 degrees of flexion and up to 45 degrees of hyperextension,
proximal interphalangeal (PIP) joint 0-100 degrees of flexion (none beyond straight), distal
interphalangeal (DIP) joint 0-90 degrees and about 10 degrees of hyperextension. In the two-link
finger j1 at O1 is the MCP joint and j2 at O2 the PIP joint (the DIP joint is inside link 2, the
middle and distal phalanges taken as one). Its joint angles are 0 for a straight finger along x
and grow as the finger curls towards +y (the paper's Fig. 7 starts it curled, q1 = 0.3 and
q2 = 0.5 rad, and the positive torques of its first second curl it further): flexion is the
positive angle, so MCP [-45, 90] degrees and PIP [0, 100] degrees. The paper's scenario stays
inside them (q1 0.30-0.62 rad, q2 0.50-0.66 rad), so its results are unchanged; a torque of about
10 mN m at O1 (tau1_0 = 0.01, its slider's top) drives the MCP joint onto its
stop at 90 degrees from t = 0.71 s to 1.0 s.

Run: python tools/make_finger_models.py
"""

from __future__ import annotations

import json
import math
from pathlib import Path

from modelkit import PAPER, par

MODELS = Path(__file__).resolve().parent.parent / "models"

#: Ranges of motion of the finger joints, degrees of flexion (negative: hyperextension), AAOS 1965.
AAOS_1965 = "American Academy of Orthopaedic Surgeons, 'Joint Motion: Method of Measuring and Recording' (1965)"
MCP_RANGE = (-45.0, 90.0)
PIP_RANGE = (0.0, 100.0)


def cylinder(m: str, r: str, length: str) -> list[str]:
    """Principal moments of a solid cylinder along body x: axial, then transverse (y, z)."""
    transverse = f"{m}*(3*{r}**2 + {length}**2)/12"
    return [f"{m}*{r}**2/2", transverse, transverse]


def free_link(name: str, length: float, radius: float, tip: bool = False) -> dict:
    """A scene link moved by a RigidBody's position and orientation (its R columns)."""
    shapes = [
        {"kind": "cylinder", "start": [-length / 2, 0, 0], "end": [length / 2, 0, 0], "radius": radius},
        {"kind": "sphere", "center": [-length / 2, 0, 0], "radius": radius * 1.15, "color": "#d9b090"},
    ]
    if tip:
        shapes.append({"kind": "sphere", "center": [length / 2, 0, 0], "radius": radius, "color": "#e8c8b0"})
    return {
        "id": name,
        "label": name,
        "pose": {
            "position": [f"{name}__x", f"{name}__y", f"{name}__z"],
            "rotation": {
                "u1": [f"{name}__R11", f"{name}__R21", f"{name}__R31"],
                "u2": [f"{name}__R12", f"{name}__R22", f"{name}__R32"],
            },
        },
        "shapes": shapes,
    }


def rigid_body() -> dict:
    return {
        "format": "bondstudio-model",
        "version": 2,
        "name": "A free rigid body (Fig. 5)",
        "description": (
            f"{PAPER}, Section IV.B, Fig. 5 and eqs. 20-23: one rigid body as a vector bond graph, a "
            "finger link (a cylinder 45 mm long, 9 mm radius, 11 g) thrown tumbling: with no forces its "
            "momentum, its angular momentum and its kinetic energy stay constant and its orientation "
            "matrix stays orthonormal (dR/dt = [w x] R, integrated column by column)."
        ),
        "parameters": {
            "m": par(0.011, "kg", "mass of the link"),
            "L": par(0.045, "m", "length of the link"),
            "r": par(0.009, "m", "radius of the link"),
        },
        "elements": [
            {
                "id": "link",
                "type": "RigidBody",
                "parameters": {
                    "mass": "m",
                    "inertia": cylinder("m", "r", "L"),
                    "angle": 0.3,
                    "velocity": [0.1, -0.05, 0.02],
                    "angular_velocity": [3.0, 1.0, -2.0],
                },
            },
        ],
        "bonds": [],
        "outputs": {
            "KE": {"expression": "link__KE", "unit": "J", "description": "kinetic energy"},
            "Lx": {"expression": "link__Lx", "unit": "kg m^2/s", "description": "angular momentum, x"},
            "Ly": {"expression": "link__Ly", "unit": "kg m^2/s", "description": "angular momentum, y"},
            "Lz": {"expression": "link__Lz", "unit": "kg m^2/s", "description": "angular momentum, z"},
            "R_error": {"expression": "link__R_error", "unit": "-", "description": "|R^T R - I|"},
        },
        "simulation": {"t_end": 2.0, "points": 401, "method": "LSODA", "rtol": 1e-10, "atol": 1e-13},
        "plots": [
            {"title": "Kinetic energy", "signals": ["KE"]},
            {"title": "Angular momentum", "signals": ["Lx", "Ly", "Lz"]},
            {"title": "Orthonormality of R", "signals": ["R_error"]},
        ],
        "layout": {"elements": {"link": {"x": 200, "y": 120}}},
        "scene": {
            "links": [free_link("link", 0.045, 0.009)],
            "readouts": ["KE", "R_error"],
            "camera": {"position": [0.12, -0.25, 0.1], "look_at": [0.05, -0.03, 0.01], "up": [0, 0, 1]},
        },
    }


def two_link_finger() -> dict:
    return {
        "format": "bondstudio-model",
        "version": 2,
        "name": "Two-link finger with compliant joints (Figs. 6, 7)",
        "description": (
            f"{PAPER}, Section IV.B, Figs. 6-7: link 1 (proximal phalanx) from joint O1, fixed to the ground "
            "(Sf: 0), to joint O2; link 2 (middle and distal phalanges as one) from O2 to the tip O3. Joint "
            "torques tau1 (ground on link 1) and tau2 (link 1 on link 2, reacted on link 1) act about the "
            "joint z axes; a force may act at the tip. Each joint has a stiffness [K] and a damping [R] "
            "between its coincident points (soft tissue and fluid), so the whole graph is integrally causal; "
            "joint angles come from the relative angular velocity about z ([0 0 1] projections). Sizes: "
            "adult index finger (Buchholz et al., Ergonomics 1992), cylinders of soft tissue and bone. "
            "End stops: O1 is the MCP joint, O2 the PIP joint (the DIP joint is inside link 2); flexion is "
            "the positive angle (0: straight along x); their anatomical ranges, MCP -45 to 90 degrees "
            "(hyperextension to flexion) and PIP 0 to 100 degrees, are from the "
            f"{AAOS_1965}. The paper's motion stays inside them; raise tau1_0 to 0.01 N m (its slider's top) to drive "
            "the MCP joint onto its stop (stop1 shows the stop torque)."
        ),
        "parameters": {
            "L1": par(0.045, "m", "length of link 1 (proximal phalanx)"),
            "L2": par(0.045, "m", "length of link 2 (middle and distal phalanges)"),
            "m1": par(0.011, "kg", "mass of link 1"),
            "m2": par(0.008, "kg", "mass of link 2"),
            "r1": par(0.009, "m", "radius of link 1"),
            "r2": par(0.008, "m", "radius of link 2"),
            "K": par(2e4, "N/m", "joint stiffness between the coincident points", 1e3, 1e6),
            "D": par(0.5, "N s/m", "joint damping between the coincident points", 0.0, 5.0),
            "b": par(4e-3, "N m s/rad", "viscous damping about each joint axis", 0.0, 0.02),
            "tau1_0": par(2e-3, "N m", "amplitude of the torque at O1", 0.0, 0.01),
            "tau2_0": par(1e-3, "N m", "amplitude of the torque at O2", 0.0, 0.01),
            "q1_0": par(0.3, "rad", "initial angle of joint O1"),
            "q2_0": par(0.5, "rad", "initial angle of joint O2"),
            "q1_min": par(math.radians(MCP_RANGE[0]), "rad", "MCP (O1) hyperextension limit, AAOS 1965"),
            "q1_max": par(math.radians(MCP_RANGE[1]), "rad", "MCP (O1) flexion limit, AAOS 1965"),
            "q2_min": par(math.radians(PIP_RANGE[0]), "rad", "PIP (O2) extension limit, AAOS 1965"),
            "q2_max": par(math.radians(PIP_RANGE[1]), "rad", "PIP (O2) flexion limit, AAOS 1965"),
            "Fx": par(0.0, "N", "tip force, x"),
            "Fy": par(0.0, "N", "tip force, y"),
        },
        "elements": [
            {
                "id": "ground_v",
                "type": "Sf",
                "parameters": {"flow": [0, 0, 0]},
                "description": "the fixed point O1 (Sf: 0)",
            },
            {
                "id": "ground_w",
                "type": "Sf",
                "parameters": {"flow": [0, 0, 0]},
                "description": "the ground does not turn",
            },
            {
                "id": "j1",
                "type": "CompliantJoint",
                "parameters": {
                    "stiffness": "K",
                    "damping": "D",
                    "rotational_damping": "b",
                    "torque": "tau1_0*sin(pi*t)",
                    "angle": "q1_0",
                    "angle_min": "q1_min",
                    "angle_max": "q1_max",
                },
            },
            {
                "id": "link1",
                "type": "RigidBody",
                "points": {"O1": ["-L1/2", 0, 0], "O2": ["L1/2", 0, 0]},
                "parameters": {
                    "mass": "m1",
                    "inertia": cylinder("m1", "r1", "L1"),
                    "angle": "q1_0",
                    "position": ["L1/2*cos(q1_0)", "L1/2*sin(q1_0)", 0],
                },
            },
            {
                "id": "j2",
                "type": "CompliantJoint",
                "parameters": {
                    "stiffness": "K",
                    "damping": "D",
                    "rotational_damping": "b",
                    "torque": "tau2_0*sin(pi*t)",
                    "angle": "q2_0",
                    "angle_min": "q2_min",
                    "angle_max": "q2_max",
                },
            },
            {
                "id": "link2",
                "type": "RigidBody",
                "points": {"O2": ["-L2/2", 0, 0], "O3": ["L2/2", 0, 0]},
                "parameters": {
                    "mass": "m2",
                    "inertia": cylinder("m2", "r2", "L2"),
                    "angle": "q1_0 + q2_0",
                    "position": ["L1*cos(q1_0) + L2/2*cos(q1_0 + q2_0)", "L1*sin(q1_0) + L2/2*sin(q1_0 + q2_0)", 0],
                },
            },
            {
                "id": "tip",
                "type": "Se",
                "parameters": {"effort": ["Fx", "Fy", 0]},
                "description": "force at the tip O3",
            },
        ],
        "bonds": [
            {"id": "g1", "from": "ground_v", "to": "j1", "to_port": "a", "dimension": 3},
            {"id": "g2", "from": "ground_w", "to": "j1", "to_port": "wa", "dimension": 3},
            {"id": "c1", "from": "j1", "from_port": "b", "to": "link1", "to_port": "O1", "dimension": 3},
            {"id": "c2", "from": "j1", "from_port": "wb", "to": "link1", "to_port": "omega", "dimension": 3},
            {"id": "c3", "from": "link1", "from_port": "O2", "to": "j2", "to_port": "a", "dimension": 3},
            {"id": "c4", "from": "link1", "from_port": "omega", "to": "j2", "to_port": "wa", "dimension": 3},
            {"id": "c5", "from": "j2", "from_port": "b", "to": "link2", "to_port": "O2", "dimension": 3},
            {"id": "c6", "from": "j2", "from_port": "wb", "to": "link2", "to_port": "omega", "dimension": 3},
            {"id": "c7", "from": "tip", "to": "link2", "to_port": "O3", "dimension": 3},
        ],
        "outputs": {
            "q1": {
                "expression": "j1__angle",
                "unit": "rad",
                "description": "angle of joint O1 (integral of the relative angular velocity)",
            },
            "q2": {"expression": "j2__angle", "unit": "rad", "description": "angle of joint O2"},
            "q1_R": {
                "expression": "link1__angle",
                "unit": "rad",
                "description": "angle of link 1 from its orientation matrix",
            },
            "q2_R": {
                "expression": "atan2(link1__R11*link2__R21 - link1__R21*link2__R11, link1__R11*link2__R11 + link1__R21*link2__R21)",
                "unit": "rad",
                "description": "angle of joint O2 from R_12 = R_1^T R_2 (eq. 24)",
            },
            "tip_x": {"expression": "link2__x + L2/2*link2__R11", "unit": "m", "description": "tip position, x"},
            "tip_y": {"expression": "link2__y + L2/2*link2__R21", "unit": "m", "description": "tip position, y"},
            "gap1": {
                "expression": "sqrt(j1__K_x.q**2 + j1__K_y.q**2 + j1__K_z.q**2)",
                "unit": "m",
                "description": "stretch of joint O1 (the coincident points apart)",
            },
            "gap2": {
                "expression": "sqrt(j2__K_x.q**2 + j2__K_y.q**2 + j2__K_z.q**2)",
                "unit": "m",
                "description": "stretch of joint O2",
            },
            "KE": {"expression": "link1__KE + link2__KE", "unit": "J", "description": "kinetic energy of the finger"},
            "stop1": {"expression": "j1__stop_torque", "unit": "N m", "description": "end-stop torque at O1 (MCP)"},
            "stop2": {"expression": "j2__stop_torque", "unit": "N m", "description": "end-stop torque at O2 (PIP)"},
        },
        # stiff joints (about 1400 rad/s): Radau takes about 2,700 right-hand sides where LSODA takes 37,000
        "simulation": {"t_end": 2.0, "points": 401, "method": "Radau", "rtol": 1e-8, "atol": 1e-12},
        "plots": [
            {"title": "Joint angles", "signals": ["q1", "q2"], "figure": "Fig. 7"},
            {"title": "Joint stretch", "signals": ["gap1", "gap2"]},
            {"title": "Tip position", "signals": ["tip_x", "tip_y"]},
            {"title": "End-stop torques", "signals": ["stop1", "stop2"]},
        ],
        "layout": {
            "elements": {
                "ground_v": {"x": 0, "y": 0},
                "ground_w": {"x": 0, "y": 200},
                "j1": {"x": 300, "y": 100},
                "link1": {"x": 620, "y": -20},
                "j2": {"x": 940, "y": 100},
                "link2": {"x": 1260, "y": -20},
                "tip": {"x": 1560, "y": 100},
            }
        },
        "scene": {
            "links": [
                {
                    "id": "palm",
                    "label": "ground",
                    "shapes": [
                        {"kind": "box", "center": [-0.03, -0.004, 0], "size": [0.05, 0.02, 0.03], "color": "#c9a88a"}
                    ],
                },
                free_link("link1", 0.045, 0.009),
                free_link("link2", 0.045, 0.008, tip=True),
            ],
            "camera": {"position": [0.02, 0.012, 0.11], "look_at": [0.02, 0.012, 0.0], "up": [0, 1, 0]},
            "readouts": ["q1", "q2", "tip_x", "tip_y", "stop1", "stop2"],
            # The joints' stops in the 3D view: a red ring at the joint while it is on a limit,
            # the range faint about it. O1 is fixed to the ground (the palm's frame); O2 is the end
            # of link 1 (its frame's x, half its length out), where link 2 lies along link 1 at q2 = 0.
            "stops": [
                {
                    "id": "stop_mcp",
                    "label": "MCP stop (O1)",
                    "link": "palm",
                    "axis": [0, 0, 1],
                    "angle": "q1",
                    "min": "q1_min",
                    "max": "q1_max",
                    "zero": [1, 0, 0],
                    "radius": 0.012,
                    "range_radius": 0.03,
                },
                {
                    "id": "stop_pip",
                    "label": "PIP stop (O2)",
                    "link": "link1",
                    "center": [0.0225, 0, 0],
                    "axis": [0, 0, 1],
                    "angle": "q2",
                    "min": "q2_min",
                    "max": "q2_max",
                    "zero": [1, 0, 0],
                    "radius": 0.011,
                    "range_radius": 0.03,
                },
            ],
        },
    }


def main() -> None:
    for name, doc in (("rigid_body", rigid_body()), ("two_link_finger", two_link_finger())):
        path = MODELS / f"{name}.json"
        path.write_text(json.dumps(doc, indent=2) + "\n")
        print("wrote", path)


if __name__ == "__main__":
    main()
