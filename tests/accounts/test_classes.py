"""Classes on both stores: join codes, who may do what, submissions graded on the server, the
dashboard summed up from the rows."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

import bondstudio as bs
from bondstudio.accounts import classes as cl
from bondstudio.accounts.dashboard import dashboard
from bondstudio.accounts.identity import LOCAL, User
from bondstudio.accounts.submissions import assigned_document, grade, save_submission, submissions_of
from bondstudio.services.problems import ApiError
from bondstudio.store import open_store

MODELS = Path(__file__).resolve().parents[2] / "models"
TEACHER = User("t1", "t@example.org", "Teacher", "teacher")
OTHER_TEACHER = User("t2", "t2@example.org", "Other", "teacher")
ANN = User("s1", "ann@example.org", "Ann", "student")
BOB = User("s2", "bob@example.org", "Bob", "student")


@pytest.fixture
def store(store_url):
    s = open_store(store_url)
    cl.migrate_classes(s.tables)
    yield s
    s.close()


def unlike_document() -> dict:
    return json.loads((MODELS / "string_tube_unlike.json").read_text())


def scap_strokes() -> dict[str, str]:
    doc = bs.load_document(MODELS / "string_tube_unlike.json")
    return dict(bs.analyze(doc).causality)


def flipped(strokes: dict[str, str], bond: str) -> dict[str, str]:
    return {**strokes, bond: "to" if strokes[bond] == "from" else "from"}


def status(exc: pytest.ExceptionInfo[ApiError]) -> tuple[int, str]:
    return exc.value.status, exc.value.problems[0].code


def test_migration_runs_once_and_is_idempotent(store):
    assert cl.migrate_classes(store.tables) == 1
    assert cl.migrate_classes(store.tables) == 1


def test_codes_are_unique_unambiguous_and_let_one_into_that_class_only(store):
    t = store.tables
    made = [cl.create_class(t, TEACHER, f"class {i}") for i in range(40)]
    codes = [c.join_code for c in made]
    assert len(set(codes)) == len(codes)
    for code in codes:
        assert code is not None and len(code) == 8 and set(code) <= set(cl.JOIN_ALPHABET)
        assert not set(code) & set("0O1IL")
    first, second = made[0], made[1]
    assert first.join_code is not None
    joined = cl.join_class(t, first.join_code.lower()[:4] + "-" + first.join_code.lower()[4:], ANN)
    assert joined.id == first.id and joined.role == "student" and joined.join_code is None
    assert cl.role_in_class(t, first.id, ANN) == "student"
    assert cl.role_in_class(t, second.id, ANN) is None
    assert [c.id for c in cl.list_classes(t, ANN)] == [first.id]
    with pytest.raises(ApiError) as e:
        cl.class_for(t, second.id, ANN)
    assert status(e) == (404, "not-found")
    cl.join_class(t, first.join_code, ANN)  # again: still one membership
    assert [m.user_id for m in cl.members(t, first.id, TEACHER)] == ["s1"]
    assert cl.class_for(t, first.id, TEACHER).members == 1


def test_a_regenerated_code_stops_the_old_one(store):
    t = store.tables
    c = cl.create_class(t, TEACHER, "Dynamics")
    renewed = cl.renew_join_code(t, c.id, TEACHER)
    assert renewed.join_code != c.join_code
    assert c.join_code is not None and renewed.join_code is not None
    with pytest.raises(ApiError) as e:
        cl.join_class(t, c.join_code, ANN)
    assert status(e) == (404, "bad-join-code")
    assert cl.role_in_class(t, c.id, ANN) is None
    assert cl.join_class(t, renewed.join_code, ANN).id == c.id


def test_students_cannot_create_assign_renew_or_see_the_dashboard(store):
    t = store.tables
    with pytest.raises(ApiError) as e:
        cl.create_class(t, ANN, "mine")
    assert status(e) == (403, "teachers-only")
    c = cl.create_class(t, TEACHER, "Dynamics")
    assert c.join_code is not None
    cl.join_class(t, c.join_code, ANN)
    saved, _ = store.create("tube", unlike_document())
    for attempt in (
        lambda: cl.assign(t, c.id, ANN, model_id=saved.id, revision=1, kind="exercise", title="x"),
        lambda: cl.renew_join_code(t, c.id, ANN),
        lambda: cl.members(t, c.id, ANN),
        lambda: dashboard(t, c.id, ANN),
    ):
        with pytest.raises(ApiError) as e:
            attempt()
        assert status(e) == (403, "teachers-only")
    # another teacher is a stranger to this class
    with pytest.raises(ApiError) as e:
        dashboard(t, c.id, OTHER_TEACHER)
    assert status(e) == (404, "not-found")
    # the local user (accounts off) teaches every class
    assert cl.role_in_class(t, c.id, LOCAL) == "teacher"


def test_a_model_is_reachable_through_its_class_only(store):
    t = store.tables
    c = cl.create_class(t, TEACHER, "Dynamics")
    other = cl.create_class(t, OTHER_TEACHER, "Other")
    assert c.join_code is not None and other.join_code is not None
    cl.join_class(t, c.join_code, ANN)
    cl.join_class(t, other.join_code, BOB)
    saved, _ = store.create("tube", unlike_document())
    assert not cl.model_reachable_through_class(t, saved.id, ANN)
    a = cl.assign(t, c.id, TEACHER, model_id=saved.id, revision=1, kind="model", title="Look at this")
    assert cl.model_reachable_through_class(t, saved.id, ANN)
    assert cl.model_reachable_through_class(t, saved.id, TEACHER)
    assert not cl.model_reachable_through_class(t, saved.id, BOB)
    assert not cl.model_reachable_through_class(t, saved.id, OTHER_TEACHER)
    assert [x.id for x in cl.class_assignments(t, c.id, ANN)] == [a.id]
    with pytest.raises(ApiError):
        cl.assignment_for(t, a.id, BOB)
    cl.remove_member(t, c.id, ANN.id, TEACHER)
    assert not cl.model_reachable_through_class(t, saved.id, ANN)


def test_grading_is_the_checkers_on_the_assigned_revision(store):
    doc = unlike_document()
    right = scap_strokes()
    verdict = grade(doc, right)
    assert verdict["done"] and verdict["stuck"] is None and verdict["correct"] == verdict["total"] == len(doc["bonds"])
    wrong = grade(doc, flipped(right, "b3"))
    assert not wrong["done"] and wrong["wrong"] == 1
    assert wrong["stuck"]["bond"] == "b3" and "1-junction wA" in wrong["stuck"]["reason"]
    partial = grade(doc, {"b1": right["b1"]})
    assert not partial["done"] and partial["wrong"] == 0 and partial["open"] == len(doc["bonds"]) - 1
    assert partial["stuck"]["status"] == "open"
    with pytest.raises(ApiError) as e:
        grade(doc, {"nope": "from"})
    assert status(e) == (422, "unknown-bond") and e.value.problems[0].field == "strokes.nope"


def test_submissions_and_the_dashboard(store):
    t = store.tables
    c = cl.create_class(t, TEACHER, "Dynamics")
    assert c.join_code is not None
    for s in (ANN, BOB):
        cl.join_class(t, c.join_code, s)
    carol = User("s3", "carol@example.org", "Carol", "student")
    cl.join_class(t, c.join_code, carol)
    saved, _ = store.create("tube", unlike_document())
    # a later revision must not change what is graded: the assignment pins revision 1
    later = unlike_document()
    later["bonds"] = later["bonds"][:-1]
    a = cl.assign(t, c.id, TEACHER, model_id=saved.id, revision=1, kind="exercise", title="Causality <b>1</b>")
    store.save(saved.id, later)
    doc = assigned_document(store, a)
    assert len(doc["bonds"]) == len(unlike_document()["bonds"])
    right = scap_strokes()
    for strokes, who, secs in (
        (flipped(right, "b3"), ANN, 30.0),
        (right, ANN, 55.5),
        (flipped(right, "b3"), BOB, 40.0),
        (flipped(flipped(right, "b3"), "b1"), BOB, 80.0),
    ):
        save_submission(t, a, who, strokes, grade(doc, strokes), secs)
    assert len(submissions_of(t, [a.id])) == 4
    assert len(submissions_of(t, [a.id], ANN.id)) == 2
    board = dashboard(t, c.id, TEACHER)
    (ex,) = board["exercises"]
    rows = {s["student_id"]: s for s in ex["students"]}
    assert ex["title"] == "Causality <b>1</b>"  # kept as typed; the editor renders it as text
    assert rows["s1"]["status"] == "done" and rows["s1"]["attempts"] == 2 and rows["s1"]["seconds"] == 55.5
    assert rows["s2"]["status"] == "stuck" and rows["s2"]["attempts"] == 2 and rows["s2"]["seconds"] == 80.0
    assert rows["s2"]["bond"] in ("b1", "b3") and rows["s2"]["reason"]
    assert rows["s3"]["status"] == "not-started" and rows["s3"]["attempts"] == 0
    assert (ex["done"], ex["stuck"], ex["not_started"]) == (1, 1, 1)
    common = ex["common_wrong"]
    assert common is not None and common["students"] == 1 and common["bond"] in ("b1", "b3")


def test_the_most_common_wrong_stroke_counts_students_latest_attempts():
    from bondstudio.accounts.classes import Assignment, Member
    from bondstudio.accounts.dashboard import summary
    from bondstudio.accounts.submissions import Submission

    a = Assignment("a1", "c1", "m1", 1, "exercise", "Ex", "2026-01-01")
    roster = [Member(f"s{i}", f"S{i}", "", "2026") for i in range(4)]

    def sub(i: int, student: str, wrong: list[tuple[str, str]], done: bool = False) -> Submission:
        checks = [
            {"bond": b, "given": g, "status": "wrong", "reason": f"why {b} {i}", "correct": False} for b, g in wrong
        ]
        stuck = {"bond": wrong[0][0], "given": wrong[0][1], "reason": f"why {wrong[0][0]} {i}"} if wrong else None
        result = {"checks": checks, "done": done, "stuck": stuck, "correct": 0, "total": 5}
        return Submission(f"x{i}", "a1", student, {}, result, float(i), f"2026-01-01T00:00:{i:02d}")

    subs = [  # counted over every attempt, b2 "to" would win (4 against 2)
        sub(1, "s0", [("b2", "to")]),
        sub(2, "s0", [("b2", "to")]),
        sub(3, "s0", [("b4", "from")]),  # s0 has fixed b2 and is now wrong on b4
        sub(4, "s1", [("b4", "from")]),
        sub(5, "s2", [("b2", "to")]),
        sub(6, "s3", [("b2", "to")]),
        sub(7, "s3", [], done=True),  # done: its wrong strokes no longer count
    ]
    (ex,) = summary("c1", [a, Assignment("a2", "c1", "m1", 1, "model", "M", "2026")], roster, subs)["exercises"]
    assert ex["common_wrong"] == {"bond": "b4", "given": "from", "reason": "why b4 4", "students": 2}
    assert [s["status"] for s in ex["students"]] == ["stuck", "stuck", "stuck", "done"]
    assert ex["students"][0]["bond"] == "b4"
