"""Element laws: what each element type does in the pipeline, one entry per type.

The element library (``bondstudio.elements.types``) says what an element type *is*: its ports,
its parameters and the name of its causality rule, as data the editor reads. ``ELEMENT_LAWS``
says what it *does*, in one place per type (as tldraw keeps one util per shape):

- ``causality``: its causality rule, the library's rule name with how SCAP propagates causal
  strokes through an element of the type (``bondstudio.pipeline.causality``);
- ``receives_effort``: whether it receives effort in its preferred causality (the fixed one of
  a source, the integral one of a storage element); None where it has no preference;
- ``equations``: the assignments it adds to the equation system (``bondstudio.pipeline.equations``);
- ``storage``: for I and C, the laws it may be given and the energy each stores;
- ``common``: for a junction, the variable all its bonds share (``e`` or ``f``);
- ``work``: whether, when works are asked for, the energy it ``delivers`` (sources, NCTF) or
  ``absorbs`` (R) since t = 0 is integrated as a state ``ID.W``. A storage element's is
  integrated only when its law is nonlinear (it then has no closed-form energy).

The table is checked against ``ELEMENT_TYPES`` when this module is imported: every type of the
library has its entry, every entry names a library type, and every entry's rule is the one the
library declares. (Module types are flattened into these before the pipeline sees them.)

Words: a graph element's ``laws`` are its parsed parameter expressions; an entry here is the
type's behaviour that uses them. The element's own effort and flow are those of its bond, the
flow counted positive when it points into the element.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass
from typing import Any, Literal, Protocol

from bondstudio.core import expressions as ex
from bondstudio.core.diagnostics import Diagnostic
from bondstudio.core.expressions import Node, Var, add, div, mul, num
from bondstudio.elements.types import ELEMENT_TYPES, CausalityRule
from bondstudio.pipeline.graph import Attachment, Graph, GraphElement

Variable = Literal["e", "f"]


# -- what the laws need of the stages that apply them -----------------------------------------


class CausalConflict(Exception):
    """A causal stroke that cannot be placed: the stroke contradicts one already placed."""

    def __init__(self, diagnostic: Diagnostic):
        self.diagnostic = diagnostic


class Strokes(Protocol):
    """What a causality rule needs of the assigner of causal strokes (SCAP)."""

    #: Sources whose fixed causality has had its turn (only theirs is enforced in propagation).
    placed: set[str]

    def receives(self, a: Attachment) -> bool | None: ...

    def set_receives(self, a: Attachment, value: bool, step: Any, via: str, queue: list[str]) -> None: ...

    def conflict_at(self, element_id: str, bond_id: str) -> Diagnostic: ...


class Causal(Protocol):
    """What the equations need of the causal graph."""

    #: Storage element id -> "integral" or "derivative".
    storage: dict[str, str]
    #: Resistor id -> "resistance" (given flow, returns effort) or "conductance".
    resistors: dict[str, str]

    def receives_effort(self, element: str, a: Attachment) -> bool: ...


class Equations(Protocol):
    """What an element's equations need of the equation builder."""

    problems: list[Diagnostic]
    #: The graph (a Stop checks the element it is bonded to).
    g: Graph
    #: Each junction's strong bond (the one bringing its common variable), as its laws found it.
    strong_bonds: dict[str, str]

    @property
    def causal(self) -> Causal: ...

    def assign(self, key: str, tree: Node, origin: str) -> None: ...

    def law(self, el: GraphElement, name: str) -> Node: ...

    def add_element_state(self, el: GraphElement) -> None: ...


Propagate = Callable[[Strokes, GraphElement, Any, list[str]], None]
Build = Callable[[Equations, GraphElement], None]


@dataclass(frozen=True)
class CausalRule:
    """A causality rule of the library (its name) and how strokes propagate through it."""

    name: CausalityRule
    propagate: Propagate


@dataclass(frozen=True)
class LinearLaw:
    """A storage element's linear law through its parameter ``m`` (inertance, compliance, stiffness)."""

    #: What it returns from its state ``x`` in integral causality: ``output(x, m)``.
    output: Callable[[Node, Node], Node]
    #: Its state from what it receives in derivative causality: ``state(received, m)``.
    state: Callable[[Node, Node], Node]
    #: The energy it stores as a function of its state: ``energy(x, m)``.
    energy: Callable[[Node, Node], Node]


