"""``/api/studies``: parameter studies, a design aid (one or two parameters over a grid, one measure).

``POST /api/studies`` checks the study at once (422 naming the field: ``axes[0].parameter``,
``measure.signal``, ``settings.points``, ``model.elements[2].type``, ...) and answers 202 with its
id; the runs go to a process pool in the background. ``GET /api/studies/{id}`` tells how far it
has come and gives the result once it is done. The WebSocket ``/api/studies/{id}/progress``
streams it for a progress bar::

    {"type": "progress", "id": ID, "status": "running", "done": 12, "total": 40, ...}
    ...
    {"type": "finished", "id": ID, "status": "done", "done": 40, "total": 40, "result": {...}, ...}

Progress messages are coalesced (at most about 20 a second); the last message is always the
finished study (``done``, ``failed`` or ``cancelled``) with its result, and then the server
closes the socket. As for the live channel, a browser page of another origin is refused (close
code 1008). ``DELETE /api/studies/{id}`` cancels a study.
"""

from __future__ import annotations

from typing import Annotated

from fastapi import APIRouter, Path, Request, WebSocket
from fastapi.responses import JSONResponse

from bondstudio.analyses.study import MEASURES, Axis, Measure, Study, validate
from bondstudio.api.deps import Services, ServicesDep, StudiesDep, client_address
from bondstudio.api.documents import read_model
from bondstudio.api.errors import ERROR_RESPONSES, ApiError, ErrorBody, Problem, problems_from_diagnostics
from bondstudio.api.http import StrictJSONRoute
from bondstudio.api.progress import stream_progress
from bondstudio.api.schemas_power import MeasureInfo, StudyRequest, StudyStatus
from bondstudio.core.diagnostics import ModelError
from bondstudio.model import ModelDocument
from bondstudio.pipeline.analysis import Analysis
from bondstudio.services.jobs import StudyManager
from bondstudio.services.running import SimulationOptions, analysis_of, check_limits, run_heavy

router = APIRouter(
    prefix="/api/studies",
    tags=["studies"],
    route_class=StrictJSONRoute,
    responses={k: ERROR_RESPONSES[k] for k in (413, 422)},
)


StudyId = Annotated[str, Path(min_length=1, max_length=64, description="The id POST /api/studies answered.")]


@router.get("/measures", response_model=list[MeasureInfo], summary="The measures a study can take of each run")
def list_measures() -> list[MeasureInfo]:
    """Every kind of measure, what it measures and the fields of ``measure`` it needs."""
    return [MeasureInfo(kind=m.kind, description=m.description, needs=list(m.needs)) for m in MEASURES.values()]


@router.post(
    "",
    status_code=202,
    response_model=StudyStatus,
    summary="Start a parameter study",
    responses={
        429: {
            "model": ErrorBody,
            "description": "As many studies as the server (or one client) takes are running or waiting",
        }
    },
)
async def start_study(body: StudyRequest, request: Request, services: ServicesDep, studies: StudiesDep) -> JSONResponse:
    """Run the model over a grid of one or two parameters (axes given as ``values`` or as
    ``start``, ``stop``, ``count``), taking one measure of each run (see ``GET
    /api/studies/measures``). The study is checked at once; the runs then go to a process pool
    in the background. Follow it with ``GET /api/studies/{id}`` or the WebSocket
    ``/api/studies/{id}/progress``.

    Limits: at most ``BONDSTUDIO_MAX_STUDY_RUNS`` points in the grid, each run within the
    simulation limits and time budget; ``BONDSTUDIO_MAX_STUDIES`` studies run at once and as
    many more may wait (beyond that: 429), and one client address may have
    ``BONDSTUDIO_CLIENT_STUDIES`` running or waiting (429 ``client-limit``). A study whose first
    runs all fail or all run past the time budget, or that uses (or is on a pace to use) its
    ``BONDSTUDIO_STUDY_BUDGET`` seconds, is stopped (status ``failed``, the reason in ``detail``).
    """
    client = client_address(request) if request.client else None
    return await run_heavy(request.is_disconnected, services, _start, body, services, studies, client)


