"""The analytic Jacobian (pipeline/jacobian.py) against central differences of the compiled
right-hand side, against linearize's A, and runs with it against runs with the integrators' own
finite differences (the plain path): same trajectories to the tolerances, fewer RHS calls."""

from __future__ import annotations

import sys

import numpy as np
import pytest
from engine_helpers import MODELS, REPO, bond, chain, el, model, paper, resistor_loop
from scipy.sparse import issparse

import bondstudio as bs
import bondstudio.solving.integrators as integrators
from bondstudio.analyses.linearize import linearize
from bondstudio.core import expressions as ex
from bondstudio.pipeline.analysis import analyze, flattened
from bondstudio.pipeline.jacobian import jacobian_code, make_jacobian
from bondstudio.solving.simulate import parameter_values

sys.path.insert(0, str(REPO / "bench"))
from chain import chain_document  # noqa: E402

LIBRARY = sorted(p.stem for p in MODELS.glob("*.json"))


def ball():
    """A stiff floor (a where-law: spring and damper below 0) under a falling mass."""
    return model(
        [
            el("g", "Se", effort="-m*g0"),
            el("v", "1"),
            el("ball", "I", inertance="m", initial=0.0),
            el("floor", "C", effort_law="where(q < 0, k*q + c*f, 0)", initial="h0"),
        ],
        [bond("b1", "g", "v"), bond("b2", "v", "ball"), bond("b3", "v", "floor")],
        parameters={"m": 1.0, "g0": 9.81, "k": 1e5, "c": 20.0, "h0": 1.0},
        simulation={"t_end": 1.5, "points": 301, "rtol": 1e-8, "atol": 1e-10},
    )


def nonlinear():
    """Every function the laws may use, on two coupled states (a pendulum on a nonlinear spring)."""
    law = "k*q + k3*q**3 + 0.1*sin(q)*exp(-q*q) + 0.01*atan2(q, 1 + q*q) + 0.01*tanh(q)*cosh(q/3)"
    return model(
        [
            el("J", "1"),
            el("M", "I", inertance="m", initial=0.2),
            el("K", "C", effort_law=law, initial=0.3),
            el("B", "R", effort_law="b*f + 0.1*f*abs(f) + 0.01*sqrt(1 + f*f) + 0.01*log(2 + f*f)"),
        ],
        [bond("b1", "J", "M"), bond("b2", "J", "K"), bond("b3", "J", "B")],
        parameters={"m": 1.0, "k": 4.0, "k3": 2.0, "b": 0.3},
    )


def documents():
    docs = {name: paper(name) for name in LIBRARY}
    docs["chain 3"] = chain(3)
    docs["chain document 20"] = bs.parse_document(chain_document(20))
    docs["ball"] = ball()
    docs["nonlinear"] = nonlinear()
    return docs


DOCS = documents()


def bound(doc):
    """(system, compiled, parameter tuple, initial state)."""
    _, system, compiled = analyze(doc).simulable()
    values = parameter_values(flattened(doc).document, system.parameters, None)
    p = tuple(values[n] for n in system.parameters)
    x0 = np.array([ex.evaluate(st.initial, lambda k: values[k[4:]]) for st in system.states], dtype=float)
    return system, compiled, p, x0


def central(rhs, t: float, x: np.ndarray) -> np.ndarray:
    n = len(x)
    out = np.empty((n, n))
    for j in range(n):
        h = 1e-6 * max(1e-2, abs(x[j]))
        up, down = x.copy(), x.copy()
        up[j] += h
        down[j] -= h
        out[:, j] = (np.asarray(rhs(t, up)) - np.asarray(rhs(t, down))) / (2 * h)
    return out


def close(analytic: np.ndarray, reference: np.ndarray, rtol: float = 2e-6) -> None:
    """Entry by entry, to ``rtol`` of the entry or of the largest entry of its row."""
    row = np.max(np.abs(reference), axis=1, keepdims=True) + 1e-300
    err = np.abs(analytic - reference) / (np.abs(reference) + row)
    i, j = np.unravel_index(np.argmax(err), err.shape)
    assert err[i, j] < rtol, f"d rate {i} / d x {j}: {analytic[i, j]!r} against {reference[i, j]!r}"


