"""``/api/simulate``: a model, parameter overrides, time span and solver options -> time series."""

from __future__ import annotations

from typing import Literal

from fastapi import APIRouter, Query, Request
from fastapi.responses import Response

from bondstudio.api.deps import Services, ServicesDep
from bondstudio.api.documents import read_model
from bondstudio.api.errors import HEAVY_RESPONSES
from bondstudio.api.http import StrictJSONRoute
from bondstudio.api.schemas import SimulateRequest, SimulateResponse
from bondstudio.pipeline.analysis import analyze
from bondstudio.pipeline.units import series_units
from bondstudio.services.running import SimulationOptions, dumps, result_data, run_heavy, run_simulation

router = APIRouter(
    prefix="/api",
    tags=["simulation"],
    route_class=StrictJSONRoute,
    responses=HEAVY_RESPONSES,
)


@router.post(
    "/simulate",
    response_model=SimulateResponse,
    summary="Simulate a model",
    responses={200: {"content": {"text/csv": {"schema": {"type": "string"}}}}},
)
async def simulate_model(
    body: SimulateRequest,
    request: Request,
    services: ServicesDep,
    format: Literal["json", "csv"] = Query("json", description="csv: the CLI's CSV (t, then the columns)."),
) -> Response:
    """Integrate the model with the given parameter overrides and settings (defaults: the
    model's own). The analysis is cached by topology, so a request that only changes
    parameters re-integrates without re-deriving. A simulation that runs past the wall-clock
    budget (``BONDSTUDIO_TIME_BUDGET``) is stopped and reported (422, code ``time-budget``), and
    so is one whose client disconnects. Runs on the heavy-work pool (503 when its queue is full).

    With ``run`` (an id of the client's choosing) the run can be stopped while it is in flight,
    ``POST /api/runs/{run}/stop``: it then answers 200 with the series up to the time it reached,
    ``partial: true`` and ``stopped_at`` (422 ``stopped`` when it was stopped before its first
    step; 409 when a run of that id is in flight already)."""
    return await run_heavy(request.is_disconnected, services, _simulate, body, services, format, run=body.run)


def _simulate(body: SimulateRequest, services: Services, format: str) -> Response:
    doc = read_model(body.model, services.settings)
    result = run_simulation(services, doc, SimulationOptions.of(body))
    if format == "csv":  # each column's header with its unit (thetaA [rad]), as the CLI writes it
        graph = analyze(doc).graph
        units = series_units(graph, doc.domain) if graph is not None else None
        return Response(result.to_csv(units), media_type="text/csv")
    # Serialised here with orjson: a result is tens of thousands of floats.
    return Response(dumps(result_data(result, body.series)), media_type="application/json")
