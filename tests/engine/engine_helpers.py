"""Small builders for model documents used by the engine tests.

A test writes the graph it means, e.g.::

    doc = model(
        [el("E", "Se", effort="V"), el("J", "1"), el("R", "R", resistance="R"), el("C", "C", compliance="C", initial="q0")],
        [bond("b1", "E", "J"), bond("b2", "J", "R"), bond("b3", "J", "C")],
        parameters={"V": 1.0, "R": 2.0, "C": 0.5, "q0": 0.0},
    )

and gets a validated ``ModelDocument`` (or the raw dict with ``raw=True``).
"""

from __future__ import annotations

import copy
import json
import threading
from pathlib import Path
from typing import Any

import bondstudio as bs

REPO = Path(__file__).resolve().parents[2]
MODELS = REPO / "models"
FIXTURES = REPO / "tests" / "fixtures"


def el(id: str, type: str, initial: Any = None, label: str | None = None, **parameters: Any) -> dict:
    d: dict[str, Any] = {"id": id, "type": type}
    if parameters:
        d["parameters"] = parameters
    if initial is not None:
        d["initial"] = initial
    if label is not None:
        d["label"] = label
    return d


def bond(id: str, frm: str, to: str, from_port: str | None = None, to_port: str | None = None) -> dict:
    d: dict[str, Any] = {"id": id, "from": frm, "to": to}
    if from_port:
        d["from_port"] = from_port
    if to_port:
        d["to_port"] = to_port
    return d


def model(
    elements: list[dict],
    bonds: list[dict],
    parameters: dict[str, Any] | None = None,
    observers: list[dict] | None = None,
    outputs: dict[str, str] | None = None,
    simulation: dict[str, Any] | None = None,
    name: str = "test model",
    raw: bool = False,
):
    data: dict[str, Any] = {
        "format": "bondstudio-model",
        "version": 1,
        "name": name,
        "parameters": {k: {"value": v} for k, v in (parameters or {}).items()},
        "elements": copy.deepcopy(elements),
        "bonds": copy.deepcopy(bonds),
        "observers": copy.deepcopy(observers or []),
        "outputs": {k: {"expression": v} for k, v in (outputs or {}).items()},
    }
    if simulation:
        data["simulation"] = simulation
    return data if raw else bs.parse_document(data)


def paper_data(name: str) -> dict:
    """The raw JSON data of a library model, e.g. ``paper_data("string_tube_unlike")``."""
    return json.loads((MODELS / f"{name}.json").read_text())


def paper(name: str):
    return bs.load_document(MODELS / f"{name}.json")


def strokes(doc) -> dict[str, str]:
    """Bond id -> end bearing the causal stroke."""
    return bs.analyze(doc).causality


def diagnostics(doc, code: str | None = None):
    a = bs.analyze(doc)
    return [d for d in a.diagnostics if code is None or d.code == code]


# ---- textbook models -------------------------------------------------------------------------


def rc(R: float = 2.0, C: float = 0.5, q0: float = 1.0, V: float | str = 0.0, **sim):
    """Se(V) -> 1 -> R, C: series RC; with V = 0 the capacitor discharges through R."""
    return model(
        [
            el("E", "Se", effort="V"),
            el("J", "1"),
            el("R1", "R", resistance="R"),
            el("C1", "C", compliance="C", initial="q0"),
        ],
        [bond("b1", "E", "J"), bond("b2", "J", "R1"), bond("b3", "J", "C1")],
        parameters={"V": V, "R": R, "C": C, "q0": q0},
        simulation=sim or None,
    )


def rlc(
    R: float = 0.5,
    L: float = 1.0,
    C: float = 0.25,
    q0: float = 1.0,
    p0: float = 0.0,
    V: float = 0.0,
    effort: str = "V",
    **sim,
):
    """Series RLC: Se -> 1 -> R, I, C."""
    return model(
        [
            el("E", "Se", effort=effort),
            el("J", "1"),
            el("R1", "R", resistance="R"),
            el("L1", "I", inertance="L", initial="p0"),
            el("C1", "C", compliance="C", initial="q0"),
        ],
        [bond("b1", "E", "J"), bond("b2", "J", "R1"), bond("b3", "J", "L1"), bond("b4", "J", "C1")],
        parameters={"V": V, "R": R, "L": L, "C": C, "q0": q0, "p0": p0},
        outputs={"i": "J.f", "vC": "C1.e"},
        simulation=sim or None,
    )


def oscillator(m: float = 1.0, k: float = 4.0, b: float = 0.0, x0: float = 0.1, v0: float = 0.0, **sim):
    """Mass-spring-damper on one 1-junction (free vibration): I, C, R."""
    return model(
        [
            el("J", "1"),
            el("M", "I", inertance="m", initial="m*v0"),
            el("K", "C", stiffness="k", initial="x0"),
            el("B", "R", resistance="b"),
        ],
        [bond("b1", "J", "M"), bond("b2", "J", "K"), bond("b3", "J", "B")],
        parameters={"m": m, "k": k, "b": b, "x0": x0, "v0": v0},
        outputs={"x": "K.q", "v": "J.f"},
        simulation=sim or None,
    )


