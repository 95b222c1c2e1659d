"""Classes: a teacher's class, its join code, its members, and the models assigned to it.

(Contract placeholder: the classes helper fills this module in. The two functions below are
what other parts call; their signatures stay.)
"""

from __future__ import annotations

from typing import Literal

from bondstudio.accounts.identity import User
from bondstudio.store.tables import Tables

ClassRole = Literal["teacher", "student"]


def role_in_class(tables: Tables, class_id: str, user: User) -> ClassRole | None:
    """``user``'s place in the class: its teacher, one of its students, or None (not in it,
    or no such class). The local user teaches every class."""
    del tables, class_id
    return "teacher" if user.local else None


def model_reachable_through_class(tables: Tables, model_id: str, user: User) -> bool:
    """Whether ``user`` may read saved model ``model_id`` because it is assigned to a class
    they are in (as a student or its teacher)."""
    del tables, model_id, user
    return False