def _start(body: StudyRequest, services: Services, studies: StudyManager, client: str | None) -> JSONResponse:
    settings = services.settings
    size = 1
    for axis in body.axes:
        size *= axis.size()
    if size > settings.max_study_runs:
        sizes = " x ".join(str(a.size()) for a in body.axes)
        raise ApiError(
            422,
            [
                Problem(
                    code="too-many-runs",
                    field="axes",
                    message=f"the grid has {sizes} = {size} points, more than the limit of {settings.max_study_runs}",
                    hint="use fewer values, or raise BONDSTUDIO_MAX_STUDY_RUNS",
                )
            ],
        )
    doc = read_model(body.model, settings)
    doc = with_overrides(doc, body.parameters)
    opts = SimulationOptions(parameters={}, **body.settings.model_dump())
    try:
        check_limits(doc, opts, services)
    except ApiError as exc:
        raise in_settings(exc) from None
    study = Study(
        doc,
        [Axis(a.parameter, a.grid()) for a in body.axes],
        Measure(body.measure.kind, body.measure.signal, body.measure.other),
        {**body.settings.model_dump(exclude_none=True), "time_budget": settings.time_budget},
    )
    try:
        validate(study)
    except ModelError as exc:
        raise ApiError(422, problems_from_diagnostics(exc.diagnostics)) from None
    analysis = analysis_of(doc, seconds=settings.analysis_budget)
    if not analysis.ok:
        raise ApiError(422, problems_from_diagnostics(analysis.errors, "model"))
    _check_signals(study.measure, analysis)
    job = studies.submit(study, client)
    return JSONResponse(job.snapshot(), status_code=202, headers={"Location": f"/api/studies/{job.id}"})


@router.get(
    "/{study_id}",
    response_model=StudyStatus,
    summary="A study: how far it has come, and its result",
    responses={404: ERROR_RESPONSES[404]},
)
def get_study(study_id: StudyId, studies: StudiesDep) -> JSONResponse:
    """``status`` (queued, running, done, failed, cancelled), runs ``done`` of ``total``; the
    ``result`` once the study is done (with what had run when it was cancelled)."""
    return JSONResponse(studies.get(study_id).snapshot())


@router.delete(
    "/{study_id}", response_model=StudyStatus, summary="Cancel a study", responses={404: ERROR_RESPONSES[404]}
)
def cancel_study(study_id: StudyId, studies: StudiesDep) -> JSONResponse:
    """Runs that have not started are dropped; running ones finish. A finished study is left as it is."""
    job = studies.cancel(study_id)
    return JSONResponse(job.snapshot())


@router.websocket("/{study_id}/progress")
async def study_progress(ws: WebSocket, study_id: str, studies: StudiesDep) -> None:
    """The study's progress as it runs, then the finished study (see the module's docstring)."""
    await stream_progress(ws, study_id, studies.get)


# -- checks --------------------------------------------------------------------------------------


def with_overrides(doc: ModelDocument, overrides: dict[str, float]) -> ModelDocument:
    """The document with some parameters set to numbers (422 naming an unknown one)."""
    if not overrides:
        return doc
    unknown = [n for n in overrides if n not in doc.parameters]
    if unknown:
        known = ", ".join(doc.parameters) or "none"
        raise ApiError(
            422,
            [
                Problem(
                    code="unknown-parameter",
                    field=f"parameters.{n}",
                    message=f"parameters.{n}: the model has no parameter {n!r}",
                    hint=f"parameters: {known}",
                )
                for n in unknown
            ],
        )
    params = {
        n: (p.model_copy(update={"value": float(overrides[n])}) if n in overrides else p)
        for n, p in doc.parameters.items()
    }
    return doc.model_copy(update={"parameters": params})


def in_settings(exc: ApiError) -> ApiError:
    """Limits checked as for a simulation, placed in the study's ``settings``."""
    for p in exc.problems:
        if p.field and not p.field.startswith("model."):
            p.field = f"settings.{p.field}"
    return exc


def series_names(analysis: Analysis) -> list[str]:
    """The series every result of this analysis has (as ``simulation._result`` names them)."""
    graph, system, _ = analysis.simulable()
    names = [st.name for st in system.states] + list(system.outputs)
    for bond in graph.bonds:
        names += [f"{bond}.e", f"{bond}.f", f"{bond}.P"]
    names += [
        f"{el.id}.E" for el in graph.elements.values() if not el.spec.is_junction and el.spec.category == "storage"
    ]
    return names


def _check_signals(measure: Measure, analysis: Analysis) -> None:
    names = set(series_names(analysis))
    problems = []
    for field in MEASURES[measure.kind].needs:
        value = getattr(measure, field)
        if value not in names:
            shown = ", ".join(sorted(n for n in names if "." not in n)[:30])
            problems.append(
                Problem(
                    code="unknown-series",
                    field=f"measure.{field}",
                    message=f"measure.{field}: the model's results have no series {value!r}",
                    hint=f"a state, observer or output ({shown}), or a bond's e, f or P (b3.P), or a storage's E",
                )
            )
    if problems:
        raise ApiError(422, problems)
