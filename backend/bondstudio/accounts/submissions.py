"""Submissions: a student's attempt at an exercise assigned to their class, graded here.

Each Check in the exercise mode of an assignment sends the strokes placed and the time taken; the
server grades them with the classroom checker (``analyses.classroom.check_strokes``) on the
assigned revision of the model, never on a document or a verdict the client sends, saves the
strokes with the verdict, and the dashboard (``accounts/dashboard.py``) reads the rows.

A verdict (``result``): the checker's ``checks``, ``correct`` of ``total``, ``done`` (every bond
right, none open) and ``stuck``: the first wrong stroke, in the order the checker places them,
with its reason (else the first bond still open, with what the strokes placed force there).
"""

from __future__ import annotations

import json
import math
import uuid
from collections.abc import Mapping
from dataclasses import asdict, dataclass
from typing import Any

from bondstudio.accounts.classes import Assignment
from bondstudio.accounts.identity import User
from bondstudio.analyses.classroom import check_strokes
from bondstudio.core.diagnostics import ModelError
from bondstudio.model import parse_document
from bondstudio.services.problems import ApiError
from bondstudio.services.running import analysis_budget, analysis_of
from bondstudio.store.base import ModelStore, now_text
from bondstudio.store.tables import Tables

#: Longest attempt counted (a tab left open over a weekend is not "3 days on b3").
MAX_SECONDS = 24 * 3600.0
#: Unknown bonds a refused submission lists in its problem's ``bonds`` (of up to 100,000 sent).
MAX_NAMED_BONDS = 50


@dataclass(frozen=True)
class Submission:
    id: str
    assignment_id: str
    student_id: str
    strokes: dict[str, str | None]
    result: dict[str, Any]
    seconds: float
    created_at: str

    def to_dict(self) -> dict[str, Any]:
        return asdict(self)


def assigned_document(store: ModelStore, assignment: Assignment) -> dict[str, Any]:
    """The assigned revision's document (as saved)."""
    document = store.revision(assignment.model_id, assignment.revision).document
    assert document is not None
    return document


def grade(
    document: dict[str, Any], strokes: Mapping[str, str | None], budget_seconds: float | None = None
) -> dict[str, Any]:
    """The verdict on ``strokes`` (bond id -> "from" / "to" / None) for the model ``document``;
    422 naming ``strokes.<id>`` for a bond the model does not have."""
    try:
        doc = parse_document(document)
    except ModelError as exc:  # a saved model always parses; a broken row is not the student's fault
        raise ApiError.one(
            422, "bad-saved-model", f"the assigned model does not read: {exc}", field="assignment_id"
        ) from None
    bonds = {b.id for b in doc.bonds}
    unknown = sorted(b for b in strokes if b not in bonds)
    if unknown:
        # Refused, not dropped: the editor sends exactly the bonds of the assigned revision it
        # opened, so a stroke on another bond means it has another model open (nothing is saved).
        named = ", ".join(unknown[:5]) + (f" and {len(unknown) - 5} more" if len(unknown) > 5 else "")
        raise ApiError.one(
            422,
            "unknown-bond",
            f"the model has no bond {named}" if len(unknown) == 1 else f"the model has no bonds {named}",
            field=f"strokes.{unknown[0]}",
            bonds=unknown[:MAX_NAMED_BONDS],
            hint="strokes name the bonds of the assigned model: open the assignment again",
        )
    with analysis_budget(budget_seconds):
        analysis_of(doc)
        checks = [c.to_dict() for c in check_strokes(doc, strokes)]
    correct = sum(1 for c in checks if c["correct"] and c["status"] == "correct")
    wrong = [c for c in checks if c["status"] == "wrong"]
    still_open = [c for c in checks if c["status"] == "open"]
    first = wrong[0] if wrong else (still_open[0] if still_open else None)
    return {
        "checks": checks,
        "correct": correct,
        "total": len(doc.bonds),
        "wrong": len(wrong),
        "open": len(still_open),
        "done": not wrong and not still_open and correct == len(doc.bonds),
        "stuck": None
        if first is None
        else {"bond": first["bond"], "given": first["given"], "reason": first["reason"], "status": first["status"]},
    }


def save_submission(
    tables: Tables,
    assignment: Assignment,
    user: User,
    strokes: Mapping[str, str | None],
    result: dict[str, Any],
    seconds: float,
) -> Submission:
    if not math.isfinite(seconds) or seconds < 0:
        raise ApiError.one(422, "bad-seconds", "the time taken must be a number of seconds, 0 or more", field="seconds")
    sub = Submission(
        id=uuid.uuid4().hex,
        assignment_id=assignment.id,
        student_id=user.id,
        strokes={k: v for k, v in strokes.items() if v is not None},
        result=result,
        seconds=min(float(seconds), MAX_SECONDS),
        created_at=now_text(),
    )
    with tables.transaction() as tx:
        tx.execute(
            "INSERT INTO submissions (id, assignment_id, student_id, strokes, result, seconds, created_at) "
            "VALUES (?, ?, ?, ?, ?, ?, ?)",
            (
                sub.id,
                sub.assignment_id,
                sub.student_id,
                json.dumps(sub.strokes, sort_keys=True),
                json.dumps(sub.result, sort_keys=True),
                sub.seconds,
                sub.created_at,
            ),
        )
    return sub


def _row(row: dict[str, Any]) -> Submission:
    return Submission(
        id=row["id"],
        assignment_id=row["assignment_id"],
        student_id=row["student_id"],
        strokes=json.loads(row["strokes"]),
        result=json.loads(row["result"]),
        seconds=float(row["seconds"]),
        created_at=row["created_at"],
    )


def submissions_of(tables: Tables, assignment_ids: list[str], student_id: str | None = None) -> list[Submission]:
    """The submissions to these assignments (of one student when given), oldest first."""
    if not assignment_ids:
        return []
    marks = ", ".join("?" for _ in assignment_ids)
    sql = f"SELECT * FROM submissions WHERE assignment_id IN ({marks})"  # the marks only, values as parameters
    params: list[Any] = list(assignment_ids)
    if student_id is not None:
        sql += " AND student_id = ?"
        params.append(student_id)
    with tables.transaction() as tx:
        rows = tx.all(sql + " ORDER BY created_at, id", params)
    return [_row(r) for r in rows]


__all__ = ["MAX_SECONDS", "Submission", "assigned_document", "grade", "save_submission", "submissions_of"]
