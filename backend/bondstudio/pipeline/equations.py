"""Causal graph -> equation system: states and an ordered list of assignments.

Every bond has two variables, its effort ``e:BOND`` and its flow ``f:BOND``; causality says which
end computes each one. Each element contributes the assignments of the variables it outputs
(its constitutive law, a junction's sum, a two-port's relation), written as expression trees over
other variables, states (``x:ID``, ``obs:NAME``), parameters (``par:NAME``) and time ``t``.

The assignments are put in dependency order. What cannot be ordered -- an algebraic loop through
resistors, or a storage element in derivative causality whose effort depends on the rates of the
independent states -- forms a strongly connected block that is torn: a few variables are taken
as unknowns and solved at every evaluation (exactly when the block is linear in them, by Newton
otherwise). Derivative causality is handled by differentiating the storage element's input
along the assignments (forward mode), so a rigid transmission reflects the dependent inertia onto
the independent one without any state of its own.

Nothing here depends on parameter values: they stay symbols (``par:NAME``), so one system serves
every parameter change.
"""

from __future__ import annotations

from collections import defaultdict
from dataclasses import dataclass, field
from functools import cached_property

import numpy as np
from scipy.sparse import csr_matrix
from scipy.sparse.csgraph import connected_components

from bondstudio.core import expressions as ex
from bondstudio.core.budget import checkpoint
from bondstudio.core.diagnostics import Diagnostic, ModelError
from bondstudio.core.expressions import Node, Var, add, mul, neg, num
from bondstudio.pipeline.causality import CausalGraph
from bondstudio.pipeline.graph import GraphElement
from bondstudio.pipeline.laws import ELEMENT_LAWS, own
from bondstudio.pipeline.tables import PREFIX as DATA
from bondstudio.pipeline.tables import Table, data_key, tables_of


@dataclass(frozen=True)
class State:
    key: str  # x:ID or obs:NAME
    name: str  # JA.p, Ks1.q, thetaA
    kind: str  # p, q or observer
    element: str | None
    initial: Node  # over par: keys
    rate: str  # key of the assignment that is its time derivative

    def to_dict(self) -> dict:
        return {"name": self.name, "kind": self.kind, "element": self.element}


@dataclass
class Loop:
    """A block of assignments that depend on each other, solved for its tear variables."""

    index: int
    tears: list[str]
    order: list[str]  # the other members, in order, given the tears
    linear: bool


@dataclass
class EquationSystem:
    causal: CausalGraph
    states: list[State]
    parameters: list[str]
    parameter_trees: dict[str, Node]
    assignments: dict[str, Node]
    #: Evaluation order: assignment keys and Loops.
    order: list[str | Loop]
    alias: dict[str, str]
    outputs: dict[str, str]  # output name -> key
    energies: dict[str, str | None]  # storage element -> key of its energy (None: integrate e*f)
    display: dict[str, str]  # key -> symbol of the junction variables shown in the equations
    diagnostics: list[Diagnostic] = field(default_factory=list)
    #: The element whose law or junction gave each assignment (for tracing equations back).
    origins: dict[str, str] = field(default_factory=dict)
    #: The junction whose common variable each display key is.
    display_junctions: dict[str, str] = field(default_factory=dict)
    #: A nonlinear storage element's law as a function of its own state ``x:ID`` and parameters
    #: only (its effort for a C, its flow for an I): the energy at the start is its integral from 0.
    energy_laws: dict[str, Node] = field(default_factory=dict)
    #: The data set columns the assignments read (``data:NAME.COLUMN``), with their samples.
    tables: dict[str, Table] = field(default_factory=dict)

    def key_of(self, key: str) -> str:
        """The key that holds a variable's value after aliases are followed."""
        return self.alias.get(key, key)

    @property
    def loops(self) -> list[Loop]:
        return [b for b in self.order if isinstance(b, Loop)]

    @cached_property
    def jacobian_sparsity(self) -> csr_matrix:
        """Which states each state's rate can depend on: the pattern of the Jacobian d(rate_i)/dx_j.

        Read off the assignments in evaluation order (a torn loop depends, as a whole, on what any
        of its members reads), so it is a superset of the true pattern at every state and time.
        Implicit integrators group the columns that share no row and estimate the Jacobian with one
        right-hand-side evaluation per group instead of one per state.
        """
        index = {st.key: i for i, st in enumerate(self.states)}
        depends: dict[str, frozenset[int]] = {}

        def of(variables) -> set[int]:
            out: set[int] = set()
            for v in variables:
                v = self.key_of(v)
                if v in index:
                    out.add(index[v])
                else:
                    out |= depends.get(v, frozenset())
            return out

        for block in self.order:
            if isinstance(block, str):
                depends[block] = frozenset(of(ex.variables(self.assignments[block])))
                continue
            members = block.tears + block.order
            outside = {v for k in members for v in ex.variables(self.assignments[k])} - set(members)
            shared = frozenset(of(outside))
            for k in members:
                depends[k] = shared
        rows, cols = [], []
        for i, st in enumerate(self.states):
            rate = self.key_of(st.rate)
            for j in of([rate]) if rate not in depends else depends[rate]:
                rows.append(i)
                cols.append(j)
        n = len(self.states)
        return csr_matrix((np.ones(len(rows), dtype=bool), (rows, cols)), shape=(n, n))

    @cached_property
    def latex(self) -> tuple[list[dict], list[dict]]:
        """The state equations and the definitions of the junction variables they use, as LaTeX."""
        return _latex(self)


