"""Share links as capabilities: whoever holds one may read one saved model, nothing more.

A link is a random token (32 bytes, URL-safe) shown once, when it is made; the ``shares`` table
keeps only its SHA-256, so a copy of the database opens no model. A link reads the model's
latest revision, or the one revision it was pinned to; it may expire (after 1 to 365 days) and
its owner may revoke it at any time. It never writes: the only route that takes a token
(``GET /api/shared/{token}``) reads. An expired or revoked link is 404 ``share-link-gone``
saying which (and when), without naming the model; an unknown token is the plain 404.

The clock is :data:`clock` (tests set it; every function also takes ``now``).
"""

from __future__ import annotations

import hashlib
import secrets
from collections.abc import Callable
from dataclasses import dataclass
from datetime import UTC, datetime, timedelta
from typing import Any

from bondstudio.accounts.identity import User
from bondstudio.services.problems import ApiError
from bondstudio.store.base import SavedModel
from bondstudio.store.tables import Tables, migrate

FEATURE = "shares"
#: The broker's topic of revoked links (``{"share": ID}``): sockets a link's holder opened close.
SHARES_ENDED = "shares-ended"

#: Migrations of the ``shares`` table (``store.tables.migrate``): append, never edit.
STEPS: list[list[str]] = [
    [
        "CREATE TABLE IF NOT EXISTS shares ("
        " id TEXT PRIMARY KEY,"
        " model_id TEXT NOT NULL REFERENCES models(id) ON DELETE CASCADE,"
        " token_sha256 TEXT NOT NULL UNIQUE,"
        " revision BIGINT,"
        " created_by TEXT NOT NULL,"
        " created_at TEXT NOT NULL,"
        " expires_at TEXT,"
        " revoked_at TEXT)",
        "CREATE INDEX IF NOT EXISTS shares_model ON shares(model_id, created_at)",
    ],
]

#: Links of one model that may be open (neither revoked nor expired) at once.
MAX_OPEN_SHARES = 100
#: The longest expiry one may ask for.
MAX_EXPIRY_DAYS = 365
#: Characters of a token (``secrets.token_urlsafe(32)``); longer text is no token.
TOKEN_CHARS = 43

#: Now, in UTC (tests replace it to see a link expire).
clock: Callable[[], datetime] = lambda: datetime.now(UTC)  # noqa: E731


def _text(at: datetime) -> str:
    return at.astimezone(UTC).strftime("%Y-%m-%dT%H:%M:%S.%fZ")


def digest(token: str) -> str:
    """What the table keeps of a token."""
    return hashlib.sha256(token.encode("utf-8", "replace")).hexdigest()


@dataclass(frozen=True)
class Share:
    """One share link, without its token (which only its maker ever saw)."""

    id: str
    model_id: str
    revision: int | None  # None: the model's latest revision, whenever the link is opened
    created_by: str
    created_at: str
    expires_at: str | None
    revoked_at: str | None

    def state(self, now: datetime | None = None) -> str:
        """``open``, ``revoked`` or ``expired``."""
        if self.revoked_at is not None:
            return "revoked"
        if self.expires_at is not None and self.expires_at <= _text(now or clock()):
            return "expired"
        return "open"


def _share(row: dict[str, Any]) -> Share:
    return Share(
        id=row["id"],
        model_id=row["model_id"],
        revision=None if row["revision"] is None else int(row["revision"]),
        created_by=row["created_by"],
        created_at=row["created_at"],
        expires_at=row["expires_at"],
        revoked_at=row["revoked_at"],
    )


_COLUMNS = "id, model_id, revision, created_by, created_at, expires_at, revoked_at"


def migrate_shares(tables: Tables) -> int:
    """Create or upgrade the ``shares`` table (at app start and in tests)."""
    return migrate(tables, FEATURE, STEPS)


