"""Teaching with causality: check a student's strokes against SCAP, and offer the usual fixes.

- ``check_strokes``: for an exercise, a student places a causal stroke on each bond; each one is
  compared with the procedure's and a wrong one is explained by the step that forced it ("1-junction
  wA already has its flow from JA, so ...").
- ``suggest_fixes``: for a causal conflict or a storage element in derivative causality, the
  textbook remedies (a compliance between two inertias, a resistor between two sources or two
  capacitors), each as a whole new document that the editor can apply and undo.
"""

from __future__ import annotations

import copy
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

from bondstudio.model.document import ModelDocument
from bondstudio.pipeline.analysis import analyze
from bondstudio.pipeline.causality import CausalStep, Forced
from bondstudio.pipeline.graph import Graph

FREE_RULES = ("resistor", "arbitrary")


@dataclass(frozen=True)
class StrokeCheck:
    bond: str
    given: str | None
    expected: str | None
    correct: bool
    reason: str

    def to_dict(self) -> dict[str, Any]:
        return {
            "bond": self.bond,
            "given": self.given,
            "expected": self.expected,
            "correct": self.correct,
            "reason": self.reason,
        }


def _why(graph: Graph, step: CausalStep, forced: Forced) -> str:
    """One sentence: why SCAP put this bond's stroke where it did."""
    bond = graph.bonds[forced.bond]
    at = bond.to if forced.stroke == "to" else bond.from_
    via = graph.elements.get(forced.via)
    if via is None or forced.via == step.element:
        return f"{step.reason}; so the stroke of {forced.bond} is at {at}"
    kind = via.spec.causality
    if kind == "common-effort":
        rule = f"0-junction {via.id} has its effort from one bond only, and gives it to all the others"
    elif kind == "common-flow":
        rule = f"1-junction {via.id} has its flow from one bond only, and gives it to all the others"
    elif kind == "transformer":
        rule = f"{via.spec.type} {via.id} passes causality through: effort in on one port, out on the other"
    elif kind == "gyrator":
        rule = f"{via.spec.type} {via.id} turns causality round: both ports take effort, or both give it"
    else:
        rule = f"{via.spec.name} {via.id} fixes it"
    return f"step {step.index + 1}: {step.reason}; then {rule}, so the stroke of {forced.bond} is at {at}"


def check_strokes(doc: ModelDocument, strokes: Mapping[str, str | None]) -> list[StrokeCheck]:
    """Compare a student's strokes (bond id -> "from" / "to") with SCAP's, bond by bond.

    A bond whose stroke SCAP chose freely (a resistor on an algebraic loop, a bond left open) is
    right either way, and said so.
    """
    analysis = analyze(doc)
    causal = analysis.causal
    if causal is None:
        return [
            StrokeCheck(
                b.id,
                strokes.get(b.id),
                None,
                False,
                "the model is not a valid bond graph yet: " + "; ".join(d.message for d in analysis.errors),
            )
            for b in doc.bonds
        ]
    by_bond: dict[str, tuple[CausalStep, Forced]] = {}
    for step in causal.steps:
        for forced in step.bonds:
            by_bond.setdefault(forced.bond, (step, forced))
    out = []
    for bond in doc.bonds:
        given = strokes.get(bond.id)
        expected = causal.strokes.get(bond.id)
        if bond.id not in by_bond:
            out.append(
                StrokeCheck(bond.id, given, expected, False, "SCAP could not place this stroke (see the diagnostics)")
            )
            continue
        step, forced = by_bond[bond.id]
        reason = _why(causal.graph, step, forced)
        if given is None:
            out.append(StrokeCheck(bond.id, None, expected, False, f"no stroke placed; {reason}"))
        elif given == expected:
            out.append(StrokeCheck(bond.id, given, expected, True, reason))
        elif step.rule in FREE_RULES and forced.via == step.element:
            out.append(
                StrokeCheck(bond.id, given, expected, True, f"a free choice: {step.reason}; either end is right here")
            )
        else:
            wrong_at = bond.to if given == "to" else bond.from_
            out.append(StrokeCheck(bond.id, given, expected, False, f"not at {wrong_at}: {reason}"))
    return out


# --------------------------------------------------------------------------------------------
# Fixes


