"""Causality: the sequential causality assignment procedure (SCAP) on a validated graph.

Order: fixed causality of sources first, then the strokes and storage causalities fixed by hand
(the document's ``causality`` of a bond or a storage element), then each storage element's preferred
causality (integral unless the document prefers derivative; the other where it is impossible), then
the strokes preferred by hand, then resistors whose causality is still open (each one marks an
algebraic loop), then any bond still open. After every choice the consequences are propagated
through junctions and two-ports. Each choice is recorded as a step with the bonds it forced and why,
so the editor can replay the procedure.

Causality is reported per bond as the end that bears the causal stroke: the element at that end
receives the effort and returns the flow.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from itertools import combinations
from typing import Literal

from bondstudio.core.budget import checkpoint
from bondstudio.core.diagnostics import Diagnostic
from bondstudio.pipeline.graph import Attachment, End, Graph, GraphElement
from bondstudio.pipeline.laws import CausalConflict, laws_of, written_causality

Rule = Literal["source", "fixed", "storage-integral", "storage-derivative", "preferred", "resistor", "arbitrary"]


@dataclass(frozen=True)
class Forced:
    """One bond whose stroke a step fixed, and the element through whose rule it followed."""

    bond: str
    stroke: End
    via: str


@dataclass
class CausalStep:
    index: int
    rule: Rule
    element: str | None
    reason: str
    bonds: list[Forced] = field(default_factory=list)

    def to_dict(self) -> dict:
        return {
            "index": self.index,
            "rule": self.rule,
            "element": self.element,
            "reason": self.reason,
            "bonds": [{"bond": f.bond, "stroke": f.stroke, "via": f.via} for f in self.bonds],
        }


@dataclass
class CausalGraph:
    """The graph with a causal stroke on every bond (where one could be placed)."""

    graph: Graph
    strokes: dict[str, End | None]
    steps: list[CausalStep]
    diagnostics: list[Diagnostic]
    #: Storage element id -> "integral" or "derivative".
    storage: dict[str, str]
    #: Resistor id -> "resistance" (given flow, returns effort) or "conductance".
    resistors: dict[str, str]
    #: Resistors whose causality was chosen freely: they sit on algebraic loops.
    loop_resistors: list[str]

    @property
    def ok(self) -> bool:
        return not any(d.severity == "error" for d in self.diagnostics)

    def receives_effort(self, element: str, a: Attachment) -> bool:
        return self.strokes[a.bond] == a.end


def _other(end: End) -> End:
    return "to" if end == "from" else "from"


def _imposes(source: GraphElement) -> str:
    """What a source imposes on its bond: "effort" (Se) or "flow" (Sf)."""
    return "flow" if laws_of(source).receives_effort else "effort"


class _Assigner:
    def __init__(self, graph: Graph):
        self.g = graph
        self.strokes: dict[str, End | None] = {b: None for b in graph.bonds}
        self.origin: dict[str, str] = {}  # bond -> element whose step set it
        self.trail: list[str] = []
        self.steps: list[CausalStep] = []
        self.diagnostics: list[Diagnostic] = []
        #: Sources whose fixed causality has had its turn; only theirs is enforced in propagation,
        #: so a source reached first through another source's propagation is reported once, at its turn.
        self.placed: set[str] = set()
        #: Each element's causality rule (its type's, from ``ELEMENT_LAWS``), looked up once.
        self.rules = {el_id: laws_of(el).causality.propagate for el_id, el in graph.elements.items()}

    # -- primitive assignment --------------------------------------------------------------
    def receives(self, a: Attachment) -> bool | None:
        s = self.strokes[a.bond]
        return None if s is None else s == a.end

    def set_receives(self, a: Attachment, value: bool, step: CausalStep, via: str, queue: list[str]) -> None:
        stroke: End = a.end if value else _other(a.end)
        current = self.strokes[a.bond]
        if current is not None:
            if current != stroke:
                raise CausalConflict(self.conflict_at(via, a.bond))
            return
        self.strokes[a.bond] = stroke
        self.origin[a.bond] = step.element or via
        self.trail.append(a.bond)
        step.bonds.append(Forced(a.bond, stroke, via))
        queue.append(a.bond)

    def conflict_at(self, element_id: str, bond_id: str) -> Diagnostic:
        """The causal conflict met at an element on one of its bonds, with the elements whose steps led there."""
        el = self.g.elements[element_id]
        origins = sorted({self.origin[a.bond] for a in el.attachments if a.bond in self.origin})
        if el.spec.causality == "common-effort":
            msg = f"bond {bond_id}: two efforts imposed on 0-junction {el.id}"
            hint = "make one of the storage elements there a derivative storage, or add a resistor"
        elif el.spec.causality == "common-flow":
            msg = f"bond {bond_id}: two flows imposed on 1-junction {el.id}"
            hint = "add a compliance (C) or a resistor (R) between the flow sources"
        elif el.spec.category == "source":
            msg = f"bond {bond_id}: source {el.id} cannot impose its {_imposes(el)}"
            hint = "another source already fixes it; put a resistor or storage between them"
        else:
            msg = f"bond {bond_id}: the causality of {el.title} cannot be satisfied"
            hint = "check the sources and storage elements around it"
        if origins:
            msg += f" (from {', '.join(origins)})"
        return Diagnostic(
            "causal-conflict",
            msg,
            elements=tuple([el.id, *[o for o in origins if o != el.id]]),
            bonds=(bond_id,),
            hint=hint,
        )

    def source_conflict(self, el: GraphElement, bond_id: str) -> Diagnostic:
        """A source whose bond another source's propagation already fixed the other way."""
        other = self.g.elements[self.g.other_end(bond_id, el.id)]
        if f"common-{_imposes(el)}" != other.spec.causality:
            d = self.conflict_at(el.id, bond_id)
            return Diagnostic(
                d.code, d.message, elements=tuple(dict.fromkeys((*d.elements, other.id))), bonds=d.bonds, hint=d.hint
            )
        rivals = [
            a.bond
            for a in other.attachments
            if a.bond != bond_id
            and a.bond in self.origin
            and self.g.elements[self.g.other_end(a.bond, other.id)].spec.category == "source"
        ]
        by = sorted({self.origin[b] for b in rivals} - {el.id})
        what = _imposes(el)
        return Diagnostic(
            "causal-conflict",
            f"bond {bond_id}: two {what}s imposed on {other.title}, by {' and '.join([*by, el.id])}",
            elements=(other.id, *by, el.id),
            bonds=(bond_id, *rivals),
            hint=f"only one source may fix the {what} of a {other.spec.name}; put a resistor or a storage "
            "element between them",
        )

    # -- propagation ------------------------------------------------------------------------
    def propagate(self, queue: list[str], step: CausalStep) -> None:
        """Apply, at both ends of each newly stroked bond, the causality rule of the element there."""
        bonds, elements, rules = self.g.bonds, self.g.elements, self.rules
        while queue:
            checkpoint()  # (a deadline of the analysis budget, see bondstudio.core.budget)
            bond = bonds[queue.pop()]
            rules[bond.from_](self, elements[bond.from_], step, queue)
            rules[bond.to](self, elements[bond.to], step, queue)

    # -- one choice = one step --------------------------------------------------------------
    def choose(self, rule: Rule, el: GraphElement | None, a: Attachment, receives: bool, reason: str) -> bool:
        """Try one choice with its propagation; on conflict undo it and return False."""
        step = CausalStep(len(self.steps), rule, el.id if el else None, reason)
        mark = len(self.trail)
        try:
            queue: list[str] = []
            self.set_receives(a, receives, step, el.id if el else self.g.bonds[a.bond].from_, queue)
            self.propagate(queue, step)
        except CausalConflict as c:
            self._undo(mark)
            self.last_conflict = c.diagnostic
            return False
        self.steps.append(step)
        return True

    def _undo(self, mark: int) -> None:
        while len(self.trail) > mark:
            b = self.trail.pop()
            self.strokes[b] = None
            self.origin.pop(b, None)


