"""Radau with its dense LU factors and solves called straight into LAPACK
(``bondstudio.solving.radau``) takes exactly scipy's steps: the same series to the last bit, the
same right-hand-side calls, factorisations and events, on every library model, a bouncing
ball (a switched law, events) and a chain given the sparse Jacobian (scipy's ``splu``, kept);
and what scipy's wrappers check is still checked."""

from __future__ import annotations

import warnings

import numpy as np
import pytest
import scipy.linalg
from engine_helpers import MODELS, bond, el, model

import bondstudio as bs
from bondstudio.solving import radau
from bondstudio.solving.integrators import INTEGRATORS

LIBRARY = sorted(MODELS.glob("*.json"))


def ball():
    """A ball falling on a floor that is a stiff where-law: switches at every contact."""
    return model(
        [
            el("g", "Se", effort="-m*g0"),
            el("v", "1"),
            el("ball", "I", inertance="m", initial=0.0),
            el("floor", "C", effort_law="where(q < 0, k*q + c*f, 0)", initial="h0"),
        ],
        [bond("b1", "g", "v"), bond("b2", "v", "ball"), bond("b3", "v", "floor")],
        parameters={"m": 1.0, "g0": 9.81, "k": 1e5, "c": 20.0, "h0": 1.0},
        simulation={"t_end": 1.5, "points": 301},
    )


def chain(n: int):
    """n mass-spring-damper cells: 2n states, a sparse Jacobian from 40 states on."""
    elements = [el("F", "Se", effort="sin(2*t)")]
    bonds, prev = [], "F"
    for i in range(n):
        elements += [el(f"v{i}", "1"), el(f"m{i}", "I", inertance=1.0), el(f"d{i}", "R", resistance=0.5)]
        elements += [el(f"s{i}", "0"), el(f"k{i}", "C", stiffness=100.0)]
        bonds += [bond(f"a{i}", prev, f"v{i}"), bond(f"bm{i}", f"v{i}", f"m{i}"), bond(f"bd{i}", f"v{i}", f"d{i}")]
        bonds += [bond(f"bs{i}", f"v{i}", f"s{i}"), bond(f"bk{i}", f"s{i}", f"k{i}")]
        prev = f"s{i}"
    return model(elements, bonds, simulation={"t_end": 1.0, "points": 101})


def both(doc, **settings) -> tuple[bs.Result, bs.Result]:
    """The run with the direct calls and with scipy's wrappers."""
    out = []
    for direct in (True, False):
        radau.DIRECT = direct
        try:
            out.append(bs.simulate(doc, method="Radau", **settings))
        finally:
            radau.DIRECT = True
    return out[0], out[1]


def assert_same(a: bs.Result, b: bs.Result) -> None:
    assert a.series.keys() == b.series.keys()
    for k in a.series:
        assert np.array_equal(a.series[k], b.series[k], equal_nan=True), k
    for k in ("nfev", "njev", "nlu", "event_count", "partial"):
        assert a.stats.get(k) == b.stats.get(k), k


def test_the_registry_steps_radau_with_the_direct_calls():
    assert INTEGRATORS["Radau"].solver is radau.Radau
    assert issubclass(radau.Radau, scipy.integrate.Radau)


@pytest.mark.parametrize("path", LIBRARY, ids=[p.stem for p in LIBRARY])
def test_every_library_model_takes_scipys_steps(path):
    doc = bs.load_document(path)
    a, b = both(doc, t_end=min(doc.simulation.t_end, 0.5))
    assert a.stats["nlu"] > 0
    assert_same(a, b)


def test_the_finger_takes_scipys_steps_over_its_whole_run():
    a, b = both(bs.load_document(MODELS / "two_link_finger.json"))
    assert a.stats["nlu"] > 100 and a.stats["nfev"] > 1000
    assert_same(a, b)


def test_a_switched_law_switches_where_scipys_radau_does():
    a, b = both(ball())
    assert a.stats["event_count"] >= 2
    assert_same(a, b)


def test_a_sparse_jacobian_keeps_scipys_splu():
    doc = chain(25)  # (50 states: given the sparsity pattern, factored by splu)
    a, b = both(doc)
    assert_same(a, b)
    solver = radau.Radau(lambda t, x: -x, 0.0, np.ones(50), 1.0, jac_sparsity=np.eye(50))
    assert solver.solve_lu.__name__ == "solve_lu"  # (scipy's own closure around splu)


def test_the_direct_calls_give_what_lu_factor_and_lu_solve_give():
    rng = np.random.default_rng(3)
    solver = radau.Radau(lambda t, x: -x, 0.0, np.ones(6), 1.0)
    for dtype in (np.float64, np.complex128):
        a = rng.normal(size=(6, 6)) + (1j * rng.normal(size=(6, 6)) if dtype is np.complex128 else 0)
        b = rng.normal(size=6) + (1j * rng.normal(size=6) if dtype is np.complex128 else 0)
        want = scipy.linalg.lu_factor(a.copy(), overwrite_a=True)
        got = solver._factor(a.copy())
        assert np.array_equal(got[0], want[0]) and np.array_equal(got[1], want[1])
        x_want = scipy.linalg.lu_solve(want, b.copy(), overwrite_b=True)
        x_got = solver._solve(got, b.copy())
        assert np.array_equal(x_got, x_want) and np.allclose(a @ x_got, b)


def test_what_the_wrappers_check_is_still_checked():
    solver = radau.Radau(lambda t, x: -x, 0.0, np.ones(3), 1.0)
    bad = np.eye(3)
    bad[1, 2] = np.nan
    with pytest.raises(ValueError, match="infs or NaNs"):
        solver._factor(bad)
    factors = solver._factor(np.eye(3) * 2.0)
    with pytest.raises(ValueError, match="infs or NaNs"):
        solver._solve(factors, np.array([1.0, np.inf, 0.0]))
    with warnings.catch_warnings(record=True) as seen:
        warnings.simplefilter("always")
        solver._factor(np.zeros((3, 3)))
    assert any(issubclass(w.category, scipy.linalg.LinAlgWarning) for w in seen)


def test_the_interpolant_gives_scipys_values_to_the_bit():
    """At single times and at arrays of times, inside and just outside each step."""

    def run(direct: bool) -> list:
        radau.DIRECT = direct
        try:
            solver = radau.Radau(lambda t, x: np.array([x[1], -50.0 * x[0] - 0.3 * x[1]]), 0.0, np.array([1.0, 0]), 2)
            out = []
            for _ in range(12):
                solver.step()
                sol = solver.dense_output()
                assert (type(sol) is radau._DenseOutput) == direct
                h = solver.t - solver.t_old
                out += [sol(solver.t_old + f * h) for f in (0.0, 0.37, 1.0, 1.2)]
                out.append(sol(solver.t_old + h * np.array([0.1, 0.5, 0.9, -0.1])))
            return out
        finally:
            radau.DIRECT = True

    fast, plain = run(True), run(False)
    assert len(fast) == 60 and fast[0].shape == (2,) and fast[4].shape == (2, 4)
    assert all(np.array_equal(a, b) for a, b in zip(fast, plain, strict=True))
