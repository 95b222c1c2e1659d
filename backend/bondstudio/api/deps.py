"""What the routers depend on, as ``Annotated`` aliases: every part of the app's
:class:`~bondstudio.services.container.Services` (settings, store, model library, study manager,
3D view) and the per-client limits. A route never reads ``app.state`` itself, so a new
dependency (the signed-in user, say) is declared here once. They are ``async`` so that resolving
them takes no thread of the pool that sync routes (and a queue of them) run on."""

from __future__ import annotations

from typing import Annotated

from fastapi import Depends
from starlette.concurrency import run_in_threadpool
from starlette.requests import HTTPConnection

from bondstudio.accounts.identity import LOCAL, User
from bondstudio.accounts.sessions import Session
from bondstudio.api.auth_guard import client_address, current_session, signed_in_session
from bondstudio.api.share_pass import signed_in_or_share_holder
from bondstudio.services.container import Services
from bondstudio.services.jobs import StudyManager
from bondstudio.services.problems import ApiError, Problem
from bondstudio.settings import Settings
from bondstudio.store import ModelStore
from bondstudio.store.library import ModelLibrary
from bondstudio.viewer.service import Viewer


async def get_services(conn: HTTPConnection) -> Services:
    return conn.app.state.services


async def get_settings(conn: HTTPConnection) -> Settings:
    return conn.app.state.services.settings


async def get_store(conn: HTTPConnection) -> ModelStore:
    return conn.app.state.services.store


async def get_library(conn: HTTPConnection) -> ModelLibrary:
    return conn.app.state.services.library


async def get_studies(conn: HTTPConnection) -> StudyManager:
    return conn.app.state.services.study_manager()


def get_viewer(conn: HTTPConnection, headers: dict[str, str] | None = None) -> Viewer:
    """The app's running 3D view (503 when off), with this app's per-client session cap."""
    services: Services = conn.app.state.services
    viewer = services.viewer
    if viewer is None or viewer.server is None:
        raise ApiError(
            503,
            [
                Problem(
                    code="viewer-off",
                    message="the 3D view is not running in this server",
                    hint="start the server without BONDSTUDIO_VIEWER=0",
                )
            ],
            headers=headers,
        )
    viewer.sessions_per_client = services.settings.max_viewer_sessions_per_client
    return viewer


async def get_user(conn: HTTPConnection) -> User:
    """Who is asking: :data:`~bondstudio.accounts.identity.LOCAL` when accounts are off
    (``BONDSTUDIO_AUTH``), else the user signed in on this request's session (a
    state-changing request must echo the session's CSRF token: 403 ``csrf``); 401
    ``not-signed-in`` when nobody is (a socket: closed with 1008). See ``api/auth_guard.py``.
    The store lookup runs on the thread pool, never on the event loop; with accounts off
    nothing is looked up."""
    services: Services = conn.app.state.services
    if not services.settings.auth_enabled:
        return LOCAL
    session = await run_in_threadpool(signed_in_session, conn)
    return session.user


async def pass_signed_in_or_shared(conn: HTTPConnection) -> None:
    """The gate of the stateless compute routers: with accounts on, a signed-in user (as
    :func:`get_user`, CSRF check included) or, for a holder of a share link who is not signed
    in, the link's token (``X-BondStudio-Share``; see ``api/share_pass.py``); 401
    ``not-signed-in`` with neither. Nothing with accounts off."""
    if not conn.app.state.services.settings.auth_enabled:
        return
    await run_in_threadpool(signed_in_or_share_holder, conn)


async def get_session(conn: HTTPConnection) -> Session | None:
    """The request's live session (None with accounts off or nobody signed in); no CSRF check:
    for routes that say who is signed in without changing anything."""
    if not conn.app.state.services.settings.auth_enabled:
        return None
    return await run_in_threadpool(current_session, conn)


def allow_save(conn: HTTPConnection) -> None:
    """Dependency of the routes that save: one token of the client's save bucket, or 429."""
    conn.app.state.services.save_rate.take(client_address(conn))


def allow_shared_read(conn: HTTPConnection) -> None:
    """Dependency of reading a model by share link: one token of the client's bucket, or 429."""
    conn.app.state.services.shared_reads.take(client_address(conn))


ServicesDep = Annotated[Services, Depends(get_services)]
SettingsDep = Annotated[Settings, Depends(get_settings)]
StoreDep = Annotated[ModelStore, Depends(get_store)]
LibraryDep = Annotated[ModelLibrary, Depends(get_library)]
StudiesDep = Annotated[StudyManager, Depends(get_studies)]
ViewerDep = Annotated[Viewer, Depends(get_viewer)]
#: The user asking (``LOCAL`` with accounts off); 401 when accounts are on and nobody signed in.
CurrentUserDep = Annotated[User, Depends(get_user)]
#: The request's live session, unchecked (None with accounts off or when nobody is signed in).
SessionDep = Annotated[Session | None, Depends(get_session)]