#: What a law may read: everything, or only parameters (see ``_Builder.resolve``).
_ALL = frozenset({"all"})
_PARAMETERS = frozenset({"par"})


def _E(bond: str) -> Var:
    return Var("e:" + bond)


def _F(bond: str) -> Var:
    return Var("f:" + bond)


class _Builder:
    def __init__(self, causal: CausalGraph):
        self.causal = causal
        self.g = causal.graph
        self.assignments: dict[str, Node] = {}
        self.origin: dict[str, str] = {}
        self.states: list[State] = []
        self.problems: list[Diagnostic] = []
        self.state_keys: set[str] = set()
        self.rates: dict[str, str] = {}  # state key -> rate key
        #: Parameters that follow measured data, with their expanded expressions (see ``follow``).
        self.following: dict[str, Node] = {}
        #: Resolved trees by (id of the parsed tree, what it may read, its element's own
        #: variables): the parse of a text is one tree (``expressions.parse`` caches it), and
        #: the 10,000 laws of a 10,000-bond chain are a few texts. Kept only for a tree that
        #: read none of its element's own variables and raised no problem, with the parsed tree
        #: itself (so that its id cannot be another's).
        self.resolved: dict[tuple[int, frozenset[str], tuple[str, ...]], tuple[Node, Node]] = {}
        self.strong_bonds: dict[str, str] = {}  # junction -> its strong bond (laws.Equations)

    def assign(self, key: str, tree: Node, origin: str) -> None:
        if key in self.assignments:
            raise AssertionError(f"{key} assigned twice ({self.origin[key]}, {origin})")
        self.assignments[key] = tree
        self.origin[key] = origin

    # -- names -------------------------------------------------------------------------------
    def resolve(
        self,
        node: Node,
        field_name: str,
        element: GraphElement | None = None,
        allow: frozenset[str] = frozenset({"all"}),
    ) -> Node:
        """Resolve the Names and Refs of a parsed tree to variables, or report what is unknown."""
        g = self.g
        spec = element.spec.parameter(field_name.rsplit(".", 1)[-1]) if element is not None else None
        own_variables = spec.variables if spec is not None else ()
        memo = (id(node), allow, own_variables)
        hit = self.resolved.get(memo)
        if hit is not None and hit[0] is node:
            return hit[1]
        locals_ = set(own_variables)
        problems = len(self.problems)
        read_own: list[bool] = []  # (whether the tree read one of its element's own variables)

        def fail(msg: str, pos: int, hint: str | None = None) -> None:
            who = f"element {element.id}, " if element else ""
            self.problems.append(
                Diagnostic(
                    "unknown-name",
                    f"{who}{field_name}: {msg} at position {pos}",
                    elements=(element.id,) if element else (),
                    field=field_name,
                    hint=hint,
                )
            )

        def replace(n: Node) -> Node | None:
            if isinstance(n, ex.Name):
                name = n.name
                if name in locals_ and element is not None:
                    read_own.append(True)
                    return self.element_variable(element, name)
                if name == "t" and "all" in allow:
                    return Var("t")
                if name in g.parameters:
                    return Var("par:" + name)
                if "all" in allow:
                    if name in g.observers:
                        return Var("obs:" + name)
                    if name in g.outputs:
                        return Var("out:" + name)
                    fail(
                        f"unknown name {name!r}",
                        n.position,
                        f"add a model parameter named {name} (the editor offers to create it), "
                        "or name a parameter, observer or output that exists",
                    )
                else:
                    fail(f"{name!r} is not a parameter (only parameters may be used here)", n.position)
                return ex.ZERO
            if isinstance(n, ex.Ref):
                if "data" in allow and n.owner in g.doc.datasets:  # (a parameter following data)
                    resolved = self.reference(n.owner, n.attr)
                    if isinstance(resolved, str):
                        fail(resolved, n.position)
                        return ex.ZERO
                    return resolved
                if "all" not in allow and n.owner in g.doc.datasets:
                    fail(
                        f"{n.owner}.{n.attr} is a measured column, which changes in time, and this value is a "
                        "constant (only parameters)",
                        n.position,
                        f"define a parameter that reads it (g = {n.owner}.{n.attr}) and use that here: a parameter "
                        "follows the column wherever a law reads it (an initial value, read once, cannot)",
                    )
                    return ex.ZERO
                if "all" not in allow:
                    fail(f"{n.owner}.{n.attr} cannot be used here (only parameters)", n.position)
                    return ex.ZERO
                resolved = self.reference(n.owner, n.attr)
                if isinstance(resolved, str):
                    fail(resolved, n.position)
                    return ex.ZERO
                return resolved
            return None

        out = ex.substitute(node, replace)
        if not read_own and len(self.problems) == problems:
            self.resolved[memo] = (node, out)
        return out

    def element_variable(self, el: GraphElement, name: str) -> Node:
        """A one-port's own variable named in its law: its effort, its flow (signed positive
        into it) or its state (p or q)."""
        if name in ("e", "f"):
            return own(el, "e" if name == "e" else "f")
        return Var("x:" + el.id)

    def reference(self, owner: str, attr: str) -> Node | str:
        g = self.g
        dataset = g.doc.datasets.get(owner)
        if dataset is not None:  # NAME.COLUMN: a measured column at the current time
            if attr not in dataset.columns:
                return f"data set {owner} has no column {attr!r} (it has: {', '.join(dataset.columns)})"
            return Var(data_key(owner, attr))
        if owner in g.bonds:
            if attr in ("e", "f"):
                return _E(owner) if attr == "e" else _F(owner)
            return f"bond {owner} has no {attr!r}: use {owner}.e or {owner}.f"
        el = g.elements.get(owner)
        if el is None:
            return f"{owner!r} is not an element, bond or data set"
        t = el.spec
        want = ELEMENT_LAWS[el.spec.type].common
        if want is not None:  # a junction
            if attr != want:
                return f"{owner}.{attr} is not defined for a {t.name} (use {owner}.{want}, or a bond id)"
            strong = next(a for a in el.attachments if self.causal.receives_effort(el.id, a) == (want == "e"))
            return _E(strong.bond) if attr == "e" else _F(strong.bond)
        if t.is_two_port:
            return f"{owner}.{attr} is ambiguous for a two-port: use the id of one of its bonds"
        if attr in ("e", "f"):  # a one-port's ID.e, ID.f are those of its bond, as drawn
            return _E(el.bond.bond) if attr == "e" else _F(el.bond.bond)
        if attr != t.state:
            return (
                f"{owner}.{attr} is not defined: a {t.name} has {'no state' if t.state is None else 'state ' + t.state}"
            )
        return Var("x:" + el.id)

    def law(self, el: GraphElement, name: str) -> Node:
        spec = el.spec.parameter(name)
        allow = _ALL if (el.spec.modulated or (spec is not None and spec.kind == "law")) else _PARAMETERS
        node = el.laws[name]
        # (``resolve``'s memo, looked up before its field's name is written)
        hit = self.resolved.get((id(node), allow, spec.variables if spec is not None else ()))
        if hit is not None and hit[0] is node:
            return hit[1]
        return self.resolve(node, f"elements[{el.index}].parameters.{name}", el, allow)

    # -- elements ----------------------------------------------------------------------------
    def build(self) -> None:
        for el in self.g.elements.values():
            ELEMENT_LAWS[el.spec.type].equations(self, el)
        for i, (name, (integrand, initial)) in enumerate(self.g.observers.items()):
            key = "obs:" + name
            self.add_state(
                State(
                    key,
                    name,
                    "observer",
                    None,
                    self.resolve(initial, f"observers[{i}].initial", allow=frozenset({"par"})),
                    "dobs:" + name,
                )
            )
            self.assign("dobs:" + name, self.resolve(integrand, f"observers[{i}].integrand"), name)
        for name, tree in self.g.outputs.items():
            self.assign("out:" + name, self.resolve(tree, f"outputs.{name}.expression"), name)

    def add_state(self, state: State) -> None:
        self.states.append(state)
        self.state_keys.add(state.key)
        self.rates[state.key] = state.rate

    def initial(self, el: GraphElement) -> Node:
        if el.initial is None:
            return ex.ZERO
        i = el.index
        return self.resolve(el.initial, f"elements[{i}].initial", el, frozenset({"par"}))

    def add_element_state(self, el: GraphElement) -> None:
        """The state ``x:ID`` of a storage element in integral causality (its ``p`` or ``q``)."""
        state = el.spec.state or "x"
        self.add_state(State("x:" + el.id, f"{el.id}.{state}", state, el.id, self.initial(el), "dx:" + el.id))

    def work_states(self) -> None:
        """The work ``ID.W`` each source and NCTF delivers and each resistor absorbs since t = 0
        (``ELEMENT_LAWS``' ``work``), as states of their own."""
        for el in self.g.elements.values():
            laws = ELEMENT_LAWS[el.spec.type]
            work = laws.work
            # a storage element with a nonlinear law has no closed-form energy: integrate it too
            if laws.storage is not None and not laws.storage.linear.keys() & el.laws.keys():
                work = "absorbs"
            if work is None:
                continue
            power_in = add(*[mul(num(1.0 if a.inward else -1.0), mul(_E(a.bond), _F(a.bond))) for a in el.attachments])
            self.add_state(State("w:" + el.id, f"{el.id}.W", "work", el.id, ex.ZERO, "dw:" + el.id))
            self.assign("dw:" + el.id, power_in if work == "absorbs" else neg(power_in), el.id)

    # -- parameters that follow measured data -------------------------------------------------
    def follow(self, following: dict[str, Node]) -> None:
        """Put the expression of each parameter that follows a measured column in time (its own
        or through other parameters) where the laws read it, so it varies as the column does; an
        initial value, read once, cannot follow one."""
        self.following = following
        if not following:
            return
        for key, tree in self.assignments.items():
            self.assignments[key] = _inlined(tree, following)
        for st in self.states:
            reads = sorted(v[4:] for v in ex.variables(st.initial) if v[4:] in following and v.startswith("par:"))
            if reads:
                self.problems.append(
                    Diagnostic(
                        "initial-follows-data",
                        f"{f'element {st.element}: ' if st.element else ''}the initial value of {st.name} reads "
                        f"{reads[0]}, which follows a measured column in time and has no one value to start from",
                        elements=(st.element,) if st.element else (),
                        field=f"parameters.{reads[0]}.value",
                        hint="start from a parameter of its own (a number)",
                    )
                )

    # -- time derivatives for derivative causality ------------------------------------------
    def derivatives(self) -> None:
        """Define every ``d:KEY`` that an assignment reads, by forward-mode differentiation."""
        if "derivative" not in self.causal.storage.values():
            return  # (only a storage element in derivative causality reads a rate: laws.py, d:x:ID)
        # (each tree's by name: a set's order is the hash seed's, and so would the new keys' be)
        pending = [
            k
            for tree in list(self.assignments.values())
            for k in sorted(v for v in ex.variables(tree) if v.startswith("d:"))
        ]
        while pending:
            checkpoint()  # (a deadline of the analysis budget, see bondstudio.core.budget)
            dkey = pending.pop()
            if dkey in self.assignments:
                continue
            key = dkey[2:]
            if key in self.state_keys:
                self.assign(dkey, Var(self.rates[key]), "d/dt")
                continue
            tree = self.assignments.get(key)
            if tree is None:
                raise AssertionError(f"no assignment for {key}")
            terms = []
            for u in sorted(ex.variables(tree)):
                if u.startswith("par:"):
                    continue
                if u.startswith(DATA):
                    self.problems.append(_data_rate(u, self.origin.get(key)))
                    continue
                partial = ex.diff(tree, u)
                if partial == ex.ZERO:
                    continue
                if u == "t":
                    terms.append(partial)
                    continue
                terms.append(mul(partial, Var("d:" + u)))
                pending.append("d:" + u)
            self.assign(dkey, add(*terms), "d/dt")


