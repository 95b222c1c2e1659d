"""Each saved model's owner (the account that created it), on both stores: listed and counted
per owner, kept by every write, and an older database (schema 1, no owners) upgraded in place."""

from __future__ import annotations

import sqlite3

import psycopg
import pytest

from bondstudio.store import open_store
from bondstudio.store.postgres import MIGRATIONS
from bondstudio.store.postgres import SCHEMA_VERSION as PG_VERSION
from bondstudio.store.sqlite import SCHEMA_VERSION as SQLITE_VERSION
from bondstudio.store.sqlite import SQLiteStore

DOC = {"format": "bondstudio-model", "version": 1, "name": "m"}


@pytest.fixture
def store(store_url):
    s = open_store(store_url)
    yield s
    s.close()


def test_models_are_listed_and_counted_per_owner(store):
    a1, _ = store.create("a1", DOC, owner="alice")
    b1, _ = store.create("b1", DOC, owner="bob")
    nobody, _ = store.create("old", DOC)
    a2, _ = store.create("a2", DOC, owner="alice")
    assert (a1.owner_id, b1.owner_id, nobody.owner_id) == ("alice", "bob", None)
    assert [m.id for m in store.list(owner="alice")] == [a2.id, a1.id]  # latest change first
    assert store.count(owner="alice") == 2 and store.count(owner="bob") == 1
    assert {m.id for m in store.list(owner="alice", unowned=True)} == {a1.id, a2.id, nobody.id}
    assert store.count(owner="alice", unowned=True) == 3
    assert store.count() == 4 and len(store.list()) == 4  # no owner given: everyone's
    assert store.list(owner="carol") == [] and store.count(owner="carol") == 0
    assert [m.id for m in store.list(owner="alice", limit=1, offset=1)] == [a1.id]
    store.delete(a1.id)
    assert [m.id for m in store.list(owner="alice", deleted=True)] == [a1.id]
    assert store.list(owner="bob", deleted=True) == []
    assert store.count(owner="alice") == 1


def test_every_write_keeps_the_owner(store):
    m, _ = store.create("mine", DOC, owner="alice")
    saved, _ = store.save(m.id, DOC, name="renamed by save")
    assert saved.owner_id == "alice"
    assert store.rename(m.id, "renamed").owner_id == "alice"
    assert store.delete(m.id).owner_id == "alice"
    assert store.get(m.id, include_deleted=True).owner_id == "alice"
    assert store.restore(m.id).owner_id == "alice"
    assert store.get(m.id).owner_id == "alice" and store.get(m.id).name == "renamed"


def test_hostile_owner_text_is_a_value(store):
    owner = "x' OR '1'='1"
    m, _ = store.create("m", DOC, owner=owner)
    store.create("other", DOC, owner="bob")
    assert [x.id for x in store.list(owner=owner)] == [m.id]


V1_SQLITE = """
CREATE TABLE models (id TEXT PRIMARY KEY, name TEXT NOT NULL, created_at TEXT NOT NULL,
    updated_at TEXT NOT NULL, head INTEGER NOT NULL, deleted_at TEXT);
CREATE TABLE revisions (model_id TEXT NOT NULL REFERENCES models(id) ON DELETE CASCADE,
    number INTEGER NOT NULL, created_at TEXT NOT NULL, message TEXT NOT NULL DEFAULT '',
    size INTEGER NOT NULL, sha256 TEXT NOT NULL, document TEXT NOT NULL,
    PRIMARY KEY (model_id, number)) WITHOUT ROWID;
INSERT INTO models VALUES ('00aa', 'old one', '2025-01-01T00:00:00.000000Z', '2025-01-01T00:00:00.000000Z', 1, NULL);
INSERT INTO revisions VALUES ('00aa', 1, '2025-01-01T00:00:00.000000Z', 'first', 2, 'x', '{}');
PRAGMA user_version = 1;
"""


def test_a_version_1_sqlite_file_opens_and_its_models_have_no_owner(tmp_path):
    path = tmp_path / "old.sqlite"
    conn = sqlite3.connect(path)
    conn.executescript(V1_SQLITE)  # the tables as version 1 made them, by hand
    conn.close()
    store = SQLiteStore(path)
    try:
        old = store.get("00aa")
        assert (old.name, old.owner_id, old.revision) == ("old one", None, 1)
        assert store.revision("00aa").document == {}
        assert store.list(owner="alice") == [] and [m.id for m in store.list()] == ["00aa"]
        new, _ = store.create("new", DOC, owner="alice")
        assert [m.id for m in store.list(owner="alice")] == [new.id]
    finally:
        store.close()
    conn = sqlite3.connect(path)
    assert conn.execute("PRAGMA user_version").fetchone()[0] == SQLITE_VERSION == 2
    assert "models_owner" in {r[0] for r in conn.execute("SELECT name FROM sqlite_master WHERE type = 'index'")}
    conn.close()
    SQLiteStore(path).close()  # opening again changes nothing


def test_a_version_1_postgres_database_opens_and_its_models_have_no_owner(postgres_url):
    with psycopg.connect(postgres_url) as conn:  # the schema as version 1 made it
        conn.execute("CREATE TABLE bondstudio_schema (version INTEGER PRIMARY KEY, applied_at TEXT NOT NULL)")
        conn.execute(MIGRATIONS[0])
        conn.execute("INSERT INTO bondstudio_schema VALUES (1, 'then')")
        conn.execute(
            "INSERT INTO models VALUES ('00aa', 'old one'::bytea, '2025-01-01T00:00:00.000000Z',"
            " '2025-01-01T00:00:00.000000Z', 1, NULL)"
        )
        conn.execute("INSERT INTO revisions VALUES ('00aa', 1, 'then', ''::bytea, 2, 'x', '{}')")
    store = open_store(postgres_url)
    try:
        old = store.get("00aa")
        assert (old.name, old.owner_id) == ("old one", None)
        assert store.list(owner="alice") == [] and [m.id for m in store.list()] == ["00aa"]
        new, _ = store.create("new", DOC, owner="alice")
        assert [m.id for m in store.list(owner="alice")] == [new.id]
    finally:
        store.close()
    with psycopg.connect(postgres_url) as conn:
        assert conn.execute("SELECT max(version) FROM bondstudio_schema").fetchone() == (PG_VERSION,)
        assert PG_VERSION == 2
        indexes = {r[0] for r in conn.execute("SELECT indexname FROM pg_indexes WHERE tablename = 'models'")}
        assert "models_owner" in indexes
