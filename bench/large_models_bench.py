"""Large-model benchmark (issue #17): chains of N mass-spring-damper cells (bench/chain.py), the
engine's right-hand side against a vectorised NumPy one written by hand, side by side in one run
(this machine is shared and noisy: compare the ratios, not the absolute figures).

1. LSODA, the chain's own settings (5 s, 201 points, rtol 1e-6, atol 1e-9), ``solve_ivp`` with the
   same tolerances and output for every right-hand side: the hand-written NumPy one, the engine's
   sparse form (``A x + B w + c``, ``pipeline/linear_part.py``) and its straight-line code
   (targets: sparse / NumPy at most 1.2 at N = 100, 1.5 at N = 1000). Runs interleaved, medians.
2. Radau and BDF the same way, each given the Jacobian's sparsity pattern (as ``simulate`` does).
3. Compile cost: the first run of a new topology (analysis + compiling the sparse form + the run)
   against a run of the cached topology after a parameter change (binding the parameters + the
   run); the sparse form is compiled once per topology and kept with the cached analysis.
4. A chain whose 100 dampers switch (``max``): ``simulate`` with the switched code in the sparse
   form against its straight-line code (same events, same series).

``python bench/large_models_bench.py 1 3`` runs some sections.

Run: .venv/bin/python bench/large_models_bench.py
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

SIZES = (100, 1000)
VALUES = {"m": 1.0, "b": 0.5, "k": 100.0, "F0": 1.0}


def numpy_rhs(m: float, b: float, k: float, F0: float):
    """The chain written by hand with array operations: state (p0, q0, p1, q1, ...)."""

    def rhs(t, x):
        p, q = x[0::2], x[1::2]
        v, spring = p / m, k * q
        dp = -b * v - spring
        dp[0] += F0 * math.sin(2.0 * t)
        dp[1:] += spring[:-1]
        dq = v.copy()
        dq[:-1] -= v[1:]
        out = np.empty_like(x)
        out[0::2], out[1::2] = dp, dq
        return out

    return rhs


def _setup(n: int):
    doc = bs.parse_document(chain_document(n))
    a = analyze(doc)
    system = a.system
    p = tuple(VALUES[name] for name in system.parameters)
    fast, _ = a.compiled.make(p)
    plain, _ = a.compiled.make(p, fast=False)
    assert a.compiled.fast_rhs is not None, "the chain should take the sparse form"
    hand = numpy_rhs(VALUES["m"], VALUES["b"], VALUES["k"], VALUES["F0"])
    x = np.random.default_rng(0).normal(size=2 * n)
    assert np.allclose(fast(0.3, x), hand(0.3, x), rtol=1e-12, atol=1e-12), "engine and hand-written RHS disagree"
    return doc, system, {"numpy": hand, "sparse": fast, "plain": plain}


def _race(doc, system, rhss: dict, method: str, repeat: int, options: dict) -> dict[str, float]:
    sim = doc.simulation
    t_eval = np.linspace(0.0, sim.t_end, sim.points)
    x0 = np.zeros(len(system.states))
    times: dict[str, list[float]] = {name: [] for name in rhss}
    answers = {}
    for _ in range(repeat):  # interleaved, so that machine noise hits every entry alike
        for name, rhs in rhss.items():
            t0 = time.perf_counter()
            r = solve_ivp(
                rhs, (0.0, sim.t_end), x0, method=method, t_eval=t_eval, rtol=sim.rtol, atol=sim.atol, **options
            )
            times[name].append(time.perf_counter() - t0)
            answers[name] = r.y
    scale = np.max(np.abs(answers["numpy"]))
    for name, y in answers.items():
        assert np.allclose(y, answers["numpy"], rtol=0, atol=1e-6 * scale), f"{name} disagrees with the NumPy RHS"
    return {name: statistics.median(ts) for name, ts in times.items()}


def _per_call(rhs, n: int, calls: int = 2000) -> float:
    x = np.random.default_rng(1).normal(size=2 * n)
    best = math.inf
    for _ in range(5):
        t0 = time.perf_counter()
        for _ in range(calls):
            rhs(0.3, x)
        best = min(best, (time.perf_counter() - t0) / calls)
    return best


def lsoda() -> None:
    print("1. LSODA, 5 s, 201 points, rtol 1e-6, atol 1e-9: solve_ivp with each RHS, interleaved, medians")
    for n in SIZES:
        doc, system, rhss = _setup(n)
        t = _race(doc, system, rhss, "LSODA", 15 if n <= 100 else 7, {})
        target = 1.2 if n <= 100 else 1.5
        calls = {name: _per_call(rhs, n, 2000 if name != "plain" else 200) for name, rhs in rhss.items()}
        print(f"   N = {n:4d} ({2 * n} states)")
        for name in rhss:
            print(f"     {name:7s} RHS {t[name] * 1e3:8.2f} ms   ({calls[name] * 1e6:7.2f} us/call)")
        print(
            f"     ratio sparse / numpy {t['sparse'] / t['numpy']:5.2f} (target <= {target})"
            f"   plain / numpy {t['plain'] / t['numpy']:5.2f}"
        )
        full = []
        for _ in range(3 if n <= 100 else 1):
            t0 = time.perf_counter()
            bs.simulate(doc)
            full.append(time.perf_counter() - t0)
        print(
            f"     full simulate() {statistics.median(full) * 1e3:8.2f} ms (its stepping loop, every bond's e, f, P, "
            "energies, the result)"
        )


def stiff() -> None:
    print("2. Radau and BDF, the same runs, each given the Jacobian's sparsity pattern")
    for n in SIZES:
        doc, system, rhss = _setup(n)
        options = {"jac_sparsity": system.jacobian_sparsity}
        if n > 100:
            rhss.pop("plain")  # (minutes at N = 1000: its ratio is the one of section 1's order)
        for method in ("Radau", "BDF"):
            t = _race(doc, system, rhss, method, 3, options)
            plain = f"   plain / numpy {t['plain'] / t['numpy']:5.2f}" if "plain" in t else ""
            print(
                f"   N = {n:4d} {method:5s} numpy {t['numpy'] * 1e3:8.1f} ms   sparse {t['sparse'] * 1e3:8.1f} ms"
                f"   ratio sparse / numpy {t['sparse'] / t['numpy']:5.2f}{plain}"
            )


def compile_cost(repeat: int = 3) -> None:
    print(
        "3. compile cost, LSODA through solve_ivp: a new topology (analysis + compiling the sparse form + the run) "
        "against the cached topology after a parameter change (binding the parameters + the run)"
    )
    med = statistics.median
    for n in SIZES:
        doc = bs.parse_document(chain_document(n))
        sim = doc.simulation
        t_eval = np.linspace(0.0, sim.t_end, sim.points)
        x0 = np.zeros(2 * n)

        def run(rhs):
            solve_ivp(rhs, (0.0, sim.t_end), x0, method="LSODA", t_eval=t_eval, rtol=sim.rtol, atol=sim.atol)

        first, analysis, sparse, cached, hit, bind = [], [], [], [], [], []
        for i in range(repeat):
            clear_cache()
            t0 = time.perf_counter()
            a = analyze(doc)
            t1 = time.perf_counter()
            maker = a.compiled.fast_rhs
            assert maker is not None
            t2 = time.perf_counter()
            rhs, _ = a.compiled.make(tuple(VALUES[name] for name in a.system.parameters))
            run(rhs)
            t3 = time.perf_counter()
            first.append(t3 - t0)
            analysis.append(t1 - t0)
            sparse.append(t2 - t1)
            changed = bs.parse_document({**chain_document(n), "parameters": {**chain_document(n)["parameters"]}})
            t4 = time.perf_counter()
            again = analyze(changed)  # the same topology: the cached analysis, its sparse form kept
            t4b = time.perf_counter()
            pulled = {**VALUES, "F0": VALUES["F0"] * (1.0 + 0.1 * (i + 1))}  # (a slider on the drive)
            rhs, _ = again.compiled.make(tuple(pulled[name] for name in a.system.parameters))
            t5 = time.perf_counter()
            run(rhs)
            t6 = time.perf_counter()
            hit.append(t4b - t4)
            bind.append(t5 - t4b)
            cached.append(t6 - t4)
            assert again.compiled.fast_rhs is maker, "the sparse form should be kept per topology"
        print(
            f"   N = {n:4d}  first run {med(first) * 1e3:8.1f} ms (analysis {med(analysis) * 1e3:7.1f}, sparse form "
            f"{med(sparse) * 1e3:6.1f})   cached {med(cached) * 1e3:8.1f} ms (cache hit {med(hit) * 1e3:5.1f}, "
            f"binding {med(bind) * 1e3:5.2f})   ratio {med(first) / med(cached):5.2f}"
        )


def switched(repeat: int = 5) -> None:
    """A chain whose dampers pull only (``max(0, b*f)``): ``simulate`` holds the relations and
    locates the switches, with the switched code in the sparse form or as straight-line code."""
    from bondstudio.pipeline import compiler

    print("4. chain of 100 cells with tension-only dampers (100 switching laws), LSODA, 2 s: full simulate()")
    data = chain_document(100)
    for element in data["elements"]:
        if element["type"] == "R":
            element["parameters"] = {"effort_law": "max(0, b*f)"}
    doc = bs.parse_document(data)
    times: dict[str, list[float]] = {"sparse": [], "plain": []}
    results = {}
    saved = compiler.FAST_MIN_STATES
    try:
        for _ in range(repeat):
            for mode in times:
                compiler.FAST_MIN_STATES = saved if mode == "sparse" else 10**9
                clear_cache()
                bs.simulate(doc, t_end=0.1)  # (the variants compiled outside the timing)
                t0 = time.perf_counter()
                results[mode] = bs.simulate(doc, t_end=2.0)
                times[mode].append(time.perf_counter() - t0)
    finally:
        compiler.FAST_MIN_STATES = saved
        clear_cache()
    a, b = results["sparse"], results["plain"]
    assert a.stats["event_count"] == b.stats["event_count"], "the two runs switched differently"
    scale = max(float(np.max(np.abs(b.series[k]))) for k in ("m0.p", "k99.q"))
    assert all(np.allclose(a.series[k], b.series[k], rtol=0, atol=1e-6 * scale) for k in ("m0.p", "k99.q"))
    s, p = statistics.median(times["sparse"]), statistics.median(times["plain"])
    print(
        f"   sparse {s * 1e3:8.1f} ms   plain {p * 1e3:8.1f} ms   ratio sparse / plain {s / p:5.2f}"
        f"   ({a.stats['event_count']} events, {a.stats['nfev']} RHS calls)"
    )


SECTIONS = {1: lsoda, 2: stiff, 3: compile_cost, 4: switched}

if __name__ == "__main__":
    print(f"load average {' '.join(f'{v:.2f}' for v in os.getloadavg())}")
    for number in [int(a) for a in sys.argv[1:]] or sorted(SECTIONS):
        SECTIONS[number]()
    print(f"load average {' '.join(f'{v:.2f}' for v in os.getloadavg())}")
