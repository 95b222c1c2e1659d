"""Sessions: who is signed in on which browser, in the ``sessions`` table, and their cookies.

:func:`start_session` makes two random tokens: the session token, which only the browser
holds (cookie ``bondstudio_session``, HttpOnly; the table keeps its SHA-256, so a copy of the
database signs nobody in), and the CSRF token, stored as it is and sent readable (cookie
``bondstudio_csrf`` and ``GET /api/auth/me``) for the editor to echo in ``X-CSRF-Token``.

A session ends when revoked (sign-out, the owner revoking it, an admin or the CLI revoking all
of a user's), when idle longer than its idle timeout (``BONDSTUDIO_SESSION_IDLE_HOURS``), when
older than its lifetime (``BONDSTUDIO_SESSION_DAYS``), or when its account is disabled. Its
``last_seen_at`` is written at most once a minute, not on every request.
"""

from __future__ import annotations

import hashlib
import secrets
from collections.abc import Sequence
from dataclasses import dataclass
from datetime import UTC, datetime, timedelta
from typing import Any, Literal, Protocol, cast

from bondstudio.accounts.identity import Role, User
from bondstudio.store.tables import Tables

SESSION_COOKIE = "bondstudio_session"
CSRF_COOKIE = "bondstudio_csrf"
CSRF_HEADER = "X-CSRF-Token"

#: ``last_seen_at`` is rewritten only when older than this (a write per request is a write lock
#: per request in SQLite).
TOUCH_EVERY = timedelta(seconds=60)

_FORMAT = "%Y-%m-%dT%H:%M:%S.%fZ"  # store.base.now_text's


def _text(at: datetime) -> str:
    return at.astimezone(UTC).strftime(_FORMAT)


def _time(text: str) -> datetime:
    return datetime.strptime(text, _FORMAT).replace(tzinfo=UTC)


def _now(now: datetime | None) -> datetime:
    return now if now is not None else datetime.now(UTC)


def token_hash(token: str) -> str:
    """What the table keeps of a session token: its SHA-256 (hex)."""
    return hashlib.sha256(token.encode("utf-8", "surrogatepass")).hexdigest()


@dataclass(frozen=True)
class Lifetimes:
    """How long a session lives: idle at most ``idle``, in all at most ``absolute``."""

    idle: timedelta = timedelta(hours=12)
    absolute: timedelta = timedelta(days=14)

    @classmethod
    def of(cls, settings: Any) -> Lifetimes:
        """From ``Settings.session_idle_hours`` and ``session_days``."""
        return cls(idle=timedelta(hours=settings.session_idle_hours), absolute=timedelta(days=settings.session_days))


@dataclass(frozen=True)
class Session:
    """One live session (never its token)."""

    id: str
    user: User
    csrf: str
    created_at: str
    last_seen_at: str
    expires_at: str
    user_agent: str
    address: str


def start_session(
    tables: Tables,
    user: User,
    *,
    lifetimes: Lifetimes | None = None,
    user_agent: str = "",
    address: str = "",
    now: datetime | None = None,
) -> tuple[str, str]:
    """Sign ``user`` in: a new session's ``(token, csrf)``. Set them on the answer with
    :func:`set_session_cookies`."""
    lifetimes = lifetimes or Lifetimes()
    at = _now(now)
    token = secrets.token_urlsafe(32)
    csrf = secrets.token_urlsafe(32)
    with tables.transaction() as tx:
        tx.execute(
            "INSERT INTO sessions (id, token_sha256, csrf, user_id, created_at, last_seen_at, expires_at, "
            "revoked_at, user_agent, address) VALUES (?, ?, ?, ?, ?, ?, ?, NULL, ?, ?)",
            (
                "s_" + secrets.token_urlsafe(12),
                token_hash(token),
                csrf,
                user.id,
                _text(at),
                _text(at),
                _text(at + lifetimes.absolute),
                user_agent[:300],
                address[:100],
            ),
        )
    return token, csrf


_SELECT = (
    "SELECT s.id, s.csrf, s.created_at, s.last_seen_at, s.expires_at, s.user_agent, s.address, "
    "u.id AS user_id, u.email, u.name, u.role FROM sessions s JOIN users u ON u.id = s.user_id "
)


def _session(row: dict[str, Any]) -> Session:
    user = User(id=row["user_id"], email=row["email"], name=row["name"], role=cast(Role, row["role"]))
    return Session(
        id=row["id"],
        user=user,
        csrf=row["csrf"],
        created_at=row["created_at"],
        last_seen_at=row["last_seen_at"],
        expires_at=row["expires_at"],
        user_agent=row["user_agent"],
        address=row["address"],
    )


def session_for_token(
    tables: Tables, token: str | None, *, lifetimes: Lifetimes | None = None, now: datetime | None = None
) -> Session | None:
    """The live session of a cookie's token, or None: unknown, revoked, idle too long, past its
    lifetime, or of a disabled account."""
    if not token or len(token) > 200:
        return None
    lifetimes = lifetimes or Lifetimes()
    at = _now(now)
    with tables.transaction(write=False) as tx:
        row = tx.one(
            _SELECT + "WHERE s.token_sha256 = ? AND s.revoked_at IS NULL AND u.disabled_at IS NULL",
            (token_hash(token),),
        )
    if row is None:
        return None
    last_seen = _time(row["last_seen_at"])
    if at >= _time(row["expires_at"]) or at >= last_seen + lifetimes.idle:
        return None
    if at - last_seen >= TOUCH_EVERY:  # a write at most once a minute per session, in a write transaction
        with tables.transaction() as tx:
            tx.execute(
                "UPDATE sessions SET last_seen_at = ? WHERE id = ? AND last_seen_at < ?",
                (_text(at), row["id"], _text(at)),
            )
        row = {**row, "last_seen_at": _text(at)}
    return _session(row)


