"""Writes the string-tube models of the paper (Vaz & Hirai) into models/.

The three compliant variants share one graph (Fig. 3) and differ in the signs of the passive-side
transformer moduli (like / unlike) and in the pretension; the rigid variant drops the string
compliance to exercise derivative causality. Generating them keeps the four documents consistent;
the JSON files are what the library serves. Run: python tools/make_paper_models.py

Joint stop (issue #15): the passive joint P stands for the thumb's interphalangeal joint T3 (the
paper's T1-T3 are the thumb's CMC, MCP and IP joints, as I1-I3 are the index's CMC, MCP and PIP).
Its anatomical range is 80 degrees of flexion to 20 degrees of hyperextension, from the American
Academy of Orthopaedic Surgeons, 'Joint Motion: Method of Measuring and Recording' (1965). The
paper gives its joint angles in its own frame, not as flexion (its I3 starts at thetaA = 60
degrees, 120 degrees from the straight index, past the PIP's anatomical 100), so it does not say
where the thumb is straight: we put T3 straight at thetaP = 45 degrees in the unlike configuration
(flexion thetaP - 45 degrees: the joints turn in opposite senses) and at 135 degrees in the like
one (flexion 135 degrees - thetaP, the index's sense). Either way the paper's motion, an 89 degree
sweep from 75 degrees of flexion to 14 degrees of hyperextension, lies inside the range with 5
degrees to spare at each end, so the paper's figures are unchanged; the tau0 slider's top
(2 mN m) drives the thumb onto its stop where, without it, thetaP swung to -235 degrees. The stop
is an Se on the passive joint's 1-junction with a where-law of thetaP and omegaP, the shape of the
CompliantJoint's end stops (elements/modules.py): hitting it is an event listed under stopP.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

from modelkit import PAPER, par  # run as a script from tools/

MODELS = Path(__file__).resolve().parent.parent / "models"

AAOS_1965 = "American Academy of Orthopaedic Surgeons, 'Joint Motion: Method of Measuring and Recording' (1965)"
#: The thumb's IP joint (T3), degrees of flexion (negative: hyperextension), AAOS 1965.
T3_RANGE = (-20.0, 80.0)
#: thetaP (degrees) of a straight T3 and the sense of its flexion in thetaP, per configuration.
T3_STRAIGHT = {False: (45.0, 1.0), True: (135.0, -1.0)}


def stop_range(like: bool) -> tuple[float, float]:
    """thetaP at the ends of T3's anatomical range (rad), lower first."""
    zero, sense = T3_STRAIGHT[like]
    ends = sorted(zero + sense * flexion for flexion in T3_RANGE)
    return math.radians(ends[0]), math.radians(ends[1])


def stop_parameters(like: bool) -> dict:
    lo, hi = stop_range(like)
    ext, flex = ("thetaP_min", "thetaP_max") if not like else ("thetaP_max", "thetaP_min")
    names = {ext: "hyperextension", flex: "flexion"}
    return {
        "thetaP_min": par(lo, "rad", f"passive joint (thumb IP, T3) {names['thetaP_min']} limit, AAOS 1965"),
        "thetaP_max": par(hi, "rad", f"passive joint (thumb IP, T3) {names['thetaP_max']} limit, AAOS 1965"),
        "Kstop": par(10.0, "N m/rad", "stiffness of the passive joint's stop (mN m press it a fraction of a mrad)"),
        "Rstop": par(0.01, "N m s/rad", "damping of the passive joint's stop (damping ratio about 0.4 on JP)"),
    }


#: The stop torque on the passive joint: a stiff, damped contact beyond either limit, 0 between.
STOP_LAW = (
    "where(thetaP < thetaP_min, Kstop*(thetaP_min - thetaP) - Rstop*wP.f, "
    "where(thetaP > thetaP_max, Kstop*(thetaP_max - thetaP) - Rstop*wP.f, 0))"
)

