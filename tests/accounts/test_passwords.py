"""Passwords (``accounts/passwords.py``): Argon2id hashes that verify, the length bounds, one
check for an unknown e-mail too, and older hashes replaced on sign-in."""

from __future__ import annotations

import pytest
from argon2 import PasswordHasher

from bondstudio.accounts import passwords
from bondstudio.accounts.passwords import MAX_BYTES, MIN_LENGTH, hash_password, needs_rehash, verify_password
from bondstudio.services.problems import ApiError


def test_a_hash_verifies_its_password_only():
    h = hash_password("correct horse battery")
    assert h.startswith("$argon2id$")
    assert "correct horse" not in h
    assert verify_password(h, "correct horse battery")
    assert not verify_password(h, "correct horse batterY")
    assert not verify_password(h, "")
    assert hash_password("correct horse battery") != h  # salted: the same password, another hash
    assert not needs_rehash(h)


def test_length_bounds():
    with pytest.raises(ApiError) as short:
        hash_password("x" * (MIN_LENGTH - 1))
    assert short.value.status == 422 and short.value.problems[0].code == "password-too-short"
    assert short.value.problems[0].field == "password"
    assert verify_password(hash_password("x" * MIN_LENGTH), "x" * MIN_LENGTH)
    # bytes, not characters: 342 three-byte characters are 1026 bytes
    with pytest.raises(ApiError) as long:
        hash_password("\u20ac" * 342)
    assert long.value.problems[0].code == "password-too-long"
    assert verify_password(hash_password("y" * MAX_BYTES), "y" * MAX_BYTES)


class CountingHasher:
    """Argon2's hasher, counting the verifications."""

    def __init__(self, real: PasswordHasher):
        self.real = real
        self.verified: list[str] = []

    def hash(self, password: str) -> str:
        return self.real.hash(password)

    def verify(self, stored: str, password: str) -> bool:
        self.verified.append(stored)
        return self.real.verify(stored, password)

    def check_needs_rehash(self, stored: str) -> bool:
        return self.real.check_needs_rehash(stored)


@pytest.fixture
def counting(monkeypatch) -> CountingHasher:
    hasher = CountingHasher(passwords._hasher)
    monkeypatch.setattr(passwords, "_hasher", hasher)
    return hasher


def test_an_over_long_password_is_not_hashed(counting):
    h = hash_password("correct horse battery")
    assert not verify_password(h, "z" * (MAX_BYTES + 1))
    assert counting.verified == []  # refused before Argon2 reads it


def test_an_unknown_account_costs_one_check_too(counting):
    assert not verify_password(None, "correct horse battery")
    assert len(counting.verified) == 1
    assert counting.verified[0].startswith("$argon2id$v=19$m=65536,t=3,p=4$")  # a real hash, new hashes' cost
    # a guess equal to the dummy's own text is still no account
    assert not verify_password(None, "not a password of anyone: only spends the time of one check")
    assert len(counting.verified) == 2


def test_a_weaker_hash_still_verifies_and_asks_for_a_rehash():
    weak = PasswordHasher(time_cost=1, memory_cost=8192, parallelism=1).hash("correct horse battery")
    assert verify_password(weak, "correct horse battery")
    assert needs_rehash(weak)
    assert needs_rehash("not a hash")
    assert not verify_password("not a hash", "correct horse battery")


def test_hashes_at_once_are_bounded(monkeypatch):
    h = hash_password("correct horse battery")
    monkeypatch.setattr(passwords, "WAIT", 0.05)
    taken = 0
    while passwords._slots.acquire(blocking=False):  # every slot busy
        taken += 1
    assert taken == passwords.HASH_SLOTS
    try:
        with pytest.raises(ApiError) as busy:
            verify_password(h, "correct horse battery")
        assert busy.value.status == 503 and busy.value.problems[0].code == "busy"
        with pytest.raises(ApiError):
            hash_password("correct horse battery")
    finally:
        for _ in range(taken):
            passwords._slots.release()
    assert verify_password(h, "correct horse battery")  # free again
