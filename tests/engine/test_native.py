"""The native right-hand side (``bondstudio.pipeline.native``: the straight-line code compiled by
numba) against the Python code it is printed beside (the plain path): the same series, events
and counts on every library model, on switched models with events, on chains; a system it
cannot compile, a failing compile and a machine without numba fall back to the Python code, and
the result's stats say which ran. The helpers keep Python's ``math`` semantics (the errors it
raises, NaN in ``min``/``max``)."""

from __future__ import annotations

import json
import math
import sys
from pathlib import Path

import numpy as np
import pytest

import bondstudio as bs
from bondstudio.core import budget
from bondstudio.core import expressions as ex
from bondstudio.pipeline import compiler, native
from bondstudio.pipeline.analysis import analyze, clear_cache
from bondstudio.solving import lsoda
from bondstudio.solving import simulate as simulating
from tests.engine.engine_helpers import bond, cancel_at_first_switch_after, el, model, paper
from tests.engine.test_events import ball, rc_step, rubbing_mass
from tests.engine.test_fast_lsoda import MODELS, assert_same
from tests.engine.test_impacts import ball as stop_ball

REPO = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(REPO / "bench"))
from chain import chain_document  # noqa: E402

pytestmark = pytest.mark.skipif(not native.available(), reason="numba is not installed")


@pytest.fixture(scope="session")
def native_cache(tmp_path_factory) -> Path:
    """One disk cache for the session's native code (each topology is compiled once)."""
    return tmp_path_factory.mktemp("native-cache")


@pytest.fixture(autouse=True)
def compiled_at_once(monkeypatch, native_cache):
    """The native code on, compiled in the caller (not in the background) into the session's cache."""
    monkeypatch.setattr(native, "ENABLED", True)
    monkeypatch.setattr(native, "BACKGROUND", False)
    monkeypatch.setattr(native, "MIN_RUNS", 1)
    monkeypatch.setattr(native, "MAX_TOPOLOGIES", 10**6)
    monkeypatch.setenv("BONDSTUDIO_NATIVE_CACHE", str(native_cache))


def run_both(doc, monkeypatch, **options) -> tuple[bs.Result, bs.Result]:
    """The Python code's result and the native code's (with the same analysis and the same
    Jacobian: LSODA's own differences on small systems are tested below)."""
    monkeypatch.setattr(lsoda, "INTERVALS", False)
    monkeypatch.setattr(simulating, "NATIVE_DIFFERENCES_MAX_STATES", 0)
    out = []
    for on in (False, True):
        monkeypatch.setattr(native, "ENABLED", on)
        out.append(bs.simulate(doc, **options))
    return out[0], out[1]


def compilable(doc) -> bool:
    return native.get(analyze(doc).compiled) is not None


@pytest.mark.parametrize("name", MODELS)
def test_every_library_model_runs_the_same_with_the_native_code(name, monkeypatch):
    doc = paper(name)
    python, fast = run_both(doc, monkeypatch)
    assert python.stats["rhs"] in ("python", "sparse")
    expected = "native" if compilable(doc) else python.stats["rhs"]
    assert fast.stats["rhs"] == expected
    assert_same(python, fast, doc.simulation.rtol, doc.simulation.atol)


def test_the_library_models_that_can_be_compiled_are(monkeypatch):
    """Most of the library compiles (the string tubes, the finger); the ones that do not say why."""
    compiled = {name: compilable(paper(name)) for name in MODELS}
    assert compiled["string_tube_unlike"]
    assert sum(compiled.values()) >= len(MODELS) // 2, compiled
    for name, ok in compiled.items():
        if not ok:
            assert native.reason(analyze(paper(name)).compiled), name


@pytest.mark.parametrize(
    "doc",
    [
        pytest.param(ball(2.5, 501), id="bouncing ball (where)"),
        pytest.param(rc_step("V*step(sin(20*t))", 1.0, 201), id="square-wave RC (step of time)"),
        pytest.param(rubbing_mass("2*sin(t)", 0.0, 6.0, 301), id="Coulomb friction (sign: slides)"),
    ],
)
def test_switched_models_find_the_same_events(doc, monkeypatch):
    python, fast = run_both(doc, monkeypatch, rtol=1e-9, atol=1e-12)
    assert fast.stats["rhs"] == "native"
    assert python.stats["event_count"] > 0
    assert_same(python, fast, 1e-9, 1e-12)


