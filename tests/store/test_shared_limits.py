"""``services/shared_limits.py``: per-client limits counted in the store's ``bondstudio_rates``, on
SQLite and PostgreSQL: the same decisions and ``Retry-After`` as the in-process token bucket
(``limits.ClientRate``, the reference), exact under threads counting at once, a reservation
given back, keys that hold no e-mail, rows pruned without changing any answer."""

from __future__ import annotations

import random
import threading

import pytest

from bondstudio.services import shared_limits
from bondstudio.services.limits import ClientRate
from bondstudio.services.problems import ApiError
from bondstudio.services.shared_limits import SharedRate, migrate_rates, rate_key
from bondstudio.store import open_store


@pytest.fixture
def tables(store_url):
    store = open_store(store_url)
    migrate_rates(store.tables)
    yield store.tables
    store.close()


def _rate(tables, per_minute: int, now: list[float], kind: str = "login-email") -> SharedRate:
    return SharedRate(
        tables,
        kind,
        per_minute,
        "sign-in attempts",
        "BONDSTUDIO_LOGINS_PER_MINUTE",
        clock=lambda: now[0],
        code="too-many-logins",
        source="for this e-mail",
    )


def _answer(rate, key: str) -> int | None:
    """None when let through, else the Retry-After of the 429."""
    try:
        rate.take(key)
    except ApiError as exc:
        assert exc.status == 429
        return int(exc.headers["Retry-After"])
    return None


def test_a_burst_then_429_with_the_wait_and_the_same_problem_as_before(tables):
    now = [1_000_000.0]
    rate = _rate(tables, 6, now)
    for _ in range(6):
        rate.take("a@example.org")
    with pytest.raises(ApiError) as refused:
        rate.take("a@example.org")
    assert refused.value.status == 429 and refused.value.headers == {"Retry-After": "10"}
    problem = refused.value.problems[0]
    assert problem.code == "too-many-logins" and problem.field == "body"
    assert problem.message == "too many sign-in attempts for this e-mail: at most 6 a minute"
    assert problem.hint == "wait 10 s and try again (whoever runs the server can raise BONDSTUDIO_LOGINS_PER_MINUTE)"
    rate.take("b@example.org")  # another key has its own bucket
    now[0] += 9.5
    assert _answer(rate, "a@example.org") == 1  # half a second left
    now[0] += 0.5
    rate.take("a@example.org")  # one attempt back after 60/6 s
    assert _answer(rate, "a@example.org") == 10


def test_the_same_answers_as_the_in_process_token_bucket(tables):
    rng = random.Random(7)
    now = [2_000_000.0]
    shared = _rate(tables, 5, now)
    reference = ClientRate(5, "sign-in attempts", "BONDSTUDIO_LOGINS_PER_MINUTE", clock=lambda: now[0])
    answers = []
    for _ in range(300):
        now[0] += rng.choices([0.0, rng.uniform(0, 3), rng.uniform(0, 30), rng.uniform(50, 90)], [6, 6, 2, 1])[0]
        key = rng.choice(["a", "b"])
        mine, theirs = _answer(shared, key), _answer(reference, key)
        assert mine == theirs, (now[0], key)
        answers.append(mine)
    assert answers.count(None) > 50 and len(answers) - answers.count(None) > 50  # both kinds tried


@pytest.mark.parametrize("threads", [8])
def test_threads_counting_at_once_let_exactly_the_limit_through(tables, threads):
    now = [3_000_000.0]  # one instant: nothing refills while they race
    rate = _rate(tables, 7, now)
    through: list[int] = []
    barrier = threading.Barrier(threads)
    errors: list[BaseException] = []

    def attempt(i: int) -> None:
        try:
            barrier.wait()
            for _ in range(5):
                if _answer(rate, "target@example.org") is None:
                    through.append(i)
        except BaseException as exc:  # seen by the test
            errors.append(exc)

    workers = [threading.Thread(target=attempt, args=(i,)) for i in range(threads)]
    for w in workers:
        w.start()
    for w in workers:
        w.join(60)
    assert not errors
    assert len(through) == 7  # of 40 attempts


def test_a_reservation_given_back_is_not_counted(tables):
    now = [4_000_000.0]
    rate = _rate(tables, 2, now, kind="join-code")
    for _ in range(5):  # right codes: taken and given back
        rate.take("10.0.0.1")
        rate.give_back("10.0.0.1")
    rate.take("10.0.0.1")
    rate.take("10.0.0.1")
    assert _answer(rate, "10.0.0.1") == 30


def test_keys_hold_no_email_and_stay_bounded(tables):
    now = [5_000_000.0]
    rate = _rate(tables, 3, now)
    long_email = "x" * 5000 + "@example.org"
    rate.take("Someone.Secret@example.org")
    rate.take(long_email)
    with tables.transaction(write=False) as tx:
        keys = [r["rate_key"] for r in tx.all("SELECT rate_key FROM bondstudio_rates")]
    assert sorted(keys) == sorted(
        [rate_key("login-email", "Someone.Secret@example.org"), rate_key("login-email", long_email)]
    )
    assert all(k.startswith("login-email:") and len(k) == len("login-email:") + 32 for k in keys)
    assert not any("secret" in k.lower() for k in keys)


def test_full_buckets_are_pruned_without_changing_an_answer(tables, monkeypatch):
    monkeypatch.setattr(shared_limits, "PRUNE_SECONDS", 0.0)
    now = [6_000_000.0]
    rate = _rate(tables, 2, now)
    rate.take("old")
    rate.take("busy")
    rate.take("busy")
    now[0] += 40  # "old" is full again (its row passed due); "busy" has one attempt back of two
    assert _answer(rate, "new") is None  # this attempt prunes
    with tables.transaction(write=False) as tx:
        keys = {r["rate_key"] for r in tx.all("SELECT rate_key FROM bondstudio_rates")}
    assert keys == {rate_key("login-email", "busy"), rate_key("login-email", "new")}
    assert _answer(rate, "busy") is None
    assert _answer(rate, "busy") == 20
    assert _answer(rate, "old") is None and _answer(rate, "old") is None and _answer(rate, "old") == 30


def test_kinds_do_not_share_buckets(tables):
    now = [7_000_000.0]
    logins, joins = _rate(tables, 1, now, "login-client"), _rate(tables, 1, now, "join-code")
    logins.take("10.0.0.2")
    joins.take("10.0.0.2")
    assert _answer(logins, "10.0.0.2") == 60 and _answer(joins, "10.0.0.2") == 60


def test_migrating_twice_is_one_version(tables):
    assert migrate_rates(tables) == 1
    with tables.transaction(write=False) as tx:
        assert tx.one("SELECT version FROM bondstudio_features WHERE feature = ?", ("rates",)) == {"version": 1}
