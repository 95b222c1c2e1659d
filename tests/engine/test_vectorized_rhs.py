"""Issue #17: the sparse right-hand side (the rates as ``A x + B w + c``, ``pipeline/linear_part.py``)
gives the rates of the straight-line code.

Checked on random states and times for every library model (the sparse form forced on, whatever
the model's size), for chains of mass-spring-damper cells of several sizes, and for models whose
laws switch, read a measured column, hold an algebraic loop or a storage element in derivative
causality; whole trajectories against the plain code and against a hand-written NumPy chain.
"""

from __future__ import annotations

import importlib.util
import math
import time
from pathlib import Path

import numpy as np
import pytest
from scipy.integrate import solve_ivp

import bondstudio as bs
from bondstudio.pipeline import compiler, linear_part
from bondstudio.pipeline.analysis import analyze, clear_cache, flattened
from bondstudio.solving.simulate import parameter_values
from tests.engine.engine_helpers import MODELS, REPO

_spec = importlib.util.spec_from_file_location("bench_chain", REPO / "bench" / "chain.py")
assert _spec is not None and _spec.loader is not None
_chain = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(_chain)
chain_document = _chain.chain_document

LIBRARY = sorted(MODELS.glob("*.json"))


def _parameters(doc, system) -> tuple[float, ...]:
    values = parameter_values(flattened(doc).document, system.parameters)
    return tuple(values[n] for n in system.parameters)


@pytest.fixture
def forced(monkeypatch):
    """The sparse form for every system, however small or nonlinear."""
    monkeypatch.setattr(compiler, "FAST_MIN_STATES", 0)
    monkeypatch.setattr(compiler, "FAST_MAX_SCALAR_SHARE", 1.0)


def _rates(rhs, t, x):
    try:
        return np.asarray(rhs(t, x), dtype=float), None
    except Exception as exc:  # (a nonlinear law may refuse a random state: both forms must agree)
        return None, type(exc)


def _compare_on_random_states(system, p, fast_maker, draws: int = 25, seed: int = 1) -> int:
    """The sparse and the plain rates at random (t, x, Stop inputs): equal to 1e-12 of the
    size of what is summed. Returns how many draws both evaluated."""
    compiled = compiler.compile_system(system)
    plain, _ = compiled.make(p, fast=False)
    fast = fast_maker(p, math.inf, getattr(plain, "inputs", None))
    assert fast is not None
    rng = np.random.default_rng(seed)
    n = len(system.states)
    evaluated = 0
    for _ in range(draws):
        x = rng.normal(size=n) * rng.choice([1e-3, 1.0, 10.0])
        t = float(rng.uniform(0.0, 2.0))
        for j in range(len(getattr(plain, "inputs", []))):
            plain.inputs[j] = float(rng.normal())
        want, want_error = _rates(plain, t, x)
        got, got_error = _rates(fast, t, x)
        assert got_error == want_error
        if want is None:
            continue
        assert got is not None and got.shape == want.shape
        # the same sums in another order: within a few ulps of the terms' size (A|x| + |w| bounds it)
        scale = np.abs(want) + 1e-300
        part = linear_part.extract(system)
        if part is not None:
            a, _, _ = part.matrices(lambda name: p[system.parameters.index(name)])
            scale = scale + abs(a) @ np.abs(x)
        assert np.all(np.abs(got - want) <= 1e-12 * scale + 1e-300), np.max(np.abs(got - want) / scale)
        evaluated += 1
    return evaluated


@pytest.mark.parametrize("path", LIBRARY, ids=[p.stem for p in LIBRARY])
def test_every_library_model_has_the_same_rates_in_the_sparse_form(path, forced):
    doc = bs.load_document(path)
    a = analyze(doc)
    _, system, _ = a.simulable()
    maker = compiler._compile_fast(system)
    if maker is None:  # (forms past the budget: the plain code is kept, which is what runs)
        assert linear_part.extract(system) is None
        return
    assert _compare_on_random_states(system, _parameters(doc, system), maker) > 0


