"""The analysis cache is bounded by bytes (issue #17), least recently used out first, and the
cyclic garbage collector is held off during an analysis and given back as the caller had it,
on every thread and on errors."""

from __future__ import annotations

import gc
import sys
import threading
import tracemalloc
import weakref

import pytest

import bondstudio as bs
from bondstudio.core import collector
from bondstudio.pipeline import analysis as engine
from bondstudio.pipeline.sized_cache import SizedCache
from bondstudio.settings import REPO_ROOT, Settings

sys.path.insert(0, str(REPO_ROOT / "bench"))
from chain import chain_document  # noqa: E402


@pytest.fixture
def small_cache():
    """The process's caches bounded to 4 MB for one test, then as they were."""
    old = engine._CACHE.max_bytes, engine._FLAT.max_bytes
    engine.clear_cache()
    engine.configure_cache(4.0)
    yield 4_000_000
    engine.clear_cache()
    engine._CACHE.max_bytes, engine._FLAT.max_bytes = old


def chain(n: int) -> bs.ModelDocument:
    return bs.parse_document(chain_document(n))


# -- the cache ---------------------------------------------------------------------------------


def test_least_recently_used_goes_first_and_the_bound_holds():
    cache: SizedCache[str] = SizedCache(100)
    assert cache.put("a", "A", 40) and cache.put("b", "B", 40)
    assert cache.get("a") == "A"  # a is now the most recently used
    assert cache.put("c", "C", 40)  # 120 > 100: b, the least recently used, goes
    assert cache.keys() == ["a", "c"] and cache.bytes == 80
    assert cache.get("b") is None
    assert cache.put("a", "A2", 70)  # replaced: its old size is no longer counted; c goes
    assert cache.keys() == ["a"] and cache.bytes == 70 and cache.get("a") == "A2"
    assert not cache.put("huge", "H", 101)  # alone past the bound: not kept, nothing dropped for it
    assert cache.keys() == ["a"] and "huge" not in cache
    cache.max_bytes = 50  # a smaller bound drops at once
    assert len(cache) == 0 and cache.bytes == 0


def test_the_cache_never_holds_more_than_its_bound_over_many_distinct_models(small_cache):
    sizes = {}
    for n in range(1, 80, 3):  # (about 0.1 to 1.5 MB each)
        a = engine.analyze(chain(n))
        sizes[a.topology] = engine.entry_bytes(a)
        kept = engine._CACHE.keys()
        assert engine.cache_bytes() == sum(sizes[k] for k in kept) <= small_cache
        assert kept[-1] == a.topology  # the newest is kept (each is well under the bound)
    assert 1 < len(engine._CACHE) < 20  # some were dropped, the recent ones kept
    # the ones kept are the most recent: a run of the last models analysed
    order = [k for k in sizes if k in engine._CACHE]
    assert order == list(sizes)[-len(order) :]


def test_a_hit_makes_an_analysis_the_most_recently_used(small_cache):
    first = engine.analyze(chain(3))
    for n in range(4, 12):
        engine.analyze(chain(n))
        assert engine.analyze(chain(3)) is first  # a hit, moved to the end each time
    assert engine._CACHE.keys()[-1] == first.topology


def test_an_analysis_larger_than_the_bound_is_answered_and_not_kept(small_cache):
    a = engine.analyze(chain(400))  # about 7.5 MB
    assert a.ok and engine.entry_bytes(a) > small_cache
    assert a.topology not in engine._CACHE and engine.cache_bytes() == 0


def test_the_estimate_is_near_what_an_analysis_holds():
    """The bound is by the estimate: tracemalloc's measure of one cached analysis (after its
    LaTeX) is within a factor of two of it (bench/cache_memory_bench.py prints them all)."""
    doc = chain(150)
    engine.analyze(doc, use_cache=False)  # (what a first analysis imports stays out)
    gc.collect()
    tracemalloc.start()
    try:
        before = tracemalloc.get_traced_memory()[0]
        a = engine.analyze(doc, use_cache=False)
        a.to_dict()
        gc.collect()
        held = tracemalloc.get_traced_memory()[0] - before
    finally:
        tracemalloc.stop()
    assert 0.5 < engine.entry_bytes(a) / held < 2.0


def test_the_bound_is_a_setting():
    assert Settings().analysis_cache_mb == 256
    assert Settings.from_env({"BONDSTUDIO_ANALYSIS_CACHE_MB": "64"}).analysis_cache_mb == 64
    with pytest.raises(ValueError, match="BONDSTUDIO_ANALYSIS_CACHE_MB"):
        Settings.from_env({"BONDSTUDIO_ANALYSIS_CACHE_MB": "lots"})


