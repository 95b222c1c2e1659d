"""The 3D view: viser's page and WebSocket under ``/viser/``, and ``/api/viewer/{session}``.

viser runs its own server on 127.0.0.1 (see ``bondstudio.viewer.service``); this router makes it
reachable through the app's one origin and port:

- ``GET /viser/`` is viser's page with no inline script: its self-extracting bundle is unpacked
  once into files under ``/viser/_bs/`` (``bondstudio.viewer.page``, whose docstring lists
  what viser's client needs: WebAssembly, blob: workers, inline styles, data: images and fonts,
  its WebSocket to this origin). Every ``/viser`` answer carries that Content-Security-Policy
  (``script-src 'self' 'wasm-unsafe-eval'``, ``frame-ancestors 'self'``), ``X-Content-Type-Options:
  nosniff`` and ``X-Frame-Options: SAMEORIGIN``; any other path below ``/viser/`` is a 404 in
  the error shape. ``_bs/session.js`` answers viser's localStorage item
  ``viser-user:bondstudio-session`` with ``ID`` from the page's own ``?session=ID``, so each
  editor tab's iframe names its own session even though localStorage is shared by all tabs of
  an origin (likewise ``model=NAME``, a library model to show, and ``panel=minimized``, the
  control panel folded to its title bar). The page is sent uncompressed, the large files gzipped
  when the browser accepts it.
- ``WS /viser`` (the page opens its socket at its path without the trailing slash) is relayed
  both ways to viser's socket, passing the ``viser-v<version>`` subprotocol (any other version is
  closed here with 1002, as viser would). A browser page of another origin, or a Host that is not
  in ``BONDSTUDIO_ALLOWED_HOSTS``, is refused before the socket opens (the handshake answers
  403). Past ``BONDSTUDIO_MAX_VIEWER_SOCKETS_PER_CLIENT`` sockets of one client address, or
  ``BONDSTUDIO_MAX_VIEWER_SOCKETS_TOTAL`` in all, a socket is accepted and closed at once with
  1013 (try again later): each holds three file descriptors (``bondstudio.viewer.limits``).

With accounts on, a share link's holder who is not signed in may use all of it, within the same
caps (``api/share_pass.py``): the editor's requests carry the link's token in a header, and the
page, its files, its socket, the event stream and the exports (which send none) in the cookie
``bondstudio_share`` the editor sets; nothing here reads or writes the store.

The editor's API (``session`` is an id of up to 64 letters, digits, ``-`` or ``_`` the editor
makes up per tab, at random: the editor's ``tab-`` and 32 hex digits):

- ``POST /api/viewer/{session}/result``: the model and either the result it already has
  (``result: {t, series}``: at most ``BONDSTUDIO_MAX_POINTS`` finite times from 0 to
  ``BONDSTUDIO_MAX_T_END`` that never decrease, each series as long, finite or null) or the
  simulation to run (``parameters``, ``t_end``, ``points``). A new session belongs to the
  client address that posted it (see ``bondstudio.viewer.service`` for the caps).
- ``POST /api/viewer/{session}/time``: scrub (and pause, or play) at a time.
- ``POST /api/viewer/{session}/playback``: play, pause, speed, loop.
- ``GET /api/viewer/{session}``: the playback state (time, playing, ...), to move the plot cursor;
  ``GET /api/viewer/{session}/events``: the same as a server-sent event stream.
- ``GET /api/viewer/{session}/export?format=viser|html``: a self-contained recording of at most
  ``MAX_EXPORT_FRAMES`` frames (a smaller ``speed`` is a 422 naming ``speed``).
"""

from __future__ import annotations

import asyncio
import importlib.metadata
import json
import logging
import math
from typing import Annotated, Literal

import numpy as np
from fastapi import APIRouter, Path, Query, Request, WebSocket
from fastapi.responses import RedirectResponse, Response, StreamingResponse
from pydantic import BaseModel, ConfigDict, Field
from starlette.concurrency import run_in_threadpool
from starlette.websockets import WebSocketDisconnect

from bondstudio.api.deps import ServicesDep, client_address, get_viewer
from bondstudio.api.documents import read_model
from bondstudio.api.errors import ERROR_RESPONSES, ApiError, ErrorBody, Problem, problems_from_diagnostics
from bondstudio.api.http import StrictJSONRoute
from bondstudio.api.schemas import ModelIn
from bondstudio.core.diagnostics import ModelError
from bondstudio.services.origins import origin_allowed
from bondstudio.viewer import page
from bondstudio.viewer.kinematics import SceneError
from bondstudio.viewer.service import MAX_EXPORT_FRAMES, Viewer, export_frames, min_export_speed

