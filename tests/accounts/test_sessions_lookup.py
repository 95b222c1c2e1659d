"""The session lookup of every signed-in request (``accounts/sessions.py``) on both stores: it
reads in a read-only transaction (``store.tables.transaction(write=False)``), writes
``last_seen_at`` at most once a minute, still sees a revocation at once, and is not held up by
a writer holding the store's write lock."""

from __future__ import annotations

import threading
from contextlib import contextmanager
from datetime import UTC, datetime, timedelta

import pytest

from bondstudio.accounts import sessions as S
from bondstudio.accounts import users as U
from bondstudio.store import open_store

PASSWORD = "correct horse battery"


class CountingTables:
    """The store's tables, counting the transactions of each kind."""

    def __init__(self, tables):
        self.tables = tables
        self.dialect = tables.dialect
        self.writes = 0
        self.reads = 0

    @contextmanager
    def transaction(self, *, write: bool = True):
        if write:
            self.writes += 1
        else:
            self.reads += 1
        with self.tables.transaction(write=write) as tx:
            yield tx


@pytest.fixture
def store(store_url):
    store = open_store(store_url)
    U.migrate_accounts(store.tables)
    yield store
    store.close()


def test_lookups_write_at_most_once_a_minute_and_see_revocations_at_once(store):
    ann = U.create_user(store.tables, "ann@example.org", "Ann", PASSWORD, "teacher")
    t0 = datetime(2030, 1, 1, tzinfo=UTC)
    token, _ = S.start_session(store.tables, ann, now=t0)
    counting = CountingTables(store.tables)
    for second in range(0, 60, 5):  # twelve requests within the first minute: no write
        assert S.user_for_token(counting, token, now=t0 + timedelta(seconds=second)) == ann
    assert (counting.reads, counting.writes) == (12, 0)
    session = S.session_for_token(counting, token, now=t0 + timedelta(seconds=61))  # the minute is up
    assert session is not None and counting.writes == 1
    assert S.session_for_token(counting, token, now=t0 + timedelta(seconds=62)).last_seen_at == session.last_seen_at
    assert counting.writes == 1
    listed = S.list_sessions(counting, ann.id, now=t0 + timedelta(seconds=63))
    assert [s.id for s in listed] == [session.id] and counting.writes == 1
    # revoked: the very next lookup (within the minute, so nothing cached by a write) refuses it
    assert S.revoke_session(store.tables, session.id)
    assert S.user_for_token(counting, token, now=t0 + timedelta(seconds=64)) is None
    token2, _ = S.start_session(store.tables, ann, now=t0)
    assert S.user_for_token(counting, token2, now=t0 + timedelta(seconds=1)) == ann
    U.disable_user(store.tables, ann.id)
    assert S.user_for_token(counting, token2, now=t0 + timedelta(seconds=2)) is None


def test_a_lookup_does_not_wait_for_a_writer(store):
    """A writer holds the write lock (SQLite's BEGIN IMMEDIATE; a PostgreSQL row lock) until the
    lookup has answered: were the lookup a write transaction, it would wait for the writer,
    which waits for it (SQLite gives up with "database is locked" after its busy timeout)."""
    ann = U.create_user(store.tables, "ann@example.org", "Ann", PASSWORD, "teacher")
    token, _ = S.start_session(store.tables, ann)
    holding, looked_up = threading.Event(), threading.Event()
    failures: list[BaseException] = []

    def writer():
        try:
            with store.tables.transaction() as tx:
                tx.execute("UPDATE users SET name = ? WHERE id = ?", ("Ann B.", ann.id))
                holding.set()
                if not looked_up.wait(60):
                    failures.append(AssertionError("the lookup never answered"))
        except BaseException as exc:  # noqa: BLE001 (reported below)
            failures.append(exc)
            holding.set()

    thread = threading.Thread(target=writer)
    thread.start()
    assert holding.wait(60)
    try:
        user = S.user_for_token(store.tables, token)
        assert user is not None and user.name == "Ann"  # the state before the writer's commit
    finally:
        looked_up.set()
        thread.join(60)
    assert failures == []
    assert S.user_for_token(store.tables, token).name == "Ann B."


def test_a_read_transaction_refuses_writes_on_postgres(postgres_url):
    store = open_store(postgres_url)
    try:
        U.migrate_accounts(store.tables)
        with pytest.raises(Exception, match="read-only"):
            with store.tables.transaction(write=False) as tx:
                tx.execute("DELETE FROM sessions")
    finally:
        store.close()
