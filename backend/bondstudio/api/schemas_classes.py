"""Request and answer models of classes (part of the wire schema): ``/api/classes``,
``/api/assignments``."""

from __future__ import annotations

from typing import Any, Literal

from pydantic import BaseModel, ConfigDict, Field

from bondstudio.accounts.classes import MAX_NAME, MAX_TITLE
from bondstudio.accounts.submissions import MAX_SECONDS
from bondstudio.store.base import MAX_REVISION


class ClassCreate(BaseModel):
    model_config = ConfigDict(extra="forbid")

    name: str = Field(min_length=1, max_length=MAX_NAME, description="The class's name, as its students see it.")


class ClassOut(BaseModel):
    id: str
    name: str
    teacher_id: str
    join_code: str | None = Field(description="The code students join with (only its teacher sees it).")
    created_at: str
    archived_at: str | None
    role: Literal["teacher", "student"] = Field(description="The asking user's place in the class.")
    members: int = Field(description="How many students have joined.")


class ClassList(BaseModel):
    classes: list[ClassOut]


class JoinRequest(BaseModel):
    """A join code; not signed in, also the new student account's e-mail, name and password."""

    model_config = ConfigDict(extra="forbid")

    code: str = Field(min_length=1, max_length=32, description="The class's join code (case and dashes do not matter).")
    email: str | None = Field(default=None, max_length=254, description="A new student account's e-mail.")
    name: str | None = Field(default=None, max_length=200, description="A new student account's name.")
    password: str | None = Field(default=None, max_length=1024, description="A new student account's password.")


class MemberOut(BaseModel):
    user_id: str
    name: str
    email: str
    joined_at: str


class MemberList(BaseModel):
    members: list[MemberOut]


class AssignmentCreate(BaseModel):
    model_config = ConfigDict(extra="forbid")

    model_id: str = Field(min_length=1, max_length=200, description="A saved model of the teacher's.")
    revision: int | None = Field(
        default=None, ge=1, le=MAX_REVISION, description="Its revision (left out: the latest)."
    )
    kind: Literal["model", "exercise"] = Field(
        description="'model': opened read-only (students may take a copy); 'exercise': students place the causal "
        "strokes, each Check is a submission graded on the server."
    )
    title: str = Field(min_length=1, max_length=MAX_TITLE)


class AssignmentOut(BaseModel):
    id: str
    class_id: str
    model_id: str
    revision: int
    kind: Literal["model", "exercise"]
    title: str
    created_at: str


class AssignmentList(BaseModel):
    assignments: list[AssignmentOut]


class AssignmentOpened(AssignmentOut):
    role: Literal["teacher", "student"]
    model_name: str
    document: dict[str, Any] = Field(description="The assigned revision's model document (read-only).")


class SubmissionCreate(BaseModel):
    model_config = ConfigDict(extra="forbid")

    strokes: dict[str, Literal["from", "to"] | None] = Field(
        max_length=100_000, description="Bond id -> the end bearing the student's stroke (null: none placed)."
    )
    seconds: float = Field(ge=0, le=1e9, description="Seconds since the student opened the exercise.")


class StrokeVerdict(BaseModel):
    bond: str
    given: Literal["from", "to"] | None
    expected: Literal["from", "to"] | None
    correct: bool
    reason: str
    status: Literal["correct", "wrong", "open"]


class Stuck(BaseModel):
    bond: str
    given: Literal["from", "to"] | None
    reason: str
    status: Literal["wrong", "open"]


class Verdict(BaseModel):
    """The server's grading of the strokes (the classroom checker on the assigned revision)."""

    checks: list[StrokeVerdict]
    correct: int
    total: int
    wrong: int
    open: int
    done: bool = Field(description="Every stroke right, none open.")
    stuck: Stuck | None = Field(description="The first wrong stroke (else the first bond still open), with its reason.")


class SubmissionOut(BaseModel):
    id: str
    assignment_id: str
    student_id: str
    seconds: float = Field(description=f"Time taken, at most {MAX_SECONDS:.0f} s counted.")
    created_at: str
    result: Verdict


class CommonWrong(BaseModel):
    bond: str
    given: Literal["from", "to"]
    reason: str
    students: int = Field(description="How many students not done have it wrong in their latest attempt.")


class StudentProgress(BaseModel):
    student_id: str
    name: str
    status: Literal["done", "stuck", "not-started"]
    bond: str | None = Field(description="Stuck: the bond (the first wrong stroke, else the first still open).")
    given: Literal["from", "to"] | None
    reason: str | None = Field(description="Stuck: the checker's reason.")
    attempts: int
    seconds: float | None = Field(description="Time taken (the done attempt's, else the latest's).")
    correct: int | None
    total: int | None
    last_at: str | None


class ExerciseProgress(BaseModel):
    assignment_id: str
    title: str
    model_id: str
    revision: int
    students: list[StudentProgress]
    done: int
    stuck: int
    not_started: int
    common_wrong: CommonWrong | None = Field(description="The most common wrong stroke, with its reason.")


class Dashboard(BaseModel):
    class_id: str
    students: int
    exercises: list[ExerciseProgress]