log = logging.getLogger("bondstudio.viewer")

router = APIRouter(
    tags=["3D view"],
    route_class=StrictJSONRoute,
    responses={
        **{k: ERROR_RESPONSES[k] for k in (404, 422)},
        503: {"model": ErrorBody, "description": "The 3D view is off"},
    },
)

SessionId = Annotated[str, Path(pattern=r"^[A-Za-z0-9_-]{1,64}$", description="The editor tab's session id.")]

#: The subprotocol viser's page offers (viser closes any other version with 1002).
SUBPROTOCOL = "viser-v" + importlib.metadata.version("viser")


def _client(conn: Request | WebSocket) -> str:
    """The client address a request or socket came from (its sessions and sockets are counted;
    behind a trusted proxy, the address it forwarded: api/auth_guard.py)."""
    return client_address(conn)


def _page_headers(request: Request) -> dict[str, str]:
    """The headers of every ``/viser`` answer (see ``bondstudio.viewer.page``)."""
    return {
        "Content-Security-Policy": page.policy(request.headers.get("host")),
        "X-Content-Type-Options": "nosniff",
        "X-Frame-Options": "SAMEORIGIN",
    }


# -- viser's page and socket, same origin -------------------------------------------------------


@router.get("/viser", include_in_schema=False)
def viser_page_redirect(request: Request) -> RedirectResponse:
    query = request.url.query
    return RedirectResponse("/viser/" + (f"?{query}" if query else ""), status_code=307, headers=_page_headers(request))


@router.api_route("/viser/{path:path}", methods=["GET", "HEAD"], include_in_schema=False)
def viser_page(path: str, request: Request) -> Response:
    """viser's page and the files unpacked from it (``bondstudio.viewer.page``); else a 404."""
    headers = _page_headers(request)
    get_viewer(request, headers)
    asset = page.assets().get(path)
    if asset is None:
        raise ApiError(
            404,
            [
                Problem(
                    code="not-found",
                    message=f"the 3D view has no file {path[:100]!r}",
                    field="path",
                    hint="open /viser/ (the 3D view's page)",
                )
            ],
            headers=headers,
        )
    body = asset.body
    if asset.gzipped is not None and "gzip" in request.headers.get("accept-encoding", ""):
        body = asset.gzipped
        headers |= {"Content-Encoding": "gzip"}
    if asset.gzipped is not None:
        headers["Vary"] = "Accept-Encoding"
    tagged = path.startswith(page.ASSET_DIR + "/") and request.query_params.get("v") == page.version()
    headers["Cache-Control"] = "public, max-age=31536000, immutable" if tagged else "no-cache"
    return Response(body, media_type=asset.media_type, headers=headers)


@router.websocket("/viser")
async def viser_socket(websocket: WebSocket, services: ServicesDep) -> None:
    """Relay the page's socket to viser's, message for message, both ways (once its Origin,
    Host, version and the socket caps allow it)."""
    settings = services.settings
    if not origin_allowed(websocket.headers.get("origin"), websocket.headers.get("host"), settings.allowed_hosts):
        await websocket.close(code=1008, reason="cross-origin or unknown host: 3D view socket refused")
        return
    viewer = services.viewer
    if viewer is None or viewer.server is None:
        await websocket.close(code=1013, reason="the 3D view is not running")
        return
    offered = list(websocket.scope.get("subprotocols") or [])
    if SUBPROTOCOL not in offered:  # viser would close it the same way, and print a line for each
        await websocket.accept(subprotocol=next((p for p in offered if p.startswith("viser-v")), None))
        theirs = next((p[7:] for p in offered if p.startswith("viser-v")), "unknown")
        await websocket.close(code=1002, reason=f"Version mismatch. Client: {theirs[:40]}, Server: {SUBPROTOCOL[7:]}")
        return
    cap, client = services.viewer_sockets, _client(websocket)
    refused = cap.acquire(client)
    if refused is not None:
        log.warning("3D view: refused a socket of %s: %s", client, refused)
        await websocket.accept(subprotocol=SUBPROTOCOL)
        await websocket.close(code=1013, reason=refused[:120])
        return
    try:
        if viewer.loader is None:
            viewer.loader = _library_loader(services)
        await _relay(websocket, viewer)
    finally:
        cap.release(client)


