"""Ordered migrations of model documents, oldest first.

Each migration takes the JSON data of version N and returns that of version N + 1; a document is
brought up to date by applying, in order, every migration from its version on. Each migration is
tested on a fixture of the old version (``tests/fixtures/``).
"""

from __future__ import annotations

import copy
from collections.abc import Callable
from typing import Any

from bondstudio.diagnostics import error
from bondstudio.model.document import FORMAT, VERSION

Migration = Callable[[dict[str, Any]], dict[str, Any]]


def _v0_to_v1(doc: dict[str, Any]) -> dict[str, Any]:
    """Version 0 (the first sketches, no envelope): parameters were bare numbers and bonds
    were written as ``{"id", "source", "target"}``. Version 1 gives parameters units and
    descriptions and spells bonds as ``from`` / ``to`` (power direction)."""
    out = {k: v for k, v in doc.items() if k not in ("parameters", "bonds", "version")}
    out["format"] = FORMAT
    out["version"] = 1
    out["parameters"] = {
        name: value if isinstance(value, dict) else {"value": value}
        for name, value in doc.get("parameters", {}).items()
    }
    bonds = []
    for bond in doc.get("bonds", []):
        bond = dict(bond)
        if "source" in bond:
            bond["from"] = bond.pop("source")
        if "target" in bond:
            bond["to"] = bond.pop("target")
        bonds.append(bond)
    out["bonds"] = bonds
    return out


def _v1_to_v2(doc: dict[str, Any]) -> dict[str, Any]:
    """Version 2 adds vector bonds (``dimension``), matrix parameters, module elements
    (RigidBody, CompliantJoint, user submodels in ``modules``); a version 1 document means the
    same in version 2."""
    return {**doc, "version": 2}


#: MIGRATIONS[n] turns version n into version n + 1.
MIGRATIONS: list[Migration] = [_v0_to_v1, _v1_to_v2]
assert len(MIGRATIONS) == VERSION, "one migration per version step"


def migrate(data: dict[str, Any]) -> dict[str, Any]:
    """Bring document data of any known version to the current one (the input is not changed)."""
    version = data.get("version", 0)
    if "format" in data and data["format"] != FORMAT:
        raise error("bad-format", f"format is {data['format']!r}, expected {FORMAT!r}", field="format")
    if not isinstance(version, int) or isinstance(version, bool) or version < 0:
        raise error("bad-version", f"version {version!r} is not a document version", field="version")
    if version > VERSION:
        raise error(
            "newer-version",
            f"document version {version} is newer than this BondStudio reads (up to {VERSION})",
            field="version",
            hint="update BondStudio",
        )
    data = copy.deepcopy(data)
    for step in MIGRATIONS[version:]:
        data = step(data)
    return data
