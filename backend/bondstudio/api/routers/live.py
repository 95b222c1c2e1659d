"""``/api/live``: the live channel (WebSocket) for slider dragging.

The client sends JSON text messages::

    {"type": "simulate", "id": 7, "model": DOC, "parameters": {"Ks1": 2000}, "t_end": 2, "points": 401}

``model`` is needed on the first message only; later ones may leave it out to reuse the last
model sent (a slider pull then sends just ``parameters``). ``t_end``, ``points``, ``method``,
``rtol``, ``atol``, ``max_step`` and ``series`` are as for ``POST /api/simulate``; ``id`` is any
number or string and is echoed back. A message may also ask for a linearisation beside the run,
``"linearize": {"inputs", "outputs", "at", "frequencies"}`` (as for ``POST /api/linearize``, with
the message's parameters): the result then carries ``linearization`` (that route's answer), or
``linearization: null`` and ``linearization_detail`` (the problems) when it failed. The server
answers each request it runs with::

    {"type": "result", "id": 7, "t": [...], "series": {...}, "columns": [...], "stats": {...}, "skipped": [5, 6]}
    {"type": "error",  "id": 7, "detail": [{"code", "message", "field", ...}], "skipped": []}

One simulation runs at a time per connection. Requests that arrive while one runs are not
queued: only the newest waits, and those it replaced are listed in the next answer's
``skipped``. So a fast drag never piles up work and the last position is always answered.
``{"type": "ping"}`` is answered with ``{"type": "pong"}``. A browser page of another origin
is refused (close code 1008). A share link's holder who is not signed in opens it with the
subprotocols ``bondstudio.share`` and ``bondstudio.share.<token>`` (``api/share_pass.py``); the
accept names ``bondstudio.share``.

``{"type": "stop", "id": 8}`` stops the run in flight (the editor's Stop button) and drops the
request waiting, if any. It is answered at once with
``{"type": "stopping", "id": 8, "run": 7, "skipped": [...]}`` (``run``: the id of the request it
stopped, null when none was running); the stopped request then answers its result as far as it
got, ``partial: true`` and ``stopped_at`` (the last time reached), or the error ``stopped`` when
it had computed nothing yet. The connection then takes the next request as before.
"""

from __future__ import annotations

import asyncio
import logging
import math
from typing import Annotated, Any, Literal

from fastapi import APIRouter, WebSocket, WebSocketDisconnect
from pydantic import Field, ValidationError
from starlette.concurrency import run_in_threadpool

from bondstudio.api.deps import Services, ServicesDep
from bondstudio.api.documents import read_model
from bondstudio.api.errors import ApiError, Problem, loads_strict, problems_from_validation
from bondstudio.api.http import same_origin
from bondstudio.api.schemas import ModelIn, Number, SimulationSettings
from bondstudio.api.schemas_linearize import LinearizeOptions
from bondstudio.api.share_pass import SHARE_PROTOCOL, offers_share_protocol
from bondstudio.core import budget
from bondstudio.core.budget import Deadline
from bondstudio.model import ModelDocument
from bondstudio.services.linearizing import linearize_within_limits
from bondstudio.services.running import SimulationOptions, dumps, result_data, run_simulation
from bondstudio.services.stopping import StopFlag

log = logging.getLogger("bondstudio.api.live")

router = APIRouter(tags=["live"])

RequestId = int | str | None


class LiveSimulate(SimulationSettings):
    """A simulate message of the live channel."""

    type: Literal["simulate"] = "simulate"
    id: Annotated[int | str | None, Field(union_mode="left_to_right")] = None
    model: ModelIn | None = None
    parameters: dict[str, Number] = Field(default_factory=dict)
    series: list[str] | None = Field(default=None, max_length=10_000)
    linearize: LinearizeOptions | None = None


class _Session:
    """The state of one connection: the last model sent, the newest waiting request and the
    one running (with its stop flag)."""

    def __init__(self, services: Services):
        self.services = services
        self.model_raw: dict[str, Any] | None = None
        self.model_version = 0
        self.doc: ModelDocument | None = None
        self.doc_version = -1
        self.pending: LiveSimulate | None = None
        self.skipped: list[RequestId] = []
        self.wake = asyncio.Event()
        self.running: LiveSimulate | None = None
        self.flag: StopFlag | None = None

    def compute(
        self, req: LiveSimulate, model_version: int, model_raw: dict | None, flag: StopFlag | None = None
    ) -> dict[str, Any]:
        """Run one request (in a worker thread) and return the answer; setting ``flag`` stops it
        (its answer is then what it computed so far, marked partial)."""
        with budget.working_within(Deadline(math.inf, flag)):
            return self._compute(req, model_version, model_raw)

    def stop(self) -> RequestId | None:
        """Stop the request running and drop the one waiting; the id of the one stopped, if any."""
        if self.pending is not None:
            self.skipped.append(self.pending.id)
            self.pending = None
        if self.running is None or self.flag is None:
            return None
        self.flag.stop()
        return self.running.id

    def _compute(self, req: LiveSimulate, model_version: int, model_raw: dict | None) -> dict[str, Any]:
        try:
            if model_version != self.doc_version:
                self.doc = None
                self.doc_version = model_version
                if model_raw is not None:
                    self.doc = read_model(model_raw, self.services.settings)
            if self.doc is None:
                raise ApiError.one(422, "missing-field", "send a model first: this connection has none", field="model")
            result = run_simulation(self.services, self.doc, SimulationOptions.of(req))
            data = result_data(result, req.series)
            beside = {} if data["partial"] else self.linearization(req)  # (a stopped run has no operating point)
            return {"type": "result", "id": req.id, **data, **beside}
        except ApiError as exc:
            return {"type": "error", "id": req.id, "detail": [p.model_dump() for p in exc.problems]}

    def linearization(self, req: LiveSimulate) -> dict[str, Any]:
        """The linearisation a request asked for beside its run, or the problems that stopped it."""
        if req.linearize is None or self.doc is None:
            return {}
        try:
            options = req.linearize.arguments(req.parameters)
            return {"linearization": linearize_within_limits(self.services, self.doc, **options)}
        except ApiError as exc:
            detail = [p.model_dump() for p in exc.problems]
            return {"linearization": None, "linearization_detail": detail}