def _following(trees: dict[str, Node]) -> dict[str, Node]:
    """The parameters whose value reads a measured column (``data:``), directly or through other
    parameters, each with its expression expanded down to columns, numbers and constant
    parameters (the parameters have no cycles, checked before)."""
    reads = {n: {v[4:] for v in ex.variables(t) if v.startswith("par:")} for n, t in trees.items()}
    following = {n for n, t in trees.items() if any(v.startswith(DATA) for v in ex.variables(t))}
    grown = True
    while grown:
        more = {n for n in trees if n not in following and reads[n] & following}
        following |= more
        grown = bool(more)
    expanded: dict[str, Node] = {}

    def expand(name: str) -> Node:
        if name not in expanded:
            expanded[name] = ex.substitute(
                trees[name],
                lambda m: (
                    expand(m.key[4:])
                    if isinstance(m, Var) and m.key[4:] in following and m.key.startswith("par:")
                    else None
                ),
            )
        return expanded[name]

    return {n: expand(n) for n in sorted(following)}


def _inlined(tree: Node, following: dict[str, Node]) -> Node:
    """A tree with each parameter that follows data replaced by its expanded expression."""
    if not following:
        return tree
    if not any(v.startswith("par:") and v[4:] in following for v in ex.variables(tree)):
        return tree
    return ex.substitute(
        tree,
        lambda m: (
            following[m.key[4:]] if isinstance(m, Var) and m.key.startswith("par:") and m.key[4:] in following else None
        ),
    )