STOP_ELEMENT = {
    "id": "stopP",
    "type": "Se",
    "label": "tau_stop",
    "parameters": {"effort": STOP_LAW},
    "description": "stop of the passive joint (thumb IP, T3): a stiff, damped contact torque beyond its "
    "anatomical range (AAOS 1965), 0 inside it",
}
STOP_BOND = {"id": "b20", "from": "stopP", "to": "wP"}
STOP_OUTPUTS = {
    "tau_stop": {"expression": "stopP.e", "unit": "N m", "description": "torque of the passive joint's stop"},
    "P_stop": {"expression": "stopP.e*stopP.f", "unit": "W", "description": "power of the passive joint's stop"},
}


def parameters(theta_a0: float, theta_p0: float, pretension: float) -> dict:
    return {
        "tau0": par(0.0005, "N m", "amplitude of the finger torque tauA = tau0 sin(pi t)", 0.0, 0.002),
        "JA": par(1e-5, "kg m^2", "inertia of the active (index) link about I3", 2e-6, 5e-5),
        "JP": par(1.2e-5, "kg m^2", "inertia of the passive (thumb) link about T3", 2e-6, 5e-5),
        "RjointA": par(1e-4, "N m s", "bearing resistance of the active joint", 1e-5, 1e-3),
        "RjointP": par(1e-4, "N m s", "bearing resistance of the passive joint", 1e-5, 1e-3),
        "Ks1": par(1e5, "N/m", "stiffness of string-tube 1", 1e3, 1e6),
        "Ks2": par(1e5, "N/m", "stiffness of string-tube 2", 1e3, 1e6),
        "Rs1": par(100.0, "N s/m", "damping of string-tube 1", 0.0, 1000.0),
        "Rs2": par(100.0, "N s/m", "damping of string-tube 2", 0.0, 1000.0),
        "r1A": par(0.01, "m", "radius of string 1 on the active pulley", 0.002, 0.03),
        "r2A": par(0.01, "m", "radius of string 2 on the active pulley", 0.002, 0.03),
        "r1P": par(0.01, "m", "radius of string 1 on the passive pulley", 0.002, 0.03),
        "r2P": par(0.01, "m", "radius of string 2 on the passive pulley", 0.002, 0.03),
        "F0": par(pretension, "N", "pretension of both strings at t = 0", 0.0, 20.0),
        "thetaA0": par(theta_a0, "rad", f"initial angle of the active joint ({math.degrees(theta_a0):.0f} degrees)"),
        "thetaP0": par(theta_p0, "rad", f"initial angle of the passive joint ({math.degrees(theta_p0):.0f} degrees)"),
    }


def joint_elements() -> list[dict]:
    return [
        {
            "id": "tauA",
            "type": "Se",
            "label": "tauA",
            "parameters": {"effort": "tau0*sin(pi*t)"},
            "description": "torque of the natural index finger at I3",
        },
        {"id": "wA", "type": "1", "label": "omegaA", "description": "active joint: common angular velocity"},
        {"id": "JA", "type": "I", "parameters": {"inertance": "JA"}, "initial": 0.0},
        {"id": "RjA", "type": "R", "label": "RjointA", "parameters": {"resistance": "RjointA"}},
        {"id": "wP", "type": "1", "label": "omegaP", "description": "passive joint: common angular velocity"},
        {"id": "JP", "type": "I", "parameters": {"inertance": "JP"}, "initial": 0.0},
        {"id": "RjP", "type": "R", "label": "RjointP", "parameters": {"resistance": "RjointP"}},
    ]


def string_elements(n: int, active_modulus: str, passive_modulus: str) -> list[dict]:
    k, r = f"Ks{n}", f"Rs{n}"
    return [
        {
            "id": f"TF{n}A",
            "type": "TF",
            "parameters": {"modulus": active_modulus},
            "description": f"pulley of string {n} on the active joint",
        },
        {"id": f"F{n}", "type": "0", "label": f"F{n}", "description": f"string {n}: common tension"},
        {"id": f"ds{n}", "type": "1", "description": f"string {n}: rate of stretch"},
        {
            "id": k,
            "type": "C",
            "parameters": {"stiffness": k},
            "initial": f"F0/{k}",
            "description": f"string-tube {n} compliance; initial stretch F0/{k} gives the pretension",
        },
        {
            "id": r,
            "type": "R",
            "parameters": {"effort_law": f"max(-{k}.e, {r}*f)"},
            "description": f"string-tube {n} damping; the law clips the tension {k}.e + {r}.e at zero: "
            "strings pull only (eq. 13)",
        },
        {
            "id": f"TF{n}P",
            "type": "TF",
            "parameters": {"modulus": passive_modulus},
            "description": f"pulley of string {n} on the passive joint",
        },
    ]


