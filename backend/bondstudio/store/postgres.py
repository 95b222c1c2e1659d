"""The PostgreSQL store: the same saved models as :class:`~bondstudio.store.sqlite.SQLiteStore`,
in a database server that several service processes can share (``postgresql://`` URLs).

Every operation is one transaction on a connection from a pool (psycopg 3, ``psycopg_pool``).
A save locks its model's row (``SELECT ... FOR UPDATE``): two saves of one model take turns, the
second sees the first's revision, so revisions are numbered without gaps and a save on a stale
``base_revision`` is a :class:`Conflict`; the primary key ``(model_id, number)`` backs this up.
Revisions are only ever inserted. A save commits before it is acknowledged, so a service process
killed at any point loses no acknowledged save (an uncommitted one is rolled back by the server).

The quota (``max_bytes``) is kept exactly as SQLite keeps it: saves check it one at a time
(a transaction-level advisory lock), so two saves cannot both fit in the last free bytes.

The schema is versioned: ``bondstudio_schema`` has a row per applied migration, and opening a
store applies the missing ones in one transaction under an advisory lock (processes that start
together do not race; opening again changes nothing). A database of a newer schema is refused.

Budgets: a connection is waited for at most ``POOL_TIMEOUT`` seconds, a statement runs at most
``STATEMENT_TIMEOUT_MS``; a server that does not answer is :class:`Unavailable` (503).
"""

from __future__ import annotations

import json
import secrets
import time
from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import replace
from datetime import UTC, datetime, timedelta
from typing import Any, LiteralString
from urllib.parse import urlsplit, urlunsplit

import psycopg
import psycopg_pool
from psycopg import errors as pg_errors
from psycopg.conninfo import make_conninfo
from psycopg.rows import dict_row

from bondstudio.store.base import (
    MAX_REVISION,
    Conflict,
    Deleted,
    NotFound,
    Revision,
    SavedModel,
    StoreError,
    StoreFull,
    Unavailable,
    encode_document,
    now_text,
    owner_filter,
)
from bondstudio.store.tables import Dialect, Duplicate, Transaction, postgres_sql

SCHEMA_VERSION = 2

#: Each migration takes the schema from its index to the next version (idempotent statements).
#: Text columns that are sorted or compared (ids, times) use the "C" collation: byte order,
#: whatever the database's locale. Names and messages are user text, which may hold NUL
#: characters that PostgreSQL's text cannot: they are kept as their UTF-8 bytes (``bytea``).
MIGRATIONS: tuple[LiteralString, ...] = (
    """
    CREATE TABLE IF NOT EXISTS models (
        id          TEXT COLLATE "C" PRIMARY KEY,
        name        BYTEA NOT NULL,
        created_at  TEXT COLLATE "C" NOT NULL,
        updated_at  TEXT COLLATE "C" NOT NULL,
        head        BIGINT NOT NULL,
        deleted_at  TEXT COLLATE "C"
    );
    CREATE TABLE IF NOT EXISTS revisions (
        model_id    TEXT COLLATE "C" NOT NULL REFERENCES models(id) ON DELETE CASCADE,
        number      BIGINT NOT NULL,
        created_at  TEXT COLLATE "C" NOT NULL,
        message     BYTEA NOT NULL DEFAULT '',
        size        BIGINT NOT NULL,
        sha256      TEXT NOT NULL,
        document    TEXT NOT NULL,
        PRIMARY KEY (model_id, number)
    );
    CREATE INDEX IF NOT EXISTS models_updated ON models(updated_at);
    CREATE INDEX IF NOT EXISTS revisions_size ON revisions(size);
    """,
    # 2: each model's owner (the account that created it; NULL when saved with accounts off).
    """
    ALTER TABLE models ADD COLUMN IF NOT EXISTS owner_id TEXT COLLATE "C";
    CREATE INDEX IF NOT EXISTS models_owner ON models(owner_id, updated_at);
    """,
)

#: Advisory lock keys (any two 64-bit numbers no other program of the database uses).
_SCHEMA_LOCK = 0x626F6E6473636800  # "bondsch\0"
_QUOTA_LOCK = 0x626F6E6471756F00  # "bondquo\0"

