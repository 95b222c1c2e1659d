"""Classes: a teacher's class, its join code, its members, and the models assigned to it.

A teacher creates a class and gets a join code (8 characters from an alphabet without the look-
alikes 0/O, 1/I/L); a student who types it joins. A new code (``new_join_code``) stops the old
one at once. The teacher assigns a saved model at one revision, as a ``model`` (opened read-only,
to look at or take a copy of) or an ``exercise`` (the exercise mode: the student places the causal
strokes, each Check is a submission, ``accounts/submissions.py``).

Who may do what: the class's teacher (and the local user with accounts off, who teaches every
class) creates, renews the code, assigns, lists and removes members, reads the dashboard; a
student of the class lists and opens its assignments. To anyone else a class does not exist (404),
except the teachers-only actions a student tries in their own class (403 ``teachers-only``).

``role_in_class`` and ``model_reachable_through_class`` are what the other parts call (owned
models: a student reads a model assigned to their class; following the teacher).

Guessing join codes: the wrong codes are counted per client address (``services.join_codes``, in
the store for every worker: ``services/shared_limits.py``); once an address has used its
allowance it is refused (429) before its code is even looked at, so that a right guess cannot be
told from a wrong one until the allowance is back.
"""

from __future__ import annotations

import secrets
import uuid
from dataclasses import asdict, dataclass
from typing import Any, Literal

from bondstudio.accounts.identity import User
from bondstudio.services.problems import ApiError
from bondstudio.store.base import ModelStore, now_text
from bondstudio.store.tables import Duplicate, Tables, Transaction, migrate

ClassRole = Literal["teacher", "student"]
AssignmentKind = Literal["model", "exercise"]

#: No 0/O, 1/I/L: a code read aloud or copied off a projector is typed right.
JOIN_ALPHABET = "ABCDEFGHJKMNPQRSTUVWXYZ23456789"
JOIN_CODE_LENGTH = 8
MAX_NAME = 200
MAX_TITLE = 200

STEPS: list[list[str]] = [
    [
        """CREATE TABLE IF NOT EXISTS classes (
            id          TEXT PRIMARY KEY,
            name        TEXT NOT NULL,
            teacher_id  TEXT NOT NULL,
            join_code   TEXT NOT NULL UNIQUE,
            created_at  TEXT NOT NULL,
            archived_at TEXT
        )""",
        "CREATE INDEX IF NOT EXISTS classes_teacher ON classes (teacher_id)",
        """CREATE TABLE IF NOT EXISTS class_members (
            class_id    TEXT NOT NULL,
            user_id     TEXT NOT NULL,
            name        TEXT NOT NULL,
            email       TEXT NOT NULL,
            joined_at   TEXT NOT NULL,
            PRIMARY KEY (class_id, user_id)
        )""",
        "CREATE INDEX IF NOT EXISTS class_members_user ON class_members (user_id)",
        """CREATE TABLE IF NOT EXISTS assignments (
            id          TEXT PRIMARY KEY,
            class_id    TEXT NOT NULL,
            model_id    TEXT NOT NULL,
            revision    BIGINT NOT NULL,
            kind        TEXT NOT NULL,
            title       TEXT NOT NULL,
            created_at  TEXT NOT NULL
        )""",
        "CREATE INDEX IF NOT EXISTS assignments_class ON assignments (class_id)",
        "CREATE INDEX IF NOT EXISTS assignments_model ON assignments (model_id)",
        """CREATE TABLE IF NOT EXISTS submissions (
            id            TEXT PRIMARY KEY,
            assignment_id TEXT NOT NULL,
            student_id    TEXT NOT NULL,
            strokes       TEXT NOT NULL,
            result        TEXT NOT NULL,
            seconds       DOUBLE PRECISION NOT NULL,
            created_at    TEXT NOT NULL
        )""",
        "CREATE INDEX IF NOT EXISTS submissions_assignment ON submissions (assignment_id, student_id)",
    ]
]