def joint_bonds() -> list[dict]:
    return [
        {"id": "b1", "from": "tauA", "to": "wA"},
        {"id": "b2", "from": "wA", "to": "JA"},
        {"id": "b3", "from": "wA", "to": "RjA"},
        {"id": "b18", "from": "wP", "to": "JP"},
        {"id": "b19", "from": "wP", "to": "RjP"},
    ]


def string_bonds(n: int, first: int) -> list[dict]:
    i = iter(range(first, first + 7))
    return [
        {"id": f"b{next(i)}", "from": "wA", "to": f"TF{n}A", "to_port": "p1"},
        {"id": f"b{next(i)}", "from": f"TF{n}A", "from_port": "p2", "to": f"F{n}"},
        {"id": f"b{next(i)}", "from": f"F{n}", "to": f"ds{n}"},
        {"id": f"b{next(i)}", "from": f"ds{n}", "to": f"Ks{n}"},
        {"id": f"b{next(i)}", "from": f"ds{n}", "to": f"Rs{n}"},
        {"id": f"b{next(i)}", "from": f"F{n}", "to": f"TF{n}P", "to_port": "p2"},
        {"id": f"b{next(i)}", "from": f"TF{n}P", "from_port": "p1", "to": "wP"},
    ]


LAYOUT = {
    "elements": {
        "tauA": {"x": 0, "y": 240},
        "wA": {"x": 160, "y": 240},
        "JA": {"x": 220, "y": 400},
        "RjA": {"x": 40, "y": 400},
        "TF1A": {"x": 320, "y": 120},
        "F1": {"x": 480, "y": 120},
        "ds1": {"x": 480, "y": 0},
        "Ks1": {"x": 400, "y": -100},
        "Rs1": {"x": 560, "y": -100},
        "TF1P": {"x": 640, "y": 120},
        "TF2A": {"x": 320, "y": 360},
        "F2": {"x": 480, "y": 360},
        "ds2": {"x": 480, "y": 480},
        "Ks2": {"x": 400, "y": 580},
        "Rs2": {"x": 560, "y": 580},
        "TF2P": {"x": 640, "y": 360},
        "wP": {"x": 800, "y": 240},
        "JP": {"x": 740, "y": 400},
        "RjP": {"x": 920, "y": 400},
        "TF": {"x": 320, "y": 240},
        "F": {"x": 480, "y": 240},
        "TFP": {"x": 640, "y": 240},
    }
}

COMMON_OUTPUTS = {
    "omegaA": {"expression": "wA.f", "unit": "rad/s", "description": "active joint angular velocity"},
    "omegaP": {"expression": "wP.f", "unit": "rad/s", "description": "passive joint angular velocity"},
    "P_in": {"expression": "tauA.e*tauA.f", "unit": "W", "description": "input power of the finger torque"},
    "P_JA": {"expression": "JA.e*JA.f", "unit": "W", "description": "power accelerating the active link"},
    "P_JP": {"expression": "JP.e*JP.f", "unit": "W", "description": "power accelerating the passive link"},
    "P_RjA": {"expression": "RjA.e*RjA.f", "unit": "W", "description": "bearing loss of the active joint"},
    "P_RjP": {"expression": "RjP.e*RjP.f", "unit": "W", "description": "bearing loss of the passive joint"},
}

OBSERVERS = [
    {
        "name": "thetaA",
        "integrand": "wA.f",
        "initial": "thetaA0",
        "unit": "rad",
        "description": "active joint angle (q8 in the paper)",
    },
    {
        "name": "thetaP",
        "integrand": "wP.f",
        "initial": "thetaP0",
        "unit": "rad",
        "description": "passive joint angle (q9 in the paper)",
    },
]

