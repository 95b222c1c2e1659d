"""The teacher's dashboard of a class, summed up from the rows: for each exercise assigned, each
student is done, stuck (on which bond, with the checker's reason) or not started, with their
attempts and time; and the most common wrong stroke.

- done: some attempt had every stroke right (done stays done; the time is that attempt's).
- stuck: the latest attempt's first wrong stroke (or, with none wrong, the first bond still open),
  with the reason the checker gave; the time is the latest attempt's (the seconds since the
  student opened the exercise).
- the most common wrong stroke: the (bond, end) that most students not done have wrong in their
  latest attempt, how many, and the latest reason given for it.

A pure function of the rows (``summary``), so the socket sends the same as the route.
"""

from __future__ import annotations

from collections import Counter
from collections.abc import Iterable
from typing import Any

from bondstudio.accounts.classes import Assignment, Member, class_assignments, class_for, members
from bondstudio.accounts.identity import User
from bondstudio.accounts.submissions import Submission, submissions_of
from bondstudio.store.tables import Tables


def _student_row(member: Member, attempts: list[Submission]) -> dict[str, Any]:
    row: dict[str, Any] = {
        "student_id": member.user_id,
        "name": member.name,
        "status": "not-started",
        "bond": None,
        "given": None,
        "reason": None,
        "attempts": len(attempts),
        "seconds": None,
        "correct": None,
        "total": None,
        "last_at": attempts[-1].created_at if attempts else None,
    }
    if not attempts:
        return row
    done = next((a for a in attempts if a.result.get("done")), None)
    shown = done or attempts[-1]
    row.update(seconds=shown.seconds, correct=shown.result.get("correct"), total=shown.result.get("total"))
    if done is not None:
        row["status"] = "done"
        return row
    stuck = attempts[-1].result.get("stuck") or {}
    row.update(status="stuck", bond=stuck.get("bond"), given=stuck.get("given"), reason=stuck.get("reason"))
    return row


def _common_wrong(latest: Iterable[Submission]) -> dict[str, Any] | None:
    counts: Counter[tuple[str, str]] = Counter()
    reasons: dict[tuple[str, str], str] = {}
    for sub in sorted(latest, key=lambda s: (s.created_at, s.id)):
        if sub.result.get("done"):
            continue
        for c in sub.result.get("checks", []):
            if c.get("status") == "wrong" and c.get("given") in ("from", "to"):
                key = (str(c["bond"]), str(c["given"]))
                counts[key] += 1
                reasons[key] = str(c.get("reason", ""))
    if not counts:
        return None
    (bond, given), n = min(counts.items(), key=lambda kv: (-kv[1], kv[0]))
    return {"bond": bond, "given": given, "reason": reasons[(bond, given)], "students": n}


def summary(
    class_id: str, assignments: list[Assignment], roster: list[Member], subs: list[Submission]
) -> dict[str, Any]:
    """The dashboard from the rows (exercises only; students in roster order)."""
    by: dict[tuple[str, str], list[Submission]] = {}
    for sub in sorted(subs, key=lambda s: (s.created_at, s.id)):
        by.setdefault((sub.assignment_id, sub.student_id), []).append(sub)
    exercises = []
    for a in assignments:
        if a.kind != "exercise":
            continue
        students = [_student_row(m, by.get((a.id, m.user_id), [])) for m in roster]
        latest = [by[(a.id, m.user_id)][-1] for m in roster if (a.id, m.user_id) in by]
        exercises.append(
            {
                "assignment_id": a.id,
                "title": a.title,
                "model_id": a.model_id,
                "revision": a.revision,
                "students": students,
                "done": sum(1 for s in students if s["status"] == "done"),
                "stuck": sum(1 for s in students if s["status"] == "stuck"),
                "not_started": sum(1 for s in students if s["status"] == "not-started"),
                "common_wrong": _common_wrong(latest),
            }
        )
    return {"class_id": class_id, "students": len(roster), "exercises": exercises}


def dashboard(tables: Tables, class_id: str, user: User) -> dict[str, Any]:
    """The class's dashboard for its teacher (403 ``teachers-only`` for a student, 404 for others)."""
    class_for(tables, class_id, user, teacher="see the dashboard")
    assignments = [a for a in class_assignments(tables, class_id, user) if a.kind == "exercise"]
    roster = members(tables, class_id, user)
    subs = submissions_of(tables, [a.id for a in assignments])
    return summary(class_id, assignments, roster, subs)


__all__ = ["dashboard", "summary"]
