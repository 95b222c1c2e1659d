"""Radau's lean step (``bondstudio.solving.radau``: scipy's step and Newton iterations with the
same arithmetic and less Python) takes exactly scipy's steps: against ``scipy.integrate.Radau``
itself step by step on stiff problems that reject steps, fail Newton iterations and difference
their Jacobians; with the native right-hand side called without its wrapper (the two-link
finger, a switched ball with events, the string tube), the same series to the last bit and the
same counts as scipy's class with the Python code; a run stopped mid-way stops where scipy's
does; and its matrices ``mu/h I - J`` are scipy's to the bit. (The library models, the finger
and the sparse chain against scipy's class with the Python code: ``test_radau_direct.py``.)"""

from __future__ import annotations

import numpy as np
import pytest
import scipy.integrate
from scipy.integrate._ivp.radau import MU_COMPLEX, MU_REAL

import bondstudio as bs
from bondstudio.core import budget
from bondstudio.pipeline import native
from bondstudio.pipeline.analysis import clear_cache
from bondstudio.pipeline.compiler import TimeBudgetExceeded
from bondstudio.solving import radau
from tests.engine.engine_helpers import MODELS, cancel_at_first_switch_after, paper
from tests.engine.test_events import ball


def van_der_pol(mu: float):
    def fun(t, y):
        return [y[1], mu * (1 - y[0] ** 2) * y[1] - y[0]]

    def jac(t, y):
        return np.array([[0.0, 1.0], [-2 * mu * y[0] * y[1] - 1.0, mu * (1 - y[0] ** 2)]])

    return fun, jac


def steps(solver_class, fun, y0, t_end, count: int = 100_000, **options) -> list[tuple]:
    """Every step's time, state and counts, and the solver's last status and message."""
    solver = solver_class(fun, 0.0, np.array(y0, dtype=float), t_end, **options)
    out = []
    while solver.status == "running" and len(out) < count:
        message = solver.step()
        out.append((solver.t, solver.y.copy(), solver.nfev, solver.njev, solver.nlu, solver.status, message))
    return out


def assert_same_steps(a: list[tuple], b: list[tuple]) -> None:
    assert len(a) == len(b)
    for x, y in zip(a, b, strict=True):
        assert x[0] == y[0] and np.array_equal(x[1], y[1]) and x[2:] == y[2:]


@pytest.mark.parametrize("jacobian", ["analytic", "differences"])
def test_the_lean_step_is_scipys_step_on_a_stiff_van_der_pol(jacobian):
    """mu = 1000 over its relaxation: steps rejected, Newton iterations not converging, the
    Jacobian evaluated again (by finite differences, or analytic), the step size up and down."""
    fun, jac = van_der_pol(1000.0)
    options = {"rtol": 1e-6, "atol": 1e-9} | ({"jac": jac} if jacobian == "analytic" else {})
    calls = []
    lean = radau.Radau._lean_step

    def counted(self):
        calls.append(1)
        return lean(self)

    try:
        radau.Radau._lean_step = counted
        fast = steps(radau.Radau, fun, [2.0, 0.0], 3000.0, **options)
    finally:
        radau.Radau._lean_step = lean
    plain = steps(scipy.integrate.Radau, fun, [2.0, 0.0], 3000.0, **options)
    assert len(calls) == len(fast) > 200  # (the lean step ran them all)
    assert fast[-1][5] == "finished"
    assert_same_steps(fast, plain)


def test_the_lean_step_is_scipys_step_across_jumps_of_a_square_wave():
    """A relaxation driven by a square wave (21 jumps, no events): the steps rejected at each
    jump, a rejected step's error estimated again with one more call, the step capped by
    ``max_step``."""

    def fun(t, y):
        return [-50.0 * (y[0] - (1.0 if np.sin(7 * t) > 0 else -1.0)), y[0]]

    options = {"rtol": 1e-8, "atol": 1e-10, "max_step": 0.05}
    fast = steps(radau.Radau, fun, [0.0, 0.0], 3.0, **options)
    plain = steps(scipy.integrate.Radau, fun, [0.0, 0.0], 3.0, **options)
    assert len(fast) > 1000 and fast[-1][5] == "finished"
    assert_same_steps(fast, plain)


