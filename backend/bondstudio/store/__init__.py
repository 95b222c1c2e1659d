"""Saved models: a small repository layer, SQLite now, other databases by URL later.

Also the read-only model library (``ModelLibrary``: JSON documents in a folder).
"""

from __future__ import annotations

from bondstudio.store.base import (
    Conflict,
    Deleted,
    ModelStore,
    NotFound,
    Revision,
    SavedModel,
    StoreError,
    StoreFull,
)
from bondstudio.store.sqlite import SQLiteStore, path_from_url


def open_store(url: str, *, save_pause: float = 0.0, max_bytes: int | None = None) -> ModelStore:
    """Open the store named by ``url``: ``sqlite:///path/file.sqlite`` (PostgreSQL later).

    ``max_bytes`` is the quota (None: none) and ``save_pause`` for crash tests; see ``SQLiteStore``.
    """
    if url.startswith("sqlite:///"):
        return SQLiteStore(path_from_url(url), save_pause=save_pause, max_bytes=max_bytes)
    scheme = url.split(":", 1)[0]
    raise StoreError(
        f"no store for {scheme!r} URLs yet",
        field="database_url",
        hint="use sqlite:///path/to/file.sqlite (PostgreSQL is planned)",
    )


__all__ = [
    "Conflict",
    "Deleted",
    "ModelStore",
    "NotFound",
    "Revision",
    "SQLiteStore",
    "SavedModel",
    "StoreError",
    "StoreFull",
    "open_store",
    "path_from_url",
]