@pytest.mark.parametrize("n", [16, 40, 100, 400])
def test_chains_of_every_size_take_the_sparse_form_and_keep_their_rates(n):
    doc = bs.parse_document(chain_document(n))
    a = analyze(doc)
    system = a.system
    maker = a.compiled.fast_rhs
    if n * 2 < compiler.FAST_MIN_STATES:
        assert maker is None
        return
    assert maker is not None
    part = linear_part.extract(system)
    assert part is not None
    # only the drive is scalar code; A holds the chain: 3 entries per momentum row and 2 per spring
    # row, less one at each end (the first mass has no spring before it, the last none after it)
    assert len(part.terms) == 1 and len(part.a) == 5 * n - 2
    assert _compare_on_random_states(system, _parameters(doc, system), maker) == 25


def test_the_linear_part_of_a_chain_is_its_jacobian():
    """A is d(rate)/dx: compared with central differences of the plain code."""
    doc = bs.parse_document(chain_document(20))
    system = analyze(doc).system
    p = _parameters(doc, system)
    part = linear_part.extract(system)
    assert part is not None
    a, b, c = part.matrices(lambda name: p[system.parameters.index(name)])
    plain, _ = compiler.compile_system(system).make(p, fast=False)
    x = np.random.default_rng(3).normal(size=40)
    numeric = np.empty((40, 40))
    for j in range(40):
        h = np.zeros(40)
        h[j] = 1e-6
        numeric[:, j] = (np.asarray(plain(0.4, x + h)) - np.asarray(plain(0.4, x - h))) / 2e-6
    np.testing.assert_allclose(a.toarray(), numeric, atol=1e-7)
    assert b.shape == (40, 1) and b[0, 0] == 1.0 and not c.any()  # the force drives the first mass


def _numpy_chain(n: int, m: float, b: float, k: float, F0: float):
    """The chain's equations written by hand as array operations."""

    def rhs(t, x):
        p, q = x[0::2], x[1::2]
        v, spring = p / m, k * q
        dp = -b * v - spring
        dp[0] += F0 * math.sin(2 * t)
        dp[1:] += spring[:-1]
        dq = v.copy()
        dq[:-1] -= v[1:]
        out = np.empty_like(x)
        out[0::2], out[1::2] = dp, dq
        return out

    return rhs


@pytest.mark.parametrize("method", ["LSODA", "Radau", "RK45"])
def test_a_chain_simulated_with_the_sparse_form_follows_the_plain_code_and_the_hand_written_one(method, monkeypatch):
    n = 60
    doc = bs.parse_document(chain_document(n))
    clear_cache()
    fast = bs.simulate(doc, method=method, t_end=2.0)
    assert analyze(doc).compiled.fast_rhs is not None
    monkeypatch.setattr(compiler, "FAST_MIN_STATES", 10**9)
    clear_cache()
    plain = bs.simulate(doc, method=method, t_end=2.0)
    assert analyze(doc).compiled.fast_rhs is None
    clear_cache()
    names = [st.name for st in analyze(doc).system.states]
    y_fast = np.array([fast.series[k] for k in names])
    y_plain = np.array([plain.series[k] for k in names])
    scale = np.max(np.abs(y_plain))
    np.testing.assert_allclose(y_fast, y_plain, rtol=0, atol=1e-5 * scale)
    hand = solve_ivp(
        _numpy_chain(n, 1.0, 0.5, 100.0, 1.0),
        (0, 2.0),
        np.zeros(2 * n),
        method=method,
        t_eval=fast.t,
        rtol=1e-10,
        atol=1e-13,
    )
    np.testing.assert_allclose(y_fast, hand.y, rtol=0, atol=1e-4 * scale)
    for key in ("bm0.f", "bk5.e", "bd59.e"):  # the outputs of the run agree too
        np.testing.assert_allclose(
            fast.series[key], plain.series[key], rtol=0, atol=1e-5 * np.max(np.abs(plain.series[key]))
        )


def _chain_with(n: int, damper: dict | None = None, drive: str | None = None, datasets: dict | None = None):
    data = chain_document(n)
    for element in data["elements"]:
        if damper and element["type"] == "R":
            element["parameters"] = dict(damper)
        if drive and element["id"] == "F":
            element["parameters"] = {"effort": drive}
    if datasets:
        data["datasets"] = datasets
    return bs.parse_document(data)


