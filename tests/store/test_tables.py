"""The store's plain-SQL tables (``store/tables.py``): one SQL text on SQLite and PostgreSQL."""

from __future__ import annotations

import pytest

from bondstudio.store import StoreError, open_store
from bondstudio.store.tables import Duplicate, migrate

STEPS = [
    ["CREATE TABLE things (id TEXT PRIMARY KEY, label TEXT NOT NULL, n BIGINT NOT NULL DEFAULT 0)"],
    ["CREATE UNIQUE INDEX things_label ON things(label)", "ALTER TABLE things ADD COLUMN score DOUBLE PRECISION"],
]


@pytest.fixture
def tables(store_url):
    store = open_store(store_url)
    yield store.tables
    store.close()


def test_migrate_runs_each_step_once_and_records_it(store_url):
    store = open_store(store_url)
    try:
        assert migrate(store.tables, "things", STEPS[:1]) == 1
        assert migrate(store.tables, "things", STEPS) == 2  # only the second step runs
        assert migrate(store.tables, "things", STEPS) == 2  # nothing runs
        with store.tables.transaction() as tx:
            row = tx.one("SELECT version FROM bondstudio_features WHERE feature = ?", ("things",))
        assert row is not None and int(row["version"]) == 2
        with pytest.raises(StoreError, match="newer than this program"):
            migrate(store.tables, "things", STEPS[:1])
    finally:
        store.close()


def test_rows_round_trip_with_hostile_text(tables):
    migrate(tables, "things", STEPS)
    label = "50% of '?' ; DROP TABLE things; -- \u00e9\u4e2d"
    with tables.transaction() as tx:
        assert tx.execute("INSERT INTO things (id, label, n, score) VALUES (?, ?, ?, ?)", ("a", label, 2**62, 0.5)) == 1
    with tables.transaction() as tx:
        row = tx.one("SELECT id, label, n, score FROM things WHERE label = ?", (label,))
        assert tx.one("SELECT id FROM things WHERE id = ?", ("nope",)) is None
        assert tx.all("SELECT id FROM things ORDER BY id") == [{"id": "a"}]
    assert row == {"id": "a", "label": label, "n": 2**62, "score": 0.5}


def test_a_taken_unique_key_is_duplicate_and_rolls_back(tables):
    migrate(tables, "things", STEPS)
    with tables.transaction() as tx:
        tx.execute("INSERT INTO things (id, label) VALUES (?, ?)", ("a", "one"))
    with pytest.raises(Duplicate) as caught:
        with tables.transaction() as tx:
            tx.execute("INSERT INTO things (id, label) VALUES (?, ?)", ("b", "two"))
            tx.execute("INSERT INTO things (id, label) VALUES (?, ?)", ("c", "one"))
    assert caught.value.status == 409
    with tables.transaction() as tx:  # the whole transaction was rolled back: b is not there
        assert [r["id"] for r in tx.all("SELECT id FROM things ORDER BY id")] == ["a"]


def test_returning_and_upsert(tables):
    migrate(tables, "things", STEPS)
    with tables.transaction() as tx:
        for _ in range(3):
            row = tx.one(
                "INSERT INTO things (id, label, n) VALUES (?, ?, 1) "
                "ON CONFLICT (id) DO UPDATE SET n = things.n + 1 RETURNING n",
                ("a", "x"),
            )
    assert row == {"n": 3}
