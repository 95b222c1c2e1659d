"""Ordered migrations of model documents, oldest first.

Each migration takes the JSON data of version N and returns that of version N + 1; a document is
brought up to date by applying, in order, every migration from its version on. Each migration is
tested on a fixture of the old version (``tests/fixtures/``).
"""

from __future__ import annotations

import copy
from collections.abc import Callable
from typing import Any

from bondstudio.core.diagnostics import error
from bondstudio.model.document import FORMAT, VERSION

Migration = Callable[[dict[str, Any]], dict[str, Any]]

#: How deep a document's JSON may nest (objects and lists within one another). The library's
#: models nest 7 deep (a scene's points); copying, validating and serialising a document recurse
#: once per level, and a ``layout`` nested 300 deep overflowed pydantic's serialiser (1,000:
#: Python's stack). Checked without recursion before anything else reads the document.
MAX_NESTING = 64


def _path(parts: tuple[Any, ...]) -> str:
    out = ""
    for key in parts:
        name = str(key)[:40]
        out += f"[{key}]" if isinstance(key, int) else (f".{name}" if out else name)
    return out


def check_nesting(data: Any, limit: int = MAX_NESTING) -> None:
    """Refuse JSON data nested deeper than ``limit``, naming the top field where it is too deep."""
    stack: list[tuple[Any, tuple[Any, ...]]] = [(data, ())]
    while stack:
        node, where = stack.pop()
        if len(where) >= limit and isinstance(node, (dict, list)):
            field = _path(where[:2])
            raise error(
                "too-deep",
                f"{field}: nested more than {limit} deep (at {_path(where[:6])}...)",
                field=field,
                hint=f"a document nests at most {limit} objects or lists within one another",
            )
        # (only containers go on the stack: a data set's 100,000 numbers are looked at, not pushed)
        if isinstance(node, dict):
            stack.extend((v, (*where, k)) for k, v in node.items() if isinstance(v, (dict, list)))
        elif isinstance(node, list):
            stack.extend((v, (*where, i)) for i, v in enumerate(node) if isinstance(v, (dict, list)))


def _v0_to_v1(doc: dict[str, Any]) -> dict[str, Any]:
    """Version 0 (the first sketches, no envelope): parameters were bare numbers and bonds
    were written as ``{"id", "source", "target"}``. Version 1 gives parameters units and
    descriptions and spells bonds as ``from`` / ``to`` (power direction)."""
    out = {k: v for k, v in doc.items() if k not in ("parameters", "bonds", "version")}
    out["format"] = FORMAT
    out["version"] = 1
    # Only what has the old shape is rewritten: anything else (bonds: null, a parameter list) is
    # left as it is, for validation to name the field.
    parameters = doc.get("parameters", {})
    out["parameters"] = (
        {name: value if isinstance(value, dict) else {"value": value} for name, value in parameters.items()}
        if isinstance(parameters, dict)
        else parameters
    )
    bonds = doc.get("bonds", [])
    if isinstance(bonds, list):
        bonds = [_v0_bond(b) if isinstance(b, dict) else b for b in bonds]
    out["bonds"] = bonds
    return out


def _v0_bond(bond: dict[str, Any]) -> dict[str, Any]:
    bond = dict(bond)
    if "source" in bond:
        bond["from"] = bond.pop("source")
    if "target" in bond:
        bond["to"] = bond.pop("target")
    return bond


def _v1_to_v2(doc: dict[str, Any]) -> dict[str, Any]:
    """Version 2 adds vector bonds (``dimension``), matrix parameters, module elements
    (RigidBody, CompliantJoint, user submodels in ``modules``); a version 1 document means the
    same in version 2."""
    return {**doc, "version": 2}


#: Version 2 gained ``datasets`` (measured tables, issue #16) without a version step: the section
#: defaults to empty, so every document written before it reads and runs exactly as it did, and
#: nothing it held changes meaning. (A reader older than the section refuses a document that has
#: one, naming the field, as it refuses any field it does not know.)
#:
#: MIGRATIONS[n] turns version n into version n + 1.
MIGRATIONS: list[Migration] = [_v0_to_v1, _v1_to_v2]
assert len(MIGRATIONS) == VERSION, "one migration per version step"


def _copied(node: Any) -> Any:
    """A copy of JSON data (dicts, lists and scalars; nested at most MAX_NESTING deep, checked
    before): ``copy.deepcopy`` took 0.8 s over a data set of 200,000 numbers, this 20 ms."""
    if isinstance(node, dict):
        return {k: _copied(v) if isinstance(v, (dict, list)) else v for k, v in node.items()}
    if isinstance(node, list):
        return [_copied(v) if isinstance(v, (dict, list)) else v for v in node]
    return copy.deepcopy(node)


def migrate(data: dict[str, Any]) -> dict[str, Any]:
    """Bring document data of any known version to the current one (the input is not changed).

    Raises ModelError for data nested deeper than ``MAX_NESTING``, before copying it."""
    check_nesting(data)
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
    data = _copied(data)
    for step in MIGRATIONS[version:]:
        data = step(data)
    return data
