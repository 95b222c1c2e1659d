"""Linearisation benchmark (issue #14): prints the measured times, best of a few runs (this
machine is shared and noisy: compare against the targets, not as a test).

1. The pretensioned string tube (models/string_tube_unlike_pretensioned.json) linearised at
   t = 0 with a 200-point Bode of thetaP / tauA, the answer as the API sends it (target < 20 ms).
2. A chain of 100 mass-spring-damper cells, 200 states (bench/chain.py), with a 200-point Bode
   of the last spring's stretch / the force (target < 200 ms).

Both after a first call (the analysis of the model and of its inputs is cached, as for a slider
pull). The exact Jacobian is compared with finite differences' time on the string tube.

Run: .venv/bin/python bench/linearize_bench.py
"""

from __future__ import annotations

import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from chain import chain_document  # noqa: E402

from bondstudio.analyses.linearize import FrequencyGrid, linearize  # noqa: E402
from bondstudio.model import load_document, parse_document  # noqa: E402

ROOT = Path(__file__).resolve().parent.parent


def best_ms(fn, repeat: int) -> float:
    fn()  # caches warm
    times = []
    for _ in range(repeat):
        start = time.perf_counter()
        fn()
        times.append((time.perf_counter() - start) * 1e3)
    return min(times)


def main() -> None:
    tube = load_document(ROOT / "models" / "string_tube_unlike_pretensioned.json")
    grid = FrequencyGrid(count=200)

    def tube_bode(method: str = "exact"):
        return linearize(tube, inputs=["tauA"], outputs=["thetaP"], frequencies=grid, method=method).to_dict()

    exact = best_ms(tube_bode, 15)
    fd = best_ms(lambda: tube_bode("finite-differences"), 15)
    print(
        f"1. string tube, 6 states, 200-point Bode: {exact:.1f} ms (target < 20 ms); "
        f"with finite differences {fd:.1f} ms"
    )
    cells = 100
    chain = parse_document(chain_document(cells))

    def chain_bode():
        return linearize(chain, inputs=["F"], outputs=[f"k{cells - 1}.q"], frequencies=grid).to_dict()

    print(
        f"2. chain of {cells} cells, {2 * cells} states, 200-point Bode: {best_ms(chain_bode, 3):.0f} ms (target < 200 ms)"
    )


if __name__ == "__main__":
    main()
