"""``/api/analyze`` and ``/api/validate``: causality, SCAP steps, state equations, diagnostics."""

from __future__ import annotations

from fastapi import APIRouter, Request

from bondstudio.api.deps import ServicesDep
from bondstudio.api.documents import check_size, read_model
from bondstudio.api.errors import ERROR_RESPONSES
from bondstudio.api.http import StrictJSONRoute
from bondstudio.api.schemas import AnalyzeRequest, AnalyzeResponse, ValidateResponse
from bondstudio.core.diagnostics import ModelError
from bondstudio.model import parse_document
from bondstudio.services.running import analysis_budget, analysis_of, analyzed, run_heavy
from bondstudio.settings import Settings

router = APIRouter(
    prefix="/api", tags=["analysis"], route_class=StrictJSONRoute, responses={k: ERROR_RESPONSES[k] for k in (413, 422)}
)


@router.post("/analyze", response_model=AnalyzeResponse, summary="Analyse a model")
async def analyze_model(body: AnalyzeRequest, request: Request, services: ServicesDep) -> dict:
    """Causality per bond (the end bearing the stroke), the ordered SCAP steps with reasons, the
    states, the state equations in LaTeX and the diagnostics.

    A well-formed graph always answers 200, with ``ok: false`` and diagnostics when causality
    cannot be completed (a causal conflict): the strokes that could be placed are still given.
    A malformed model (unknown element type, broken bond, bad expression) answers 422 naming the
    element, bond and field. The analysis is cached by the model's topology; it runs on the
    heavy-work pool within ``BONDSTUDIO_ANALYSIS_BUDGET`` seconds (422 ``analysis-budget``).
    """
    return await run_heavy(request.is_disconnected, services, _analyze, body, services.settings)


def _analyze(body: AnalyzeRequest, settings: Settings) -> dict:
    doc = read_model(body.model, settings)
    with analysis_budget(settings.analysis_budget):  # (the LaTeX too)
        return analysis_of(doc, seconds=settings.analysis_budget).to_dict()


@router.post("/validate", response_model=ValidateResponse, summary="Validate a model")
async def validate_model(body: AnalyzeRequest, request: Request, services: ServicesDep) -> dict:
    """Check a document: its shape (the schema, after migrating an older version), its graph
    (element types, bonds, ports, expressions) and its causality. Answers 200 with every
    problem found, each naming the element, bond and document field at fault; a request that
    is not JSON or carries no model object is still a 422."""
    return await run_heavy(request.is_disconnected, services, _validate, body, services.settings)


def _validate(body: AnalyzeRequest, settings: Settings) -> dict:
    try:
        doc = parse_document(body.model)
    except ModelError as exc:
        return {"ok": False, "diagnostics": [d.to_dict() for d in exc.diagnostics]}
    check_size(doc, settings)  # the size limits still answer 422
    analysis = analyzed(doc, seconds=settings.analysis_budget)
    return {"ok": analysis.ok, "diagnostics": [d.to_dict() for d in analysis.diagnostics]}
