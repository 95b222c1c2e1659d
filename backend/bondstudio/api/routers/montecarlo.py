"""``/api/montecarlo``: parameters drawn from distributions, the band of the outputs they give.

A Monte Carlo study runs as a parameter study does (``/api/studies``: the same process pool or
Dask cluster, limits, budget and 429s, the same status and WebSocket progress stream) with the
drawn samples in place of a grid. ``POST`` checks it at once (422 naming
``distributions[0].std``, ``outputs[1]``, ``samples``, ...) and answers 202 with its id.
"""

from __future__ import annotations

from typing import Annotated

from fastapi import APIRouter, Path, Request, WebSocket
from fastapi.responses import JSONResponse

from bondstudio.analyses.montecarlo import Distribution, MonteCarlo, run_montecarlo, validate
from bondstudio.api.deps import Services, ServicesDep, StudiesDep, client_address
from bondstudio.api.documents import read_model
from bondstudio.api.errors import ERROR_RESPONSES, ApiError, ErrorBody, Problem, problems_from_diagnostics
from bondstudio.api.http import StrictJSONRoute
from bondstudio.api.progress import stream_progress
from bondstudio.api.routers.study import in_settings, series_names, with_overrides
from bondstudio.api.schemas_montecarlo import MonteCarloRequest, MonteCarloStatus
from bondstudio.core.diagnostics import ModelError
from bondstudio.services.jobs import StudyManager
from bondstudio.services.running import SimulationOptions, analysis_of, check_limits, run_heavy

KIND = "montecarlo"

router = APIRouter(
    prefix="/api/montecarlo",
    tags=["studies"],
    route_class=StrictJSONRoute,
    responses={k: ERROR_RESPONSES[k] for k in (413, 422)},
)

StudyId = Annotated[str, Path(min_length=1, max_length=64, description="The id POST /api/montecarlo answered.")]


@router.post(
    "",
    status_code=202,
    response_model=MonteCarloStatus,
    summary="Start a Monte Carlo study",
    responses={429: {"model": ErrorBody, "description": "As many studies as the server (or one client) takes"}},
)
async def start_montecarlo(
    body: MonteCarloRequest, request: Request, services: ServicesDep, studies: StudiesDep
) -> JSONResponse:
    """Run the model ``samples`` times at parameters drawn from ``distributions`` (seeded by
    ``seed``) and summarise each output over time: mean, standard deviation, the 5, 50 and 95 %
    points, and the first runs as they are. Limits as for ``/api/studies`` (``samples`` counts
    against ``BONDSTUDIO_MAX_STUDY_RUNS``); follow it with ``GET /api/montecarlo/{id}`` or the
    WebSocket ``/api/montecarlo/{id}/progress``; cancel it with ``DELETE``."""
    client = client_address(request) if request.client else None
    return await run_heavy(request.is_disconnected, services, _start, body, services, studies, client)


def _start(body: MonteCarloRequest, services: Services, studies: StudyManager, client: str | None) -> JSONResponse:
    settings = services.settings
    if body.samples > settings.max_study_runs:
        raise ApiError.one(
            422,
            "too-many-runs",
            f"{body.samples} samples are more than the limit of {settings.max_study_runs} runs",
            field="samples",
            hint="draw fewer samples, or raise BONDSTUDIO_MAX_STUDY_RUNS",
        )
    doc = with_overrides(read_model(body.model, settings), body.parameters)
    try:
        check_limits(doc, SimulationOptions(parameters={}, **body.settings.model_dump()), services)
    except ApiError as exc:
        raise in_settings(exc) from None
    mc = MonteCarlo(
        doc,
        [Distribution(d.parameter, d.kind, d.mean, d.std, d.min, d.max) for d in body.distributions],
        list(body.outputs),
        body.samples,
        body.seed,
        settings={**body.settings.model_dump(exclude_none=True), "time_budget": settings.time_budget},
    )
    try:
        validate(mc)
    except ModelError as exc:
        raise ApiError(422, problems_from_diagnostics(exc.diagnostics)) from None
    analysis = analysis_of(doc, seconds=settings.analysis_budget)
    if not analysis.ok:
        raise ApiError(422, problems_from_diagnostics(analysis.errors, "model"))
    names = set(series_names(analysis))
    unknown = [
        Problem(
            code="unknown-series",
            field=f"outputs[{i}]",
            message=f"outputs[{i}]: the model's results have no series {y!r}",
            hint="a state, observer or output, or a bond's e, f or P (b3.P), or a storage's E",
        )
        for i, y in enumerate(body.outputs)
        if y not in names
    ]
    if unknown:
        raise ApiError(422, unknown)
    job = studies.submit(mc, client, run_montecarlo, KIND, "/api/montecarlo/{id}/progress")
    return JSONResponse(job.snapshot(), status_code=202, headers={"Location": f"/api/montecarlo/{job.id}"})


@router.get(
    "/{study_id}",
    response_model=MonteCarloStatus,
    summary="A Monte Carlo study: how far it has come, and its band",
    responses={404: ERROR_RESPONSES[404]},
)
def get_montecarlo(study_id: StudyId, studies: StudiesDep) -> JSONResponse:
    """``status`` (queued, running, done, failed, cancelled), runs ``done`` of ``total``; the
    ``result`` once it is done (with what had run when it was cancelled)."""
    return JSONResponse(studies.get(study_id, KIND).snapshot())


@router.delete(
    "/{study_id}",
    response_model=MonteCarloStatus,
    summary="Cancel a Monte Carlo study",
    responses={404: ERROR_RESPONSES[404]},
)
def cancel_montecarlo(study_id: StudyId, studies: StudiesDep) -> JSONResponse:
    """Runs that have not started are dropped; running ones finish."""
    return JSONResponse(studies.cancel(study_id, KIND).snapshot())


@router.websocket("/{study_id}/progress")
async def montecarlo_progress(ws: WebSocket, study_id: str, studies: StudiesDep) -> None:
    """The study's progress as it runs, then the finished study with its band."""
    await stream_progress(ws, study_id, lambda i: studies.get(i, KIND))