def _data_rate(key: str, origin: str | None) -> Diagnostic:
    """A measured column met where the equations need its rate (a storage element in derivative
    causality driven by it): the samples have no derivative worth integrating."""
    column = key[len(DATA) :]
    return Diagnostic(
        "data-rate",
        f"{f'element {origin}: ' if origin else ''}the equations need the time derivative of the measured column "
        f"{column} (a storage element in derivative causality is driven by it)",
        elements=(origin,) if origin else (),
        hint="drive the storage element through a resistor, or give it integral causality",
    )


def _aliases(assignments: dict[str, Node]) -> dict[str, str]:
    alias: dict[str, str] = {}
    for key, tree in assignments.items():
        # a data column is read by a call, not a slot: a variable equal to it keeps its assignment
        if isinstance(tree, Var) and not tree.key.startswith(DATA):
            alias[key] = tree.key
    # follow chains
    for key in list(alias):
        target = alias[key]
        if target not in alias:
            continue  # (most: no chain to follow)
        seen = {key}
        while target in alias and target not in seen:
            seen.add(target)
            target = alias[target]
        alias[key] = target
    return alias


def _order(assignments: dict[str, Node], deps: dict[str, set[str]]) -> list[str | Loop]:
    """Assignments in dependency order; strongly connected blocks become Loops."""
    acyclic = _acyclic(list(assignments), deps)
    if acyclic is not None:
        return list(acyclic)
    return _order_blocks(assignments, deps)


