"""Teaching with causality: check a student's strokes against SCAP, and offer the usual fixes.

- ``check_strokes``: for an exercise, a student places a causal stroke on each bond; any complete,
  consistent assignment that honours the preferences is right (not only SCAP's), and a wrong stroke
  is explained by the student's own strokes ("you gave 1-junction wA its flow from b2, so ...").
- ``suggest_fixes``: for a causal conflict or a storage element in derivative causality, the
  textbook remedies (a compliance between two inertias, a resistor between two sources or two
  capacitors), each as a whole new document that the editor can apply and undo.
"""

from __future__ import annotations

import copy
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any, Literal

from bondstudio.model.document import ModelDocument
from bondstudio.pipeline.analysis import analyze
from bondstudio.pipeline.causal_choices import Completion, completes, hand_fixed, preferred_stroke, search
from bondstudio.pipeline.causality import CausalGraph, _Assigner
from bondstudio.pipeline.graph import End, Graph, GraphElement
from bondstudio.pipeline.laws import laws_of

Status = Literal["correct", "wrong", "open"]


@dataclass(frozen=True)
class StrokeCheck:
    bond: str
    given: str | None
    #: The stroke the student's other strokes and the rules call for here (None: either end).
    expected: str | None
    correct: bool
    reason: str
    #: "correct" (consistent with the student's other strokes and the rules), "wrong", or "open"
    #: (no stroke placed yet).
    status: Status = "correct"

    def to_dict(self) -> dict[str, Any]:
        return {
            "bond": self.bond,
            "given": self.given,
            "expected": self.expected,
            "correct": self.correct,
            "reason": self.reason,
            "status": self.status,
        }


def _other(end: End) -> End:
    return "to" if end == "from" else "from"


class _Student:
    """The student's accepted strokes propagated through the rules, each forced stroke traced to
    the student's stroke (or the source, or the choice fixed by hand) it follows from."""

    def __init__(self, graph: Graph, accepted: dict[str, End]):
        self.g = graph
        self.mine = accepted
        s = _Assigner(graph)
        s.placed = {el.id for el in graph.elements.values() if el.spec.category == "source"}
        self.root: dict[str, str] = {}  # bond -> what started the step that stroked it
        self.via: dict[str, str | None] = {}
        self.ok = True
        for el in graph.elements.values():
            if el.spec.category == "source":
                a = el.bond
                receives = laws_of(el).receives_effort is True
                self._put(s, a.bond, a.end if receives else _other(a.end), f"{el.spec.type} {el.id}", el)
        chosen: dict[str, End] = {**hand_fixed(graph), **accepted}
        for bond_id, stroke in chosen.items():
            by = f"your stroke on {bond_id}" if bond_id in accepted else f"the stroke fixed by hand on {bond_id}"
            self._put(s, bond_id, stroke, by, None)
        self.s = s

    def _put(self, s: _Assigner, bond_id: str, stroke: End, by: str, el: GraphElement | None) -> None:
        if s.strokes[bond_id] is not None:
            self.ok = self.ok and s.strokes[bond_id] == stroke
            return
        bond = self.g.bonds[bond_id]
        a = next(x for x in self.g.elements[bond.to].attachments if x.bond == bond_id)
        if not s.choose("arbitrary", el, a, stroke == "to", by):
            self.ok = False
            return
        for f in s.steps[-1].bonds:
            self.root[f.bond] = by
            self.via[f.bond] = None if f.bond == bond_id else f.via

    def why(self, bond_id: str) -> str:
        """Why the accepted strokes put ``bond_id``'s stroke where they do, in the student's terms."""
        s, g = self.s, self.g
        stroke = s.strokes[bond_id]
        assert stroke is not None
        bond = g.bonds[bond_id]
        at = bond.to if stroke == "to" else bond.from_
        via_id = self.via.get(bond_id)
        root = self.root.get(bond_id, "the rules")
        if via_id is None:
            return f"{root} puts the stroke of {bond_id} at {at}"
        via = g.elements[via_id]
        kind = via.spec.causality
        strokes = s.strokes
        if kind in ("common-effort", "common-flow"):
            effort = kind == "common-effort"
            var = "effort" if effort else "flow"
            # the strong bond brings the common variable: the junction receives effort on it at a
            # 0-junction, flow (it gives effort) at a 1-junction
            strong = [
                a.bond
                for a in via.attachments
                if strokes[a.bond] is not None and (strokes[a.bond] == a.end) == effort and a.bond != bond_id
            ]
            if strong:
                src = strong[0]
                far = g.other_end(src, via.id)
                if src in self.mine:
                    given = f"you gave {via.title} its {var} from {src} ({far})"
                else:
                    given = f"{via.title} has its {var} from {src} ({far}; following from {self.root.get(src, 'the rules')})"
                return f"{given}, so {bond_id} must take its {var} from {via.id}: its stroke belongs at {at}"
            others = [a.bond for a in via.attachments if a.bond != bond_id]
            return (
                f"every other bond of {via.title} ({', '.join(others)}) takes its {var} from it, so {bond_id} "
                f"must bring the {var}: its stroke belongs at {at}"
            )
        if kind in ("transformer", "gyrator"):
            other = next(a.bond for a in via.attachments if a.bond != bond_id)
            mine = "your stroke" if other in self.mine else "the stroke"
            turn = "passes causality through" if kind == "transformer" else "turns causality round"
            return f"{via.spec.type} {via.id} {turn}: from {mine} on {other}, the stroke of {bond_id} belongs at {at}"
        return f"{via.title} fixes it ({root}): the stroke of {bond_id} belongs at {at}"


