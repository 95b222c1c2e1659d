"""LSODA stepped directly (``bondstudio.solving.lsoda``) against scipy's ``LSODA`` class driven by
the same stepping loop (the plain path): the same steps, trajectories, events and counts, every
switch still found, budgets and Stop still honoured.

The direct stepper calls the routine scipy's class calls, with the same work arrays, so the two
take the same steps: the counts must be equal and the trajectories equal to rounding; they are
compared to a tolerance scaled by the run's own rtol and atol."""

from __future__ import annotations

import gc
import math
import sys
import weakref
from pathlib import Path

import numpy as np
import pytest
from scipy.integrate import LSODA

import bondstudio as bs
from bondstudio.core import budget
from bondstudio.pipeline.switching import HELD, Relation
from bondstudio.solving import clsoda, lsoda
from bondstudio.solving.events import SLIDING, Held
from tests.engine.engine_helpers import cancel_at_first_switch_after, paper
from tests.engine.test_events import ball, ball_closed_form, rc_step, rubbing_mass
from tests.engine.test_impacts import ball as stop_ball

MODELS = sorted(p.stem for p in (Path(__file__).resolve().parents[2] / "models").glob("*.json"))
COUNTS = ("nfev", "nfev_scipy", "njev", "nlu")
pytestmark = pytest.mark.skipif(not lsoda.AVAILABLE, reason="this scipy has no compiled LSODA to call")


def run_both(doc, monkeypatch, **options) -> tuple[bs.Result, bs.Result]:
    """The plain path's result and the direct stepper's, and a check that each used its stepper."""
    made = {"direct": 0}
    init = lsoda.DirectLSODA.__init__

    def counted(self, *args, **kwargs):
        made["direct"] += 1
        init(self, *args, **kwargs)

    monkeypatch.setattr(lsoda.DirectLSODA, "__init__", counted)
    monkeypatch.setattr(lsoda, "INTERVALS", False)  # (one step per call: the very same steps)
    out = []
    for direct in (False, True):
        monkeypatch.setattr(lsoda, "DIRECT", direct)
        before = made["direct"]
        out.append(bs.simulate(doc, method="LSODA", **options))
        assert (made["direct"] > before) == direct
    return out[0], out[1]


def assert_same(plain: bs.Result, direct: bs.Result, rtol: float, atol: float, counts=COUNTS) -> None:
    """Same output times, series (to 10 (atol + rtol |x|) of each series' largest value), events
    (times to a few ulps) and counts."""
    np.testing.assert_array_equal(plain.t, direct.t)
    assert plain.series.keys() == direct.series.keys()
    for key, a in plain.series.items():
        b = direct.series[key]
        assert a.shape == b.shape, key
        scale = float(np.max(np.abs(a))) if a.size else 0.0
        np.testing.assert_allclose(b, a, rtol=0, atol=10 * (atol + rtol * scale), err_msg=key)
    ea, eb = plain.stats["events"], direct.stats["events"]
    assert [(e["kind"], e["element"], e["relation"], e["now"]) for e in ea] == [
        (e["kind"], e["element"], e["relation"], e["now"]) for e in eb
    ]
    for x, y in zip(ea, eb):
        assert y["t"] == pytest.approx(x["t"], abs=8 * np.finfo(float).eps * max(1.0, x["t"]))
    for key in (*counts, "event_count", "partial", "stopped_at", "solved_by", "points", "max_step"):
        assert direct.stats[key] == plain.stats[key], key
    assert [w["code"] for w in direct.stats["warnings"]] == [w["code"] for w in plain.stats["warnings"]]


@pytest.mark.parametrize("name", MODELS)
def test_every_library_model_runs_the_same_with_both_steppers(name, monkeypatch):
    doc = paper(name)
    plain, direct = run_both(doc, monkeypatch)
    assert_same(plain, direct, doc.simulation.rtol, doc.simulation.atol)