PLOTS = [
    {"title": "Joint angles", "signals": ["thetaA", "thetaP"], "figure": "Fig. 8"},
    {"title": "Joint angular velocities", "signals": ["omegaA", "omegaP"], "figure": "Fig. 8"},
    {"title": "String tensions", "signals": ["F1", "F2"], "figure": "Fig. 9"},
    {"title": "Power transactions", "signals": ["P_in", "P_JA", "P_JP", "P_RjA", "P_RjP"], "figure": "Fig. 11"},
]

SKIN, NAIL, STEEL = "#e8c4a8", "#f2dcd0", "#8a95a5"
THUMB_Z = -0.07  # the thumb lies below the index finger, set off sideways
THUMB_Y = -0.028


def scene(like: bool, rigid: bool = False, stop: bool = True) -> dict:
    """The 3D view: the index finger turning about I3, the thumb about T3, the pulleys on both
    joints and the two string-tubes between them.

    Joint angles follow the paper's convention (thetaA = 180 degrees is a straight index
    finger, so its flexion is pi - thetaA). In the unlike configuration the thumb's joint is the
    index's turned half a turn about the vertical: its axis points the other way, so the two
    joints turn in opposite senses. Each string is wound on its pulleys so that the drawn string
    lengthens exactly as the string stretch of the bond graph (r1A wA +- r1P wP) grows; the
    viewer's tests check that against the simulated Ks1.q and Ks2.q.
    """
    finger_r, thumb_r = 0.0085, 0.0095
    index_len, thumb_len = 0.048, 0.034
    # Index finger: proximal phalanx fixed (part of the hand), middle+distal phalanges turn about I3.
    links = [
        {
            "id": "index_proximal",
            "label": "index, proximal phalanx",
            "shapes": [
                {"kind": "cylinder", "start": [-0.045, 0, 0], "end": [0, 0, 0], "radius": finger_r, "color": SKIN},
                {"kind": "sphere", "center": [-0.045, 0, 0], "radius": finger_r * 1.15, "color": SKIN},
            ],
        },
        {
            "id": "index",
            "label": "index finger beyond I3 (active)",
            "parent": "index_proximal",
            "joint": {"origin": [0, 0, 0], "axis": [0, 1, 0], "angle": "pi - thetaA", "label": "I3"},
            "shapes": [
                {"kind": "sphere", "center": [0, 0, 0], "radius": finger_r * 1.05, "color": SKIN},
                {
                    "kind": "cylinder",
                    "start": [0, 0, 0],
                    "end": [index_len, 0, 0],
                    "radius": finger_r * 0.9,
                    "color": SKIN,
                },
                {"kind": "sphere", "center": [index_len, 0, 0], "radius": finger_r * 0.9, "color": SKIN},
                {
                    "kind": "box",
                    "center": [index_len - 0.006, 0, finger_r * 0.8],
                    "size": [0.011, 0.011, 0.002],
                    "color": NAIL,
                },
            ],
        },
    ]
    # Thumb: unlike, pointing +x with its joint axis -y; like, turned half a turn about the vertical.
    sx = 1.0 if not like else -1.0
    t_axis = [0, -1, 0] if not like else [0, 1, 0]
    t_angle = "thetaP - pi/6" if not like else "pi - thetaP"
    links += [
        {
            "id": "thumb_proximal",
            "label": "thumb, proximal phalanx",
            "offset": [0, THUMB_Y, THUMB_Z],
            "shapes": [
                {"kind": "cylinder", "start": [-sx * 0.04, 0, 0], "end": [0, 0, 0], "radius": thumb_r, "color": SKIN},
                {"kind": "sphere", "center": [-sx * 0.04, 0, 0], "radius": thumb_r * 1.15, "color": SKIN},
            ],
        },
        {
            "id": "thumb",
            "label": "thumb beyond T3 (passive)",
            "parent": "thumb_proximal",
            "joint": {"origin": [0, 0, 0], "axis": t_axis, "angle": t_angle, "label": "T3"},
            "shapes": [
                {"kind": "sphere", "center": [0, 0, 0], "radius": thumb_r * 1.05, "color": SKIN},
                {
                    "kind": "cylinder",
                    "start": [0, 0, 0],
                    "end": [sx * thumb_len, 0, 0],
                    "radius": thumb_r * 0.95,
                    "color": SKIN,
                },
                {"kind": "sphere", "center": [sx * thumb_len, 0, 0], "radius": thumb_r * 0.95, "color": SKIN},
                {
                    "kind": "box",
                    "center": [sx * (thumb_len - 0.007), 0, thumb_r * 0.85],
                    "size": [0.012, 0.013, 0.002],
                    "color": NAIL,
                },
            ],
        },
    ]
    g = 0.0045  # the two grooves sit either side of the finger's mid-plane
    pulleys = [
        {
            "id": "pA1",
            "label": "active pulley, string 1 (r1A)",
            "link": "index",
            "center": [0, g + 0.006, 0],
            "axis": [0, 1, 0],
            "radius": "r1A",
            "color": STEEL,
        },
        {
            "id": "pA2",
            "label": "active pulley, string 2 (r2A)",
            "link": "index",
            "center": [0, -g - 0.006, 0],
            "axis": [0, 1, 0],
            "radius": "r2A",
            "color": STEEL,
        },
        {
            "id": "pP1",
            "label": "passive pulley, string 1 (r1P)",
            "link": "thumb",
            "center": [0, -(g + 0.007), 0],
            "axis": t_axis,
            "radius": "r1P",
            "color": STEEL,
        },
        {
            "id": "pP2",
            "label": "passive pulley, string 2 (r2P)",
            "link": "thumb",
            "center": [0, g + 0.007, 0],
            "axis": t_axis,
            "radius": "r2P",
            "color": STEEL,
        },
    ]
    yA1, yA2 = g + 0.006, -g - 0.006
    yP1, yP2 = THUMB_Y - (g + 0.007) * (1 if not like else -1), THUMB_Y + (g + 0.007) * (1 if not like else -1)
    zt = THUMB_Z
    # Tube 1 along the back of the finger, round behind the hand and along the back of the thumb;
    # tube 2 along the palm side of both.
    bx = -sx * 0.024  # where the tubes end beside the thumb's pulleys
    route1 = [[-0.024, yA1, 0.013], [-0.05, yA1, 0.016], [-0.075, yA1, -0.01], [-0.075, yP1, zt - 0.03]] + (
        [[-0.05, yP1, zt - 0.02], [bx, yP1, zt - 0.013]]
        if not like
        else [[-0.02, yP1, zt - 0.04], [0.05, yP1, zt - 0.03], [bx, yP1, zt - 0.013]]
    )
    route2 = [[-0.024, yA2, -0.013], [-0.045, yA2, -0.022], [-0.055, yP2, zt + 0.03]] + (
        [[-0.045, yP2, zt + 0.02], [bx, yP2, zt + 0.013]]
        if not like
        else [[-0.03, yP2, zt + 0.035], [0.04, yP2, zt + 0.03], [bx, yP2, zt + 0.013]]
    )
    # Fastening angles chosen so that about 2.3 rad of string stays wound on every pulley in the
    # middle of the paper's motion (never unwound to zero, never a full turn).
    a1, a2 = (-1.178, 0.054) if not like else (-1.178, 2.672)
    b1, b2 = (-1.463, -1.647) if not like else (-1.463, 0.971)
    strings = [
        {
            "id": "s1",
            "label": "string-tube 1",
            "tension": "F1",
            "route": route1,
            "start": {"pulley": "pA1", "attach": a1, "wind": -1},
            "end": {"pulley": "pP1", "attach": a2, "wind": 1},
        },
        {
            "id": "s2",
            "label": "string-tube 2",
            "tension": "F2",
            "route": route2,
            "start": {"pulley": "pA2", "attach": b1, "wind": 1},
            "end": {"pulley": "pP2", "attach": b2, "wind": -1},
        },
    ]
    if rigid:  # one inextensible string, kept taut: string 1 and its pulleys only
        pulleys = [p for p in pulleys if p["id"] in ("pA1", "pP1")]
        strings = [{**strings[0], "label": "string-tube", "tension": "F"}]
    out = {
        "links": links,
        "pulleys": pulleys,
        "strings": strings,
        "camera": {"position": [0.07, -0.1, 0.035], "look_at": [-0.02, -0.014, -0.035], "up": [0, 0, 1]},
    }
    if stop:
        out["stops"] = [thumb_stop(like, thumb_len)]
    return out


