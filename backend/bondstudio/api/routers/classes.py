"""``/api/classes`` and ``/api/assignments``: a teacher's classes, their join codes, members and
assigned models and exercises; students' submissions, graded here; the teacher's dashboard and
its live socket (``/api/classes/{id}/dashboard/live``: a snapshot on connecting, then the whole
dashboard again after each change, with the change).

The rules are ``accounts/classes.py``'s; this file maps them to routes. ``POST
/api/classes/join`` sits outside the sign-in gate (``join_router``): signed in, it joins (the
session's CSRF token required as on every other change); not signed in, it makes a student
account from the e-mail, name and password given, signs it in and joins. A wrong code spends
one of the address's allowance of wrong codes (``services.join_codes``, counted in the store for
every worker: ``services/shared_limits.py``).
"""

from __future__ import annotations

import asyncio
import contextlib
import logging
from typing import Any

from fastapi import APIRouter, Request, Response, WebSocket, WebSocketDisconnect
from starlette.concurrency import run_in_threadpool

from bondstudio.accounts import classes as cl
from bondstudio.accounts.dashboard import dashboard
from bondstudio.accounts.identity import LOCAL, User
from bondstudio.accounts.policy import require_write
from bondstudio.accounts.sessions import Lifetimes, set_session_cookies, start_session
from bondstudio.accounts.submissions import assigned_document, grade, save_submission
from bondstudio.accounts.users import create_user
from bondstudio.api.auth_guard import check_csrf, client_address, current_session, request_is_https
from bondstudio.api.deps import CurrentUserDep, ServicesDep
from bondstudio.api.errors import HEAVY_RESPONSES, ErrorBody
from bondstudio.api.http import StrictJSONRoute, same_origin
from bondstudio.api.schemas_classes import (
    AssignmentCreate,
    AssignmentList,
    AssignmentOpened,
    AssignmentOut,
    ClassCreate,
    ClassList,
    ClassOut,
    Dashboard,
    JoinRequest,
    MemberList,
    SubmissionCreate,
    SubmissionOut,
)
from bondstudio.services.problems import ApiError
from bondstudio.services.running import run_heavy

log = logging.getLogger("bondstudio.api.classes")


def _responses(*codes: int) -> dict[int | str, dict[str, Any]]:
    text = {
        401: "Not signed in",
        403: "Not the class's teacher (teachers-only), or no CSRF token (csrf)",
        404: "No such class or assignment, or not one of yours",
        409: "Conflict",
        422: "The request is invalid; each problem names the field at fault",
        429: "Too many wrong join codes from this address (Retry-After)",
    }
    return {c: {"model": ErrorBody, "description": text[c]} for c in codes}


router = APIRouter(tags=["classes"], route_class=StrictJSONRoute, responses=_responses(401, 403, 404, 422))
join_router = APIRouter(tags=["classes"], route_class=StrictJSONRoute)


def _topic(class_id: str) -> str:
    return f"dashboard:{class_id}"


@router.post("/api/classes", response_model=ClassOut, status_code=201, summary="Create a class")
def create_class(body: ClassCreate, user: CurrentUserDep, services: ServicesDep) -> dict:
    """A new class taught by the asking teacher, with a new join code (403 ``teachers-only``)."""
    return cl.create_class(services.store.tables, user, body.name).to_dict()


@router.get("/api/classes", response_model=ClassList, summary="The classes I teach or am in")
def list_classes(user: CurrentUserDep, services: ServicesDep) -> dict:
    return {"classes": [c.to_dict() for c in cl.list_classes(services.store.tables, user)]}


@router.get("/api/classes/{class_id}", response_model=ClassOut, summary="One class")
def get_class(class_id: str, user: CurrentUserDep, services: ServicesDep) -> dict:
    """The class (its join code to its teacher only); 404 to anyone not in it."""
    return cl.class_for(services.store.tables, class_id, user).to_dict()


@router.post("/api/classes/{class_id}/join-code", response_model=ClassOut, summary="A new join code")
def renew_join_code(class_id: str, user: CurrentUserDep, services: ServicesDep) -> dict:
    """A new join code for the class; the old one stops working at once. Teacher only."""
    return cl.renew_join_code(services.store.tables, class_id, user).to_dict()