def migrate_classes(tables: Tables) -> int:
    """Create or upgrade the classes' tables (feature ``classes``); called once at app start."""
    return migrate(tables, "classes", STEPS)


@dataclass(frozen=True)
class SchoolClass:
    id: str
    name: str
    teacher_id: str
    join_code: str | None  # only shown to its teacher
    created_at: str
    archived_at: str | None
    role: ClassRole  # the asking user's
    members: int = 0

    def to_dict(self) -> dict[str, Any]:
        return asdict(self)


@dataclass(frozen=True)
class Member:
    user_id: str
    name: str
    email: str
    joined_at: str

    def to_dict(self) -> dict[str, Any]:
        return asdict(self)


@dataclass(frozen=True)
class Assignment:
    id: str
    class_id: str
    model_id: str
    revision: int
    kind: AssignmentKind
    title: str
    created_at: str

    def to_dict(self) -> dict[str, Any]:
        return asdict(self)


def new_join_code() -> str:
    return "".join(secrets.choice(JOIN_ALPHABET) for _ in range(JOIN_CODE_LENGTH))


def normal_code(code: str) -> str:
    """A code as typed (spaces, dashes, lower case) in its stored form."""
    return "".join(c for c in code.upper() if c not in " -\t")


def _not_found(class_id: str) -> ApiError:
    return ApiError.one(404, "not-found", f"class {class_id} not found", field="class_id")


def _teachers_only(what: str) -> ApiError:
    return ApiError.one(
        403, "teachers-only", f"only the class's teacher may {what}", field="class_id", hint="ask your teacher to do it"
    )


def _class_row(tx: Transaction, class_id: str) -> dict[str, Any] | None:
    return tx.one("SELECT * FROM classes WHERE id = ?", (class_id,))


def _role(tx: Transaction, row: dict[str, Any] | None, user: User) -> ClassRole | None:
    if row is None:
        return None
    if user.local or row["teacher_id"] == user.id:
        return "teacher"
    member = tx.one("SELECT user_id FROM class_members WHERE class_id = ? AND user_id = ?", (row["id"], user.id))
    return "student" if member else None


def _class(tx: Transaction, row: dict[str, Any], role: ClassRole) -> SchoolClass:
    count = tx.one("SELECT COUNT(*) AS n FROM class_members WHERE class_id = ?", (row["id"],))
    return SchoolClass(
        id=row["id"],
        name=row["name"],
        teacher_id=row["teacher_id"],
        join_code=row["join_code"] if role == "teacher" else None,
        created_at=row["created_at"],
        archived_at=row["archived_at"],
        role=role,
        members=int(count["n"]) if count else 0,
    )


def role_in_class(tables: Tables, class_id: str, user: User) -> ClassRole | None:
    """``user``'s place in the class: its teacher, one of its students, or None (not in it,
    or no such class). The local user teaches every class."""
    with tables.transaction() as tx:
        return _role(tx, _class_row(tx, class_id), user)


def model_reachable_through_class(tables: Tables, model_id: str, user: User) -> bool:
    """Whether ``user`` may read saved model ``model_id`` because it is assigned to a class
    they are in (as a student or its teacher)."""
    if user.local:
        return True
    with tables.transaction() as tx:
        row = tx.one(
            "SELECT a.id FROM assignments a JOIN classes c ON c.id = a.class_id "
            "WHERE a.model_id = ? AND (c.teacher_id = ? OR EXISTS ("
            "SELECT 1 FROM class_members m WHERE m.class_id = a.class_id AND m.user_id = ?))",
            (model_id, user.id, user.id),
        )
        return row is not None


def class_for(tables: Tables, class_id: str, user: User, *, teacher: str | None = None) -> SchoolClass:
    """The class as ``user`` sees it: 404 when they are not in it; with ``teacher`` (what they
    want to do), 403 ``teachers-only`` for a student."""
    with tables.transaction() as tx:
        row = _class_row(tx, class_id)
        role = _role(tx, row, user)
        if row is None or role is None:
            raise _not_found(class_id)
        if teacher is not None and role != "teacher":
            raise _teachers_only(teacher)
        return _class(tx, row, role)