def near(x0: np.ndarray, rng: np.random.Generator) -> np.ndarray:
    return x0 * (1.0 + 0.05 * rng.standard_normal(len(x0))) + 0.01 * rng.standard_normal(len(x0))


@pytest.mark.parametrize("name", sorted(DOCS))
def test_the_jacobian_is_the_central_differences_of_the_rhs(name):
    """On random states near the start: the plain laws, and the switched ones with each relation
    held as it holds there (the Jacobian of the current mode, a smooth field)."""
    system, compiled, p, x0 = bound(DOCS[name])
    rng = np.random.default_rng(7)
    rhs, _ = compiled.make(p)
    jac = make_jacobian(compiled, p, rhs, sparse=False)
    assert jac is not None
    pattern = system.jacobian_sparsity.toarray() != 0
    for _ in range(3):
        x = near(x0, rng)
        analytic = jac(0.3, x)
        close(analytic, central(rhs, 0.3, x))
        assert not np.any(analytic[~pattern])  # (within the pattern the integrators are given)
    assert jac.fallbacks == 0
    if compiled.switching is None:
        return
    relations = compiled.switching.relations
    modes = [-1.0] * len(relations)  # as written, to read each relation's truth at x
    held, _, surfaces = compiled.make_switched(p, float("inf"), modes)
    switched = make_jacobian(compiled, p, held, sparse=False, modes=modes)
    assert switched is not None
    for _ in range(3):
        x = near(x0, rng)
        modes[:] = [-1.0] * len(relations)
        gaps = surfaces(0.3, x)
        modes[:] = [1.0 if r.truth(g) else 0.0 for r, g in zip(relations, gaps)]
        close(switched(0.3, x), central(held, 0.3, x))
        modes[:] = [1.0 - m for m in modes]  # the other modes: another field, its own Jacobian
        close(switched(0.3, x), central(held, 0.3, x))


@pytest.mark.parametrize("name", sorted(DOCS))
def test_the_jacobian_is_linearize_s_a_matrix(name):
    doc = DOCS[name]
    _, compiled, p, x0 = bound(doc)
    rhs, _ = compiled.make(p)
    jac = make_jacobian(compiled, p, rhs, sparse=False)
    assert jac is not None
    lin = linearize(doc)
    a = jac(0.0, x0)
    if lin.method == "exact":
        np.testing.assert_allclose(a, lin.A, rtol=1e-12, atol=1e-12 * (1.0 + np.max(np.abs(lin.A))))
    else:  # (its exact pass met a domain edge: its central differences)
        close(a, lin.A, 1e-5)


def test_the_sparse_form_holds_the_same_numbers():
    _, compiled, p, x0 = bound(DOCS["chain document 20"])
    rhs, _ = compiled.make(p)
    dense = make_jacobian(compiled, p, rhs, sparse=False)
    sparse = make_jacobian(compiled, p, rhs, sparse=True)
    assert dense is not None and sparse is not None
    x = near(x0, np.random.default_rng(3))
    m = sparse(0.1, x)
    assert issparse(m) and m.format == "csc"
    np.testing.assert_array_equal(m.toarray(), dense(0.1, x))


@pytest.mark.parametrize("name", ["string_tube_unlike", "two_link_finger", "nonlinear", "chain document 20"])
def test_into_writes_a_call_s_numbers_column_by_column(name):
    """``Jacobian.into`` (LSODA stepped from C writes the routine's matrix with it) gives the
    numbers a call gives, column by column, zero off the pattern, and counts its evaluations."""
    _, compiled, p, x0 = bound(DOCS[name])
    rhs, _ = compiled.make(p)
    jac = make_jacobian(compiled, p, rhs, sparse=False)
    assert jac is not None
    rng = np.random.default_rng(11)
    n = len(x0)
    for k in range(3):
        x = near(x0, rng)
        out = np.zeros(n * n)
        jac.into(0.1 * k, x, out)
        np.testing.assert_array_equal(out.reshape((n, n), order="F"), jac(0.1 * k, x))
    assert jac.calls == 6 and jac.fallbacks == 0


