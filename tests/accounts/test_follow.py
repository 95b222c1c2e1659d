"""Following the teacher live: the relay's logic (accounts/following.py) over the in-process
broker, with users and their roles given directly (no server)."""

from __future__ import annotations

import asyncio

import pytest

from bondstudio.accounts.following import Budget, Latest, NotInClass, NotTeacher, OverBudget, Relay
from bondstudio.accounts.identity import LOCAL, User
from bondstudio.services.broker import Broker

TEACHER = User(id="u-t", email="t@school.test", name="Ms <b>Ada</b>", role="teacher")
OTHER_TEACHER = User(id="u-o", email="o@school.test", name="Mr Other", role="teacher")
ANN = User(id="u-a", email="ann@school.test", name="Ann", role="student")
BOB = User(id="u-b", email="bob@school.test", name="Bob", role="student")
EVE = User(id="u-e", email="eve@school.test", name="Eve", role="student")

ROLES = {("c1", "u-t"): "teacher", ("c1", "u-a"): "student", ("c1", "u-b"): "student", ("c2", "u-o"): "teacher"}


def role_of(class_id, user):
    if user.local:
        return "teacher"
    return ROLES.get((class_id, user.id))


def relay(broker=None, **kw) -> Relay:
    return Relay(broker or Broker(), role_of=role_of, **kw)


async def settle():
    for _ in range(5):
        await asyncio.sleep(0)


async def take(follow, timeout=2.0) -> list[dict]:
    return await asyncio.wait_for(follow.batch(), timeout)


def kinds(messages):
    return [(m["type"], m.get("step", m.get("values", m.get("t")))) for m in messages]


def test_students_receive_the_teachers_messages_in_order():
    async def main():
        r = relay()
        async with r.follow("c1", ANN) as ann, r.follow("c1", BOB) as bob:
            await settle()
            async with r.lead("c1", TEACHER) as lead:
                lead.send({"type": "open", "model": {"name": "m"}})
                await settle()
                got = {}
                for name, f in (("ann", ann), ("bob", bob)):
                    got[name] = await take(f)
                lead.send({"type": "parameters", "values": {"k": 2.0}})
                await settle()
                lead.send({"type": "step", "step": 3})
                await settle()
                for name, f in (("ann", ann), ("bob", bob)):
                    got[name] += await take(f)
                    got[name] += await take(f) if len(got[name]) < 4 else []
            end = [await take(ann), await take(bob)]
        return got, end

    got, end = asyncio.run(main())
    for name in ("ann", "bob"):
        assert [m["type"] for m in got[name]] == ["live", "open", "parameters", "step"], name
        assert got[name][0]["teacher"] == {"id": "u-t", "name": "Ms <b>Ada</b>"}  # (the editor renders it as text)
        assert got[name][2]["values"] == {"k": 2.0} and got[name][3]["step"] == 3
        seqs = [m["seq"] for m in got[name]]
        assert seqs == sorted(seqs) and len(set(seqs)) == 4
    assert [m["type"] for m in end[0]] == ["end"] == [m["type"] for m in end[1]]  # leaving the block ends it


def test_a_slow_student_gets_the_latest_of_each_kind_in_the_order_they_came():
    async def main():
        r = relay(burst=1000)
        async with r.lead("c1", TEACHER) as lead, r.follow("c1", ANN) as ann:
            await settle()
            await take(ann)  # (the snapshot: live)
            # Ann's socket is busy: 200 slider moves, steps and times pile up meanwhile
            lead.send({"type": "open", "model": {"name": "first"}})
            for i in range(100):
                lead.send({"type": "parameters", "values": {"k": float(i)}})
                lead.send({"type": "time", "t": i / 10})
            lead.send({"type": "step", "step": 7})
            lead.send({"type": "parameters", "values": {"k": 1000.0}})
            await settle()
            first = await take(ann)
            # a new model makes the older parameters, step and time stale, even unsent
            lead.send({"type": "parameters", "values": {"k": -1.0}})
            lead.send({"type": "step", "step": 2})
            lead.send({"type": "open", "model": {"name": "second"}})
            lead.send({"type": "time", "t": 0.5})
            await settle()
            second = await take(ann)
            return first, second, lead.relay.broker

    first, second, broker = asyncio.run(main())
    assert kinds(first) == [("open", None), ("time", 9.9), ("step", 7), ("parameters", {"k": 1000.0})]
    assert kinds(second) == [("open", None), ("time", 0.5)]
    assert second[0]["model"] == {"name": "second"}


