"""Saved models: a small repository layer, SQLite (the embedded default) or PostgreSQL by URL.

Also the read-only model library (``ModelLibrary``: JSON documents in a folder).
"""

from __future__ import annotations

from bondstudio.store.base import (
    MAX_REVISION,
    Conflict,
    Deleted,
    ModelStore,
    NotFound,
    Revision,
    SavedModel,
    StoreError,
    StoreFull,
    Unavailable,
)
from bondstudio.store.sqlite import SQLiteStore, path_from_url


def open_store(url: str, *, save_pause: float = 0.0, max_bytes: int | None = None) -> ModelStore:
    """Open the store named by ``url``: ``sqlite:///path/file.sqlite`` or
    ``postgresql://user:password@host:5432/database`` (``postgres://`` too).

    ``max_bytes`` is the quota (None: none) and ``save_pause`` for crash tests; see ``SQLiteStore``.
    """
    if url.startswith("sqlite:///"):
        return SQLiteStore(path_from_url(url), save_pause=save_pause, max_bytes=max_bytes)
    if url.startswith(("postgresql://", "postgres://")):
        from bondstudio.store.postgres import PostgresStore  # psycopg is loaded only for PostgreSQL

        return PostgresStore(url, save_pause=save_pause, max_bytes=max_bytes)
    scheme = url.split(":", 1)[0] if ":" in url else url[:20]
    raise StoreError(
        f"no store for {scheme!r} URLs",
        field="database_url",
        hint="use sqlite:///path/to/file.sqlite or postgresql://user:password@host:5432/database",
    )


__all__ = [
    "MAX_REVISION",
    "Conflict",
    "Deleted",
    "ModelStore",
    "NotFound",
    "Revision",
    "SQLiteStore",
    "SavedModel",
    "StoreError",
    "StoreFull",
    "Unavailable",
    "open_store",
    "path_from_url",
]
