"""Causal choices: every valid assignment of causal strokes, and whether given strokes can be completed.

SCAP (``bondstudio.pipeline.causality``) makes one assignment, taking the first choice that works
wherever the graph leaves one free (two resistors in an algebraic loop, which of two capacitors in
parallel takes derivative causality). This module searches all of them: a depth-first search over
the open bonds, each stroke propagated through the same causality rules as SCAP's (sources,
junctions, two-ports), so an assignment found here is exactly one SCAP could have made.

An assignment is *valid* when every element's rule holds and every choice fixed by hand holds. It
*honours the preferences* when no valid assignment does better on them: first the storage elements
in their preferred causality (integral, unless the document prefers derivative), then the strokes
preferred by hand. The search is budgeted (nodes visited, and the analysis deadline) and bounded
(at most ``limit`` assignments are kept).
"""

from __future__ import annotations

from dataclasses import dataclass, field

from bondstudio.core.budget import checkpoint
from bondstudio.pipeline.causality import CausalStep, _Assigner
from bondstudio.pipeline.graph import Attachment, End, Graph, GraphElement
from bondstudio.pipeline.laws import CausalConflict, laws_of

#: Nodes of the search visited at most (each one stroke propagated), whatever the deadline.
NODE_BUDGET = 50_000


@dataclass(frozen=True)
class Assignment:
    """One complete, valid assignment: the stroke of every bond and what it makes of each storage element."""

    strokes: dict[str, End]
    #: Storage element id -> "integral" or "derivative".
    storage: dict[str, str]
    #: (storage elements not in their preferred causality, strokes not at their preferred end).
    cost: tuple[int, int]

    def to_dict(self) -> dict:
        return {"strokes": dict(self.strokes), "storage": dict(self.storage), "cost": list(self.cost)}


@dataclass
class Search:
    """The outcome of a search: the best assignments found (all of equal cost) and whether the
    search saw every assignment (``complete``) or stopped at its bound or budget."""

    assignments: list[Assignment] = field(default_factory=list)
    complete: bool = True
    #: Why the search stopped early ("limit", "budget"), or None.
    stopped: str | None = None
    #: Nodes of the search visited.
    nodes: int = 0

    @property
    def best_cost(self) -> tuple[int, int] | None:
        return self.assignments[0].cost if self.assignments else None


def _at_to(graph: Graph, bond_id: str) -> Attachment:
    bond = graph.bonds[bond_id]
    return next(a for a in graph.elements[bond.to].attachments if a.bond == bond_id)


def integral_stroke(el: GraphElement) -> End:
    """Where a storage element's bond bears its stroke in integral causality."""
    a = el.bond
    receives = laws_of(el).receives_effort is True  # I receives effort in integral causality, C flow
    if receives:
        return a.end
    return "to" if a.end == "from" else "from"


def preferred_stroke(el: GraphElement) -> End:
    """A storage element's preferred stroke: integral, unless the document prefers derivative."""
    integral = integral_stroke(el)
    if el.doc.causality is not None and el.doc.causality.kind == "derivative":
        return "to" if integral == "from" else "from"
    return integral


def hand_fixed(graph: Graph) -> dict[str, End]:
    """The strokes the document fixes by hand: on bonds, and through storage elements' causality."""
    fixed: dict[str, End] = {}
    for bond_id, bond in graph.bonds.items():
        if bond.causality is not None and bond.causality.strength == "fixed":
            fixed[bond_id] = bond.causality.stroke
    for el in graph.elements.values():
        choice = el.doc.causality
        if choice is not None and choice.strength == "fixed" and el.spec.category == "storage":
            integral = integral_stroke(el)
            fixed[el.bond.bond] = integral if choice.kind == "integral" else ("to" if integral == "from" else "from")
    return fixed