EVENT_MODELS = {
    # a stiff where-law floor: three contacts, each entered and left
    "bouncing ball": (lambda: ball(2.5), {"rtol": 1e-10, "atol": 1e-12}),
    # an RC driven by a square wave: a time event at every edge
    "square-wave RC": (lambda: rc_step("V*(sin(w*t) > 0)", t_end=1.0, points=201, w=2 * math.pi * 10), {}),
    # Coulomb friction that chatters: the mass slides on v = 0 (the loop's plain steps while sliding)
    "stuck friction": (lambda: rubbing_mass("F0", 1.0, 3.0, 301, F0=0.2), {}),
    # and slips again under a slow sine
    "stick-slip": (lambda: rubbing_mass("F0*sin(w*t)", 0.0, 6.0, 601, F0=1.5, w=1.0), {}),
    # a ball on a Stop element: impacts and a rest (the loop's plain steps, with the end stops)
    "ball on a Stop": (lambda: stop_ball(0.5), {"rtol": 1e-10, "atol": 1e-12}),
}


@pytest.mark.parametrize("name", EVENT_MODELS)
def test_the_event_models_switch_at_the_same_instants_with_both_steppers(name, monkeypatch):
    make, options = EVENT_MODELS[name]
    doc = make()
    plain, direct = run_both(doc, monkeypatch, **options)
    assert plain.stats["event_count"] > 0
    rtol, atol = options.get("rtol", doc.simulation.rtol), options.get("atol", doc.simulation.atol)
    assert_same(plain, direct, rtol, atol)


def test_switches_that_flip_and_flip_back_within_one_output_interval_are_found(monkeypatch):
    """Two output times only (0 and 2.5 s): the stepper takes every step of the run without
    coming back to the loop for an output time, yet each of the ball's three contacts (the floor's
    relation flipping and flipping back) is found where the closed form has it."""
    times, _ = ball_closed_form(2.5)
    plain, direct = run_both(ball(2.5, points=2), monkeypatch, rtol=1e-10, atol=1e-12)
    assert_same(plain, direct, 1e-10, 1e-12)
    assert direct.t.tolist() == [0.0, 2.5]
    assert [e["now"] for e in direct.stats["events"]] == [True, False] * 3
    np.testing.assert_allclose([e["t"] for e in direct.stats["events"]], times, atol=1e-6)


def test_a_time_budget_stops_the_direct_stepper(monkeypatch):
    monkeypatch.setattr(lsoda, "DIRECT", True)
    with pytest.raises(bs.SimulationTimeout) as info:
        bs.simulate(paper("string_tube_unlike"), time_budget=1e-9)
    assert info.value.diagnostics[0].code == "time-budget"


@pytest.mark.parametrize("intervals", [False, True])
def test_a_run_stopped_mid_way_gives_the_same_partial_result_with_both_steppers(intervals, monkeypatch):
    """The work is stopped (its cancel flag set) at the string tube's first switch after t = 0,
    so where it stops does not depend on the machine: both results are partial, up to the
    switch, with the same series so far (the direct stepper's output times are filled from its
    steps' histories when the run ends, stopped or not)."""
    cancel = cancel_at_first_switch_after(monkeypatch, 0.5)
    monkeypatch.setattr(lsoda, "INTERVALS", intervals)  # (the switch is found in a redone interval)
    results = []
    for direct in (False, True):
        cancel.clear()
        monkeypatch.setattr(lsoda, "DIRECT", direct)
        with budget.working_within(budget.Deadline(cancel=cancel)):
            results.append(bs.simulate(paper("string_tube_unlike")))
    plain, fast = results
    assert plain.stats["partial"] is True and 0.5 < plain.stats["stopped_at"] < 1.5
    assert plain.t[-1] <= plain.stats["stopped_at"] and len(plain.t) < 401
    assert np.all(np.isfinite(fast["thetaP"]))
    # (the routine's own count leaves out the call that raised, and any of its step before it:
    # scipy's class counts them; the true count, nfev, is the same)
    # (interval mode's true count also has the calls of the intervals it took twice)
    assert_same(plain, fast, 1e-8, 1e-12, counts=("njev", "nlu") if intervals else ("nfev", "njev", "nlu"))
    assert fast.stats["nfev"] >= plain.stats["nfev"]
    assert 0 <= plain.stats["nfev_scipy"] - fast.stats["nfev_scipy"] <= 10