@dataclass(frozen=True)
class StorageLaws:
    """The laws a storage element (I, C) may be given: linear ones, or one nonlinear law."""

    #: What it returns in integral causality (it integrates the other): I flow, C effort.
    returns: Variable
    #: Linear laws by parameter name (parameters of one choice: exactly one is given).
    linear: Mapping[str, LinearLaw]
    #: The parameter of its nonlinear law, a function of its state: I ``flow_law``, C ``effort_law``.
    nonlinear: str

    def linear_law(self, el: GraphElement) -> tuple[str, LinearLaw] | None:
        """The linear law the element is given (name, law), or None for its nonlinear law."""
        if self.nonlinear in el.laws:
            return None
        for name, law in self.linear.items():
            if name in el.laws:
                return name, law
        return None


@dataclass(frozen=True)
class ElementLaws:
    """What an element type does: see the module docstring for each entry."""

    causality: CausalRule
    receives_effort: bool | None
    equations: Build
    storage: StorageLaws | None = None
    common: Variable | None = None
    work: Literal["delivers", "absorbs"] | None = None


# -- causality rules ---------------------------------------------------------------------------


def _fixed(receives: bool) -> Propagate:
    """A source: once its turn has come, its bond must keep the stroke it imposes."""

    def propagate(s: Strokes, el: GraphElement, step: Any, queue: list[str]) -> None:
        a = el.attachments[0]
        value = s.receives(a)
        if value is not None and el.id in s.placed and value != receives:
            raise CausalConflict(s.conflict_at(el.id, a.bond))

    return propagate


def _free(s: Strokes, el: GraphElement, step: Any, queue: list[str]) -> None:
    """Storage and resistors force nothing on their own: SCAP's steps choose their causality."""


def _two_port(same: bool) -> Propagate:
    """A transformer passes the stroke through (``same`` False), a gyrator turns it round."""

    def propagate(s: Strokes, el: GraphElement, step: Any, queue: list[str]) -> None:
        p1, p2 = el.port("p1"), el.port("p2")
        v1, v2 = s.receives(p1), s.receives(p2)
        if v1 is not None and v2 is None:
            s.set_receives(p2, v1 if same else not v1, step, el.id, queue)
        elif v2 is not None and v1 is None:
            s.set_receives(p1, v2 if same else not v2, step, el.id, queue)
        elif v1 is not None and v2 is not None and (v1 == v2) != same:
            raise CausalConflict(s.conflict_at(el.id, p2.bond))

    return propagate


def _junction(strong: bool) -> Propagate:
    """Exactly one bond brings the common variable: the strong bond, whose receives-effort is
    ``strong`` (True at a 0-junction, whose strong bond brings the effort)."""

    def propagate(s: Strokes, el: GraphElement, step: Any, queue: list[str]) -> None:
        atts = el.attachments
        receives = s.receives
        hits: list[Attachment] = []
        open_: list[Attachment] = []
        for a in atts:  # (one pass: each junction is visited for every stroke reaching it)
            v = receives(a)
            if v is None:
                open_.append(a)
            elif v is strong:
                hits.append(a)
        if len(hits) > 1:
            raise CausalConflict(s.conflict_at(el.id, hits[-1].bond))
        if len(hits) == 1:
            for a in open_:
                s.set_receives(a, not strong, step, el.id, queue)
        elif len(open_) == 1:
            s.set_receives(open_[0], strong, step, el.id, queue)
        elif not open_ and atts:
            kind = "effort" if strong else "flow"
            raise CausalConflict(
                Diagnostic(
                    "causal-conflict",
                    f"{el.title}: no bond brings the common {kind}; the elements around it all impose "
                    f"{'flow' if strong else 'effort'} (redundant constraint)",
                    elements=(el.id,),
                    bonds=tuple(a.bond for a in atts),
                    hint="add a compliance or a resistor to one of its bonds",
                )
            )

    return propagate


FIXED_EFFORT = CausalRule("fixed-effort", _fixed(receives=False))
FIXED_FLOW = CausalRule("fixed-flow", _fixed(receives=True))
PREFERRED_INTEGRAL = CausalRule("preferred-integral", _free)
INDIFFERENT = CausalRule("indifferent", _free)
TRANSFORMER = CausalRule("transformer", _two_port(same=False))
GYRATOR = CausalRule("gyrator", _two_port(same=True))
COMMON_EFFORT = CausalRule("common-effort", _junction(strong=True))
COMMON_FLOW = CausalRule("common-flow", _junction(strong=False))


