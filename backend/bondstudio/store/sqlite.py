"""The SQLite store: one file, WAL mode, each save one transaction.

Crash safety rests on SQLite itself: a save writes its revision and moves the model's head in
one ``BEGIN IMMEDIATE`` ... ``COMMIT``; with ``journal_mode=WAL`` and ``synchronous=FULL`` a
process killed at any point leaves every committed revision in place and the file readable
(an uncommitted save is simply not there). Revisions are only ever inserted, never updated.

A full disk (SQLite's "database or disk is full") and a save past the quota (``max_bytes``, the
bytes of every stored revision) are :class:`StoreFull`: the transaction is rolled back, nothing
is saved, the API answers 507.

One connection per thread (FastAPI runs plain ``def`` endpoints in a thread pool).
"""

from __future__ import annotations

import json
import secrets
import sqlite3
import threading
import time
from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import replace
from datetime import UTC, datetime, timedelta
from pathlib import Path
from typing import Any

from bondstudio.store.base import (
    MAX_REVISION,
    Conflict,
    Deleted,
    NotFound,
    Revision,
    SavedModel,
    StoreError,
    StoreFull,
    encode_document,
    now_text,
    owner_filter,
)
from bondstudio.store.tables import Dialect, Duplicate, Transaction

SCHEMA_VERSION = 2

_SCHEMA = """
CREATE TABLE IF NOT EXISTS models (
    id          TEXT PRIMARY KEY,
    name        TEXT NOT NULL,
    created_at  TEXT NOT NULL,
    updated_at  TEXT NOT NULL,
    head        INTEGER NOT NULL,
    deleted_at  TEXT
);
CREATE TABLE IF NOT EXISTS revisions (
    model_id    TEXT NOT NULL REFERENCES models(id) ON DELETE CASCADE,
    number      INTEGER NOT NULL,
    created_at  TEXT NOT NULL,
    message     TEXT NOT NULL DEFAULT '',
    size        INTEGER NOT NULL,
    sha256      TEXT NOT NULL,
    document    TEXT NOT NULL,
    PRIMARY KEY (model_id, number)
) WITHOUT ROWID;
CREATE INDEX IF NOT EXISTS models_updated ON models(updated_at);
CREATE INDEX IF NOT EXISTS revisions_size ON revisions(size);
"""

#: Each step takes the file from its index + 1 to the next version (``PRAGMA user_version``);
#: a new file gets :data:`_SCHEMA` (version 1's tables) and then every step.
#: 2: each model's owner (``owner_id``, the account that created it; NULL when saved with
#: accounts off), indexed for a user's listing.
_STEPS: tuple[tuple[str, ...], ...] = (
    (
        "ALTER TABLE models ADD COLUMN owner_id TEXT",
        "CREATE INDEX IF NOT EXISTS models_owner ON models(owner_id, updated_at)",
    ),
)


def path_from_url(url: str) -> Path:
    """The file of a ``sqlite:///path`` URL (``sqlite:////abs/path`` or ``sqlite:///rel/path``)."""
    if not url.startswith("sqlite:///"):
        raise StoreError(f"not a SQLite URL: {url!r}", field="database_url", hint="write sqlite:///path/to/file.sqlite")
    rest = url[len("sqlite:///") :]
    if not rest:
        raise StoreError("the SQLite URL names no file", field="database_url")
    return Path(rest if rest.startswith("/") else rest)


