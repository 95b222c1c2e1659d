"""Writes the active-prosthesis and multi-joint models of the paper (Section VI, Fig. 13) into models/.

- active_prosthesis.json: Fig. 13, one active joint driving one passive joint through the
  intermediate (PD) subsystem, with the NCTF feeding back only alpha of the passive effort;
- multi_active_one_passive.json: three active joints (I3, M3, R3) driving T1, the passive
  1-junction summing the efforts (last paragraph of Section VI);
- grasp_like_I2_T1.json: the like string-tube transmission I2 -> T1 for grasping, with a designed
  pulley ratio r1P/r1A = 1.5 (eq. 3: dthetaA/dthetaP = r1P/r1A);
- string_tube_unlike_coulomb.json: the Section IV.C model with Coulomb plus viscous bearing
  friction (eq. 14, smoothed with tanh so that the integrator stays efficient).

Run: python tools/make_active_models.py
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import make_paper_models as paper
from modelkit import PAPER, par

MODELS = Path(__file__).resolve().parent.parent / "models"
SIM = {"t_end": 2.0, "points": 401, "method": "LSODA", "rtol": 1e-8, "atol": 1e-12}


def active_joint(name: str, torque: str) -> tuple[list[dict], list[dict]]:
    """Se: tau -> 1-junction (I, R) of one active natural joint, and its NCTF to the intermediate 0-junction."""
    j = f"w{name}"
    elements = [
        {
            "id": f"tau{name}",
            "type": "Se",
            "parameters": {"effort": torque},
            "description": f"natural finger torque at {name}",
        },
        {"id": j, "type": "1", "label": f"omega{name}", "description": f"active joint {name}: angular velocity"},
        {"id": f"J{name}", "type": "I", "parameters": {"inertance": "JA"}, "initial": 0.0},
        {"id": f"Rj{name}", "type": "R", "label": "RjointA", "parameters": {"resistance": "RjointA"}},
        {
            "id": f"NC{name}",
            "type": "NCTF",
            "parameters": {"modulus": 1.0, "alpha": "alpha"},
            "description": f"passes the motion of {name} on, feeds back alpha of the passive effort",
        },
        {
            "id": f"tauP{name}",
            "type": "0",
            "label": f"tauP{name}",
            "description": f"effort of the PD coupling of {name}",
        },
        {"id": f"e{name}", "type": "1", "label": f"epsilon{name}", "description": f"rate of the angle error of {name}"},
        {
            "id": f"KP{name}",
            "type": "C",
            "parameters": {"stiffness": "KP"},
            "initial": 0.0,
            "description": "proportional part: effort KP epsilon",
        },
        {
            "id": f"KD{name}",
            "type": "R",
            "parameters": {"resistance": "KD"},
            "description": "derivative part: effort KD depsilon/dt",
        },
    ]
    bonds = [
        {"id": f"{name}_b1", "from": f"tau{name}", "to": j},
        {"id": f"{name}_b2", "from": j, "to": f"J{name}"},
        {"id": f"{name}_b3", "from": j, "to": f"Rj{name}"},
        {"id": f"{name}_b4", "from": j, "to": f"NC{name}", "to_port": "p1"},
        {"id": f"{name}_b5", "from": f"NC{name}", "from_port": "p2", "to": f"tauP{name}"},
        {"id": f"{name}_b6", "from": f"tauP{name}", "to": f"e{name}"},
        {"id": f"{name}_b7", "from": f"e{name}", "to": f"KP{name}"},
        {"id": f"{name}_b8", "from": f"e{name}", "to": f"KD{name}"},
        {"id": f"{name}_b9", "from": f"tauP{name}", "to": "wP"},
    ]
    return elements, bonds


def passive_joint() -> tuple[list[dict], list[dict]]:
    return (
        [
            {"id": "wP", "type": "1", "label": "omegaP", "description": "passive joint: sums the efforts on it"},
            {"id": "JP", "type": "I", "parameters": {"inertance": "JP"}, "initial": 0.0},
            {"id": "RjP", "type": "R", "label": "RjointP", "parameters": {"resistance": "RjointP"}},
        ],
        [{"id": "bP1", "from": "wP", "to": "JP"}, {"id": "bP2", "from": "wP", "to": "RjP"}],
    )


def common_parameters() -> dict:
    return {
        "JA": par(1e-5, "kg m^2", "inertia of an active link", 2e-6, 5e-5),
        "JP": par(1.2e-5, "kg m^2", "inertia of the passive link", 2e-6, 5e-5),
        "RjointA": par(1e-4, "N m s", "bearing resistance of an active joint", 1e-5, 1e-3),
        "RjointP": par(1e-4, "N m s", "bearing resistance of the passive joint", 1e-5, 1e-3),
        "KP": par(20.0, "N m/rad", "proportional gain (the string-tube pair gives 2 Ks r^2 = 20)", 0.5, 100.0),
        "KD": par(0.02, "N m s/rad", "derivative gain (the string-tube pair gives 2 Rs r^2 = 0.02)", 0.0, 0.2),
        "alpha": par(0.2, "-", "fraction of the passive effort felt by the active joint", 0.0, 1.0),
        "tau0": par(0.0005, "N m", "amplitude of the active finger torque", 0.0, 0.002),
        "thetaA0": par(math.radians(60), "rad", "initial angle of the active joint (60 degrees)"),
        "thetaP0": par(math.radians(60), "rad", "initial angle of the passive joint (60 degrees)"),
    }


def active_prosthesis() -> dict:
    ea, ba = active_joint("A", "tau0*sin(pi*t)")
    ep, bp = passive_joint()
    return {
        "format": "bondstudio-model",
        "version": 2,
        "name": "Active prosthesis (Fig. 13)",
        "description": (
            f"{PAPER}, Section VI and Fig. 13. The active subsystem (tauA, JA, RjointA) drives the passive "
            "subsystem (JP, RjointP) through the intermediate subsystem: a 1-junction of the angle error "
            "rate with C: KP and R: KD, so the passive joint gets the PD effort tauP = KP eps + KD deps/dt "
            "(eq. 31). The NCTF passes the active motion on but feeds back only tau_ref = alpha tauP: a weak "
            "natural finger drives a joint it could not drive alone, an external source (P_ext) supplies "
            "the rest of the power. With alpha = 1 the NCTF is a plain transformer and the device is passive."
        ),
        "parameters": common_parameters(),
        "elements": ea + ep,
        "bonds": ba + bp,
        "observers": [
            {
                "name": "thetaA",
                "integrand": "wA.f",
                "initial": "thetaA0",
                "unit": "rad",
                "description": "active joint angle",
            },
            {
                "name": "thetaP",
                "integrand": "wP.f",
                "initial": "thetaP0",
                "unit": "rad",
                "description": "passive joint angle",
            },
        ],
        "outputs": {
            "tauP": {
                "expression": "tauPA.e",
                "unit": "N m",
                "description": "effort on the passive joint (KP eps + KD deps/dt)",
            },
            "tau_ref": {
                "expression": "A_b4.e",
                "unit": "N m",
                "description": "effort felt by the active joint (alpha tauP)",
            },
            "eps": {
                "expression": "KPA.q",
                "unit": "rad",
                "description": "angle error thetaA - thetaP (from its start)",
            },
            "omegaA": {"expression": "wA.f", "unit": "rad/s", "description": "active joint angular velocity"},
            "omegaP": {"expression": "wP.f", "unit": "rad/s", "description": "passive joint angular velocity"},
            "P_in": {"expression": "tauA.e*tauA.f", "unit": "W", "description": "power of the natural finger"},
            "P_ext": {
                "expression": "A_b5.e*A_b5.f - A_b4.e*A_b4.f",
                "unit": "W",
                "description": "power supplied by the external source through the NCTF",
            },
        },
        "simulation": SIM,
        "plots": [
            {"title": "Joint angles", "signals": ["thetaA", "thetaP"], "figure": "Fig. 13"},
            {"title": "Efforts: passive effort and what the finger feels", "signals": ["tauP", "tau_ref"]},
            {"title": "Power: finger and external source", "signals": ["P_in", "P_ext"]},
        ],
        "layout": {
            "elements": {
                "tauA": {"x": 0, "y": 200},
                "wA": {"x": 150, "y": 200},
                "JA": {"x": 230, "y": 340},
                "RjA": {"x": 40, "y": 340},
                "NCA": {"x": 300, "y": 200},
                "tauPA": {"x": 450, "y": 200},
                "eA": {"x": 450, "y": 60},
                "KPA": {"x": 380, "y": -60},
                "KDA": {"x": 520, "y": -60},
                "wP": {"x": 620, "y": 200},
                "JP": {"x": 540, "y": 340},
                "RjP": {"x": 720, "y": 340},
            }
        },
    }


def multi_active() -> dict:
    joints = [("I3", "tau0*sin(pi*t)"), ("M3", "0.8*tau0*sin(pi*t)"), ("R3", "0.6*tau0*sin(pi*t - 0.3)")]
    elements, bonds = [], []
    for name, torque in joints:
        e, b = active_joint(name, torque)
        elements += e
        bonds += b
    ep, bp = passive_joint()
    observers = [
        {
            "name": f"theta{n}",
            "integrand": f"w{n}.f",
            "initial": "thetaA0",
            "unit": "rad",
            "description": f"angle of {n}",
        }
        for n, _ in joints
    ] + [
        {
            "name": "thetaT1",
            "integrand": "wP.f",
            "initial": "thetaP0",
            "unit": "rad",
            "description": "angle of the passive T1",
        }
    ]
    outputs = {
        f"tauP{n}": {"expression": f"tauP{n}.e", "unit": "N m", "description": f"effort of {n} on T1"}
        for n, _ in joints
    }
    outputs["tauP"] = {
        "expression": " + ".join(f"tauP{n}.e" for n, _ in joints),
        "unit": "N m",
        "description": "resultant effort on T1 (the passive 1-junction sums them)",
    }
    pars = common_parameters()
    pars["KP"]["value"] = 10.0
    pars["KD"]["value"] = 0.01
    pars["tau0"]["value"] = 0.0002  # three fingers together: keep the thumb within its range
    return {
        "format": "bondstudio-model",
        "version": 2,
        "name": "Three active joints (I3, M3, R3) driving T1",
        "description": (
            f"{PAPER}, end of Section VI: several active natural joints drive one passive joint. Each active "
            "joint feeds its motion into its own intermediate (PD) subsystem; the 1-junction of the passive "
            "joint T1 sums their efforts, so T1 moves with the resultant (like configuration, handwriting: "
            "I3, M3, R3 -> T1 in Table I)."
        ),
        "parameters": pars,
        "elements": elements + ep,
        "bonds": bonds + bp,
        "observers": observers,
        "outputs": outputs,
        "simulation": SIM,
        "plots": [
            {"title": "Joint angles", "signals": ["thetaI3", "thetaM3", "thetaR3", "thetaT1"]},
            {"title": "Efforts on T1", "signals": ["tauPI3", "tauPM3", "tauPR3", "tauP"]},
        ],
        "layout": {},
    }


def grasp_like() -> dict:
    """The like string-tube transmission I2 -> T1 with r1P/r1A = r2P/r2A = 1.5."""
    doc, _ = paper.compliant(
        "grasp_like_I2_T1",
        "Grasping: I2 -> T1 string-tube transmission (like, ratio 1.5)",
        f"{PAPER}, Section II and Table I (grasping: I2 drives T1, like configuration). The passive pulleys "
        "are 1.5 times the active ones, so by eq. 3 dthetaA/dthetaP = r1P/r1A = 1.5: the thumb turns "
        "two thirds as far as the index MCP joint and with 1.5 times the torque. 5 N pretension keeps "
        "both strings taut.",
        like=True,
        pretension=5.0,
        theta_p0=math.radians(30),
        stop=False,  # its passive joint is T1, not T3: T3's range is not T1's
    )
    for k in ("r1P", "r2P"):
        doc["parameters"][k]["value"] = 0.015
    doc["parameters"]["thetaA0"] = par(math.radians(20), "rad", "initial angle of I2 (20 degrees)")
    doc["parameters"]["thetaP0"] = par(math.radians(30), "rad", "initial angle of T1 (30 degrees)")
    doc["parameters"]["JA"] = par(3e-5, "kg m^2", "inertia of the index proximal link about I2", 5e-6, 1e-4)
    doc["parameters"]["JP"] = par(4e-5, "kg m^2", "inertia of the thumb metacarpal about T1", 5e-6, 1e-4)
    doc["outputs"]["ratio"] = {
        "expression": "(thetaA - thetaA0)/(thetaP - thetaP0) if abs(thetaP - thetaP0) > 1e-6 else r1P/r1A",
        "unit": "-",
        "description": "motion ratio (thetaA - thetaA0)/(thetaP - thetaP0); eq. 3 says r1P/r1A",
    }
    doc["plots"].append({"title": "Motion ratio", "signals": ["ratio"], "figure": "eq. 3"})
    return doc


def coulomb() -> dict:
    doc, _ = paper.compliant(
        "string_tube_unlike_coulomb",
        "String-tube transmission I3 -> T3 with Coulomb bearing friction",
        f"{PAPER}, eq. 14 in its nonlinear form: each bearing has viscous plus Coulomb friction, "
        "e = Rjoint w + Tc tanh(w / w_s); the tanh smooths the sign function over w_s so that the "
        "integrator stays efficient. The joints stick while the torque is below the friction level.",
        like=False,
        pretension=0.0,
        theta_p0=math.radians(120),
    )
    doc["parameters"]["Tc"] = par(1e-4, "N m", "Coulomb friction torque of each bearing", 0.0, 5e-4)
    doc["parameters"]["w_s"] = par(1e-3, "rad/s", "smoothing speed of the Coulomb law")
    for el in doc["elements"]:
        if el["id"] in ("RjA", "RjP"):
            r = "RjointA" if el["id"] == "RjA" else "RjointP"
            el["parameters"] = {"effort_law": f"{r}*f + Tc*tanh(f/w_s)"}
    return doc


def main() -> None:
    for name, doc in [
        ("active_prosthesis", active_prosthesis()),
        ("multi_active_one_passive", multi_active()),
        ("grasp_like_I2_T1", grasp_like()),
        ("string_tube_unlike_coulomb", coulomb()),
    ]:
        path = MODELS / f"{name}.json"
        path.write_text(json.dumps(doc, indent=2) + "\n")
        print("wrote", path)


if __name__ == "__main__":
    main()
