"""The FastAPI application: ``create_app(settings)`` builds one, with its store and library.

Routers, one per resource, live in ``bondstudio.api.routers``. ``/`` serves the built editor
(``frontend/dist``) when there is one, else a plain page listing the library and linking the
API documentation (``/docs``).
"""

from __future__ import annotations

import asyncio
import html
import importlib.metadata
import logging
from collections.abc import AsyncIterator
from contextlib import asynccontextmanager
from pathlib import Path

from fastapi import Depends, FastAPI, Query
from fastapi.responses import HTMLResponse
from fastapi.routing import APIRoute
from fastapi.staticfiles import StaticFiles
from starlette.concurrency import run_in_threadpool

from bondstudio.accounts.classes import migrate_classes
from bondstudio.accounts.sessions import purge_sessions
from bondstudio.accounts.shares import migrate_shares
from bondstudio.accounts.users import migrate_accounts
from bondstudio.api import errors
from bondstudio.api.deps import Services, ServicesDep, get_user, pass_signed_in_or_shared
from bondstudio.api.http import BodyLimit, HostGuard, SecurityHeaders, StrictJSONRoute
from bondstudio.api.schemas import Health
from bondstudio.api.session_sockets import SessionSockets
from bondstudio.api.viewer_forward import ForwardedClient, ViewerForward
from bondstudio.api.workers import WorkerHeader
from bondstudio.services.fitting import close_fits
from bondstudio.services.run_stops import serve_stops
from bondstudio.services.stopping import run_registry
from bondstudio.services.workers import several_workers
from bondstudio.settings import Settings
from bondstudio.store import open_store
from bondstudio.store.library import ModelLibrary
from bondstudio.viewer.service import start_viewer

log = logging.getLogger("bondstudio.api")

DESCRIPTION = """BondStudio's REST API: the element library, the model library, analysis
(causality, state equations, diagnostics), simulation and saved models.

Every error answer is `{"detail": [{"code", "message", "field", "elements", "bonds", "hint"}]}`,
naming the request field, element or bond at fault. A live channel for slider dragging is the
WebSocket `/api/live` (see `bondstudio.api.routers.live`)."""


def _routers() -> list:
    from bondstudio.api.routers import (
        analyze,
        classes,
        classroom,
        datasets,
        elements,
        fits,
        follow,
        library,
        linearize,
        live,
        models,
        modules,
        montecarlo,
        power,
        runs,
        sensitivity,
        shares,
        simulate,
        study,
        users,
        viewer,
    )

    return [  # each behind the sign-in gate (the compute routers' also takes a share link: see create_app)
        elements.router,
        library.router,
        analyze.router,
        simulate.router,
        models.router,
        live.router,
        viewer.router,
        power.router,
        study.router,
        montecarlo.router,
        classroom.router,
        classes.router,
        modules.router,
        linearize.router,
        sensitivity.router,
        runs.router,
        datasets.router,
        fits.router,
        follow.router,
        shares.router,
        users.router,
    ]


def _compute_routers() -> list:
    """Of :func:`_routers`, the stateless compute routers a share link's holder may use signed
    out, besides a signed-in user (``api/share_pass.py``): what the editor needs to show a
    shared model read-only, run it and move its sliders. None of them reads or writes the store."""
    from bondstudio.api.routers import analyze, elements, linearize, live, modules, power, runs, simulate, viewer

    return [
        elements.router,
        analyze.router,
        simulate.router,
        live.router,
        power.router,
        modules.router,
        linearize.router,
        runs.router,
        viewer.router,  # the 3D view's page, socket and sessions (per-client caps as everyone's)
    ]


def _open_routers() -> list:
    """Routers outside the sign-in gate: each of their routes that needs a user asks for one
    (``CurrentUserDep``)."""
    from bondstudio.api.routers import auth, classes, shares

    return [auth.router, shares.public_router, classes.join_router]