# -- equations ---------------------------------------------------------------------------------


def _E(bond: str) -> Var:
    return Var("e:" + bond)


def _F(bond: str) -> Var:
    return Var("f:" + bond)


def _sign(a: Attachment) -> Node:
    """+1 for a bond pointing into the element, -1 for one pointing out."""
    return num(1.0 if a.inward else -1.0)


def _signed(inward: bool, value: Node) -> Node:
    """``mul(_sign(a), value)`` for an attachment ``a`` that is ``inward`` or not: a variable is
    itself or its negation without the product's checks (the 18,000 signs of a 10,000-bond
    chain's laws)."""
    if type(value) is Var:
        return value if inward else ex.Op("neg", (value,))  # (what mul by 1 or -1 builds: neg(value))
    if isinstance(value, ex.Num):
        return mul(num(1.0 if inward else -1.0), value)
    return value if inward else ex.neg(value)  # (mul by 1 is the tree, by -1 its neg)


def own(el: GraphElement, var: Variable) -> Node:
    """A one-port's own effort or flow (the flow signed positive into it)."""
    a = el.bond
    return _E(a.bond) if var == "e" else _signed(a.inward, _F(a.bond))


def _set_own(b: Equations, el: GraphElement, var: Variable, value: Node) -> None:
    a = el.bond
    if var == "e":
        b.assign("e:" + a.bond, value, el.id)
    else:
        b.assign("f:" + a.bond, _signed(a.inward, value), el.id)


def _other(var: Variable) -> Variable:
    return "f" if var == "e" else "e"


def _source(parameter: str, var: Variable) -> Build:
    """A source sets its bond's variable, as drawn, to its law."""

    def equations(b: Equations, el: GraphElement) -> None:
        b.assign(f"{var}:" + el.bond.bond, b.law(el, parameter), el.id)

    return equations


def _storage(laws: StorageLaws) -> Build:
    """I and C: in integral causality the state integrates what the element receives and its
    law gives what it returns; in derivative causality its state follows from what it receives
    (solved from a nonlinear law) and it returns the state's time derivative."""

    returns, integrates = laws.returns, _other(laws.returns)

    def equations(b: Equations, el: GraphElement) -> None:
        x = Var("x:" + el.id)
        linear = laws.linear_law(el)
        if b.causal.storage.get(el.id) != "derivative":
            out = b.law(el, laws.nonlinear) if linear is None else linear[1].output(x, b.law(el, linear[0]))
            b.add_element_state(el)
            _set_own(b, el, returns, out)
            b.assign("dx:" + el.id, own(el, integrates), el.id)
            return
        if linear is None:
            law = b.law(el, laws.nonlinear)
            if x.key not in ex.variables(law):
                refuse_nonlinear_derivative(b, el)
                return
            # Its state solves law(x) = received. Written as the fixed point x = x - (law(x) - received),
            # it is a block of its own that the loop solver solves at every evaluation (Newton,
            # warm-started; exactly when the law is affine); its rate d:x follows by differentiating
            # that same assignment, law'(x) dx = d(received), a block linear in the rates.
            b.assign("x:" + el.id, ex.sub(x, ex.sub(law, own(el, returns))), el.id)
        else:
            b.assign("x:" + el.id, linear[1].state(own(el, returns), b.law(el, linear[0])), el.id)
        _set_own(b, el, integrates, Var("d:x:" + el.id))

    return equations


def refuse_nonlinear_derivative(b: Equations, el: GraphElement) -> None:
    """A storage element in derivative causality whose law does not read its state: what it
    receives is fixed, but nothing says which state it is at (its law has no inverse)."""
    law = "effort_law" if el.spec.type == "C" else "flow_law"
    state = el.spec.state or "x"
    b.problems.append(
        Diagnostic(
            "nonlinear-derivative-storage",
            f"element {el.id}: a {el.spec.name} in derivative causality is given its "
            f"{'effort' if law == 'effort_law' else 'flow'} by the graph, but its {law} does not read its "
            f"state {state}, so nothing fixes {state} (the law cannot be solved for it)",
            elements=(el.id,),
            bonds=(el.bond.bond,),
            field=f"elements[{el.index}].parameters.{law}",
            hint=f"make its {law} depend on {state}, or add a compliance (C) or a resistor (R) between it and the "
            "storage that fixes it",
        )
    )