def _fresh(doc: dict[str, Any], base: str) -> str:
    taken = {e["id"] for e in doc["elements"]} | {b["id"] for b in doc["bonds"]} | set(doc.get("parameters", {}))
    i = 1
    while f"{base}{i}" in taken:
        i += 1
    return f"{base}{i}"


def _insert(
    doc: dict[str, Any],
    bond_id: str,
    junction: str,
    element_type: str,
    parameter: str,
    value: float,
    unit: str,
    description: str,
) -> tuple[dict[str, Any], str]:
    """Split a bond with a new junction carrying a new C or R (and a parameter for its value)."""
    out = copy.deepcopy(doc)
    bond = next(b for b in out["bonds"] if b["id"] == bond_id)
    j = _fresh(out, "J")
    out["elements"].append({"id": j, "type": junction})
    new_el = _fresh(out, element_type)
    par = _fresh(out, parameter[0].upper() + "fix")
    out["parameters"][par] = {
        "value": value,
        "unit": unit,
        "description": description,
        "min": value / 100,
        "max": value * 100,
    }
    law = {"C": "compliance", "R": "resistance"}[element_type]
    out["elements"].append({"id": new_el, "type": element_type, "parameters": {law: par}})
    b_new = _fresh(out, "b")
    tail = {k: bond[k] for k in ("from", "from_port") if k in bond}
    head = {k: bond[k] for k in ("to", "to_port") if k in bond}
    bond.clear()
    bond.update({"id": bond_id, **tail, "to": j})
    out["bonds"].append({"id": b_new, "from": j, **head})
    out["bonds"].append({"id": _fresh(out, "b"), "from": j, "to": new_el})
    return out, new_el


def suggest_fixes(doc: ModelDocument) -> list[dict[str, Any]]:
    """Remedies for the causal problems of a model: each with a label, what it does, the
    diagnostic it answers and the fixed document (which is checked to be free of that problem)."""
    analysis = analyze(doc)
    if analysis.causal is None:
        return []
    data = doc.to_json_dict()
    fixes = []
    for d in analysis.diagnostics:
        if d.code == "derivative-causality" and d.elements:
            storage = d.elements[0]
            el = analysis.causal.graph.elements.get(storage)
            if el is None or not d.bonds:
                continue
            if el.spec.type == "I":
                fixed, new = _insert(
                    data,
                    d.bonds[0],
                    "0",
                    "C",
                    "compliance",
                    1e-3,
                    "flow*time/effort",
                    f"compliance added so that {storage} gets a state of its own",
                )
                label = f"Add a compliance before {storage}"
                what = f"a 0-junction with C: {new} on bond {d.bonds[0]}: {storage} moves on its own, joined through a spring"
            else:
                fixed, new = _insert(
                    data,
                    d.bonds[0],
                    "1",
                    "R",
                    "resistance",
                    1.0,
                    "effort/flow",
                    f"resistor added so that {storage} gets a state of its own",
                )
                label = f"Add a resistor before {storage}"
                what = f"a 1-junction with R: {new} on bond {d.bonds[0]}: {storage} fills through a resistance"
            fixes.append({"label": label, "description": what, "diagnostic": d.to_dict(), "model": fixed})
        elif d.code == "causal-conflict" and d.bonds:
            bond = d.bonds[0]
            if "effort" in d.message:  # two efforts meet: a resistor in series lets them differ
                fixed, new = _insert(
                    data,
                    bond,
                    "1",
                    "R",
                    "resistance",
                    1.0,
                    "effort/flow",
                    f"resistor between the efforts that met at bond {bond}",
                )
            else:  # two flows meet: a compliance in parallel lets them differ
                fixed, new = _insert(
                    data,
                    bond,
                    "0",
                    "C",
                    "compliance",
                    1e-3,
                    "flow*time/effort",
                    f"compliance between the flows that met at bond {bond}",
                )
            fixes.append(
                {
                    "label": f"Insert {new} on bond {bond}",
                    "description": d.hint or "",
                    "diagnostic": d.to_dict(),
                    "model": fixed,
                }
            )
    for fix in fixes:
        after = analyze(ModelDocument.model_validate(fix["model"]))
        code = fix["diagnostic"]["code"]
        culprit = set(fix["diagnostic"]["elements"][:1])
        fix["resolves"] = after.causal is not None and not any(
            x.code == code and set(x.elements) & culprit for x in after.diagnostics
        )
    return fixes