async def _relay(websocket: WebSocket, viewer: Viewer) -> None:
    """Open viser's socket, accept the browser's, and pass every message on until one closes."""
    import websockets
    from websockets.typing import Subprotocol

    try:
        upstream = await websockets.connect(
            f"ws://127.0.0.1:{viewer.port}/",
            subprotocols=[Subprotocol(SUBPROTOCOL)],
            max_size=None,
            compression=None,
            open_timeout=10,
            ping_interval=None,
        )
    except Exception as exc:
        log.warning("3D view: cannot reach viser: %s", exc)
        await websocket.close(code=1011, reason="the 3D view's server did not answer")
        return
    await websocket.accept(subprotocol=upstream.subprotocol)

    async def browser_to_viser() -> None:
        while True:
            message = await websocket.receive()
            if message["type"] == "websocket.disconnect":
                return
            data = message.get("bytes")
            await upstream.send(data if data is not None else message.get("text", ""))

    async def viser_to_browser() -> None:
        async for data in upstream:
            if isinstance(data, bytes):
                await websocket.send_bytes(data)
            else:
                await websocket.send_text(data)

    tasks = [asyncio.create_task(browser_to_viser()), asyncio.create_task(viser_to_browser())]
    try:
        done, pending = await asyncio.wait(tasks, return_when=asyncio.FIRST_COMPLETED)
        for task in pending:
            task.cancel()
        for task in done:
            exc = task.exception()
            if exc is not None and not isinstance(exc, (WebSocketDisconnect, websockets.ConnectionClosed)):
                log.debug("3D view relay ended: %r", exc)
    finally:
        code, reason = upstream.close_code, upstream.close_reason
        await upstream.close()
        try:
            await websocket.close(code=code if code and code not in (1005, 1006) else 1000, reason=reason or "")
        except (RuntimeError, WebSocketDisconnect):
            pass  # the browser already closed


def _library_loader(services):
    """What ``/viser/?model=NAME`` shows: the library model, simulated with its own settings."""

    def load(name: str) -> dict:
        from bondstudio.solving.simulate import parameter_values, simulate

        doc = services.library.get(name)
        if doc.scene is None:
            raise LookupError(f"library model {name!r} has no scene")
        if not services.simulation_slots.acquire(timeout=services.settings.time_budget):
            raise TimeoutError("the server is busy with other simulations")
        try:
            r = simulate(doc, time_budget=services.settings.time_budget)
        finally:
            services.simulation_slots.release()
        units = {o.name: o.unit for o in doc.observers} | {k: o.unit for k, o in doc.outputs.items()}
        return {
            "scene": doc.scene,
            "t": r.t,
            "series": r.series,
            "name": doc.name,
            "units": units,
            "parameters": parameter_values(doc, list(doc.parameters)),
        }

    return load


# -- the editor's API -----------------------------------------------------------------------


class _Body(BaseModel):
    model_config = ConfigDict(extra="forbid")


class ResultIn(_Body):
    """A result the editor already has: times and the series the scene reads (or all of them)."""

    t: list[float] = Field(min_length=2)
    series: dict[str, list[float | None]]


class ShowRequest(_Body):
    """What a session shows: a model (with a ``scene``) and its result, given or to be simulated."""

    model: ModelIn
    parameters: dict[str, float] = Field(default_factory=dict, description="Parameter overrides (sliders).")
    result: ResultIn | None = Field(default=None, description="The result to show; omitted: simulate here.")
    t_end: float | None = Field(default=None, gt=0)
    points: int | None = Field(default=None, ge=2)


class TimeRequest(_Body):
    time: float = Field(ge=0, description="Simulated time (s) to show; clamped to the result's span.")
    playing: bool | None = Field(default=False, description="Play on from there (default: pause).")


class PlaybackRequest(_Body):
    playing: bool | None = None
    speed: float | None = Field(default=None, gt=0, le=100, description="Simulated seconds per second of playback.")
    loop: bool | None = None