def dc_motor(
    V: float = 12.0, Ra: float = 1.0, La: float = 0.5, K: float = 0.1, J: float = 0.01, B: float = 0.001, **sim
):
    """Voltage source -> armature (Ra, La) -> GY (motor constant K) -> rotor (J, bearing B)."""
    return model(
        [
            el("V", "Se", effort="V"),
            el("je", "1"),
            el("Ra", "R", resistance="Ra"),
            el("La", "I", inertance="La"),
            el("GY1", "GY", modulus="K"),
            el("jm", "1"),
            el("J", "I", inertance="J"),
            el("B", "R", resistance="B"),
        ],
        [
            bond("b1", "V", "je"),
            bond("b2", "je", "Ra"),
            bond("b3", "je", "La"),
            bond("b4", "je", "GY1", to_port="p1"),
            bond("b5", "GY1", "jm", from_port="p2"),
            bond("b6", "jm", "J"),
            bond("b7", "jm", "B"),
        ],
        parameters={"V": V, "Ra": Ra, "La": La, "K": K, "J": J, "B": B},
        outputs={"current": "je.f", "speed": "jm.f", "torque": "b5.e"},
        simulation=sim or None,
    )


def chain(n: int):
    """Se -> mass 1 -> spring -> mass 2 -> ... -> mass n, each mass with a damper to ground."""
    elements = [el("F", "Se", effort="F0")]
    bonds = [bond("bF", "F", "v1")]
    for i in range(1, n + 1):
        elements += [el(f"v{i}", "1"), el(f"m{i}", "I", inertance="m"), el(f"d{i}", "R", resistance="c")]
        bonds += [bond(f"bm{i}", f"v{i}", f"m{i}"), bond(f"bd{i}", f"v{i}", f"d{i}")]
        if i < n:
            elements += [el(f"s{i}", "0"), el(f"k{i}", "C", stiffness="k")]
            bonds += [
                bond(f"ba{i}", f"v{i}", f"s{i}"),
                bond(f"bk{i}", f"s{i}", f"k{i}"),
                bond(f"bb{i}", f"s{i}", f"v{i + 1}"),
            ]
    return model(elements, bonds, parameters={"F0": 1.0, "m": 1.0, "c": 0.1, "k": 10.0})


def two_capacitors():
    return model(
        [
            el("E", "Se", effort="V"),
            el("J1", "1"),
            el("R1", "R", resistance="R"),
            el("J0", "0"),
            el("C1", "C", compliance="C1", initial="q1"),
            el("C2", "C", compliance="C2", initial="q2"),
        ],
        [
            bond("b1", "E", "J1"),
            bond("b2", "J1", "R1"),
            bond("b3", "J1", "J0"),
            bond("b4", "J0", "C1"),
            bond("b5", "J0", "C2"),
        ],
        parameters={"V": 1.0, "R": 2.0, "C1": 0.5, "C2": 1.5, "q1": 0.0, "q2": 0.0},
        outputs={"u": "J0.e"},
    )


def resistor_loop(r1_law: str | None = None, parameters: dict | None = None):
    """Se -> 1 (R1) -> 0 (R2) -> 1 (R3, C): no storage between R1 and R2 -> algebraic loop.

    ``r1_law``: R1's effort law in f instead of its resistance (a nonlinear loop);
    ``parameters`` replace the linear loop's.
    """
    r1 = el("R1", "R", effort_law=r1_law) if r1_law else el("R1", "R", resistance="R1")
    return model(
        [
            el("E", "Se", effort="V"),
            el("J1", "1"),
            r1,
            el("J0", "0"),
            el("R2", "R", resistance="R2"),
            el("J2", "1"),
            el("R3", "R", resistance="R3"),
            el("C1", "C", compliance="C", initial=0.0),
        ],
        [
            bond("b1", "E", "J1"),
            bond("b2", "J1", "R1"),
            bond("b3", "J1", "J0"),
            bond("b4", "J0", "R2"),
            bond("b5", "J0", "J2"),
            bond("b6", "J2", "R3"),
            bond("b7", "J2", "C1"),
        ],
        parameters=parameters or {"V": 1.0, "R1": 1.0, "R2": 2.0, "R3": 3.0, "C": 0.5},
        outputs={"i": "J1.f", "u": "J0.e"},
    )


def resistive_network():
    """Se (V sin t) -> 1 (R1) -> 0 (R2 || R3): no storage at all; i = V sin t / (R1 + R2 || R3)."""
    return model(
        [
            el("E", "Se", effort="V*sin(t)"),
            el("J1", "1"),
            el("R1", "R", resistance="R1"),
            el("J0", "0"),
            el("R2", "R", resistance="R2"),
            el("R3", "R", resistance="R3"),
        ],
        [
            bond("b1", "E", "J1"),
            bond("b2", "J1", "R1"),
            bond("b3", "J1", "J0"),
            bond("b4", "J0", "R2"),
            bond("b5", "J0", "R3"),
        ],
        parameters={"V": 2.0, "R1": 1.0, "R2": 2.0, "R3": 6.0},
        outputs={"i": "J1.f"},
    )


def cancel_at_first_switch_after(monkeypatch, t_after: float) -> threading.Event:
    """A cancel flag that the stepping loop raises at the first switch after ``t_after``, so a
    run stops at a point that does not depend on the machine's speed (clear it before each run)."""
    from bondstudio.solving import events

    flip = events._flip  # noqa: SLF001
    cancel = threading.Event()

    def flip_then_stop(held, k, t, out, recent, t_end):
        chatters = flip(held, k, t, out, recent, t_end)
        if t > t_after:
            cancel.set()
        return chatters

    monkeypatch.setattr(events, "_flip", flip_then_stop)
    return cancel
