"""What only the PostgreSQL store has: its versioned schema and migrations, several processes
opening one database at once, a server that does not answer, URLs with passwords."""

from __future__ import annotations

import threading

import psycopg
import pytest

from bondstudio.store import StoreError, Unavailable, open_store
from bondstudio.store.postgres import SCHEMA_VERSION, PostgresStore, redacted


def test_schema_is_versioned_and_opening_again_changes_nothing(postgres_url):
    s = open_store(postgres_url)
    m, _ = s.create("m", {"k": 1})
    s.close()
    s = open_store(postgres_url)  # idempotent: no second migration, nothing lost
    assert isinstance(s, PostgresStore) and s.schema_version() == SCHEMA_VERSION
    assert s.revision(m.id).document == {"k": 1}
    s.close()
    with psycopg.connect(postgres_url) as conn:
        rows = conn.execute("SELECT version FROM bondstudio_schema ORDER BY version").fetchall()
        assert rows == [(v,) for v in range(1, SCHEMA_VERSION + 1)]
        tables = {r[0] for r in conn.execute("SELECT tablename FROM pg_tables WHERE schemaname = 'public'")}
        assert tables == {"bondstudio_schema", "models", "revisions"}


def test_workers_opening_a_new_database_together_migrate_it_once(postgres_url):
    stores, errors = [], []
    start = threading.Barrier(4)

    def opener():
        start.wait()
        try:
            stores.append(open_store(postgres_url))
        except Exception as exc:  # pragma: no cover - reported below
            errors.append(exc)

    threads = [threading.Thread(target=opener) for _ in range(4)]
    for t in threads:
        t.start()
    for t in threads:
        t.join(60)
    assert not errors and len(stores) == 4
    m, _ = stores[0].create("m", {"k": 1})
    assert stores[3].get(m.id).name == "m"
    for s in stores:
        s.close()
    with psycopg.connect(postgres_url) as conn:
        assert conn.execute("SELECT count(*) FROM bondstudio_schema").fetchone() == (SCHEMA_VERSION,)


def test_newer_schema_is_refused(postgres_url):
    open_store(postgres_url).close()
    with psycopg.connect(postgres_url) as conn:
        conn.execute("INSERT INTO bondstudio_schema (version, applied_at) VALUES (99, 'later')")
    with pytest.raises(StoreError, match="newer") as err:
        open_store(postgres_url)
    assert err.value.field == "database_url"


def test_a_server_that_does_not_answer_is_unavailable_without_the_password(pg_cluster):
    with pytest.raises(Unavailable) as err:  # nothing listens on port 1
        open_store("postgresql://someone:s3cret@127.0.0.1:1/db")
    assert err.value.status == 503 and err.value.field == "database_url"
    assert "s3cret" not in err.value.message and "***" in err.value.message
    with pytest.raises(Unavailable) as err:  # a server that refuses this database
        open_store(pg_cluster.url("no_such_database"))
    assert "no_such_database" in err.value.message


def test_a_store_whose_server_stops_answers_unavailable(postgres_url):
    """Once open, a lost connection is a 503 naming the store, not a crash (here: the
    database's connections are closed by the server)."""
    s = open_store(postgres_url)
    try:
        s.create("m", {"k": 1})
        with psycopg.connect(postgres_url.rsplit("/", 1)[0] + "/postgres", autocommit=True) as admin:
            admin.execute(
                "SELECT pg_terminate_backend(pid) FROM pg_stat_activity WHERE datname = %s AND pid <> pg_backend_pid()",
                (postgres_url.rsplit("/", 1)[1],),
            )
        assert s.count() == 1  # the pool checks a connection before lending it: a new one is made
    finally:
        s.close()


def test_redacted():
    assert redacted("postgresql://u:pw@h:5432/d") == "postgresql://u:***@h:5432/d"
    assert redacted("postgresql://u@h/d") == "postgresql://u@h/d"
    assert "pw" not in redacted("postgres://u:pw@h/d?sslmode=require")


def test_a_save_stuck_behind_a_lock_is_stopped_by_the_statement_budget(postgres_url, monkeypatch):
    from bondstudio.store import postgres

    monkeypatch.setattr(postgres, "STATEMENT_TIMEOUT_MS", 300)
    s = open_store(postgres_url)
    try:
        m, _ = s.create("m", {"k": 1})
        with psycopg.connect(postgres_url) as other:  # another process holds the model's row
            other.execute("SELECT 1 FROM models WHERE id = %s FOR UPDATE", (m.id,))
            with pytest.raises(Unavailable) as err:
                s.save(m.id, {"k": 2})
            assert err.value.status == 503 and "0.3 s" in err.value.message
        assert s.get(m.id).revision == 1  # nothing was saved; with the lock gone, a save goes through
        assert s.save(m.id, {"k": 2})[1].number == 2
    finally:
        s.close()