def create_app(settings: Settings | None = None, *, viewer_process: bool = False) -> FastAPI:
    """A new app serving ``settings`` (default: from the environment). ``viewer_process``: the
    app of the 3D view's own process with several workers (``api/viewer_forward.py``)."""
    settings = settings or Settings.from_env()
    store = open_store(settings.store_url, save_pause=settings.save_pause, max_bytes=settings.max_store_bytes)
    migrate_accounts(store.tables)  # users and sessions (bondstudio.accounts.users)
    migrate_classes(store.tables)  # classes, members, assignments, submissions (bondstudio.accounts.classes)
    migrate_shares(store.tables)  # share links (bondstudio.accounts.shares)
    services = Services(settings=settings, store=store, library=ModelLibrary(settings.models_dir))

    several = several_workers(settings) and not viewer_process

    @asynccontextmanager
    async def lifespan(app: FastAPI) -> AsyncIterator[None]:
        try:
            purged = store.purge_trash(settings.trash_days)
            if purged:
                log.info("purged %d model(s) deleted more than %g days ago", purged, settings.trash_days)
        except Exception:  # a purge that fails must not keep the service from starting
            log.exception("could not purge the trash")
        try:  # rows of sessions that ended (expired, revoked) a month ago
            purge_sessions(store.tables)
        except Exception:
            log.exception("could not purge ended sessions")
        services.store_integrity = _check_integrity(store)
        services.library.list()  # read and validate the library once, so /api/health stays cheap
        if not settings.viewer_socket:  # (with several workers the viewer process has it)
            services.viewer = start_viewer()  # the 3D view (viser); None with BONDSTUDIO_VIEWER=0
        # several workers: a stop asked of a run another worker holds (services/run_stops.py)
        stops = asyncio.create_task(serve_stops(run_registry(services), services.broker)) if several else None
        try:
            yield
        finally:
            if stops is not None:
                stops.cancel()
            close_fits(services)  # cancels its fits
            if services.studies is not None:  # cancels its studies and stops its pool
                services.studies.close()
                services.studies = None
            if services.viewer is not None:
                services.viewer.stop()
                services.viewer = None
            services.broker.close()
            store.close()

    app = FastAPI(
        title="BondStudio",
        version=bondstudio_version(),
        description=DESCRIPTION,
        lifespan=lifespan,
        separate_input_output_schemas=False,
        generate_unique_id_function=operation_id,
        responses={k: errors.ERROR_RESPONSES[k] for k in (400, 413, 422)},
    )
    app.router.route_class = StrictJSONRoute
    app.state.services = services
    errors.install(app)
    if settings.viewer_socket:  # several workers: the 3D view is the viewer process's
        app.add_middleware(ViewerForward, socket_path=settings.viewer_socket)
    if settings.auth_enabled:  # an ended session's open sockets close (outside ViewerForward: /viser too)
        app.add_middleware(SessionSockets, services=services, recheck_s=settings.session_recheck_s)
    app.add_middleware(BodyLimit, max_bytes=settings.max_document_bytes)
    app.add_middleware(HostGuard, allowed_hosts=settings.allowed_hosts)
    app.add_middleware(SecurityHeaders)  # outermost: the guards' refusals carry the headers too
    if settings.workers > 1:  # which process answered (tests and benches of several workers)
        app.add_middleware(WorkerHeader)
    if viewer_process:  # the browser's address, as the worker that forwarded the request saw it
        app.add_middleware(ForwardedClient)

    @app.get("/api/health", response_model=Health, tags=["service"], summary="Is the service up?")
    async def health(
        services: ServicesDep,
        deep: bool = Query(False, description="Also run SQLite's integrity check (reads the whole file)."),
    ) -> Health:
        """Cheap on purpose (a container's health check polls it): one page read of the store, on
        the event loop, off the thread pool the simulations use. The full integrity check runs
        once at start, and with ``deep=1``."""
        if deep:
            store_state = await run_in_threadpool(services.store.check, True)
        else:
            started = services.store_integrity or "ok"
            store_state = services.store.check() if started == "ok" else started
        return Health(ok=True, version=bondstudio_version(), store=store_state, library=len(services.library.list()))

    # The sign-in gate: with accounts on (BONDSTUDIO_AUTH) every route and socket of these
    # routers needs a signed-in user (401 not-signed-in; a socket is closed with 1008), and a
    # POST/PUT/PATCH/DELETE the session's CSRF token (403 csrf): see api/auth_guard.py.
    # /api/health and the open routers' routes are reachable by anyone. The compute routers
    # also let through a holder of a share link who is not signed in (api/share_pass.py).
    gate, share_gate, compute = [Depends(get_user)], [Depends(pass_signed_in_or_shared)], _compute_routers()
    for router in _routers():
        app.include_router(router, dependencies=share_gate if router in compute else gate)
    for router in _open_routers():
        app.include_router(router)

    frontend = Path(settings.frontend_dir)
    if (frontend / "index.html").is_file():
        app.mount("/", StaticFiles(directory=frontend, html=True), name="frontend")
    else:

        @app.get("/", response_class=HTMLResponse, include_in_schema=False)
        def index(services: ServicesDep) -> str:
            return _plain_index(services)

    return app


def _check_integrity(store) -> str:
    """SQLite's integrity check, once at start (0.5 s on an 800 MB file); logged when not ok."""
    try:
        result = store.check(deep=True)
    except Exception as exc:  # a damaged file must not keep the service from starting
        result = f"the store could not be checked: {exc}"
    if result != "ok":
        log.error("the store failed its integrity check: %s", result)
    return result


def operation_id(route: APIRoute) -> str:
    """A route's OpenAPI operation id: its function's name (``simulate_model``), short and stable
    where FastAPI's default (``simulate_model_api_simulate_post``) changes with the path."""
    return route.name


def bondstudio_version() -> str:
    """The installed package's version (pyproject.toml)."""
    try:
        return importlib.metadata.version("bondstudio")
    except importlib.metadata.PackageNotFoundError:  # run from a source tree that was never installed
        return "0.1.0"


def _plain_index(services: Services) -> str:
    items = (
        "\n".join(
            f'<li><a href="/api/library/{html.escape(m.name)}"><code>{html.escape(m.name)}</code></a>'
            f" &mdash; {html.escape(m.title)}: {m.elements} elements, {m.bonds} bonds"
            f"<br><small>{html.escape(m.description)}</small></li>"
            for m in services.library.list()
        )
        or "<li>(the model library is empty)</li>"
    )
    return f"""<!doctype html>
<html lang="en"><head><meta charset="utf-8"><title>BondStudio</title>
<style>body{{font-family:system-ui,sans-serif;max-width:50rem;margin:2rem auto;padding:0 1rem;line-height:1.5}}</style>
</head><body>
<h1>BondStudio</h1>
<p>The editor is not built yet (<code>make run</code> builds it when <code>frontend/</code> exists).
The API is up: see the <a href="/docs">API documentation</a> and the <a href="/openapi.json">OpenAPI schema</a>.</p>
<h2>Model library</h2>
<ul data-testid="library">
{items}
</ul>
</body></html>"""