class SQLiteStore:
    """Saved models in one SQLite file (see the module docstring for the guarantees)."""

    def __init__(self, path: str | Path, *, save_pause: float = 0.0, max_bytes: int | None = None):
        """Open (and create if needed) the store at ``path``.

        ``max_bytes``: the quota, bytes of all stored revisions (trash included); None: none.
        ``save_pause`` is for crash tests only: seconds each save holds its transaction open
        after writing, so a test can kill the process in the middle of a save.
        """
        self.path = Path(path)
        self.path.parent.mkdir(parents=True, exist_ok=True)
        self.save_pause = save_pause
        self.max_bytes = max_bytes
        self._local = threading.local()
        self._all: list[sqlite3.Connection] = []
        self._lock = threading.Lock()
        self._migrate(self._conn())
        #: The same database as plain SQL, for the tables beside the models (``store/tables.py``).
        self.tables = SQLiteTables(self)

    def _migrate(self, conn: sqlite3.Connection) -> None:
        """Create the tables, or bring an older file's up to :data:`SCHEMA_VERSION` in place, in
        one transaction (two processes opening one file at once take turns)."""
        conn.execute("BEGIN IMMEDIATE")
        try:
            version = conn.execute("PRAGMA user_version").fetchone()[0]
            if version > SCHEMA_VERSION:
                raise StoreError(
                    f"{self.path}: database schema {version} is newer than this program ({SCHEMA_VERSION})",
                    hint="upgrade BondStudio, or point BONDSTUDIO_DATA at another folder",
                )
            for statement in _SCHEMA.split(";"):  # (executescript would commit the transaction)
                if statement.strip():
                    conn.execute(statement)
            for step in _STEPS[max(version, 1) - 1 :]:
                for statement in step:
                    conn.execute(statement)
            conn.execute(f"PRAGMA user_version = {SCHEMA_VERSION}")
            conn.execute("COMMIT")
        except BaseException:
            _rollback(conn)
            raise

    # -- connections ---------------------------------------------------------------------

    def _conn(self) -> sqlite3.Connection:
        conn = getattr(self._local, "conn", None)
        if conn is None:
            conn = sqlite3.connect(self.path, isolation_level=None, check_same_thread=False, timeout=30)
            conn.row_factory = sqlite3.Row
            conn.execute("PRAGMA journal_mode=WAL")
            conn.execute("PRAGMA synchronous=FULL")
            conn.execute("PRAGMA foreign_keys=ON")
            conn.execute("PRAGMA busy_timeout=30000")
            self._local.conn = conn
            with self._lock:
                self._all.append(conn)
        return conn

    @contextmanager
    def _write(self, begin: str = "BEGIN IMMEDIATE") -> Iterator[sqlite3.Connection]:
        """One write transaction; a full disk rolls it back and raises :class:`StoreFull`.
        ``begin="BEGIN DEFERRED"``: one that only reads (no write lock; one snapshot)."""
        conn = self._conn()
        try:
            conn.execute(begin)
            try:
                yield conn
                conn.execute("COMMIT")
            except BaseException:
                _rollback(conn)
                raise
        except sqlite3.OperationalError as exc:
            if _disk_full(exc):
                raise StoreFull(
                    "the disk of the store is full: nothing was saved",
                    field="model",
                    hint="ask whoever runs the server to free disk space, then save again",
                ) from None
            raise

    def close(self) -> None:
        """Close every connection this store opened."""
        with self._lock:
            for conn in self._all:
                try:
                    conn.close()
                except sqlite3.Error:
                    pass
            self._all.clear()
        self._local = threading.local()

    # -- reading -------------------------------------------------------------------------

    @staticmethod
    def _model(row: sqlite3.Row) -> SavedModel:
        return SavedModel(
            id=row["id"],
            name=row["name"],
            created_at=row["created_at"],
            updated_at=row["updated_at"],
            revision=row["head"],
            deleted_at=row["deleted_at"],
            owner_id=row["owner_id"],
        )

    @staticmethod
    def _revision(row: sqlite3.Row, with_document: bool) -> Revision:
        return Revision(
            model_id=row["model_id"],
            number=row["number"],
            created_at=row["created_at"],
            message=row["message"],
            size=row["size"],
            sha256=row["sha256"],
            document=json.loads(row["document"]) if with_document else None,
        )

    def _get(self, conn: sqlite3.Connection, model_id: str, include_deleted: bool) -> SavedModel:
        row = conn.execute("SELECT * FROM models WHERE id = ?", (model_id,)).fetchone()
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
        return self._get(self._conn(), model_id, include_deleted)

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
        ``limit`` of them (None: all) after skipping ``offset``. With ``owner``, only that
        account's (and, ``unowned``, those with no owner too); None: everyone's."""
        where, params = owner_filter(deleted, owner, unowned)
        rows = self._conn().execute(
            f"SELECT * FROM models WHERE {where} ORDER BY updated_at DESC, id LIMIT ? OFFSET ?",
            (*params, -1 if limit is None else limit, offset),
        )
        return [self._model(r) for r in rows]

    def count(self, *, deleted: bool = False, owner: str | None = None, unowned: bool = False) -> int:
        """How many models :meth:`list` lists in all."""
        where, params = owner_filter(deleted, owner, unowned)
        return self._conn().execute(f"SELECT count(*) FROM models WHERE {where}", params).fetchone()[0]

    def revisions(self, model_id: str) -> list[Revision]:
        """Every revision of a model, oldest first, without documents."""
        conn = self._conn()
        self._get(conn, model_id, include_deleted=True)
        rows = conn.execute(
            "SELECT model_id, number, created_at, message, size, sha256, '' AS document"
            " FROM revisions WHERE model_id = ? ORDER BY number",
            (model_id,),
        )
        return [self._revision(r, False) for r in rows]

    def revision(self, model_id: str, number: int | None = None) -> Revision:
        """One revision with its document (the latest when ``number`` is None)."""
        conn = self._conn()
        model = self._get(conn, model_id, include_deleted=True)
        n = model.revision if number is None else number
        row = (
            None
            if not 1 <= n <= MAX_REVISION
            else conn.execute("SELECT * FROM revisions WHERE model_id = ? AND number = ?", (model_id, n)).fetchone()
        )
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
        SQLite's JSON functions pick them out, so no whole document is decoded here."""
        if not model_ids:
            return {}
        marks = ",".join("?" * len(model_ids))
        rows = self._conn().execute(
            "SELECT m.id AS id, json_object("
            " 'elements', (SELECT json_group_array(json_object('id', json_extract(e.value, '$.id'),"
            "   'type', json_extract(e.value, '$.type')))"
            "   FROM (SELECT value FROM json_each(r.document, '$.elements') LIMIT ?) AS e),"
            " 'bonds', (SELECT json_group_array(json_object('from', json_extract(b.value, '$.from'),"
            "   'to', json_extract(b.value, '$.to')))"
            "   FROM (SELECT value FROM json_each(r.document, '$.bonds') LIMIT ?) AS b),"
            " 'layout', json_object('elements', json(coalesce(json_extract(r.document, '$.layout.elements'), '{}')))"
            ") AS outline"
            f" FROM models m JOIN revisions r ON r.model_id = m.id AND r.number = m.head WHERE m.id IN ({marks})",
            (max_items, max_items, *model_ids),
        )
        return {row["id"]: json.loads(row["outline"]) for row in rows}

    def check(self, deep: bool = False) -> str:
        """``"ok"`` when the store answers: one page read (``deep``: SQLite's integrity check,
        which reads every page: 0.5 s on an 800 MB file)."""
        conn = self._conn()
        if deep:
            return conn.execute("PRAGMA integrity_check").fetchone()[0]
        conn.execute("SELECT 1 FROM models LIMIT 1").fetchall()
        return "ok"

    def used_bytes(self, conn: sqlite3.Connection | None = None) -> int:
        """Bytes of all stored revisions (the quota's measure); read from the size index."""
        return int((conn or self._conn()).execute("SELECT total(size) FROM revisions").fetchone()[0])

    # -- writing -------------------------------------------------------------------------

    def _insert_revision(
        self, db: sqlite3.Connection, model_id: str, number: int, document: dict[str, Any], message: str, at: str
    ) -> Revision:
        text, size, digest = encode_document(document)
        self._check_quota(db, size)
        db.execute(
            "INSERT INTO revisions (model_id, number, created_at, message, size, sha256, document)"
            " VALUES (?, ?, ?, ?, ?, ?, ?)",
            (model_id, number, at, message, size, digest, text),
        )
        if self.save_pause:
            time.sleep(self.save_pause)
        return Revision(model_id, number, at, message, size, digest, document)

    def _check_quota(self, db: sqlite3.Connection, size: int) -> None:
        if self.max_bytes is None:
            return
        used = self.used_bytes(db)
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
        """Save a new model, owned by account ``owner`` (None: no one's, accounts off); its
        first revision is 1."""
        at = now_text()
        with self._write() as db:
            for _ in range(5):
                model_id = secrets.token_hex(8)
                if db.execute("SELECT 1 FROM models WHERE id = ?", (model_id,)).fetchone() is None:
                    break
            db.execute(
                "INSERT INTO models (id, name, created_at, updated_at, head, owner_id) VALUES (?, ?, ?, ?, 1, ?)",
                (model_id, name, at, at, owner),
            )
            rev = self._insert_revision(db, model_id, 1, document, message, at)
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
        with self._write() as db:
            model = self._get(db, model_id, include_deleted=False)
            if base_revision is not None and base_revision != model.revision:
                raise Conflict(
                    f"model {model_id!r} is at revision {model.revision}, not {base_revision}",
                    field="base_revision",
                    hint="open the latest revision, merge your changes and save again",
                )
            number = model.revision + 1
            rev = self._insert_revision(db, model_id, number, document, message, at)
            new_name = model.name if name is None else name
            db.execute(
                "UPDATE models SET head = ?, updated_at = ?, name = ? WHERE id = ?",
                (number, at, new_name, model_id),
            )
        return replace(model, name=new_name, updated_at=at, revision=number), rev

    def rename(self, model_id: str, name: str) -> SavedModel:
        """Give a model a new name. No revision is added: the name is the model's, not a
        revision's (opening any revision shows the model's name)."""
        with self._write() as db:
            model = self._get(db, model_id, include_deleted=False)
            db.execute("UPDATE models SET name = ? WHERE id = ?", (name, model_id))
        return replace(model, name=name)

    def delete(self, model_id: str) -> SavedModel:
        """Move a model to the trash (its revisions stay until the trash is purged)."""
        at = now_text()
        with self._write() as db:
            model = self._get(db, model_id, include_deleted=False)
            db.execute("UPDATE models SET deleted_at = ? WHERE id = ?", (at, model_id))
        return replace(model, deleted_at=at)

    def restore(self, model_id: str) -> SavedModel:
        """Take a model out of the trash."""
        with self._write() as db:
            model = self._get(db, model_id, include_deleted=True)
            db.execute("UPDATE models SET deleted_at = NULL WHERE id = ?", (model_id,))
        return replace(model, deleted_at=None)

    def purge_trash(self, older_than_days: float) -> int:
        """Remove for good the models deleted more than ``older_than_days`` ago; how many."""
        cutoff = (datetime.now(UTC) - timedelta(days=older_than_days)).strftime("%Y-%m-%dT%H:%M:%S.%fZ")
        with self._write() as db:
            cur = db.execute("DELETE FROM models WHERE deleted_at IS NOT NULL AND deleted_at < ?", (cutoff,))
            return cur.rowcount


