"""Dimension check: every law, parameter and value of a graph read with its units (as 20-sim does).

The check gives warnings, never errors: a model with a unit mistake still runs. Each warning
names the element (or parameter, observer, output) and the field, with the units found:
``R1.effort_law: adds N to N·m``, ``R1.resistance: is kg, expected N·s/m (effort/flow)``.

How the bonds get their units. Every bond has an effort dimension E and a flow dimension F with
E·F a power (W). All bonds of a junction share them (a 0-junction's efforts are equal, so its
flows are too). Each one-port says what E/F is (an R's resistance is E/F, a C's compliance is
F·s/E, a source's law is E or F), so bonds joined by junctions form a *class* whose dimensions
are the most weighted of its elements' votes (a source's law weighs most, then a storage, then a
resistor; the model's domain, when not generic, weighs least). Two-ports carry the dimensions
across with their modulus (``e1 = m e2``, ``f2 = m f1``; ``e1 = r f2``). Every element is then
checked against its bonds' dimensions, so a single wrong unit among right ones is the one named.

Inside an expression, ``+``, ``-``, comparisons and the operands of ``min``/``max``/``clip``/``where``
need equal dimensions; ``*`` and ``/`` combine them; ``sin``, ``exp``, ``log``... need a dimensionless
argument; ``sqrt`` halves. A number is dimensionless in a product and takes the dimension it is
added to or compared with (``max(q, 0)``, ``q - 0.01``). What is not known (a parameter without
a unit, a bond no element fixes) checks nothing.
"""

from __future__ import annotations

import heapq
from dataclasses import dataclass, field
from fractions import Fraction

from bondstudio.core import expressions as ex
from bondstudio.core import units as u
from bondstudio.core.budget import checkpoint
from bondstudio.core.diagnostics import Diagnostic
from bondstudio.pipeline.graph import Graph, GraphElement


class _Free:
    """A number: dimensionless in a product, any dimension in a sum or comparison."""

    def __repr__(self) -> str:
        return "FREE"


FREE = _Free()
#: A dimension, unknown (None) or a number's (FREE).
Dim = u.Dimension | _Free | None

TIME = u.dimension("s")
POWER = u.dimension("W")
#: The dimensions of each domain's effort and flow (document.py's Domain).
DOMAINS: dict[str, tuple[str, str]] = {
    "rotation": ("N m", "1/s"),
    "translation": ("N", "m/s"),
    "electrical": ("V", "A"),
    "hydraulic": ("Pa", "m^3/s"),
}
#: The most unit warnings one analysis gives (the rest are counted in the last one).
MAX_WARNINGS = 50
_WEIGHT = {"source": 3.0, "storage": 2.0, "resistor": 1.0}
_ANGULAR = frozenset({"sin", "cos", "tan", "sinh", "cosh", "tanh", "exp", "log", "log10", "asin", "acos", "atan"})


def _of_time_only(node: ex.Node) -> bool:
    """Whether an expression reads no name but t (``pi*t``, ``2*(t - 0.5)``)."""
    return all(isinstance(n, ex.Name) and n.name == "t" for n in ex.names(node))


def _half(a: u.Dimension) -> u.Dimension | None:
    return u.power(a, Fraction(1, 2))


def _from_ratio(ratio: u.Dimension) -> tuple[u.Dimension, u.Dimension] | None:
    """(E, F) from E/F, with E·F a power."""
    effort, flow = _half(u.mul(POWER, ratio)), _half(u.div(POWER, ratio))
    return None if effort is None or flow is None else (effort, flow)


def _from_effort(effort: u.Dimension) -> tuple[u.Dimension, u.Dimension]:
    return effort, u.div(POWER, effort)


def _from_flow(flow: u.Dimension) -> tuple[u.Dimension, u.Dimension]:
    return u.div(POWER, flow), flow


@dataclass
class _Context:
    """Where an expression is read: whose own variables it may use, and what it reports to."""

    who: str
    name: str
    path: str | None
    elements: tuple[str, ...]
    own: dict[str, Dim] = field(default_factory=dict)


