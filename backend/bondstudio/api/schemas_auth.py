"""Request and answer models of signing in and of accounts (part of the wire schema):
``/api/auth/*`` (``routers/auth.py``) and ``/api/users`` (``routers/users.py``)."""

from __future__ import annotations

from pydantic import BaseModel, ConfigDict, Field

from bondstudio.accounts.identity import Role, User
from bondstudio.accounts.passwords import MAX_BYTES
from bondstudio.accounts.users import MAX_EMAIL, MAX_NAME, Account


class LoginRequest(BaseModel):
    """An e-mail and its password."""

    model_config = ConfigDict(
        extra="forbid",
        json_schema_extra={"examples": [{"email": "teacher@example.org", "password": "correct horse battery"}]},
    )

    email: str = Field(max_length=MAX_EMAIL, description="The account's e-mail (any case).")
    password: str = Field(max_length=MAX_BYTES, description="Its password.")


class UserOut(BaseModel):
    """An account as the editor shows it."""

    id: str
    email: str
    name: str
    role: Role

    @classmethod
    def of(cls, user: User) -> UserOut:
        return cls(id=user.id, email=user.email, name=user.name, role=user.role)


class Me(BaseModel):
    """Who is signed in on this browser."""

    auth: bool = Field(description="Whether this server has accounts on (false: everyone is the one local user).")
    user: UserOut | None = Field(description="The signed-in user (the local user with accounts off); null: nobody.")
    csrf: str | None = Field(
        description="The session's CSRF token, to send as X-CSRF-Token on every POST, PUT, PATCH and DELETE "
        "(also in the bondstudio_csrf cookie); null without a session."
    )


class SessionOut(BaseModel):
    """One of my sessions (a browser signed in)."""

    id: str
    created_at: str
    last_seen_at: str
    expires_at: str = Field(description="When it ends at the latest (it ends sooner when unused).")
    user_agent: str
    address: str
    current: bool = Field(description="Whether it is the session of this request.")


class AccountOut(UserOut):
    """An account as an admin sees it."""

    created_at: str
    disabled_at: str | None

    @classmethod
    def of_account(cls, account: Account) -> AccountOut:
        return cls(
            id=account.id,
            email=account.email,
            name=account.name,
            role=account.role,
            created_at=account.created_at,
            disabled_at=account.disabled_at,
        )


class CreateUser(BaseModel):
    """A new account (made by an admin)."""

    model_config = ConfigDict(
        extra="forbid",
        json_schema_extra={
            "examples": [{"email": "ada@example.org", "name": "Ada", "password": "a long password", "role": "teacher"}]
        },
    )

    email: str = Field(max_length=MAX_EMAIL)
    name: str = Field(default="", max_length=MAX_NAME, description="Shown to others (default: the e-mail's name).")
    password: str = Field(max_length=MAX_BYTES, description="At least 10 characters.")
    role: Role = "student"


class PatchUser(BaseModel):
    """Changes to an account: each field left out stays as it is."""

    model_config = ConfigDict(extra="forbid", json_schema_extra={"examples": [{"disabled": True}, {"role": "teacher"}]})

    role: Role | None = None
    name: str | None = Field(default=None, max_length=MAX_NAME)
    disabled: bool | None = Field(
        default=None, description="true: the account cannot sign in and its sessions end; false: enabled again."
    )