def test_a_switching_law_is_scalar_code_and_the_switched_run_matches_the_plain_one(monkeypatch):
    """A tension-only damper (``max``): the law is a term; the run holds its relations exactly as
    the plain code does."""
    doc = _chain_with(20, damper={"effort_law": "max(0, b*f)"})
    a = analyze(doc)
    system = a.system
    assert a.compiled.switching is not None
    part = linear_part.extract(system)
    assert part is not None and len(part.terms) == 21  # the drive and each damper's law
    forced_maker = _forced_maker(system, monkeypatch)
    assert _compare_on_random_states(system, _parameters(doc, system), forced_maker) == 25
    assert a.compiled.fast_switched_rhs is not None  # (40 states, 20 switching dampers)
    _same_run(doc, monkeypatch)


def test_the_switched_sparse_form_reads_the_modes_as_the_switched_code_does(monkeypatch):
    """Each relation held true, held false or evaluated as written (a negative entry): the
    sparse form of the switched code gives its rates, and changes with the modes it is handed."""
    doc = _chain_with(40, damper={"effort_law": "max(0, b*f)"})
    a = analyze(doc)
    system, switching = a.system, a.compiled.switching
    assert switching is not None and len(switching.relations) == 40
    p = _parameters(doc, system)
    modes = [1.0] * len(switching.relations)
    plain, _, _ = compiler._compile_switched(a.compiled)[1](p, time.perf_counter, math.inf, modes)
    with monkeypatch.context() as m:
        m.setattr(compiler, "FAST_MIN_STATES", 0)
        m.setattr(compiler, "FAST_MAX_SCALAR_SHARE", 1.0)
        maker = compiler._compile_fast(system, (switching, compiler._switched_slot(system, switching)))
    assert maker is not None
    fast = maker(p, math.inf, getattr(plain, "inputs", None), modes)
    rng = np.random.default_rng(7)
    seen = set()
    for _ in range(30):
        modes[:] = rng.choice([1.0, 0.0, -1.0], size=len(modes)).tolist()  # (the caller flips them in place)
        x, t = rng.normal(size=len(system.states)), float(rng.uniform(0, 2))
        want, got = np.asarray(plain(t, x)), np.asarray(fast(t, x))
        np.testing.assert_allclose(got, want, rtol=1e-12, atol=1e-12 * np.max(np.abs(want)))
        seen.add(tuple(np.round(want, 9)))
    assert len(seen) == 30  # (the modes change the rates: the comparison is not of constants)


def test_a_measured_column_drive_is_scalar_code(monkeypatch):
    t = np.linspace(0, 5, 101)
    datasets = {"drive": {"time": t.tolist(), "columns": {"u": {"values": np.sin(3 * t).tolist()}}}}
    doc = _chain_with(40, drive="F0*drive.u", datasets=datasets)
    a = analyze(doc)
    assert a.system.tables and a.compiled.fast_rhs is not None
    assert _compare_on_random_states(a.system, _parameters(doc, a.system), a.compiled.fast_rhs) == 25
    _same_run(doc, monkeypatch)


def test_an_algebraic_loop_is_solved_by_the_scalar_code(monkeypatch):
    """R-R meeting with no storage between them at the drive of a chain: the loop is torn."""
    data = chain_document(40)
    data["elements"] += [{"id": "Jx", "type": "0"}, {"id": "Rx", "type": "R", "parameters": {"resistance": "b"}}]
    bond = next(b for b in data["bonds"] if b["id"] == "a0")
    bond["to"] = "Jx"
    data["bonds"] += [{"id": "ax", "from": "Jx", "to": "v0"}, {"id": "brx", "from": "Jx", "to": "Rx"}]
    data["elements"][0] = {"id": "F", "type": "Se", "parameters": {"effort": "F0*sin(2*t)"}}
    data["elements"].insert(1, {"id": "Rs", "type": "R", "parameters": {"resistance": "b"}})
    data["elements"].insert(1, {"id": "Js", "type": "1"})
    bond["from"] = "Js"
    data["bonds"] += [{"id": "fs", "from": "F", "to": "Js"}, {"id": "rs", "from": "Js", "to": "Rs"}]
    doc = bs.parse_document(data)
    a = analyze(doc)
    assert a.system.loops, "the test model should hold an algebraic loop"
    maker = _forced_maker(a.system, monkeypatch)
    assert _compare_on_random_states(a.system, _parameters(doc, a.system), maker) == 25
    _same_run(doc, monkeypatch)