def test_the_dense_output_is_scipys_own():
    """Steps and dense output against scipy's LSODA class on a stiff, oscillating system."""
    a = np.array([[-1000.0, 1.0], [-50.0, -0.5]])

    def fun(t, x):
        return a @ x + np.array([math.sin(40 * t), 0.0])

    plain = LSODA(fun, 0.0, np.array([1.0, 0.0]), 2.0, rtol=1e-9, atol=1e-12, max_step=0.05)
    direct = lsoda.DirectLSODA(fun, 0.0, np.array([1.0, 0.0]), 2.0, rtol=1e-9, atol=1e-12, max_step=0.05)
    steps = 0
    while plain.status == "running":
        assert plain.step() is None and direct.step() is None
        assert direct.t == plain.t and direct.t_old == plain.t_old and direct.status == plain.status
        np.testing.assert_array_equal(direct.y, plain.y)
        s = np.linspace(plain.t_old, plain.t, 5)
        np.testing.assert_allclose(direct.dense_output()(s), plain.dense_output()(s), rtol=1e-13, atol=1e-15)
        np.testing.assert_allclose(direct.dense_output()(float(s[2])), plain.dense_output()(s[2]), rtol=1e-13)
        steps += 1
    assert steps > 50 and direct.nfev == plain.nfev and direct.njev == plain.njev


def test_the_outputs_filled_after_the_run_are_the_dense_outputs_values():
    """``Outputs`` (every output time of a run evaluated at its end) against each step's own
    dense output, over steps of every order LSODA used."""

    def fun(t, x):
        return [x[1], -x[0] - 0.1 * x[1] + math.cos(3 * t)]

    t_eval = np.linspace(0.0, 10.0, 1001)
    solver = lsoda.DirectLSODA(fun, 0.0, np.array([1.0, 0.0]), 10.0, rtol=1e-10, atol=1e-12)
    later, y, expected, reached, orders = lsoda.Outputs(2, 1001), np.zeros((2, 1001)), np.zeros((2, 1001)), 0, set()
    while solver.status == "running":
        solver.step()
        stop = int(np.searchsorted(t_eval, solver.t, side="right"))
        if stop > reached:
            later.add(solver, solver.t, reached, stop)
            expected[:, reached:stop] = solver.dense_output()(t_eval[reached:stop])
            reached = stop
        orders.add(int(solver._iwork[13]))  # noqa: SLF001
    later.write(y, t_eval)
    assert reached == 1001 and len(orders) >= 3
    np.testing.assert_allclose(y, expected, rtol=1e-12, atol=1e-14)
    np.testing.assert_allclose(y[0], expected[0], atol=0)  # (the same formula: to rounding)


def test_the_outputs_written_in_c_are_numpys_to_rounding(monkeypatch):
    """``Outputs.write`` in C (``clsoda.write_outputs``: the same formula in loops) against the
    numpy evaluation, on a run of steps of every order LSODA used and with orders dropping (the
    last column rescaled), over 3,001 output times (the store grown from 64 rows)."""

    def fun(t, x):
        return [x[1], -x[0] - 0.1 * x[1] + math.cos(3 * t), -50.0 * (x[2] - math.sin(t))]

    t_eval = np.linspace(0.0, 10.0, 3001)
    solver = lsoda.DirectLSODA(fun, 0.0, np.array([1.0, 0.0, 0.0]), 10.0, rtol=1e-10, atol=1e-12)
    later, reached, orders, drops = lsoda.Outputs(3, 3001), 0, set(), 0
    while solver.status == "running":
        solver.step()
        stop = int(np.searchsorted(t_eval, solver.t, side="right"))
        if stop > reached:
            later.add(solver, solver.t, reached, stop)
            reached = stop
        orders.add(int(solver._iwork[13]))  # noqa: SLF001
        drops += int(solver._iwork[14] < solver._iwork[13])  # noqa: SLF001
    assert reached == 3001 and len(orders) >= 3 and drops > 0
    assert clsoda.AVAILABLE, clsoda.REASON
    rows = later.rows
    book, store = later.book.copy(), later.store.copy()  # (numpy's evaluation rescales the store in place)
    written = {}
    for compiled in (False, True):
        monkeypatch.setattr(lsoda, "COMPILED_OUTPUTS", compiled)
        later.book[:], later.store[:] = book, store
        y = np.full((3, 3001), np.nan)
        later.write(y, t_eval)
        assert later.rows == 0
        written[compiled] = y
    assert rows > 64
    np.testing.assert_allclose(written[True], written[False], rtol=4 * np.finfo(float).eps, atol=1e-300)