def test_a_model_that_turns_nan_fails_where_scipys_radau_does():
    """Non-finite rates past t = 0.3: Newton gives up, the step halves until it is too small."""

    def fun(t, y):
        return [np.nan if t > 0.3 else -50.0 * y[0] + np.cos(t), y[0]]

    fast = steps(radau.Radau, fun, [1.0, 0.0], 1.0)
    plain = steps(scipy.integrate.Radau, fun, [1.0, 0.0], 1.0)
    assert fast[-1][5] == "failed" and "step size" in fast[-1][6]
    assert_same_steps(fast, plain)


def test_a_native_function_is_called_without_its_wrapper_and_its_deadline_checked():
    """``fun.native``: its function called with its arguments, not ``fun``; past its deadline a
    step raises ``TimeBudgetExceeded`` (checked once per Newton iteration and step)."""
    calls = np.zeros(1, dtype=np.int64)
    p, m = np.array([3.0]), np.zeros(1)
    passed = [False]

    def rates(t, x, p, m, c):
        c[0] += 1
        return (-p[0] * x[0] + np.sin(t), x[0])

    def fun(t, x):  # (what the loop is given; the solver's first call goes through it)
        fun.wrapped += 1
        return rates(t, x, p, m, calls)

    fun.wrapped = 0
    fun.native = (rates, (p, m, calls), lambda: passed[0])
    solver = radau.Radau(fun, 0.0, np.array([1.0, 0.0]), 10.0)
    first, nfev = fun.wrapped, solver.nfev  # (the start's calls, through scipy's wrappers and fun)
    for _ in range(5):
        solver.step()
    assert fun.wrapped == first == calls[0] - (solver.nfev - nfev)  # (the steps' calls direct, counted)
    assert solver.nfev - nfev >= 20
    plain = steps(scipy.integrate.Radau, lambda t, x: rates(t, x, p, m, np.zeros(1, dtype=np.int64)), [1.0, 0.0], 10)
    assert solver.t == plain[4][0] and np.array_equal(solver.y, plain[4][1])
    passed[0] = True
    with pytest.raises(TimeBudgetExceeded):
        solver.step()


def test_the_matrices_are_scipys_to_the_bit():
    """``_factors`` builds ``MU / h * I - J`` from ``0.0 - J`` and the diagonal: the same entries,
    signs of zeros included, on a Jacobian with zeros, negative zeros and a zero diagonal entry."""
    rng = np.random.default_rng(7)
    n = 9
    J = rng.normal(size=(n, n)) * 1e3  # noqa: N806
    J[rng.random((n, n)) < 0.3] = 0.0
    J[0, 1] = J[2, 2] = -0.0
    J[3, 3] = 0.0
    solver = radau.Radau(lambda t, x: -x, 0.0, np.ones(n), 1.0)
    got = {}
    getrf = solver._getrf
    try:
        solver._getrf = lambda a: got.setdefault(a.dtype.kind, a.copy()) is None or getrf(a)
        for h in (1e-3, 0.37, 2.0):
            got.clear()
            solver._factors(h, J)
            for kind, want in (("f", MU_REAL / h * np.eye(n) - J), ("c", MU_COMPLEX / h * np.eye(n) - J)):
                a = got[kind]
                assert a.dtype == want.dtype and np.array_equal(a, want)
                for part in (np.real, np.imag):
                    assert np.array_equal(np.signbit(part(a)), np.signbit(part(want)))
    finally:
        solver._getrf = getrf


def test_a_jacobian_that_is_not_finite_is_refused_as_scipy_refuses_it():
    solver = radau.Radau(lambda t, x: -x, 0.0, np.ones(3), 1.0)
    bad = np.eye(3)
    bad[0, 2] = np.inf
    with pytest.raises(ValueError, match="infs or NaNs"):
        solver._factors(0.1, bad)