def test_the_service_bounds_the_cache_by_its_setting(tmp_path):
    from bondstudio.services.container import Services
    from bondstudio.store import open_store
    from bondstudio.store.library import ModelLibrary

    old = engine._CACHE.max_bytes, engine._FLAT.max_bytes
    settings = Settings(data_dir=tmp_path).with_(analysis_cache_mb=12.5)
    try:
        Services(settings, open_store(settings.store_url), ModelLibrary(settings.models_dir))
        assert engine._CACHE.max_bytes == engine._FLAT.max_bytes == 12_500_000
    finally:
        engine._CACHE.max_bytes, engine._FLAT.max_bytes = old


def test_the_cache_keys_stay_hashes():
    engine.clear_cache()
    engine.analyze(chain(2))
    assert all(len(k) == 64 for k in engine._CACHE)


# -- the garbage collector ---------------------------------------------------------------------


def test_the_collector_is_off_during_an_analysis_and_back_on_after(monkeypatch):
    seen = []
    derive = engine._derive

    def watching(*args, **kwargs):
        seen.append(gc.isenabled())
        return derive(*args, **kwargs)

    monkeypatch.setattr(engine, "_derive", watching)
    assert gc.isenabled()
    engine.analyze(chain(5), use_cache=False)
    assert seen == [False] and gc.isenabled() and collector.paused_blocks() == 0


def test_a_caller_that_turned_the_collector_off_finds_it_off(monkeypatch):
    gc.disable()
    try:
        engine.analyze(chain(5), use_cache=False)
        assert not gc.isenabled()
    finally:
        gc.enable()


def test_the_collector_comes_back_when_an_analysis_fails(monkeypatch):
    def failing(*args, **kwargs):
        raise RuntimeError("a stage failed")

    monkeypatch.setattr(engine, "_derive", failing)
    with pytest.raises(RuntimeError, match="a stage failed"):
        engine.analyze(chain(5), use_cache=False)
    assert gc.isenabled() and collector.paused_blocks() == 0


def test_analyses_on_many_threads_agree_and_give_the_collector_back():
    """Eight threads analyse (some the same model, some others) at once: each gets the analysis
    one thread alone gets, the collector is off while any of them runs and on after all."""
    engine.clear_cache()
    docs = [chain(n) for n in (3, 20, 3, 40, 20, 60, 3, 80)]
    alone = [engine.analyze(d, use_cache=False).to_dict() for d in docs]
    engine.clear_cache()
    results: list[dict | None] = [None] * len(docs)
    off_inside: list[bool] = []
    start = threading.Barrier(len(docs))
    derive = engine._derive

    def watching(*args, **kwargs):
        off_inside.append(not gc.isenabled())
        return derive(*args, **kwargs)

    def work(i: int) -> None:
        start.wait()
        results[i] = engine.analyze(docs[i]).to_dict()

    engine._derive = watching
    try:
        threads = [threading.Thread(target=work, args=(i,)) for i in range(len(docs))]
        for t in threads:
            t.start()
        for t in threads:
            t.join()
    finally:
        engine._derive = derive
    assert results == alone
    assert off_inside and all(off_inside)
    assert gc.isenabled() and collector.paused_blocks() == 0
    assert len(engine._CACHE) == 5  # one per distinct topology


def test_what_a_paused_block_made_is_old_afterwards_and_not_walked():
    """The objects made in the block go to the oldest generation when the collector comes back
    (a young one would be walked whole at the next allocation), and still are collected there."""
    gc.collect()
    with collector.collector_paused():
        made = [[i] for i in range(1000)]
        ring = _Ring()
        ring.me = ring  # (a cycle: garbage only a collection can free)
        assert gc.get_count()[0] >= 1000
    assert gc.get_count()[0] < 50 and gc.get_freeze_count() == 0
    oldest = {id(o) for o in gc.get_objects(generation=2)}
    assert id(made) in oldest and all(id(m) in oldest for m in made[::97]) and id(ring) in oldest
    gone = weakref.ref(ring)
    del ring
    gc.collect()
    assert gone() is None


class _Ring:
    me: object = None


def test_a_pause_leaves_the_objects_the_process_froze_frozen():
    gc.freeze()
    try:
        frozen = gc.get_freeze_count()
        with collector.collector_paused():
            made = [[i] for i in range(100)]
        assert gc.get_freeze_count() == frozen and made
    finally:
        gc.unfreeze()


def test_nested_and_interleaved_pauses_restore_the_first_state():
    assert gc.isenabled()
    with collector.collector_paused():
        with collector.collector_paused():
            assert not gc.isenabled() and collector.paused_blocks() == 2
        assert not gc.isenabled()
    assert gc.isenabled() and collector.paused_blocks() == 0
