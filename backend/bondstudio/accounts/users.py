"""Accounts: the ``users`` table (and, with it, ``sessions``: the "accounts" feature's tables).

An account is an e-mail (unique, compared case-folded), a name, a :data:`Role`, an Argon2 hash
of its password (``accounts/passwords.py``), when it was made and when it was disabled. A
disabled account keeps its rows (its models stay owned) but cannot sign in, and its sessions
stop working (``accounts/sessions.py`` checks ``disabled_at`` on every request).

Call :func:`migrate_accounts` once where the store is opened (``create_app``, the CLI, tests).
"""

from __future__ import annotations

import re
import secrets
from dataclasses import dataclass
from typing import Any, cast

from bondstudio.accounts.identity import ROLES, Role, User
from bondstudio.accounts.passwords import hash_password, needs_rehash, verify_password
from bondstudio.services.problems import ApiError
from bondstudio.store.base import now_text
from bondstudio.store.tables import Duplicate, Tables, migrate

MAX_EMAIL = 254
MAX_NAME = 200

#: The "accounts" feature's tables, one step per schema version (never edit a step once landed:
#: add one).
STEPS: list[list[str]] = [
    [
        """CREATE TABLE users (
            id             TEXT PRIMARY KEY,
            email          TEXT NOT NULL UNIQUE,
            name           TEXT NOT NULL,
            role           TEXT NOT NULL,
            password_hash  TEXT NOT NULL,
            created_at     TEXT NOT NULL,
            disabled_at    TEXT
        )""",
        """CREATE TABLE sessions (
            id             TEXT PRIMARY KEY,
            token_sha256   TEXT NOT NULL UNIQUE,
            csrf           TEXT NOT NULL,
            user_id        TEXT NOT NULL REFERENCES users (id),
            created_at     TEXT NOT NULL,
            last_seen_at   TEXT NOT NULL,
            expires_at     TEXT NOT NULL,
            revoked_at     TEXT,
            user_agent     TEXT NOT NULL,
            address        TEXT NOT NULL
        )""",
        "CREATE INDEX sessions_by_user ON sessions (user_id)",
    ],
]


def migrate_accounts(tables: Tables) -> int:
    """Create or upgrade the users and sessions tables (once per database)."""
    return migrate(tables, "accounts", STEPS)


@dataclass(frozen=True)
class Account:
    """A row of ``users`` as the admin sees it (never the hash)."""

    id: str
    email: str
    name: str
    role: Role
    created_at: str
    disabled_at: str | None

    @property
    def user(self) -> User:
        return User(id=self.id, email=self.email, name=self.name, role=self.role)


_EMAIL = re.compile(r"[^@\s]+@[^@\s]+")
_CONTROL = re.compile(r"[\x00-\x1f\x7f-\x9f\u2028\u2029]")


def normalize_email(email: Any, field: str = "email") -> str:
    """An e-mail as stored and compared: stripped and case-folded, checked loosely (one ``@``
    with something either side, no spaces or control characters, at most 254 characters)."""
    if not isinstance(email, str):
        raise ApiError.one(422, "invalid-email", "an e-mail address is text", field=field)
    value = email.strip().casefold()
    if len(value) > MAX_EMAIL:
        raise ApiError.one(422, "invalid-email", f"an e-mail address has at most {MAX_EMAIL} characters", field=field)
    if not _EMAIL.fullmatch(value) or _CONTROL.search(value):
        raise ApiError.one(
            422, "invalid-email", "this is not an e-mail address", field=field, hint="write name@example.org"
        )
    return value


def check_name(name: Any, field: str = "name") -> str:
    """A person's name: one line of printable text, at most 200 characters (may be empty)."""
    if not isinstance(name, str):
        raise ApiError.one(422, "invalid-name", "a name is text", field=field)
    value = name.strip()
    if len(value) > MAX_NAME or _CONTROL.search(value):
        raise ApiError.one(
            422, "invalid-name", f"a name is one line of printable text of at most {MAX_NAME} characters", field=field
        )
    return value


def check_role(role: Any, field: str = "role") -> Role:
    if role not in ROLES:
        raise ApiError.one(422, "invalid-role", f"a role is one of {', '.join(ROLES)}", field=field)
    return cast(Role, role)


def _account(row: dict[str, Any]) -> Account:
    return Account(
        id=row["id"],
        email=row["email"],
        name=row["name"],
        role=cast(Role, row["role"]),
        created_at=row["created_at"],
        disabled_at=row["disabled_at"],
    )