def _rollback(conn: sqlite3.Connection) -> None:
    try:
        conn.execute("ROLLBACK")
    except sqlite3.Error:  # SQLite may have rolled back already (e.g. after SQLITE_FULL)
        pass


def _disk_full(exc: sqlite3.Error) -> bool:
    """Is this SQLite's "database or disk is full" (SQLITE_FULL, also when the WAL cannot grow)?"""
    return getattr(exc, "sqlite_errorcode", None) == sqlite3.SQLITE_FULL or "disk is full" in str(exc)


class _SQLiteTransaction:
    """A :class:`~bondstudio.store.tables.Transaction` on one SQLite connection."""

    def __init__(self, conn: sqlite3.Connection):
        self._conn = conn

    def _run(self, sql: str, params: Any) -> sqlite3.Cursor:
        try:
            return self._conn.execute(sql, tuple(params))
        except sqlite3.IntegrityError as exc:
            if "UNIQUE" in str(exc) or "PRIMARY KEY" in str(exc):
                raise Duplicate(f"already taken: {exc}") from None
            raise

    def execute(self, sql: str, params: Any = ()) -> int:
        return self._run(sql, params).rowcount

    def one(self, sql: str, params: Any = ()) -> dict[str, Any] | None:
        row = self._run(sql, params).fetchone()
        return dict(row) if row is not None else None

    def all(self, sql: str, params: Any = ()) -> list[dict[str, Any]]:
        return [dict(r) for r in self._run(sql, params).fetchall()]


class SQLiteTables:
    """The store's SQLite file as plain SQL (see ``bondstudio.store.tables``)."""

    dialect: Dialect = "sqlite"

    def __init__(self, store: SQLiteStore):
        self._store = store

    @contextmanager
    def transaction(self, *, write: bool = True) -> Iterator[Transaction]:
        begin = "BEGIN IMMEDIATE" if write else "BEGIN DEFERRED"
        with self._store._write(begin) as conn:  # noqa: SLF001 (the store's own transaction)
            yield _SQLiteTransaction(conn)
