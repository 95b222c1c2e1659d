"""Engine benchmark: prints, measured side by side in one run (this machine is shared and noisy,
so compare the ratios, not the absolute figures).

1. The string-tube model (models/string_tube_unlike.json, 2 s, LSODA): the generic engine's
   integration against a hand-written scipy right-hand side of the paper's eqs. 4-19, same solver,
   tolerances and output times (target: ratio at most 1.2), and the full ``simulate`` call.
2. Analysis (graph + causality + equations + compile) of a chain of N mass-spring-damper cells
   (targets: 80 states under 50 ms; 10,000 bonds under 0.5 s), and the cache's bytes after ten.
3. Re-simulation after a parameter change (cached analysis, no re-derivation), and the slider
   path with LSODA called directly (``bondstudio.solving.lsoda``: the native right-hand side of
   ``pipeline/native.py`` stepped from C by ``bondstudio.solving.clsoda``, then through scipy's
   binding with its step test and output notes, and with the loop's Python step test, the
   Python code one step per call and in whole output intervals) and with scipy's LSODA class,
   each against the hand-written ``solve_ivp`` RHS (target: the native row at most 0.6x; the
   script exits 1 when it is missed), after the native code's compile cost.
4. The two-link finger of Figs. 6-7 (vector bond graphs, stiff compliant joints), 2 s: analysis,
   and per integrator the time and right-hand-side calls with finite-difference Jacobians
   (before) and the analytic one (after, ``pipeline/jacobian.py``), with and without a step limit.
5. Radau and BDF on chains of 50 and 200 cells, with the Jacobian dense or with its sparsity
   pattern (what ``simulate`` passes on for large, sparse systems), each by finite differences
   (the analytic Jacobian off), then finite differences against the analytic Jacobian.
6. The default maximum step (the output interval) against none, on every library model with
   its own settings and method, and on the finger with each stiff method: time and RHS calls.

``python bench/engine_bench.py 6`` runs only section 6 (any list of section numbers).

Run: .venv/bin/python bench/engine_bench.py
"""

from __future__ import annotations

import math
import os
import statistics
import sys
import time
from pathlib import Path

import numpy as np
from scipy.integrate import solve_ivp

sys.path.insert(0, str(Path(__file__).resolve().parent))
from chain import chain_document  # noqa: E402

import bondstudio as bs  # noqa: E402
from bondstudio.pipeline.analysis import analyze, clear_cache  # noqa: E402

ROOT = Path(__file__).resolve().parent.parent

# the native right-hand side (pipeline/native.py) off but where a section turns it on: a compile
# in the background would share the cores with what is measured
from bondstudio.pipeline import native  # noqa: E402

native.ENABLED = False


def hand_written_rhs(p):
    """The paper's eqs. 4-19 (unlike configuration, tension-only strings), written by hand."""
    JA, JP, RA, RP, Ks1, Ks2, Rs1, Rs2, r1A, r2A, r1P, r2P, tau0 = p
    sin, pi = math.sin, math.pi

    def rhs(t, x):
        p1, p2, q4, q6, q8, q9 = x.tolist()
        wA = p1 / JA
        wP = p2 / JP
        ds1 = r1A * wA + r1P * wP
        ds2 = -r2A * wA - r2P * wP
        F1 = max(0.0, Ks1 * q4 + Rs1 * ds1)
        F2 = max(0.0, Ks2 * q6 + Rs2 * ds2)
        return [
            tau0 * sin(pi * t) - RA * wA - r1A * F1 + r2A * F2,
            -RP * wP - r1P * F1 + r2P * F2,
            ds1,
            ds2,
            wA,
            wP,
        ]

    return rhs


def timings(fn, repeat: int) -> list[float]:
    out = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        out.append(time.perf_counter() - t0)
    return out


def best_of(fn, repeat: int) -> float:
    return min(timings(fn, repeat))