def test_joining_or_rejoining_gets_the_latest_state_first():
    async def main():
        r = relay()
        async with r.lead("c1", TEACHER) as lead:
            lead.send({"type": "open", "model": {"name": "m"}, "name": "RC"})
            lead.send({"type": "parameters", "values": {"k": 1.0}})
            lead.send({"type": "step", "step": 1})
            lead.send({"type": "parameters", "values": {"k": 5.0, "b": 0.5}})
            lead.send({"type": "time", "t": 1.5})
            async with r.follow("c1", ANN) as ann:
                first = await take(ann)
            lead.send({"type": "step", "step": 4})  # while Ann is away
            async with r.follow("c1", ANN) as ann:
                again = await take(ann)
                lead.send({"type": "time", "t": 2.0})
                after = await take(ann)
            return first, again, after

    first, again, after = asyncio.run(main())
    expected = [("live", None), ("open", None), ("parameters", {"k": 5.0, "b": 0.5}), ("time", 1.5)]
    # the step came before the last parameters: kept, in its place
    assert kinds(first) == [("live", None), ("open", None), ("step", 1), *expected[2:]]
    assert kinds(again) == [("live", None), ("open", None), *expected[2:], ("step", 4)]
    assert kinds(after) == [("time", 2.0)]  # and only what changed after the snapshot


def test_a_snapshot_older_than_a_live_message_does_not_undo_it():
    """The snapshot is answered after the live messages that came meanwhile may have arrived:
    each kind keeps its newest by ``seq``."""
    state = Latest()
    assert state.add({"type": "live", "seq": 10})
    assert state.add({"type": "open", "seq": 11})
    assert state.add({"type": "parameters", "values": {"k": 2}, "seq": 13})
    assert not state.add({"type": "parameters", "values": {"k": 1}, "seq": 12})  # (the snapshot's, older)
    assert not state.add({"type": "step", "step": 1, "seq": 11})  # not newer than the open
    assert [m["seq"] for m in state.take()] == [10, 11, 13]
    assert not state.add({"type": "parameters", "values": {"k": 1}, "seq": 12})  # taken, still known
    assert state.add({"type": "end", "seq": 20}) and not state.add({"type": "time", "t": 0, "seq": 19})
    assert [m["type"] for m in state.take()] == ["end"]
    assert state.add({"type": "live", "seq": 30}) and state.add({"type": "open", "seq": 31})


def test_a_student_cannot_lead_and_a_stranger_cannot_follow():
    async def main():
        r = relay()
        with pytest.raises(NotTeacher) as student:
            async with r.lead("c1", ANN):
                pass
        with pytest.raises(NotInClass):
            async with r.follow("c1", EVE):  # a student of no class
                pass
        with pytest.raises(NotInClass):
            async with r.lead("c1", OTHER_TEACHER):  # another class's teacher
                pass
        with pytest.raises(NotInClass):
            async with r.follow("c2", ANN):
                pass
        # LOCAL (accounts off) teaches every class
        async with r.lead("any", LOCAL) as lead:
            sent = lead.send({"type": "step", "step": 0})
        return student.value, sent

    refused, sent = asyncio.run(main())
    assert refused.code == "teachers-only" and "c1" in str(refused)
    assert sent["type"] == "step" and sent["seq"] > 0


def test_classes_are_apart():
    async def main():
        r = relay()
        async with r.lead("c1", TEACHER) as lead, r.follow("c2", OTHER_TEACHER) as other:
            lead.send({"type": "step", "step": 1})
            await settle()
            return other.pending.messages()

    assert asyncio.run(main()) == []