@dataclass
class UnitCheck:
    """The dimension check of one graph (``check_units`` runs it)."""

    graph: Graph
    domain: str = "generic"
    #: Flattened element id -> the id of the document's element it came from (a module instance).
    origin: dict[str, str] = field(default_factory=dict)
    warnings: list[Diagnostic] = field(default_factory=list)
    _parent: dict[str, str] = field(default_factory=dict)
    _class: dict[str, tuple[u.Dimension, u.Dimension]] = field(default_factory=dict)
    _parameters: dict[str, Dim] = field(default_factory=dict)
    _busy: set[str] = field(default_factory=set)
    _dropped: int = 0
    #: While an element's field is read: its context and what is reported about it (memoised).
    _sink: tuple[_Context, list[str]] | None = None
    _memo: dict[tuple[object, ...], tuple[Dim, tuple[str, ...]]] = field(default_factory=dict)
    _votes: dict[tuple[object, ...], tuple[u.Dimension, u.Dimension] | None] = field(default_factory=dict)
    _expected: dict[tuple[object, ...], Dim] = field(default_factory=dict)
    #: Elements checked without a warning, by what the check reads of them (see check_element).
    _quiet: set[tuple[object, ...]] = field(default_factory=set)

    # -- reporting ---------------------------------------------------------------------------
    def warn(self, code: str, message: str, elements: tuple[str, ...], path: str | None, hint: str | None) -> None:
        if len(self.warnings) >= MAX_WARNINGS:
            self._dropped += 1
            return
        self.warnings.append(Diagnostic(code, message, "warning", elements=elements, field=path, hint=hint))

    # -- bond classes ------------------------------------------------------------------------
    def find(self, bond: str) -> str:
        root = bond
        while self._parent.get(root, root) != root:
            root = self._parent[root]
        while bond != root:  # path compression
            self._parent[bond], bond = root, self._parent[bond]
        return root

    def union(self, a: str, b: str) -> None:
        ra, rb = self.find(a), self.find(b)
        if ra != rb:
            self._parent[rb] = ra

    def bond_dims(self, bond: str) -> tuple[u.Dimension, u.Dimension] | None:
        return self._class.get(self.find(bond))

    # -- units of names ------------------------------------------------------------------------
    def unit_text(self, text: str, who: str, path: str, elements: tuple[str, ...] = ()) -> Dim:
        """A unit as written (None when none is given, or it is not a unit: then a warning)."""
        if not text.strip():
            return None
        try:
            return u.dimension(text)
        except u.UnitError as exc:
            shown = text if len(text) <= 40 else text[:40] + "..."
            self.warn(
                "unknown-unit",
                f"{who}: the unit {shown!r} is not read: {exc}",
                elements,
                path,
                "write an SI unit such as 'N m', 'kg m^2', 'N s/m', 'rad/s' ('-' for none)",
            )
            return None

    def parameter(self, name: str) -> Dim:
        if name in self._parameters:
            return self._parameters[name]
        doc = self.graph.doc.parameters.get(name)
        if doc is None or name in self._busy:
            return None
        self._busy.add(name)
        path = f"parameters.{name}"
        declared = self.unit_text(doc.unit, f"parameter {name}", f"{path}.unit")
        node = self.graph.parameters.get(name)
        found: Dim = None
        if node is not None and not isinstance(node, ex.Num):
            found = self.dim(node, _Context(f"parameter {name}", "value", f"{path}.value", ()))
        self._busy.discard(name)
        if isinstance(declared, tuple) and isinstance(found, tuple) and declared != found:
            self.mismatch(f"parameter {name}", "value", f"{path}.value", (), found, declared, doc.unit)
        result = declared if declared is not None else found if isinstance(found, tuple) else None
        self._parameters[name] = result
        return result

    def name_dim(self, n: ex.Name, ctx: _Context) -> Dim:
        name = n.name
        if name in ctx.own:
            return ctx.own[name]
        if name == "t":
            return TIME
        if name in ("inf", "nan"):
            return FREE
        if name in self.graph.doc.parameters:
            return self.parameter(name)
        for i, obs in enumerate(self.graph.doc.observers):
            if obs.name == name:
                return self.unit_text(obs.unit, f"observer {name}", f"observers[{i}].unit")
        out = self.graph.doc.outputs.get(name)
        if out is not None:
            return self.unit_text(out.unit, f"output {name}", f"outputs.{name}.unit")
        return None

    def ref_dim(self, n: ex.Ref) -> Dim:
        g = self.graph
        dataset = g.doc.datasets.get(n.owner)
        if dataset is not None:
            column = dataset.columns.get(n.attr)
            if column is None:
                return None
            return self.unit_text(column.unit, f"data set {n.owner}", f"datasets.{n.owner}.columns.{n.attr}.unit")
        if n.owner in g.bonds:
            bond = n.owner
        else:
            el = g.elements.get(n.owner)
            if el is None or not el.attachments or el.spec.is_two_port:
                return None
            bond = el.attachments[0].bond
        dims = self.bond_dims(bond)
        if dims is None:
            return None
        effort, flow = dims
        return {"e": effort, "f": flow, "p": u.mul(effort, TIME), "q": u.mul(flow, TIME)}.get(n.attr)

    # -- expressions -------------------------------------------------------------------------
    def dim(self, node: ex.Node, ctx: _Context) -> Dim:
        """The dimension of an expression, warning about each part whose units do not agree."""
        if isinstance(node, ex.Num):
            return FREE
        if isinstance(node, ex.Name):
            return self.name_dim(node, ctx)
        if isinstance(node, ex.Ref):
            return self.ref_dim(node)
        if not isinstance(node, ex.Op):
            return None
        op, args = node.op, node.args
        if op in ("sum", "+", "-", "%"):
            return self.same([self.dim(a, ctx) for a in args], ctx, "adds", "to")
        if op == "neg":
            return self.dim(args[0], ctx)
        if op in ex.COMPARE:
            self.same([self.dim(a, ctx) for a in args], ctx, "compares", "with")
            return FREE
        if op in ex.LOGIC:
            for a in args:
                self.dim(a, ctx)
            return FREE
        if op == "*":
            return self.product([self.dim(a, ctx) for a in args], 1)
        if op == "/":
            a, b = self.dim(args[0], ctx), self.dim(args[1], ctx)
            return self.product([a, b], -1)
        if op == "**":
            return self.raise_to(args[0], args[1], ctx)
        if op in ("min", "max", "clip"):
            return self.same([self.dim(a, ctx) for a in args], ctx, f"takes the {op} of", "and")
        if op == "where":
            self.dim(args[0], ctx)
            return self.same([self.dim(a, ctx) for a in args[1:]], ctx, "chooses between", "and")
        if op in ("abs", "ramp"):
            return self.dim(args[0], ctx)
        if op in ("sign", "step"):
            self.dim(args[0], ctx)
            return FREE
        if op == "pulse":
            self.same([self.dim(a, ctx) for a in args], ctx, "pulses", "over")
            return FREE
        if op == "atan2":
            self.same([self.dim(a, ctx) for a in args], ctx, "takes atan2 of", "and")
            return FREE
        if op == "sqrt":
            a = self.dim(args[0], ctx)
            return _half(a) if isinstance(a, tuple) else a
        if op in _ANGULAR:
            a = self.dim(args[0], ctx)
            if a == TIME and _of_time_only(args[0]):
                return FREE  # sin(pi*t), exp(-2*t): its numbers are read as 1/s, as people write it
            if isinstance(a, tuple) and a != u.DIMENSIONLESS:
                self.report(ctx, f"takes {op} of {u.show(a)} (it needs a number without a unit)")
            return FREE
        for a in args:
            self.dim(a, ctx)
        return None

    def same(self, dims: list[Dim], ctx: _Context, verb: str, joint: str) -> Dim:
        known = [d for d in dims if isinstance(d, tuple)]
        if not known:
            return FREE if all(d is FREE for d in dims) else None
        first = known[0]
        other = next((d for d in known if d != first), None)
        if other is not None:
            self.report(ctx, f"{verb} {u.show(other)} {joint} {u.show(first)}")
            return None
        return first

    @staticmethod
    def product(dims: list[Dim], last: int) -> Dim:
        if any(d is None for d in dims):
            return None
        if all(d is FREE for d in dims):
            return FREE
        out = u.DIMENSIONLESS
        for i, d in enumerate(dims):
            if isinstance(d, tuple):
                out = u.mul(out, d) if (last == 1 or i < len(dims) - 1) else u.div(out, d)
        return out

    def raise_to(self, base: ex.Node, exponent: ex.Node, ctx: _Context) -> Dim:
        b, e = self.dim(base, ctx), self.dim(exponent, ctx)
        if isinstance(e, tuple) and e != u.DIMENSIONLESS:
            self.report(ctx, f"raises to a power of {u.show(e)} (a power needs a number without a unit)")
        if not isinstance(b, tuple) or b == u.DIMENSIONLESS:
            return b
        if isinstance(exponent, ex.Num):
            return u.power(b, Fraction(exponent.value).limit_denominator(u.SCALE))
        if isinstance(exponent, ex.Op) and exponent.op == "neg" and isinstance(exponent.args[0], ex.Num):
            return u.power(b, -Fraction(exponent.args[0].value).limit_denominator(u.SCALE))
        self.report(ctx, f"raises {u.show(b)} to a power that is not a number")
        return None

    def report(self, ctx: _Context, what: str) -> None:
        if self._sink is not None and ctx is self._sink[0]:
            self._sink[1].append(what)
            return
        self.warn(
            "unit-mismatch",
            f"{ctx.who}.{ctx.name}: {what}",
            ctx.elements,
            ctx.path,
            "check the units of the parameters and variables this expression reads",
        )

    def mismatch(
        self, who: str, fname: str, path: str | None, elements: tuple[str, ...], found: Dim, want: Dim, what: str
    ) -> None:
        if not isinstance(found, tuple) or not isinstance(want, tuple) or found == want:
            return
        self.warn(
            "unit-mismatch",
            f"{who}.{fname}: is {u.show(found)}, expected {u.show(want)} ({what})",
            elements,
            path,
            "check the units of the parameters this field reads",
        )

    # -- elements ----------------------------------------------------------------------------
    def read(self, node: ex.Node, ctx: _Context) -> Dim:
        """``dim`` of an element's field, memoised on the expression and the element's own
        dimensions (the cells of a chain read the same laws), its warnings re-told for each."""
        key = (node, tuple(sorted(ctx.own.items())))
        hit = self._memo.get(key)
        if hit is None:
            self._sink = (ctx, [])
            try:
                found = self.dim(node, ctx)
                hit = (found, tuple(self._sink[1]))
            finally:
                self._sink = None
            self._memo[key] = hit
        for what in hit[1]:
            self.report(ctx, what)
        return hit[0]

    def context(self, el: GraphElement, name: str) -> _Context:
        outer = self.origin.get(el.id, el.id)
        path = f"elements[{el.index}].parameters.{name}" if outer == el.id else None
        own: dict[str, Dim] = {}
        if not el.spec.is_two_port and el.attachments:
            dims = self.bond_dims(el.attachments[0].bond)
            if dims is not None:
                effort, flow = dims
                own = {"e": effort, "f": flow, "p": u.mul(effort, TIME), "q": u.mul(flow, TIME)}
            else:
                own = {"e": None, "f": None, "p": None, "q": None}
        return _Context(el.id, name, path, (outer,), own)

    def expected(self, unit: str, effort: u.Dimension, flow: u.Dimension) -> Dim:
        """An element library unit (``effort*time/flow``) in the dimensions of a bond."""
        if unit.strip() == "-":
            return u.DIMENSIONLESS
        key = (unit, effort, flow)
        if key not in self._expected:
            self._expected[key] = self._expected_now(unit, effort, flow)
        return self._expected[key]

    def _expected_now(self, unit: str, effort: u.Dimension, flow: u.Dimension) -> Dim:
        try:
            node = ex.parse(unit)
        except ex.ExpressionError:
            return None
        env = {"effort": effort, "flow": flow, "time": TIME}
        quiet = UnitCheck(self.graph)
        return quiet.dim(node, _Context("", "", None, (), own=dict(env)))

    def vote(self, el: GraphElement) -> tuple[u.Dimension, u.Dimension] | None:
        """What a one-port says its bond's (E, F) is, from laws that read no bond."""
        key = (el.spec.type, *el.laws.items())
        if key not in self._votes:
            self._votes[key] = self._vote_now(el)
        return self._votes[key]

    def _vote_now(self, el: GraphElement) -> tuple[u.Dimension, u.Dimension] | None:
        quiet = UnitCheck(self.graph, _parameters=self._parameters)
        ctx = _Context(el.id, "", None, (), {"e": None, "f": None, "p": None, "q": None})
        t = el.spec.type
        for name, node in el.laws.items():
            d = quiet.dim(node, ctx)
            if not isinstance(d, tuple) or quiet.warnings:
                continue
            if t == "Se" and name == "effort" or name == "effort_law":
                return _from_effort(d)
            if t == "Sf" and name == "flow" or name == "flow_law":
                return _from_flow(d)
            if name == "resistance":
                return _from_ratio(d)
            if name == "inertance":
                return _from_ratio(u.div(d, TIME))
            if name == "compliance":
                return _from_ratio(u.div(TIME, d))
            if name == "stiffness":
                return _from_ratio(u.mul(d, TIME))
            if name in ("lower", "upper"):
                return _from_flow(u.div(d, TIME))
        return None

    def assign(self) -> None:
        """Give each class of bonds its dimensions: the class with the most weighted vote first,
        each decided class voting across its two-ports with the weight it was decided by, so
        a lone wrong unit beyond a transformer is outvoted by the evidence carried to it."""
        g = self.graph
        for b in g.bonds:
            self._parent.setdefault(b, b)
        for el in g.elements.values():
            if el.spec.is_junction and el.attachments:
                first = el.attachments[0].bond
                for a in el.attachments[1:]:
                    self.union(first, a.bond)
        votes: dict[str, dict[tuple[u.Dimension, u.Dimension], float]] = {}
        for el in g.elements.values():
            checkpoint()
            if el.spec.is_junction or el.spec.is_two_port or not el.attachments:
                continue
            v = self.vote(el)
            if v is not None:
                root = self.find(el.attachments[0].bond)
                counter = votes.setdefault(root, {})
                counter[v] = counter.get(v, 0.0) + _WEIGHT.get(el.spec.category, 1.0)
        if self.domain in DOMAINS:
            effort, flow = (u.dimension(x) for x in DOMAINS[self.domain])
            for root in {self.find(b) for b in g.bonds}:
                counter = votes.setdefault(root, {})
                counter[(effort, flow)] = counter.get((effort, flow), 0.0) + 0.5
        touching = self.two_ports()
        heap = [(-max(c.values()), root) for root, c in votes.items()]
        heapq.heapify(heap)
        while heap:
            checkpoint()
            weight, root = heapq.heappop(heap)
            if root in self._class or -weight != max(votes[root].values()):
                continue  # decided already, or a stale entry (the class got more votes since)
            counter = votes[root]
            self._class[root] = max(counter, key=lambda d: counter[d])  # the first of the most
            for el, m in touching.get(root, ()):
                other, dims = self.carried(el, m, root)
                if other is None or dims is None or other in self._class:
                    continue
                more = votes.setdefault(other, {})
                more[dims] = more.get(dims, 0.0) - weight
                heapq.heappush(heap, (-max(more.values()), other))

    def two_ports(self) -> dict[str, list[tuple[GraphElement, u.Dimension]]]:
        """Each class -> the two-ports with a modulus of known dimension that touch it."""
        touching: dict[str, list[tuple[GraphElement, u.Dimension]]] = {}
        for el in self.graph.elements.values():
            node = el.laws.get("modulus")
            if not el.spec.is_two_port or len(el.attachments) != 2 or node is None:
                continue
            m = self.dim(node, _Context(el.id, "modulus", None, ()))
            m = u.DIMENSIONLESS if m is FREE else m
            if isinstance(m, tuple):
                for a in el.attachments:
                    touching.setdefault(self.find(a.bond), []).append((el, m))
        return touching

    def carried(
        self, el: GraphElement, m: u.Dimension, root: str
    ) -> tuple[str | None, tuple[u.Dimension, u.Dimension] | None]:
        """The class on a two-port's other side from ``root`` and its dimensions through it."""
        r1, r2 = self.find(el.port("p1").bond), self.find(el.port("p2").bond)
        gyrator = el.spec.causality == "gyrator"
        effort, flow = self._class[root]
        if root == r1 and r2 != r1:  # e1 = m e2, f2 = m f1; gyrator e1 = r f2
            return r2, _from_flow(u.div(effort, m)) if gyrator else _from_flow(u.mul(flow, m))
        if root == r2 and r1 != r2:  # e1 = m e2; gyrator e2 = r f1
            return r1, _from_flow(u.div(effort, m)) if gyrator else _from_effort(u.mul(effort, m))
        return None, None

    def check_element(self, el: GraphElement) -> None:
        """Warn about each field of an element whose units disagree with its bonds'. An element
        like one checked already without a warning (same type, laws, initial value and bonds'
        dimensions: the cells of a chain) is not read again, since it would give none."""
        t = el.spec
        if t.is_junction:
            return
        like = (t.type, el.initial, *el.laws.items(), *((a.port, self.bond_dims(a.bond)) for a in el.attachments))
        if like in self._quiet:
            return
        told = len(self.warnings) + self._dropped
        self._check_fields(el)
        if len(self.warnings) + self._dropped == told:
            self._quiet.add(like)

    def _check_fields(self, el: GraphElement) -> None:
        t = el.spec
        for name, node in el.laws.items():
            checkpoint()
            spec = t.parameter(name)
            if spec is None:
                continue
            ctx = self.context(el, name)
            found = self.read(node, ctx)
            want: Dim = None
            if t.is_two_port:
                if len(el.attachments) != 2:
                    continue
                d1, d2 = self.bond_dims(el.port("p1").bond), self.bond_dims(el.port("p2").bond)
                if name == "modulus" and d1 is not None and d2 is not None:
                    want = u.div(d1[0], d2[1]) if t.causality == "gyrator" else u.div(d1[0], d2[0])
                elif spec.unit == "-":
                    want = u.DIMENSIONLESS
                what = "e1/f2" if t.causality == "gyrator" else "e1/e2"
                if spec.unit == "-" and name != "modulus":
                    what = "a number"
            else:
                dims = self.bond_dims(el.attachments[0].bond) if el.attachments else None
                if dims is None:
                    want = u.DIMENSIONLESS if spec.unit == "-" else None
                else:
                    want = self.expected(spec.unit, *dims)
                what = spec.unit if spec.unit != "-" else "a number"
            if found is FREE:
                continue
            self.mismatch(ctx.who, name, ctx.path, ctx.elements, found, want, what)
        if el.initial is not None and t.state is not None and el.attachments:
            dims = self.bond_dims(el.attachments[0].bond)
            ctx = self.context(el, "initial")
            ctx.path = f"elements[{el.index}].initial" if ctx.path else None
            found = self.read(el.initial, ctx)
            if dims is not None:
                state = u.mul(dims[0] if t.state == "p" else dims[1], TIME)
                self.mismatch(ctx.who, "initial", ctx.path, ctx.elements, found, state, t.state)

    def check(self) -> list[Diagnostic]:
        g = self.graph
        for name in g.doc.parameters:
            self.parameter(name)
        self.assign()
        for el in g.elements.values():
            self.check_element(el)
        for i, (name, (integrand, _initial)) in enumerate(g.observers.items()):
            obs = g.doc.observers[i] if i < len(g.doc.observers) else None
            declared = self.unit_text(obs.unit, f"observer {name}", f"observers[{i}].unit") if obs else None
            found = self.dim(integrand, _Context(name, "integrand", f"observers[{i}].integrand", ()))
            if isinstance(found, tuple) and isinstance(declared, tuple):
                self.mismatch(
                    name, "integrand", f"observers[{i}].integrand", (), u.mul(found, TIME), declared, "its unit"
                )
        for name, node in g.outputs.items():
            out = g.doc.outputs.get(name)
            declared = self.unit_text(out.unit, f"output {name}", f"outputs.{name}.unit") if out else None
            found = self.dim(node, _Context(name, "expression", f"outputs.{name}.expression", ()))
            self.mismatch(name, "expression", f"outputs.{name}.expression", (), found, declared, "its unit")
        if self._dropped:
            self.warnings.append(
                Diagnostic("unit-mismatch", f"{self._dropped} more unit warnings not listed", "warning")
            )
        return self.warnings