def test_a_diode_law_switches_the_same(monkeypatch):
    """A capacitor discharging through a diode (e/R where e > 0, else 0) and a resistor to a
    drive that reverses: the diode's switches, with max and min around it, found alike."""
    doc = model(
        [
            el("E", "Se", effort="V*sin(10*t)"),
            el("J", "1"),
            el("D", "R", flow_law="where(e > 0, e/Rd, 0.0) + max(0.0, min(e, 1e-3))"),
            el("C", "C", compliance="C0", initial=0.0),
        ],
        [bond("b1", "E", "J"), bond("b2", "J", "D"), bond("b3", "J", "C")],
        parameters={"V": 2.0, "Rd": 0.5, "C0": 0.2},
        simulation={"t_end": 2.0, "points": 201},
    )
    python, fast = run_both(doc, monkeypatch, rtol=1e-9, atol=1e-12)
    assert fast.stats["rhs"] == "native"
    assert python.stats["event_count"] >= 4
    assert_same(python, fast, 1e-9, 1e-12)


def test_end_stops_keep_the_python_code(monkeypatch):
    python, fast = run_both(stop_ball(), monkeypatch)
    assert fast.stats["rhs"] == "python"
    assert native.reason(analyze(stop_ball()).compiled) == "end stops"
    assert_same(python, fast, 1e-8, 1e-12)


def test_the_hundred_cell_chain_takes_the_sparse_form_and_a_small_chain_the_native_code(monkeypatch):
    big = bs.parse_document(chain_document(100))
    python, fast = run_both(big, monkeypatch, t_end=2.0)
    assert python.stats["rhs"] == fast.stats["rhs"] == "sparse"
    small = bs.parse_document(chain_document(12))
    python, fast = run_both(small, monkeypatch, t_end=2.0)
    assert (python.stats["rhs"], fast.stats["rhs"]) == ("python", "native")
    assert_same(python, fast, small.simulation.rtol, small.simulation.atol)


def test_the_hundred_cell_chain_compiled_as_straight_line_code(monkeypatch):
    """The 100-cell chain's straight-line code (the sparse form held off) compiled: the same run."""
    monkeypatch.setattr(compiler, "FAST_MIN_STATES", 10**9)
    clear_cache()  # (the cached analysis has its sparse form made)
    doc = bs.parse_document(chain_document(100))
    try:
        python, fast = run_both(doc, monkeypatch, t_end=1.0, method="LSODA")
    finally:
        clear_cache()
    assert (python.stats["rhs"], fast.stats["rhs"]) == ("python", "native")
    assert_same(python, fast, doc.simulation.rtol, doc.simulation.atol)


@pytest.mark.parametrize("method", ["Radau", "BDF", "RK45"])
def test_other_integrators_call_the_native_code_through_its_checks(method, monkeypatch):
    doc = paper("string_tube_unlike")
    python, fast = run_both(doc, monkeypatch, method=method, t_end=0.5)
    assert fast.stats["rhs"] == "native"
    assert_same(python, fast, doc.simulation.rtol, doc.simulation.atol)


def test_a_failing_compile_falls_back_to_the_python_code(monkeypatch, capsys):
    doc = rc_step("V*step(sin(7*t))", 1.0, 101, R0=0.7)
    monkeypatch.setattr(native, "build", lambda compiled: (_ for _ in ()).throw(RuntimeError("no compiler")))
    result = bs.simulate(doc)
    assert result.stats["rhs"] == "python"
    assert "no compiler" in (native.reason(analyze(doc).compiled) or "")
    assert "native right-hand side not compiled" in capsys.readouterr().err
    monkeypatch.setattr(native, "ENABLED", False)
    np.testing.assert_array_equal(bs.simulate(doc)["C.q"], result["C.q"])


def test_without_numba_the_python_code_runs(monkeypatch):
    monkeypatch.setattr(native, "_NUMBA", [None])
    doc = rc_step("V*step(sin(9*t))", 1.0, 101, R0=0.9)
    assert bs.simulate(doc).stats["rhs"] == "python"
    assert native.reason(analyze(doc).compiled) == "numba is not installed"


