"""The other valid causal assignments of a model, each with the overrides that make it stick and
its state equations re-derived, for the editor's "Show the other valid assignments".

The assignments are those of ``bondstudio.pipeline.causal_choices.search`` (valid, honouring the
preferences, at most ``limit``, budgeted). For each, the fewest strokes fixed by hand that make
SCAP itself choose it are found greedily (fix the first bond, in SCAP's order, where SCAP still
differs, and run again), so applying an assignment changes the document by those overrides only.
"""

from __future__ import annotations

from dataclasses import replace
from typing import Any

from bondstudio.core.budget import checkpoint
from bondstudio.core.diagnostics import ModelError
from bondstudio.model.document import BondCausality, ModelDocument
from bondstudio.pipeline.analysis import analyze
from bondstudio.pipeline.causal_choices import Assignment, search
from bondstudio.pipeline.causality import CausalGraph, assign_causality
from bondstudio.pipeline.equations import derive_equations
from bondstudio.pipeline.graph import End, Graph

#: At most this many assignments are listed (and asked for).
MAX_ASSIGNMENTS = 64


def with_fixed(graph: Graph, fixed: dict[str, End]) -> Graph:
    """The graph with these strokes fixed by hand (the document's other choices kept)."""
    bonds = {
        b: bond.model_copy(update={"causality": BondCausality(stroke=fixed[b], strength="fixed")})
        if b in fixed
        else bond
        for b, bond in graph.bonds.items()
    }
    return replace(graph, bonds=bonds)


def overrides_for(graph: Graph, assignment: Assignment) -> tuple[dict[str, End], CausalGraph]:
    """The fewest strokes (found greedily) to fix by hand so that SCAP makes ``assignment``."""
    fixed: dict[str, End] = {}
    for _ in range(len(graph.bonds) + 1):
        checkpoint()
        causal = assign_causality(with_fixed(graph, fixed))
        order = [f.bond for step in causal.steps for f in step.bonds]
        differ = [b for b in dict.fromkeys([*order, *graph.bonds]) if causal.strokes[b] != assignment.strokes[b]]
        if not differ:
            return fixed, causal
        fixed[differ[0]] = assignment.strokes[differ[0]]
    raise AssertionError("every bond fixed, yet SCAP differs")  # (fixing every bond reproduces it)


def other_assignments(doc: ModelDocument, limit: int = MAX_ASSIGNMENTS, equations: bool = True) -> dict[str, Any]:
    """The valid assignments of a model honouring its preferences: SCAP's first, then the others."""
    analysis = analyze(doc)
    if analysis.causal is None or analysis.graph is None:
        raise ModelError(analysis.errors)
    graph = analysis.graph
    found = search(graph, limit=min(limit, MAX_ASSIGNMENTS))
    current = {b: s for b, s in analysis.causal.strokes.items() if s is not None}
    found.assignments.sort(key=lambda a: a.strokes != current)  # SCAP's own first
    own_bonds = {b.id for b in doc.bonds}
    out = []
    for a in found.assignments:
        fixed, causal = overrides_for(graph, a)
        # the document's own choices stay; strokes on bonds the document does not have (inside a
        # module, parts of a vector bond) cannot be fixed on it
        entry: dict[str, Any] = {
            **a.to_dict(),
            "scap": a.strokes == current,
            "overrides": {b: s for b, s in fixed.items() if b in own_bonds},
            "applicable": all(b in own_bonds for b in fixed),
            "differs": sorted(b for b in a.strokes if a.strokes[b] != current.get(b)),
            "equations": [],
            "definitions": [],
            "problems": [],
        }
        if equations:
            try:
                entry["equations"], entry["definitions"] = derive_equations(causal).latex
            except ModelError as exc:
                entry["problems"] = [d.to_dict() for d in exc.diagnostics]
        out.append(entry)
    return {
        "assignments": out,
        "complete": found.complete,
        "stopped": found.stopped,
        "limit": min(limit, MAX_ASSIGNMENTS),
        "cost": list(found.best_cost) if found.best_cost else None,
    }