_COLUMNS = "id, email, name, role, created_at, disabled_at"


def create_user(tables: Tables, email: str, name: str, password: str, role: Role) -> User:
    """A new account (409 ``email-taken`` when the e-mail has one; 422 naming a bad field)."""
    email = normalize_email(email)
    name = check_name(name) or email.split("@")[0]
    role = check_role(role)
    password_hash = hash_password(password)
    user_id = "u_" + secrets.token_urlsafe(12)
    try:
        with tables.transaction() as tx:
            tx.execute(
                "INSERT INTO users (id, email, name, role, password_hash, created_at, disabled_at) "
                "VALUES (?, ?, ?, ?, ?, ?, NULL)",
                (user_id, email, name, role, password_hash, now_text()),
            )
    except Duplicate:
        raise ApiError.one(409, "email-taken", "an account with this e-mail exists already", field="email") from None
    return User(id=user_id, email=email, name=name, role=role)


def find_by_email(tables: Tables, email: str) -> Account | None:
    """The account of an e-mail (any case), or None; a malformed e-mail is None too."""
    try:
        email = normalize_email(email)
    except ApiError:
        return None
    with tables.transaction() as tx:
        row = tx.one(f"SELECT {_COLUMNS} FROM users WHERE email = ?", (email,))
    return _account(row) if row else None


def find_by_id(tables: Tables, user_id: str) -> Account | None:
    with tables.transaction() as tx:
        row = tx.one(f"SELECT {_COLUMNS} FROM users WHERE id = ?", (user_id,))
    return _account(row) if row else None


def list_users(tables: Tables) -> list[Account]:
    """Every account, oldest first."""
    with tables.transaction() as tx:
        rows = tx.all(f"SELECT {_COLUMNS} FROM users ORDER BY created_at, id")
    return [_account(r) for r in rows]


def authenticate(tables: Tables, email: str, password: str) -> User | None:
    """The account whose e-mail and password these are, or None: wrong password, unknown
    e-mail and disabled account alike, each costing one Argon2 check. A hash made with older
    parameters is replaced by a new one on success."""
    try:
        key = normalize_email(email)
    except ApiError:
        key = None
    row = None
    if key is not None:
        with tables.transaction() as tx:
            row = tx.one(f"SELECT {_COLUMNS}, password_hash FROM users WHERE email = ?", (key,))
    ok = verify_password(row["password_hash"] if row else None, password)
    if not ok or row is None or row["disabled_at"] is not None:
        return None
    if needs_rehash(row["password_hash"]):
        with tables.transaction() as tx:
            tx.execute("UPDATE users SET password_hash = ? WHERE id = ?", (hash_password(password), row["id"]))
    return _account(row).user


def _update(tables: Tables, user_id: str, sql: str, params: tuple[Any, ...]) -> Account:
    with tables.transaction() as tx:
        changed = tx.execute(sql, params)
        row = tx.one(f"SELECT {_COLUMNS} FROM users WHERE id = ?", (user_id,))
    if not changed or row is None:
        raise ApiError.one(404, "not-found", "there is no such account", field="user_id")
    return _account(row)


def set_password(tables: Tables, user_id: str, password: str) -> Account:
    """A new password for an account (the caller revokes its sessions if it should)."""
    return _update(
        tables, user_id, "UPDATE users SET password_hash = ? WHERE id = ?", (hash_password(password), user_id)
    )


def set_role(tables: Tables, user_id: str, role: Role) -> Account:
    return _update(tables, user_id, "UPDATE users SET role = ? WHERE id = ?", (check_role(role), user_id))


def set_name(tables: Tables, user_id: str, name: str) -> Account:
    return _update(tables, user_id, "UPDATE users SET name = ? WHERE id = ?", (check_name(name), user_id))


def disable_user(tables: Tables, user_id: str, disabled: bool = True) -> Account:
    """Disable an account (it cannot sign in; its sessions stop at once) or enable it again."""
    if disabled:
        return _update(
            tables,
            user_id,
            "UPDATE users SET disabled_at = COALESCE(disabled_at, ?) WHERE id = ?",
            (now_text(), user_id),
        )
    return _update(tables, user_id, "UPDATE users SET disabled_at = NULL WHERE id = ?", (user_id,))


__all__ = [
    "Account",
    "authenticate",
    "create_user",
    "disable_user",
    "find_by_email",
    "find_by_id",
    "list_users",
    "migrate_accounts",
    "normalize_email",
    "set_name",
    "set_password",
    "set_role",
]