@join_router.post(
    "/api/classes/join",
    response_model=ClassOut,
    summary="Join a class with its code",
    responses=_responses(401, 403, 404, 409, 422, 429),
)
def join_class(body: JoinRequest, request: Request, response: Response, services: ServicesDep) -> dict:
    """Signed in: join the class whose code this is. Not signed in (accounts on): ``email``,
    ``name`` and ``password`` make a new student account, signed in by this answer's cookies.
    A wrong code is a 404 ``bad-join-code``; too many from one address a 429 (``Retry-After``),
    answered before the code is looked at."""
    tables = services.store.tables
    client = client_address(request)
    user: User | None = LOCAL if not services.settings.auth_enabled else None
    if user is None:
        session = current_session(request)
        if session is not None:
            check_csrf(request, session)
            user = session.user
    if user is None and not (body.email and body.password):
        raise ApiError.one(
            401,
            "not-signed-in",
            "sign in first, or give an e-mail, a name and a password to make a student account",
            field="email",
            hint="POST /api/auth/login, or send email, name and password with the code",
        )
    # One wrong code of the address's allowance, spent before the code is looked up (guesses sent
    # at once cannot all pass before one is counted) and given back when the code is right.
    services.join_codes.take(client)
    try:
        with tables.transaction() as tx:
            known = tx.one(
                "SELECT id FROM classes WHERE join_code = ? AND archived_at IS NULL", (cl.normal_code(body.code),)
            )
    except BaseException:
        services.join_codes.give_back(client)
        raise
    if known is None:
        raise ApiError.one(
            404, "bad-join-code", "no class has this join code", field="code", hint="check the code with your teacher"
        )
    services.join_codes.give_back(client)
    if user is None:
        assert body.email and body.password
        user = create_user(tables, body.email, body.name or "", body.password, "student")
        lifetimes = Lifetimes.of(services.settings)
        token, csrf = start_session(
            tables,
            user,
            lifetimes=lifetimes,
            user_agent=request.headers.get("user-agent", ""),
            address=client,
        )
        set_session_cookies(response, token, csrf, secure=request_is_https(request), lifetimes=lifetimes)
    joined = cl.join_class(tables, body.code, user)
    if joined.role == "student":
        services.broker.publish(_topic(joined.id), {"type": "member", "student_id": user.id})
    return joined.to_dict()


@router.get("/api/classes/{class_id}/members", response_model=MemberList, summary="The class's students")
def list_members(class_id: str, user: CurrentUserDep, services: ServicesDep) -> dict:
    return {"members": [m.to_dict() for m in cl.members(services.store.tables, class_id, user)]}


@router.delete("/api/classes/{class_id}/members/{user_id}", status_code=204, summary="Remove a student")
def remove_member(class_id: str, user_id: str, user: CurrentUserDep, services: ServicesDep) -> Response:
    """Take a student out of the class (teacher only); their submissions are kept."""
    cl.remove_member(services.store.tables, class_id, user_id, user)
    services.broker.publish(_topic(class_id), {"type": "member", "student_id": user_id})
    return Response(status_code=204)


@router.post(
    "/api/classes/{class_id}/assignments",
    response_model=AssignmentOut,
    status_code=201,
    summary="Assign a saved model or exercise",
)
def create_assignment(class_id: str, body: AssignmentCreate, user: CurrentUserDep, services: ServicesDep) -> dict:
    """Assign one of the teacher's saved models, at a revision (the latest when left out), as a
    model to look at or an exercise. Teacher only; the model must be theirs to change (an
    assigned model is readable by every student of the class)."""
    tables, store = services.store.tables, services.store
    cl.class_for(tables, class_id, user, teacher="assign models")
    # Who may write it first (a stranger learns nothing, not even that it is in the trash), then
    # whether it is in the trash (its owner is told so).
    require_write(tables, store.get(body.model_id, include_deleted=True), user)  # readable by the class once assigned
    store.get(body.model_id)
    revision = cl.model_revision(store, body.model_id, body.revision)
    a = cl.assign(tables, class_id, user, model_id=body.model_id, revision=revision, kind=body.kind, title=body.title)
    services.broker.publish(_topic(class_id), {"type": "assignment", "assignment_id": a.id})
    return a.to_dict()


@router.get("/api/classes/{class_id}/assignments", response_model=AssignmentList, summary="The class's assignments")
def list_assignments(class_id: str, user: CurrentUserDep, services: ServicesDep) -> dict:
    return {"assignments": [a.to_dict() for a in cl.class_assignments(services.store.tables, class_id, user)]}


@router.get("/api/assignments/{assignment_id}", response_model=AssignmentOpened, summary="Open an assignment")
def open_assignment(assignment_id: str, user: CurrentUserDep, services: ServicesDep) -> dict:
    """The assignment with its model document at the assigned revision (read-only: a student
    saves a copy of their own with ``POST /api/models``)."""
    a, role = cl.assignment_for(services.store.tables, assignment_id, user)
    model = services.store.get(a.model_id, include_deleted=True)
    return {**a.to_dict(), "role": role, "model_name": model.name, "document": assigned_document(services.store, a)}