POOL_MIN = 1
POOL_MAX = 8
#: Seconds an operation waits for a free connection of the pool, then 503.
POOL_TIMEOUT = 30.0
#: Milliseconds one statement may run (waiting for a row lock included), then 503.
STATEMENT_TIMEOUT_MS = 30_000
CONNECT_TIMEOUT_S = 10
#: Seconds the shallow health check waits for a connection (it runs on the event loop).
HEALTH_TIMEOUT = 2.0


def is_postgres_url(url: str) -> bool:
    return url.startswith(("postgresql://", "postgres://"))


def redacted(url: str) -> str:
    """The URL without its password (for messages and logs)."""
    parts = urlsplit(url)
    if parts.password is None:
        return url
    host = parts.hostname or ""
    if parts.port:
        host += f":{parts.port}"
    return urlunsplit(parts._replace(netloc=f"{parts.username or ''}:***@{host}"))


def _unavailable(url: str) -> Unavailable:
    return Unavailable(
        f"the PostgreSQL server of the store ({redacted(url)}) does not answer",
        field="database_url",
        hint="try again shortly; if it lasts, ask whoever runs the server to check the database",
    )


def _no_nul(text: str | None) -> str | None:
    """PostgreSQL's text holds no NUL character (and no account id has one)."""
    return None if text is None else text.replace("\x00", "\ufffd")


def _configure(conn: psycopg.Connection) -> None:
    conn.execute("SELECT set_config('statement_timeout', %s, false)", (str(STATEMENT_TIMEOUT_MS),))
    conn.commit()


