"""A graph's sketch: where its elements sit and which bonds join them, with no text at all.

The Open dialog draws a small picture of every model from it (saved and library models alike),
so a listing carries a few hundred bytes per model instead of whole documents. A sketch names
nothing (elements are indices, not ids), so a hostile name cannot reach the picture. It is
bounded: at most :data:`MAX_SKETCH_ELEMENTS` elements and :data:`MAX_SKETCH_BONDS` bonds (a
larger graph is cut, and says so with ``more``).

It reads the document as JSON data and is lenient about it: a stored revision of an older
version, or one without a layout, still has a sketch (unplaced elements go on a grid, as the
SVG export places them).
"""

from __future__ import annotations

import math
from typing import Any

#: The most elements and bonds a sketch carries.
MAX_SKETCH_ELEMENTS = 80
MAX_SKETCH_BONDS = 120
#: Spacing of the grid for elements without a position (document units, as the editor's).
GRID = 110
#: Coordinates beyond this are pulled back to it (a picture has no use for 1e300).
FAR = 1_000_000.0


def _coordinate(value: Any, fallback: float) -> float:
    if isinstance(value, bool) or not isinstance(value, int | float) or not math.isfinite(value):
        return fallback
    return round(max(-FAR, min(FAR, float(value))), 1)


def _positions(document: dict[str, Any]) -> dict[str, Any]:
    layout = document.get("layout")
    placed = layout.get("elements") if isinstance(layout, dict) else None
    return placed if isinstance(placed, dict) else {}


def _nodes(document: dict[str, Any]) -> tuple[list[dict[str, Any]], dict[str, int], bool]:
    elements = document.get("elements")
    elements = elements if isinstance(elements, list) else []
    placed = _positions(document)
    nodes: list[dict[str, Any]] = []
    index: dict[str, int] = {}
    for e in elements[:MAX_SKETCH_ELEMENTS]:
        if not isinstance(e, dict) or not isinstance(e.get("id"), str) or e["id"] in index:
            continue
        i = len(nodes)
        at = placed.get(e["id"])
        at = at if isinstance(at, dict) else {}
        x = _coordinate(at.get("x"), float((i % 5) * GRID))
        y = _coordinate(at.get("y"), float((i // 5) * GRID))
        index[e["id"]] = i
        nodes.append({"x": x, "y": y, "junction": e.get("type") in ("0", "1")})
    return nodes, index, len(elements) > MAX_SKETCH_ELEMENTS


def graph_sketch(document: dict[str, Any]) -> dict[str, Any]:
    """The sketch of a model document given as JSON data: ``{"nodes": [{"x", "y",
    "junction"}], "bonds": [[from, to]], "more": bool}``, a bond's ends being indices of nodes."""
    nodes, index, more = _nodes(document)
    bonds_in = document.get("bonds")
    bonds_in = bonds_in if isinstance(bonds_in, list) else []
    bonds: list[list[int]] = []
    for b in bonds_in:
        if len(bonds) == MAX_SKETCH_BONDS:
            more = True
            break
        if not isinstance(b, dict):
            continue
        ends = b.get("from"), b.get("to")
        if isinstance(ends[0], str) and isinstance(ends[1], str) and ends[0] in index and ends[1] in index:
            bonds.append([index[ends[0]], index[ends[1]]])
    return {"nodes": nodes, "bonds": bonds, "more": more}