def median_of(fn, repeat: int) -> float:
    return statistics.median(timings(fn, repeat))


def string_tube(repeat: int = 30) -> None:
    doc = bs.load_document(ROOT / "models" / "string_tube_unlike.json")
    analysis = analyze(doc)
    sim = doc.simulation
    values = {k: float(v.value) for k, v in doc.parameters.items()}
    names = ["JA", "JP", "RjointA", "RjointP", "Ks1", "Ks2", "Rs1", "Rs2", "r1A", "r2A", "r1P", "r2P", "tau0"]
    hand = hand_written_rhs([values[n] for n in names])
    # engine state order: JA.p, JP.p, Ks1.q, Ks2.q, thetaA, thetaP
    assert [s.name for s in analysis.system.states] == ["JA.p", "JP.p", "Ks1.q", "Ks2.q", "thetaA", "thetaP"]
    x0 = np.array([0, 0, 0, 0, values["thetaA0"], values["thetaP0"]], dtype=float)
    p = tuple(values[n] for n in analysis.system.parameters)
    engine_rhs, _ = analysis.compiled.make(p)
    t_eval = np.linspace(0, sim.t_end, sim.points)
    opts = dict(method=sim.method, t_eval=t_eval, rtol=sim.rtol, atol=sim.atol)

    def run(f):
        return solve_ivp(f, (0, sim.t_end), x0, **opts)

    a, b = run(hand), run(engine_rhs)
    assert np.allclose(a.y, b.y, rtol=1e-9, atol=1e-12), "engine and hand-written RHS disagree"
    # interleave the two so that machine noise hits both alike
    hand_t, engine_t = [], []
    for _ in range(repeat):
        hand_t.append(best_of(lambda: run(hand), 1))
        engine_t.append(best_of(lambda: run(engine_rhs), 1))
    h, e = statistics.median(hand_t), statistics.median(engine_t)
    full = median_of(lambda: bs.simulate(doc), repeat)
    x = np.zeros(6)
    rhs_h = median_of(lambda: [hand(0.3, x) for _ in range(1000)], 9) / 1000
    rhs_e = median_of(lambda: [engine_rhs(0.3, x) for _ in range(1000)], 9) / 1000
    print("1. string-tube model, 2 s, LSODA (median of", repeat, "runs each, interleaved)")
    print(f"   hand-written scipy RHS   {h * 1e3:7.2f} ms   ({a.nfev} RHS calls, {rhs_h * 1e6:.2f} us/call)")
    print(f"   generic engine RHS       {e * 1e3:7.2f} ms   ({b.nfev} RHS calls, {rhs_e * 1e6:.2f} us/call)")
    print(f"   ratio engine / hand      {e / h:7.2f}      (target <= 1.2)")
    print(f"   full simulate() call     {full * 1e3:7.2f} ms   (integration + every bond's e, f, P, energies, outputs)")


def chains() -> None:
    import os

    print("2. analysis (graph + causality + equations + compile) of a chain of N mass-spring-damper cells")
    print(f"   (load average {os.getloadavg()[0]:.1f}; the cyclic collector on, as in the service: analyze pauses it)")
    for n in (10, 40, 100, 1000, 2000):
        doc = bs.parse_document(chain_document(n))
        reps = 5 if n <= 100 else 3
        analyze(doc, use_cache=False)  # (warm: the expression parser's cache, imports)
        t = best_of(lambda: analyze(doc, use_cache=False), reps)
        a = analyze(doc, use_cache=False)
        note = ""
        if len(a.system.states) == 80:
            note = "  (target: 80 states < 50 ms)"
        if n == 100:
            note = "  (was 33 ms, 2026-12-13: keep it so or better)"
        if len(doc.bonds) == 10000:
            note = "  (target: 10,000 bonds < 0.5 s; was 1.08 s)"
        print(f"   N = {n:5d}: {len(doc.bonds):6d} bonds, {len(a.system.states):5d} states  {t * 1e3:8.1f} ms{note}")
    # the memory a cached analysis holds, by the cache's estimate (bench/cache_memory_bench.py
    # measures it with tracemalloc and bounds the cache over many models)
    from bondstudio.pipeline.analysis import cache_bytes

    clear_cache()
    for n in range(200, 210):
        analyze(bs.parse_document(chain_document(n)))
    print(
        f"   cache: 10 chains of 200-209 cells held {cache_bytes() / 1e6:.1f} MB (estimated; bound BONDSTUDIO_ANALYSIS_CACHE_MB)"
    )
    clear_cache()