def thumb_stop(like: bool, thumb_len: float) -> dict:
    """T3's stop in the 3D view: a red ring at the thumb's joint while thetaP is at or past a
    limit, and the range as a faint arc beyond the thumb's tip. Both configurations draw the thumb
    turning about -y by thetaP from a direction fixed in the proximal phalanx: unlike, the thumb is
    drawn straight (+x) at thetaP = 30 degrees, so thetaP = 0 points 30 degrees the other way;
    like, it is drawn along -x turned by pi - thetaP about +y, which is +x turned by thetaP about -y."""
    zero = [math.cos(math.pi / 6), 0.0, -math.sin(math.pi / 6)] if not like else [1.0, 0.0, 0.0]
    return {
        "id": "stopP",
        "label": "T3 stop",
        "link": "thumb_proximal",
        "center": [0.0, 0.0, 0.0],
        "axis": [0, -1, 0],
        "angle": "thetaP",
        "min": "thetaP_min",
        "max": "thetaP_max",
        "zero": [round(c, 12) for c in zero],
        "radius": 0.014,
        "range_radius": round(thumb_len + 0.016, 6),
    }


SIM = {"t_end": 2.0, "points": 401, "method": "LSODA", "rtol": 1e-8, "atol": 1e-12}


def with_stop(doc: dict, like: bool) -> dict:
    """``doc`` with the passive joint's stop (T3's anatomical range): its parameters, its Se on
    the passive 1-junction, its torque and power as outputs and a place on the canvas."""
    doc["description"] += (
        " The passive joint stands for the thumb's IP joint T3 and stops at its anatomical range, "
        f"80 degrees of flexion to 20 degrees of hyperextension ({AAOS_1965}), placed on thetaP so "
        "that the paper's motion stays inside it (see the parameters thetaP_min and thetaP_max); "
        "raise tau0 to 0.002 N m (its slider's top) to drive the thumb onto its stop (stopP shows the torque)."
    )
    doc["parameters"].update(stop_parameters(like))
    doc["elements"].append(STOP_ELEMENT)
    doc["bonds"].append(STOP_BOND)
    doc["outputs"].update(STOP_OUTPUTS)
    doc["layout"] = {"elements": {**doc["layout"]["elements"], "stopP": {"x": 960, "y": 240}}}
    return doc


