"""The analysis's fast paths (issue #17: 10,000 bonds under 0.5 s) give what the plain ones give.

Each fast path is compared with the plain code it replaced, kept here: the variables a tree
reads (a loop by hand against ``walk``), aliases followed (``renamed`` against ``substitute``),
an element type's parameter (an index against the linear search), ``point`` compiled on its
first call (against the source that has it from the start), renaming and reading in one walk,
a law's text resolved once for every element, a bond's sign without a product, the order
without strongly connected blocks where nothing loops, and, with all the plain versions
put back at once, the whole analysis of every library model and of chains: the same causality,
steps, states, assignments, order and LaTeX equations.
"""

from __future__ import annotations

import math
import sys
import time
from pathlib import Path

import numpy as np
import pytest

import bondstudio as bs
from bondstudio.core import expressions as ex
from bondstudio.elements.types import ELEMENT_TYPES, ElementType
from bondstudio.pipeline import compiler
from bondstudio.pipeline.analysis import analyze
from bondstudio.settings import REPO_ROOT
from tests.engine.engine_helpers import bond, el, model

sys.path.insert(0, str(REPO_ROOT / "bench"))
from chain import chain_document  # noqa: E402

LIBRARY = sorted((REPO_ROOT / "models").glob("*.json"))


def plain_variables(node: ex.Node) -> set[str]:
    return {n.key for n in ex.walk(node) if isinstance(n, ex.Var)}


def plain_renamed(node: ex.Node, names) -> ex.Node:
    return ex.substitute(node, lambda n: ex.Var(names[n.key]) if isinstance(n, ex.Var) and n.key in names else None)


def plain_parameter(self: ElementType, name: str):
    return next((p for p in self.parameters if p.name == name), None)


def plain_given_by_default(self: ElementType):
    """What ``build_graph`` worked out per element before the type kept it."""
    choices: dict[str, list[str]] = {}
    for spec in self.parameters:
        if spec.choice:
            choices.setdefault(spec.choice, []).append(spec.name)
    defaults = [(p.name, p.default) for p in self.parameters if p.choice is None and p.default is not None]
    return tuple(tuple(o) for o in choices.values()), tuple(defaults)


def plain_renamed_reading(node: ex.Node, names) -> tuple[ex.Node, set[str]]:
    out = plain_renamed(node, names)
    return out, plain_variables(out)


def plain_signed(inward: bool, value: ex.Node) -> ex.Node:
    """``laws._signed`` as the laws wrote it: the product by the sign."""
    return ex.mul(ex.num(1.0 if inward else -1.0), value)


def with_plain_paths(m: pytest.MonkeyPatch) -> None:
    """Every fast path of the analysis replaced by the plain code it replaced."""
    from bondstudio.pipeline import equations, laws

    m.setattr(ex, "variables", plain_variables)
    m.setattr(ex, "renamed", plain_renamed)
    m.setattr(ex, "renamed_reading", plain_renamed_reading)
    m.setattr(laws, "_signed", plain_signed)
    m.setattr(equations, "_acyclic", lambda keys, deps: None)  # (every order by the blocks)
    resolve = equations._Builder.resolve

    def resolve_afresh(self, *args, **kwargs):  # (no tree resolved once for several laws)
        self.resolved.clear()
        return resolve(self, *args, **kwargs)

    m.setattr(equations._Builder, "resolve", resolve_afresh)
    # (each junction's common variable found again by ``reference``, not kept from its laws)
    m.setattr(equations._Builder, "strong_bonds", property(lambda self: {}, lambda self, value: None), raising=False)
    m.setattr(ElementType, "parameter", plain_parameter)
    m.setattr(ElementType, "given_by_default", property(plain_given_by_default))
    for name, category in (("is_junction", "junction"), ("is_two_port", "two-port"), ("is_module", "module")):
        m.setattr(ElementType, name, property(lambda self, c=category: self.category == c))


def ball_on_a_stop() -> bs.ModelDocument:
    return model(
        [
            el("g", "Se", effort="-m*g0"),
            el("v", "1"),
            el("ball", "I", inertance="m", initial=0.0),
            el("floor", "Stop", initial="h0", lower=0, restitution=0.5),
            el("d", "R", resistance="c"),
        ],
        [bond("b1", "g", "v"), bond("b2", "v", "ball"), bond("b3", "v", "floor"), bond("b4", "v", "d")],
        parameters={"m": 2.0, "g0": 9.81, "h0": 1.0, "c": 0.3},
    )