def _scap_order(causal: CausalGraph) -> list[str]:
    """Bonds in the order SCAP strokes them: a stroke is checked after those it follows from."""
    order = [f.bond for step in causal.steps for f in step.bonds]
    return list(dict.fromkeys([*order, *causal.graph.bonds]))


def _derivative_storage(graph: Graph, strokes: Mapping[str, End | None]) -> list[str]:
    return [
        el.id
        for el in graph.elements.values()
        if el.spec.category == "storage"
        and strokes.get(el.bond.bond) is not None
        and strokes[el.bond.bond] != preferred_stroke(el)
    ]


def _refusal(graph: Graph, accepted: dict[str, End], bond_id: str, given: End, best: tuple[int, int] | None) -> str:
    """Why a stroke does not fit the student's accepted strokes, in terms of those strokes."""
    bond = graph.bonds[bond_id]
    wrong_at = bond.to if given == "to" else bond.from_
    before = _Student(graph, accepted)
    if before.s.strokes[bond_id] is not None and before.s.strokes[bond_id] != given:
        return f"not at {wrong_at}: {before.why(bond_id)}"
    after = _Student(graph, {**accepted, bond_id: given})
    if not after.ok:
        conflict = after.s.last_conflict.message if hasattr(after.s, "last_conflict") else "a causal conflict"
        return f"not at {wrong_at}: with your other strokes it leads to a causal conflict ({conflict})"
    if best is not None and completes(graph, {**accepted, bond_id: given}, None):
        derivative = [
            e
            for e in _derivative_storage(graph, after.s.strokes)
            if e not in _derivative_storage(graph, before.s.strokes)
        ]
        some = (
            "every storage element in its preferred causality"
            if best[0] == 0
            else f"only {best[0]} storage element(s) in derivative causality"
        )
        if derivative:
            return (
                f"not at {wrong_at}: it puts {', '.join(derivative)} in derivative causality, but an assignment "
                f"with {some} exists (integral causality is preferred)"
            )
        return (
            f"not at {wrong_at}: it is consistent, but every completion of it leaves more storage elements "
            f"out of their preferred causality (or strokes off their preferred end) than an assignment with {some}"
        )
    return f"not at {wrong_at}: with your other strokes no valid assignment puts it there (a causal conflict follows)"


def check_strokes(doc: ModelDocument, strokes: Mapping[str, str | None]) -> list[StrokeCheck]:
    """Check a student's strokes (bond id -> "from" / "to"), bond by bond.

    Any complete, consistent assignment that honours the preferences (integral causality, and any
    set by hand in the document) is all correct, whichever free choices it makes. Each stroke is
    checked, in the order SCAP would place it, against the student's strokes accepted so far plus
    the rules: it is correct when they can still be completed into such an assignment; a wrong one
    is explained by the student's own strokes ("you gave 0-junction J its effort from b3, so b5
    must ..."). A bond with no stroke is open: what the accepted strokes force there, if anything.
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
                "wrong",
            )
            for b in doc.bonds
        ]
    graph = causal.graph
    found = search(graph, limit=1)
    best = found.best_cost
    accepted: dict[str, End] = {}
    verdict: dict[str, StrokeCheck] = {}
    completion = Completion(graph, best)
    for bond_id in _scap_order(causal):
        given = strokes.get(bond_id)
        if given not in ("from", "to"):
            continue
        stroke: End = "to" if given == "to" else "from"
        if best is not None and completion.fits(bond_id, stroke):
            accepted[bond_id] = stroke
            completion.accept(bond_id, stroke)
            continue
        reason = _refusal(graph, accepted, bond_id, stroke, best)
        if best is None:
            reason = "no valid assignment exists (see the diagnostics): " + reason
        verdict[bond_id] = StrokeCheck(bond_id, given, _other(stroke), False, reason, "wrong")
    student = _Student(graph, accepted)
    complete = len(accepted) == len(graph.bonds)
    right = "right: your strokes make a complete, valid assignment"
    if complete and (not found.complete or _several(graph)):
        right += " (one of several: the graph has a free choice)"
    out = []
    for bond in doc.bonds:
        if bond.id in verdict:
            out.append(verdict[bond.id])
            continue
        if bond.id not in graph.bonds:
            out.append(
                StrokeCheck(bond.id, strokes.get(bond.id), None, False, "not a bond of the flattened graph", "wrong")
            )
            continue
        given = strokes.get(bond.id)
        forced = student.s.strokes.get(bond.id)
        if given in ("from", "to"):
            reason = right if complete else "consistent with your other strokes and the rules"
            out.append(StrokeCheck(bond.id, given, given, True, reason, "correct"))
        elif forced is not None and bond.id not in accepted:
            out.append(StrokeCheck(bond.id, None, forced, False, f"no stroke placed; {student.why(bond.id)}", "open"))
        else:
            out.append(
                StrokeCheck(
                    bond.id,
                    None,
                    None,
                    False,
                    "no stroke placed; your strokes so far leave it free (a choice still to make)",
                    "open",
                )
            )
    return out


def _several(graph: Graph) -> bool:
    return len(search(graph, limit=2).assignments) > 1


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