def _at_to(graph: Graph, bond_id: str) -> Attachment:
    bond = graph.bonds[bond_id]
    return next(a for a in graph.elements[bond.to].attachments if a.bond == bond_id)


def _forces(step: CausalStep) -> str:
    others = [f"{f.bond} at {f.stroke}" for f in step.bonds[1:]]
    return f"; it forces {', '.join(others)}" if others else "; it forces no other stroke"


def _fixed_by_hand(s: _Assigner, graph: Graph) -> None:
    """The strokes and storage causalities fixed by hand: each stays, says what it forces, and a
    conflict with the sources or another fixed choice is named with its bond."""
    wanted: list[tuple[str, End, str, GraphElement | None]] = []  # bond, stroke, what, storage element
    for bond_id, bond in graph.bonds.items():
        if bond.causality is not None and bond.causality.strength == "fixed":
            at = bond.to if bond.causality.stroke == "to" else bond.from_
            wanted.append((bond_id, bond.causality.stroke, f"the stroke of bond {bond_id} is fixed at {at}", None))
    for el in graph.elements.values():
        choice = el.doc.causality
        if choice is None or choice.strength != "fixed" or el.spec.category != "storage":
            continue
        integral_receives = laws_of(el).receives_effort is True
        receives = integral_receives if choice.kind == "integral" else not integral_receives
        a = el.bond
        stroke: End = a.end if receives else _other(a.end)
        wanted.append((a.bond, stroke, f"{el.spec.type} {el.id} is fixed in {choice.kind} causality", el))
    for bond_id, stroke, what, el in wanted:
        current = s.strokes[bond_id]
        if current == stroke:
            continue
        if current is not None:
            by = s.origin.get(bond_id)
            by_title = graph.elements[by].title if by in graph.elements else "another choice"
            bond = graph.bonds[bond_id]
            there = bond.to if current == "to" else bond.from_
            via = next((f.via for st in s.steps for f in st.bonds if f.bond == bond_id), None)
            through = f" through {graph.elements[via].title}" if via in graph.elements and via != by else ""
            message = f"{what} by hand, but {by_title} already puts it at {there}{through}"
            s.diagnostics.append(_fixed_conflict(graph, bond_id, el, message))
            continue
        a = _at_to(graph, bond_id)
        if s.choose("fixed", el, a, stroke == "to", f"{what} by hand"):
            s.steps[-1].reason += _forces(s.steps[-1])
        else:
            s.diagnostics.append(
                _fixed_conflict(graph, bond_id, el, f"{what} by hand, which conflicts: {s.last_conflict.message}")
            )


