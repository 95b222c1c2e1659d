"""The one shape of every problem an answer reports: what is wrong, where, and what to do.

A :class:`Problem` names the request field at fault (a dotted path like
``model.elements[2].type``), the element and bond ids and a hint; an :class:`ApiError` carries
the status and problems of a refused request. They are plain pydantic and Python, so the
services raise them without depending on the web framework; ``bondstudio.api.errors`` turns them
into answers.
"""

from __future__ import annotations

import re
from collections.abc import Iterable
from typing import Any

from pydantic import BaseModel, Field

from bondstudio.core.diagnostics import Diagnostic, ModelError


class Problem(BaseModel):
    """One thing wrong with a request: what, where, and what to do about it."""

    code: str = Field(description="Stable machine-readable code, e.g. 'invalid-field', 'causal-conflict'.")
    message: str = Field(description="One sentence for people.")
    field: str | None = Field(default=None, description="Request field at fault, e.g. 'model.bonds[3].to'.")
    elements: list[str] = Field(default_factory=list, description="Ids of the elements at fault.")
    bonds: list[str] = Field(default_factory=list, description="Ids of the bonds at fault.")
    hint: str | None = Field(default=None, description="What to do about it.")
    severity: str = "error"


class ErrorBody(BaseModel):
    """The body of every error answer."""

    detail: list[Problem]


class ApiError(Exception):
    """An error the API answers with ``status`` and the given problems."""

    def __init__(
        self, status: int, problems: Iterable[Problem | dict[str, Any]], headers: dict[str, str] | None = None
    ):
        self.status = status
        self.problems = [p if isinstance(p, Problem) else Problem(**p) for p in problems]
        self.headers = headers
        super().__init__("; ".join(p.message for p in self.problems))

    @classmethod
    def one(cls, status: int, code: str, message: str, **where: Any) -> ApiError:
        return cls(status, [Problem(code=code, message=message, **where)])


def problems_from_diagnostics(diagnostics: Iterable[Diagnostic], prefix: str = "") -> list[Problem]:
    """Engine diagnostics as problems; ``prefix`` places a document's fields in the request."""
    out = []
    for d in diagnostics:
        data = d.to_dict()
        field = data.get("field")
        if prefix and field is not None:
            field = f"{prefix}.{field}" if not field.startswith("[") else f"{prefix}{field}"
        elif prefix and field is None and not data.get("elements") and not data.get("bonds"):
            field = prefix
        out.append(
            Problem(
                code=data.get("code") or "model-error",
                message=data.get("message") or str(d),
                field=field,
                elements=list(data.get("elements") or []),
                bonds=list(data.get("bonds") or []),
                hint=data.get("hint"),
                severity=data.get("severity") or "error",
            )
        )
    return out


_UNION_TAG = re.compile(r"\.(float|int|str|bool|none|[a-z][a-z-]*\[[^.]*\])$")


def merge_union_branches(problems: list[Problem]) -> list[Problem]:
    """One problem per field where pydantic reported each branch of a union apart.

    ``elements[0].initial.float`` and ``elements[0].initial.str`` ("should be a valid number",
    "should be a valid string") become one problem at ``elements[0].initial``.
    """
    stripped = [(_UNION_TAG.sub("", p.field) if p.field else p.field) for p in problems]
    counts: dict[str | None, int] = {}
    for f, p in zip(stripped, problems):
        if f != p.field:
            counts[f] = counts.get(f, 0) + 1
    out: list[Problem] = []
    merged: dict[str | None, Problem] = {}
    for f, p in zip(stripped, problems):
        if f == p.field or counts.get(f, 0) < 2:
            out.append(p)
            continue
        reason = p.message.rsplit(": ", 1)[-1]
        if f in merged:
            first = merged[f]
            first.message = f"{first.message}, or {reason[0].lower() + reason[1:]}"
            continue
        who = f"element {p.elements[-1]}: " if p.elements else f"bond {p.bonds[-1]}: " if p.bonds else ""
        merged[f] = p.model_copy(update={"field": f, "message": f"{who}{f}: {reason}"})
        out.append(merged[f])
    return out


def model_error(exc: ModelError, prefix: str = "model", status: int = 422) -> ApiError:
    """A ModelError as an API error (only its errors; warnings do not make a request fail)."""
    problems = problems_from_diagnostics(
        [d for d in exc.diagnostics if d.severity == "error"] or exc.diagnostics, prefix
    )
    if not problems:
        problems = [Problem(code="model-error", message=str(exc) or "invalid model", field=prefix or None)]
    return ApiError(status, merge_union_branches(problems))
