"""LSODA stepped from C (``bondstudio.solving.clsoda``: scipy's own ``lsoda.c`` driven by the loop
of ``driver.c``, the native rates, flip test and output notes called through pointers) against
the same steps through scipy's Python binding (``lsoda.COMPILED`` False, the reference): every
series to the last digit, the same events, counts, partial results, errors and diagnostics.

Every test checks that the C loop really ran: its calls (``clsoda.steps``, wrapped) are recorded
with what each returned and the pointers it was given (the flip test's, the Jacobian's)."""

from __future__ import annotations

import ctypes
import math
import sys
import threading
import time
from pathlib import Path
from typing import NamedTuple

import numpy as np
import pytest

import bondstudio as bs
from bondstudio.core import budget
from bondstudio.pipeline import native
from bondstudio.pipeline.analysis import analyze, flattened
from bondstudio.pipeline.compiler import TimeBudgetExceeded
from bondstudio.pipeline.jacobian import make_jacobian
from bondstudio.solving import clsoda, lsoda
from bondstudio.solving import simulate as simulating
from tests.engine.engine_helpers import bond, cancel_at_first_switch_after, el, model, paper
from tests.engine.test_fast_lsoda import MODELS
from tests.engine.test_native import assert_identical, compilable
from tests.engine.test_native import compiled_at_once as compiled_at_once  # (fixtures, autouse)
from tests.engine.test_native import native_cache as native_cache

REPO = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(REPO / "bench"))
from chain import chain_document  # noqa: E402

#: The tests that step: numba for the native code, scipy's routine for the reference.
stepping = pytest.mark.skipif(
    not native.available() or not lsoda.AVAILABLE, reason="numba is not installed, or this scipy has no LSODA routine"
)


class Call(NamedTuple):
    """One call of the C loop: what it returned, the steps it took, the flip test's and the
    Jacobian's pointers (None or 0: none given), and the thread that made it."""

    code: int
    steps: int
    flipped: int | None
    jacobian: int | None
    thread: int


class Loop(list[Call]):
    @property
    def codes(self) -> list[int]:
        return [c.code for c in self]


@pytest.fixture
def loop(monkeypatch) -> Loop:
    """The calls of the C loop, recorded (``clsoda.steps`` wrapped: ``lsoda`` calls it by name)."""
    calls = Loop()
    steps = clsoda.steps

    def recorded(*arguments):
        code = steps(*arguments)
        taken = ctypes.c_int32.from_address(arguments[-1]).value  # (its last argument: where it says)
        calls.append(Call(code, taken, arguments[4], arguments[5], threading.get_ident()))
        return code

    monkeypatch.setattr(clsoda, "steps", recorded)
    return calls


def run_both(doc, monkeypatch, loop: Loop, **options) -> tuple[bs.Result, bs.Result]:
    """The binding's result (the reference) and the C loop's, both with the native code, one step
    per call and the native step test; ``loop`` then holds the C run's calls (the binding's run
    made none)."""
    monkeypatch.setattr(lsoda, "INTERVALS", False)
    monkeypatch.setattr(lsoda, "NATIVE_NOTING", True)
    out = []
    for compiled in (False, True):
        monkeypatch.setattr(lsoda, "COMPILED", compiled)
        loop.clear()
        out.append(bs.simulate(doc, method="LSODA", **options))
        if not compiled:
            assert loop == []
    return out[0], out[1]


def assert_same_run(binding: bs.Result, c: bs.Result) -> None:
    """``assert_identical`` (every series to the last digit, events, counts, partial, stopped at)
    and the same stepper, right-hand side, Jacobian and warnings."""
    assert_identical(binding, c)
    for key in ("rhs", "solved_by", "jacobian", "points", "max_step"):
        assert c.stats[key] == binding.stats[key], key
    assert [w["code"] for w in c.stats["warnings"]] == [w["code"] for w in binding.stats["warnings"]]