def documents() -> list[tuple[str, bs.ModelDocument]]:
    docs = [(p.stem, bs.load_document(p)) for p in LIBRARY]
    docs += [(f"chain{n}", bs.parse_document(chain_document(n))) for n in (1, 7, 60)]
    docs.append(("ball-on-a-stop", ball_on_a_stop()))
    return docs


DOCUMENTS = documents()


def test_the_library_and_chains_are_all_compared():
    assert len(LIBRARY) >= 8
    assert all(analyze(doc, use_cache=False).ok for _, doc in DOCUMENTS)


@pytest.mark.parametrize("name,doc", DOCUMENTS, ids=[n for n, _ in DOCUMENTS])
def test_variables_and_renamed_are_those_of_the_plain_walk(name, doc):
    a = analyze(doc, use_cache=False)
    assert a.system is not None
    trees = [*a.system.assignments.values(), *a.system.parameter_trees.values(), *(s.initial for s in a.system.states)]
    alias = {k: f"renamed:{k}" for k in list(a.system.assignments)[::2]}
    alias.update(a.system.alias)
    for tree in trees:
        assert ex.variables(tree) == plain_variables(tree)
        assert ex.renamed(tree, alias) == plain_renamed(tree, alias)
    assert any(ex.renamed(t, alias) != t for t in trees)  # (the renaming did rename something)


def test_renamed_folds_as_substitute_does():
    x, y = ex.Var("x"), ex.Var("y")
    tree = ex.Op("sum", (x, ex.Op("neg", (y,))))
    assert ex.renamed(tree, {"y": "x"}) == plain_renamed(tree, {"y": "x"}) == ex.add(x, ex.neg(x))


def test_a_parameter_by_its_index_is_the_first_of_its_name():
    from bondstudio.elements.modules import MODULE_TYPES

    types = [*ELEMENT_TYPES.values(), *(m.spec for m in MODULE_TYPES.values())]
    for spec in types:
        for name in [p.name for p in spec.parameters] + ["nothing", ""]:
            assert spec.parameter(name) is plain_parameter(spec, name)


def test_what_a_type_keeps_is_what_was_worked_out_per_element():
    from bondstudio.elements.modules import MODULE_TYPES

    types = [*ELEMENT_TYPES.values(), *(m.spec for m in MODULE_TYPES.values())]
    assert any(t.given_by_default[0] for t in types) and any(t.given_by_default[1] for t in types)
    for spec in types:
        assert spec.given_by_default == plain_given_by_default(spec)
        assert (spec.is_junction, spec.is_two_port, spec.is_module) == (
            spec.category == "junction",
            spec.category == "two-port",
            spec.category == "module",
        )


@pytest.mark.parametrize("name,doc", DOCUMENTS, ids=[n for n, _ in DOCUMENTS])
def test_point_compiled_on_first_call_is_the_point_compiled_with_rhs(name, doc):
    a = analyze(doc, use_cache=False)
    assert a.compiled is not None and a.system is not None
    system = a.system
    assert "def point" not in a.compiled.source
    full = compiler._compiled_make(compiler._scalar_source(system, compiler._Slots(system)), "<full>", system)
    rng = np.random.default_rng(7)
    parameters = tuple(rng.uniform(0.5, 2.0, size=len(system.parameters)).tolist())
    rhs, point = a.compiled.make(parameters)
    rhs_full, point_full = full(parameters, time.perf_counter, math.inf)
    for t in (0.0, 0.37):
        x = rng.normal(scale=0.1, size=len(system.states))
        if a.compiled.inputs:  # a Stop's effort, set by the stepping loop between calls
            rhs.inputs[:] = rhs_full.inputs[:] = rng.normal(size=len(a.compiled.inputs)).tolist()
        assert np.array_equal(np.asarray(point(t, x)), np.asarray(point_full(t, x)))
        # (a large system's rhs may be the sparse product of its linear part: equal to rounding)
        np.testing.assert_allclose(np.asarray(rhs(t, x)), np.asarray(rhs_full(t, x)), rtol=1e-12, atol=1e-12)
    assert name != "ball-on-a-stop" or a.compiled.inputs


def summary(doc: bs.ModelDocument) -> dict:
    a = analyze(doc, use_cache=False)
    assert a.system is not None and a.compiled is not None
    return {
        "dict": a.to_dict(latex=True),
        "assignments": a.system.assignments,
        "order": [b if isinstance(b, str) else (b.tears, b.order, b.linear) for b in a.system.order],
        "alias": a.system.alias,
        "value_keys": a.compiled.value_keys,
    }


