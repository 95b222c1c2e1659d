"""Shared pieces of the scripts that write the library models (run from tools/ as scripts)."""

from __future__ import annotations

PAPER = "A. Vaz, S. Hirai, 'Bond Graph Based Design of Prosthesis for Partially Impaired Hands'"


def par(value, unit: str, description: str, lo: float | None = None, hi: float | None = None) -> dict:
    """A model parameter; with lo and hi it gets a slider."""
    d = {"value": value, "unit": unit, "description": description}
    if lo is not None:
        d["min"], d["max"] = lo, hi
    return d