def user_for_token(
    tables: Tables, token: str | None, *, lifetimes: Lifetimes | None = None, now: datetime | None = None
) -> User | None:
    """The user signed in with a cookie's token, or None (see :func:`session_for_token`)."""
    session = session_for_token(tables, token, lifetimes=lifetimes, now=now)
    return session.user if session else None


def list_sessions(
    tables: Tables, user_id: str, *, lifetimes: Lifetimes | None = None, now: datetime | None = None
) -> list[Session]:
    """A user's live sessions, newest first."""
    lifetimes = lifetimes or Lifetimes()
    at = _now(now)
    with tables.transaction(write=False) as tx:
        rows = tx.all(
            _SELECT + "WHERE s.user_id = ? AND s.revoked_at IS NULL AND s.expires_at > ? AND s.last_seen_at > ? "
            "ORDER BY s.created_at DESC, s.id",
            (user_id, _text(at), _text(at - lifetimes.idle)),
        )
    return [_session(r) for r in rows]


def revoke_session(tables: Tables, session_id: str, user_id: str | None = None) -> bool:
    """End one session (only if it is ``user_id``'s, when given); whether one was ended."""
    sql = "UPDATE sessions SET revoked_at = ? WHERE id = ? AND revoked_at IS NULL"
    params: tuple[Any, ...] = (_text(_now(None)), session_id)
    if user_id is not None:
        sql += " AND user_id = ?"
        params += (user_id,)
    with tables.transaction() as tx:
        return tx.execute(sql, params) > 0


def revoke_user_sessions(tables: Tables, user_id: str) -> int:
    """End every session of a user (password changed, account disabled, CLI ``users revoke``)."""
    with tables.transaction() as tx:
        return tx.execute(
            "UPDATE sessions SET revoked_at = ? WHERE user_id = ? AND revoked_at IS NULL", (_text(_now(None)), user_id)
        )


#: The broker's topic of ended sessions: ``{"sessions": [session ids], "user": user id or None,
#: "reason": text}`` (``api/session_sockets.py`` closes their open WebSockets).
SESSIONS_ENDED = "sessions-ended"


class Publisher(Protocol):
    """What :func:`announce_ended` needs of ``services.broker``."""

    def publish(self, topic: str, message: dict[str, Any]) -> int: ...


def announce_ended(
    broker: Publisher, reason: str, *, session_ids: Sequence[str] = (), user_id: str | None = None
) -> None:
    """Tell every process that these sessions (or every session of ``user_id``) ended, so their
    open WebSockets close now rather than at their next check."""
    broker.publish(SESSIONS_ENDED, {"sessions": list(session_ids)[:100], "user": user_id, "reason": reason[:100]})


def purge_sessions(tables: Tables, *, older_than: timedelta = timedelta(days=30), now: datetime | None = None) -> int:
    """Delete rows of sessions that ended (expired or revoked) more than ``older_than`` ago."""
    cut = _text(_now(now) - older_than)
    with tables.transaction() as tx:
        return tx.execute("DELETE FROM sessions WHERE expires_at < ? OR revoked_at < ?", (cut, cut))


# -- cookies -------------------------------------------------------------------------------------


class CookieJar(Protocol):
    """What the cookie helpers need of an answer (Starlette's ``Response`` has it)."""

    def set_cookie(
        self,
        key: str,
        value: str = "",
        max_age: int | None = None,
        expires: Any = None,
        path: str | None = "/",
        domain: str | None = None,
        secure: bool = False,
        httponly: bool = False,
        samesite: Literal["lax", "strict", "none"] | None = "lax",
        partitioned: bool = False,
    ) -> None: ...

    def delete_cookie(
        self,
        key: str,
        path: str = "/",
        domain: str | None = None,
        secure: bool = False,
        httponly: bool = False,
        samesite: Literal["lax", "strict", "none"] | None = "lax",
        partitioned: bool = False,
    ) -> None: ...


def set_session_cookies(
    response: CookieJar, token: str, csrf: str, *, secure: bool, lifetimes: Lifetimes | None = None
) -> None:
    """The two cookies of a new session: the token HttpOnly, the CSRF token readable by the
    editor's script; both SameSite=Lax, Path=/, Secure over https, for the session's lifetime."""
    max_age = int((lifetimes or Lifetimes()).absolute.total_seconds())
    for name, value, httponly in ((SESSION_COOKIE, token, True), (CSRF_COOKIE, csrf, False)):
        response.set_cookie(name, value, max_age=max_age, path="/", secure=secure, httponly=httponly, samesite="lax")


def clear_session_cookies(response: CookieJar, *, secure: bool) -> None:
    """Both cookies removed (sign-out, or a cookie that names no live session)."""
    for name, httponly in ((SESSION_COOKIE, True), (CSRF_COOKIE, False)):
        response.delete_cookie(name, path="/", secure=secure, httponly=httponly, samesite="lax")


__all__ = [
    "CSRF_COOKIE",
    "CSRF_HEADER",
    "SESSION_COOKIE",
    "SESSIONS_ENDED",
    "Lifetimes",
    "Publisher",
    "Session",
    "announce_ended",
    "clear_session_cookies",
    "list_sessions",
    "purge_sessions",
    "revoke_session",
    "revoke_user_sessions",
    "session_for_token",
    "set_session_cookies",
    "start_session",
    "token_hash",
    "user_for_token",
]
