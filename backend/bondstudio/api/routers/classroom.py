"""``/api/classroom``: exercises (strokes placed by hand, checked against SCAP) and the usual
fixes for causal problems. The step-by-step causality comes with ``/api/analyze`` (``steps``)."""

from __future__ import annotations

from typing import Any, Literal

from fastapi import APIRouter, Request
from pydantic import BaseModel, ConfigDict, Field

from bondstudio.analyses.assignments import MAX_ASSIGNMENTS, other_assignments
from bondstudio.analyses.classroom import check_strokes, suggest_fixes
from bondstudio.api.deps import ServicesDep
from bondstudio.api.documents import read_model
from bondstudio.api.errors import ERROR_RESPONSES
from bondstudio.api.http import StrictJSONRoute
from bondstudio.api.schemas import Definition, Diagnostic, Equation, ModelIn, Stroke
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
    status: Literal["correct", "wrong", "open"] = Field(
        description="'correct' (consistent with the student's other strokes and the rules), 'wrong', or 'open' "
        "(no stroke placed)."
    )


class CheckResponse(BaseModel):
    checks: list[StrokeCheck]
    correct: int
    total: int


class AssignmentsRequest(BaseModel):
    model_config = ConfigDict(extra="forbid")

    model: ModelIn
    limit: int = Field(default=16, ge=1, le=MAX_ASSIGNMENTS, description="At most this many assignments.")
    equations: bool = Field(default=True, description="Derive each assignment's state equations.")


class CausalAssignment(BaseModel):
    strokes: dict[str, Stroke] = Field(
        description="Bond id -> the end bearing the stroke (bonds of the expanded graph)."
    )
    storage: dict[str, Literal["integral", "derivative"]]
    cost: list[int] = Field(
        description="Storage elements off their preferred causality, strokes off their preferred end."
    )
    scap: bool = Field(description="Whether this is the assignment SCAP makes now.")
    overrides: dict[str, Stroke] = Field(
        description="The strokes to fix by hand (bond causality) so that SCAP makes it."
    )
    applicable: bool = Field(description="False when a stroke to fix lies inside a module or a vector bond.")
    differs: list[str] = Field(description="Bonds whose stroke differs from SCAP's.")
    equations: list[Equation]
    definitions: list[Definition]
    problems: list[Diagnostic] = Field(description="Why its equations could not be derived, if they could not.")


class AssignmentsResponse(BaseModel):
    assignments: list[CausalAssignment] = Field(description="SCAP's own first, then the others.")
    complete: bool = Field(description="Whether every valid assignment was seen (no limit or budget reached).")
    stopped: Literal["limit", "budget"] | None
    limit: int
    cost: list[int] | None = Field(description="The best cost: what every listed assignment has.")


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


@router.post("/assignments", response_model=AssignmentsResponse, summary="The other valid causal assignments")
async def causal_assignments(body: AssignmentsRequest, request: Request, services: ServicesDep) -> dict:
    """Every valid causal assignment honouring the preferences (integral causality, and the choices
    set by hand), at most ``limit`` (64), found by a budgeted search within the analysis budget;
    each with the strokes to fix so that it sticks and its state equations. The document's limits
    are counted after its modules are expanded, as for every analysis."""
    return await run_heavy(request.is_disconnected, services, _assignments, body, services.settings)


def _assignments(body: AssignmentsRequest, settings: Settings) -> dict:
    doc = read_model(body.model, settings)
    with analysis_budget(settings.analysis_budget):
        analysis_of(doc)  # a malformed graph answers 422 naming the culprit
        return other_assignments(doc, body.limit, body.equations)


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
