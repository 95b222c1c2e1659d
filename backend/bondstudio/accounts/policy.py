"""Who may read and who may change a saved model, and the refusals that say why.

With accounts off everyone is :data:`~bondstudio.accounts.identity.LOCAL`, who may do
everything. With accounts on:

* **read**: the model's owner; a teacher or student of a class the model is assigned to
  (:func:`~bondstudio.accounts.classes.model_reachable_through_class`); an admin, a model with
  no owner (one saved while accounts were off). Anyone else holds a share link or nothing: a
  share link is read on its own route (``accounts/shares.py``), never through here.
* **write** (save, rename, delete, restore, share links): the owner; an admin, a model with no
  owner.

A refused read is the same 404 as a model that does not exist, so a stranger cannot even tell
that an id is taken. A refused write to a model the user may read is a 403 ``not-owner`` that
names the model and says what to do instead (a share link, or a copy of one's own); one the
user may not read is that same 404.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

from bondstudio.accounts.classes import model_reachable_through_class
from bondstudio.accounts.identity import User
from bondstudio.services.problems import ApiError
from bondstudio.store.base import SavedModel
from bondstudio.store.tables import Tables

#: Why a user may (or may not) touch a model: accounts off, their own, an admin and a model of
#: no one, through a class, or none of these.
Reason = Literal["local", "owner", "admin-unowned", "class", "stranger", "reader"]


@dataclass(frozen=True)
class Decision:
    """Whether something is allowed, and why (``reason``); true when allowed."""

    allowed: bool
    reason: Reason

    def __bool__(self) -> bool:
        return self.allowed


def _own(model: SavedModel, user: User) -> Decision | None:
    if user.local:
        return Decision(True, "local")
    if model.owner_id is not None and model.owner_id == user.id:
        return Decision(True, "owner")
    if model.owner_id is None and user.role == "admin":
        return Decision(True, "admin-unowned")
    return None


def may_read(tables: Tables, model: SavedModel, user: User) -> Decision:
    """May ``user`` open ``model`` (its revisions, its documents)? See the module docstring."""
    own = _own(model, user)
    if own is not None:
        return own
    if model_reachable_through_class(tables, model.id, user):
        return Decision(True, "class")
    return Decision(False, "stranger")


def may_write(tables: Tables, model: SavedModel, user: User) -> Decision:
    """May ``user`` change ``model`` (save, rename, delete, restore, share)? Only its owner (an
    admin, a model of no one). A refusal's reason is ``reader`` when the user may read it."""
    own = _own(model, user)
    if own is not None:
        return own
    return Decision(False, "reader" if may_read(tables, model, user) else "stranger")


def not_found(model_id: str) -> ApiError:
    """The answer to a model id one may not know of: word for word the store's "no such model"."""
    return ApiError.one(
        404,
        "not-found",
        f"no saved model {model_id!r}",
        field="model_id",
        hint="list the saved models with GET /api/models",
    )


def not_owner(model: SavedModel) -> ApiError:
    """The answer to a write by someone who may read the model but does not own it."""
    return ApiError.one(
        403,
        "not-owner",
        f"model {model.name!r} ({model.id}) belongs to another account: you may open it, not change it",
        field="model_id",
        hint="open it read-only from a share link, or take a copy (save it as a new model of your own) and change that",
    )


def require_read(tables: Tables, model: SavedModel, user: User) -> Decision:
    """:func:`may_read`, or the 404 a stranger gets."""
    decision = may_read(tables, model, user)
    if not decision:
        raise not_found(model.id)
    return decision


def require_write(tables: Tables, model: SavedModel, user: User) -> Decision:
    """:func:`may_write`, or: 403 ``not-owner`` to a reader, 404 to a stranger."""
    decision = may_write(tables, model, user)
    if not decision:
        raise not_owner(model) if decision.reason == "reader" else not_found(model.id)
    return decision


def listing_owner(user: User) -> tuple[str | None, bool]:
    """What a listing of ``user``'s models asks the store for: ``(owner, unowned)``. Everyone's
    for the local user; an admin's own and those of no one; anyone else's own."""
    if user.local:
        return None, False
    return user.id, user.role == "admin"


__all__ = [
    "Decision",
    "Reason",
    "listing_owner",
    "may_read",
    "may_write",
    "not_found",
    "not_owner",
    "require_read",
    "require_write",
]