def test_a_law_without_a_derivative_at_the_point_falls_back_to_differences():
    """sqrt(q) at q = 0: the derivative 0.5/sqrt(q) divides by zero there, so that evaluation is
    forward differences of the right-hand side (and counted as such)."""
    doc = model(
        [el("J", "1"), el("M", "I", inertance=1.0, initial=1.0), el("K", "C", effort_law="sqrt(q)", initial=0.0)],
        [bond("b1", "J", "M"), bond("b2", "J", "K")],
    )
    _, compiled, p, x0 = bound(doc)
    rhs, _ = compiled.make(p)
    jac = make_jacobian(compiled, p, rhs, sparse=False)
    assert jac is not None
    a = jac(0.0, x0)
    assert jac.fallbacks == 1 and np.all(np.isfinite(a))
    x = np.array([1.0, 0.25]) if compiled.system.states[0].kind == "p" else np.array([0.25, 1.0])
    close(jac(0.0, x), central(rhs, 0.0, x))
    assert jac.fallbacks == 1
    # Jacobian.into (LSODA stepped from C) falls back where a call does, to the same numbers
    out = np.zeros(4)
    jac.into(0.0, x0, out)
    assert jac.fallbacks == 2
    np.testing.assert_array_equal(out.reshape((2, 2), order="F"), a)


def bridge():
    """The Wheatstone bridge of test_simulation with nonlinear arms, charging a capacitor through
    a resistor from one corner: a nonlinear algebraic loop of three tears on the rate's path."""
    return model(
        [
            el("E", "Se", effort="V*(1 + 0.5*sin(t))"),
            el("A", "0"),
            el("j1", "1"),
            el("R1", "R", effort_law="R1*f + 0.2*f**3"),
            el("Cn", "0"),
            el("j2", "1"),
            el("R2", "R", resistance=2.0),
            el("Dn", "0"),
            el("R3", "R", resistance=3.0),
            el("R4", "R", resistance=4.0),
            el("j5", "1"),
            el("R5", "R", effort_law="5*f + tanh(f)"),
            el("jc", "1"),
            el("Rc", "R", resistance=0.5),
            el("C1", "C", compliance=0.1, initial=0.3),
        ],
        [
            bond("b0", "E", "A"),
            bond("a1", "A", "j1"),
            bond("a2", "j1", "Cn"),
            bond("a3", "j1", "R1"),
            bond("c1", "A", "j2"),
            bond("c2", "j2", "Dn"),
            bond("c3", "j2", "R2"),
            bond("d1", "Cn", "R3"),
            bond("d2", "Dn", "R4"),
            bond("e1", "Cn", "j5"),
            bond("e2", "j5", "Dn"),
            bond("e3", "j5", "R5"),
            bond("f1", "Dn", "jc"),
            bond("f2", "jc", "Rc"),
            bond("f3", "jc", "C1"),
        ],
        parameters={"V": 1.0, "R1": 1.0},
    )


@pytest.mark.parametrize(
    ("doc", "tears"),
    [(resistor_loop(), 1), (resistor_loop("R1*f + f**3"), 1), (bridge(), 3)],
    ids=["linear", "nonlinear", "three tears"],
)
def test_a_loop_on_the_rates_path_is_differentiated_through_its_tears(doc, tears, monkeypatch):
    """The implicit function theorem through the tears, against central differences of the
    compiled right-hand side (which solves the loop at every call), and runs with it."""
    system, compiled, p, x0 = bound(doc)
    assert [len(loop.tears) for loop in system.loops] == [tears]
    code = jacobian_code(compiled, switched=False)
    assert code is not None
    rhs, _ = compiled.make(p)
    jac = make_jacobian(compiled, p, rhs, sparse=False)
    assert jac is not None
    rng = np.random.default_rng(11)
    for _ in range(3):
        x = near(x0, rng) + 0.1
        close(jac(0.2, x), central(rhs, 0.2, x))
    assert jac.fallbacks == 0
    plain, fast = runs(doc, "Radau", monkeypatch)
    assert fast.stats["jacobian"] == "analytic" and fast.stats["nfev_jacobian"] == 0
    same_trajectories(doc, plain, fast, 1e-6)