@pytest.mark.parametrize("name,doc", DOCUMENTS, ids=[n for n, _ in DOCUMENTS])
def test_the_whole_analysis_is_that_of_the_plain_paths(name, doc, monkeypatch):
    fast = summary(doc)
    with monkeypatch.context() as m:
        with_plain_paths(m)
        plain = summary(doc)
    assert fast == plain


def test_a_10000_bond_chain_is_analysed_with_the_fast_paths_as_with_the_plain_ones(monkeypatch):
    doc = bs.parse_document(chain_document(2000))
    fast = summary(doc)
    with monkeypatch.context() as m:
        with_plain_paths(m)
        plain = summary(doc)
    assert len(fast["dict"]["states"]) == 4000
    assert fast == plain


def test_bench_chain_is_where_the_test_reads_it():
    assert Path(chain_document.__code__.co_filename).name == "chain.py"


@pytest.mark.parametrize("name,doc", DOCUMENTS, ids=[n for n, _ in DOCUMENTS])
def test_only_a_storage_in_derivative_causality_makes_the_equations_read_a_rate(name, doc):
    """``derivatives`` skips its scan of every assignment for ``d:`` keys when no storage element
    is in derivative causality: the scan would have found none (and finds some where one is)."""
    a = analyze(doc, use_cache=False)
    assert a.causal is not None and a.system is not None
    reads_a_rate = any(k.startswith("d:") for t in a.system.assignments.values() for k in ex.variables(t))
    defines_a_rate = any(k.startswith("d:") for k in a.system.assignments)
    if "derivative" in a.causal.storage.values():
        assert reads_a_rate and defines_a_rate
    else:
        assert not reads_a_rate and not defines_a_rate


def test_a_library_model_has_a_storage_in_derivative_causality():
    storage = [analyze(doc, use_cache=False).causal for _, doc in DOCUMENTS]
    assert any(c is not None and "derivative" in c.storage.values() for c in storage)


def plain_order(assignments, deps):
    """``equations._order`` as it was: the labels read from numpy item by item, sorted by a key."""
    from collections import defaultdict

    from scipy.sparse import csr_matrix
    from scipy.sparse.csgraph import connected_components

    from bondstudio.pipeline import equations

    keys = list(assignments)
    index = {k: i for i, k in enumerate(keys)}
    rows, cols = [], []
    for k in keys:
        for d in deps[k]:
            if d in index:
                rows.append(index[d])
                cols.append(index[k])
    n = len(keys)
    ncomp, labels = connected_components(
        csr_matrix((np.ones(len(rows)), (rows, cols)), shape=(n, n)), directed=True, connection="strong"
    )
    members = defaultdict(list)
    for k in keys:
        members[int(labels[index[k]])].append(k)
    indeg = [0] * ncomp
    succ = defaultdict(set)
    for r, c in zip(rows, cols):
        lr, lc = int(labels[r]), int(labels[c])
        if lr != lc and lc not in succ[lr]:
            succ[lr].add(lc)
            indeg[lc] += 1
    ready = [c for c in range(ncomp) if indeg[c] == 0]
    ready.sort(key=lambda c: -index[members[c][0]])
    out, loops = [], 0
    while ready:
        comp = ready.pop()
        ks = members[comp]
        if len(ks) == 1 and ks[0] not in deps[ks[0]]:
            out.append(ks[0])
        else:
            out.append(equations._tear(ks, deps, assignments, loops))
            loops += 1
        for nxt in sorted(succ[comp], key=lambda c: -index[members[c][0]]):
            indeg[nxt] -= 1
            if indeg[nxt] == 0:
                ready.append(nxt)
    return out


@pytest.mark.parametrize("name,doc", DOCUMENTS, ids=[n for n, _ in DOCUMENTS])
def test_the_order_is_that_of_the_plain_ordering(name, doc):
    from bondstudio.pipeline import equations

    a = analyze(doc, use_cache=False)
    assert a.system is not None
    assignments = a.system.assignments
    deps = {k: {v for v in plain_variables(t) if v in assignments} for k, t in assignments.items()}
    # (reversed too: another order of the same assignments, so the sorting is exercised)
    for trees in (assignments, dict(reversed(list(assignments.items())))):
        assert equations._order(trees, deps) == plain_order(trees, deps)


