"""``/api/runs``: stopping a run in flight by the id its request gave (``run``).

``POST /api/simulate``, ``/api/power`` and ``/api/linearize`` take an optional ``run``, an id of
the client's choosing; while that work is in flight, ``POST /api/runs/{run}/stop`` stops it (202)
and the request answers what was computed so far, marked ``partial`` (see
:mod:`bondstudio.services.stopping`). An id that is not in flight answers 404, the same whoever
asks: ids are random tokens the client makes, so knowing one is the right to stop its work.
"""

from __future__ import annotations

from typing import Annotated, Literal

from fastapi import APIRouter, Path
from fastapi.responses import JSONResponse
from pydantic import BaseModel, Field

from bondstudio.api.deps import ServicesDep
from bondstudio.api.errors import ERROR_RESPONSES, ApiError
from bondstudio.api.http import StrictJSONRoute
from bondstudio.services.run_stops import stop_anywhere
from bondstudio.services.stopping import RUN_ID_PATTERN, run_registry
from bondstudio.services.workers import several_workers

router = APIRouter(prefix="/api/runs", tags=["simulation"], route_class=StrictJSONRoute)

RunPath = Annotated[str, Path(pattern=RUN_ID_PATTERN, description="The run id the request gave in its body (run).")]


class RunStopping(BaseModel):
    """A stop was asked of a run in flight: its request answers what it has computed so far."""

    run: str
    status: Literal["stopping"] = "stopping"
    detail: str = Field(description="What happens next, for people.")


@router.post(
    "/{run}/stop",
    status_code=202,
    response_model=RunStopping,
    summary="Stop a run in flight",
    responses={k: ERROR_RESPONSES[k] for k in (404, 422)},
)
async def stop_run(run: RunPath, services: ServicesDep) -> JSONResponse:
    """Stop the simulation, power view or linearisation whose request gave this ``run``: 202 when
    it was in flight (its request then answers within a fraction of a second: a simulation with
    the series computed so far, ``partial: true`` and ``stopped_at``), 404 when no run of that id
    is in flight (never started, or already answered). Cheap, on the event loop: a stop is not
    kept waiting behind the work it stops. With several workers the run may be another's: it is
    asked over the broker (a 404 then comes after about a second)."""
    registry = run_registry(services)
    if several_workers(services.settings):
        stopped = await stop_anywhere(run, registry, services.broker)
    else:
        stopped = registry.stop(run)
    if not stopped:
        raise ApiError.one(
            404,
            "not-found",
            "no run of this id is in flight (it has ended, or never started)",
            field="run",
            hint="a run can be stopped while its request is waiting for its answer",
        )
    return JSONResponse(
        RunStopping(run=run, detail="the run stops at its next step and answers what it computed so far").model_dump(),
        status_code=202,
    )