def test_turned_off_nothing_is_compiled(monkeypatch):
    monkeypatch.setattr(native, "ENABLED", False)
    doc = rc_step("V*step(sin(11*t))", 1.0, 101, R0=1.1)
    assert bs.simulate(doc).stats["rhs"] == "python"
    assert getattr(analyze(doc).compiled, "_native", None) is None


def test_a_background_compile_runs_the_python_code_meanwhile(monkeypatch):
    monkeypatch.setattr(native, "BACKGROUND", True)
    doc = rc_step("V*step(sin(13*t))", 1.0, 101, R0=1.3)
    first = bs.simulate(doc)
    assert first.stats["rhs"] == "python"  # (the compile started; this run did not wait for it)
    assert native.wait(analyze(doc).compiled, timeout=120) is not None
    second = bs.simulate(doc)
    assert second.stats["rhs"] == "native"
    assert_same(first, second, doc.simulation.rtol, doc.simulation.atol)


def test_a_topology_is_compiled_on_its_third_run_and_only_so_many(monkeypatch):
    monkeypatch.setattr(native, "MIN_RUNS", 3)
    doc = rc_step("V*step(sin(17*t))", 1.0, 101, R0=1.7)
    assert [bs.simulate(doc).stats["rhs"] for _ in range(4)] == ["python", "python", "native", "native"]
    other = analyze(rc_step("V*step(sin(23*t))", 1.0, 101, R0=2.3)).compiled
    assert native.wait(other) is not None  # (asked for by name: compiled at once, whatever MIN_RUNS)
    monkeypatch.setattr(native, "MIN_RUNS", 1)
    monkeypatch.setattr(native, "MAX_TOPOLOGIES", len(native._MADE))  # noqa: SLF001 (as if all were used)
    doc = rc_step("V*step(sin(19*t))", 1.0, 101, R0=1.9)
    assert bs.simulate(doc).stats["rhs"] == "python"
    assert "topologies compiled in this process" in (native.reason(analyze(doc).compiled) or "")


def test_the_disk_cache_gives_the_same_code_without_compiling(monkeypatch):
    doc = paper("string_tube_unlike")
    compiled = analyze(doc).compiled
    first = native.build(compiled)
    again = native.build(compiled)
    assert again.cached and again.source == first.source
    x, p = np.linspace(0.1, 0.6, 6), np.linspace(1.0, 2.0, len(compiled.system.parameters))
    m, calls = np.array([1.0, 0.0, 1.0, 0.0]), np.zeros(1, dtype=np.int64)
    assert first.rates(0.3, x, p, m, calls) == again.rates(0.3, x, p, m, calls)
    assert calls[0] == 2


def test_the_native_rates_and_surfaces_are_the_python_codes(monkeypatch):
    """400 random states and modes: the same rates, surfaces and flip test as the Python code."""
    doc = paper("string_tube_unlike")
    compiled = analyze(doc).compiled
    rng = np.random.default_rng(7)
    p = tuple(rng.uniform(0.5, 2.0, len(compiled.system.parameters)))
    k = len(compiled.switching.relations)
    modes = native.Modes([0.0] * k)
    plain_modes = [0.0] * k
    rhs, _, surfaces = compiled.make_switched(p, math.inf, modes, compiled=True)
    plain, _, plain_surfaces = compiled.make_switched(p, math.inf, plain_modes)
    assert rhs.form == "native"
    flipped, extra = surfaces.flipped
    relations = compiled.switching.relations
    for _ in range(400):
        values = rng.choice([1.0, 0.0, -1.0], size=k).tolist()
        modes[:] = values
        plain_modes[:] = values
        np.testing.assert_array_equal(modes.array, values)
        x, t = rng.normal(size=6), float(rng.uniform(0, 2))
        assert rhs(t, x) == tuple(plain(t, x))
        g = plain_surfaces(t, x)
        assert surfaces(t, x) == tuple(g)
        expected = any(m >= 0.0 and r.truth(v) != (m > 0.5) for r, m, v in zip(relations, values, g))
        assert flipped(t, x, *extra) == expected
    assert compiler.rhs_calls(rhs) == 400