def check_units(graph: Graph, domain: str = "generic", origin: dict[str, str] | None = None) -> list[Diagnostic]:
    """The unit warnings of a graph (see the module's docstring); never raises for a model."""
    return UnitCheck(graph, domain, origin or {}).check()


def bond_units(graph: Graph, domain: str = "generic") -> dict[str, tuple[str, str]]:
    """Each bond's effort and flow units as the check finds them (SI base units), where known."""
    check = UnitCheck(graph, domain)
    check.assign()
    out: dict[str, tuple[str, str]] = {}
    for b in graph.bonds:
        dims = check.bond_dims(b)
        if dims is not None:
            out[b] = (u.show(dims[0]), u.show(dims[1]))
    return out


def series_units(graph: Graph, domain: str = "generic") -> dict[str, str]:
    """The unit of each result series the check can tell (for a CSV header, ``thetaA [rad]``):
    ``t``, each bond's ``.e``, ``.f`` and ``.P``, each storage element's state and energy, and the
    observers and outputs (their own unit as written when it is a unit, else the one found)."""
    check = UnitCheck(graph, domain)
    for name in graph.doc.parameters:
        check.parameter(name)
    check.assign()
    out: dict[str, str] = {"t": "s"}
    for b in graph.bonds:
        dims = check.bond_dims(b)
        if dims is not None:
            out[f"{b}.e"], out[f"{b}.f"], out[f"{b}.P"] = u.show(dims[0]), u.show(dims[1]), "W"
    for el in graph.elements.values():
        state = el.spec.state
        dims = check.bond_dims(el.attachments[0].bond) if state and el.attachments else None
        if state and dims is not None:
            out[f"{el.id}.{state}"] = u.show(u.mul(dims[0] if state == "p" else dims[1], TIME))
            out[f"{el.id}.E"] = "J"
    for i, (name, (integrand, _initial)) in enumerate(graph.observers.items()):
        obs = graph.doc.observers[i] if i < len(graph.doc.observers) else None
        found = check.dim(integrand, _Context(name, "integrand", None, ()))
        shown = _declared(obs.unit if obs else "") or (u.show(u.mul(found, TIME)) if isinstance(found, tuple) else None)
        if shown:
            out[name] = shown
    for name, node in graph.outputs.items():
        out_doc = graph.doc.outputs.get(name)
        found = check.dim(node, _Context(name, "expression", None, ()))
        shown = _declared(out_doc.unit if out_doc else "") or (u.show(found) if isinstance(found, tuple) else None)
        if shown:
            out[name] = shown
    return out


def _declared(text: str) -> str | None:
    """A unit as its author wrote it, when it is one (``rad``, ``N m``)."""
    try:
        u.dimension(text)
    except u.UnitError:
        return None
    return text.strip() or None


__all__ = ["FREE", "MAX_WARNINGS", "UnitCheck", "bond_units", "check_units", "series_units"]
