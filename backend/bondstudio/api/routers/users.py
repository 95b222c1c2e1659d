"""``/api/users``: accounts, for admins (403 ``admins-only`` for anyone else).

Creating one sets its password (at least 10 characters); patching changes its role or name,
or disables it (it cannot sign in, and every one of its sessions ends at once) or enables it
again. Nothing is ever deleted: a disabled account's models stay owned. The first admin is
made from the command line (``bondstudio users add --role admin EMAIL``).
"""

from __future__ import annotations

from typing import Annotated

from fastapi import APIRouter, Path, status

from bondstudio.accounts.identity import User
from bondstudio.accounts.sessions import announce_ended, revoke_user_sessions
from bondstudio.accounts.users import create_user, disable_user, find_by_id, list_users, set_name, set_role
from bondstudio.api.deps import CurrentUserDep, ServicesDep
from bondstudio.api.errors import ERROR_RESPONSES, ApiError, ErrorBody
from bondstudio.api.http import StrictJSONRoute
from bondstudio.api.schemas_auth import AccountOut, CreateUser, PatchUser

router = APIRouter(
    prefix="/api/users",
    tags=["accounts"],
    route_class=StrictJSONRoute,
    responses={
        401: {"model": ErrorBody, "description": "Nobody is signed in (not-signed-in)"},
        403: {"model": ErrorBody, "description": "Not an admin (admins-only), or no CSRF token (csrf)"},
        422: ERROR_RESPONSES[422],
    },
)

UserId = Annotated[str, Path(max_length=100, description="An account's id (from GET /api/users).")]


def _admin(user: User) -> None:
    if not user.administers:
        raise ApiError.one(403, "admins-only", "only an admin manages accounts", hint="ask an admin of this server")


@router.post(
    "",
    response_model=AccountOut,
    status_code=status.HTTP_201_CREATED,
    summary="Create an account",
    responses={409: {"model": ErrorBody, "description": "An account with this e-mail exists (email-taken)"}},
)
def create_account(body: CreateUser, services: ServicesDep, user: CurrentUserDep) -> AccountOut:
    _admin(user)
    tables = services.store.tables
    made = create_user(tables, body.email, body.name, body.password, body.role)
    account = find_by_id(tables, made.id)
    assert account is not None
    return AccountOut.of_account(account)


@router.get("", response_model=list[AccountOut], summary="Every account, oldest first")
def list_accounts(services: ServicesDep, user: CurrentUserDep) -> list[AccountOut]:
    _admin(user)
    return [AccountOut.of_account(a) for a in list_users(services.store.tables)]


@router.patch(
    "/{user_id}",
    response_model=AccountOut,
    summary="Change an account's role or name, or disable it",
    responses={404: ERROR_RESPONSES[404]},
)
def patch_account(user_id: UserId, body: PatchUser, services: ServicesDep, user: CurrentUserDep) -> AccountOut:
    _admin(user)
    tables = services.store.tables
    account = find_by_id(tables, user_id)
    if account is None:
        raise ApiError.one(404, "not-found", "there is no such account", field="user_id")
    if user_id == user.id and (body.disabled or (body.role is not None and body.role != "admin")):
        raise ApiError.one(
            409,
            "own-account",
            "an admin cannot disable their own account or take away their own admin role",
            field="body",
            hint="ask another admin, or use bondstudio users on the server",
        )
    if body.role is not None:
        account = set_role(tables, user_id, body.role)
    if body.name is not None:
        account = set_name(tables, user_id, body.name)
    if body.disabled is not None:
        account = disable_user(tables, user_id, body.disabled)
        if body.disabled:
            revoke_user_sessions(tables, user_id)
            announce_ended(services.broker, "the account was disabled", user_id=user_id)
    return AccountOut.of_account(account)