def resimulate(repeat: int = 30) -> bool:
    doc = bs.load_document(ROOT / "models" / "string_tube_unlike.json")
    bs.simulate(doc)
    first = median_of(lambda: (clear_cache(), bs.simulate(doc)), 10)
    values = iter(np.linspace(5e4, 2e5, repeat * 10))
    again = median_of(lambda: bs.simulate(doc, parameters={"Ks1": float(next(values))}), repeat)
    print("3. re-simulation of the string-tube model after a parameter change (Ks1)")
    print(f"   cold: derive + compile + simulate  {first * 1e3:7.2f} ms")
    print(f"   warm: parameter change, simulate   {again * 1e3:7.2f} ms   (analysis reused from the cache)")
    return slider_path(doc, repeat * 2)


#: The slider path's target: simulate() after a parameter change against the hand-written RHS.
SLIDER_TARGET = 0.6


def slider_path(doc, repeat: int) -> bool:
    """The slider path (a parameter change re-simulated, the analysis cached) with LSODA stepped
    directly (the native right-hand side, ``pipeline/native.py``, and the Python code, one step
    per call; the Python code in whole intervals) and with scipy's LSODA class in the same stepping
    loop, against the hand-written ``solve_ivp`` RHS (same method, tolerances and output times),
    interleaved; CPU time, since the machine is shared (each figure the median of ``repeat``
    runs). First the native code's compile, once per topology: cold into an empty disk cache,
    then loaded from it. True when the native row meets the target."""
    import tempfile

    from bondstudio.solving import lsoda
    from bondstudio.solving import simulate as simulating

    sim = doc.simulation
    values = {k: float(v.value) for k, v in doc.parameters.items()}
    names = ["JA", "JP", "RjointA", "RjointP", "Ks1", "Ks2", "Rs1", "Rs2", "r1A", "r2A", "r1P", "r2P", "tau0"]
    hand = hand_written_rhs([values[n] for n in names])
    x0 = np.array([0, 0, 0, 0, values["thetaA0"], values["thetaP0"]], dtype=float)
    t_eval = np.linspace(0, sim.t_end, sim.points)
    compiled = analyze(doc).compiled
    saved_env = os.environ.get("BONDSTUDIO_NATIVE_CACHE")
    with tempfile.TemporaryDirectory() as folder:
        os.environ["BONDSTUDIO_NATIVE_CACHE"] = folder
        try:
            cold = native.build(compiled)
            warm = native.build(compiled)
        finally:
            if saved_env is None:
                os.environ.pop("BONDSTUDIO_NATIVE_CACHE", None)
            else:
                os.environ["BONDSTUDIO_NATIVE_CACHE"] = saved_env
    compiled._native = warm  # noqa: SLF001 (the code just built: no background compile while measuring)
    from bondstudio.solving import clsoda

    if not clsoda.AVAILABLE:  # (the first row then steps through the binding, as the second)
        print(f"   LSODA from C is not here: {clsoda.REASON}")
    print(
        f"   native RHS, once per topology: compiled {cold.seconds * 1e3:.0f} ms (numba's import included), "
        f"loaded from the disk cache {warm.seconds * 1e3:.0f} ms"
    )
    ks = iter(np.linspace(5e4, 2e5, repeat * 6))
    modes = ("native", "native-binding", "native-quiet", "steps", "intervals", "plain")
    times: dict[str, list[float]] = {"hand": [], **{m: [] for m in modes}}
    integration: dict[str, list[float]] = {m: [] for m in modes}
    saved = (lsoda.DIRECT, lsoda.INTERVALS, lsoda.NATIVE_NOTING, lsoda.COMPILED, native.ENABLED)
    integrate, spent = simulating.integrate, [0.0]

    def timed(*args, **kwargs):  # (the stepping loop's own CPU time)
        t0 = time.process_time()
        try:
            return integrate(*args, **kwargs)
        finally:
            spent[0] += time.process_time() - t0

    simulating.integrate = timed
    try:
        for _ in range(repeat):
            t0 = time.process_time()
            solve_ivp(hand, (0, sim.t_end), x0, method=sim.method, t_eval=t_eval, rtol=sim.rtol, atol=sim.atol)
            times["hand"].append(time.process_time() - t0)
            for mode in modes:
                lsoda.DIRECT, lsoda.INTERVALS = mode != "plain", mode == "intervals"
                # (native-binding: through scipy's binding; native-quiet: the loop's Python quiet)
                lsoda.NATIVE_NOTING, lsoda.COMPILED = mode in ("native", "native-binding"), mode == "native"
                native.ENABLED, spent[0] = mode.startswith("native"), 0.0
                t0 = time.process_time()
                r = bs.simulate(doc, parameters={"Ks1": float(next(ks))})
                times[mode].append(time.process_time() - t0)
                integration[mode].append(spent[0])
                assert r.stats["rhs"] == ("native" if mode.startswith("native") else "python"), r.stats["rhs"]
    finally:
        (lsoda.DIRECT, lsoda.INTERVALS, lsoda.NATIVE_NOTING, lsoda.COMPILED, native.ENABLED) = saved
        simulating.integrate = integrate
    h = statistics.median(times["hand"])
    load = ", ".join(f"{x:.1f}" for x in os.getloadavg())
    print(f"   slider path, CPU time, median of {repeat} interleaved (load average {load}):")
    print(f"   hand-written RHS, solve_ivp        {h * 1e3:7.2f} ms")
    for mode, label in (
        ("native", "LSODA from C, native"),
        ("native-binding", "scipy's binding, native"),
        ("native-quiet", "native, Python step test"),
        ("steps", "LSODA, Python RHS"),
        ("intervals", "LSODA, Python, intervals"),
        ("plain", "scipy's LSODA class"),
    ):
        full, part = statistics.median(times[mode]), statistics.median(integration[mode])
        target = f"   (target <= {SLIDER_TARGET})" if mode == "native" else ""
        print(
            f"   {label:24s} simulate() {full * 1e3:6.2f} ms = {full / h:4.2f}x, "
            f"its stepping loop {part * 1e3:6.2f} ms = {part / h:4.2f}x{target}"
        )
    ratio = statistics.median(times["native"]) / h
    met = ratio <= SLIDER_TARGET
    print(f"   target: simulate() with the native RHS <= {SLIDER_TARGET}x: {ratio:.2f}x, {'met' if met else 'MISSED'}")
    return met