def test_a_storage_element_in_derivative_causality_keeps_its_rates(monkeypatch):
    """Two masses joined rigidly at the end of the chain: the second is in derivative causality."""
    data = chain_document(40)
    data["elements"] += [{"id": "mx", "type": "I", "parameters": {"inertance": "m"}}]
    data["bonds"] += [{"id": "bmx", "from": "v39", "to": "mx"}]
    doc = bs.parse_document(data)
    a = analyze(doc)
    assert a.system.causal.storage.get("mx") == "derivative" or a.system.causal.storage.get("m39") == "derivative"
    maker = _forced_maker(a.system, monkeypatch)
    assert _compare_on_random_states(a.system, _parameters(doc, a.system), maker) == 25
    _same_run(doc, monkeypatch)


def _forced_maker(system, monkeypatch):
    with monkeypatch.context() as m:
        m.setattr(compiler, "FAST_MIN_STATES", 0)
        m.setattr(compiler, "FAST_MAX_SCALAR_SHARE", 1.0)
        maker = compiler._compile_fast(system)
    assert maker is not None
    return maker


def _same_run(doc, monkeypatch) -> None:
    """The run with the sparse form forced on and the plain run agree to the tolerance."""
    with monkeypatch.context() as m:
        m.setattr(compiler, "FAST_MIN_STATES", 0)
        m.setattr(compiler, "FAST_MAX_SCALAR_SHARE", 1.0)
        clear_cache()
        fast = bs.simulate(doc, t_end=1.0)
    with monkeypatch.context() as m:
        m.setattr(compiler, "FAST_MIN_STATES", 10**9)
        clear_cache()
        plain = bs.simulate(doc, t_end=1.0)
    clear_cache()
    for name in fast.series:
        want = plain.series[name]
        np.testing.assert_allclose(fast.series[name], want, rtol=0, atol=1e-5 * (np.max(np.abs(want)) + 1e-12))


def test_a_parameter_change_reuses_the_compiled_form_and_reads_the_new_values():
    doc = bs.parse_document(chain_document(50))
    a = analyze(doc)
    maker = a.compiled.fast_rhs
    assert maker is not None
    system = a.system
    x = np.random.default_rng(5).normal(size=100)
    for m in (1.0, 2.5, 0.01):
        p = tuple({"m": m, "b": 0.5, "k": 100.0, "F0": 1.0}[n] for n in system.parameters)
        fast, _ = a.compiled.make(p)
        plain, _ = a.compiled.make(p, fast=False)
        np.testing.assert_allclose(fast(0.2, x), plain(0.2, x), rtol=1e-13, atol=1e-12)
        assert a.compiled.fast_rhs is maker  # compiled once per topology


def test_a_coefficient_that_cannot_be_evaluated_leaves_the_plain_code_to_meet_it():
    """m = 0: 1/m is not a number; the plain code raises where it divides, as before."""
    doc = bs.parse_document(chain_document(50))
    a = analyze(doc)
    assert a.compiled.fast_rhs is not None
    p = tuple({"m": 0.0, "b": 0.5, "k": 100.0, "F0": 1.0}[n] for n in a.system.parameters)
    assert a.compiled.fast_rhs(p, math.inf, None) is None
    rhs, _ = a.compiled.make(p)
    with pytest.raises(ZeroDivisionError):
        rhs(0.0, np.ones(100))


def test_the_sparse_form_counts_its_calls_and_keeps_the_time_budget():
    doc = bs.parse_document(chain_document(50))
    a = analyze(doc)
    p = _parameters(doc, a.system)
    rhs, _ = a.compiled.make(p)
    for _ in range(3):
        rhs(0.0, np.zeros(100))
    assert compiler.rhs_calls(rhs) == 3
    late, _ = a.compiled.make(p, deadline=0.0)
    with pytest.raises(compiler.TimeBudgetExceeded):
        late(0.0, np.zeros(100))


def test_small_models_keep_the_straight_line_code():
    doc = bs.load_document(Path(MODELS) / "string_tube_unlike.json")
    assert analyze(doc).compiled.fast_rhs is None