async def _answer(session: _Session, req: LiveSimulate, skipped: list[RequestId]) -> bytes:
    """The answer to one request, as sent: its result, or an error in the channel's shape.

    An unexpected failure of the engine is logged (once, with its trace) and answered as an
    ``internal-error``; the connection keeps serving the requests after it.
    """
    flag = session.flag = StopFlag()
    session.running = req
    try:
        answer = await run_in_threadpool(session.compute, req, session.model_version, session.model_raw, flag)
        return dumps({**answer, "skipped": skipped})
    except Exception:
        log.exception("live channel: request %r failed unexpectedly", req.id)
        problem = Problem(
            code="internal-error",
            field="model",
            message="the server failed on this request; it has been logged",
            hint="change the model or its settings and try again; please report it",
        )
        return dumps({"type": "error", "id": req.id, "detail": [problem.model_dump()], "skipped": skipped})
    finally:
        flag.set()  # (a cancelled answer's thread stops too: the client has gone)
        session.running = session.flag = None


def _error(request_id: RequestId, problems: list[Problem]) -> bytes:
    return dumps({"type": "error", "id": request_id, "detail": [p.model_dump() for p in problems], "skipped": []})


@router.websocket("/api/live")
async def live(ws: WebSocket, services: ServicesDep) -> None:
    if not same_origin(ws):
        await ws.close(code=1008, reason="cross-origin WebSocket refused")
        return
    # a share link's holder offers the subprotocol (api/share_pass.py): a browser fails a socket
    # whose accept names none of those it offered
    await ws.accept(subprotocol=SHARE_PROTOCOL if offers_share_protocol(ws) else None)
    session = _Session(services)
    limit = services.settings.max_document_bytes

    async def send(data: bytes) -> None:
        await ws.send_text(data.decode())

    async def worker() -> None:
        while True:
            await session.wake.wait()
            session.wake.clear()
            req, session.pending = session.pending, None
            if req is None:
                continue
            skipped, session.skipped = session.skipped, []
            # the model is read here, not at receipt, so a newer model always wins
            answer = await _answer(session, req, skipped)
            try:
                await send(answer)
            except Exception:  # the client has gone: nothing more to answer
                return

    task = asyncio.create_task(worker())
    try:
        while True:
            message = await ws.receive()
            if message["type"] == "websocket.disconnect":
                break
            raw = message.get("text")
            if raw is None and message.get("bytes") is not None:
                raw = message["bytes"].decode("utf-8", errors="replace")
            if raw is None:
                continue
            if len(raw) > limit:
                await send(
                    _error(
                        None,
                        [
                            Problem(
                                code="too-large",
                                field="body",
                                message=f"the message is larger than the limit of {limit} bytes",
                            )
                        ],
                    )
                )
                continue
            try:
                data = loads_strict(raw)
            except ValueError as exc:
                await send(
                    _error(
                        None,
                        [Problem(code="invalid-json", field="body", message=f"the message is not valid JSON: {exc}")],
                    )
                )
                continue
            request_id = data.get("id") if isinstance(data, dict) else None
            if not isinstance(request_id, (int, str)) or isinstance(request_id, bool):
                request_id = None
            if isinstance(data, dict) and data.get("type") == "ping":
                await send(dumps({"type": "pong", "id": request_id}))
                continue
            if isinstance(data, dict) and data.get("type") == "stop":
                stopped = session.stop()
                skipped, session.skipped = session.skipped, []
                await send(dumps({"type": "stopping", "id": request_id, "run": stopped, "skipped": skipped}))
                continue
            try:
                req = LiveSimulate.model_validate(data)
            except ValidationError as exc:
                await send(
                    _error(
                        request_id,
                        problems_from_validation([{**e, "loc": ("body", *e["loc"])} for e in exc.errors()], data),
                    )
                )
                continue
            if req.model is not None:
                session.model_raw = req.model
                session.model_version += 1
            if session.pending is not None:
                session.skipped.append(session.pending.id)
            session.pending = req
            session.wake.set()
    except WebSocketDisconnect:
        pass
    finally:
        task.cancel()
        try:
            await task
        except (asyncio.CancelledError, Exception):
            pass