def finger(repeat: int = 3) -> None:
    doc = bs.load_document(ROOT / "models" / "two_link_finger.json")
    cold = best_of(lambda: (clear_cache(), analyze(doc)), 3)
    a = analyze(doc)
    print("4. two-link finger (Figs. 6-7), 2 s, joint stiffness 2e4 N/m (about 1400 rad/s)")
    print(
        f"   analysis (modules + vector bonds expanded to {len(a.graph.bonds)} scalar bonds, "
        f"{len(a.system.states)} states)  {cold * 1e3:7.1f} ms"
    )
    print(
        "   each method with finite-difference Jacobians (before) and the analytic one (after), "
        "interleaved; RHS calls all counted, of them the Jacobians'"
    )
    for max_step in (None, math.inf):
        print(f"   max_step {'default (the output interval)' if max_step is None else 'none'}:")
        for method in ("Radau", "LSODA", "BDF"):
            best, stats = with_and_without_jacobian(doc, method, repeat, max_step=max_step)
            line = [f"   {method:6s}"]
            for kind in ("before", "after"):
                s = stats[kind]
                line.append(
                    f"{kind} {best[kind] * 1e3:7.1f} ms {s['nfev']:6d} calls ({s['nfev_jacobian']:5d} Jacobian, "
                    f"{s['njev']:4d} Jacobians)"
                )
            print("  ".join(line) + f"   ratio {best['before'] / best['after']:5.2f}")
    finger_radau(doc)


