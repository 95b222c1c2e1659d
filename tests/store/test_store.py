"""The store suite, run on each store (SQLite on a real file, PostgreSQL on a real server; see
conftest.py): revisions, trash, conflicts, reopening, threads, quota, outlines, schema."""

from __future__ import annotations

import sqlite3
import threading

import psycopg
import pytest

from bondstudio.store import (
    Conflict,
    Deleted,
    NotFound,
    SQLiteStore,
    StoreError,
    StoreFull,
    open_store,
    path_from_url,
)
from bondstudio.store.sqlite import SCHEMA_VERSION as SQLITE_SCHEMA_VERSION


def doc(name: str = "m", k: float = 1.0) -> dict:
    return {"format": "bondstudio-model", "version": 1, "name": name, "parameters": {"k": {"value": k}}}


@pytest.fixture
def store(store_url):
    s = open_store(store_url)
    yield s
    s.close()


def kind(url: str) -> str:
    return "sqlite" if url.startswith("sqlite") else "postgres"


def raw_count(url: str, sql: str, *args) -> int:
    """A count straight from the database, past the store."""
    if kind(url) == "sqlite":
        conn = sqlite3.connect(path_from_url(url))
        try:
            return conn.execute(sql.replace("%s", "?"), args).fetchone()[0]
        finally:
            conn.close()
    with psycopg.connect(url) as conn:
        row = conn.execute(sql, args).fetchone()
        assert row is not None
        return row[0]


def test_every_save_is_a_new_revision_and_old_ones_stay(store):
    model, rev = store.create("pendulum", doc(k=1), "first")
    assert (model.revision, rev.number) == (1, 1)
    for k in range(2, 6):
        model, rev = store.save(model.id, doc(k=k), f"k={k}")
        assert rev.number == k
    assert store.get(model.id).revision == 5
    revs = store.revisions(model.id)
    assert [r.number for r in revs] == [1, 2, 3, 4, 5]
    assert [r.message for r in revs] == ["first", "k=2", "k=3", "k=4", "k=5"]
    assert all(r.document is None for r in revs)  # listings carry no documents
    for k in range(1, 6):
        assert store.revision(model.id, k).document == doc(k=k)
    assert store.revision(model.id).document == doc(k=5)


def test_documents_come_back_as_written(store):
    """Key order, unicode, control characters and big numbers survive the round trip; the size
    and digest are those of the stored text."""
    d = {
        "z": 1,
        "a": {"é": "\u0000\u001f \u2028 \U0001f600 <script>'\"", "n": 2**62, "f": -1.5e-300},
        "m": [None, True, []],
    }
    m, rev = store.create("\u0000 odd 'name\"", d, "msg \u0000")
    got = store.revision(m.id, 1)
    assert got.document == d and list(got.document) == ["z", "a", "m"]
    assert (got.size, got.sha256, got.message) == (rev.size, rev.sha256, "msg \u0000")
    assert store.get(m.id).name == "\u0000 odd 'name\""


def test_rename_on_save_and_listing_order(store):
    a, _ = store.create("a", doc())
    b, _ = store.create("b", doc())
    store.save(a.id, doc(), name="a2")
    assert [m.name for m in store.list()] == ["a2", "b"]
    assert [m.name for m in store.list(limit=1)] == ["a2"]
    assert [m.name for m in store.list(limit=5, offset=1)] == ["b"]
    assert store.count() == 2 and store.count(deleted=True) == 0


def test_rename_adds_no_revision(store):
    m, _ = store.create("old", doc())
    renamed = store.rename(m.id, "new")
    assert (renamed.name, renamed.revision) == ("new", 1)
    assert store.get(m.id).name == "new" and len(store.revisions(m.id)) == 1
    store.delete(m.id)
    with pytest.raises(Deleted):
        store.rename(m.id, "x")


def test_stale_base_revision_is_refused_and_nothing_is_lost(store):
    m, _ = store.create("m", doc(k=1))
    store.save(m.id, doc(k=2), base_revision=1)
    with pytest.raises(Conflict) as err:
        store.save(m.id, doc(k=3), base_revision=1)
    assert err.value.field == "base_revision" and err.value.status == 409
    assert store.get(m.id).revision == 2
    assert store.revision(m.id, 2).document == doc(k=2)