class ViewerState(BaseModel):
    session: str
    revision: int = Field(description="Bumped by every new result.")
    name: str
    time: float
    t_end: float
    playing: bool
    speed: float
    loop: bool
    frames: int
    version: int = Field(description="Bumped by every change of time or playback.")
    clients: int = Field(default=0, description="Browsers showing this session.")
    series: list[str] = Field(default_factory=list, description="Series the scene reads.")


def _state(viewer: Viewer, session: str) -> ViewerState:
    state = viewer.state(session)
    if state is None:
        raise ApiError.one(
            404,
            "no-session",
            f"no 3D view session {session!r}",
            field="session",
            hint="POST a result to /api/viewer/{session}/result first",
        )
    s = viewer.session(session, create=False)
    state["series"] = list(s.motion.values) if s is not None and s.motion is not None else []
    return ViewerState(**state)


def _series_of(body: ResultIn, max_points: int, max_t_end: float) -> tuple[np.ndarray, dict[str, np.ndarray]]:
    """A posted result's times and series, checked: at most ``max_points`` finite times in
    ``[0, max_t_end]`` that never decrease and span some time, each series as long, its values
    finite or null (drawn as a gap). Anything else is a 422 naming the field."""
    n = len(body.t)
    if n > max_points:
        raise ApiError.one(
            422,
            "out-of-range",
            f"{n} points are more than the limit of {max_points}",
            field="result.t",
            hint="send at most that many output times (the 3D view shows at most 1000 frames)",
        )
    t = np.asarray(body.t, dtype=float)
    if not np.all(np.isfinite(t)):
        raise ApiError.one(422, "invalid-field", "result times must be finite numbers", field="result.t")
    if t[0] < 0 or t[-1] > max_t_end:
        raise ApiError.one(422, "out-of-range", f"result times must lie from 0 to {max_t_end:g} s", field="result.t")
    if np.any(np.diff(t) < 0) or not t[-1] > t[0]:
        raise ApiError.one(
            422, "invalid-field", "result times must not decrease, and must span some time", field="result.t"
        )
    series = {}
    for name, values in body.series.items():
        where = f"result.series.{name[:64]}"
        if len(values) != n:
            raise ApiError.one(
                422,
                "invalid-field",
                f"series {name[:64]!r} has {len(values)} values for {n} times",
                field=where,
                hint="send one value (or null) per time",
            )
        v = np.asarray([math.nan if x is None else x for x in values], dtype=float)
        if np.any(np.isinf(v)):
            raise ApiError.one(
                422,
                "invalid-field",
                f"series {name[:64]!r} has an infinite value",
                field=where,
                hint="send finite numbers, or null for a gap",
            )
        series[name] = v
    return t, series


@router.post("/api/viewer/{session}/result", response_model=ViewerState, summary="Show a result in the 3D view")
def show_in_viewer(session: SessionId, body: ShowRequest, services: ServicesDep, request: Request) -> ViewerState:
    """Give the session's 3D view a new result: every browser showing the session redraws at once
    and keeps its playback time. Without ``result`` the model is simulated here first (with
    ``parameters``, ``t_end``, ``points``); a scene expression that names no series of the
    result, or a model without a ``scene``, is a 422 naming the field."""
    from bondstudio.solving.simulate import parameter_values

    viewer = get_viewer(request)
    doc = read_model(body.model, services.settings)
    if doc.scene is None:
        raise ApiError.one(
            422,
            "no-scene",
            "the model has no scene section, so the 3D view has nothing to draw",
            field="model.scene",
            hint="add a scene (links, joints, pulleys, strings) to the model",
        )
    try:
        pars = parameter_values(doc, list(doc.parameters), body.parameters)
    except ModelError as exc:
        raise ApiError(422, problems_from_diagnostics(exc.diagnostics)) from None
    if body.result is not None:
        t, series = _series_of(body.result, services.settings.max_points, services.settings.max_t_end)
    else:
        t, series = _simulate(services, doc, body)
    try:
        units = {o.name: o.unit for o in doc.observers} | {k: o.unit for k, o in doc.outputs.items()}
        viewer.show(session, doc.scene, t, series, pars, name=doc.name, units=units, owner=_client(request))
    except SceneError as exc:
        raise ApiError(
            422, [Problem(code="scene-error", message=exc.message, field=f"model.{exc.field}", hint=exc.hint)]
        ) from None
    return _state(viewer, session)