def _acyclic(keys: list[str], deps: dict[str, set[str]]) -> list[str] | None:
    """``_order_blocks``'s order where no assignment reads itself, through others or directly
    (every block is one assignment), found without the blocks: each assignment is its own block,
    taken in the same turn (a 10,000-bond chain's 14,000 assignments, a third of the cost of
    ordering them). None where there is a loop."""
    return _acyclic_order(keys, deps)


def _order_blocks(assignments: dict[str, Node], deps: dict[str, set[str]]) -> list[str | Loop]:
    """``_order`` by the strongly connected blocks of the assignments: a block of several
    members, or of one that reads itself, is a Loop."""
    keys = list(assignments)
    index = {k: i for i, k in enumerate(keys)}
    rows, cols = [], []
    for k in keys:
        for d in deps[k]:
            if d in index:
                rows.append(index[d])
                cols.append(index[k])
    n = len(keys)
    graph = csr_matrix((np.ones(len(rows)), (rows, cols)), shape=(n, n))
    ncomp, label_array = connected_components(graph, directed=True, connection="strong")
    labels: list[int] = label_array.tolist()  # (reading a numpy array item by item cost 0.1 s at 10,000 bonds)
    members: dict[int, list[str]] = defaultdict(list)
    for k in keys:
        members[labels[index[k]]].append(k)
    # Kahn's algorithm on the condensed graph
    indeg = [0] * ncomp
    succ: dict[int, set[int]] = defaultdict(set)
    for r, c in zip(rows, cols):
        lr, lc = labels[r], labels[c]
        if lr != lc and lc not in succ[lr]:
            succ[lr].add(lc)
            indeg[lc] += 1
    first = [0] * ncomp  # each component by the position of its first member (all different)
    for c, ks in members.items():
        first[c] = index[ks[0]]
    ready = [c for c in range(ncomp) if indeg[c] == 0]
    ready.sort(key=first.__getitem__, reverse=True)
    out: list[str | Loop] = []
    loops = 0
    while ready:
        checkpoint()
        comp = ready.pop()
        ks = members[comp]
        if len(ks) == 1 and ks[0] not in deps[ks[0]]:
            out.append(ks[0])
        else:
            out.append(_tear(ks, deps, assignments, loops))
            loops += 1
        after = succ[comp]
        for nxt in sorted(after, key=first.__getitem__, reverse=True) if len(after) > 1 else after:
            indeg[nxt] -= 1
            if indeg[nxt] == 0:
                ready.append(nxt)
    return out


def _tear(keys: list[str], deps: dict[str, set[str]], assignments: dict[str, Node], index: int) -> Loop:
    """Choose tear variables that make the block acyclic, and the order of the rest.

    Every walk here goes by the members' positions in ``keys`` (the assignments' order) or by
    their names, never by a set's: a set of strings iterates in an order that Python's hash
    seed decides, so two processes (two workers) would order a loop, and print its source and
    its ``value_keys``, differently."""
    inside = set(keys)
    tears: list[str] = []
    remaining = list(keys)
    while True:
        left = set(remaining)
        sub = {k: deps[k] & left for k in remaining}
        order = _acyclic_order(remaining, sub)
        if order is not None:
            break
        # pick the member read by most others in the block and reading most of it
        readers = defaultdict(int)
        for ds in sub.values():
            for d in ds:
                readers[d] += 1
        best = max(sorted(remaining), key=lambda k: (readers[k] * max(1, len(sub[k])), k.startswith("e:")))
        tears.append(best)
        remaining.remove(best)
    linear = all(ex.is_affine(assignments[k], inside) for k in keys)
    return Loop(index, tears, order, linear)


