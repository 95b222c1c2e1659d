"""Passwords: Argon2id hashes (argon2-cffi), checked without telling who exists.

A password is at least :data:`MIN_LENGTH` characters and at most :data:`MAX_BYTES` bytes of
UTF-8: Argon2 reads all of it, and a megabyte-long "password" must not become a megabyte of
hashing per attempt. Hashes carry their own parameters (``$argon2id$v=19$m=...``), so a hash
made with weaker parameters is still checked, and :func:`needs_rehash` says when to replace it.

:func:`verify_password` with no hash (an unknown e-mail) still runs one verification against
a fixed hash, so that a sign-in for an unknown e-mail takes as long as a wrong password.
At most :data:`HASH_SLOTS` hashes or checks run at once (each holds 64 MiB); the rest wait.
"""

from __future__ import annotations

import functools
import os
import threading
from collections.abc import Callable
from typing import TypeVar

from argon2 import PasswordHasher
from argon2.exceptions import InvalidHashError, VerificationError, VerifyMismatchError

from bondstudio.services.problems import ApiError

MIN_LENGTH = 10
MAX_BYTES = 1024

#: argon2-cffi's defaults (RFC 9106's second recommendation: Argon2id, 3 passes, 64 MiB, 4 lanes).
_hasher = PasswordHasher()

#: Argon2 computations at once: each holds 64 MiB, and sign-ins run on the server's thread pool
#: (40 threads: 2.5 GB if a burst of sign-ins from many addresses all hashed at once).
#: More wait their turn, at most :data:`WAIT` seconds, then get 503 ``busy``.
HASH_SLOTS = max(2, os.cpu_count() or 2)
WAIT = 10.0
_slots = threading.BoundedSemaphore(HASH_SLOTS)

T = TypeVar("T")


def _in_a_slot(work: Callable[[], T]) -> T:
    if not _slots.acquire(timeout=WAIT):
        raise ApiError.one(
            503, "busy", "the server is checking too many passwords at once", hint="try again in a few seconds"
        )
    try:
        return work()
    finally:
        _slots.release()


@functools.cache
def _dummy_hash() -> str:
    """Checked against when the e-mail is unknown (the same parameters as every new hash; made
    on first use, not at import: one hash costs 0.1-0.3 s)."""
    return _in_a_slot(lambda: _hasher.hash("not a password of anyone: only spends the time of one check"))


def check_strength(password: str, field: str = "password") -> None:
    """Refuse a new password that is too short or too long (422 naming ``field``)."""
    if not isinstance(password, str) or len(password) < MIN_LENGTH:
        raise ApiError.one(
            422,
            "password-too-short",
            f"a password needs at least {MIN_LENGTH} characters",
            field=field,
            hint="a few unrelated words make a long password that is easy to remember",
        )
    if len(password.encode("utf-8", "surrogatepass")) > MAX_BYTES:
        raise ApiError.one(422, "password-too-long", f"a password may have at most {MAX_BYTES} bytes", field=field)


def hash_password(password: str) -> str:
    """The Argon2id hash of a new password (checked by :func:`check_strength` first)."""
    check_strength(password)
    return _in_a_slot(lambda: _hasher.hash(password))


def verify_password(stored_hash: str | None, password: str) -> bool:
    """Whether ``password`` matches ``stored_hash``. ``None`` (no such account) spends one check
    and is False. An over-long password is False at once (no such password can have been set)."""
    if not isinstance(password, str) or len(password.encode("utf-8", "surrogatepass")) > MAX_BYTES:
        return False
    try:
        against = stored_hash or _dummy_hash()
        ok = _in_a_slot(lambda: _hasher.verify(against, password))
    except (VerifyMismatchError, VerificationError, InvalidHashError):
        return False
    return ok and stored_hash is not None


def needs_rehash(stored_hash: str) -> bool:
    """Whether a hash was made with other parameters than new hashes get (replace it on sign-in)."""
    try:
        return _hasher.check_needs_rehash(stored_hash)
    except (InvalidHashError, ValueError):
        return True


__all__ = ["MAX_BYTES", "MIN_LENGTH", "check_strength", "hash_password", "needs_rehash", "verify_password"]