def test_two_threads_saving_on_the_same_base_revision_one_is_refused(store_url):
    """Both saves are in flight together (the first holds its transaction open): whichever
    commits first wins, the other sees the new head and gets a Conflict, never a second 2."""
    s = open_store(store_url, save_pause=0.3)
    try:
        m, _ = s.create("m", doc(k=0))
        start = threading.Barrier(2)
        outcomes: list = [None, None]

        def saver(i: int) -> None:
            start.wait()
            try:
                outcomes[i] = s.save(m.id, doc(k=i + 1), f"thread {i}", base_revision=1)[1].number
            except Conflict as exc:
                outcomes[i] = exc

        threads = [threading.Thread(target=saver, args=(i,)) for i in range(2)]
        for t in threads:
            t.start()
        for t in threads:
            t.join(60)
        assert sorted(type(o).__name__ for o in outcomes) == ["Conflict", "int"], outcomes
        winner = next(i for i, o in enumerate(outcomes) if o == 2)
        assert [r.number for r in s.revisions(m.id)] == [1, 2]
        assert s.revision(m.id, 2).document == doc(k=winner + 1)
    finally:
        s.close()


def test_delete_is_soft_and_reversible(store):
    m, _ = store.create("m", doc())
    store.save(m.id, doc(k=2))
    store.delete(m.id)
    assert store.list() == []
    assert [x.id for x in store.list(deleted=True)] == [m.id]
    assert store.count() == 0 and store.count(deleted=True) == 1
    with pytest.raises(Deleted):
        store.get(m.id)
    with pytest.raises(Deleted):
        store.save(m.id, doc())
    with pytest.raises(Deleted):
        store.delete(m.id)
    # the revisions can still be read from the trash
    assert store.revision(m.id, 2).document == doc(k=2)
    assert store.get(m.id, include_deleted=True).deleted_at is not None
    store.restore(m.id)
    assert store.get(m.id).revision == 2 and store.get(m.id).deleted_at is None


def test_purge_removes_only_old_trash(store_url, store):
    keep, _ = store.create("keep", doc())
    trash, _ = store.create("trash", doc())
    store.save(trash.id, doc(k=2))
    store.delete(trash.id)
    assert store.purge_trash(older_than_days=1) == 0  # deleted just now: kept
    assert store.purge_trash(older_than_days=0) == 1
    with pytest.raises(NotFound):
        store.get(trash.id, include_deleted=True)
    assert raw_count(store_url, "SELECT count(*) FROM revisions WHERE model_id = %s", trash.id) == 0
    assert store.get(keep.id).name == "keep"


def test_unknown_model_and_revision(store):
    with pytest.raises(NotFound) as err:
        store.get("nope")
    assert err.value.field == "model_id"
    with pytest.raises(NotFound):
        store.revisions("nope")
    with pytest.raises(NotFound):
        store.save("nope", doc())
    with pytest.raises(NotFound):
        store.restore("nope")
    for hostile in ("a\u0000b", "' OR 1=1 --", "x" * 10_000):
        with pytest.raises(NotFound):
            store.get(hostile)
    m, _ = store.create("m", doc())
    for n in (7, 0, -1, 2**63, 2**70):  # past the 64-bit column too: a clear 404, not a crash
        with pytest.raises(NotFound) as err:
            store.revision(m.id, n)
        assert err.value.field == "revision" and "1 to 1" in err.value.hint


def test_reopening_keeps_everything(store_url):
    s = open_store(store_url)
    m, _ = s.create("m", doc(k=1))
    s.save(m.id, doc(k=2))
    s.close()
    s2 = open_store(store_url)
    assert s2.revision(m.id, 1).document == doc(k=1)
    assert s2.revision(m.id).document == doc(k=2)
    assert s2.check() == "ok" and s2.check(deep=True) == "ok"
    s2.close()


