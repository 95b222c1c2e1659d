"""``/api/classes/{class_id}/live``: following the teacher live (WebSocket).

The class's teacher leads: its editor sends JSON text messages::

    {"type": "open", "model": DOC, "name": "RLC circuit", "model_id": "..."}
    {"type": "parameters", "values": {"k": 2000, "b": 3.5}}     (every tuned value, each time)
    {"type": "step", "step": 4}                                 (-1: the start, no strokes)
    {"type": "time", "t": 1.25}                                 (the 3D view's time)
    {"type": "end"}

Each is validated (the document as ``POST /api/simulate`` reads it, within the same limits;
parameters finite numbers; the step an integer in range; the time finite) and relayed to the
class through ``bondstudio.accounts.following``; a refused one is answered ``{"type": "error",
"detail": [...]}`` and not relayed. A second connection of the teacher takes over: the first is
sent ``{"type": "taken-over"}`` and closed. Closing the connection ends the session.

Its students follow: they are sent ``live`` (``teacher: {id, name}``), then the latest state
(the model, parameters, step and time), then each change, latest-wins per kind, each with a
``seq``; ``end`` when the teacher ends (the socket stays open: a new ``live`` follows the next
session). A student's messages are refused (``ping`` is answered ``pong``). Anyone else, and a
browser page of another origin, is refused: close code 1008 with the reason.
"""

from __future__ import annotations

import asyncio
import contextlib
import logging
from collections.abc import AsyncIterator
from typing import Annotated, Any, Literal

from fastapi import APIRouter, WebSocket, WebSocketDisconnect
from pydantic import BaseModel, ConfigDict, Field, TypeAdapter, ValidationError
from starlette.concurrency import run_in_threadpool

from bondstudio.accounts.following import FollowRefused, Lead, NotInClass, OverBudget, Relay
from bondstudio.accounts.identity import User
from bondstudio.api.deps import Services, ServicesDep, get_user
from bondstudio.api.documents import read_model
from bondstudio.api.errors import ApiError, Problem, loads_strict, problems_from_validation
from bondstudio.api.http import same_origin
from bondstudio.api.schemas import ModelIn, Number
from bondstudio.services.running import dumps

log = logging.getLogger("bondstudio.api.follow")

router = APIRouter(tags=["classes"])

#: The step player's steps: -1 (the start) up to this.
MAX_STEP = 100_000
#: Parameters one message may carry, and the length of a name.
MAX_PARAMETERS = 10_000
NAME_LENGTH = 200

ParameterName = Annotated[str, Field(min_length=1, max_length=NAME_LENGTH)]


class _Message(BaseModel):
    model_config = ConfigDict(extra="forbid")


class OpenMessage(_Message):
    """The model the teacher opened."""

    type: Literal["open"]
    model: ModelIn
    name: str | None = Field(default=None, max_length=NAME_LENGTH, description="what the editor calls it")
    model_id: str | None = Field(default=None, max_length=NAME_LENGTH, description="its saved model, if any")


class ParametersMessage(_Message):
    """Every parameter value the teacher tuned (all of them each time: the newest replaces the rest)."""

    type: Literal["parameters"]
    values: dict[ParameterName, Number] = Field(max_length=MAX_PARAMETERS)


class StepMessage(_Message):
    """The step player's step (-1: the start, before the first)."""

    type: Literal["step"]
    step: int = Field(ge=-1, le=MAX_STEP)


class TimeMessage(_Message):
    """The 3D view's time."""

    type: Literal["time"]
    t: Number


class EndMessage(_Message):
    type: Literal["end"]


TeacherMessage = Annotated[
    OpenMessage | ParametersMessage | StepMessage | TimeMessage | EndMessage, Field(discriminator="type")
]
_TEACHER = TypeAdapter(TeacherMessage)


def _error(problems: list[Problem]) -> str:
    return dumps({"type": "error", "detail": [p.model_dump() for p in problems]}).decode()


def _problem(code: str, message: str, field: str = "body", hint: str | None = None) -> str:
    return _error([Problem(code=code, message=message, field=field, hint=hint)])