def runs(doc, method: str, monkeypatch) -> tuple[bs.Result, bs.Result]:
    """The same run with finite differences (the plain path) and with the analytic Jacobian."""
    monkeypatch.setattr(integrators, "ANALYTIC_JACOBIAN", False)
    plain = bs.simulate(doc, method=method)
    monkeypatch.setattr(integrators, "ANALYTIC_JACOBIAN", True)
    fast = bs.simulate(doc, method=method)
    return plain, fast


def same_trajectories(doc, plain, fast, tol: float) -> None:
    """Each state to ``tol`` of its largest value (or a thousand times the run's atol)."""
    atol = 1e3 * float(doc.simulation.atol)
    for st in analyze(doc).system.states:
        a, b = plain.series[st.name], fast.series[st.name]
        scale = float(np.max(np.abs(a)))
        assert float(np.max(np.abs(a - b))) <= tol * scale + atol, st.name


@pytest.mark.parametrize("method", ["Radau", "BDF", "LSODA"])
@pytest.mark.parametrize("name", ["two_link_finger", "chain document 20", "ball"])
def test_runs_with_the_analytic_jacobian_follow_the_plain_ones(name, method, monkeypatch):
    doc = DOCS[name]
    plain, fast = runs(doc, method, monkeypatch)
    assert plain.stats["jacobian"] == "finite-differences"
    assert fast.stats["jacobian"] == "analytic" and fast.stats["nfev_jacobian"] == 0
    assert fast.stats["jacobian_evaluations"] == fast.stats["njev"]
    # every call is counted: with no difference columns, ours and scipy's counts agree
    assert fast.stats["nfev"] == fast.stats["nfev_scipy"]
    if plain.stats["njev"] > 0:  # (LSODA may never leave its non-stiff formulas, needing none)
        assert plain.stats["nfev_jacobian"] > 0  # (one call per column group with a pattern)
        assert fast.stats["njev"] > 0 and fast.stats["nfev"] < plain.stats["nfev"]
    same_trajectories(doc, plain, fast, 1e-4)
    assert [e["t"] for e in fast.stats["events"]] == pytest.approx([e["t"] for e in plain.stats["events"]], abs=1e-6)


def test_the_ball_s_contacts_are_found_with_the_analytic_jacobian(monkeypatch):
    """Two contacts in 1.5 s, each entered and left, whichever Jacobian."""
    plain, fast = runs(DOCS["ball"], "Radau", monkeypatch)
    assert [e["now"] for e in fast.stats["events"]] == [e["now"] for e in plain.stats["events"]] == [True, False] * 2


def test_a_large_sparse_system_gets_a_sparse_jacobian(monkeypatch):
    doc = bs.parse_document(chain_document(40))
    _, compiled, p, _ = bound(doc)
    rhs, _ = compiled.make(p)
    jac = integrators.analytic_jacobian(integrators.INTEGRATORS["Radau"], compiled, p, rhs)
    assert jac is not None and jac.sparse
    lsoda = integrators.analytic_jacobian(integrators.INTEGRATORS["LSODA"], compiled, p, rhs)
    assert lsoda is not None and not lsoda.sparse
    assert integrators.analytic_jacobian(integrators.INTEGRATORS["RK45"], compiled, p, rhs) is None
    plain, fast = runs(doc, "BDF", monkeypatch)
    same_trajectories(doc, plain, fast, 1e-5)


def test_the_code_is_compiled_at_the_first_evaluation():
    """A run that never needs a Jacobian (LSODA on its non-stiff formulas) compiles none."""
    doc = bs.parse_document(chain_document(7))
    _, compiled, p, x0 = bound(doc)
    rhs, _ = compiled.make(p)
    jac = make_jacobian(compiled, p, rhs, sparse=False)
    assert jac.code is None and jac.analytic
    close(jac(0.0, x0), central(rhs, 0.0, x0))
    assert jac.code is not None and jac.code.nnz == int(np.count_nonzero(jac(0.0, x0)))