def test_concurrent_saves_from_threads_number_revisions_without_gaps(store):
    m, _ = store.create("m", doc())
    errors = []

    def worker(i):
        try:
            for j in range(10):
                store.save(m.id, doc(k=i * 100 + j))
        except Exception as e:  # pragma: no cover - reported below
            errors.append(e)

    threads = [threading.Thread(target=worker, args=(i,)) for i in range(4)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert not errors
    assert [r.number for r in store.revisions(m.id)] == list(range(1, 42))
    ks = sorted(store.revision(m.id, n).document["parameters"]["k"]["value"] for n in range(2, 42))
    assert ks == sorted(i * 100 + j for i in range(4) for j in range(10))  # every save is there once


def test_failed_save_rolls_back(store):
    m, _ = store.create("m", doc())
    with pytest.raises(ValueError):
        store.save(m.id, {"x": float("nan")})  # not JSON: refused before anything is written
    with pytest.raises(ValueError):
        store.create("n", {"x": float("inf")})
    assert store.get(m.id).revision == 1
    assert len(store.revisions(m.id)) == 1
    assert store.count() == 1  # the refused create left no model behind


def test_quota_refuses_a_save_that_does_not_fit_and_keeps_the_rest(store_url):
    s = open_store(store_url, max_bytes=1000)
    try:
        m, rev = s.create("m", doc(k=1))
        used = s.used_bytes()
        assert used == rev.size
        big = dict(doc(), description="x" * 1000)
        with pytest.raises(StoreFull) as err:
            s.save(m.id, big)
        assert err.value.status == 507 and "quota" in err.value.message
        with pytest.raises(StoreFull):
            s.create("big", big)
        assert s.used_bytes() == used and s.count() == 1 and s.get(m.id).revision == 1
        s.save(m.id, doc(k=2))  # a small one still fits
        assert s.get(m.id).revision == 2
    finally:
        s.close()


def test_quota_holds_under_concurrent_saves(store_url):
    """Eight threads race for room for three revisions: exactly three get in."""
    s = open_store(store_url)
    m, rev = s.create("m", doc(k=0))
    s.close()
    s = open_store(store_url, max_bytes=4 * rev.size)
    try:
        outcomes = []
        lock = threading.Lock()
        start = threading.Barrier(8)

        def saver(i):
            start.wait()
            try:
                s.save(m.id, doc(k=i % 10))  # same size as the first
                r = "saved"
            except StoreFull:
                r = "full"
            with lock:
                outcomes.append(r)

        threads = [threading.Thread(target=saver, args=(i,)) for i in range(8)]
        for t in threads:
            t.start()
        for t in threads:
            t.join(60)
        assert sorted(outcomes) == ["full"] * 5 + ["saved"] * 3
        assert s.used_bytes() == 4 * rev.size and s.get(m.id).revision == 4
    finally:
        s.close()


def outline_doc(n: int) -> dict:
    return {
        "name": "o",
        "elements": [{"id": f"e{i}'\u00e9", "type": "C", "params": {"x": i}} for i in range(n)],
        "bonds": [{"id": f"b{i}", "from": f"e{i}", "to": f"e{i + 1}"} for i in range(n - 1)],
        "layout": {"elements": {f"e{i}": {"x": i, "y": -i} for i in range(n)}},
    }


def test_outlines_pick_the_first_items_of_the_latest_revision(store):
    a, _ = store.create("a", outline_doc(2))
    store.save(a.id, outline_doc(6))
    b, _ = store.create("b", {"name": "b", "elements": [{"id": "x"}]})  # no bonds, no layout
    c, _ = store.create("c", {"name": "c", "elements": [], "bonds": [], "layout": {"elements": None}})
    got = store.outlines([a.id, b.id, c.id, "missing"], 3)
    assert got[a.id] == {
        "elements": [{"id": f"e{i}'\u00e9", "type": "C"} for i in range(3)],
        "bonds": [{"from": f"e{i}", "to": f"e{i + 1}"} for i in range(3)],
        "layout": {"elements": {f"e{i}": {"x": i, "y": -i} for i in range(6)}},
    }
    assert got[b.id] == {"elements": [{"id": "x", "type": None}], "bonds": [], "layout": {"elements": {}}}
    assert got[c.id] == {"elements": [], "bonds": [], "layout": {"elements": {}}}
    assert set(got) == {a.id, b.id, c.id}
    assert store.outlines([], 3) == {}


def test_urls(tmp_path):
    assert path_from_url(f"sqlite:///{tmp_path}/x.sqlite") == tmp_path / "x.sqlite"
    with pytest.raises(StoreError) as err:
        open_store("mysql://localhost/db")
    assert err.value.field == "database_url" and "postgresql://" in err.value.hint
    s = open_store(f"sqlite:///{tmp_path}/y.sqlite")
    assert s.create("m", doc())[1].number == 1
    s.close()


# -- SQLite only ---------------------------------------------------------------------------


@pytest.fixture
def sqlite_store(tmp_path):
    s = SQLiteStore(tmp_path / "data" / "store.sqlite")
    yield s
    s.close()


def test_sqlite_file_is_created_in_wal_mode(sqlite_store):
    assert sqlite_store.path.exists()
    conn = sqlite3.connect(sqlite_store.path)
    assert conn.execute("PRAGMA journal_mode").fetchone()[0] == "wal"
    assert conn.execute("PRAGMA user_version").fetchone()[0] == SQLITE_SCHEMA_VERSION
    conn.close()


def test_sqlite_newer_schema_is_refused(tmp_path):
    path = tmp_path / "s.sqlite"
    conn = sqlite3.connect(path)
    conn.execute("PRAGMA user_version = 99")
    conn.close()
    with pytest.raises(StoreError, match="newer"):
        SQLiteStore(path)