def _acyclic_order(keys: list[str], deps: dict[str, set[str]]) -> list[str] | None:
    """``keys`` with each after those of them it reads (``deps``), or None where some read each
    other in a circle (or one itself). The walk goes by position in ``keys``, never by a set's
    order, which Python's hash seed decides: of the keys ready at once, the earliest first, and
    the keys a key frees before the older ones (a stack). So every process (every worker) gives
    the same order and the same printed source (``tests/engine/test_hash_seed.py``)."""
    index = {k: i for i, k in enumerate(keys)}
    n = len(keys)
    indeg = [0] * n
    succ: list[list[int]] = [[] for _ in range(n)]
    for i, k in enumerate(keys):
        ds = deps[k]
        if k in ds:
            return None
        for d in ds:
            j = index.get(d)
            if j is not None:
                succ[j].append(i)
                indeg[i] += 1
    ready = [i for i in range(n - 1, -1, -1) if indeg[i] == 0]
    out: list[str] = []
    while ready:
        checkpoint()
        i = ready.pop()
        out.append(keys[i])
        after = succ[i]
        for nxt in sorted(after, reverse=True) if len(after) > 1 else after:
            indeg[nxt] -= 1
            if indeg[nxt] == 0:
                ready.append(nxt)
    return out if len(out) == n else None


def derive_equations(causal: CausalGraph, work: bool = False) -> EquationSystem:
    """Build the equation system of a causal graph; raise ModelError if it cannot be built.

    With ``work``, the energy delivered by each source and NCTF and dissipated by each resistor
    since t = 0 is integrated as a state of its own (``ID.W``), for an exact energy balance.
    """
    if not causal.ok:
        raise ModelError(causal.diagnostics)
    b = _Builder(causal)
    b.build()
    _check_output_cycles(b)
    if work:
        b.work_states()
    g = causal.graph
    parameter_trees = {}
    for name, tree in g.parameters.items():
        parameter_trees[name] = b.resolve(tree, f"parameters.{name}.value", allow=frozenset({"par", "data"}))
    if not b.problems:
        _check_parameter_cycles(parameter_trees)
        b.follow(_following(parameter_trees))
    if not b.problems:
        b.derivatives()
    if b.problems:
        raise ModelError(b.problems)

    energies: dict[str, str | None] = {}
    energy_laws: dict[str, Node] = {}
    for el in g.elements.values():
        checkpoint()
        storage = ELEMENT_LAWS[el.spec.type].storage
        if storage is None:
            continue
        x = Var("x:" + el.id)
        linear = storage.linear_law(el)
        if linear is not None:
            name, law = linear
            tree = law.energy(x, b.law(el, name))
        else:
            energies[el.id] = None  # nonlinear law: energy integrated from e*f on the result
            if storage.nonlinear in el.laws:  # (in derivative causality x:ID is solved for, as a value)
                tree = b.law(el, storage.nonlinear)
                if all(v == x.key or v.startswith("par:") for v in ex.variables(tree)):
                    energy_laws[el.id] = tree
            continue
        b.assign("E:" + el.id, _inlined(tree, b.following), el.id)
        energies[el.id] = "E:" + el.id

    alias = _aliases(b.assignments)
    _check_alias_cycles(b, alias)
    assignments = {}
    reads: dict[str, set[str]] = {}
    for key, tree in b.assignments.items():
        if key in alias:
            continue
        assignments[key], reads[key] = ex.renamed_reading(tree, alias)
    deps = {k: {v for v in vs if v in assignments} for k, vs in reads.items()}
    order = _order(assignments, deps)
    read = {v for vs in reads.values() for v in vs if v.startswith(DATA)} if g.doc.datasets else set()
    del reads

    diagnostics = list(causal.diagnostics)
    for block in order:
        if isinstance(block, Loop) and not block.linear:
            origins = sorted({b.origin[k] for k in block.tears + block.order if b.origin.get(k) not in (None, "d/dt")})
            diagnostics.append(
                Diagnostic(
                    "nonlinear-algebraic-loop",
                    f"nonlinear algebraic loop through {', '.join(origins)}: solved by Newton iteration at every step",
                    severity="info",
                    elements=tuple(o for o in origins if o in g.elements),
                )
            )

    display = {}
    display_junctions = {}
    for el in g.elements.values():
        common = ELEMENT_LAWS[el.spec.type].common
        if common is not None and len(el.attachments) >= 3:  # a junction
            strong = b.strong_bonds.get(el.id)  # (what ``reference`` finds, found by its laws)
            if strong is not None:
                common_key = f"{common}:{strong}"
            else:
                ref = b.reference(el.id, common)
                assert isinstance(ref, Var)  # (a junction's common variable is always defined)
                common_key = ref.key
            key = alias.get(common_key, common_key)
            if key in assignments:
                display_junctions[key] = el.id
                display[key] = ex.latex_name(el.doc.label) if el.doc.label else (ex.latex_subscripted(common, el.id))

    return EquationSystem(
        causal=causal,
        states=b.states,
        parameters=list(g.parameters),
        parameter_trees=parameter_trees,
        assignments=assignments,
        order=order,
        alias=alias,
        outputs={name: alias.get("out:" + name, "out:" + name) for name in g.outputs},
        energies=energies,
        energy_laws=energy_laws,
        display=display,
        diagnostics=diagnostics,
        origins={k: o for k, o in b.origin.items() if o in g.elements},
        display_junctions=display_junctions,
        tables=tables_of(g.doc.datasets, read),
    )


