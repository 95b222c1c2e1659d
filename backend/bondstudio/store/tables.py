"""Tables beside the saved models, in the same database: one SQL text for SQLite and PostgreSQL.

The accounts (users, sessions, share links, classes, submissions: ``bondstudio.accounts``) keep
their rows in the store's own database, so that one backup, one PostgreSQL server and one
migration story hold everything. Each store gives its :class:`Tables` as ``store.tables``:

    with store.tables.transaction() as tx:
        tx.execute("INSERT INTO users (id, email) VALUES (?, ?)", (user_id, email))
        row = tx.one("SELECT id, email FROM users WHERE email = ?", (email,))

SQL is written once, in the subset both databases read: ``?`` placeholders (turned into
PostgreSQL's ``%s`` here; never write a literal ``?`` or ``%`` in the text, pass values as
parameters), the types ``TEXT``, ``BIGINT`` and ``DOUBLE PRECISION``, booleans as ``BIGINT``
0/1, times as text (:func:`~bondstudio.store.base.now_text`, which sorts), ``ON CONFLICT``,
``RETURNING``. Rows come back as dicts.

A transaction commits when its block ends and rolls back when it raises. In SQLite a
transaction is ``BEGIN IMMEDIATE`` (one writer at a time; reads inside it see one state); in
PostgreSQL it is the default read-committed transaction of one pooled connection. One that only
reads, ``transaction(write=False)`` (a session lookup on every request), is SQLite's ``BEGIN
DEFERRED`` (no write lock: readers never queue behind a writer in WAL mode) and PostgreSQL's
``READ ONLY``: write nothing in it (PostgreSQL refuses the write; SQLite would take the
write lock late, and may have to give up with "database is locked"). A unique key
broken is :class:`Duplicate` in both; a full disk :class:`StoreFull`; a server that does not
answer :class:`Unavailable`.

Each part of the program that owns tables migrates them with :func:`migrate`: a list of steps,
each a list of statements; ``bondstudio_features`` records how many steps of each part a
database has had, so a step runs once, and a database newer than the program is refused.
"""

from __future__ import annotations

from collections.abc import Sequence

from bondstudio.store.base import Dialect, StoreError, Tables, Transaction, now_text


class Duplicate(StoreError):
    """A row whose unique key (an e-mail, a join code...) is already taken."""

    code = "duplicate"
    status = 409


FEATURES_TABLE = """CREATE TABLE IF NOT EXISTS bondstudio_features (
    feature     TEXT PRIMARY KEY,
    version     BIGINT NOT NULL,
    applied_at  TEXT NOT NULL
)"""


def migrate(tables: Tables, feature: str, steps: Sequence[Sequence[str]]) -> int:
    """Bring ``feature``'s tables up to ``len(steps)``: run each step not yet run, in order, in
    one transaction with the record of it. The version reached; a database at a later version
    than ``steps`` knows is refused (a newer program wrote it)."""
    with tables.transaction() as tx:
        if tables.dialect == "postgresql":
            # Processes starting at once migrate one after the other, the table of versions
            # included: PostgreSQL's CREATE TABLE IF NOT EXISTS is not safe against itself (two
            # at once: a unique violation on pg_type). SQLite's BEGIN IMMEDIATE already serialises.
            tx.one("SELECT pg_advisory_xact_lock(hashtext(?))", ("bondstudio_features",))
        tx.execute(FEATURES_TABLE)
        row = tx.one("SELECT version FROM bondstudio_features WHERE feature = ?", (feature,))
        version = int(row["version"]) if row else 0
        if version > len(steps):
            raise StoreError(
                f"the database's {feature} tables are at version {version}, newer than this program ({len(steps)})",
                field="database_url",
                hint="upgrade BondStudio, or point it at another database",
            )
        for step in steps[version:]:
            for statement in step:
                tx.execute(statement)
        if len(steps) > version:
            tx.execute(
                "INSERT INTO bondstudio_features (feature, version, applied_at) VALUES (?, ?, ?) "
                "ON CONFLICT (feature) DO UPDATE SET version = excluded.version, applied_at = excluded.applied_at",
                (feature, len(steps), now_text()),
            )
        return len(steps)


def postgres_sql(sql: str) -> str:
    """``?`` placeholders as psycopg's ``%s`` (and a ``%`` as ``%%``, which psycopg reads as one)."""
    return sql.replace("%", "%%").replace("?", "%s")


__all__ = ["Dialect", "Duplicate", "Tables", "Transaction", "migrate", "postgres_sql"]