def compliant(
    name: str, title: str, description: str, like: bool, pretension: float, theta_p0: float, stop: bool = True
) -> tuple[dict, str]:
    """A compliant string-tube model; ``stop`` gives its passive joint T3's stop (a model whose
    passive joint is another joint, such as T1 for grasping, leaves it out)."""
    p1 = "r1P" if like else "-r1P"
    p2 = "-r2P" if like else "r2P"
    plots = [dict(p) for p in PLOTS]
    if pretension:
        plots[2] = {"title": "String tensions (pretensioned)", "signals": ["F1", "F2"], "figure": "Fig. 10"}
    doc = {
        "format": "bondstudio-model",
        "version": 2,
        "name": title,
        "description": description,
        "parameters": parameters(math.radians(60), theta_p0, pretension),
        "elements": joint_elements() + string_elements(1, "r1A", p1) + string_elements(2, "-r2A", p2),
        "bonds": joint_bonds() + string_bonds(1, 4) + string_bonds(2, 11),
        "observers": OBSERVERS,
        "outputs": {
            **COMMON_OUTPUTS,
            "F1": {"expression": "F1.e", "unit": "N", "description": "tension of string 1"},
            "F2": {"expression": "F2.e", "unit": "N", "description": "tension of string 2"},
        },
        "simulation": SIM,
        "plots": plots,
        "layout": LAYOUT,
        "scene": scene(like, stop=stop),
    }
    return (with_stop(doc, like) if stop else doc), name