def stop_input(element: str) -> str:
    """The key of a Stop's effort: an input the stepping loop owns (``bondstudio.solving.impacts``),
    0 while the stop is free, the contact effort while it rests."""
    return "in:" + element


def stop_limit(element: str, name: str) -> str:
    """The key of a Stop's ``lower``, ``upper`` or ``restitution`` (an expression of parameters)."""
    return f"stop:{element}:{name}"


def _stop(b: Equations, el: GraphElement) -> None:
    """Stop: its displacement q integrates its flow, as a C's does; its effort is its input
    (``stop_input``), which the stepping loop sets; its limits and restitution are assignments of
    parameters the loop reads. It must sit on a 1-junction, whose common flow it limits."""
    i = el.index
    junction = b.g.elements[b.g.other_end(el.bond.bond, el.id)]
    if junction.spec.type != "1":
        b.problems.append(
            Diagnostic(
                "stop-not-on-1-junction",
                f"element {el.id}: an end stop limits the flow of a 1-junction, but it is bonded to {junction.title}",
                elements=(el.id,),
                bonds=(el.bond.bond,),
                field=f"elements[{i}]",
                hint="bond the stop to the 1-junction of the velocity it limits",
            )
        )
        return
    limits = [name for name in ("lower", "upper") if name in el.laws]
    if not limits:
        b.problems.append(
            Diagnostic(
                "stop-without-limit",
                f"element {el.id}: an end stop needs a lower or an upper limit (or both)",
                elements=(el.id,),
                field=f"elements[{i}].parameters.lower",
                hint="give lower (a floor) or upper (a ceiling) as a number or a parameter expression",
            )
        )
        return
    b.add_element_state(el)
    b.assign("e:" + el.bond.bond, Var(stop_input(el.id)), el.id)
    b.assign("dx:" + el.id, own(el, "f"), el.id)
    for name in [*limits, "restitution"]:
        b.assign(stop_limit(el.id, name), b.law(el, name), el.id)


def _resistor(b: Equations, el: GraphElement) -> None:
    """R: given flow it returns effort (resistance causality), given effort it returns flow."""
    bond = el.bond.bond
    s = _sign(el.bond)
    flow = _signed(el.bond.inward, _F(bond))  # (mul(s, _F(bond)))
    i = el.index
    if b.causal.resistors.get(el.id) == "resistance":  # given flow, returns effort
        if "flow_law" in el.laws:
            tree = invert(b, el, b.law(el, "flow_law"), "e", _E(bond), flow, f"elements[{i}].parameters.flow_law")
            if tree is not None:
                b.assign("e:" + bond, tree, el.id)
            return
        if "effort_law" in el.laws:
            b.assign("e:" + bond, b.law(el, "effort_law"), el.id)
        else:
            b.assign("e:" + bond, mul(b.law(el, "resistance"), flow), el.id)
    else:  # given effort, returns flow
        if "effort_law" in el.laws:
            tree = invert(b, el, b.law(el, "effort_law"), "f", flow, _E(bond), f"elements[{i}].parameters.effort_law")
            if tree is not None:
                b.assign("f:" + bond, mul(s, tree), el.id)
            return
        if "flow_law" in el.laws:
            b.assign("f:" + bond, mul(s, b.law(el, "flow_law")), el.id)
        else:
            b.assign("f:" + bond, mul(s, div(_E(bond), b.law(el, "resistance"))), el.id)


def written_causality(el: GraphElement) -> Literal["resistance", "conductance"] | None:
    """The one causality a resistor's law can be used in as written, when the other would need
    it inverted: an effort law (e of f) that is not affine in f only in resistance causality, a
    flow law (f of e) not affine in e only in conductance causality. None for a linear resistance
    or an affine law, which serve both."""
    forms: tuple[tuple[str, str, Literal["resistance", "conductance"]], ...] = (
        ("effort_law", "f", "resistance"),
        ("flow_law", "e", "conductance"),
    )
    for name, variable, causality in forms:
        if name in el.laws:
            tree = _resolved(el.laws[name], variable)
            affine = ex.is_affine(tree, {"own"}) and "own" not in ex.variables(ex.diff(tree, "own"))
            return None if affine else causality
    return None