def failure(doc, monkeypatch) -> list[tuple[type, str]]:
    """How a run fails: the error with its diagnostics, then the exception it came from, and
    before those the exception of the run with the relations held, when it failed and the run
    was made again with them as written (``simulate``'s ``_unheld_warning``)."""
    raised: list[tuple[type, str]] = []
    unheld = simulating._unheld_warning  # noqa: SLF001

    def noted(exc):
        raised.append((type(exc), str(exc)))
        return unheld(exc)

    monkeypatch.setattr(simulating, "_unheld_warning", noted)
    with pytest.raises(bs.SimulationError) as info:
        bs.simulate(doc, method="LSODA")
    error = info.value
    cause = error.__cause__ or error.__context__
    return [*raised, (type(cause), str(cause)), (type(error), repr([d.to_dict() for d in error.diagnostics]))]


def rc(effort: str, t_end: float = 1.0):
    """A capacitor charged through a resistor by an effort source with this law."""
    return model(
        [
            el("E", "Se", effort=effort),
            el("J", "1"),
            el("R", "R", resistance="R0"),
            el("C", "C", compliance="C0", initial=0.0),
        ],
        [bond("b1", "E", "J"), bond("b2", "J", "R"), bond("b3", "J", "C")],
        parameters={"V": 1.0, "R0": 0.5, "C0": 0.2},
        simulation={"t_end": t_end, "points": 101},
    )


# 1. The library


def test_the_library_is_built_and_loads():
    """Not a skip: the package's install (``make setup``: ``pip install -e backend``, setup.py)
    builds it; a machine without a C compiler fails here, with the reason."""
    assert clsoda.REASON is None
    assert clsoda.AVAILABLE is True
    assert lsoda.COMPILED is True  # (on by default)


# 2. The library's models


@stepping
@pytest.mark.parametrize("name", MODELS)
def test_every_library_model_gives_the_bindings_digits_in_the_c_loop(name, monkeypatch, loop):
    doc = paper(name)
    binding, c = run_both(doc, monkeypatch, loop)
    assert_same_run(binding, c)
    assert c.stats["rhs"] == ("native" if compilable(doc) else binding.stats["rhs"])
    if c.stats["rhs"] == "native":
        assert clsoda.FINISHED in loop.codes
        assert all(code >= 0 for code in loop.codes), loop.codes  # (nothing failed)
        if binding.stats["jacobian"] == "analytic":  # (the routine was given it, to call from C)
            assert all(call.jacobian for call in loop)
    else:
        assert loop == []


# 3. The string tube: held relations, five switches, the output store grown


@stepping
@pytest.mark.parametrize("points", [2, 41, 401, 3001])
def test_the_string_tube_gives_the_bindings_digits_at_any_number_of_output_times(points, monkeypatch, loop):
    """Its store of step histories has 64 rows at first (one per output time at most): past 64
    output times the C loop comes back when it is full (FULL), the store is grown and the step
    noted in Python."""
    binding, c = run_both(paper("string_tube_unlike"), monkeypatch, loop, points=points)
    assert c.stats["rhs"] == "native" and c.stats["event_count"] >= 5
    assert_same_run(binding, c)
    assert clsoda.FLIPPED in loop.codes and clsoda.FINISHED in loop.codes
    assert (clsoda.FULL in loop.codes) == (points > 64)
    assert all(call.flipped for call in loop)  # (the flip test given: held relations)


@stepping
@pytest.mark.parametrize("steps", [1, 7])
def test_the_c_loop_coming_back_every_few_steps_gives_the_same_digits(steps, monkeypatch, loop):
    """The C loop's budget of steps spent (BUDGET: the step tested and noted in Python, and with
    one step a call the store grown there too), as a slow machine has it with its 5 ms budget."""
    monkeypatch.setattr(lsoda, "_STEPS", steps)
    binding, c = run_both(paper("string_tube_unlike"), monkeypatch, loop, points=401)
    assert_same_run(binding, c)
    assert loop.codes.count(clsoda.BUDGET) > 400 // steps
    assert all(call.steps == steps for call in loop if call.code == clsoda.BUDGET)
    assert all(1 <= call.steps <= steps for call in loop)
    assert (clsoda.FULL in loop.codes) == (steps > 1)


@stepping
def test_the_c_loop_on_a_budget_of_no_seconds_gives_the_same_digits(monkeypatch, loop):
    """The C loop's budget of seconds 0: it looks at the clock every 16 steps, and comes back."""
    monkeypatch.setattr(lsoda, "_SECONDS", 0.0)
    binding, c = run_both(paper("string_tube_unlike"), monkeypatch, loop)
    assert_same_run(binding, c)
    assert loop.codes.count(clsoda.BUDGET) >= 10
    assert all(call.steps == 16 for call in loop if call.code == clsoda.BUDGET)
    assert all(1 <= call.steps <= 16 for call in loop)