def _fixed_conflict(graph: Graph, bond_id: str, el: GraphElement | None, message: str) -> Diagnostic:
    bond = graph.bonds[bond_id]
    if el is not None:
        where = f"elements[{el.index}].causality"
    else:
        where = next((f"bonds[{i}].causality" for i, b in enumerate(graph.doc.bonds) if b.id == bond_id), None)
    return Diagnostic(
        "fixed-causality-conflict",
        f"bond {bond_id}: {message}",
        elements=tuple(dict.fromkeys([*([el.id] if el else []), bond.from_, bond.to])),
        bonds=(bond_id,),
        field=where,
        hint="free the stroke (indifferent) or make it preferred, or change the choice it conflicts with",
    )


def _preferred_by_hand(s: _Assigner, graph: Graph) -> None:
    """The strokes preferred by hand, after the storage elements: each is taken when still open
    and consistent; one that cannot be is a warning naming its bond."""
    for bond_id, bond in graph.bonds.items():
        if bond.causality is None or bond.causality.strength != "preferred":
            continue
        stroke = bond.causality.stroke
        at = bond.to if stroke == "to" else bond.from_
        current = s.strokes[bond_id]
        if current == stroke:
            continue
        reason = f"the stroke of bond {bond_id} is preferred at {at}"
        if current is None and s.choose("preferred", None, _at_to(graph, bond_id), stroke == "to", reason):
            s.steps[-1].reason += _forces(s.steps[-1])
            continue
        if current is None:
            why = s.last_conflict.message
        else:
            why = f"{s.origin.get(bond_id, 'an earlier step')} puts it at {current}"
        s.diagnostics.append(
            Diagnostic(
                "preferred-causality",
                f"bond {bond_id}: the stroke preferred at {at} cannot be placed ({why})",
                severity="warning",
                elements=(bond.from_, bond.to),
                bonds=(bond_id,),
                hint="the preference is kept in the document; fix the stroke to make it hold",
            )
        )


#: At most this many resistors with a nonlinear law are tried both ways (2^n passes) for an
#: assignment of an algebraic loop that uses every law as written.
MAX_WRITTEN_SEARCH = 8