def rigid() -> tuple[dict, str]:
    pars = parameters(math.radians(60), math.radians(120), 0.0)
    for k in ("Ks1", "Ks2", "Rs1", "Rs2", "r2A", "r2P", "F0"):
        del pars[k]
    doc = {
        "format": "bondstudio-model",
        "version": 2,
        "name": "String-tube transmission, rigid string (unlike)",
        "description": (
            f"{PAPER}, Section II: with an inextensible string kept taut the passive inertia JP gets "
            "derivative causality (no state of its own); BondStudio eliminates it, so the passive "
            "inertia is reflected onto the active joint: (JA + JP (r1A/r1P)^2) dwA/dt = tauA - ... "
            "Compare with string_tube_unlike.json as the string stiffness grows."
        ),
        "parameters": pars,
        "elements": joint_elements()
        + [
            {"id": "TF", "type": "TF", "parameters": {"modulus": "r1A"}, "description": "active pulley"},
            {"id": "F", "type": "0", "label": "F", "description": "string tension"},
            {"id": "TFP", "type": "TF", "parameters": {"modulus": "-r1P"}, "description": "passive pulley (unlike)"},
        ],
        "bonds": joint_bonds()
        + [
            {"id": "b4", "from": "wA", "to": "TF", "to_port": "p1"},
            {"id": "b5", "from": "TF", "from_port": "p2", "to": "F"},
            {"id": "b9", "from": "F", "to": "TFP", "to_port": "p2"},
            {"id": "b10", "from": "TFP", "from_port": "p1", "to": "wP"},
        ],
        "observers": OBSERVERS,
        "outputs": {**COMMON_OUTPUTS, "F": {"expression": "F.e", "unit": "N", "description": "string tension"}},
        "simulation": SIM,
        "plots": [PLOTS[0], PLOTS[1], {"title": "String tension", "signals": ["F"]}, PLOTS[3]],
        "layout": LAYOUT,
        "scene": scene(like=False, rigid=True),
    }
    return with_stop(doc, like=False), "string_tube_unlike_rigid"


def main() -> None:
    docs = [
        compliant(
            "string_tube_unlike",
            "String-tube transmission I3 -> T3 (unlike)",
            f"{PAPER}, Fig. 3 and Section IV.C: the natural index finger joint I3 drives the passive "
            "thumb joint T3 through two string-tube pairs in the unlike configuration (the joints "
            "turn in opposite senses). Strings carry tension only (eq. 13). Reproduces Figs. 8, 9 and 11.",
            like=False,
            pretension=0.0,
            theta_p0=math.radians(120),
        ),
        compliant(
            "string_tube_unlike_pretensioned",
            "String-tube transmission I3 -> T3 (unlike, 10 N pretension)",
            f"{PAPER}, Section IV.C with 10 N pretension in both strings: the tensions stay within "
            "about 10 +/- 0.013 N (Fig. 10) and the motion and powers are unchanged.",
            like=False,
            pretension=10.0,
            theta_p0=math.radians(120),
        ),
        compliant(
            "string_tube_like",
            "String-tube transmission (like configuration)",
            f"{PAPER}, Section II: the like configuration, strings wound the same way on both pulleys, "
            "so the passive joint turns in the same sense as the active one "
            "(dthetaA/dthetaP = +r1P/r1A). Same parameters as Section IV.C.",
            like=True,
            pretension=0.0,
            theta_p0=math.radians(60),
        ),
        rigid(),
    ]
    for doc, name in docs:
        path = MODELS / f"{name}.json"
        path.write_text(json.dumps(doc, indent=2) + "\n")
        print("wrote", path)


if __name__ == "__main__":
    main()