def _check_alias_cycles(b: _Builder, alias: dict[str, str]) -> None:
    """Variables defined only as equal to each other in a circle (bonds closing a loop of like
    junctions, or a source equal to itself) have no value: report them rather than fail later."""
    if not any(target in alias for target in alias.values()):
        return
    direct = {k: t.key for k, t in b.assignments.items() if isinstance(t, Var)}
    cyclic = []
    for k in direct:
        seen, node = set(), direct[k]
        while node in direct and node not in seen and node != k:
            seen.add(node)
            node = direct[node]
        if node == k:
            cyclic.append(k)
    g = b.g
    bonds = sorted({k.split(":", 1)[1] for k in cyclic if k[:2] in ("e:", "f:")})
    origins = sorted({b.origin[k] for k in cyclic if b.origin.get(k) in g.elements})
    junctions = [o for o in origins if g.elements[o].spec.is_junction]
    where = f"close a loop of junctions {', '.join(junctions)}" if junctions else f"at {', '.join(origins)}"
    b.problems.append(
        Diagnostic(
            "undetermined-loop",
            f"bonds {', '.join(bonds)} {where} in which a variable is only equal to itself; nothing fixes its value",
            elements=tuple(origins),
            bonds=tuple(bonds),
            hint="merge the junctions of the loop into one, or remove one of its bonds"
            if junctions
            else "give the expression a value that does not refer to itself",
        )
    )
    raise ModelError(b.problems)


def _check_output_cycles(b: _Builder) -> None:
    """Outputs defined in terms of each other (or themselves) have no value: report them."""
    deps = {
        k: {v for v in ex.variables(t) if v.startswith("out:")}
        for k, t in b.assignments.items()
        if k.startswith("out:")
    }
    while True:
        free = [k for k, d in deps.items() if not d & deps.keys()]
        if not free:
            break
        for k in free:
            del deps[k]
    if deps:
        names = sorted(k[4:] for k in deps)
        b.problems.append(
            Diagnostic(
                "output-cycle",
                f"outputs {', '.join(names)} are defined in terms of each other (or themselves)",
                field=f"outputs.{names[0]}.expression",
                hint="define one of them from model variables",
            )
        )


def _check_parameter_cycles(trees: dict[str, Node]) -> None:
    deps = {k: {v[4:] for v in ex.variables(t)} for k, t in trees.items()}
    if _acyclic_order(list(deps), {k: d & set(trees) for k, d in deps.items()}) is None:
        cyclic = sorted(k for k, d in deps.items() if d)
        raise ModelError(
            [
                Diagnostic(
                    "parameter-cycle",
                    f"parameters {', '.join(cyclic)} are defined in terms of each other in a circle",
                    field="parameters",
                    hint="give one of them a number",
                )
            ]
        )


def parameter_order(system: EquationSystem) -> list[str]:
    """Parameter names in an order where each comes after the ones its expression uses."""
    deps = {
        k: {v[4:] for v in ex.variables(t)} & set(system.parameter_trees) for k, t in system.parameter_trees.items()
    }
    order = _acyclic_order(list(deps), deps)
    assert order is not None
    return order


# --------------------------------------------------------------------------------------------
# LaTeX


def _symbol_factory(system: EquationSystem):
    states = {s.key: s for s in system.states}

    def symbol(key: str) -> str:
        if key in system.display:
            return system.display[key]
        if key == "t":
            return "t"
        if key.startswith(DATA):  # a measured column at time t: torque.tau(t)
            column = key[len(DATA) :].replace("_", "\\_")
            return rf"\mathrm{{{column}}}(t)"
        kind, _, name = key.partition(":")
        if kind == "x":
            st = states.get(key)
            el = system.causal.graph.elements.get(name)  # (a storage element in derivative causality)
            return ex.latex_subscripted(st.kind if st else (el.spec.state if el and el.spec.state else "x"), name)
        if kind == "dx":
            st = states.get("x:" + name)
            return ex.latex_subscripted(rf"\dot{{{st.kind if st else 'x'}}}", name)
        if kind in ("dobs", "d"):
            base = ex.latex_name(name) if kind == "dobs" else symbol(name)
            head, sep, tail = base.partition("_")
            return rf"\dot{{{head}}}{sep}{tail}"
        if kind in ("par", "obs", "out"):
            return ex.latex_name(name)
        if kind == "in":  # an end stop's effort, which the stepping loop sets
            return ex.latex_subscripted("e", name)
        return ex.latex_subscripted(kind, name)

    return symbol