def test_the_native_rhs_checks_the_array_it_is_given():
    doc = paper("string_tube_unlike")
    compiled = analyze(doc).compiled
    p = tuple(1.0 + 0.1 * i for i in range(len(compiled.system.parameters)))
    modes = native.Modes([1.0] * len(compiled.switching.relations))
    rhs, _, _ = compiled.make_switched(p, math.inf, modes, compiled=True)
    assert rhs.form == "native"
    table = np.arange(12.0).reshape(6, 2) / 10
    column = table[:, 1]  # (not contiguous: numba's wrapper would read it as 0.0, 0.1, ...)
    assert rhs(0.2, column) == rhs(0.2, column.copy())
    assert rhs(0.2, [0.1, 0.3, 0.5, 0.7, 0.9, 1.1]) == rhs(0.2, np.array([0.1, 0.3, 0.5, 0.7, 0.9, 1.1]))
    with pytest.raises(ValueError, match="6 values"):
        rhs(0.2, np.zeros(5))


def run_noted_and_not(doc, monkeypatch, **options) -> tuple[bs.Result, bs.Result]:
    """The native code's runs with the loop's Python ``quiet`` and with the native step test
    and output notes (``DirectLSODA.steps_noting``), and a check that each took its path."""
    assert compilable(doc)
    monkeypatch.setattr(lsoda, "INTERVALS", False)
    noted = [0]
    steps_noting = lsoda.DirectLSODA.steps_noting

    def counted(self, *args):
        noted[0] += 1
        return steps_noting(self, *args)

    monkeypatch.setattr(lsoda.DirectLSODA, "steps_noting", counted)
    out = []
    for on in (False, True):
        monkeypatch.setattr(lsoda, "NATIVE_NOTING", on)
        before = noted[0]
        out.append(bs.simulate(doc, method="LSODA", **options))
        assert (noted[0] > before) == on
        assert out[-1].stats["rhs"] == "native"
    return out[0], out[1]


def assert_identical(a: bs.Result, b: bs.Result) -> None:
    """Every series equal to the last digit, the same events and counts."""
    np.testing.assert_array_equal(b.t, a.t)
    assert b.series.keys() == a.series.keys()
    for key, series in a.series.items():
        np.testing.assert_array_equal(b.series[key], series, err_msg=key)
    assert b.stats["events"] == a.stats["events"]
    for key in ("nfev", "nfev_scipy", "njev", "nlu", "event_count", "partial", "stopped_at"):
        assert b.stats[key] == a.stats[key], key


@pytest.mark.parametrize("points", [2, 41, 401, 3001])
def test_the_native_step_test_and_output_notes_give_the_python_loops_digits(points, monkeypatch):
    """The string tube (held relations, five switches) with each step tested and its output times
    noted by the native code (its store of histories grown from 64 rows as 3,001 output times pass)
    against the loop's Python ``quiet``: the very same steps and outputs, to the last digit."""
    python, noted = run_noted_and_not(paper("string_tube_unlike"), monkeypatch, points=points)
    assert noted.stats["event_count"] >= 5
    assert_identical(python, noted)


def test_the_native_output_notes_of_a_system_without_relations(monkeypatch):
    """A chain of cells (no held relation: the native test only notes the output times)."""
    python, noted = run_noted_and_not(bs.parse_document(chain_document(6)), monkeypatch, t_end=2.0)
    assert noted.stats["event_count"] == 0
    assert_identical(python, noted)


def test_a_run_stopped_mid_way_gives_the_same_partial_result_with_the_native_notes(monkeypatch):
    """The work stopped at the string tube's first switch after t = 0.5 (where it stops does
    not depend on the machine): the same partial result, the output times noted up to there."""
    cancel = cancel_at_first_switch_after(monkeypatch, 0.5)
    doc = paper("string_tube_unlike")
    results = []
    for on in (False, True):
        cancel.clear()
        monkeypatch.setattr(lsoda, "NATIVE_NOTING", on)
        with budget.working_within(budget.Deadline(cancel=cancel)):
            results.append(bs.simulate(doc))
    python, noted = results
    assert python.stats["rhs"] == noted.stats["rhs"] == "native"
    assert python.stats["partial"] is True and 0.5 < python.stats["stopped_at"] < 1.5
    assert 1 < len(python.t) < 401
    assert_identical(python, noted)


