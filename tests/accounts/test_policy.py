"""Who may read and write a saved model (``accounts/policy.py``), on both stores, with User
objects: the owner, a stranger, a class's teacher and student, an admin and models of no one,
and the local user of accounts off. The refusals: 404 to a stranger (word for word the store's
unknown id), 403 not-owner naming the model to a reader."""

from __future__ import annotations

import pytest

from bondstudio.accounts import classes as cl
from bondstudio.accounts import policy
from bondstudio.accounts.identity import LOCAL, User
from bondstudio.services.problems import ApiError
from bondstudio.store import NotFound, open_store

ANN = User("u-ann", "ann@example.org", "Ann", "student")
BOB = User("u-bob", "bob@example.org", "Bob", "student")
TEACHER = User("u-t", "t@example.org", "Teacher", "teacher")
ADMIN = User("u-admin", "admin@example.org", "Admin", "admin")
DOC = {"format": "bondstudio-model", "version": 1, "name": "m"}


@pytest.fixture
def store(store_url):
    s = open_store(store_url)
    cl.migrate_classes(s.tables)
    yield s
    s.close()


def refusal(call) -> tuple[int, str, str]:
    with pytest.raises(ApiError) as caught:
        call()
    p = caught.value.problems[0]
    return caught.value.status, p.code, p.message


def test_the_owner_reads_and_writes_a_stranger_neither(store):
    m, _ = store.create("Ann's <b>model</b>", DOC, owner=ANN.id)
    t = store.tables
    assert policy.may_read(t, m, ANN) and policy.may_write(t, m, ANN).reason == "owner"
    assert not policy.may_read(t, m, BOB) and policy.may_read(t, m, BOB).reason == "stranger"
    assert not policy.may_write(t, m, BOB) and policy.may_write(t, m, BOB).reason == "stranger"
    assert not policy.may_read(t, m, TEACHER) and not policy.may_read(t, m, ADMIN)  # roles grant no one's model
    status, code, message = refusal(lambda: policy.require_read(t, m, BOB))
    with pytest.raises(NotFound) as unknown:
        store.get("0123456789abcdef")
    assert (status, code) == (404, "not-found")
    assert message == unknown.value.message.replace("0123456789abcdef", m.id)  # same words as no such model
    assert refusal(lambda: policy.require_write(t, m, BOB))[:2] == (404, "not-found")


def test_a_class_member_reads_an_assigned_model_and_never_writes_it(store):
    t = store.tables
    m, _ = store.create("assigned", DOC, owner=TEACHER.id)
    klass = cl.create_class(t, TEACHER, "class")
    cl.join_class(t, klass.join_code, ANN)
    assert not policy.may_read(t, m, ANN)  # not yet assigned
    cl.assign(t, klass.id, TEACHER, model_id=m.id, revision=1, kind="model", title="look")
    assert policy.may_read(t, m, ANN).reason == "class"
    assert policy.may_write(t, m, ANN).reason == "reader"
    status, code, message = refusal(lambda: policy.require_write(t, m, ANN))
    assert (status, code) == (403, "not-owner")
    assert "'assigned'" in message and m.id in message and "another account" in message
    assert not policy.may_read(t, m, BOB)  # not in the class


def test_models_of_no_one_are_the_admins_and_the_local_user_may_do_everything(store):
    t = store.tables
    old, _ = store.create("saved with accounts off", DOC)
    assert policy.may_write(t, old, ADMIN).reason == "admin-unowned"
    assert not policy.may_read(t, old, TEACHER) and not policy.may_read(t, old, ANN)
    mine, _ = store.create("ann's", DOC, owner=ANN.id)
    for m in (old, mine):
        assert policy.may_read(t, m, LOCAL).reason == "local" and policy.may_write(t, m, LOCAL)
    assert policy.listing_owner(LOCAL) == (None, False)
    assert policy.listing_owner(ADMIN) == (ADMIN.id, True)
    assert policy.listing_owner(ANN) == (ANN.id, False)