def _resolved(tree: Node, own: str) -> Node:
    """An unresolved law with its name ``own`` as the variable ``own`` and every other name and
    reference as a variable of its own (so that it can be differentiated)."""

    def replace(n: Node) -> Node | None:
        if isinstance(n, ex.Name):
            return Var("own" if n.name == own else "name:" + n.name)
        if isinstance(n, ex.Ref):
            return Var(f"ref:{n.owner}.{n.attr}")
        return None

    return ex.substitute(tree, replace)


def invert(b: Equations, el: GraphElement, law: Node, var: str, own: Node, given: Node, field_name: str) -> Node | None:
    """Solve ``given = law(own)`` for ``own`` when the law is affine in it; else report."""
    own_keys = ex.variables(own)
    if ex.is_affine(law, own_keys):
        (key,) = own_keys
        slope = ex.diff(law, key)
        if not ex.variables(slope) & own_keys:
            offset = ex.substitute(law, lambda n: ex.ZERO if isinstance(n, Var) and n.key == key else None)
            # law = offset + slope * key_value ; own = sign * key_value
            sign = 1.0 if own == Var(key) else -1.0
            return mul(num(sign), div(ex.sub(given, offset), slope))
    other = "effort" if var == "e" else "flow"
    b.problems.append(
        Diagnostic(
            "law-not-invertible",
            f"element {el.id}: its causality needs the {other} from the {'flow' if var == 'e' else 'effort'}, "
            f"but the nonlinear law cannot be solved for it",
            elements=(el.id,),
            bonds=(el.bond.bond,),
            field=field_name,
            hint=f"give the law as {'effort_law' if var == 'e' else 'flow_law'} instead, or add a storage element next to it",
        )
    )
    return None


def _transformer(alpha: bool) -> Build:
    """TF, MTF (and NCTF with ``alpha``): ``e1 = m e2``, ``f2 = m f1`` (NCTF: ``e1 = alpha m e2``)."""

    def equations(b: Equations, el: GraphElement) -> None:
        a1, a2 = el.port("p1"), el.port("p2")
        b1, b2 = a1.bond, a2.bond
        s1 = num(1.0 if a1.inward else -1.0)
        s2 = num(-1.0 if a2.inward else 1.0)
        m = b.law(el, "modulus")
        p2_receives = b.causal.receives_effort(el.id, a2)
        gain = mul(b.law(el, "alpha"), m) if alpha else m
        if p2_receives:
            b.assign("e:" + b1, mul(gain, _E(b2)), el.id)
            b.assign("f:" + b2, mul(mul(s2, s1), mul(m, _F(b1))), el.id)
        else:
            b.assign("e:" + b2, div(_E(b1), gain), el.id)
            b.assign("f:" + b1, mul(mul(s1, s2), div(_F(b2), m)), el.id)

    return equations


def _gyrator(b: Equations, el: GraphElement) -> None:
    """GY, MGY: ``e1 = r f2``, ``e2 = r f1``."""
    a1, a2 = el.port("p1"), el.port("p2")
    b1, b2 = a1.bond, a2.bond
    s1 = num(1.0 if a1.inward else -1.0)
    s2 = num(-1.0 if a2.inward else 1.0)
    m = b.law(el, "modulus")
    if not b.causal.receives_effort(el.id, a1):  # both ports impose effort
        b.assign("e:" + b1, mul(m, mul(s2, _F(b2))), el.id)
        b.assign("e:" + b2, mul(m, mul(s1, _F(b1))), el.id)
    else:
        b.assign("f:" + b1, mul(s1, div(_E(b2), m)), el.id)
        b.assign("f:" + b2, mul(s2, div(_E(b1), m)), el.id)


def _junction_equations(common: Variable) -> Build:
    """0 (``common`` e) and 1 (f): the strong bond's variable is shared by the others, and the
    other variable of the strong bond balances theirs (the sum of powers is zero)."""
    shared, summed = (_E, _F) if common == "e" else (_F, _E)

    brings_effort, prefix = common == "e", f"{common}:"

    def equations(b: Equations, el: GraphElement) -> None:
        atts = el.attachments
        receives_effort = b.causal.receives_effort
        strong = next(a for a in atts if receives_effort(el.id, a) == brings_effort)
        b.strong_bonds[el.id] = strong.bond
        value = shared(strong.bond)  # (one tree for every bond that shares it)
        for a in atts:
            if a is not strong:
                b.assign(prefix + a.bond, value, el.id)
        # each the product of -1, the strong bond's sign and its own (mul(num(...), summed(a.bond)))
        terms = [_signed(a.inward != strong.inward, summed(a.bond)) for a in atts if a is not strong]
        b.assign(f"{_other(common)}:" + strong.bond, add(*terms), el.id)

    return equations