def finger_radau(doc, repeat: int = 5) -> None:
    """Radau on the finger (analytic Jacobian, 2 s, default max_step): scipy's class as it is (the
    issue's 162 ms), with its LU factors and solves straight into LAPACK, and with the lean step
    (``solving/radau.py``), each on the Python right-hand side and on the native one; CPU time,
    best of ``repeat`` interleaved. Target (issue #17): the lean step at least 2x scipy's class."""
    from bondstudio.solving import radau

    a = analyze(doc)
    saved = (radau.DIRECT, radau.LEAN, native.ENABLED, native.BACKGROUND)
    native.ENABLED, native.BACKGROUND = True, False
    code = native.wait(a.compiled)  # (compiled or loaded now: nothing compiles while measuring)
    kinds = {"scipy": (False, False), "direct": (True, False), "lean": (True, True)}
    best: dict[tuple[str, str], float] = {}
    stats: dict[tuple[str, str], dict] = {}
    try:
        for _ in range(repeat):
            for rhs in ("python", "native") if code is not None else ("python",):
                native.ENABLED = rhs == "native"
                for kind, (radau.DIRECT, radau.LEAN) in kinds.items():
                    t0 = time.process_time()
                    r = bs.simulate(doc, method="Radau", analysis=a)
                    best[rhs, kind] = min(best.get((rhs, kind), math.inf), time.process_time() - t0)
                    stats[rhs, kind] = r.stats
                    assert r.stats["rhs"] == rhs, r.stats["rhs"]
    finally:
        radau.DIRECT, radau.LEAN, native.ENABLED, native.BACKGROUND = saved
    print(f"   Radau, CPU, best of {repeat} interleaved (load {os.getloadavg()[0]:.1f}), the same counts in each:")
    for rhs, kind in best:
        s = stats[rhs, kind]
        print(
            f"   {rhs:6s} RHS, {kind:6s} {best[rhs, kind] * 1e3:7.1f} ms  {s['nfev']} calls, {s['njev']} Jacobians, "
            f"{s['nlu']} LU   scipy's class / this: {best['python', 'scipy'] / best[rhs, kind]:4.2f}x"
        )
    if ("native", "lean") in best:
        print(f"   native RHS: scipy's class / the lean step {best['native', 'scipy'] / best['native', 'lean']:4.2f}x")


def with_and_without_jacobian(doc, method: str, repeat: int, **settings) -> tuple[dict, dict]:
    """Best times and the stats of runs with finite-difference and analytic Jacobians, interleaved."""
    import bondstudio.solving.integrators as integrators

    best, stats = {"before": math.inf, "after": math.inf}, {}
    for _ in range(repeat):
        for kind in best:
            integrators.ANALYTIC_JACOBIAN = kind == "after"
            try:
                t0 = time.perf_counter()
                r = bs.simulate(doc, method=method, **settings)
                best[kind] = min(best[kind], time.perf_counter() - t0)
                stats[kind] = r.stats
            finally:
                integrators.ANALYTIC_JACOBIAN = True
    return best, stats


