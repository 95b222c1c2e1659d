"""Users and sessions (``accounts/users.py``, ``accounts/sessions.py``) on both stores: e-mails
unique whatever their case, sign-in refusing wrong passwords and disabled accounts alike, the
token kept only as its SHA-256, idle and absolute expiry, revocation of one session or all of
a user's, and a disabled account's sessions refused."""

from __future__ import annotations

import hashlib
from datetime import UTC, datetime, timedelta

import pytest
from argon2 import PasswordHasher

from bondstudio.accounts import sessions as S
from bondstudio.accounts import users as U
from bondstudio.accounts.sessions import Lifetimes
from bondstudio.services.problems import ApiError
from bondstudio.store import open_store

PASSWORD = "correct horse battery"


@pytest.fixture
def tables(store_url):
    store = open_store(store_url)
    assert U.migrate_accounts(store.tables) == len(U.STEPS)
    assert U.migrate_accounts(store.tables) == len(U.STEPS)  # twice: nothing run again
    yield store.tables
    store.close()


@pytest.fixture
def ann(tables):
    return U.create_user(tables, "  Ann@Example.ORG ", "Ann", PASSWORD, "teacher")


def test_accounts(tables, ann):
    assert ann.email == "ann@example.org" and ann.role == "teacher" and not ann.local
    with pytest.raises(ApiError) as dup:
        U.create_user(tables, "ANN@example.org", "Other", PASSWORD, "student")
    assert dup.value.status == 409 and dup.value.problems[0].code == "email-taken"
    for bad, field in [("no-at-sign", "email"), ("a@b" + "c" * 260, "email"), ("a b@c", "email")]:
        with pytest.raises(ApiError) as e:
            U.create_user(tables, bad, "", PASSWORD, "student")
        assert e.value.status == 422 and e.value.problems[0].field == field
    with pytest.raises(ApiError) as e:
        U.create_user(tables, "x@example.org", "", PASSWORD, "root")  # type: ignore[arg-type]
    assert e.value.problems[0].field == "role"
    with pytest.raises(ApiError) as e:
        U.create_user(tables, "x@example.org", "line\nbreak", PASSWORD, "student")
    assert e.value.problems[0].field == "name"
    bob = U.create_user(tables, "bob@example.org", "", PASSWORD, "student")
    assert bob.name == "bob"  # the e-mail's name
    assert [a.email for a in U.list_users(tables)] == ["ann@example.org", "bob@example.org"]
    assert U.find_by_email(tables, "BOB@EXAMPLE.ORG").id == bob.id
    assert U.find_by_id(tables, ann.id).role == "teacher"
    assert U.set_role(tables, bob.id, "teacher").role == "teacher"
    with pytest.raises(ApiError) as e:
        U.set_role(tables, "u_nobody", "student")
    assert e.value.status == 404


def test_authenticate(tables, ann):
    assert U.authenticate(tables, "ANN@example.org", PASSWORD) == ann
    assert U.authenticate(tables, "ann@example.org", PASSWORD + "x") is None
    assert U.authenticate(tables, "nobody@example.org", PASSWORD) is None
    assert U.authenticate(tables, "not an e-mail", PASSWORD) is None
    U.set_password(tables, ann.id, "another long password")
    assert U.authenticate(tables, "ann@example.org", PASSWORD) is None
    assert U.authenticate(tables, "ann@example.org", "another long password") == ann
    U.disable_user(tables, ann.id)
    assert U.authenticate(tables, "ann@example.org", "another long password") is None
    assert U.disable_user(tables, ann.id, False).disabled_at is None
    assert U.authenticate(tables, "ann@example.org", "another long password") == ann


def test_an_old_hash_is_replaced_on_sign_in(tables, ann):
    weak = PasswordHasher(time_cost=1, memory_cost=8192, parallelism=1).hash(PASSWORD)
    with tables.transaction() as tx:
        tx.execute("UPDATE users SET password_hash = ? WHERE id = ?", (weak, ann.id))
    assert U.authenticate(tables, ann.email, PASSWORD) == ann
    with tables.transaction() as tx:
        stored = tx.one("SELECT password_hash FROM users WHERE id = ?", (ann.id,))["password_hash"]
    assert stored != weak and "m=65536" in stored
    assert U.authenticate(tables, ann.email, PASSWORD) == ann


def test_the_token_is_stored_hashed(tables, ann):
    token, csrf = S.start_session(tables, ann, user_agent="pytest", address="10.0.0.7")
    assert len(token) >= 43 and len(csrf) >= 43 and token != csrf
    with tables.transaction() as tx:
        rows = tx.all("SELECT * FROM sessions")
    assert len(rows) == 1
    assert token not in {str(v) for v in rows[0].values()}
    assert rows[0]["token_sha256"] == hashlib.sha256(token.encode()).hexdigest()
    session = S.session_for_token(tables, token)
    assert session is not None and session.user == ann and session.csrf == csrf
    assert session.user_agent == "pytest" and session.address == "10.0.0.7"
    # the hash itself is no token
    assert S.user_for_token(tables, rows[0]["token_sha256"]) is None
    assert S.user_for_token(tables, None) is None and S.user_for_token(tables, "") is None
    assert S.user_for_token(tables, "x" * 10_000) is None