def _clean(text: str, field: str, limit: int) -> str:
    text = text.strip()
    if not text:
        raise ApiError.one(422, "empty", f"the {field} is empty", field=field)
    if len(text) > limit:
        raise ApiError.one(422, "too-long", f"the {field} is longer than {limit} characters", field=field)
    return text


def create_class(tables: Tables, user: User, name: str) -> SchoolClass:
    """A new class taught by ``user`` (a teacher, an admin or the local user), with a new code."""
    if not user.teaches:
        raise ApiError.one(403, "teachers-only", "only teachers create classes", field="name")
    name = _clean(name, "name", MAX_NAME)
    for _ in range(8):  # 31^8 codes: a clash is all but impossible, but a clash is retried
        try:
            with tables.transaction() as tx:
                row = {
                    "id": uuid.uuid4().hex,
                    "name": name,
                    "teacher_id": user.id,
                    "join_code": new_join_code(),
                    "created_at": now_text(),
                    "archived_at": None,
                }
                tx.execute(
                    "INSERT INTO classes (id, name, teacher_id, join_code, created_at) VALUES (?, ?, ?, ?, ?)",
                    (row["id"], row["name"], row["teacher_id"], row["join_code"], row["created_at"]),
                )
                return _class(tx, row, "teacher")
        except Duplicate:
            continue
    raise ApiError.one(503, "no-code", "could not find a free join code", hint="try again")


def list_classes(tables: Tables, user: User) -> list[SchoolClass]:
    """The classes ``user`` teaches, then those they are in (the local user: every class)."""
    with tables.transaction() as tx:
        if user.local:
            rows = tx.all("SELECT * FROM classes ORDER BY created_at, id")
            return [_class(tx, r, "teacher") for r in rows]
        taught = tx.all("SELECT * FROM classes WHERE teacher_id = ? ORDER BY created_at, id", (user.id,))
        joined = tx.all(
            "SELECT c.* FROM classes c JOIN class_members m ON m.class_id = c.id "
            "WHERE m.user_id = ? AND c.teacher_id <> ? ORDER BY m.joined_at, c.id",
            (user.id, user.id),
        )
        return [_class(tx, r, "teacher") for r in taught] + [_class(tx, r, "student") for r in joined]


def renew_join_code(tables: Tables, class_id: str, user: User) -> SchoolClass:
    """A new join code for the class; the old one stops at once."""
    class_for(tables, class_id, user, teacher="renew the join code")
    for _ in range(8):
        try:
            with tables.transaction() as tx:
                tx.execute("UPDATE classes SET join_code = ? WHERE id = ?", (new_join_code(), class_id))
                row = _class_row(tx, class_id)
                assert row is not None
                return _class(tx, row, "teacher")
        except Duplicate:
            continue
    raise ApiError.one(503, "no-code", "could not find a free join code", hint="try again")


def join_class(tables: Tables, code: str, user: User) -> SchoolClass:
    """``user`` joins the class whose code this is (again: nothing changes); 404 for no such code
    (an archived class takes no one)."""
    code = normal_code(code)
    with tables.transaction() as tx:
        row = tx.one("SELECT * FROM classes WHERE join_code = ? AND archived_at IS NULL", (code,))
        if row is None:
            raise ApiError.one(
                404,
                "bad-join-code",
                "no class has this join code",
                field="code",
                hint="check the code with your teacher",
            )
        role = _role(tx, row, user)
        if role is None:
            tx.execute(
                "INSERT INTO class_members (class_id, user_id, name, email, joined_at) VALUES (?, ?, ?, ?, ?) "
                "ON CONFLICT (class_id, user_id) DO NOTHING",
                (row["id"], user.id, user.name[:MAX_NAME], user.email[:254], now_text()),
            )
            role = "student"
        return _class(tx, row, role)