def sparse_jacobian(repeat: int = 3) -> None:
    """Implicit integrators with and without the Jacobian's sparsity pattern, interleaved."""
    import bondstudio.solving.integrators as simulation

    print(
        "5. implicit integrators on a chain of N cells, 2 s: the Jacobian estimated column by column "
        "and factored dense, or with its sparsity pattern (groups of columns, sparse LU)"
    )
    for n in (50, 200):
        doc = bs.parse_document(chain_document(n))
        a = analyze(doc)
        fill = a.system.jacobian_sparsity.nnz / len(a.system.states) ** 2
        for method in ("Radau", "BDF"):
            best = {"dense": math.inf, "sparse": math.inf}
            for _ in range(repeat):
                for mode in best:
                    saved = simulation.SPARSE_JACOBIAN_MAX_FILL
                    simulation.SPARSE_JACOBIAN_MAX_FILL = 1.0 if mode == "sparse" else -1.0
                    simulation.ANALYTIC_JACOBIAN = False  # (the estimated Jacobian, as first measured)
                    try:
                        t0 = time.perf_counter()
                        bs.simulate(doc, method=method, t_end=2.0)
                        best[mode] = min(best[mode], time.perf_counter() - t0)
                    finally:
                        simulation.SPARSE_JACOBIAN_MAX_FILL = saved
                        simulation.ANALYTIC_JACOBIAN = True
            print(
                f"   N = {n:3d} ({len(a.system.states)} states, {fill:.1%} filled) {method:5s}  dense {best['dense'] * 1e3:7.1f} ms"
                f"   sparse {best['sparse'] * 1e3:7.1f} ms   ratio {best['dense'] / best['sparse']:5.1f}"
            )
            jac, stats = with_and_without_jacobian(doc, method, repeat, t_end=2.0)
            print(
                f"   {'':33s}{method:5s}  finite differences {jac['before'] * 1e3:7.1f} ms ({stats['before']['nfev']} calls)"
                f"   analytic {jac['after'] * 1e3:7.1f} ms ({stats['after']['nfev']} calls)"
                f"   ratio {jac['before'] / jac['after']:5.2f}"
            )


def max_step_cost(repeat: int = 3) -> None:
    """Each run with ``max_step`` = the output interval (the default) and with no limit, interleaved."""
    print("6. default max_step (the output interval) against no limit: time and RHS calls")
    runs = [(path.stem, bs.load_document(path), None) for path in sorted((ROOT / "models").glob("*.json"))]
    finger_doc = bs.load_document(ROOT / "models" / "two_link_finger.json")
    runs += [("two_link_finger", finger_doc, m) for m in ("Radau", "BDF")]
    ratios = []
    for name, doc, method in runs:
        best = {"default": math.inf, "none": math.inf}
        calls = {}
        for _ in range(repeat):
            for mode in best:
                t0 = time.perf_counter()
                r = bs.simulate(doc, method=method, max_step=None if mode == "default" else math.inf)
                best[mode] = min(best[mode], time.perf_counter() - t0)
                calls[mode] = r.stats["nfev"]
        ratios.append(best["default"] / best["none"])
        print(
            f"   {name:32s} {r.stats['method']:6s} default {best['default'] * 1e3:8.1f} ms ({calls['default']:6d} calls)"
            f"   none {best['none'] * 1e3:8.1f} ms ({calls['none']:6d} calls)   ratio {ratios[-1]:5.2f}"
        )
    print(f"   ratio: median {statistics.median(ratios):.2f}, largest {max(ratios):.2f}")


SECTIONS = {1: string_tube, 2: chains, 3: resimulate, 4: finger, 5: sparse_jacobian, 6: max_step_cost}

if __name__ == "__main__":
    missed = []
    for number in [int(a) for a in sys.argv[1:]] or sorted(SECTIONS):
        if SECTIONS[number]() is False:  # (a section with a target it checks: 3)
            missed.append(number)
    if missed:
        print(f"targets missed in section(s) {', '.join(map(str, missed))}")
    sys.exit(1 if missed else 0)