def read_message(raw: str, services: Services) -> dict[str, Any]:
    """A teacher's message as relayed, or :class:`ApiError` naming the field at fault."""
    limit = services.settings.max_document_bytes
    if len(raw) > limit:
        raise ApiError.one(413, "too-large", f"the message is larger than the limit of {limit} bytes", field="body")
    try:
        data = loads_strict(raw)
    except ValueError as exc:
        raise ApiError.one(400, "invalid-json", f"the message is not valid JSON: {exc}", field="body") from None
    if data == {"type": "ping"}:
        return data
    try:
        message = _TEACHER.validate_python(data)
    except ValidationError as exc:
        kind = data.get("type") if isinstance(data, dict) else None
        # (a field of a known type: its location without the union's tag, as in any route)
        errors = [{**e, "loc": ("body", *_untagged(e["loc"], kind))} for e in exc.errors()]
        raise ApiError(422, problems_from_validation(errors, data)) from None
    if isinstance(message, OpenMessage):
        read_model(message.model, services.settings)  # (its checks; the document goes as sent)
    return message.model_dump(exclude_none=True)


def _untagged(loc: tuple[Any, ...], kind: Any) -> tuple[Any, ...]:
    return loc[1:] if loc and loc[0] == kind else loc


async def _user(ws: WebSocket) -> User | None:
    try:
        return await get_user(ws)
    except ApiError:
        return None


@router.websocket("/api/classes/{class_id}/live")
async def follow_live(ws: WebSocket, class_id: str, services: ServicesDep) -> None:
    if not same_origin(ws):
        await ws.close(code=1008, reason="cross-origin WebSocket refused")
        return
    await ws.accept()
    user = await _user(ws)
    if user is None:
        await ws.close(code=1008, reason="not-signed-in: sign in first")
        return
    relay = Relay(services.broker, services.store.tables)
    try:
        if len(class_id) > NAME_LENGTH:  # (no class has such an id)
            raise NotInClass(f"you are not in class {class_id[:40]}...")
        role = await run_in_threadpool(relay.check, class_id, user, False)
    except FollowRefused as exc:
        await ws.close(code=1008, reason=f"{exc.code}: {exc}"[:120])
        return
    try:
        if role == "teacher":
            await _lead(ws, relay, class_id, user, services)
        else:
            await _follow(ws, relay, class_id, user)
    except (WebSocketDisconnect, FollowRefused):
        pass


async def _texts(ws: WebSocket) -> AsyncIterator[str]:
    """The socket's text messages until it closes."""
    while True:
        message = await ws.receive()
        if message["type"] == "websocket.disconnect":
            return
        raw = message.get("text")
        if raw is None and message.get("bytes") is not None:
            raw = message["bytes"].decode("utf-8", errors="replace")
        if raw is not None:
            yield raw


async def _lead(ws: WebSocket, relay: Relay, class_id: str, user: User, services: Services) -> None:
    async with relay.lead(class_id, user) as lead:
        reading = asyncio.create_task(_read_teacher(ws, lead, services))
        taken = asyncio.create_task(lead.taken_over.wait())
        try:
            done, _ = await asyncio.wait({reading, taken}, return_when=asyncio.FIRST_COMPLETED)
            if taken in done:
                with contextlib.suppress(Exception):
                    await ws.send_text(dumps({"type": "taken-over"}).decode())
                    await ws.close(code=1000, reason="another connection leads this live session now")
        finally:
            for task in (reading, taken):
                task.cancel()
                with contextlib.suppress(asyncio.CancelledError, Exception):
                    await task


async def _read_teacher(ws: WebSocket, lead: Lead, services: Services) -> None:
    async for raw in _texts(ws):
        try:
            message = read_message(raw, services)
            if message["type"] == "ping":
                await ws.send_text('{"type":"pong"}')
                continue
            lead.send(message)
        except ApiError as exc:
            await ws.send_text(_error(exc.problems))
            continue
        except OverBudget as exc:
            await ws.send_text(
                _problem(
                    "too-many-messages",
                    f"{exc}: this one was not relayed",
                    hint="send at most 20 a second of each kind",
                )
            )
            continue
        if message["type"] == "end":
            return


async def _follow(ws: WebSocket, relay: Relay, class_id: str, user: User) -> None:
    async with relay.follow(class_id, user) as follow:

        async def read() -> None:
            async for raw in _texts(ws):
                try:
                    ping = loads_strict(raw) == {"type": "ping"}
                except ValueError:
                    ping = False
                if ping:
                    await ws.send_text('{"type":"pong"}')
                else:
                    await ws.send_text(
                        _problem(
                            "teachers-only",
                            "only the class's teacher sends to its live session; its students follow it",
                        )
                    )

        async def write() -> None:
            while True:
                for message in await follow.batch():
                    await ws.send_text(dumps(message).decode())

        reading, writing = asyncio.create_task(read()), asyncio.create_task(write())
        try:
            await asyncio.wait({reading, writing}, return_when=asyncio.FIRST_COMPLETED)
        finally:
            for task in (reading, writing):
                task.cancel()
                with contextlib.suppress(asyncio.CancelledError, Exception):
                    await task