def test_the_compiled_flip_test_agrees_with_the_relations_own():
    rng = np.random.default_rng(17)
    relations = [Relation(i, op, None, None, None, f"k{i}") for i, op in enumerate(HELD * 2)]  # type: ignore[arg-type]
    modes = [0.0] * len(relations)
    held = Held(lambda t, x: [], modes, relations)
    for _ in range(500):
        g = rng.choice([-1.0, -1e-300, 0.0, 1e-300, 2.0], size=len(relations)).tolist()
        modes[:] = rng.choice([0.0, 1.0, -1.0, SLIDING], size=len(relations)).tolist()
        assert held.any_flipped(g) == bool(held.flipped(g))


# Interval mode (DirectLSODA.interval, bondstudio.solving.watch): whole output intervals in one
# call of the routine, each taken again one step at a time where a relation came near its surface.


def run_modes(doc, monkeypatch, **options) -> tuple[bs.Result, bs.Result, dict[str, int]]:
    """The direct stepper's result one step per call and in interval mode, and how many
    intervals interval mode integrated whole (``clean``) and took again step by step (``redone``)."""
    monkeypatch.setattr(lsoda, "DIRECT", True)
    tally = {"clean": 0, "redone": 0}
    interval = lsoda.DirectLSODA.interval

    def counted(self, tout, flag):
        clean = interval(self, tout, flag)
        tally["clean" if clean else "redone"] += 1
        return clean

    monkeypatch.setattr(lsoda.DirectLSODA, "interval", counted)
    out = []
    for intervals in (False, True):
        monkeypatch.setattr(lsoda, "INTERVALS", intervals)
        out.append(bs.simulate(doc, method="LSODA", **options))
    return out[0], out[1], tally


def assert_same_in_interval_mode(step: bs.Result, whole: bs.Result, rtol: float, atol: float) -> None:
    """The same steps: the routine's own counts equal (a redone interval's are put back with its
    work arrays), the true count of right-hand-side calls no smaller (it counts the calls of the
    intervals taken twice), trajectories and events as ``assert_same`` has them."""
    assert_same(step, whole, rtol, atol, counts=("nfev_scipy", "njev", "nlu"))
    assert whole.stats["nfev"] >= step.stats["nfev"]


@pytest.mark.parametrize("name", MODELS)
def test_every_library_model_runs_the_same_in_interval_mode(name, monkeypatch):
    doc = paper(name)
    step, whole, tally = run_modes(doc, monkeypatch)
    assert_same_in_interval_mode(step, whole, doc.simulation.rtol, doc.simulation.atol)
    monkeypatch.setattr(lsoda, "DIRECT", False)  # and scipy's class, to the tolerance
    plain = bs.simulate(doc, method="LSODA")
    assert_same(plain, whole, doc.simulation.rtol, doc.simulation.atol, counts=("nfev_scipy", "njev", "nlu"))
    if step.stats["solved_by"] == "LSODA":
        assert tally["clean"] > 0


