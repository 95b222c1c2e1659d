"""A signed-in person as the rest of the program sees them: :class:`User`, with a :data:`Role`.

``LOCAL`` is everyone when accounts are off (a single user on loopback): it owns every model
and may do what a teacher and an admin may.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

#: admin: manages accounts; teacher: creates classes, assigns models, runs live sessions;
#: student: joins classes with a code, submits exercises, follows the teacher.
Role = Literal["admin", "teacher", "student"]
ROLES: tuple[Role, ...] = ("admin", "teacher", "student")


@dataclass(frozen=True)
class User:
    """One account. ``id`` is opaque (never an e-mail: it appears in URLs and rows)."""

    id: str
    email: str
    name: str
    role: Role
    #: True only for :data:`LOCAL` (accounts off): the one user, owner of everything.
    local: bool = False

    @property
    def teaches(self) -> bool:
        """May create classes, assign models and run a live session."""
        return self.local or self.role in ("teacher", "admin")

    @property
    def administers(self) -> bool:
        """May create, list and disable accounts."""
        return self.local or self.role == "admin"


#: The one user when accounts are off.
LOCAL = User(id="local", email="", name="you", role="admin", local=True)

__all__ = ["LOCAL", "ROLES", "Role", "User"]