# 4. The Jacobian, called from C through a ctypes callback


@stepping
def test_the_analytic_jacobian_is_called_from_the_c_loop(monkeypatch, loop):
    """The string tube is stiff: LSODA evaluates the analytic Jacobian, here through the C loop's
    callback, once for each evaluation the routine counts."""
    made = lsoda._CLoop._jacobian  # noqa: SLF001
    called = [0]

    def counting(self, jac, n):
        inner = made(self, jac, n)

        def callback(*arguments):
            called[0] += 1
            return inner(*arguments)

        return callback

    monkeypatch.setattr(lsoda._CLoop, "_jacobian", counting)  # noqa: SLF001
    binding, c = run_both(paper("string_tube_unlike"), monkeypatch, loop)
    assert_same_run(binding, c)
    assert c.stats["jacobian"] == "analytic" and c.stats["njev"] > 0
    assert called[0] == c.stats["njev"]
    assert all(call.jacobian for call in loop)


@stepping
def test_lsodas_own_differences_in_the_c_loop(monkeypatch, loop):
    """No Jacobian given (a small native system differenced by LSODA itself: NULL for the
    Jacobian's pointer): the routine's differences of the native rates, in C, the same."""
    monkeypatch.setattr(simulating, "NATIVE_DIFFERENCES_MAX_STATES", 16)
    binding, c = run_both(paper("string_tube_unlike"), monkeypatch, loop)
    assert_same_run(binding, c)
    assert c.stats["jacobian"] == "finite-differences" and c.stats["njev"] > 0
    assert loop and not any(call.jacobian for call in loop)


def stepped_directly(
    monkeypatch, loop: Loop, jac_of, raises: type[BaseException] | None = None, atol: float | np.ndarray = 1e-10
) -> list[tuple]:
    """The string tube's native code (its relations not held: no switches) stepped directly by
    ``DirectLSODA.steps_noting`` to 2 s through the binding, then in the C loop, with the
    Jacobian ``jac_of(analytic)`` (``analytic``: the string tube's own); ``raises``: what it is
    to raise out of ``steps_noting``; ``atol``: one, or one per state. Each way's end: the
    solver's time, step, state and counts, the output rows noted and the C loop's calls."""
    doc = paper("string_tube_unlike")
    compiled = analyze(doc).compiled
    system = compiled.system
    code = native.wait(compiled)
    assert code is not None
    values = simulating.parameter_values(flattened(doc).document, system.parameters, None)
    p = tuple(values[name] for name in system.parameters)
    x0 = np.array([1e-3 * (i + 1) for i in range(len(system.states))])
    times = np.linspace(0.0, 2.0, 41)
    monkeypatch.setattr(lsoda, "NATIVE_NOTING", True)
    ends = []
    for on in (False, True):
        monkeypatch.setattr(lsoda, "COMPILED", on)
        loop.clear()
        modes = native.Modes([-1.0] * len(compiled.switching.relations))
        rhs, _ = code.make(p, time.perf_counter, math.inf, modes, TimeBudgetExceeded)
        jac = jac_of(make_jacobian(compiled, p, rhs, False, modes))
        solver = lsoda.DirectLSODA(rhs, 0.0, x0, 2.0, rtol=1e-8, atol=atol, jac=jac)
        quiet, p_array, m_array = rhs.quiet
        outputs = lsoda.Outputs(len(x0), len(times))
        try:
            while solver.status == "running":
                solver.steps_noting(quiet, p_array, m_array, times, outputs)
        except BaseException as error:  # noqa: BLE001 (checked below)
            assert raises is not None and isinstance(error, raises), error
        else:
            assert raises is None
        rows = outputs.store[: outputs.rows].tolist()
        ends.append((solver.t, solver.t_old, solver.y.tolist(), solver.nfev, solver.njev, rows, loop.codes))
        assert bool(loop) == on
    return ends