class ModeRequest(_Body):
    """One mode of the linearised model to play (issue #14; see ``bondstudio.viewer.modes``)."""

    model: ModelIn
    parameters: dict[str, float] = Field(default_factory=dict, description="Parameter overrides (sliders).")
    at: dict[str, float] | Literal["equilibrium"] = Field(
        default_factory=lambda: {"t": 0.0}, description='The operating point: {"t": T} or "equilibrium".'
    )
    state: dict[str, float] | None = Field(
        default=None, description="The operating point's state by name (the linearisation's at.state); else from at."
    )
    eigenvalue: tuple[float, float] = Field(description="The mode's eigenvalue [re, im] (1/s).")
    shape: dict[str, tuple[float, float]] = Field(description="The mode's shape: state -> [re, im].")
    amplitude: float = Field(default=0.2, gt=0, le=1, description="Largest turn of a link (rad).")
    periods: int = Field(default=3, ge=1, le=10, description="Periods played (one a second), looped.")


@router.post("/api/viewer/{session}/mode", response_model=ViewerState, summary="Play a mode in the 3D view")
def play_mode(session: SessionId, body: ModeRequest, services: ServicesDep, request: Request) -> ViewerState:
    """Show one mode in the session's 3D view: the links swing in the mode's shape about the
    operating point (``state``, as the linearisation answered it, or the run's state at
    ``at.t``), one period a second, looped (until the next result is shown). 422 naming the
    field at fault: an unknown state in ``shape``, a ``state`` missing one, an equilibrium with
    no ``state``."""
    from bondstudio.solving.simulate import parameter_values
    from bondstudio.viewer.modes import mode_result, operating_state

    viewer = get_viewer(request)
    doc = read_model(body.model, services.settings)
    if doc.scene is None:
        raise ApiError.one(
            422, "no-scene", "the model has no scene section: no 3D view to play the mode in", field="model.scene"
        )
    try:
        x0 = body.state or operating_state(doc, body.parameters, _mode_time(body.at), services.settings.time_budget)
        shape = {k: list(v) for k, v in body.shape.items()}
        t, series = mode_result(doc, body.parameters, x0, list(body.eigenvalue), shape, body.amplitude, body.periods)
        pars = parameter_values(doc, list(doc.parameters), body.parameters)
        hz = abs(body.eigenvalue[1]) / (2 * math.pi)
        viewer.show(
            session, doc.scene, t, series, pars, name=f"{doc.name}: mode at {hz:.4g} Hz", owner=_client(request)
        )
    except ModelError as exc:
        raise ApiError(422, problems_from_diagnostics(exc.diagnostics)) from None
    except SceneError as exc:
        raise ApiError(
            422, [Problem(code="scene-error", message=exc.message, field=f"model.{exc.field}", hint=exc.hint)]
        ) from None
    viewer.set_playback(session, playing=True, loop=True)
    return _state(viewer, session)


def _mode_time(at: dict[str, float] | str) -> float:
    """The time of a mode's operating point (an equilibrium comes as the linearisation's ``state``)."""
    if isinstance(at, dict) and set(at) == {"t"} and math.isfinite(at["t"]) and at["t"] >= 0:
        return float(at["t"])
    if at == "equilibrium":
        raise ApiError.one(
            422,
            "no-operating-point",
            "an equilibrium has no time to simulate to: send the state the linearisation found",
            field="at",
            hint="send the linearisation's at.state as state",
        )
    raise ApiError.one(422, "invalid-field", 'at must be {"t": T} with T >= 0, or "equilibrium"', field="at")


def _simulate(services, doc, body: ShowRequest):
    from bondstudio.solving.simulate import SimulationTimeout, simulate

    s = services.settings
    t_end = body.t_end if body.t_end is not None else doc.simulation.t_end
    points = body.points if body.points is not None else doc.simulation.points
    if t_end > s.max_t_end:
        raise ApiError.one(
            422, "out-of-range", f"t_end {t_end:g} s is past the limit of {s.max_t_end:g} s", field="t_end"
        )
    if points > s.max_points:
        raise ApiError.one(422, "out-of-range", f"{points} points are past the limit of {s.max_points}", field="points")
    if not services.simulation_slots.acquire(timeout=s.time_budget):
        raise ApiError(
            503,
            [Problem(code="busy", message="the server is busy with other simulations", hint="try again in a moment")],
            headers={"Retry-After": "1"},
        )
    try:
        result = simulate(
            doc, parameters=body.parameters, t_end=body.t_end, points=body.points, time_budget=s.time_budget
        )
    except (ModelError, SimulationTimeout) as exc:
        raise ApiError(422, problems_from_diagnostics(exc.diagnostics, "model")) from None
    finally:
        services.simulation_slots.release()
    return result.t, result.series