class _Searcher:
    def __init__(self, graph: Graph, node_budget: int):
        self.g = graph
        self.s = _Assigner(graph)
        self.s.placed = {el.id for el in graph.elements.values() if el.spec.category == "source"}
        self.storage = [el for el in graph.elements.values() if el.spec.category == "storage"]
        self.preferred_bonds: dict[str, End] = {
            b: bond.causality.stroke
            for b, bond in graph.bonds.items()
            if bond.causality is not None and bond.causality.strength == "preferred"
        }
        self.prefer: dict[str, End] = {el.bond.bond: preferred_stroke(el) for el in self.storage}
        # Open bonds in the order they are decided: storage first (their preferred end first),
        # then the strokes preferred by hand, then the rest in document order.
        order = [el.bond.bond for el in self.storage]
        order += [b for b in self.preferred_bonds if b not in order]
        order += [b for b in graph.bonds if b not in order]
        self.order = order
        self.nodes = 0
        self.node_budget = node_budget
        #: The cost of the strokes placed so far, kept as strokes are placed and undone.
        self.off_storage = 0
        self.off_bonds = 0

    def _count(self, bonds: list[str], sign: int) -> None:
        st = self.s.strokes
        for b in bonds:
            want = self.prefer.get(b)
            if want is not None and st[b] != want:
                self.off_storage += sign
            want = self.preferred_bonds.get(b)
            if want is not None and st[b] != want:
                self.off_bonds += sign

    def place(self, bond_id: str, stroke: End) -> bool:
        """Put a stroke with its propagation; False (and nothing changed) on a conflict."""
        self.nodes += 1
        if self.nodes > self.node_budget:
            raise _OutOfBudget
        checkpoint()
        s = self.s
        current = s.strokes[bond_id]
        if current is not None:
            return current == stroke
        mark = len(s.trail)
        step = CausalStep(0, "arbitrary", None, "")
        try:
            queue: list[str] = []
            a = _at_to(self.g, bond_id)
            s.set_receives(a, stroke == "to", step, self.g.bonds[bond_id].from_, queue)
            s.propagate(queue, step)
        except CausalConflict:
            s._undo(mark)
            return False
        self._count(s.trail[mark:], +1)
        return True

    def undo(self, mark: int) -> None:
        """Take back every stroke placed since the trail had length ``mark``."""
        self._count(self.s.trail[mark:], -1)
        self.s._undo(mark)

    def cost(self) -> tuple[int, int]:
        return self.off_storage, self.off_bonds

    def assignment(self) -> Assignment:
        strokes: dict[str, End] = {b: v for b, v in self.s.strokes.items() if v is not None}
        storage = {
            el.id: "integral" if strokes[el.bond.bond] == integral_stroke(el) else "derivative" for el in self.storage
        }
        return Assignment(strokes, storage, self.cost())

    def start(self, given: dict[str, End]) -> bool:
        """Place the sources' strokes, those fixed by hand and ``given``; False on a conflict."""
        for el in self.g.elements.values():  # the sources first: their causality is fixed
            if el.spec.category == "source":
                a = el.bond
                receives = laws_of(el).receives_effort is True
                imposed: End = a.end if receives else ("to" if a.end == "from" else "from")
                if not self.place(a.bond, imposed):
                    return False
        fixed: dict[str, End] = {**hand_fixed(self.g), **given}
        return all(self.place(bond_id, stroke) for bond_id, stroke in fixed.items())

    def run(self, out: Search, limit: int, max_cost: tuple[int, int] | None, first: bool) -> None:
        """Depth first from the strokes placed, collecting into ``out`` (see ``search``)."""
        best: list[tuple[int, int] | None] = [max_cost]
        more = [False]  # one more than the limit was seen: only a strictly better assignment counts now
        order, strokes = self.order, self.s.strokes

        def dfs(i: int) -> bool:
            """From the ``i``-th bond of the order on; True to stop (the bound is reached, or any
            assignment was enough)."""
            c = self.cost()
            bound = best[0]
            if bound is not None and (c > bound or (more[0] and c >= bound)):
                return False
            while i < len(order) and strokes[order[i]] is not None:
                i += 1
            if i == len(order):
                if out.assignments and c < out.assignments[0].cost:
                    out.assignments.clear()
                    more[0] = False
                    out.complete, out.stopped = True, None
                best[0] = c
                if len(out.assignments) < limit:
                    out.assignments.append(self.assignment())
                    return first
                out.complete, out.stopped = False, "limit"
                more[0] = True
                return c == (0, 0)
            bond_id = order[i]
            want: End = self.prefer.get(bond_id) or self.preferred_bonds.get(bond_id) or "to"  # (either first)
            other: End = "from" if want == "to" else "to"
            for stroke in (want, other):
                mark = len(self.s.trail)
                if self.place(bond_id, stroke):
                    stop = dfs(i + 1)
                    self.undo(mark)
                    if stop:
                        return True
            return False

        try:
            dfs(0)
        except _OutOfBudget:
            out.complete, out.stopped = False, "budget"
        out.nodes = self.nodes


