"""Analysis cache memory: what a cached analysis holds, against the estimate the cache counts,
and the cache's bytes after many distinct models.

1. Each library model and chains of 10 to 1,000 cells, analysed and then used as the editor and
   a simulation use it (the LaTeX equations, a run: the array outputs): the bytes it holds,
   measured with tracemalloc, against ``entry_bytes`` (the ratio should stay near 1 and above
   about 0.7: the bound is by the estimate).
2. ``N`` distinct chains analysed one after another through the cache with a bound of
   ``BOUND_MB``: the cache's estimated bytes and the process's traced bytes after them
   (unbounded, 128 analyses of a 5,000-element model held 2.9 GB).

Run: .venv/bin/python bench/cache_memory_bench.py [N] [BOUND_MB]
"""

from __future__ import annotations

import gc
import os
import sys
import tracemalloc
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from chain import chain_document  # noqa: E402

import bondstudio as bs  # noqa: E402
from bondstudio.pipeline import analysis as engine  # noqa: E402

ROOT = Path(__file__).resolve().parent.parent


def held_bytes(doc) -> tuple[int, int]:
    """(measured, estimated) bytes of the cached analyses of ``doc`` (and its flattening),
    after its LaTeX and a run: what clearing the caches then frees, and what they counted."""
    short = doc.model_copy(update={"simulation": doc.simulation.model_copy(update={"t_end": 0.01})})
    if engine.analyze(doc).ok:
        bs.simulate(short)  # (once before: what a first run imports or caches elsewhere stays out)
    engine.clear_cache()
    gc.collect()
    tracemalloc.start()
    analysis = engine.analyze(doc)
    analysis.to_dict()
    if analysis.ok:
        bs.simulate(short)
    del analysis
    gc.collect()
    with_entries = tracemalloc.get_traced_memory()[0]
    estimated = engine.cache_bytes() + engine._FLAT.bytes
    engine.clear_cache()
    gc.collect()
    measured = with_entries - tracemalloc.get_traced_memory()[0]
    tracemalloc.stop()
    return measured, estimated


def per_entry() -> None:
    print("1. bytes one cached analysis holds (tracemalloc, after its LaTeX and a run) / the cache's estimate")
    docs = [(p.stem, bs.load_document(p)) for p in sorted((ROOT / "models").glob("*.json"))]
    docs += [(f"chain of {n} cells", bs.parse_document(chain_document(n))) for n in (10, 100, 400, 1000)]
    for name, doc in docs:
        measured, estimated = held_bytes(doc)
        print(
            f"   {name:34s} {measured / 1e6:7.2f} MB measured  {estimated / 1e6:7.2f} MB estimated  ratio {estimated / measured:5.2f}"
        )


def many_models(n: int, bound_mb: float) -> None:
    print(f"2. {n} distinct chains of 200-{199 + n} cells through the cache, bound {bound_mb:g} MB")
    engine.clear_cache()
    old = engine._CACHE.max_bytes
    engine.configure_cache(bound_mb)
    gc.collect()
    tracemalloc.start()
    before = tracemalloc.get_traced_memory()[0]
    try:
        for i in range(n):
            engine.analyze(bs.parse_document(chain_document(200 + i)))
        gc.collect()
        traced = tracemalloc.get_traced_memory()[0] - before
    finally:
        tracemalloc.stop()
        engine._CACHE.max_bytes = old
        engine._FLAT.max_bytes = old
    print(
        f"   cache: {len(engine._CACHE)} analyses kept, {engine.cache_bytes() / 1e6:.1f} MB estimated; "
        f"traced after the {n} analyses: {traced / 1e6:.1f} MB (bound {bound_mb:g} MB)"
    )
    engine.clear_cache()


if __name__ == "__main__":
    count = int(sys.argv[1]) if len(sys.argv) > 1 else 40
    bound = float(sys.argv[2]) if len(sys.argv) > 2 else 32.0
    print(f"load average {os.getloadavg()[0]:.1f}")
    per_entry()
    many_models(count, bound)
