"""``/api/fits``: fitting parameters to measured data (issue #16), run like a study.

``POST /api/fits`` checks the fit at once (422 naming the field: ``fit[1].parameter``,
``fit[0].min``, ``fit[0].start``, ``match[0].series``, ``match[0].column``, ``data.series.x``,
``data.t``, ``data.dataset``, ``window.t0``, ``model.elements[2].type``, ...) and answers 202 with
its id; the fit then runs in a thread of its own (see :mod:`bondstudio.services.fitting`).
``GET /api/fits/{id}`` tells how far it has come and gives the result once it is done. The
WebSocket ``/api/fits/{id}/progress`` streams it, as the studies' socket does::

    {"type": "progress", "id": ID, "status": "running", "iteration": 4, "cost": 0.0012, "evaluations": 13, ...}
    ...
    {"type": "finished", "id": ID, "status": "done", "result": {...}, ...}

Progress messages are coalesced (at most about 20 a second); the last is always the finished
fit (``done``, ``failed`` or ``cancelled``), and then the server closes the socket. A browser
page of another origin is refused (close code 1008). ``DELETE /api/fits/{id}`` cancels a fit:
it stops within one run of the model and keeps the best values it had found (``best``); a fit
started with a ``run`` id stops the same way by ``POST /api/runs/{run}/stop`` while it runs.
"""

from __future__ import annotations

from typing import Annotated

from fastapi import APIRouter, Path, Request, WebSocket
from fastapi.responses import JSONResponse

from bondstudio.analyses.fitting import Data, Fit, FitParameter, Match, data_of_dataset, validate
from bondstudio.api.deps import Services, ServicesDep, client_address
from bondstudio.api.documents import read_model
from bondstudio.api.errors import (
    ERROR_RESPONSES,
    HEAVY_RESPONSES,
    ApiError,
    ErrorBody,
    Problem,
    problems_from_diagnostics,
)
from bondstudio.api.http import StrictJSONRoute
from bondstudio.api.progress import stream_progress
from bondstudio.api.routers.study import series_names
from bondstudio.api.schemas_fit import FitRequest, FitStatus
from bondstudio.core.diagnostics import ModelError
from bondstudio.services.fitting import fit_manager
from bondstudio.services.running import analysis_of, run_heavy
from bondstudio.services.stopping import run_registry

router = APIRouter(
    prefix="/api/fits",
    tags=["fits"],
    route_class=StrictJSONRoute,
    responses={k: ERROR_RESPONSES[k] for k in (413, 422)},
)

FitId = Annotated[str, Path(min_length=1, max_length=64, description="The id POST /api/fits answered.")]


@router.post(
    "",
    status_code=202,
    response_model=FitStatus,
    summary="Start fitting parameters to measured data",
    responses={
        **HEAVY_RESPONSES,
        429: {"model": ErrorBody, "description": "As many fits as the server takes at once are running"},
    },
)
async def start_fit(body: FitRequest, request: Request, services: ServicesDep) -> JSONResponse:
    """Choose the ``fit`` parameters (within their bounds, in log scale where they span decades)
    so that the model's series match the measured columns (``match``, each with a weight) at
    the measured times within ``window``, by trust-region reflective least squares; every
    evaluation is one re-integration of the model analysed once. The fit is checked at once and
    then runs in the background: follow it with ``GET /api/fits/{id}`` or the WebSocket
    ``/api/fits/{id}/progress``.

    The result: the fitted values, their standard errors and correlations (from the Jacobian),
    the cost and each match's residual RMS, the fitted curves at the measured times, and in
    words each parameter these data cannot fix. Limits: ``BONDSTUDIO_MAX_FITS`` fits at once
    (beyond: 429), each within ``BONDSTUDIO_FIT_BUDGET`` seconds and its runs within the
    simulation time budget; at most 20,000 measured times."""
    client = client_address(request) if request.client else None
    return await run_heavy(request.is_disconnected, services, _start, body, services, client)


def _start(body: FitRequest, services: Services, client: str | None) -> JSONResponse:
    settings = services.settings
    doc = read_model(body.model, settings)
    if body.data.dataset is not None:
        try:
            data = data_of_dataset(doc, body.data.dataset)
        except ModelError as exc:
            raise ApiError(422, problems_from_diagnostics(exc.diagnostics)) from None
    else:
        assert body.data.t is not None and body.data.series is not None  # (the schema's validator)
        data = Data(tuple(body.data.t), {k: tuple(v) for k, v in body.data.series.items()})
    if data.t and max(data.t) > settings.max_t_end:
        raise ApiError.one(
            422,
            "out-of-range",
            f"the data reach t = {max(data.t):g} s, longer than the limit of {settings.max_t_end:g} s",
            field="data.t",
            hint="fit a shorter span, or raise BONDSTUDIO_MAX_T_END",
        )
    spec = Fit(
        doc,
        [FitParameter(p.parameter, p.min, p.max, p.start, p.log) for p in body.fit],
        [Match(m.series, m.column, m.weight) for m in body.match],
        data,
        window=(body.window.t0, body.window.t1),
        overrides=dict(body.parameters),
        settings=body.settings.model_dump(exclude={"max_evaluations"}, exclude_none=True),
        max_evaluations=body.settings.max_evaluations,
    )
    analysis = analysis_of(doc, seconds=settings.analysis_budget)
    if not analysis.ok:
        raise ApiError(422, problems_from_diagnostics(analysis.errors, "model"))
    try:
        validate(spec, series_names(analysis))
    except ModelError as exc:
        raise ApiError(422, problems_from_diagnostics(exc.diagnostics)) from None
    job = fit_manager(services).submit(spec, analysis, client, run=body.run, runs=run_registry(services))
    return JSONResponse(job.snapshot(), status_code=202, headers={"Location": f"/api/fits/{job.id}"})


@router.get(
    "/{fit_id}",
    response_model=FitStatus,
    summary="A fit: how far it has come, and its result",
    responses={404: ERROR_RESPONSES[404]},
)
def get_fit(fit_id: FitId, services: ServicesDep) -> JSONResponse:
    """``status`` (queued, running, done, failed, cancelled), the ``iteration``, ``cost`` and
    ``evaluations`` so far; the ``result`` once the fit is done (``best`` when it was stopped)."""
    return JSONResponse(fit_manager(services).get(fit_id).snapshot())


@router.delete("/{fit_id}", response_model=FitStatus, summary="Cancel a fit", responses={404: ERROR_RESPONSES[404]})
def cancel_fit(fit_id: FitId, services: ServicesDep) -> JSONResponse:
    """The fit stops within one run of the model (status ``cancelled``, its best values so far in
    ``best``). A finished fit is left as it is."""
    job = fit_manager(services).cancel(fit_id)
    return JSONResponse(job.snapshot())


@router.websocket("/{fit_id}/progress")
async def fit_progress(ws: WebSocket, fit_id: str, services: ServicesDep) -> None:
    """The fit's progress as it runs, then the finished fit (see the module's docstring)."""
    await stream_progress(ws, fit_id, fit_manager(services).get)


__all__ = ["Problem", "router"]
