"""``/api/auth``: signing in and out, who is signed in, and one's own sessions.

Open to everyone (the gate of ``create_app`` does not cover this router): ``POST /login``
and ``GET /me``; the others ask for a signed-in user themselves (``CurrentUserDep``, which
checks the CSRF token of a POST or DELETE). Sign-in attempts are limited per e-mail
(``BONDSTUDIO_LOGINS_PER_MINUTE``) and per client address
(``BONDSTUDIO_CLIENT_LOGINS_PER_MINUTE``): 429 ``too-many-logins`` with ``Retry-After``. A
wrong e-mail and a wrong password get the same 401 after the same work (one Argon2 check);
a failed attempt is logged with its e-mail and address, never its password.
"""

from __future__ import annotations

import logging
from typing import Annotated

from fastapi import APIRouter, Path, Request, Response, status

from bondstudio.accounts.sessions import (
    SESSION_COOKIE,
    Lifetimes,
    announce_ended,
    clear_session_cookies,
    list_sessions,
    revoke_session,
    set_session_cookies,
    start_session,
)
from bondstudio.accounts.users import authenticate
from bondstudio.api.auth_guard import client_address, request_is_https
from bondstudio.api.deps import CurrentUserDep, ServicesDep, SessionDep
from bondstudio.api.errors import ERROR_RESPONSES, ApiError, ErrorBody
from bondstudio.api.http import StrictJSONRoute
from bondstudio.api.schemas_auth import LoginRequest, Me, SessionOut, UserOut

log = logging.getLogger("bondstudio.accounts")

router = APIRouter(prefix="/api/auth", tags=["accounts"], route_class=StrictJSONRoute)

SIGNED_IN_RESPONSES: dict[int | str, dict] = {
    401: {"model": ErrorBody, "description": "Nobody is signed in (not-signed-in)"},
    403: {"model": ErrorBody, "description": "The X-CSRF-Token header is missing or wrong (csrf)"},
}


@router.post(
    "/login",
    response_model=Me,
    summary="Sign in with an e-mail and password",
    responses={
        400: {"model": ErrorBody, "description": "This server has no accounts (accounts-off)"},
        401: {"model": ErrorBody, "description": "The e-mail or the password is wrong (wrong-login)"},
        422: ERROR_RESPONSES[422],
        429: {"model": ErrorBody, "description": "Too many attempts for this e-mail or address (see Retry-After)"},
        503: {"model": ErrorBody, "description": "Too many passwords being checked at once (busy)"},
    },
)
def login(body: LoginRequest, request: Request, response: Response, services: ServicesDep) -> Me:
    """Starts a session: sets the ``bondstudio_session`` cookie (HttpOnly, SameSite=Lax) and the
    readable ``bondstudio_csrf`` cookie, and answers who is signed in with the CSRF token."""
    settings = services.settings
    if not settings.auth_enabled:
        raise ApiError.one(
            400,
            "accounts-off",
            "this server has no accounts: everyone is the one local user",
            field="auth",
            hint="BONDSTUDIO_AUTH=on",
        )
    address = client_address(request)
    services.login_rate_client.take(address)
    services.login_rate_email.take(body.email.strip().casefold())
    tables = services.store.tables
    user = authenticate(tables, body.email, body.password)
    if user is None:
        log.warning("failed sign-in for %r from %s", body.email[:254], address)
        raise ApiError.one(
            401,
            "wrong-login",
            "the e-mail or the password is wrong",
            field="body",
            hint="check both; an admin can set a new password (bondstudio users passwd)",
        )
    lifetimes = Lifetimes.of(settings)
    token, csrf = start_session(
        tables, user, lifetimes=lifetimes, user_agent=request.headers.get("user-agent", ""), address=address
    )
    set_session_cookies(response, token, csrf, secure=request_is_https(request), lifetimes=lifetimes)
    log.info("%s signed in from %s", user.id, address)
    return Me(auth=True, user=UserOut.of(user), csrf=csrf)


@router.post(
    "/logout",
    status_code=status.HTTP_204_NO_CONTENT,
    summary="Sign out: end this browser's session",
    responses=SIGNED_IN_RESPONSES,
)
def logout(request: Request, user: CurrentUserDep, session: SessionDep) -> Response:
    """Ends the session of this request and removes its cookies."""
    del user  # (asked for the check: signed in, with the CSRF token)
    response = Response(status_code=status.HTTP_204_NO_CONTENT)
    if session is not None:
        services = request.app.state.services
        if revoke_session(services.store.tables, session.id):
            announce_ended(services.broker, "signed out", session_ids=[session.id])
        clear_session_cookies(response, secure=request_is_https(request))
    return response


@router.get("/me", response_model=Me, summary="Who is signed in on this browser")
def me(request: Request, response: Response, services: ServicesDep, session: SessionDep) -> Me:
    """Open to everyone: ``auth`` false (accounts off: the local user), or the signed-in user and
    the session's CSRF token, or nobody (``user`` null). A cookie naming no live session any
    more (signed out elsewhere, expired, revoked) is removed."""
    if not services.settings.auth_enabled:
        from bondstudio.accounts.identity import LOCAL

        return Me(auth=False, user=UserOut.of(LOCAL), csrf=None)
    if session is None:
        if request.cookies.get(SESSION_COOKIE):
            clear_session_cookies(response, secure=request_is_https(request))
        return Me(auth=True, user=None, csrf=None)
    return Me(auth=True, user=UserOut.of(session.user), csrf=session.csrf)


@router.get(
    "/sessions",
    response_model=list[SessionOut],
    summary="My sessions (each browser signed in)",
    responses={401: SIGNED_IN_RESPONSES[401]},
)
def my_sessions(services: ServicesDep, user: CurrentUserDep, session: SessionDep) -> list[SessionOut]:
    """Newest first; ``current`` marks this request's. Empty with accounts off."""
    if user.local:
        return []
    current = session.id if session else None
    return [
        SessionOut(
            id=s.id,
            created_at=s.created_at,
            last_seen_at=s.last_seen_at,
            expires_at=s.expires_at,
            user_agent=s.user_agent,
            address=s.address,
            current=s.id == current,
        )
        for s in list_sessions(services.store.tables, user.id, lifetimes=Lifetimes.of(services.settings))
    ]


@router.delete(
    "/sessions/{session_id}",
    status_code=status.HTTP_204_NO_CONTENT,
    summary="End one of my sessions",
    responses={**SIGNED_IN_RESPONSES, 404: ERROR_RESPONSES[404]},
)
def revoke_my_session(
    session_id: Annotated[str, Path(max_length=100)], services: ServicesDep, user: CurrentUserDep
) -> Response:
    """Signs that browser out (its next request is 401). Another user's session is a 404."""
    if user.local or not revoke_session(services.store.tables, session_id, user_id=user.id):
        raise ApiError.one(404, "not-found", "you have no live session with this id", field="session_id")
    announce_ended(services.broker, "this session was ended from another browser", session_ids=[session_id])
    return Response(status_code=status.HTTP_204_NO_CONTENT)
