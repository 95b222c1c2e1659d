"""``/api/classroom``: exercises (strokes placed by hand, checked against SCAP) and the usual
fixes for causal problems. The step-by-step causality comes with ``/api/analyze`` (``steps``)."""

from __future__ import annotations

from typing import Any, Literal

from fastapi import APIRouter, Request
from pydantic import BaseModel, ConfigDict, Field

from bondstudio.analyses.classroom import check_strokes, suggest_fixes
from bondstudio.api.deps import ServicesDep
from bondstudio.api.documents import read_model
from bondstudio.api.errors import ERROR_RESPONSES
from bondstudio.api.http import StrictJSONRoute
from bondstudio.api.schemas import ModelIn
from bondstudio.services.running import analysis_budget, analysis_of, run_heavy
from bondstudio.settings import Settings

router = APIRouter(
    prefix="/api/classroom",
    tags=["classroom"],
    route_class=StrictJSONRoute,
    responses={k: ERROR_RESPONSES[k] for k in (413, 422)},
)


class CheckRequest(BaseModel):
    model_config = ConfigDict(extra="forbid")

    model: ModelIn
    strokes: dict[str, Literal["from", "to"] | None] = Field(
        default_factory=dict, description="The student's strokes: bond id -> the end bearing the stroke."
    )


class StrokeCheck(BaseModel):
    bond: str
    given: Literal["from", "to"] | None
    expected: Literal["from", "to"] | None
    correct: bool
    reason: str


class CheckResponse(BaseModel):
    checks: list[StrokeCheck]
    correct: int
    total: int


class FixesRequest(BaseModel):
    model_config = ConfigDict(extra="forbid")

    model: ModelIn


class Fix(BaseModel):
    label: str
    description: str
    resolves: bool = Field(description="Whether the fixed model is free of the problem (checked by analysing it).")
    diagnostic: dict[str, Any]
    model: dict[str, Any] = Field(description="The whole fixed document.")


class FixesResponse(BaseModel):
    fixes: list[Fix]


@router.post("/check", response_model=CheckResponse, summary="Check causal strokes placed by hand")
async def check_exercise(body: CheckRequest, request: Request, services: ServicesDep) -> dict:
    """Compare each bond's stroke with the one SCAP places; a wrong or missing one comes with the
    reason: the step that forced the stroke and the junction or two-port rule it went through. A
    stroke that SCAP chose freely (an algebraic loop) is right either way."""
    return await run_heavy(request.is_disconnected, services, _check, body, services.settings)


def _check(body: CheckRequest, settings: Settings) -> dict:
    doc = read_model(body.model, settings)
    with analysis_budget(settings.analysis_budget):
        analysis_of(doc)  # a malformed graph answers 422 naming the culprit
        checks = [c.to_dict() for c in check_strokes(doc, body.strokes)]
    return {"checks": checks, "correct": sum(c["correct"] for c in checks), "total": len(checks)}


@router.post("/fixes", response_model=FixesResponse, summary="Usual fixes for causal problems")
async def usual_fixes(body: FixesRequest, request: Request, services: ServicesDep) -> dict:
    """For each causal conflict and each storage element in derivative causality: a textbook fix
    (a compliance or a resistor inserted on the bond at fault) as a whole new document."""
    return await run_heavy(request.is_disconnected, services, _fixes, body, services.settings)


def _fixes(body: FixesRequest, settings: Settings) -> dict:
    doc = read_model(body.model, settings)
    with analysis_budget(settings.analysis_budget):  # (each fix is analysed too)
        analysis_of(doc)
        return {"fixes": suggest_fixes(doc)}