# -- the table ---------------------------------------------------------------------------------


def _quadratic_over(x: Node, m: Node) -> Node:
    """x^2 / (2 m): the energy of an inertance (p^2/2I) or a compliance (q^2/2C)."""
    return div(mul(x, x), mul(num(2.0), m))


#: Laws ``output = x / m`` (f = p/I, e = q/C) with ``x = m * received`` and energy x^2/(2m).
_OVER = LinearLaw(lambda x, m: div(x, m), lambda given, m: mul(m, given), _quadratic_over)
#: The law ``e = K q`` with ``q = e / K`` and energy K q^2 / 2.
_STIFFNESS = LinearLaw(
    lambda x, m: mul(m, x), lambda given, m: div(given, m), lambda x, m: mul(mul(num(0.5), m), mul(x, x))
)

INERTIA = StorageLaws(returns="f", linear={"inertance": _OVER}, nonlinear="flow_law")
CAPACITOR = StorageLaws(returns="e", linear={"stiffness": _STIFFNESS, "compliance": _OVER}, nonlinear="effort_law")

ELEMENT_LAWS: dict[str, ElementLaws] = {
    "Se": ElementLaws(FIXED_EFFORT, False, _source("effort", "e"), work="delivers"),
    "Sf": ElementLaws(FIXED_FLOW, True, _source("flow", "f"), work="delivers"),
    "Stop": ElementLaws(FIXED_EFFORT, False, _stop),
    "I": ElementLaws(PREFERRED_INTEGRAL, True, _storage(INERTIA), storage=INERTIA),
    "C": ElementLaws(PREFERRED_INTEGRAL, False, _storage(CAPACITOR), storage=CAPACITOR),
    "R": ElementLaws(INDIFFERENT, None, _resistor, work="absorbs"),
    "TF": ElementLaws(TRANSFORMER, None, _transformer(alpha=False)),
    "MTF": ElementLaws(TRANSFORMER, None, _transformer(alpha=False)),
    "GY": ElementLaws(GYRATOR, None, _gyrator),
    "MGY": ElementLaws(GYRATOR, None, _gyrator),
    "NCTF": ElementLaws(TRANSFORMER, None, _transformer(alpha=True), work="delivers"),
    "0": ElementLaws(COMMON_EFFORT, None, _junction_equations("e"), common="e"),
    "1": ElementLaws(COMMON_FLOW, None, _junction_equations("f"), common="f"),
}


def check_laws(laws: Mapping[str, ElementLaws], types: Mapping[str, Any]) -> list[str]:
    """What is wrong between a table of laws and an element library: types without an entry,
    entries naming no type, rules other than the library's, storage laws for another type's
    parameters. Empty when they agree."""
    wrong = [f"element type {name!r} has no entry in ELEMENT_LAWS" for name in types if name not in laws]
    wrong += [f"ELEMENT_LAWS entry {name!r} names no element type of the library" for name in laws if name not in types]
    for name, entry in laws.items():
        spec = types.get(name)
        if spec is None:
            continue
        if entry.causality.name != spec.causality:
            wrong.append(f"{name}: ELEMENT_LAWS rule {entry.causality.name!r}, library rule {spec.causality!r}")
        if entry.storage is not None:
            for parameter in [*entry.storage.linear, entry.storage.nonlinear]:
                if spec.parameter(parameter) is None:
                    wrong.append(f"{name}: ELEMENT_LAWS storage law {parameter!r} is not a parameter of {name}")
    return wrong


def laws_of(el: GraphElement) -> ElementLaws:
    """The laws of a graph element's type."""
    return ELEMENT_LAWS[el.spec.type]


_problems = check_laws(ELEMENT_LAWS, ELEMENT_TYPES)
if _problems:  # a programming error: the library and its laws were edited apart
    raise ImportError("element laws disagree with the element library: " + "; ".join(_problems))