def test_a_second_teacher_connection_takes_over_and_the_session_goes_on():
    async def main():
        r = relay()
        async with r.follow("c1", ANN) as ann:
            async with r.lead("c1", TEACHER) as first:
                first.send({"type": "open", "model": {"name": "m"}})
                await settle()
                await take(ann)
                async with r.lead("c1", TEACHER) as second:
                    await asyncio.wait_for(first.taken_over.wait(), 2)
                    with pytest.raises(Exception, match="another connection"):
                        first.send({"type": "step", "step": 1})
                    second.send({"type": "step", "step": 2})
                    await settle()
                    during = await take(ann)
                # (the first's block ends after the second's here, and must not end the session)
            await settle()
            after = ann.pending.messages()
            return first.taken_over.is_set(), second.taken_over.is_set(), during, after

    first_out, second_out, during, after = asyncio.run(main())
    assert first_out and not second_out
    assert kinds(during) == [("live", None), ("step", 2)]  # a new live: the second one leads
    assert after == [{"type": "end", "seq": after[0]["seq"]}]  # the second one's end, once


def test_a_student_joining_before_the_teacher_waits_for_live():
    async def main():
        r = relay()
        async with r.follow("c1", ANN) as ann:
            await settle()
            nothing = ann.pending.messages()
            async with r.lead("c1", TEACHER) as lead:
                lead.send({"type": "time", "t": 0.25})
                await settle()
                got = await take(ann)
            await settle()
            ended = await take(ann)
            async with r.lead("c1", TEACHER) as lead:  # the next session: followed again
                await settle()
                again = await take(ann)
        return nothing, got, ended, again

    nothing, got, ended, again = asyncio.run(main())
    assert nothing == []
    assert kinds(got) == [("live", None), ("time", 0.25)]
    assert kinds(ended) == [("end", None)]
    assert kinds(again) == [("live", None)]


def test_the_budget_caps_a_teachers_messages():
    async def main():
        r = relay(rate=10, burst=5)
        async with r.lead("c1", TEACHER) as lead:
            sent = 0
            with pytest.raises(OverBudget):
                for i in range(100):
                    lead.send({"type": "step", "step": i})
                    sent += 1
            return sent

    assert asyncio.run(main()) == 5
    now = [0.0]
    bucket = Budget(rate=10, burst=2, clock=lambda: now[0])
    assert [bucket.take() for _ in range(3)] == [True, True, False]
    now[0] = 0.1  # one more token a tenth of a second later
    assert [bucket.take() for _ in range(2)] == [True, False]


def test_a_change_heard_before_the_snapshot_waits_for_the_live_it_follows():
    """A student's connection hears the session's topic and its own reply topic: the teacher's
    next move may come before the snapshot answering the student's sync (two topics, no order
    between them; seen across worker processes). The student still gets ``live`` first, then the
    state, then the move; nothing newer is dropped by the older ``live``."""
    from bondstudio.accounts.following import Follow

    async def main():
        follow = Follow(sync_grace=5)
        follow._heard({"type": "open", "model": {"name": "new"}, "seq": 21})  # the move, heard first
        batch = asyncio.create_task(follow.batch())
        await asyncio.sleep(0.05)
        assert not batch.done()  # held until the snapshot
        follow._heard(
            {
                "type": "snapshot",
                "messages": [
                    {"type": "live", "teacher": {"name": "T"}, "seq": 10},
                    {"type": "open", "model": {"name": "old"}, "seq": 11},
                    {"type": "step", "step": 3, "seq": 12},
                ],
            }
        )
        return await asyncio.wait_for(batch, 5)

    got = asyncio.run(main())
    assert [(m["type"], m["seq"]) for m in got] == [("live", 10), ("open", 21)]  # the old open's step went with it
    assert got[1]["model"] == {"name": "new"}


def test_with_nobody_leading_a_student_waits_the_grace_only():
    from bondstudio.accounts.following import Follow

    async def main():
        follow = Follow(sync_grace=0.05)
        follow._heard({"type": "live", "teacher": {"name": "T"}, "seq": 5})  # the teacher goes live later
        return await asyncio.wait_for(follow.batch(), 5)

    assert [m["type"] for m in asyncio.run(main())] == ["live"]