def _straight_line_compiled(compiled) -> set[str]:
    """Which of the straight-line code's lazily made parts a compiled system holds."""
    return {"source", "_make", "_full_make"} & set(vars(compiled))


def test_a_large_run_on_the_sparse_form_never_compiles_the_straight_line_code_and_keeps_its_trajectory(monkeypatch):
    """The straight-line code is compiled on first use: a large model's analysis and its runs on
    the sparse form leave it out, and the run is the very one made with it compiled beforehand."""
    doc = bs.parse_document(chain_document(60))
    clear_cache()
    lazy = bs.simulate(doc, t_end=2.0)
    compiled = analyze(doc).compiled
    assert lazy.stats["rhs"] == "sparse" and compiled.fast_rhs is not None
    assert _straight_line_compiled(compiled) == set()
    real = compiler.compile_system

    def eager(system):  # (the straight-line code and its point compiled at once, as before)
        out = real(system)
        assert out.source and out._make and out._full_make
        return out

    monkeypatch.setattr("bondstudio.pipeline.analysis.compile_system", eager)
    clear_cache()
    before = bs.simulate(doc, t_end=2.0)
    assert _straight_line_compiled(analyze(doc).compiled) == {"source", "_make", "_full_make"}
    clear_cache()
    assert before.stats["rhs"] == "sparse" and lazy.series.keys() == before.series.keys()
    for key in lazy.series:
        assert np.array_equal(lazy.series[key], before.series[key]), key


def _chain_on_a_stop(n: int) -> bs.ModelDocument:
    data = chain_document(n)
    data["elements"].append({"id": "wall", "type": "Stop", "parameters": {"lower": -0.01, "restitution": 0.5}})
    data["bonds"].append({"id": "bw", "from": "v0", "to": "wall"})
    return bs.parse_document(data)


def test_the_point_beside_the_sparse_form_is_the_straight_line_codes_and_reads_its_stop_inputs():
    """``point`` made with the sparse ``rhs`` (compiled on its first call) gives every value the
    straight-line code's ``point`` gives, with each Stop's effort read from the sparse ``rhs``'s
    inputs as the stepping loop sets them; a run of the model hits its stop."""
    doc = _chain_on_a_stop(40)
    a = analyze(doc, use_cache=False)
    compiled = a.compiled
    p = _parameters(doc, a.system)
    fast, fast_point = compiled.make(p)
    assert compiled.inputs and compiled.fast_rhs is not None and getattr(fast, "form", None) == "sparse"
    assert _straight_line_compiled(compiled) == set()
    plain, plain_point = compiled.make(p, fast=False)
    assert getattr(plain, "form", None) is None and "_make" in vars(compiled)
    rng = np.random.default_rng(3)
    for t in (0.0, 0.4, 1.3):
        x = rng.normal(scale=0.05, size=len(a.system.states))
        fast.inputs[:] = plain.inputs[:] = rng.normal(size=len(compiled.inputs)).tolist()
        assert np.array_equal(np.asarray(fast_point(t, x)), np.asarray(plain_point(t, x)))
        np.testing.assert_allclose(np.asarray(fast(t, x)), np.asarray(plain(t, x)), rtol=1e-12, atol=1e-12)
    r = bs.simulate(doc, parameters={"F0": -5.0}, t_end=1.0)
    assert r.stats["rhs"] == "sparse" and any(e["kind"] == "impact" for e in r.stats["events"])


def test_where_the_sparse_form_cannot_be_made_the_straight_line_code_is_compiled_then():
    doc = bs.parse_document(chain_document(50))
    a = analyze(doc, use_cache=False)
    assert _straight_line_compiled(a.compiled) == set()
    p = tuple({"m": 0.0, "b": 0.5, "k": 100.0, "F0": 1.0}[n] for n in a.system.parameters)
    rhs, point = a.compiled.make(p)  # (1/m is not a number: no sparse form)
    assert getattr(rhs, "form", None) is None and "_make" in vars(a.compiled)
    assert "def point" not in a.compiled.source and "_full_make" not in vars(a.compiled)
    with pytest.raises(ZeroDivisionError):
        point(0.0, np.ones(100))