@router.post("/api/viewer/{session}/time", response_model=ViewerState, summary="Scrub the 3D view")
def set_viewer_time(session: SessionId, body: TimeRequest, request: Request) -> ViewerState:
    """Show the session at ``time`` (the plot's cursor moved); pauses unless ``playing``."""
    viewer = get_viewer(request)
    _state(viewer, session)
    viewer.set_time(session, body.time, playing=body.playing)
    return _state(viewer, session)  # a 404 if the session went meanwhile


@router.post("/api/viewer/{session}/playback", response_model=ViewerState, summary="Play or pause the 3D view")
def set_viewer_playback(session: SessionId, body: PlaybackRequest, request: Request) -> ViewerState:
    viewer = get_viewer(request)
    _state(viewer, session)
    viewer.set_playback(session, playing=body.playing, speed=body.speed, loop=body.loop)
    return _state(viewer, session)


@router.get("/api/viewer/{session}", response_model=ViewerState, summary="The 3D view's playback state")
def get_viewer_state(session: SessionId, request: Request) -> ViewerState:
    """Where the session's playback is: poll it (or read ``/events``) to move the plot cursor."""
    return _state(get_viewer(request), session)


@router.get(
    "/api/viewer/{session}/events",
    summary="The playback state as server-sent events",
    response_class=StreamingResponse,
    responses={200: {"content": {"text/event-stream": {"schema": {"type": "string"}}}}},
)
async def viewer_events(session: SessionId, request: Request) -> StreamingResponse:
    """One ``data:`` line of the state (as ``GET /api/viewer/{session}``) whenever it changes, at
    most ten a second: the editor moves its plot cursor while the 3D view plays."""
    viewer = get_viewer(request)
    _state(viewer, session)

    async def stream():
        last = None
        while not await request.is_disconnected():
            state = viewer.state(session)
            if state is None:
                break
            key = (state["version"], state["revision"], state["clients"])
            if key != last:
                last = key
                yield f"data: {json.dumps(state)}\n\n"
            await asyncio.sleep(0.1)

    return StreamingResponse(stream(), media_type="text/event-stream", headers={"Cache-Control": "no-cache"})


@router.get(
    "/api/viewer/{session}/export",
    summary="Export the animation",
    responses={200: {"content": {"application/octet-stream": {}, "text/html": {}}}},
)
async def export_viewer(
    session: SessionId,
    request: Request,
    format: Literal["viser", "html"] = Query(
        "viser", description="viser: a .viser recording; html: a page that plays it with no server."
    ),
    speed: float | None = Query(None, gt=0, le=100, description="Default: the session's speed."),
) -> Response:
    """The session's animation baked into a file viser plays back on its own: a ``.viser``
    recording (for viser's player) or a self-contained HTML page for a course web site."""
    viewer = get_viewer(request)
    state = _state(viewer, session)
    if state.frames == 0:
        raise ApiError.one(404, "no-result", f"session {session!r} has no result to export", field="session")
    frames = export_frames(state.t_end, speed or state.speed)
    if frames > MAX_EXPORT_FRAMES:
        raise ApiError.one(
            422,
            "out-of-range",
            f"speed {speed or state.speed:g} makes {frames:.3g} frames of "
            f"{state.t_end:g} s, more than the limit of {MAX_EXPORT_FRAMES}",
            field="speed",
            hint=f"ask for a speed of at least {min_export_speed(state.t_end):.3g}",
        )
    try:
        data = await run_in_threadpool(viewer.export, session, format, speed=speed)
    except (LookupError, ValueError) as exc:  # the session went, or its speed changed meanwhile
        raise ApiError.one(422, "invalid-field", str(exc), field="speed") from None
    name = "".join(c if c.isalnum() else "-" for c in state.name).strip("-").lower()[:60] or "bondstudio"
    kind = "text/html; charset=utf-8" if format == "html" else "application/octet-stream"
    return Response(data, media_type=kind, headers={"Content-Disposition": f'attachment; filename="{name}.{format}"'})