class PostgresStore:
    """Saved models in a PostgreSQL database (see the module docstring for the guarantees)."""

    def __init__(self, url: str, *, save_pause: float = 0.0, max_bytes: int | None = None):
        """Connect to ``url`` (``postgresql://user:password@host:port/database``) and bring the
        schema up to date. ``max_bytes`` and ``save_pause`` as for ``SQLiteStore``."""
        if not is_postgres_url(url):
            raise StoreError(
                f"not a PostgreSQL URL: {redacted(url)!r}",
                field="database_url",
                hint="write postgresql://user:password@host:5432/database",
            )
        self.url = url
        self.save_pause = save_pause
        self.max_bytes = max_bytes
        #: The same database as plain SQL, for the tables beside the models (``store/tables.py``).
        self.tables = PostgresTables(self)
        try:
            conninfo = make_conninfo(url, connect_timeout=CONNECT_TIMEOUT_S)
        except psycopg.ProgrammingError as exc:
            raise StoreError(
                f"the PostgreSQL URL {redacted(url)!r} cannot be read: {exc}".replace(url, redacted(url)),
                field="database_url",
                hint="write postgresql://user:password@host:5432/database",
            ) from None
        try:  # once by hand, so that a wrong address or password is told at once, with its reason
            psycopg.connect(conninfo).close()
        except psycopg.OperationalError as exc:
            reason = str(exc).strip().splitlines()[0] if str(exc).strip() else type(exc).__name__
            raise Unavailable(
                f"cannot connect to the PostgreSQL store {redacted(url)}: {reason}",
                field="database_url",
                hint="check BONDSTUDIO_DATABASE_URL (host, port, user, password, database) and that the server runs",
            ) from None
        self._pool = psycopg_pool.ConnectionPool(
            conninfo,
            min_size=POOL_MIN,
            max_size=POOL_MAX,
            timeout=POOL_TIMEOUT,
            configure=_configure,
            check=psycopg_pool.ConnectionPool.check_connection,
            open=False,
            name="bondstudio-store",
        )
        try:
            try:
                self._pool.open(wait=True, timeout=CONNECT_TIMEOUT_S + 5)
            except psycopg_pool.PoolTimeout:
                raise _unavailable(url) from None
            self._migrate()
        except BaseException:
            self._pool.close()
            raise

    # -- connections ---------------------------------------------------------------------

    @contextmanager
    def _tx(self, timeout: float | None = None) -> Iterator[psycopg.Cursor[dict[str, Any]]]:
        """One transaction: committed when the block ends, rolled back when it raises. A full
        disk is :class:`StoreFull`, a server that does not answer :class:`Unavailable` (after
        ``timeout`` seconds of waiting for a connection: ``POOL_TIMEOUT`` when None)."""
        try:
            with self._pool.connection(timeout=timeout) as conn:
                with conn.cursor(row_factory=dict_row) as cur:
                    yield cur
        except pg_errors.DiskFull:
            raise StoreFull(
                "the disk of the store's database is full: nothing was saved",
                field="model",
                hint="ask whoever runs the server to free disk space, then save again",
            ) from None
        except pg_errors.QueryCanceled:  # statement_timeout: a stuck lock or an overloaded server
            raise Unavailable(
                f"the store's database took more than {STATEMENT_TIMEOUT_MS / 1000:g} s to answer: nothing was changed",
                field="database_url",
                hint="try again shortly; if it lasts, ask whoever runs the server to check the database",
            ) from None
        except (psycopg_pool.PoolTimeout, psycopg.OperationalError):
            raise _unavailable(self.url) from None

    def _migrate(self) -> None:
        with self._tx() as cur:
            cur.execute("SELECT pg_advisory_xact_lock(%s)", (_SCHEMA_LOCK,))
            cur.execute(
                "CREATE TABLE IF NOT EXISTS bondstudio_schema ( version INTEGER PRIMARY KEY, applied_at TEXT NOT NULL)"
            )
            cur.execute("SELECT coalesce(max(version), 0) AS v FROM bondstudio_schema")
            row = cur.fetchone()
            version = int(row["v"]) if row else 0
            if version > SCHEMA_VERSION:
                raise StoreError(
                    f"{redacted(self.url)}: database schema {version} is newer than this program ({SCHEMA_VERSION})",
                    field="database_url",
                    hint="upgrade BondStudio, or point BONDSTUDIO_DATABASE_URL at another database",
                )
            for number in range(version, SCHEMA_VERSION):
                cur.execute(MIGRATIONS[number])
                cur.execute(
                    "INSERT INTO bondstudio_schema (version, applied_at) VALUES (%s, %s)", (number + 1, now_text())
                )

    def schema_version(self) -> int:
        """The version the database's schema is at."""
        with self._tx() as cur:
            cur.execute("SELECT coalesce(max(version), 0) AS v FROM bondstudio_schema")
            row = cur.fetchone()
            return int(row["v"]) if row else 0

    def close(self) -> None:
        """Close the pool and its connections."""
        self._pool.close()

    # -- reading -------------------------------------------------------------------------

    @staticmethod
    def _model(row: dict[str, Any]) -> SavedModel:
        return SavedModel(
            id=row["id"],
            name=bytes(row["name"]).decode(),
            created_at=row["created_at"],
            updated_at=row["updated_at"],
            revision=int(row["head"]),
            deleted_at=row["deleted_at"],
            owner_id=row["owner_id"],
        )

    @staticmethod
    def _revision(row: dict[str, Any], with_document: bool) -> Revision:
        return Revision(
            model_id=row["model_id"],
            number=int(row["number"]),
            created_at=row["created_at"],
            message=bytes(row["message"]).decode(),
            size=int(row["size"]),
            sha256=row["sha256"],
            document=json.loads(row["document"]) if with_document else None,
        )

    def _get(
        self, cur: psycopg.Cursor[dict[str, Any]], model_id: str, include_deleted: bool, lock: bool = False
    ) -> SavedModel:
        if "\x00" in model_id:  # no id holds one (and PostgreSQL text cannot)
            model_id = model_id.replace("\x00", "\ufffd")
        cur.execute(
            "SELECT * FROM models WHERE id = %s FOR UPDATE" if lock else "SELECT * FROM models WHERE id = %s",
            (model_id,),
        )
        row = cur.fetchone()
        if row is None:
            raise NotFound(
                f"no saved model {model_id!r}", field="model_id", hint="list the saved models with GET /api/models"
            )
        model = self._model(row)
        if model.deleted_at and not include_deleted:
            raise Deleted(
                f"model {model_id!r} is in the trash",
                field="model_id",
                hint=f"restore it with POST /api/models/{model_id}/restore",
            )
        return model

    def get(self, model_id: str, *, include_deleted: bool = False) -> SavedModel:
        """The saved model ``model_id``; raises NotFound, or Deleted when it is in the trash."""
        with self._tx() as cur:
            return self._get(cur, model_id, include_deleted)

    def list(
        self,
        *,
        deleted: bool = False,
        limit: int | None = None,
        offset: int = 0,
        owner: str | None = None,
        unowned: bool = False,
    ) -> list[SavedModel]:
        """Saved models, latest change first: those not deleted, or (``deleted``) the trash;
        ``limit`` of them (None: all) after skipping ``offset``; ``owner`` and ``unowned`` as
        for ``SQLiteStore.list``."""
        where, params = owner_filter(deleted, _no_nul(owner), unowned)
        with self._tx() as cur:
            cur.execute(
                postgres_sql(f"SELECT * FROM models WHERE {where} ORDER BY updated_at DESC, id LIMIT ? OFFSET ?"),  # pyright: ignore[reportArgumentType]
                (*params, limit, offset),
            )
            return [self._model(r) for r in cur.fetchall()]

    def count(self, *, deleted: bool = False, owner: str | None = None, unowned: bool = False) -> int:
        """How many models :meth:`list` lists in all."""
        where, params = owner_filter(deleted, _no_nul(owner), unowned)
        with self._tx() as cur:
            cur.execute(postgres_sql(f"SELECT count(*) AS n FROM models WHERE {where}"), params)  # pyright: ignore[reportArgumentType]
            row = cur.fetchone()
            return int(row["n"]) if row else 0

    def revisions(self, model_id: str) -> list[Revision]:
        """Every revision of a model, oldest first, without documents."""
        with self._tx() as cur:
            self._get(cur, model_id, include_deleted=True)
            cur.execute(
                "SELECT model_id, number, created_at, message, size, sha256"
                " FROM revisions WHERE model_id = %s ORDER BY number",
                (model_id,),
            )
            return [self._revision(r, False) for r in cur.fetchall()]

    def revision(self, model_id: str, number: int | None = None) -> Revision:
        """One revision with its document (the latest when ``number`` is None)."""
        with self._tx() as cur:
            model = self._get(cur, model_id, include_deleted=True)
            n = model.revision if number is None else number
            row = None
            if 1 <= n <= MAX_REVISION:
                cur.execute("SELECT * FROM revisions WHERE model_id = %s AND number = %s", (model_id, n))
                row = cur.fetchone()
        if row is None:
            raise NotFound(
                f"model {model_id!r} has no revision {n}",
                field="revision",
                hint=f"its revisions are 1 to {model.revision}",
            )
        return self._revision(row, True)

    def outlines(self, model_ids: list[str], max_items: int) -> dict[str, dict[str, Any]]:
        """Of each model's latest revision, the parts a sketch reads, as a small document: the
        first ``max_items`` elements (id, type) and bonds (from, to), and the layout's positions.
        The server's JSON functions pick them out (``json``, not ``jsonb``: the values come back
        as written), so no whole document travels or is decoded here."""
        if not model_ids:
            return {}
        with self._tx() as cur:
            cur.execute(
                "SELECT m.id AS id, json_build_object("
                " 'elements', coalesce((SELECT json_agg(json_build_object('id', e.v -> 'id', 'type', e.v -> 'type')"
                "   ORDER BY e.i) FROM (SELECT v, i FROM json_array_elements("
                "     CASE WHEN json_typeof(d.j -> 'elements') = 'array' THEN d.j -> 'elements' ELSE '[]' END)"
                "     WITH ORDINALITY AS x(v, i) ORDER BY i LIMIT %s) AS e), '[]'),"
                " 'bonds', coalesce((SELECT json_agg(json_build_object('from', b.v -> 'from', 'to', b.v -> 'to')"
                "   ORDER BY b.i) FROM (SELECT v, i FROM json_array_elements("
                "     CASE WHEN json_typeof(d.j -> 'bonds') = 'array' THEN d.j -> 'bonds' ELSE '[]' END)"
                "     WITH ORDINALITY AS x(v, i) ORDER BY i LIMIT %s) AS b), '[]'),"
                " 'layout', json_build_object('elements',"
                "   CASE WHEN coalesce(json_typeof(d.j -> 'layout' -> 'elements'), 'null') = 'null' THEN '{}'::json"
                "   ELSE d.j -> 'layout' -> 'elements' END)"
                ")::text AS outline"
                " FROM models m JOIN revisions r ON r.model_id = m.id AND r.number = m.head"
                " CROSS JOIN LATERAL (SELECT r.document::json AS j) AS d"
                " WHERE m.id = ANY(%s)",
                (max_items, max_items, list(model_ids)),
            )
            return {row["id"]: json.loads(row["outline"]) for row in cur.fetchall()}

    def check(self, deep: bool = False) -> str:
        """``"ok"`` when the store answers: one row read (``deep``: also the schema's version and
        every model's head revision is there). The shallow check is the health check's, which
        runs on the event loop: it waits at most ``HEALTH_TIMEOUT`` seconds for a connection."""
        with self._tx(None if deep else HEALTH_TIMEOUT) as cur:
            cur.execute("SELECT 1 FROM models LIMIT 1")
            cur.fetchall()
            if not deep:
                return "ok"
            cur.execute("SELECT coalesce(max(version), 0) AS v FROM bondstudio_schema")
            row = cur.fetchone()
            if row is None or int(row["v"]) != SCHEMA_VERSION:
                return f"the schema is at version {row and row['v']}, not {SCHEMA_VERSION}"
            cur.execute(
                "SELECT count(*) AS n FROM models m"
                " WHERE NOT EXISTS (SELECT 1 FROM revisions r WHERE r.model_id = m.id AND r.number = m.head)"
            )
            row = cur.fetchone()
            missing = int(row["n"]) if row else 0
            return "ok" if missing == 0 else f"{missing} model(s) miss their latest revision"

    def used_bytes(self, cur: psycopg.Cursor[dict[str, Any]] | None = None) -> int:
        """Bytes of all stored revisions (the quota's measure)."""
        if cur is None:
            with self._tx() as c:
                return self.used_bytes(c)
        cur.execute("SELECT coalesce(sum(size), 0) AS n FROM revisions")
        row = cur.fetchone()
        return int(row["n"]) if row else 0

    # -- writing -------------------------------------------------------------------------

    def _insert_revision(
        self,
        cur: psycopg.Cursor[dict[str, Any]],
        model_id: str,
        number: int,
        document: dict[str, Any],
        message: str,
        at: str,
    ) -> Revision:
        text, size, digest = encode_document(document)
        self._check_quota(cur, size)
        cur.execute(
            "INSERT INTO revisions (model_id, number, created_at, message, size, sha256, document)"
            " VALUES (%s, %s, %s, %s, %s, %s, %s)",
            (model_id, number, at, message.encode(), size, digest, text),
        )
        if self.save_pause:
            time.sleep(self.save_pause)
        return Revision(model_id, number, at, message, size, digest, document)

    def _check_quota(self, cur: psycopg.Cursor[dict[str, Any]], size: int) -> None:
        if self.max_bytes is None:
            return
        cur.execute("SELECT pg_advisory_xact_lock(%s)", (_QUOTA_LOCK,))  # one quota check at a time
        used = self.used_bytes(cur)
        if used + size > self.max_bytes:
            raise StoreFull(
                f"the store is at its quota: {used} of {self.max_bytes} bytes are used and this "
                f"revision needs {size} more (BONDSTUDIO_MAX_STORE_BYTES)",
                field="model",
                hint="delete models you no longer need (the trash is emptied after "
                "BONDSTUDIO_TRASH_DAYS), or ask whoever runs the server to raise the quota",
            )

    def create(
        self, name: str, document: dict[str, Any], message: str = "", *, owner: str | None = None
    ) -> tuple[SavedModel, Revision]:
        """Save a new model, owned by account ``owner`` (None: no one's); its first revision is 1."""
        at = now_text()
        with self._tx() as cur:
            model_id = ""
            for _ in range(5):
                model_id = secrets.token_hex(8)
                cur.execute(
                    "INSERT INTO models (id, name, created_at, updated_at, head, owner_id) VALUES (%s, %s, %s, %s, 1, %s)"
                    " ON CONFLICT (id) DO NOTHING",
                    (model_id, name.encode(), at, at, _no_nul(owner)),
                )
                if cur.rowcount == 1:
                    break
            else:  # pragma: no cover - five 64-bit collisions in a row
                raise StoreError("could not choose a new model id", field="model")
            rev = self._insert_revision(cur, model_id, 1, document, message, at)
        return SavedModel(model_id, name, at, at, 1, owner_id=owner), rev

    def save(
        self,
        model_id: str,
        document: dict[str, Any],
        message: str = "",
        *,
        name: str | None = None,
        base_revision: int | None = None,
    ) -> tuple[SavedModel, Revision]:
        """Save a new revision of ``model_id`` (and rename it when ``name`` is given).

        With ``base_revision``, refuse (Conflict) when someone saved after that revision.
        """
        at = now_text()
        with self._tx() as cur:
            model = self._get(cur, model_id, include_deleted=False, lock=True)
            if base_revision is not None and base_revision != model.revision:
                raise Conflict(
                    f"model {model_id!r} is at revision {model.revision}, not {base_revision}",
                    field="base_revision",
                    hint="open the latest revision, merge your changes and save again",
                )
            number = model.revision + 1
            rev = self._insert_revision(cur, model_id, number, document, message, at)
            new_name = model.name if name is None else name
            cur.execute(
                "UPDATE models SET head = %s, updated_at = %s, name = %s WHERE id = %s",
                (number, at, new_name.encode(), model_id),
            )
        return replace(model, name=new_name, updated_at=at, revision=number), rev

    def rename(self, model_id: str, name: str) -> SavedModel:
        """Give a model a new name. No revision is added (see ``SQLiteStore.rename``)."""
        with self._tx() as cur:
            model = self._get(cur, model_id, include_deleted=False, lock=True)
            cur.execute("UPDATE models SET name = %s WHERE id = %s", (name.encode(), model_id))
        return replace(model, name=name)

    def delete(self, model_id: str) -> SavedModel:
        """Move a model to the trash (its revisions stay until the trash is purged)."""
        at = now_text()
        with self._tx() as cur:
            model = self._get(cur, model_id, include_deleted=False, lock=True)
            cur.execute("UPDATE models SET deleted_at = %s WHERE id = %s", (at, model_id))
        return replace(model, deleted_at=at)

    def restore(self, model_id: str) -> SavedModel:
        """Take a model out of the trash."""
        with self._tx() as cur:
            model = self._get(cur, model_id, include_deleted=True, lock=True)
            cur.execute("UPDATE models SET deleted_at = NULL WHERE id = %s", (model_id,))
        return replace(model, deleted_at=None)

    def purge_trash(self, older_than_days: float) -> int:
        """Remove for good the models deleted more than ``older_than_days`` ago; how many."""
        cutoff = (datetime.now(UTC) - timedelta(days=older_than_days)).strftime("%Y-%m-%dT%H:%M:%S.%fZ")
        with self._tx() as cur:
            cur.execute("DELETE FROM models WHERE deleted_at IS NOT NULL AND deleted_at < %s", (cutoff,))
            return cur.rowcount


