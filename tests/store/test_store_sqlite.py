"""The SQLite store, on a real file: revisions, trash, conflicts, reopening, threads."""

from __future__ import annotations

import sqlite3
import threading

import pytest

from bondstudio.store import (
    Conflict,
    Deleted,
    NotFound,
    SQLiteStore,
    StoreError,
    open_store,
    path_from_url,
)


def doc(name: str = "m", k: float = 1.0) -> dict:
    return {"format": "bondstudio-model", "version": 1, "name": name, "parameters": {"k": {"value": k}}}


@pytest.fixture
def store(tmp_path):
    s = SQLiteStore(tmp_path / "data" / "store.sqlite")
    yield s
    s.close()


def test_file_is_created_in_wal_mode(store):
    assert store.path.exists()
    conn = sqlite3.connect(store.path)
    assert conn.execute("PRAGMA journal_mode").fetchone()[0] == "wal"
    assert conn.execute("PRAGMA user_version").fetchone()[0] == 1
    conn.close()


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


def test_rename_on_save_and_listing_order(store):
    a, _ = store.create("a", doc())
    b, _ = store.create("b", doc())
    store.save(a.id, doc(), name="a2")
    assert [m.name for m in store.list()] == ["a2", "b"]


def test_stale_base_revision_is_refused_and_nothing_is_lost(store):
    m, _ = store.create("m", doc(k=1))
    store.save(m.id, doc(k=2), base_revision=1)
    with pytest.raises(Conflict) as err:
        store.save(m.id, doc(k=3), base_revision=1)
    assert err.value.field == "base_revision"
    assert store.get(m.id).revision == 2
    assert store.revision(m.id, 2).document == doc(k=2)


def test_delete_is_soft_and_reversible(store):
    m, _ = store.create("m", doc())
    store.save(m.id, doc(k=2))
    store.delete(m.id)
    assert store.list() == []
    assert [x.id for x in store.list(deleted=True)] == [m.id]
    with pytest.raises(Deleted):
        store.get(m.id)
    with pytest.raises(Deleted):
        store.save(m.id, doc())
    # the revisions can still be read from the trash
    assert store.revision(m.id, 2).document == doc(k=2)
    store.restore(m.id)
    assert store.get(m.id).revision == 2 and store.get(m.id).deleted_at is None


def test_purge_removes_only_old_trash(store):
    keep, _ = store.create("keep", doc())
    trash, _ = store.create("trash", doc())
    store.delete(trash.id)
    assert store.purge_trash(older_than_days=1) == 0  # deleted just now: kept
    assert store.purge_trash(older_than_days=0) == 1
    with pytest.raises(NotFound):
        store.get(trash.id, include_deleted=True)
    conn = sqlite3.connect(store.path)
    assert conn.execute("SELECT count(*) FROM revisions WHERE model_id = ?", (trash.id,)).fetchone()[0] == 0
    conn.close()
    assert store.get(keep.id).name == "keep"


def test_unknown_model_and_revision(store):
    with pytest.raises(NotFound) as err:
        store.get("nope")
    assert err.value.field == "model_id"
    m, _ = store.create("m", doc())
    with pytest.raises(NotFound) as err:
        store.revision(m.id, 7)
    assert err.value.field == "revision" and "1 to 1" in err.value.hint


def test_reopening_the_file_keeps_everything(tmp_path):
    path = tmp_path / "s.sqlite"
    s = SQLiteStore(path)
    m, _ = s.create("m", doc(k=1))
    s.save(m.id, doc(k=2))
    s.close()
    s2 = SQLiteStore(path)
    assert s2.revision(m.id, 1).document == doc(k=1)
    assert s2.revision(m.id).document == doc(k=2)
    assert s2.check() == "ok"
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


def test_failed_save_rolls_back(store):
    m, _ = store.create("m", doc())
    with pytest.raises(ValueError):
        store.save(m.id, {"x": float("nan")})  # not JSON: refused before anything is written
    assert store.get(m.id).revision == 1
    assert len(store.revisions(m.id)) == 1


def test_newer_schema_is_refused(tmp_path):
    path = tmp_path / "s.sqlite"
    conn = sqlite3.connect(path)
    conn.execute("PRAGMA user_version = 99")
    conn.close()
    with pytest.raises(StoreError, match="newer"):
        SQLiteStore(path)


def test_urls(tmp_path):
    assert path_from_url(f"sqlite:///{tmp_path}/x.sqlite") == tmp_path / "x.sqlite"
    with pytest.raises(StoreError) as err:
        open_store("postgresql://localhost/db")
    assert err.value.field == "database_url"
    s = open_store(f"sqlite:///{tmp_path}/y.sqlite")
    assert s.create("m", doc())[1].number == 1
    s.close()