def test_a_time_budget_stops_the_native_code():
    doc = paper("string_tube_unlike")
    assert compilable(doc)
    with pytest.raises(bs.SimulationTimeout) as info:
        bs.simulate(doc, time_budget=1e-9)
    assert info.value.diagnostics[0].code == "time-budget"


def test_the_modes_mirror_every_assignment():
    modes = native.Modes([0.0, 1.0, -1.0])
    modes[1] = 0.0
    modes[:] = [1.0, 1.0, 0.0]
    modes[0] = -2.0
    assert modes == [-2.0, 1.0, 0.0]
    np.testing.assert_array_equal(modes.array, [-2.0, 1.0, 0.0])


@pytest.fixture(scope="module")
def helpers() -> dict:
    """The helpers the native code calls, compiled alone."""
    namespace: dict = {}
    exec(native._HELPERS.replace("_CACHE", "False"), namespace)  # noqa: S102, SLF001 (the module's own text)
    return namespace


SAMPLES = [0.0, -0.0, 0.5, -0.5, 1.0, -1.0, 2.0, -3.0, 800.0, -800.0, math.inf, -math.inf, math.nan, 1e-310]


@pytest.mark.parametrize("name", sorted(set(ex.FUNCTIONS) - {"min", "max", "where"}))
def test_each_helper_is_pythons_function(name, helpers):
    """Every whitelisted function at every pair of samples: the same value (NaN alike), or the
    same exception type."""
    f = ex.FUNCTIONS[name]
    mine = helpers[f"_fn_{name}"]
    arity = f.arity[0]
    for args in _arguments(arity):
        try:
            want: object = f.scalar(*args)
        except (ArithmeticError, ValueError) as exc:
            with pytest.raises(type(exc)):
                mine(*args)
            continue
        got = mine(*args)
        assert got == want or (math.isnan(got) and math.isnan(want)), (name, args, got, want)


def test_pow_min_and_max_are_pythons(helpers):
    for a, b in _arguments(2):
        try:
            want: object = math.pow(a, b)
        except (ArithmeticError, ValueError) as exc:
            with pytest.raises(type(exc)):
                helpers["_fn_pow"](a, b)
        else:
            got = helpers["_fn_pow"](a, b)
            assert got == want or (math.isnan(got) and math.isnan(want)), (a, b)
        for name, reference in (("min", min), ("max", max)):
            got, want = helpers[f"_fn_{name}"](a, b), reference(a, b)
            assert got == want or (math.isnan(got) and math.isnan(want)), (name, a, b)
    assert helpers["_fn_max"](1.0, 5.0, 3.0) == 5.0 and helpers["_fn_min"](4.0, 2.0, 3.0) == 2.0


def _arguments(arity: int) -> list[tuple[float, ...]]:
    if arity == 1:
        return [(a,) for a in SAMPLES]
    if arity == 2:
        return [(a, b) for a in SAMPLES for b in SAMPLES]
    return [(a, b, c) for a in SAMPLES[:8] for b in SAMPLES[:6] for c in SAMPLES[:6]]


def test_a_division_by_zero_fails_the_run_as_in_python(monkeypatch):
    doc = model(
        [
            el("E", "Se", effort="V/(1 - step(t - 0.5))"),
            el("J", "1"),
            el("R", "R", resistance="R0"),
            el("C", "C", compliance="C0", initial=0.0),
        ],
        [bond("b1", "E", "J"), bond("b2", "J", "R"), bond("b3", "J", "C")],
        parameters={"V": 1.0, "R0": 0.5, "C0": 0.2},
        simulation={"t_end": 1.0, "points": 101},
    )
    codes = []
    for on in (False, True):
        monkeypatch.setattr(native, "ENABLED", on)
        with pytest.raises(bs.SimulationError) as info:
            bs.simulate(doc)
        codes.append([d.code for d in info.value.diagnostics])
    assert codes[0] == codes[1]
    assert compilable(doc)


def api_client(tmp_path):
    """A test client of the app on the library models, its data in ``tmp_path``."""
    from fastapi.testclient import TestClient

    from bondstudio.api import create_app
    from bondstudio.settings import Settings

    settings = Settings(
        data_dir=tmp_path / "data",
        models_dir=REPO / "models",
        frontend_dir=tmp_path / "no-frontend",
        allowed_hosts=("testserver",),
    )
    return TestClient(create_app(settings))


