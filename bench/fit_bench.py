"""Fitting benchmark (issue #16): a two-parameter fit of the string tube to 400 points, target < 2 s.

models/string_tube_like.json simulated at its own settings gives thetaP at 400 output times
(0.005 s to 2 s); noise of 1e-5 rad (seeded) makes the measurements. Ks1 (bounds 1e3..1e6,
started at 3e4, a third of the truth) and RjointA (1e-5..1e-3, started at 3e-4, three times the
truth) are fitted to them in log scale. The fit is timed beside one simulation of the model at
the fit's tolerance (rtol 1e-10) with its analysis reused, so the ratio says how many runs' worth
the fit costs; this machine is shared and noisy, so the best of a few rounds is printed.

Run: .venv/bin/python bench/fit_bench.py
"""

from __future__ import annotations

import time

import numpy as np

import bondstudio as bs
from bondstudio.analyses.fitting import FIT_RTOL, Data, Fit, FitParameter, Match, fit
from bondstudio.pipeline.analysis import analyze
from bondstudio.settings import REPO_ROOT

TARGET = 2.0


def main(rounds: int = 3) -> int:
    doc = bs.load_document(REPO_ROOT / "models" / "string_tube_like.json")
    analysis = analyze(doc)
    truth = bs.simulate(doc, analysis=analysis)
    t, theta = truth.t[1:], truth["thetaP"][1:]
    y = theta + 1e-5 * np.random.default_rng(3).standard_normal(t.size)
    spec = Fit(
        doc,
        [FitParameter("Ks1", 1e3, 1e6, 3e4), FitParameter("RjointA", 1e-5, 1e-3, 3e-4)],
        [Match("thetaP", "thetaP")],
        Data(tuple(t.tolist()), {"thetaP": tuple(y.tolist())}),
    )
    atol = doc.simulation.atol * FIT_RTOL / doc.simulation.rtol
    best_fit, best_run, result = np.inf, np.inf, None
    fit(spec, analysis=analysis)  # warm-up (imports, caches)
    for _ in range(rounds):
        start = time.perf_counter()
        bs.simulate(doc, analysis=analysis, rtol=FIT_RTOL, atol=atol)
        best_run = min(best_run, time.perf_counter() - start)
        start = time.perf_counter()
        result = fit(spec, analysis=analysis)
        best_fit = min(best_fit, time.perf_counter() - start)
    assert result is not None
    print(f"string tube, Ks1 and RjointA from {t.size} noisy thetaP points (best of {rounds}):")
    for name, value in (("Ks1", 1e5), ("RjointA", 1e-4)):
        std = result.std[name] or float("nan")
        print(
            f"  {name}: {result.parameters[name]:.6g} +- {std:.3g} (truth {value:g}, "
            f"{abs(result.parameters[name] - value) / std:.2f} std off)"
        )
    print(f"  {result.evaluations} runs in {result.iterations} iterations: {result.message}")
    print(f"  one run: {best_run * 1e3:.1f} ms; the fit: {best_fit:.3f} s = {best_fit / best_run:.0f} runs' worth")
    ok = best_fit < TARGET
    print(f"  target < {TARGET:g} s: {'met' if ok else 'MISSED'}")
    return 0 if ok else 1


if __name__ == "__main__":
    raise SystemExit(main())