def test_idle_and_absolute_expiry(tables, ann):
    life = Lifetimes(idle=timedelta(hours=1), absolute=timedelta(hours=5))
    t0 = datetime(2030, 1, 1, tzinfo=UTC)
    token, _ = S.start_session(tables, ann, lifetimes=life, now=t0)
    at = lambda minutes: t0 + timedelta(minutes=minutes)  # noqa: E731
    assert S.user_for_token(tables, token, lifetimes=life, now=at(59)) == ann  # touches last_seen
    assert S.user_for_token(tables, token, lifetimes=life, now=at(118)) == ann  # 59 min after the last use
    assert S.user_for_token(tables, token, lifetimes=life, now=at(118 + 60)) is None  # idle an hour
    token2, _ = S.start_session(tables, ann, lifetimes=life, now=t0)
    for minutes in range(30, 300, 30):  # used every half hour: alive until its 5 hours are up
        assert S.user_for_token(tables, token2, lifetimes=life, now=at(minutes)) == ann, minutes
    assert S.user_for_token(tables, token2, lifetimes=life, now=at(300)) is None
    assert S.list_sessions(tables, ann.id, lifetimes=life, now=at(301)) == []
    # a use within a minute of the last one writes nothing
    token3, _ = S.start_session(tables, ann, lifetimes=life, now=t0)
    S.user_for_token(tables, token3, lifetimes=life, now=t0 + timedelta(seconds=30))
    row = S.session_for_token(tables, token3, lifetimes=life, now=t0 + timedelta(seconds=40))
    assert row is not None and row.last_seen_at == row.created_at
    row = S.session_for_token(tables, token3, lifetimes=life, now=t0 + timedelta(seconds=61))
    assert row is not None and row.last_seen_at > row.created_at


def test_revocation(tables, ann):
    bob = U.create_user(tables, "bob@example.org", "Bob", PASSWORD, "student")
    a1, _ = S.start_session(tables, ann)
    a2, _ = S.start_session(tables, ann)
    b1, _ = S.start_session(tables, bob)
    listed = S.list_sessions(tables, ann.id)
    assert len(listed) == 2 and all(s.user == ann for s in listed)
    one = S.session_for_token(tables, a1)
    assert one is not None
    assert not S.revoke_session(tables, one.id, user_id=bob.id)  # not Bob's to end
    assert S.user_for_token(tables, a1) == ann
    assert S.revoke_session(tables, one.id, user_id=ann.id)
    assert not S.revoke_session(tables, one.id)  # once
    assert S.user_for_token(tables, a1) is None and S.user_for_token(tables, a2) == ann
    assert S.revoke_user_sessions(tables, ann.id) == 1
    assert S.user_for_token(tables, a2) is None
    assert S.user_for_token(tables, b1) == bob  # others' sessions untouched
    assert S.purge_sessions(tables, older_than=timedelta(0)) == 2
    assert S.user_for_token(tables, b1) == bob


def test_a_disabled_account_is_signed_out(tables, ann):
    token, _ = S.start_session(tables, ann)
    U.disable_user(tables, ann.id)
    assert S.user_for_token(tables, token) is None
    U.disable_user(tables, ann.id, False)  # enabled again: an unrevoked session works again
    assert S.user_for_token(tables, token) == ann


class Jar:
    def __init__(self):
        self.set, self.deleted = [], []

    def set_cookie(self, key, value="", max_age=None, **kw):
        self.set.append((key, value, max_age, kw))

    def delete_cookie(self, key, **kw):
        self.deleted.append((key, kw))


def test_cookie_flags():
    jar = Jar()
    S.set_session_cookies(jar, "tok", "csrf", secure=False, lifetimes=Lifetimes(absolute=timedelta(days=2)))
    (name1, v1, age1, kw1), (name2, v2, age2, kw2) = jar.set
    assert (name1, v1, age1) == ("bondstudio_session", "tok", 2 * 86400)
    assert kw1 == {"path": "/", "secure": False, "httponly": True, "samesite": "lax"}
    assert (name2, v2) == ("bondstudio_csrf", "csrf") and kw2["httponly"] is False and kw2["samesite"] == "lax"
    S.set_session_cookies(jar, "tok", "csrf", secure=True)
    assert all(kw["secure"] for *_, kw in jar.set[2:])
    S.clear_session_cookies(jar, secure=True)
    assert [k for k, _ in jar.deleted] == ["bondstudio_session", "bondstudio_csrf"]