@pytest.mark.parametrize("name", EVENT_MODELS)
def test_the_event_models_switch_at_the_same_instants_in_interval_mode(name, monkeypatch):
    make, options = EVENT_MODELS[name]
    doc = make()
    rtol, atol = options.get("rtol", doc.simulation.rtol), options.get("atol", doc.simulation.atol)
    step, whole, tally = run_modes(doc, monkeypatch, **options)
    assert step.stats["event_count"] > 0
    assert_same_in_interval_mode(step, whole, rtol, atol)
    monkeypatch.setattr(lsoda, "DIRECT", False)  # and scipy's class, to the tolerance
    plain = bs.simulate(doc, method="LSODA", **options)
    assert_same(plain, whole, rtol, atol, counts=("nfev_scipy", "njev", "nlu"))
    if name == "ball on a Stop":  # (an end stop: the loop's plain steps throughout)
        assert tally == {"clean": 0, "redone": 0}
    else:
        assert tally["redone"] > 0 and tally["clean"] > 0


@pytest.mark.parametrize("c", [1.0 - 1e-7, 1.0 + 1e-12])
def test_a_surface_grazed_at_its_peak_is_decided_as_in_step_mode(c, monkeypatch):
    """A time relation that the drive only grazes (``sin(w t) > c`` with c just under 1: true for
    about 5e-4 s at each peak, or c just over 1: never true): interval mode takes the intervals
    around each peak again one step at a time (the surface comes within its margin) and switches
    exactly where one step per call does, or not at all."""
    doc = rc_step("V*(sin(w*t) > c)", t_end=2.0, points=41, w=2 * math.pi, c=c)
    step, whole, tally = run_modes(doc, monkeypatch)
    assert_same_in_interval_mode(step, whole, doc.simulation.rtol, doc.simulation.atol)
    assert tally["redone"] >= 2 and tally["clean"] > 0
    if c > 1.0:
        assert step.stats["event_count"] == 0


def test_the_generated_watched_rhs_is_the_switched_rhs_and_flags_as_the_wrapper():
    """``pipeline.watching``'s right-hand side (surfaces in the same call) against the switched
    ``rhs`` and ``watch.watched`` around it: the same rates, the same calls counted, and the flag
    raised at the same evaluations, on random states near and far from the string tube's
    surfaces, in random modes (held either way, or not held)."""
    from bondstudio.pipeline import watching
    from bondstudio.pipeline.analysis import analyze
    from bondstudio.solving import watch

    doc = paper("string_tube_unlike")
    compiled = analyze(doc).compiled
    p = tuple(float(doc.parameters[n].value) for n in compiled.system.parameters)
    k = len(compiled.switching.relations)
    modes = [0.0] * k
    rhs, _, surfaces = compiled.make_switched(p, math.inf, modes)
    ops = [r.op for r in compiled.switching.relations]
    rng = np.random.default_rng(7)
    x = rng.normal(scale=1e-3, size=6)
    sides_a, w2_a, flag_a = [0.0] * k, [0.0] * k, [0]
    sides_b, w2_b, flag_b = [0.0] * k, [0.0] * k, [0]
    before = surfaces(0.0, x)
    fast = watching.make_watched(compiled, p, math.inf, modes, rhs.calls, sides_a, w2_a, flag_a, before)
    assert fast is not None
    slow = watch.watched(rhs, surfaces, sides_b, w2_b, flag_b, before)
    raised = 0
    for _ in range(400):
        modes[:] = rng.choice([0.0, 1.0, -1.0], size=k).tolist()
        floor = (10.0 ** rng.uniform(-8, 0, size=k)).tolist()
        watch.arm(ops, modes, floor, sides_a, w2_a)
        watch.arm(ops, modes, floor, sides_b, w2_b)
        x = x + rng.normal(scale=10.0 ** rng.uniform(-9, -2), size=6)
        t = float(rng.uniform(0, 2))
        flag_a[0] = flag_b[0] = 0
        calls = rhs.calls[0]
        np.testing.assert_array_equal(np.asarray(fast(t, x)), np.asarray(rhs(t, x)))
        assert rhs.calls[0] == calls + 2  # (the watched one counts in rhs's own list)
        slow(t, x)
        assert flag_a[0] == flag_b[0]
        raised += flag_a[0]
    assert 0 < raised < 400


