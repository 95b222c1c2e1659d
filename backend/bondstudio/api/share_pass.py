"""The share pass: a share link's token lets a holder who is not signed in use the stateless
compute routes, so that the link opens in the editor for them (read-only: the bond graph with
its causality, the equations, runs and sliders), with accounts on.

The editor sends the token of the link it opened (``#shared=<token>``) in the header
:data:`SHARE_HEADER`; a browser's WebSocket cannot send headers, so the live channel offers the
subprotocols :data:`SHARE_PROTOCOL` and ``bondstudio.share.<token>``, and the server answers with
:data:`SHARE_PROTOCOL` alone (the token is never echoed; ``api/routers/live.py``).

The 3D view's page (``/viser/``, in the editor's iframe), its files, its socket (viser's own
client, which offers only viser's subprotocol), the playback's event stream and the export links
cannot send a header either: for them the editor sets the cookie :data:`SHARE_COOKIE` (paths
``/viser`` and ``/api/viewer``, ``SameSite=Strict``) before it shows the pane. The cookie is
read only on those paths, and only by a GET, a HEAD or a socket (whose Origin the 3D view's
socket checks): a request that changes something (a result shown, a scrub) still needs the
header, so the cookie never acts on its own for another site. Neither carrier puts the token in
a URL, so no access log holds it.

The pass is taken only by the gate of the compute routers (``create_app``): the element library,
analysis and validation, simulation, the power view, linearisation, a module's inner view,
stopping one's own run, the live channel and the 3D view (its sessions and sockets held to the
same caps per client address as everyone's: ``viewer/limits.py``). They read and write nothing of the store but the
link itself; every other route still needs a session (401 ``not-signed-in``), so a pass never
saves, lists, opens another model or reaches a class. Each request with a pass

- finds its link open at that moment (revoked, expired or its model deleted: 404
  ``share-link-gone``; an unknown token: 404 ``not-found``), so revoking a link stops its
  holder's next request, and a live channel opened with it is closed at once
  (``api/session_sockets.py``);
- takes one token of the client address's bucket (:data:`SHARED_RUNS_PER_MINUTE`, 429 with
  ``Retry-After``), as reading a link does, and then runs within the same limits and budgets
  as everyone's requests.

A request that carries a session is the session's: its CSRF check applies as before, and a
pass beside it changes nothing.
"""

from __future__ import annotations

from fastapi import WebSocketException
from starlette.requests import HTTPConnection

from bondstudio.accounts import shares
from bondstudio.accounts.sessions import Session
from bondstudio.api.auth_guard import check_csrf, client_address, current_session, not_signed_in
from bondstudio.services.problems import ApiError
from bondstudio.store import ModelStore, NotFound
from bondstudio.store.base import SavedModel

#: The header carrying the token of the share link the editor opened.
SHARE_HEADER = "X-BondStudio-Share"
#: The cookie carrying the token to the 3D view's page, files, socket, event stream and exports
#: (see the module): set by the editor, read by :func:`share_token` on those paths alone.
SHARE_COOKIE = "bondstudio_share"
#: The paths the cookie is read on (as ``api/viewer_forward.py`` sends to the viewer process).
VIEWER_PATHS = ("/viser/", "/api/viewer/")
#: The WebSocket subprotocol the server answers a socket opened with a share link; the browser
#: offers it beside ``bondstudio.share.<token>``.
SHARE_PROTOCOL = "bondstudio.share"


def _viewer_path(path: str) -> bool:
    return path == "/viser" or path.startswith(VIEWER_PATHS)


def share_token(conn: HTTPConnection) -> str | None:
    """The share link's token this request carries: its header, or a socket's subprotocol; on
    the 3D view's paths, for a GET, a HEAD or a socket, else :data:`SHARE_COOKIE`."""
    if conn.scope["type"] == "websocket":
        for offered in (conn.headers.get("sec-websocket-protocol") or "").split(","):
            name = offered.strip()
            if name.startswith(SHARE_PROTOCOL + "."):
                return name[len(SHARE_PROTOCOL) + 1 :] or None
    else:
        header = (conn.headers.get(SHARE_HEADER) or "").strip()
        if header:
            return header
    safe = conn.scope["type"] == "websocket" or conn.scope.get("method") in ("GET", "HEAD")
    if safe and _viewer_path(conn.scope["path"]):
        return (conn.cookies.get(SHARE_COOKIE) or "").strip() or None
    return None


def offers_share_protocol(conn: HTTPConnection) -> bool:
    """Whether a socket offered :data:`SHARE_PROTOCOL` (then its accept must name it)."""
    offered = (conn.headers.get("sec-websocket-protocol") or "").split(",")
    return any(name.strip() == SHARE_PROTOCOL for name in offered)


def open_shared_model(store: ModelStore, token: str) -> tuple[shares.Share, SavedModel]:
    """The open link ``token`` names and its model: 404 ``not-found`` for no link,
    ``share-link-gone`` for a revoked or expired one or one whose model was deleted."""
    share = shares.open_share(store.tables, token)
    try:
        model = store.get(share.model_id, include_deleted=True)
    except NotFound:  # purged from the trash (the link goes with it; a race at most)
        raise shares.gone("the shared model was deleted by its owner") from None
    if model.deleted_at:
        raise shares.gone("the shared model was deleted by its owner")
    return share, model


def _refusal(conn: HTTPConnection, error: ApiError) -> Exception:
    """An ApiError as the gate answers it: itself, or on a socket a close with its reason."""
    if conn.scope["type"] != "websocket":
        return error
    problem = error.problems[0]
    code = 1013 if error.status == 429 else 1008  # (1013: try again later)
    return WebSocketException(code=code, reason=f"{problem.code}: {problem.message}"[:120])


def take_share_pass(conn: HTTPConnection, token: str) -> shares.Share:
    """Let this request through on the share link ``token``: one token of the address's bucket,
    and the link open now (see the module). Sync: one short read of the store."""
    services = conn.app.state.services
    try:
        services.shared_runs.take(client_address(conn))
        share, _ = open_shared_model(services.store, token)
    except ApiError as exc:
        raise _refusal(conn, exc) from None
    conn.state.bondstudio_share = share
    return share


def signed_in_or_share_holder(conn: HTTPConnection) -> Session | shares.Share:
    """The gate of the compute routers (accounts on): the request's session (CSRF-checked, as
    every gate does), else the share pass it carries; 401 ``not-signed-in`` with neither."""
    session = current_session(conn)
    if session is not None:
        check_csrf(conn, session)
        return session
    token = share_token(conn)
    if token is None:
        raise not_signed_in(conn)
    return take_share_pass(conn, token)


__all__ = [
    "SHARE_COOKIE",
    "SHARE_HEADER",
    "SHARE_PROTOCOL",
    "VIEWER_PATHS",
    "offers_share_protocol",
    "open_shared_model",
    "share_token",
    "signed_in_or_share_holder",
    "take_share_pass",
]