def _loop_resistors(s: _Assigner, resistors: list[GraphElement]) -> list[str]:
    """The causality of the resistors still open after sources and storage (each one lies on an
    algebraic loop), as freely chosen: a resistor whose nonlinear law serves only one causality
    as written (``laws.written_causality``) is placed first and in that one, the others in
    resistance causality, the other one where that conflicts. When a law would still have to be
    inverted, the other first choices of the written-law resistors are tried (at most
    ``MAX_WRITTEN_SEARCH`` of them) and the assignment that inverts fewest laws is kept; with
    none left that inverts none, a warning names the loop's resistors and the law to invert."""
    open_ = [el for el in resistors if s.receives(el.bond) is None]
    written = {el.id: written_causality(el) for el in open_}
    ordered = sorted(open_, key=lambda el: written[el.id] is None)
    strict = [el for el in ordered if written[el.id] is not None]
    marks = (len(s.trail), len(s.steps), len(s.diagnostics))

    def run(flipped: frozenset[str]) -> tuple[list[str], list[GraphElement]]:
        chosen: list[str] = []
        for el in ordered:
            if s.receives(el.bond) is not None:
                continue
            reason = f"R {el.id} is still open after sources and storage: {{}}; it lies on an algebraic loop"
            law = written[el.id]
            conductance_first = (law == "conductance") != (el.id in flipped)
            tried = []
            for conductance in (conductance_first, not conductance_first):
                what = "conductance" if conductance else "resistance"
                why = (
                    "conductance causality chosen (given effort, returns flow)"
                    if conductance
                    else "resistance causality chosen (given flow, returns effort)"
                )
                if law == what:
                    why += f", the one its {'flow' if conductance else 'effort'}_law is written for"
                tried.append((conductance, reason.format(why)))
            if any(s.choose("resistor", el, el.bond, c, text) for c, text in tried):
                chosen.append(el.id)
            else:
                s.diagnostics.append(s.last_conflict)

        def used_as(el: GraphElement) -> str | None:
            receives = s.receives(el.bond)
            return None if receives is None else "conductance" if receives else "resistance"

        return chosen, [el for el in strict if used_as(el) not in (None, written[el.id])]

    def undo() -> None:
        s._undo(marks[0])
        del s.steps[marks[1] :]
        del s.diagnostics[marks[2] :]

    chosen, inverted = run(frozenset())
    if inverted and len(strict) <= MAX_WRITTEN_SEARCH:
        best: tuple[int, frozenset[str]] = (len(inverted), frozenset())
        for size in range(1, len(strict) + 1):
            for flips in combinations([el.id for el in strict], size):
                checkpoint()
                undo()
                _, others = run(frozenset(flips))
                if len(others) < best[0]:
                    best = (len(others), frozenset(flips))
                if best[0] == 0:
                    break
            if best[0] == 0:
                break
        undo()
        chosen, inverted = run(best[1])
    if inverted:
        loop = sorted({*chosen, *(el.id for el in inverted)})
        names = ", ".join(
            f"{el.id}'s {'flow_law' if written[el.id] == 'conductance' else 'effort_law'}" for el in inverted
        )
        s.diagnostics.append(
            Diagnostic(
                "loop-law-form",
                f"algebraic loop through {', '.join(loop)}: no causality uses every nonlinear law as written; "
                f"{names} would have to be solved for the other variable",
                severity="warning",
                elements=tuple(dict.fromkeys([*(el.id for el in inverted), *loop])),
                bonds=tuple(el.bond.bond for el in inverted),
                hint="write one of these laws the other way (effort_law as flow_law or back), or add a storage "
                "element between the resistors",
            )
        )
    return chosen


