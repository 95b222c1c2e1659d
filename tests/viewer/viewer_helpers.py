"""Helpers of the viewer tests (a module of its own: ``conftest`` is ambiguous across test folders)."""

from __future__ import annotations

import json

from bondstudio.settings import REPO_ROOT

MODELS = REPO_ROOT / "models"


def model(name: str = "string_tube_unlike") -> dict:
    return json.loads((MODELS / f"{name}.json").read_text())
