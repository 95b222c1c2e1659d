"""The repository layer of saved models: records, errors and the interface every store keeps.

A saved model is a name and a list of revisions. Every save adds a revision; none is ever
changed or removed by a later save. Deleting a model is soft: it goes to the trash, can be
restored, and only a purge of the trash (older than a set age) removes it for good.
"""

from __future__ import annotations

import hashlib
import json
from collections.abc import Sequence
from contextlib import AbstractContextManager
from dataclasses import dataclass
from datetime import UTC, datetime
from typing import Any, Literal, Protocol


class StoreError(Exception):
    """A store problem that is the caller's to fix (unknown model, stale revision...).

    ``status`` is the HTTP status the API answers it with.
    """

    code = "store-error"
    status = 400

    def __init__(self, message: str, *, field: str | None = None, hint: str | None = None):
        super().__init__(message)
        self.message = message
        self.field = field
        self.hint = hint


class NotFound(StoreError):
    code = "not-found"
    status = 404


class Deleted(StoreError):
    """The model is in the trash: it can be restored."""

    code = "model-deleted"
    status = 404


class Conflict(StoreError):
    """A save based on a revision that is no longer the latest."""

    code = "revision-conflict"
    status = 409


class Unavailable(StoreError):
    """The database server does not answer (down, restarting, every connection busy)."""

    code = "store-unavailable"
    status = 503


class StoreFull(StoreError):
    """The save does not fit: the disk is full, or the store is at its quota. Nothing was saved."""

    code = "store-full"
    status = 507


def now_text() -> str:
    """Now, as every store writes times: UTC, ISO 8601 to the microsecond (sorts as text)."""
    return datetime.now(UTC).strftime("%Y-%m-%dT%H:%M:%S.%fZ")


def encode_document(document: dict[str, Any]) -> tuple[str, int, str]:
    """A document as stored: its JSON text, the text's bytes in UTF-8 and their SHA-256.
    Not JSON (NaN, infinities, other objects): ValueError/TypeError, before anything is written."""
    text = json.dumps(document, ensure_ascii=False, separators=(",", ":"), allow_nan=False)
    raw = text.encode()
    return text, len(raw), hashlib.sha256(raw).hexdigest()


def owner_filter(deleted: bool, owner: str | None, unowned: bool) -> tuple[str, tuple[str, ...]]:
    """The ``WHERE`` of a listing (``?`` placeholders) and its parameters: the trash or not, and
    with ``owner`` only that account's models (``unowned``: and those of no one); None: all."""
    where = "deleted_at IS NOT NULL" if deleted else "deleted_at IS NULL"
    if owner is None:
        return where, ()
    return where + (" AND (owner_id = ? OR owner_id IS NULL)" if unowned else " AND owner_id = ?"), (owner,)


#: The largest revision number a store holds (a 64-bit signed integer in SQLite and PostgreSQL);
#: a bigger one cannot name a stored revision.
MAX_REVISION = 2**63 - 1


@dataclass(frozen=True)
class SavedModel:
    """A saved model as listed: no document, just what names it and how far it has come."""

    id: str
    name: str
    created_at: str
    updated_at: str
    revision: int  # number of the latest revision (the first is 1)
    deleted_at: str | None = None
    #: The account that created it (``User.id``); None for a model saved with accounts off.
    owner_id: str | None = None


@dataclass(frozen=True)
class Revision:
    """One saved state of a model. ``document`` is the model document as JSON data."""

    model_id: str
    number: int
    created_at: str
    message: str
    size: int
    sha256: str
    document: dict[str, Any] | None = None  # None in listings


Dialect = Literal["sqlite", "postgresql"]


class Transaction(Protocol):
    """One open transaction of :class:`Tables`: statements run in it, in order."""

    def execute(self, sql: str, params: Sequence[Any] = ()) -> int:
        """Run one statement; the number of rows it changed."""
        ...

    def one(self, sql: str, params: Sequence[Any] = ()) -> dict[str, Any] | None:
        """The first row of a query (None when there is none)."""
        ...

    def all(self, sql: str, params: Sequence[Any] = ()) -> list[dict[str, Any]]:
        """Every row of a query."""
        ...


class Tables(Protocol):
    """The store's database as plain SQL, for the tables beside the models (``store/tables.py``)."""

    dialect: Dialect

    def transaction(self, *, write: bool = True) -> AbstractContextManager[Transaction]:
        """One transaction; ``write=False``: one that only reads (SQLite ``BEGIN DEFERRED``,
        taking no write lock; PostgreSQL ``READ ONLY``)."""
        ...


class ModelStore(Protocol):
    """What the API needs of a store: SQLite (``store/sqlite.py``) or PostgreSQL (``store/postgres.py``)."""

    def create(
        self, name: str, document: dict[str, Any], message: str = "", *, owner: str | None = None
    ) -> tuple[SavedModel, Revision]: ...

    def save(
        self,
        model_id: str,
        document: dict[str, Any],
        message: str = "",
        *,
        name: str | None = None,
        base_revision: int | None = None,
    ) -> tuple[SavedModel, Revision]: ...

    def get(self, model_id: str, *, include_deleted: bool = False) -> SavedModel: ...

    def list(
        self,
        *,
        deleted: bool = False,
        limit: int | None = None,
        offset: int = 0,
        owner: str | None = None,
        unowned: bool = False,
    ) -> list[SavedModel]: ...

    def count(self, *, deleted: bool = False, owner: str | None = None, unowned: bool = False) -> int: ...

    def revisions(self, model_id: str) -> list[Revision]: ...

    def revision(self, model_id: str, number: int | None = None) -> Revision: ...

    def rename(self, model_id: str, name: str) -> SavedModel: ...

    def outlines(self, model_ids: list[str], max_items: int) -> dict[str, dict[str, Any]]: ...

    def delete(self, model_id: str) -> SavedModel: ...

    def restore(self, model_id: str) -> SavedModel: ...

    def purge_trash(self, older_than_days: float) -> int: ...

    def check(self, deep: bool = False) -> str: ...

    def used_bytes(self) -> int: ...

    def close(self) -> None: ...

    #: The same database as plain SQL, for the tables beside the models (``store/tables.py``).
    @property
    def tables(self) -> Tables: ...