def create_share(
    tables: Tables,
    model: SavedModel,
    user: User,
    *,
    revision: int | None = None,
    expires_in_days: int | None = None,
    now: datetime | None = None,
) -> tuple[Share, str]:
    """A new link to ``model`` (pinned to ``revision``, or its latest), expiring after
    ``expires_in_days`` (None: never): the share and its token, which is shown this once.
    The caller has checked that ``user`` may write the model."""
    if revision is not None and not 1 <= revision <= model.revision:
        raise ApiError.one(
            422,
            "invalid-field",
            f"model {model.id} has no revision {revision}",
            field="revision",
            hint=f"its revisions are 1 to {model.revision}; leave it out to share the latest",
        )
    if expires_in_days is not None and not 1 <= expires_in_days <= MAX_EXPIRY_DAYS:
        raise ApiError.one(
            422,
            "invalid-field",
            f"a link expires after 1 to {MAX_EXPIRY_DAYS} days, not {expires_in_days}",
            field="expires_in_days",
            hint="leave it out for a link that never expires",
        )
    at = now or clock()
    token = secrets.token_urlsafe(32)
    share = Share(
        id=secrets.token_hex(8),
        model_id=model.id,
        revision=revision,
        created_by=user.id,
        created_at=_text(at),
        expires_at=None if expires_in_days is None else _text(at + timedelta(days=expires_in_days)),
        revoked_at=None,
    )
    with tables.transaction() as tx:
        row = tx.one(
            "SELECT count(*) AS n FROM shares WHERE model_id = ? AND revoked_at IS NULL"
            " AND (expires_at IS NULL OR expires_at > ?)",
            (model.id, _text(at)),
        )
        if row is not None and int(row["n"]) >= MAX_OPEN_SHARES:
            raise ApiError.one(
                409,
                "too-many-shares",
                f"model {model.id} has {MAX_OPEN_SHARES} open share links, the most it may have",
                field="model_id",
                hint="revoke links you no longer need, then make a new one",
            )
        tx.execute(
            f"INSERT INTO shares ({_COLUMNS}, token_sha256) VALUES (?, ?, ?, ?, ?, ?, ?, ?)",
            (
                share.id,
                share.model_id,
                share.revision,
                share.created_by,
                share.created_at,
                share.expires_at,
                share.revoked_at,
                digest(token),
            ),
        )
    return share, token


def list_shares(tables: Tables, model_id: str) -> list[Share]:
    """Every link of a model, newest first (revoked and expired ones too, marked so)."""
    with tables.transaction() as tx:
        rows = tx.all(f"SELECT {_COLUMNS} FROM shares WHERE model_id = ? ORDER BY created_at DESC, id", (model_id,))
    return [_share(r) for r in rows]


def revoke_share(tables: Tables, model_id: str, share_id: str, *, now: datetime | None = None) -> Share:
    """Revoke link ``share_id`` of ``model_id`` (from now on it opens nothing); revoking again
    changes nothing. 404 when the model has no such link."""
    with tables.transaction() as tx:
        row = tx.one(f"SELECT {_COLUMNS} FROM shares WHERE id = ? AND model_id = ?", (share_id, model_id))
        if row is None:
            raise ApiError.one(
                404,
                "not-found",
                f"model {model_id} has no share link {share_id!r}",
                field="share_id",
                hint=f"list its links with GET /api/models/{model_id}/shares",
            )
        share = _share(row)
        if share.revoked_at is None:
            at = _text(now or clock())
            tx.execute("UPDATE shares SET revoked_at = ? WHERE id = ?", (at, share_id))
            share = Share(**{**share.__dict__, "revoked_at": at})
    return share


def open_share(tables: Tables, token: str, *, now: datetime | None = None) -> Share:
    """The open link ``token`` names: 404 ``not-found`` for no link, ``share-link-gone`` for a
    revoked or expired one (saying which and since when; never which model)."""
    row = None
    if 0 < len(token) <= TOKEN_CHARS:
        with tables.transaction() as tx:
            row = tx.one(f"SELECT {_COLUMNS} FROM shares WHERE token_sha256 = ?", (digest(token),))
    if row is None:
        raise ApiError.one(
            404,
            "not-found",
            "no share link has this token",
            field="token",
            hint="check that the whole link was copied; ask whoever shared it for a new one",
        )
    share = _share(row)
    state = share.state(now)
    if state == "revoked":
        raise gone(f"this share link was revoked by its owner ({share.revoked_at})")
    if state == "expired":
        raise gone(f"this share link expired ({share.expires_at})")
    return share


def gone(message: str) -> ApiError:
    """A link that opens nothing any more (revoked, expired, its model deleted)."""
    return ApiError.one(
        404, "share-link-gone", message, field="token", hint="ask whoever shared the model for a new link"
    )


__all__ = [
    "FEATURE",
    "MAX_EXPIRY_DAYS",
    "MAX_OPEN_SHARES",
    "SHARES_ENDED",
    "STEPS",
    "Share",
    "clock",
    "create_share",
    "digest",
    "gone",
    "list_shares",
    "migrate_shares",
    "open_share",
    "revoke_share",
]