@router.delete("/api/assignments/{assignment_id}", status_code=204, summary="Remove an assignment")
def delete_assignment(assignment_id: str, user: CurrentUserDep, services: ServicesDep) -> Response:
    a, _ = cl.assignment_for(services.store.tables, assignment_id, user)
    cl.unassign(services.store.tables, assignment_id, user)
    services.broker.publish(_topic(a.class_id), {"type": "assignment", "assignment_id": a.id})
    return Response(status_code=204)


@router.post(
    "/api/assignments/{assignment_id}/submissions",
    response_model=SubmissionOut,
    status_code=201,
    summary="Submit an attempt at an exercise",
    responses={**_responses(409), 503: HEAVY_RESPONSES[503]},
)
async def submit(
    assignment_id: str, body: SubmissionCreate, request: Request, user: CurrentUserDep, services: ServicesDep
) -> dict:
    """The strokes placed and the time taken; graded here with the classroom checker on the
    assigned revision (no verdict is taken from the client), saved, and sent to the teacher's
    dashboard. 409 ``not-an-exercise`` for a model assignment."""
    tables, store = services.store.tables, services.store
    a, _ = await run_in_threadpool(cl.assignment_for, tables, assignment_id, user)
    if a.kind != "exercise":
        raise ApiError.one(
            409,
            "not-an-exercise",
            f"assignment {a.title!r} is a model to look at, not an exercise",
            field="assignment_id",
        )
    document = await run_in_threadpool(assigned_document, store, a)
    result = await run_heavy(
        request.is_disconnected, services, grade, document, body.strokes, services.settings.analysis_budget
    )
    sub = await run_in_threadpool(save_submission, tables, a, user, body.strokes, result, body.seconds)
    stuck = result.get("stuck") or {}
    services.broker.publish(
        _topic(a.class_id),
        {
            "type": "submission",
            "assignment_id": a.id,
            "student_id": user.id,
            "submission_id": sub.id,
            "done": bool(result["done"]),
            "bond": stuck.get("bond"),
            "at": sub.created_at,
        },
    )
    return {k: v for k, v in sub.to_dict().items() if k != "strokes"}


@router.get("/api/classes/{class_id}/dashboard", response_model=Dashboard, summary="The class's dashboard")
def get_dashboard(class_id: str, user: CurrentUserDep, services: ServicesDep) -> dict:
    """Per exercise, per student: done / stuck (on which bond, the checker's reason) / not
    started, attempts and time; the most common wrong stroke. Teacher only."""
    return dashboard(services.store.tables, class_id, user)


@router.websocket("/api/classes/{class_id}/dashboard/live")
async def dashboard_live(ws: WebSocket, class_id: str, user: CurrentUserDep, services: ServicesDep) -> None:
    """The dashboard, live: ``{"type": "snapshot", "dashboard"}`` on connecting, then
    ``{"type": "change", "change", "dashboard"}`` after each submission, member or assignment
    (``change`` is what happened). Teacher only (else closed with 1008); the page's own origin only."""
    if not same_origin(ws):
        await ws.close(code=1008, reason="cross-origin WebSocket refused")
        return
    tables = services.store.tables
    try:
        await run_in_threadpool(cl.class_for, tables, class_id, user, teacher="see the dashboard")
    except ApiError as exc:
        await ws.close(code=1008, reason=str(exc)[:120])
        return
    await ws.accept()
    async with services.broker.subscribe(_topic(class_id)) as inbox:  # before the snapshot: nothing is missed
        snapshot = await run_in_threadpool(dashboard, tables, class_id, user)
        await ws.send_json({"type": "snapshot", "dashboard": snapshot})

        async def relay() -> None:
            async for change in inbox:
                board = await run_in_threadpool(dashboard, tables, class_id, user)
                await ws.send_json({"type": "change", "change": change, "dashboard": board})

        async def listen() -> None:
            with contextlib.suppress(WebSocketDisconnect):
                while True:
                    message = await ws.receive()
                    if message["type"] == "websocket.disconnect":
                        return

        tasks = [asyncio.ensure_future(relay()), asyncio.ensure_future(listen())]
        try:
            done, pending = await asyncio.wait(tasks, return_when=asyncio.FIRST_COMPLETED)
            for t in pending:
                t.cancel()
            for t in done:
                exc = t.exception()
                if exc is not None and not isinstance(exc, WebSocketDisconnect | RuntimeError):
                    log.warning("dashboard socket ended: %r", exc)
        finally:
            for t in tasks:
                t.cancel()
            with contextlib.suppress(Exception):
                await ws.close()