class _OutOfBudget(Exception):
    pass


def search(
    graph: Graph,
    given: dict[str, End] | None = None,
    limit: int = 64,
    max_cost: tuple[int, int] | None = None,
    node_budget: int = NODE_BUDGET,
    first: bool = False,
) -> Search:
    """The valid assignments of ``graph`` that keep the strokes fixed by hand and ``given``, with the
    best cost (the preferences honoured as far as any valid assignment does), at most ``limit``.

    With ``max_cost``, only assignments at most that costly count (to ask whether given strokes
    can be completed into an assignment as good as the best one); with ``first``, the first one
    found within it is enough."""
    out = Search()
    sr = _Searcher(graph, node_budget)
    try:
        if not sr.start(given or {}):
            return out
    except _OutOfBudget:
        out.complete, out.stopped = False, "budget"
        return out
    sr.run(out, limit, max_cost, first)
    return out


class Completion:
    """Strokes accepted one by one, each asked first whether it still completes into a valid
    assignment no costlier than ``cost``: the exercise checker's question. A witness (a valid
    assignment holding every accepted stroke) answers yes at once for a stroke it holds too; only
    a stroke it disagrees with costs a search, from the strokes accepted so far (each query has
    its own node budget)."""

    def __init__(self, graph: Graph, cost: tuple[int, int] | None, node_budget: int = NODE_BUDGET):
        self.sr = _Searcher(graph, node_budget)
        self.cost = cost
        self.witness: Assignment | None = None
        self._candidate: tuple[str, End, Assignment] | None = None
        self.ok = self.sr.start({})

    def fits(self, bond_id: str, stroke: End) -> bool | None:
        """Whether the accepted strokes and this one complete; None when the budget ran out."""
        if not self.ok:
            return False
        if self.witness is not None and self.witness.strokes.get(bond_id) == stroke:
            return True
        sr = self.sr
        sr.nodes = 0
        mark = len(sr.s.trail)
        try:
            if not sr.place(bond_id, stroke):
                return False
            out = Search()
            sr.run(out, 1, self.cost, True)
            if out.assignments:
                self._candidate = (bond_id, stroke, out.assignments[0])
                return True
            return None if out.stopped == "budget" else False
        except _OutOfBudget:
            return None
        finally:
            sr.undo(mark)

    def accept(self, bond_id: str, stroke: End) -> None:
        """Keep a stroke that fits."""
        if self._candidate is not None and self._candidate[:2] == (bond_id, stroke):
            self.witness = self._candidate[2]
        self._candidate = None
        self.sr.nodes = 0
        self.sr.place(bond_id, stroke)


def completes(graph: Graph, given: dict[str, End], cost: tuple[int, int] | None) -> bool | None:
    """Whether ``given`` strokes extend to a valid assignment no costlier than ``cost`` (None: any
    valid one); None when the search ran out of budget before it knew."""
    found = search(graph, given, limit=1, max_cost=cost, first=True)
    if found.assignments:
        return True
    return None if found.stopped == "budget" else False