def test_the_api_runs_the_native_code_on_a_slider_path(tmp_path, monkeypatch):
    """POST /api/simulate (the heavy-work pool, the cancellable system around the compiled one)
    of the string tube with Ks1 changed: the native code runs, with the engine's Python answer."""
    document = (REPO / "models" / "string_tube_unlike.json").read_text()
    with api_client(tmp_path) as client:
        for ks in (9e4, 1.1e5):
            r = client.post(
                "/api/simulate", json={"model": json.loads(document), "parameters": {"Ks1": ks}, "series": ["thetaP"]}
            )
            assert r.status_code == 200, r.text
            body = r.json()
            assert body["stats"]["rhs"] == "native"
            monkeypatch.setattr(native, "ENABLED", False)
            plain = bs.simulate(paper("string_tube_unlike"), parameters={"Ks1": ks})
            monkeypatch.setattr(native, "ENABLED", True)
            # (to the tolerances: the native run differences its own Jacobian, the plain one is analytic)
            np.testing.assert_allclose(body["series"]["thetaP"], plain["thetaP"], rtol=0, atol=1e-7)


def test_the_api_compiles_the_analytic_jacobian_once_not_once_per_request(tmp_path, monkeypatch):
    """Each request runs on a cancellable system around the cached compiled one: the analytic
    Jacobians compiled for the system are found there, not compiled again for every slider pull
    (they were: 2.7 ms of a 6.7 ms run)."""
    from bondstudio.pipeline import jacobian

    compiles = []
    compile_jacobian = jacobian._compile  # noqa: SLF001
    monkeypatch.setattr(jacobian, "_compile", lambda *a: compiles.append(a[1]) or compile_jacobian(*a))
    document = json.loads((REPO / "models" / "string_tube_unlike.json").read_text())
    document["name"] = "the Jacobian compiled once"  # (not the topology of another test's cached analysis)
    document["elements"][0]["label"] = "a label of this test's own"
    with api_client(tmp_path) as client:
        for ks in (9e4, 1.0e5, 1.1e5, 1.2e5):
            r = client.post("/api/simulate", json={"model": document, "parameters": {"Ks1": ks}, "series": ["thetaP"]})
            assert r.status_code == 200, r.text
            assert r.json()["stats"]["jacobian"] == "analytic"
    assert compiles == [True]  # (the switched laws' Jacobian, once)


@pytest.mark.parametrize(
    "doc",
    [
        pytest.param(paper("string_tube_unlike"), id="string tube"),
        pytest.param(ball(2.5, 501), id="bouncing ball"),
        pytest.param(rubbing_mass("2*sin(t)", 0.0, 6.0, 301), id="Coulomb friction"),
    ],
)
def test_lsoda_differences_its_own_jacobian_on_a_small_native_system(doc, monkeypatch):
    """A small system with the native RHS: LSODA's own finite differences instead of the analytic
    Jacobian; the same trajectories (to the tolerances) and events as the Python code's run with
    the analytic Jacobian, and the stats say so (off by default: see NATIVE_DIFFERENCES_MAX_STATES)."""
    monkeypatch.setattr(simulating, "NATIVE_DIFFERENCES_MAX_STATES", 16)
    monkeypatch.setattr(lsoda, "INTERVALS", False)
    monkeypatch.setattr(native, "ENABLED", False)
    python = bs.simulate(doc, rtol=1e-9, atol=1e-12)
    monkeypatch.setattr(native, "ENABLED", True)
    fast = bs.simulate(doc, rtol=1e-9, atol=1e-12)
    assert (python.stats["jacobian"], fast.stats["jacobian"]) == ("analytic", "finite-differences")
    assert fast.stats["rhs"] == "native"
    assert [(e["relation"], e["now"]) for e in fast.stats["events"]] == [
        (e["relation"], e["now"]) for e in python.stats["events"]
    ]
    for a, b in zip(python.stats["events"], fast.stats["events"]):
        assert b["t"] == pytest.approx(a["t"], abs=1e-7)
    for key in [st.name for st in analyze(doc).system.states]:
        scale = float(np.max(np.abs(python[key])))
        # (other steps: the global error, some hundred times the tolerances at most)
        np.testing.assert_allclose(fast[key], python[key], rtol=0, atol=100 * (1e-12 + 1e-9 * scale), err_msg=key)