@stepping
def test_a_jacobian_function_is_copied_from_an_array_still_held(monkeypatch, loop):
    """A Jacobian given as a plain function (not the analytic one, which writes in place): the
    callback copies its array, column by column, into the routine's matrix with
    ``ctypes.memmove``, which releases the GIL, so another thread may allocate meanwhile. Here an
    array of the same size is made (and filled with NaN) during each copy, as another thread's
    would be: the column-major array copied from must still be held then, or its freed memory
    is handed out and the routine gets NaN (before the fix: other steps in the C loop; four
    threads running the string tube at once gave other steps in 5 runs of 30)."""
    memmove = ctypes.memmove

    def allocating(destination, source, count):
        np.full(count // 8, math.nan)  # (made and freed while the source's memory is in use)
        return memmove(destination, source, count)

    monkeypatch.setattr(ctypes, "memmove", allocating)
    ends = stepped_directly(monkeypatch, loop, lambda analytic: lambda t, x: analytic(t, x))
    assert ends[1][:-1] == ends[0][:-1]
    assert ends[0][0] == 2.0 and ends[0][4] > 0  # (to the end, the Jacobian evaluated)
    assert ends[1][-1] == [clsoda.FINISHED]


@stepping
def test_the_analytic_jacobian_written_in_place_steps_directly_the_same(monkeypatch, loop):
    """The analytic Jacobian (``Jacobian.into``, into the routine's matrix) and the same as a
    plain function (copied): the very same steps both ways."""
    direct = stepped_directly(monkeypatch, loop, lambda analytic: analytic)
    copied = stepped_directly(monkeypatch, loop, lambda analytic: lambda t, x: analytic(t, x))
    assert direct[1][:-1] == direct[0][:-1] == copied[1][:-1] == copied[0][:-1]
    assert direct[0][4] > 0 and direct[1][-1] == [clsoda.FINISHED]


@stepping
def test_an_absolute_tolerance_per_state_steps_directly_the_same(monkeypatch, loop):
    """``atol`` an array (the routine's itol 2, read from the C loop's own copy): the same steps
    both ways, and not the steps of one atol for all."""
    atol = np.array([1e-10, 1e-9, 1e-10, 1e-11, 1e-8, 1e-10])
    each = stepped_directly(monkeypatch, loop, lambda analytic: analytic, atol=atol)
    one = stepped_directly(monkeypatch, loop, lambda analytic: analytic)
    assert each[1][:-1] == each[0][:-1]
    assert each[0][3] != one[0][3]  # (other steps: another count of calls)
    assert each[1][-1] == [clsoda.FINISHED]


class Failing(Exception):
    """What the Jacobian below raises."""


@stepping
@pytest.mark.parametrize("error", [ValueError, Failing, TimeBudgetExceeded, KeyboardInterrupt])
@pytest.mark.parametrize("written", [True, False], ids=["in place", "copied"])
def test_a_jacobian_that_raises_raises_the_same_out_of_the_c_loop(error, written, monkeypatch, loop):
    """The analytic Jacobian raising at its third call (written in place, or given as a plain
    function): the same exception out of ``steps_noting`` both ways (not a RuntimeError, not a
    crash), the solver left after the same steps."""
    calls = [0]

    def failing(analytic):
        def third(t, x, *more):
            calls[0] += 1
            if calls[0] % 3 == 0:  # (the third call of each way's run)
                raise error("the third Jacobian")
            return analytic(t, x) if not more else analytic.into(t, x, *more)

        if not written:
            return third

        class InPlace:  # (the analytic Jacobian: called through the binding, written in place in C)
            def __call__(self, t, x):
                return third(t, x)

            def into(self, t, x, out):
                third(t, x, out)

        return InPlace()

    ends = stepped_directly(monkeypatch, loop, failing, raises=error)
    assert calls[0] == 6
    assert ends[1][:-1] == ends[0][:-1]
    assert 0 < ends[0][0] < 2.0
    assert ends[1][-1] == [clsoda.JACOBIAN_FAILED]


# 5. A law or a flip test that fails in C


@stepping
@pytest.mark.parametrize(
    ("effort", "t_end", "raised", "code"),
    [
        # 1/0 once the relation t >= 0.5 holds
        pytest.param("V/(1 - step(t - 0.5))", 1.0, ZeroDivisionError, clsoda.RATES_FAILED, id="division by zero"),
        # sqrt of a negative past t = 0.5 (no relation)
        pytest.param("V*sqrt(0.5 - t)", 1.0, ValueError, clsoda.RATES_FAILED, id="domain error in a law"),
        # the relation sqrt(1 - t) > 0.5, held false from t = 0.75 on: only its surface (in the
        # flip test) reads sqrt(1 - t), which fails past t = 1
        pytest.param(
            "where(sqrt(1 - t) > 0.5, V, 2*V)", 1.5, ValueError, clsoda.FLIP_FAILED, id="domain error in a flip test"
        ),
        # max's switch (0 >= sqrt(1 - t) - 0.5) likewise
        pytest.param("V*max(0.0, sqrt(1 - t) - 0.5)", 1.5, ValueError, clsoda.FLIP_FAILED, id="domain error in max"),
    ],
)
@pytest.mark.parametrize("steps", [lsoda._STEPS, 1], ids=["stepping on", "back every step"])  # noqa: SLF001
def test_a_failing_law_fails_the_run_as_through_the_binding(effort, t_end, raised, code, steps, monkeypatch, loop):
    """The C loop leaves the routine (RATES_FAILED) or the steps (FLIP_FAILED; or, back after
    every step, the step's test in C fails where the loop hands it back) and the call is made
    again in Python: the same exception (a held run's failure makes ``simulate`` run the laws as
    written, in Python, which fail too), the same error and diagnostics as through the binding."""
    doc = rc(effort, t_end)
    assert compilable(doc)
    monkeypatch.setattr(lsoda, "INTERVALS", False)
    monkeypatch.setattr(lsoda, "_STEPS", steps)
    failures = []
    for on in (False, True):
        monkeypatch.setattr(lsoda, "COMPILED", on)
        loop.clear()
        failures.append(failure(doc, monkeypatch))
    assert failures[1] == failures[0]
    assert failures[0][0][0] is raised  # (the first failure: the native code's, in C)
    assert "'code': 'arithmetic'" in failures[0][-1][1]
    if steps == 1 and code == clsoda.FLIP_FAILED:  # (the failed test was the loop's, after BUDGET)
        assert loop.codes[-1] == clsoda.BUDGET
    else:
        assert loop.codes[-1] == code
    assert all(c >= 0 for c in loop.codes[:-1])


@stepping
def test_the_routine_failing_fails_the_run_as_through_the_binding(monkeypatch, loop):
    """Tolerances the routine cannot meet (istate -2: excess accuracy requested, the state still
    about 0): FAILED from the C loop, the same diagnostics (the time it stopped at, the
    routine's message) as through the binding."""
    doc = rc("V*sin(3*t)")
    monkeypatch.setattr(lsoda, "INTERVALS", False)
    diagnostics = []
    for on in (False, True):
        monkeypatch.setattr(lsoda, "COMPILED", on)
        loop.clear()
        with pytest.raises(bs.SimulationError) as info:
            bs.simulate(doc, method="LSODA", rtol=1e-15, atol=1e-300)
        diagnostics.append([d.to_dict() for d in info.value.diagnostics])
    assert diagnostics[1] == diagnostics[0]
    assert diagnostics[0][0]["code"] == "integration-failed"
    assert "excess accuracy requested" in diagnostics[0][0]["message"]
    assert loop.codes == [clsoda.FAILED]


# 6. Stopped: cancelled, or past the time budget


@stepping
def test_a_run_cancelled_at_a_switch_gives_the_same_partial_result(monkeypatch, loop):
    """The work stopped at the string tube's first switch after t = 0.5 (where it stops does not
    depend on the machine): the same partial result, the output times noted up to there."""
    cancel = cancel_at_first_switch_after(monkeypatch, 0.5)
    monkeypatch.setattr(lsoda, "INTERVALS", False)
    doc = paper("string_tube_unlike")
    results = []
    for on in (False, True):
        cancel.clear()
        loop.clear()
        monkeypatch.setattr(lsoda, "COMPILED", on)
        with budget.working_within(budget.Deadline(cancel=cancel)):
            results.append(bs.simulate(doc, method="LSODA"))
    binding, c = results
    assert c.stats["rhs"] == "native"
    assert binding.stats["partial"] is True and 0.5 < binding.stats["stopped_at"] < 1.5
    assert 1 < len(binding.t) < 401
    assert_same_run(binding, c)
    assert loop and clsoda.FLIPPED in loop.codes


class Expiring(budget.Deadline):
    """A deadline (not cancelled) that passes at its ``checks``-th check: a time budget spent at a
    point that does not depend on the machine's speed."""

    def __init__(self, checks: int, loop: Loop):
        super().__init__()
        self.left, self.loop = checks, loop
        self.passed_after: int | None = None  # (the C loop's calls made when it passed)

    def passed(self, now: float | None = None) -> bool:
        self.left -= 1
        if self.left == 0:
            self.passed_after = len(self.loop)
        return self.left <= 0


@stepping
@pytest.mark.parametrize("checks", [1, 2, 12])
def test_a_time_budget_spent_stops_the_c_loop(checks, monkeypatch, loop):
    """The deadline (passed at its first, second, twelfth check) stops the run with
    SimulationTimeout both ways; the C loop (back every 16 steps, its seconds' budget 0) made no
    call once it had passed."""
    monkeypatch.setattr(lsoda, "_SECONDS", 0.0)
    monkeypatch.setattr(lsoda, "INTERVALS", False)
    doc = paper("string_tube_unlike")
    diagnostics = []
    for on in (False, True):
        monkeypatch.setattr(lsoda, "COMPILED", on)
        loop.clear()
        deadline = Expiring(checks, loop)
        monkeypatch.setattr(simulating, "_deadline", lambda at, deadline=deadline: deadline)
        with pytest.raises(bs.SimulationTimeout) as info:
            bs.simulate(doc, method="LSODA", time_budget=60.0)
        diagnostics.append([d.to_dict() for d in info.value.diagnostics])
        assert deadline.passed_after == len(loop)
    assert diagnostics[1] == diagnostics[0]
    assert diagnostics[0][0]["code"] == "time-budget"
    assert len(loop) >= checks and all(c >= 0 for c in loop.codes)


# 7. Threads


@stepping
def test_threads_stepping_at_once_give_the_runs_one_after_another(monkeypatch, loop):
    """Four threads each running the string tube (its own Ks1) in the C loop at once (each loop's
    context thread-local, the GIL released in the routine, taken back by the Jacobian's callback):
    exactly the results of the same runs one after another, which are the binding's."""
    monkeypatch.setattr(lsoda, "INTERVALS", False)
    doc = paper("string_tube_unlike")
    stiffness = [8e4, 9e4, 1.1e5, 1.2e5]

    def run(ks: float) -> bs.Result:
        return bs.simulate(doc, method="LSODA", parameters={"Ks1": ks})

    monkeypatch.setattr(lsoda, "COMPILED", False)
    binding = [run(ks) for ks in stiffness]
    monkeypatch.setattr(lsoda, "COMPILED", True)
    alone = [run(ks) for ks in stiffness]
    assert len({a["thetaP"].tobytes() for a in alone}) == 4  # (four different runs)
    for a, b in zip(binding, alone):
        assert_same_run(a, b)
    loop.clear()
    together: list[bs.Result | BaseException | None] = [None] * 4
    start = threading.Barrier(4, timeout=120)

    def in_thread(i: int) -> None:
        try:
            start.wait()
            together[i] = run(stiffness[i])
        except BaseException as error:  # noqa: BLE001 (raised in the test's thread below)
            together[i] = error

    threads = [threading.Thread(target=in_thread, args=(i,)) for i in range(4)]
    for thread in threads:
        thread.start()
    for thread in threads:
        thread.join(timeout=300)
    for i, result in enumerate(together):
        if isinstance(result, BaseException):
            raise result
        assert isinstance(result, bs.Result), i
        assert result.stats["rhs"] == "native"
        assert_same_run(alone[i], result)
    assert {call.thread for call in loop} == {thread.ident for thread in threads}
    assert all(call.jacobian for call in loop)


# 8. No held relations


@stepping
def test_a_system_without_held_relations_in_the_c_loop(monkeypatch, loop):
    """A chain of six cells: no flip test (its pointer NULL), only the output notes in C."""
    doc = bs.parse_document(chain_document(6))
    binding, c = run_both(doc, monkeypatch, loop, t_end=2.0)
    assert c.stats["rhs"] == "native" and c.stats["event_count"] == 0
    assert_same_run(binding, c)
    assert loop and not any(call.flipped for call in loop)
    assert clsoda.FLIPPED not in loop.codes and clsoda.FINISHED in loop.codes