def random_tree(rng: np.random.Generator, names: list[str], depth: int = 0) -> ex.Node:
    """A resolved tree of sums, negations, products, quotients and functions over ``names``."""
    if depth > 3 or rng.random() < 0.3:
        return ex.Var(str(rng.choice(names))) if rng.random() < 0.8 else ex.num(float(rng.integers(-2, 3)))
    op = str(rng.choice(["sum", "neg", "*", "/", "sin", "max"]))
    arity = {"sum": int(rng.integers(2, 4)), "neg": 1, "sin": 1}.get(op, 2)
    return ex.Op(op, tuple(random_tree(rng, names, depth + 1) for _ in range(arity)))


def test_renamed_reading_is_renamed_then_its_variables():
    rng = np.random.default_rng(11)
    names = [f"v{i}" for i in range(6)]
    changed = 0
    for _ in range(400):
        tree = random_tree(rng, names)
        alias = {k: str(rng.choice(names)) for k in names if rng.random() < 0.4}
        got, reads = ex.renamed_reading(tree, alias)
        want = plain_renamed(tree, alias)
        assert got == want and reads == plain_variables(want)
        changed += got != tree
    assert changed > 100
    # a product by 0 built as written folds once rebuilt: the variable it held is read no more
    tree = ex.Op("sum", (ex.Op("*", (ex.ZERO, ex.Var("a"))), ex.Var("c")))
    got, reads = ex.renamed_reading(tree, {"a": "b"})
    assert got == ex.Var("c") and reads == {"c"}


@pytest.mark.parametrize("name,doc", DOCUMENTS, ids=[n for n, _ in DOCUMENTS])
def test_the_order_without_blocks_is_the_order_by_blocks(name, doc):
    """``_order`` sorts the assignments one by one where none reads itself (``_acyclic``): the
    order by strongly connected blocks; where one does, by the blocks."""
    from bondstudio.pipeline import equations

    a = analyze(doc, use_cache=False)
    assert a.system is not None
    assignments = a.system.assignments
    deps = {k: {v for v in plain_variables(t) if v in assignments} for k, t in assignments.items()}
    for trees in (assignments, dict(reversed(list(assignments.items())))):
        acyclic = equations._acyclic(list(trees), deps)
        assert (acyclic is None) == bool(a.system.loops)
        if acyclic is not None:
            assert acyclic == equations._order_blocks(trees, deps)


def test_a_law_text_met_again_is_resolved_once_but_not_where_it_reads_its_elements_own():
    """The memo of resolved laws: the 2,000 dampers' ``b`` is one resolved tree; a flow law that
    reads its own ``e`` is resolved per element (each its own bond's effort)."""
    from bondstudio.pipeline import equations

    a = analyze(bs.parse_document(chain_document(5)), use_cache=False)
    assert a.causal is not None
    builder = equations._Builder(a.causal)
    dampers = [e for e in a.causal.graph.elements.values() if e.spec.type == "R"]
    trees = [builder.law(e, "resistance") for e in dampers]
    assert all(t is trees[0] for t in trees) and trees[0] == ex.Var("par:b")
    data = chain_document(3)
    for element in data["elements"]:
        if element["type"] == "R":
            element["parameters"] = {"flow_law": "e/b"}
    a = analyze(bs.parse_document(data), use_cache=False)
    assert a.causal is not None
    builder = equations._Builder(a.causal)
    laws = [builder.law(e, "flow_law") for e in a.causal.graph.elements.values() if e.spec.type == "R"]
    assert len({ex.to_python(t, str) for t in laws}) == 3  # (each reads its own bond's effort)


def plain_needs_flattening(doc: bs.ModelDocument) -> bool:
    """``flatten.needs_flattening`` as it was: the module types built for each element."""
    from bondstudio.pipeline.flatten import module_types

    return (
        any(b.dimension > 1 for b in doc.bonds)
        or any(el.type == "module" or el.type in module_types() for el in doc.elements)
        or any(isinstance(v, list) for el in doc.elements for v in el.parameters.values())
    )


def test_needs_flattening_is_the_plain_test():
    from bondstudio.pipeline.flatten import needs_flattening

    answers = [needs_flattening(doc) for _, doc in DOCUMENTS]
    assert answers == [plain_needs_flattening(doc) for _, doc in DOCUMENTS]
    assert any(answers) and not all(answers)  # (the finger's modules; the chains have none)


def test_a_signed_tree_is_the_product_by_its_sign():
    from bondstudio.pipeline import laws

    rng = np.random.default_rng(5)
    trees = [random_tree(rng, ["a", "b"]) for _ in range(300)] + [ex.Var("a"), ex.num(2.0), ex.neg(ex.Var("a"))]
    for tree in trees:
        for inward in (True, False):
            assert laws._signed(inward, tree) == plain_signed(inward, tree)
