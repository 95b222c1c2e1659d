"""Document -> validated graph: element types resolved, bonds attached to ports, expressions parsed.

Everything that can be checked without causality is checked here, and every problem is reported
at once with the element, bond or field at fault: unknown element types, bonds to missing ids,
duplicate ids, ports that are missing or taken twice, dangling elements, unknown parameters,
malformed expressions and expressions that name things that do not exist.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Literal

from bondstudio.core import expressions as ex
from bondstudio.core.budget import checkpoint
from bondstudio.core.diagnostics import Diagnostic, ModelError
from bondstudio.elements.types import ELEMENT_TYPES, ElementType
from bondstudio.model.document import Bond, Element, ModelDocument
from bondstudio.pipeline.flatten import module_types

End = Literal["from", "to"]


@dataclass(frozen=True)
class Attachment:
    """One end of a bond at an element: which bond, which end, which port."""

    bond: str
    end: End
    port: str | None

    @property
    def inward(self) -> bool:
        """True when the bond points into the element (power flows in)."""
        return self.end == "to"


@dataclass
class GraphElement:
    """An element of the graph: its id, its element type's spec and its bonds' attachments."""

    id: str
    #: Its element type from the library (``spec.type`` is the type's name, as ``doc.type``).
    spec: ElementType
    doc: Element
    #: Position in the document's element list (for field paths such as ``elements[3]``).
    index: int
    attachments: list[Attachment] = field(default_factory=list)
    #: Parsed laws and values, by parameter name (only those given or defaulted).
    laws: dict[str, ex.Node] = field(default_factory=dict)
    initial: ex.Node | None = None

    def port(self, name: str) -> Attachment:
        return next(a for a in self.attachments if a.port == name)

    @property
    def title(self) -> str:
        """How messages name it: ``R R1``, ``0-junction J1``."""
        return f"{self.spec.type}-junction {self.id}" if self.spec.is_junction else f"{self.spec.type} {self.id}"

    @property
    def bond(self) -> Attachment:
        """The single attachment of a one-port element."""
        return self.attachments[0]


@dataclass
class Graph:
    """A structurally valid bond graph with its expressions parsed (names not yet resolved)."""

    doc: ModelDocument
    elements: dict[str, GraphElement]
    bonds: dict[str, Bond]
    parameters: dict[str, ex.Node]
    observers: dict[str, tuple[ex.Node, ex.Node]]  # name -> (integrand, initial), document order
    outputs: dict[str, ex.Node]
    warnings: list[Diagnostic]

    def other_end(self, bond_id: str, element_id: str) -> str:
        b = self.bonds[bond_id]
        return b.to if b.from_ == element_id else b.from_


def _expression_diagnostic(exc: ex.ExpressionError, field: str, element: str | None = None) -> Diagnostic:
    who = f"element {element}, " if element else ""
    return Diagnostic(
        "bad-expression",
        f"{who}{field}: {exc.reason}" + (f" at position {exc.position}" if exc.position else "") + f" in {exc.text!r}",
        elements=(element,) if element else (),
        field=field,
        hint="expressions use numbers, parameters, t, ID.e/ID.f/ID.p/ID.q and the listed functions",
    )


def _causality_choices(elements: dict[str, GraphElement]) -> list[Diagnostic]:
    """A causality chosen by hand on an element is for storage elements (I, C) only."""
    return [
        Diagnostic(
            "bad-causality-choice",
            f"element {el.id}: a {el.spec.name} has no integral or derivative causality to choose",
            elements=(el.id,),
            field=f"elements[{el.index}].causality",
            hint="choose integral or derivative causality on an I or a C; fix a stroke on a bond instead",
        )
        for el in elements.values()
        if el.doc.causality is not None and el.spec.category != "storage"
    ]


def _sources_drawn_inward(elements: dict[str, GraphElement]) -> list[Diagnostic]:
    """A source imposes its value on its bond as drawn: a bond pointing into it reverses it."""
    out = []
    for el in elements.values():
        if el.spec.category != "source" or len(el.attachments) != 1 or not el.attachments[0].inward:
            continue
        what = "effort" if el.spec.type == "Se" else "flow"
        law = el.doc.parameters.get(what, 0.0)
        if isinstance(law, (int, float)) and law == 0:
            continue  # a zero source (a free axis of a joint) is the same either way round
        bond = el.attachments[0].bond
        out.append(
            Diagnostic(
                "source-direction",
                f"element {el.id}: bond {bond} points into the source, so {el.id} imposes its {what} on the bond "
                f"as drawn and a positive {what} takes power in (the source absorbs it)",
                severity="warning",
                elements=(el.id,),
                bonds=(bond,),
                hint=f"draw bond {bond} from {el.id} (reverse it) unless the source is meant to absorb power",
            )
        )
    return out


def build_graph(doc: ModelDocument) -> Graph:
    """Check a document's structure and expressions; raise ModelError listing every problem."""
    problems: list[Diagnostic] = []
    warnings: list[Diagnostic] = []
    elements: dict[str, GraphElement] = {}
    bonds: dict[str, Bond] = {}

    for i, el in enumerate(doc.elements):
        checkpoint()  # (a deadline of the analysis budget, see bondstudio.core.budget)
        where = f"elements[{i}]"
        etype = ELEMENT_TYPES.get(el.type)
        if el.id in elements:
            problems.append(
                Diagnostic(
                    "duplicate-id", f"element id {el.id!r} is used twice", elements=(el.id,), field=f"{where}.id"
                )
            )
            continue
        if etype is None:
            known = ", ".join([*ELEMENT_TYPES, *module_types()])
            problems.append(
                Diagnostic(
                    "unknown-element-type",
                    f"element {el.id}: unknown type {el.type!r}",
                    elements=(el.id,),
                    field=f"{where}.type",
                    hint=f"use one of {known}",
                )
            )
            continue
        elements[el.id] = GraphElement(el.id, etype, el, i)

    for i, bond in enumerate(doc.bonds):
        checkpoint()
        where = f"bonds[{i}]"
        if bond.id in bonds or bond.id in elements:
            problems.append(
                Diagnostic(
                    "duplicate-id", f"bond id {bond.id!r} is already used", bonds=(bond.id,), field=f"{where}.id"
                )
            )
            continue
        bonds[bond.id] = bond
        if bond.from_ == bond.to:
            problems.append(
                Diagnostic(
                    "self-bond",
                    f"bond {bond.id} joins {bond.to} to itself",
                    bonds=(bond.id,),
                    elements=(bond.to,),
                    field=where,
                )
            )
            continue
        ends: tuple[tuple[End, str, str | None], ...] = (
            ("from", bond.from_, bond.from_port),
            ("to", bond.to, bond.to_port),
        )
        for end, el_id, port in ends:
            el = elements.get(el_id)
            if el is None:
                if not any(e.id == el_id for e in doc.elements):
                    problems.append(
                        Diagnostic(
                            "missing-element",
                            f"bond {bond.id}: '{end}' names {el_id!r}, which is not an element",
                            bonds=(bond.id,),
                            field=f"{where}.{end}",
                            hint="connect the bond to an existing element",
                        )
                    )
                continue
            ports = el.spec.ports
            wrong = None
            if el.spec.is_two_port and port not in ports:
                wrong = f"needs a port, one of {', '.join(ports)} (got {port!r})"
            elif not el.spec.is_two_port and port not in (None, "p"):
                wrong = f"has no port {port!r}"
            if wrong:
                problems.append(
                    Diagnostic(
                        "bad-port",
                        f"bond {bond.id}: {el.spec.type} {el_id} {wrong}",
                        bonds=(bond.id,),
                        elements=(el_id,),
                        field=f"{where}.{end}_port",
                    )
                )
                continue
            el.attachments.append(Attachment(bond.id, end, port if el.spec.is_two_port else None))

    for el in elements.values():
        n = len(el.attachments)
        t = el.spec
        if t.is_two_port:
            for port in t.ports:
                count = sum(1 for a in el.attachments if a.port == port)
                if count != 1:
                    problems.append(
                        Diagnostic(
                            "dangling-port" if count == 0 else "port-taken",
                            f"element {el.id}: port {port} of {t.type} has {count} bonds, needs exactly 1",
                            elements=(el.id,),
                            bonds=tuple(a.bond for a in el.attachments if a.port == port),
                        )
                    )
        elif not t.is_junction and n != 1:
            problems.append(
                Diagnostic(
                    "dangling-port" if n == 0 else "port-taken",
                    f"element {el.id}: {t.name} has {n} bonds, needs exactly 1",
                    elements=(el.id,),
                    bonds=tuple(a.bond for a in el.attachments),
                    hint="draw one bond to it" if n == 0 else "join the bonds through a 0- or 1-junction",
                )
            )
        elif t.is_junction and n < 2:
            (problems if n == 0 else warnings).append(
                Diagnostic(
                    "dangling-port",
                    f"element {el.id}: {t.name} has {n} bond(s)",
                    severity="error" if n == 0 else "warning",
                    elements=(el.id,),
                    bonds=tuple(a.bond for a in el.attachments),
                    hint="a junction joins two or more bonds",
                )
            )

    problems += _causality_choices(elements)
    warnings += _sources_drawn_inward(elements)

    # Names of the model's own namespace
    names_seen: dict[str, str] = {}
    for kind, keys in (
        ("parameter", doc.parameters),
        ("observer", [o.name for o in doc.observers]),
        ("output", doc.outputs),
    ):
        for name in keys:
            if name in names_seen:
                problems.append(
                    Diagnostic(
                        "duplicate-name",
                        f"{kind} {name!r} has the same name as a {names_seen[name]}",
                        field=f"{kind}s.{name}",
                    )
                )
            names_seen[name] = kind

    def parse(text, field_name: str, element: str | None = None) -> ex.Node | None:
        try:
            return ex.parse(text)
        except ex.ExpressionError as exc:
            problems.append(_expression_diagnostic(exc, field_name, element))
            return None

    parameters: dict[str, ex.Node] = {}
    for name, par in doc.parameters.items():
        node = parse(par.value, f"parameters.{name}.value")
        if node is not None:
            parameters[name] = node
        if par.min is not None and par.max is not None and par.min > par.max:
            problems.append(
                Diagnostic(
                    "bad-range", f"parameter {name}: min {par.min} is above max {par.max}", field=f"parameters.{name}"
                )
            )

    for i, el in enumerate(doc.elements):
        gel = elements.get(el.id)
        if gel is None:
            continue
        t = gel.spec
        given = dict(el.parameters)
        for pname in given:
            if t.parameter(pname) is None:
                known = ", ".join(p.name for p in t.parameters) or "none"
                problems.append(
                    Diagnostic(
                        "unknown-parameter",
                        f"element {el.id}: {t.type} has no parameter {pname!r} (it has: {known})",
                        elements=(el.id,),
                        field=f"elements[{i}].parameters.{pname}",
                    )
                )
        choices, defaults = t.given_by_default
        for options in choices:
            chosen = [o for o in options if o in given]
            if len(chosen) > 1:
                problems.append(
                    Diagnostic(
                        "conflicting-parameters",
                        f"element {el.id}: give only one of {', '.join(chosen)}",
                        elements=(el.id,),
                        field=f"elements[{i}].parameters",
                    )
                )
            elif not chosen:
                default = next(p for p in map(t.parameter, options) if p is not None and p.default is not None)
                assert default.default is not None
                given[default.name] = default.default
        for pname, value in defaults:
            if pname not in given:
                given[pname] = value
        for pname, value in given.items():
            if t.parameter(pname) is None:
                continue
            node = parse(value, f"elements[{i}].parameters.{pname}", el.id)
            if node is not None:
                gel.laws[pname] = node
        if el.initial is not None:
            if t.state is None:
                problems.append(
                    Diagnostic(
                        "unexpected-initial",
                        f"element {el.id}: a {t.name} has no state to start from",
                        elements=(el.id,),
                        field=f"elements[{i}].initial",
                    )
                )
            else:
                gel.initial = parse(el.initial, f"elements[{i}].initial", el.id)

    observers: dict[str, tuple[ex.Node, ex.Node]] = {}
    for i, obs in enumerate(doc.observers):
        integrand = parse(obs.integrand, f"observers[{i}].integrand")
        initial = parse(obs.initial, f"observers[{i}].initial")
        if integrand is not None and initial is not None:
            observers[obs.name] = (integrand, initial)

    outputs: dict[str, ex.Node] = {}
    for name, out in doc.outputs.items():
        node = parse(out.expression, f"outputs.{name}.expression")
        if node is not None:
            outputs[name] = node

    if problems:
        raise ModelError(problems + warnings)
    return Graph(doc, elements, bonds, parameters, observers, outputs, warnings)