@pytest.fixture
def native_code(monkeypatch, tmp_path):
    """The native right-hand side on, compiled in the caller, in a cache of the test's own."""
    if not native.available():
        pytest.skip("numba is not installed")
    monkeypatch.setattr(native, "ENABLED", True)
    monkeypatch.setattr(native, "BACKGROUND", False)
    monkeypatch.setattr(native, "MIN_RUNS", 1)
    monkeypatch.setattr(native, "MAX_TOPOLOGIES", 10**6)
    monkeypatch.setenv("BONDSTUDIO_NATIVE_CACHE", str(tmp_path))


def lean_native_and_plain_python(doc, monkeypatch, **settings) -> tuple[bs.Result, bs.Result]:
    """The lean step on the native code, and scipy's own Radau on the Python code."""
    out = []
    for fast in (True, False):
        monkeypatch.setattr(radau, "DIRECT", fast)
        monkeypatch.setattr(native, "ENABLED", fast)
        clear_cache()
        out.append(bs.simulate(doc, method="Radau", **settings))
    monkeypatch.setattr(radau, "DIRECT", True)
    assert (out[0].stats["rhs"], out[1].stats["rhs"]) == ("native", "python")
    return out[0], out[1]


def assert_same(a: bs.Result, b: bs.Result) -> None:
    assert a.series.keys() == b.series.keys()
    for k in a.series:
        assert np.array_equal(a.series[k], b.series[k], equal_nan=True), k
    for k in ("nfev", "njev", "nlu", "event_count", "partial", "stopped_at"):
        assert a.stats.get(k) == b.stats.get(k), k
    assert a.stats["events"] == b.stats["events"]


@pytest.mark.parametrize("doc", [paper("string_tube_unlike"), ball(t_end=1.5, points=301)], ids=["string_tube", "ball"])
def test_the_native_code_called_directly_takes_scipys_steps(doc, native_code, monkeypatch):
    fast, plain = lean_native_and_plain_python(doc, monkeypatch, t_end=min(doc.simulation.t_end, 1.5))
    assert fast.stats["nlu"] > 0
    assert_same(fast, plain)


def test_the_finger_on_the_native_code_takes_scipys_steps_over_its_whole_run(native_code, monkeypatch):
    fast, plain = lean_native_and_plain_python(bs.load_document(MODELS / "two_link_finger.json"), monkeypatch)
    assert fast.stats["nlu"] > 100 and fast.stats["nfev"] > 1000
    assert_same(fast, plain)


def test_a_switched_ball_is_never_stepped_over(native_code, monkeypatch):
    """Each contact found as scipy's Radau finds it, the height never below the floor's sag."""
    fast, plain = lean_native_and_plain_python(ball(t_end=1.5, points=301), monkeypatch)
    switches = [e for e in fast.stats["events"] if e.get("kind", "switch") == "switch"]
    assert len(switches) >= 2
    assert_same(fast, plain)


def test_a_run_stopped_mid_way_stops_where_scipys_does(native_code, monkeypatch):
    """The work cancelled at the ball's first switch after t = 0.5: the same partial result."""
    cancel = cancel_at_first_switch_after(monkeypatch, 0.5)
    doc = ball(t_end=1.5, points=301)
    out = []
    for fast in (True, False):
        monkeypatch.setattr(radau, "DIRECT", fast)
        cancel.clear()
        with budget.working_within(budget.Deadline(cancel=cancel)):
            out.append(bs.simulate(doc, method="Radau"))
    monkeypatch.setattr(radau, "DIRECT", True)
    fast, plain = out
    assert fast.stats["rhs"] == plain.stats["rhs"] == "native"
    assert fast.stats["partial"] is True and 0.5 < fast.stats["stopped_at"] < 1.5
    assert_same(fast, plain)