def members(tables: Tables, class_id: str, user: User) -> list[Member]:
    class_for(tables, class_id, user, teacher="list the members")
    with tables.transaction() as tx:
        rows = tx.all(
            "SELECT user_id, name, email, joined_at FROM class_members WHERE class_id = ? ORDER BY name, user_id",
            (class_id,),
        )
    return [Member(**r) for r in rows]


def remove_member(tables: Tables, class_id: str, user_id: str, user: User) -> None:
    """Take a student out of the class (their submissions stay, the dashboard no longer lists them)."""
    class_for(tables, class_id, user, teacher="remove members")
    with tables.transaction() as tx:
        gone = tx.execute("DELETE FROM class_members WHERE class_id = ? AND user_id = ?", (class_id, user_id))
    if not gone:
        raise ApiError.one(404, "not-found", f"no member {user_id} in this class", field="user_id")


def assign(
    tables: Tables,
    class_id: str,
    user: User,
    *,
    model_id: str,
    revision: int,
    kind: AssignmentKind,
    title: str,
) -> Assignment:
    """Assign saved model ``model_id`` at ``revision`` (checked by the caller) to the class."""
    class_for(tables, class_id, user, teacher="assign models")
    title = _clean(title, "title", MAX_TITLE)
    a = Assignment(uuid.uuid4().hex, class_id, model_id, revision, kind, title, now_text())
    with tables.transaction() as tx:
        tx.execute(
            "INSERT INTO assignments (id, class_id, model_id, revision, kind, title, created_at) "
            "VALUES (?, ?, ?, ?, ?, ?, ?)",
            (a.id, a.class_id, a.model_id, a.revision, a.kind, a.title, a.created_at),
        )
    return a


def _assignment(row: dict[str, Any]) -> Assignment:
    kind: AssignmentKind = "exercise" if row["kind"] == "exercise" else "model"
    return Assignment(
        row["id"], row["class_id"], row["model_id"], int(row["revision"]), kind, row["title"], row["created_at"]
    )


def class_assignments(tables: Tables, class_id: str, user: User) -> list[Assignment]:
    class_for(tables, class_id, user)
    with tables.transaction() as tx:
        rows = tx.all("SELECT * FROM assignments WHERE class_id = ? ORDER BY created_at, id", (class_id,))
    return [_assignment(r) for r in rows]


def assignment_for(tables: Tables, assignment_id: str, user: User) -> tuple[Assignment, ClassRole]:
    """The assignment and ``user``'s role in its class; 404 when they are not in it."""
    with tables.transaction() as tx:
        row = tx.one("SELECT * FROM assignments WHERE id = ?", (assignment_id,))
        role = _role(tx, _class_row(tx, row["class_id"]), user) if row else None
    if row is None or role is None:
        raise ApiError.one(404, "not-found", f"assignment {assignment_id} not found", field="assignment_id")
    return _assignment(row), role


def unassign(tables: Tables, assignment_id: str, user: User) -> None:
    a, role = assignment_for(tables, assignment_id, user)
    if role != "teacher":
        raise _teachers_only("remove assignments")
    with tables.transaction() as tx:
        tx.execute("DELETE FROM assignments WHERE id = ?", (a.id,))


def model_revision(store: ModelStore, model_id: str, revision: int | None) -> int:
    """The revision number to assign: ``revision`` when the model has it, else its latest (the
    store's 404 naming ``model_id`` or ``revision`` otherwise; a model in the trash is refused)."""
    latest = store.get(model_id).revision
    return latest if revision is None else store.revision(model_id, revision).number


__all__ = [
    "Assignment",
    "AssignmentKind",
    "ClassRole",
    "Member",
    "SchoolClass",
    "assign",
    "assignment_for",
    "class_assignments",
    "class_for",
    "create_class",
    "join_class",
    "list_classes",
    "members",
    "migrate_classes",
    "model_revision",
    "model_reachable_through_class",
    "remove_member",
    "renew_join_code",
    "role_in_class",
]