def assign_causality(graph: Graph) -> CausalGraph:
    """Run SCAP on a validated graph."""
    s = _Assigner(graph)
    elements = list(graph.elements.values())

    for el in elements:
        if el.spec.category != "source":
            continue
        a = el.bond
        fixed = laws_of(el).receives_effort is True  # Sf receives effort, Se imposes it
        s.placed.add(el.id)
        if s.receives(a) is not None:
            if s.receives(a) != fixed:  # another source's propagation fixed it the other way
                s.diagnostics.append(s.source_conflict(el, a.bond))
            continue
        reason = f"{el.spec.type} {el.id} imposes {_imposes(el)} on bond {a.bond}: fixed causality"
        if not s.choose("source", el, a, fixed, reason):
            s.diagnostics.append(s.last_conflict)

    _fixed_by_hand(s, graph)

    for el in elements:
        if el.spec.category != "storage" or s.receives(el.bond) is not None:
            continue
        integral_receives = laws_of(el).receives_effort is True  # I receives effort, C flow
        if el.doc.causality is not None and el.doc.causality.kind == "derivative":  # preferred by hand
            reason = f"{el.spec.type} {el.id} takes derivative causality (preferred by hand)"
            if s.choose("storage-derivative", el, el.bond, not integral_receives, reason):
                continue
            reason = f"{el.spec.type} {el.id} cannot take derivative causality ({s.last_conflict.message}): integral"
            if not s.choose("storage-integral", el, el.bond, integral_receives, reason):
                s.diagnostics.append(s.last_conflict)
            continue
        reason = f"{el.spec.type} {el.id} takes integral causality (preferred): it " + (
            "receives effort and returns flow" if integral_receives else "receives flow and returns effort"
        )
        if s.choose("storage-integral", el, el.bond, integral_receives, reason):
            continue
        conflict = s.last_conflict
        reason = f"{el.spec.type} {el.id} cannot take integral causality ({conflict.message}): derivative causality"
        if not s.choose("storage-derivative", el, el.bond, not integral_receives, reason):
            s.diagnostics.append(s.last_conflict)

    _preferred_by_hand(s, graph)

    loop_resistors = _loop_resistors(s, [el for el in elements if el.spec.category == "resistor"])

    for bond_id, stroke in list(s.strokes.items()):
        if stroke is not None:
            continue
        bond = graph.bonds[bond_id]
        if any(graph.elements[e].spec.category == "source" for e in (bond.from_, bond.to)):
            continue  # a source whose causality conflicted: forcing its bond only repeats that conflict
        att = next(a for a in graph.elements[bond.to].attachments if a.bond == bond_id)
        reason = (
            f"bond {bond_id} is still open: stroke placed at {bond.to} (a free choice: the graph has a zero-order loop)"
        )
        if not (s.choose("arbitrary", None, att, True, reason) or s.choose("arbitrary", None, att, False, reason)):
            s.diagnostics.append(s.last_conflict)

    storage: dict[str, str] = {}
    resistors: dict[str, str] = {}
    for el in elements:
        if el.spec.category == "storage" and s.strokes[el.bond.bond] is not None:
            receives = s.receives(el.bond)
            integral = receives == (laws_of(el).receives_effort is True)
            storage[el.id] = "integral" if integral else "derivative"
            if not integral:
                forced_by = next((st.element for st in s.steps for f in st.bonds if f.bond == el.bond.bond), None)
                s.diagnostics.append(
                    Diagnostic(
                        "derivative-causality",
                        f"element {el.id}: {el.spec.name} in derivative causality"
                        + (
                            f" (its {'flow' if laws_of(el).receives_effort else 'effort'} is fixed by {forced_by})"
                            if forced_by and forced_by != el.id
                            else ""
                        )
                        + "; it has no state of its own",
                        severity="warning",
                        elements=(el.id,) + ((forced_by,) if forced_by and forced_by != el.id else ()),
                        bonds=(el.bond.bond,),
                        hint="it is eliminated (its state solved from what it receives) so the model still runs; add a "
                        "compliance (C) or a resistor (R) between it and the storage that fixes it to give it a state",
                    )
                )
        elif el.spec.category == "resistor" and s.strokes[el.bond.bond] is not None:
            resistors[el.id] = "conductance" if s.receives(el.bond) else "resistance"
    conflicted = any(d.code == "causal-conflict" for d in s.diagnostics)
    if loop_resistors and not conflicted:  # (with a conflict the strokes are not a causality to speak of)
        s.diagnostics.append(
            Diagnostic(
                "algebraic-loop",
                f"algebraic loop: the causality of {', '.join(loop_resistors)} is not fixed by sources or storage "
                "(a zero-order causal path between resistors); it is solved at every step",
                severity="warning",
                elements=tuple(loop_resistors),
                bonds=tuple(graph.elements[r].bond.bond for r in loop_resistors),
                hint="add a storage element (C or I) between the resistors to remove the loop",
            )
        )
    diagnostics = list(dict.fromkeys(s.diagnostics))  # one conflict met by several steps is one problem
    return CausalGraph(graph, s.strokes, s.steps, diagnostics, storage, resistors, loop_resistors)