class _PostgresTransaction:
    """A :class:`~bondstudio.store.tables.Transaction` on one pooled connection's cursor."""

    def __init__(self, cur: psycopg.Cursor[dict[str, Any]]):
        self._cur = cur

    def _run(self, sql: str, params: Any) -> psycopg.Cursor[dict[str, Any]]:
        try:
            self._cur.execute(postgres_sql(sql), tuple(params))  # pyright: ignore[reportArgumentType]
        except pg_errors.UniqueViolation as exc:
            raise Duplicate(f"already taken: {exc.diag.message_detail or exc}") from None
        return self._cur

    def execute(self, sql: str, params: Any = ()) -> int:
        return self._run(sql, params).rowcount

    def one(self, sql: str, params: Any = ()) -> dict[str, Any] | None:
        cur = self._run(sql, params)
        return cur.fetchone() if cur.description is not None else None

    def all(self, sql: str, params: Any = ()) -> list[dict[str, Any]]:
        cur = self._run(sql, params)
        return cur.fetchall() if cur.description is not None else []


class PostgresTables:
    """The store's PostgreSQL database as plain SQL (see ``bondstudio.store.tables``)."""

    dialect: Dialect = "postgresql"

    def __init__(self, store: PostgresStore):
        self._store = store

    @contextmanager
    def transaction(self, *, write: bool = True) -> Iterator[Transaction]:
        with self._store._tx() as cur:  # noqa: SLF001 (the store's own transaction and its errors)
            if not write:
                cur.execute("SET TRANSACTION READ ONLY")
            yield _PostgresTransaction(cur)