def _latex(system: EquationSystem) -> tuple[list[dict], list[dict]]:
    """State equations and definitions as LaTeX, each traced to the bonds and elements it uses.

    Every equation and definition carries ``bonds`` and ``elements``; an equation whose right
    side is a sum also has ``terms``, each term with its own LaTeX, bonds and elements (so that a
    click on a term can highlight where it came from)."""
    symbol = _symbol_factory(system)
    keep = set(system.display)
    for loop in system.loops:
        keep.update(loop.tears)
    memo: dict[str, Node] = {}
    cones: dict[str, frozenset[str]] = {}
    aliases: dict[str, list[str]] = defaultdict(list)
    for k, target in system.alias.items():
        aliases[target].append(k)

    def inline(key: str, depth: int = 0) -> Node:
        if key in memo:
            return memo[key]
        tree = system.assignments[key]
        if depth > 200:
            return tree
        used = {key}

        def rep(n: Node) -> Node | None:
            if (
                isinstance(n, Var)
                and n.key in system.assignments
                and n.key not in keep
                and not n.key.startswith("out:")
            ):
                sub = inline(n.key, depth + 1)
                used.update(cones[n.key])
                return sub
            if isinstance(n, Var):
                used.add(n.key)
            return None

        memo[key] = ex.substitute(tree, rep)
        cones[key] = frozenset(used)
        return memo[key]

    # A loop linear in its one tear is shown solved for it (the reduced equation a reader writes:
    # the fluid piston's (I_f + A^2 m)); a storage element's state in derivative causality with a
    # nonlinear law is shown as the constraint it solves (law(q) = what it receives).
    solved: dict[str, Node] = {}
    constraints: dict[str, str] = {}
    for loop in system.loops:
        if len(loop.tears) != 1:
            continue
        (tear,) = loop.tears
        implicit = inline(tear)
        if loop.linear:
            tree = ex.solved_for(implicit, tear)
            if tree is not None:
                solved[tear] = tree
        elif not loop.order and tear.startswith("x:") and isinstance(implicit, ex.Op) and implicit.op == "sum":
            z = Var(tear)
            if implicit.args[0] == z:  # x = x - (law(x) - received), see laws._storage
                rest = implicit.args[1:]
                law = ex.tidy(ex.neg(ex.add(*(t for t in rest if tear in ex.variables(t)))))
                received = ex.tidy(ex.add(*(t for t in rest if tear not in ex.variables(t))))
                constraints[tear] = f"{ex.to_latex(law, symbol)} = {ex.to_latex(received, symbol)}"

    def trace(keys) -> dict[str, list[str]]:
        """Bonds and elements behind a set of keys. A junction variable shown by its symbol
        stands for its junction, not for every bond that shares it."""
        bonds, elements = set(), set()
        for k in keys:
            if k in system.display_junctions:
                elements.add(system.display_junctions[k])
                continue
            for a in (k, *aliases.get(k, ())):
                if a[:2] in ("e:", "f:"):
                    bonds.add(a[2:])
                if a in system.origins:
                    elements.add(system.origins[a])
        return {"bonds": sorted(bonds), "elements": sorted(elements)}

    def term_keys(term: Node, rate_cone: frozenset[str]) -> set[str]:
        """The keys whose (inlined) trees make up one term of a sum, by structural match."""
        found = {n.key for n in ex.walk(term) if isinstance(n, Var)}
        nodes = set(ex.walk(term))
        for k in rate_cone:
            tree = memo.get(k)
            if tree is not None and not isinstance(tree, Var) and (tree in nodes or ex.neg(tree) in nodes):
                found.add(k)
                found.update(c for c in cones[k] if c not in system.display_junctions or c in found)
        return found

    equations = []
    for st in system.states:
        rate = system.key_of(st.rate)
        rhs = solved.get(rate) or (inline(rate) if rate in system.assignments else Var(rate))
        cone = cones.get(rate, frozenset({rate}))
        if st.key.startswith("x:"):
            lhs = symbol("dx:" + st.key[2:])
        elif st.kind == "work":
            lhs = rf"\dot{{W}}_{{{st.element}}}"
        else:
            base, sep, sub = ex.latex_name(st.name).partition("_")
            lhs = rf"\dot{{{base}}}{sep}{sub}"
        entry = {"state": st.name, "latex": f"{lhs} = {ex.to_latex(rhs, symbol)}", **trace(cone | {st.key})}
        if isinstance(rhs, ex.Op) and rhs.op == "sum" and len(system.assignments) <= 5000:
            entry["terms"] = [{"latex": ex.to_latex(term, symbol), **trace(term_keys(term, cone))} for term in rhs.args]
        equations.append(entry)
    definitions = []
    for block in system.order:
        keys = [block] if isinstance(block, str) else block.tears
        for key in keys:
            if key in keep:
                implicit = r" \quad\text{(solved with its loop)}" if not isinstance(block, str) else ""
                tree = inline(key)
                if key in solved:
                    tree, implicit = solved[key], ""
                text = f"{symbol(key)} = {ex.to_latex(tree, symbol)}{implicit}"
                if key in constraints:
                    text = rf"{constraints[key]} \quad\text{{(solved for }}{symbol(key)}\text{{ at every step)}}"
                definitions.append(
                    {
                        "name": symbol(key),
                        "latex": text,
                        **trace(cones.get(key, frozenset({key}))),
                    }
                )
    return equations, definitions