def test_the_watch_raises_its_flag_on_the_wrong_side_near_the_surface_and_on_nan():
    from bondstudio.solving import watch

    g = [0.0]
    sides, w2, flag = [0.0], [0.0], [0]
    fun = watch.watched(lambda t, x: x, lambda t, x: g, sides, w2, flag, [1.0])

    def raised(value: float, mode: float, op: str = ">", floor: float = 1e-3) -> bool:
        watch.arm([op], [mode], [floor], sides, w2)
        g[0] = value
        flag[0] = 0
        fun(0.0, np.zeros(1))
        return bool(flag[0])

    assert not raised(1.0, 1.0)  # held true (">"), far on its side, not moving
    assert raised(-1.0, 1.0)  # the wrong side
    assert not raised(-1.0, 0.0)  # held false: g <= 0 is its side
    assert raised(1.0, 0.0)
    assert not raised(1.0, 0.0, "<")  # "<" held false: g >= 0 is its side
    assert raised(0.5, 1.0)  # moving 0.5 a call, 0.5 from the surface: near
    assert raised(0.3, 1.0, floor=0.0)  # moving 0.2 a call, 0.3 from it: near
    assert not raised(0.3, 1.0, floor=0.0)  # not moving: far enough
    assert raised(0.3, 1.0, floor=0.3)  # within the floor
    assert not raised(-5.0, -1.0) and not raised(5.0, -1.0) and not raised(0.0, -1.0)  # not held
    assert raised(math.nan, 1.0)


def test_the_work_arrays_are_freed_after_a_run(monkeypatch):
    """scipy 1.17's wrapper of the routine keeps a reference to ``rwork`` and ``iwork`` at every
    call that returns: the direct stepper gives them back, so a run's work arrays are freed with
    its solvers (they were kept for ever: 433 kB a run of a 200-state chain), whichever way it
    stepped (one step per call, the quiet steps in a row, whole output intervals)."""
    made: list[weakref.ref] = []
    init = lsoda.DirectLSODA.__init__

    def kept(self, *args, **kwargs):
        init(self, *args, **kwargs)
        made.extend((weakref.ref(self._rwork), weakref.ref(self._iwork)))  # noqa: SLF001

    monkeypatch.setattr(lsoda.DirectLSODA, "__init__", kept)
    monkeypatch.setattr(lsoda, "DIRECT", True)
    for intervals in (False, True):
        monkeypatch.setattr(lsoda, "INTERVALS", intervals)
        result = bs.simulate(paper("string_tube_unlike"), method="LSODA")
        assert result.stats["event_count"] >= 5  # (a solver afresh at each switch)
    solver = lsoda.DirectLSODA(lambda t, x: -x, 0.0, np.ones(2), 1.0, rtol=1e-8, atol=1e-10)
    while solver.status == "running":
        solver.step()
    del solver
    gc.collect()
    assert len(made) > 10
    assert all(ref() is None for ref in made)


def test_the_references_given_back_are_only_those_the_routine_kept():
    """A work array's count of references is the same after any number of steps, and never
    below what its holders hold (an array also held elsewhere keeps that reference)."""
    if not lsoda.LEAKS:
        pytest.skip("this scipy's routine keeps no reference")
    solver = lsoda.DirectLSODA(lambda t, x: -x, 0.0, np.ones(2), 5.0, rtol=1e-8, atol=1e-10)
    also = [solver._rwork, solver._iwork]  # noqa: SLF001
    before = (sys.getrefcount(also[0]), sys.getrefcount(also[1]))
    for _ in range(5):
        solver.step()
    solver.steps_while(lambda t, x: t < 1.0)
    assert solver.interval(2.0, [0])
    assert (sys.getrefcount(also[0]), sys.getrefcount(also[1])) == before
    np.testing.assert_allclose(solver.y, np.exp(-solver.t) * np.ones(2), rtol=1e-6)
