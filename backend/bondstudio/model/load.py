"""Reading model documents: JSON text or data -> migrated, validated ModelDocument."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

from pydantic import ValidationError

from bondstudio.core.diagnostics import Diagnostic, ModelError
from bondstudio.model.document import ModelDocument
from bondstudio.model.migrations import MAX_NESTING, migrate


def _field_path(loc: tuple[Any, ...], data: dict[str, Any]) -> tuple[str, list[str], list[str]]:
    """A dotted field path for a pydantic error location, and the element or bond it is in."""
    parts: list[str] = []
    elements: list[str] = []
    bonds: list[str] = []
    node: Any = data
    for i, key in enumerate(loc):
        if isinstance(key, int):
            parts[-1] = f"{parts[-1]}[{key}]" if parts else f"[{key}]"
        else:
            parts.append(str(key))
        try:
            node = node[key]
        except (KeyError, IndexError, TypeError):
            node = None
        if i == 1 and isinstance(node, dict) and isinstance(node.get("id"), str):
            if loc[0] == "elements":
                elements.append(node["id"])
            elif loc[0] == "bonds":
                bonds.append(node["id"])
    return ".".join(parts), elements, bonds


def diagnostics_from_validation(exc: ValidationError, data: dict[str, Any]) -> list[Diagnostic]:
    """pydantic's errors as diagnostics naming the field, element or bond at fault."""
    out = []
    for err in exc.errors():
        field, elements, bonds = _field_path(tuple(err["loc"]), data)
        who = f"element {elements[0]}: " if elements else f"bond {bonds[0]}: " if bonds else ""
        out.append(
            Diagnostic(
                "invalid-field",
                f"{who}{field or 'document'}: {err['msg']}",
                elements=tuple(elements),
                bonds=tuple(bonds),
                field=field or None,
            )
        )
    return out


def _not_a_number(name: str) -> float:
    raise ValueError(f"{name} is not a JSON number")


def _loads(text: str | bytes) -> Any:
    """JSON as the standard says (no NaN or Infinity, as the API reads it), nested at most
    ``MAX_NESTING`` deep (Python's parser recurses once per level)."""
    try:
        return json.loads(text, parse_constant=_not_a_number)
    except json.JSONDecodeError as exc:
        raise ModelError(
            [Diagnostic("invalid-json", f"not valid JSON: {exc.msg} at line {exc.lineno} column {exc.colno}")]
        ) from None
    except ValueError as exc:  # NaN, Infinity
        raise ModelError([Diagnostic("invalid-json", f"not valid JSON: {exc}", hint="write a finite number")]) from None
    except RecursionError:
        raise ModelError(
            [
                Diagnostic(
                    "too-deep",
                    f"not readable: the JSON nests more than {MAX_NESTING} deep",
                    hint=f"a document nests at most {MAX_NESTING} objects or lists within one another",
                )
            ]
        ) from None


def parse_document(data: dict[str, Any] | str | bytes) -> ModelDocument:
    """Validate a document (JSON text or parsed data), migrating older versions first.

    Raises ModelError with one diagnostic per problem, each naming the field at fault.
    Only the document's shape is checked here; the model's meaning (element types, ports,
    expressions) is checked by ``bondstudio.pipeline.analysis.analyze``.
    """
    if isinstance(data, (str, bytes)):
        data = _loads(data)
    if not isinstance(data, dict):
        raise ModelError([Diagnostic("invalid-json", "a model document must be a JSON object")])
    data = migrate(data)
    try:
        return ModelDocument.model_validate(data)
    except ValidationError as exc:
        raise ModelError(diagnostics_from_validation(exc, data)) from None


def load_document(path: str | Path) -> ModelDocument:
    """Read and validate a model document from a JSON file."""
    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8")
    except OSError as exc:
        raise ModelError([Diagnostic("unreadable", f"{path}: {exc.strerror}", field=str(path))]) from None
    return parse_document(text)
