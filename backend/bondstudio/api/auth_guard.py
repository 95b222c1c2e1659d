"""The sign-in gate and the CSRF check, with accounts on (``BONDSTUDIO_AUTH``).

:func:`current_session` reads the ``bondstudio_session`` cookie and finds its live session
(``accounts/sessions.py``), once per request (kept on ``request.state``). On a state-changing
request (POST, PUT, PATCH, DELETE) that carries a session, the ``X-CSRF-Token`` header must
equal that session's CSRF token, else 403 ``csrf``: another site's page can make a browser
send the cookie (a form post), never read the token to put it in a header. The CSRF check
sits in the session lookup itself, so every route that asks who the user is (the gate of
every gated router in ``create_app``, and ``CurrentUserDep``) is checked; there is no way to
get a user from a request without it.

A WebSocket has no CSRF token: the Origin check every socket makes (``same_origin``) keeps
other sites' pages out, and the gate refuses a socket without a session (closed with 1008
before it opens).

Behind a reverse proxy (``BONDSTUDIO_TRUST_PROXY=1``) ``X-Forwarded-Proto`` tells whether the
browser used https (cookies ``Secure``) and the last ``X-Forwarded-For`` entry is the client's
address (the rate limits' key); otherwise neither header is read.
"""

from __future__ import annotations

import hmac

from fastapi import WebSocketException
from starlette.requests import HTTPConnection

from bondstudio.accounts.sessions import CSRF_HEADER, SESSION_COOKIE, Lifetimes, Session, session_for_token
from bondstudio.services.problems import ApiError

UNSAFE_METHODS = frozenset({"POST", "PUT", "PATCH", "DELETE"})

_NO_SESSION = object()


def _header(conn: HTTPConnection, name: str) -> str | None:
    return conn.headers.get(name)


def client_address(conn: HTTPConnection) -> str:
    """The address a request came from: the socket's peer, or with ``BONDSTUDIO_TRUST_PROXY``
    the last address the proxy put in ``X-Forwarded-For``."""
    if conn.app.state.services.settings.trust_proxy:
        forwarded = _header(conn, "x-forwarded-for")
        if forwarded:
            last = forwarded.split(",")[-1].strip()
            if last:
                return last[:100]
    return conn.client.host if conn.client else "unknown"


def request_is_https(conn: HTTPConnection) -> bool:
    """Whether cookies set on this answer should be ``Secure``."""
    settings = conn.app.state.services.settings
    if settings.secure_cookies or conn.url.scheme in ("https", "wss"):
        return True
    if settings.trust_proxy:
        proto = (_header(conn, "x-forwarded-proto") or "").split(",")[0].strip().lower()
        return proto in ("https", "wss")
    return False


def current_session(conn: HTTPConnection) -> Session | None:
    """The live session of this request's cookie (None: no cookie, or one naming no live
    session), looked up once per request. Sync: one short transaction on the store."""
    cached = getattr(conn.state, "bondstudio_session", _NO_SESSION)
    if cached is not _NO_SESSION:
        return cached  # type: ignore[return-value]
    services = conn.app.state.services
    token = conn.cookies.get(SESSION_COOKIE)
    session = (
        session_for_token(services.store.tables, token, lifetimes=Lifetimes.of(services.settings)) if token else None
    )
    conn.state.bondstudio_session = session
    return session


def check_csrf(conn: HTTPConnection, session: Session) -> None:
    """403 ``csrf`` unless a state-changing request echoes its session's CSRF token."""
    if conn.scope["type"] != "http" or conn.scope.get("method", "GET") not in UNSAFE_METHODS:
        return
    sent = _header(conn, CSRF_HEADER) or ""
    if not hmac.compare_digest(sent.encode("utf-8", "replace"), session.csrf.encode()):
        raise ApiError.one(
            403,
            "csrf",
            "this request does not carry the session's CSRF token",
            field="header.X-CSRF-Token",
            hint="send the value of the bondstudio_csrf cookie (or of GET /api/auth/me's csrf) as X-CSRF-Token",
        )


def not_signed_in(conn: HTTPConnection) -> Exception:
    """The refusal of a request nobody is signed in on: 401, or a socket closed with 1008."""
    if conn.scope["type"] == "websocket":
        return WebSocketException(code=1008, reason="sign in first")
    return ApiError.one(
        401, "not-signed-in", "sign in first", hint="POST /api/auth/login with your e-mail and password"
    )


def signed_in_session(conn: HTTPConnection) -> Session:
    """The request's session, CSRF-checked; 401 (or 1008 on a socket) when there is none."""
    session = current_session(conn)
    if session is None:
        raise not_signed_in(conn)
    check_csrf(conn, session)
    return session


__all__ = ["client_address", "check_csrf", "current_session", "request_is_https", "signed_in_session"]
